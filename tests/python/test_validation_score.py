# SPDX-License-Identifier: MIT
"""The score of a reading against the paper (docs/validation.md, "The score"), on known inputs, and the grid."""

import math

import pytest

import terrawheel as tw
from terrawheel import validation
from terrawheel.validation import paper, readings
from terrawheel.validation.score import AGREE_RELATIVE, AGREE_SLIP, deviation, score, scored_keys


def paper_values():
    return {q.key: q.paper for q in validation.QUANTITIES}


def test_deviation_is_in_units_of_the_tolerance():
    assert deviation("td_max", 0.127) == 0.0
    assert deviation("td_max", 0.127 * (1 + AGREE_RELATIVE)) == pytest.approx(1.0)
    assert deviation("td_max", 0.127 / (1 + AGREE_RELATIVE)) == pytest.approx(1.0)  # symmetric in log
    assert deviation("td_max", 0.127 * (1 + AGREE_RELATIVE) ** 3) == pytest.approx(3.0)
    assert deviation("td_max_slip", 21.0 + AGREE_SLIP) == pytest.approx(1.0)
    assert deviation("ecc_min_slip", -3.0) == pytest.approx(1.5)
    # the slope of eq. 5 through its line over 0-50 %, against 5 % of the paper's intercept
    db = AGREE_RELATIVE * 0.391 / 50.0
    assert deviation("eq5_b", 1.82e-3 + db) == pytest.approx(1.0)
    assert deviation("eq5_b", 1.82e-3 - 2 * db) == pytest.approx(2.0)


def test_deviation_of_a_missing_or_opposite_value_is_infinite():
    assert deviation("branch_end", None) == math.inf
    assert deviation("theta_n_10", -0.3) == math.inf  # sigma_max behind M
    assert deviation("td_max", 0.0) == math.inf
    assert deviation("e4_max", math.nan) == math.inf
    with pytest.raises(ValueError, match="theta_f_min_slip"):
        deviation("theta_f_min_slip", 20.0)  # illegible in the paper


def test_score_of_the_paper_itself():
    s = score(paper_values())
    assert s.total == 0.0 and s.reproduced == s.count == len(scored_keys())
    assert set(s.groups) == set(paper.GROUPS)
    assert {g: s.groups[g].count for g in paper.GROUPS} == {"stress": 5, "slips": 9, "forces": 2, "energies": 3,
                                                            "geometry": 4}


def test_unscored_numbers_are_determined_by_scored_ones():
    unscored = {q.key for q in validation.QUANTITIES if not q.scored}
    assert unscored == {"e1_rapid_slip", "eff_zero_slip", "theta_f_10"}
    assert all(validation.QUANTITY[k].same_as for k in unscored)
    assert "theta_f_min_slip" not in scored_keys()  # illegible


def test_group_median_and_total():
    values = paper_values()
    values["td_max"] = 0.127 * 1.05**4          # forces: deviations 4 and 0 -> median 2
    values["td_max_slip"] = 21.0 + 3 * AGREE_SLIP  # slips: one of 9 off by 3 -> median 0
    values["e2_0"] = None                        # energies: inf, 0, 0 -> median 0
    values["ecc_min"] = 4.2 * 1.05**2            # geometry: 2, 0, 0, 0 -> median 0
    s = score(values)
    assert s.groups["forces"].median == pytest.approx(2.0) and s.groups["forces"].reproduced == 1
    assert s.groups["slips"].median == 0.0 and s.groups["slips"].reproduced == 8
    assert s.groups["energies"].median == 0.0 and s.groups["energies"].reproduced == 2
    assert s.total == pytest.approx(2.0 / 5)
    assert s.reproduced == s.count - 4
    values["e4_max"] = None  # two of three energies missing: the median is infinite, and so is the total
    assert score(values).groups["energies"].median == math.inf and score(values).total == math.inf


def test_sort_key_ranks_by_total_then_count():
    a = score(paper_values())
    values = paper_values()
    values["td_max"] = 0.127 * 1.05**0.5  # reproduced, but the total rises
    b = score(values)
    assert a.sort_key() < b.sort_key()


def test_a_value_beyond_the_sweep_is_scored_at_its_bound():
    row = validation.Row(validation.QUANTITY["branch_end"], None, "equilibrium at every slip up to 60 %", 60.0)
    assert row.agrees is None and row.deviation == pytest.approx(2.5)


# --- the grid


def test_grid_stage1():
    grid = readings.grid_stage1()
    names = [name for name, _, _ in grid]
    assert len(grid) == 3 * 2 * 3 * 5 * 2 * 3 * 2 == 1080
    assert len(set(names)) == len(names)
    for _, options, speed in grid:
        # A6 and A8 at the defaults; the factor of eq. 31 only where eq. 31 has a velocity factor
        assert options.eccentricity_moment == tw.ModelOptions().eccentricity_moment
        assert options.corrected_entry == tw.ModelOptions().corrected_entry
        if options.compaction_speed == tw.CompactionSpeed.NONE:
            assert options.compaction_factor == tw.CompactionFactor.DIRECT
    steps = {o.slip_sinkage_steps for _, o, _ in grid if o.slip_sinkage == tw.SlipSinkage.LITERAL_SUM}
    assert steps == {10, 100}
    assert {round(v, 6) for _, _, v in grid} == {0.0707, round(tw.presets.energy_consistent_speed_cm_s / 100, 6)}


def test_every_reading_has_its_place_in_the_grid():
    """A new field of ModelOptions fails here until it is an axis of the grid (stage 1 or 2) or a braking option."""
    fields = set(tw.ModelOptions.fields)
    assert readings.grid_fields() | set(readings.BRAKING_OPTIONS) == fields
    assert not readings.grid_fields() & set(readings.BRAKING_OPTIONS)


def test_grid_stage2():
    grid = readings.grid_stage1()
    literal = [g for g in grid if g[1].slip_sinkage == tw.SlipSinkage.LITERAL_SUM]
    # the N = 10 and N = 100 readings of the same options have one N = 1000 variant
    twins = [g for g in literal if g[0].replace("N=100", "N=10") == literal[0][0].replace("N=100", "N=10")]
    assert len(twins) == 2
    variants = readings.grid_stage2(grid[:2], twins)
    assert len(variants) == 2 * 3 + 1
    for parent, name, options, _ in variants[:6]:
        assert parent in (grid[0][0], grid[1][0]) and name != parent
        assert (options.eccentricity_moment, options.corrected_entry) != (
            tw.ModelOptions().eccentricity_moment, tw.ModelOptions().corrected_entry)
    assert variants[-1][1].endswith("N=1000") and variants[-1][2].slip_sinkage_steps == 1000


def test_reading_names():
    v = 0.0707
    assert readings.reading_name(tw.ModelOptions(), v) == "default"
    o = tw.ModelOptions(compaction_speed=tw.CompactionSpeed.NONE, compaction_factor=tw.CompactionFactor.INVERTED)
    assert "compaction_factor" not in readings.reading_name(o, v)  # NONE has no factor
    o = tw.ModelOptions(slip_sinkage=tw.SlipSinkage.LITERAL_SUM, slip_sinkage_steps=1000)
    assert readings.reading_name(o, v).endswith("N=1000")
    consistent = tw.presets.energy_consistent_speed_cm_s / 100.0
    assert readings.reading_name(tw.ModelOptions(), consistent) == "speed=energy-consistent"
    assert readings.short_name("compaction_speed=NONE, speed=energy-consistent") == "A5 none + A3 27 cm/s"


def test_alternative_readings_cover_every_value():
    names = [name for name, _, _ in validation.alternative_readings()]
    assert len(set(names)) == len(names)
    # A1: 2, A2: 1, A4: N = 10, 100, 1000, A5: 2 speeds x 2 factors (the default has none), plate: 1, A6: 1,
    # A7: 2, A8: 1, and the other speed
    assert len(names) == 2 + 1 + 3 + 4 + 1 + 1 + 2 + 1 + 1
    assert "compaction_speed=DEPTH_FROM_SURFACE, compaction_factor=INVERTED" in names
    contact = tw.ModelOptions(compaction_speed=tw.CompactionSpeed.LITERAL)
    names = [name for name, _, _ in validation.alternative_readings(contact)]
    assert "compaction_speed=LITERAL, compaction_factor=INVERTED" in names and "default" in names
