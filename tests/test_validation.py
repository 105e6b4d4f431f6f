# SPDX-License-Identifier: MIT
"""Validation against the paper (docs/validation.md).

Every number the paper reports for its case has a test: the ones the model reproduces within the tolerance the
document states (`validation.AGREE_RELATIVE`, `validation.AGREE_SLIP`), the others within a band around the
documented model value, so that a change that silently moves the model is caught. Also: the arithmetic on the
paper's own numbers, the readings of the ambiguities, the files, the figures and the command.
"""

import csv
import math
import os
import struct
import sys

import pytest

import terrawheel as tw
from terrawheel import cli, validation

#: Reproduced by the default options: within 5 % of the paper's value (a slip: within 2 percentage points).
REPRODUCED = ("slip_opt", "ecc_min_slip", "theta_r_0", "sigma_max_10", "ratio_10")

#: Not reproduced: the model's value documented in docs/validation.md (paper units).
DOCUMENTED = {
    "td_max": 0.184,
    "td_max_slip": 11.3,
    "td_zero_slip": 27.1,
    "td_opt": 0.182,
    "s_rapid_slip": 24.6,
    "ecc_min": 3.47,
    "theta_f_min": 0.596,  # 5.3 % below the paper's: just outside the tolerance
    "theta_f_min_slip": 20.4,
    "theta_r_max": 0.198,
    "e2_0": 1.809,
    "e4_max": 1.168,
    "eff_0": 28.2,
    "eff_max_slip": 6.0,
    "eff_zero_slip": 27.1,
    "theta_n_10": 0.265,
    "eq5_a": 0.452,
    "eq5_b": -1.44e-3,
    "branch_end": 35.2,
}
#: Reported by the paper, absent from the model (documented why).
ABSENT = {"qd_rapid_slip": "no rapid rise before the branch ends"}

#: Band of a documented value: 2 % (a slip: 0.5 percentage point). Every reading that moves a number noticeably
#: moves it by more than 5 % (1 percentage point), and the documented values are rounded to 3 digits.
BAND_RELATIVE = 0.02
BAND_SLIP = 0.5


@pytest.fixture(scope="module")
def report(tmp_path_factory):
    """The paper's case with every reading, solved once (no figures: see test_figures)."""
    return validation.run(tmp_path_factory.mktemp("validation"), figures=False)


def within_band(key, model, documented, a=None):
    q = validation.QUANTITY[key]
    if q.slip:
        return abs(model - documented) <= BAND_SLIP
    if key == "eq5_b":  # a slope: compared through its line over 0-50 %, against the intercept
        return abs(model - documented) * 50.0 <= BAND_RELATIVE * abs(a)
    return abs(model - documented) <= BAND_RELATIVE * abs(documented)


# --- the table of the default options


def test_every_reported_number_has_a_test(report):
    keys = [q.key for q in validation.QUANTITIES]
    assert [row.quantity.key for row in report.rows] == keys
    assert set(REPRODUCED) | set(DOCUMENTED) | set(ABSENT) == set(keys)
    assert not set(REPRODUCED) & set(DOCUMENTED)


@pytest.mark.parametrize("key", REPRODUCED)
def test_reproduced_number(report, key):
    row = report.baseline.row(key)
    paper = row.quantity.paper
    if row.quantity.slip:
        assert abs(row.model - paper) <= validation.AGREE_SLIP == 2.0
    else:
        assert abs(row.model - paper) <= validation.AGREE_RELATIVE * abs(paper)
        assert validation.AGREE_RELATIVE == 0.05
    assert row.agrees


@pytest.mark.parametrize("key", sorted(DOCUMENTED))
def test_documented_deviation_holds(report, key):
    row = report.baseline.row(key)
    assert row.model is not None
    assert within_band(key, row.model, DOCUMENTED[key], report.baseline.value("eq5_a")), (key, row.model)
    assert not row.agrees  # still a deviation (None where the paper's value is illegible)


@pytest.mark.parametrize("key", sorted(ABSENT))
def test_documented_absence_holds(report, key):
    row = report.baseline.row(key)
    assert row.model is None and ABSENT[key] in row.note


def test_branch_end_is_where_td_reaches_minus_w(report):
    case = report.baseline
    assert case.branch_end_reason.startswith("no equilibrium beyond; Td = -1.5")
    wheel, terrain = tw.presets.muro1993()
    solver = tw.Solver(wheel, terrain)
    solver.solve(case.branch_end - 0.01)
    r = solver.solve(case.branch_end)
    assert r.td < -0.95 * wheel.load  # the resultant tilts back 45 degrees: the wheel must be pushed


def test_td_and_ed_roots_agree(report):
    # Ed = Td R (1 - i_d)/Qd with Qd > 0: the same root
    assert report.baseline.value("td_zero_slip") == pytest.approx(report.baseline.value("eff_zero_slip"), abs=1e-6)


def test_eq5_fit_range_is_the_converged_part_of_0_to_50_percent(report):
    first, last = report.baseline.fit_range
    assert first == 0.0 and last == pytest.approx(0.35)


# --- the paper's own numbers


def test_paper_arithmetic():
    a = validation.paper_arithmetic()
    assert a["speed_from_e4"] == pytest.approx(tw.presets.energy_consistent_speed_cm_s, rel=1e-12)
    assert a["v_at_optimum"] == pytest.approx(24.32, abs=0.01)
    assert a["qd_r0_bound"] == pytest.approx(0.1865, abs=1e-4)
    assert a["lcd0_printed"] == pytest.approx(0.132, abs=5e-4)
    assert a["lcd0_consistent"] == pytest.approx(0.0346, abs=1e-4)
    assert a["td0_printed"] > 0.127 and a["td0_printed_zero_angle"] > 0.127  # incompatible with Td_max
    assert a["td0_consistent"] < 0.127 and a["td0_consistent_zero_angle"] < 0.127  # compatible
    assert 7.07 < a["speed_min_for_e2_zero_angle"] < a["speed_min_for_e2"] < a["speed_from_e4"]
    assert a["e4_ratio_21_10"] == pytest.approx(1.149, abs=1e-3)  # > 1 at any speed
    assert a["td_21_max_for_opt_10"] < 0.127
    assert a["td_mean_slope_10_21"] > 2.5 * a["td_slope_at_opt"]
    assert a["parabola_slip_opt"] == pytest.approx(0.179, abs=1e-3)
    assert a["e2_0_floor_advance_printed"] > 0.934 and a["e2_0_floor_advance_consistent"] > 0.934
    assert a["td0_floor_advance_zero_angle"] > 0.127
    assert a["theta_f_10"] == pytest.approx(2.0 / 3.0)
    assert a["eq5_at_10"] == pytest.approx(0.4092)
    text = validation.arithmetic_markdown(a)
    assert "27.02 cm/s" in text and "1.149" in text


# --- the readings


def test_every_alternative_value_is_a_reading(report):
    names = [case.name for case in report.readings]
    expected = sum(len(list(type(getattr(tw.ModelOptions(), f)))) - 1
                   for f in tw.ModelOptions.fields if f != "slip_sinkage_steps")
    assert len(names) == expected + 2  # LITERAL_SUM with N = 10 too, and the energy-consistent speed
    assert len(set(names)) == len(names)
    assert "speed=energy-consistent" in names and "compaction_speed=NONE" in names
    assert report.reading("speed=energy-consistent").peripheral_speed == pytest.approx(0.2702176403)


def test_energy_consistent_speed_pulls_at_no_slip(report):
    case = report.reading("speed=energy-consistent")
    assert case.value("td_max") < 0.0 and case.value("e4_max") < 0.0
    assert case.value("td_zero_slip") is None and "< 0 at every slip" in case.row("td_zero_slip").note
    assert within_band("sigma_max_10", case.value("sigma_max_10"), 258.5)  # the loading velocity factor: +66 %
    assert within_band("branch_end", case.value("branch_end"), 20.6)
    assert within_band("td_max_slip", case.value("td_max_slip"), 4.3)


@pytest.mark.parametrize("name, key, documented", [
    ("compaction_speed=NONE", "td_max", 0.341),
    ("compaction_speed=NONE", "td_max_slip", 20.1),
    ("compaction_speed=NONE", "td_zero_slip", 43.5),
    ("compaction_speed=NONE", "theta_r_max", 0.241),
    ("compaction_speed=NONE", "eff_0", 54.7),
    ("compaction_speed=NONE", "branch_end", 53.6),
    ("rut_plate=CONTACT_LENGTH", "td_max", 0.117),
    ("rut_plate=CONTACT_LENGTH", "td_zero_slip", 21.3),
    ("rut_plate=CONTACT_LENGTH", "theta_f_min", 0.602),
    ("rut_plate=CONTACT_LENGTH", "e2_0", 2.152),
    ("rut_plate=CONTACT_LENGTH", "branch_end", 31.2),
    ("switch_point=MAX_STRESS", "theta_r_0", 0.283),
    ("switch_point=MAX_STRESS", "theta_n_10", -0.246),
    ("switch_point=MAX_STRESS", "e2_0", 0.950),
    ("switch_point=MAX_STRESS", "e4_max", 2.367),
    ("compaction_speed=NONE, rut_plate=CONTACT_LENGTH", "td_max", 0.295),
    ("compaction_speed=NONE, rut_plate=CONTACT_LENGTH", "td_zero_slip", 39.1),
    ("compaction_speed=NONE, rut_plate=CONTACT_LENGTH", "branch_end", 48.0),
    ("compaction_speed=NONE, speed=energy-consistent", "td_max", 0.322),
    ("compaction_speed=NONE, speed=energy-consistent", "e4_max", 7.19),
    ("compaction_speed=NONE, speed=energy-consistent", "eff_0", 66.6),
    ("compaction_speed=NONE, speed=energy-consistent", "sigma_max_10", 256.5),
])
def test_documented_reading(report, name, key, documented):
    case = report.reading(name)
    assert within_band(key, case.value(key), documented, case.value("eq5_a")), (name, key, case.value(key))


def test_reproduced_by_the_documented_readings(report):
    assert len(report.baseline.agreeing) == 5
    assert set(report.reading("compaction_speed=NONE").agreeing) == {
        "td_max_slip", "td_zero_slip", "eff_zero_slip", "branch_end", "theta_r_max", "ecc_min_slip", "theta_r_0",
        "sigma_max_10", "ratio_10"}
    contact = report.reading("rut_plate=CONTACT_LENGTH")
    assert set(contact.agreeing) == set(report.baseline.agreeing) | {"theta_f_min"}
    assert max(len(c.agreeing) for c in report.readings + report.combinations
               if c.peripheral_speed > 0.2) == 5  # none at 27.02 cm/s reproduces more


def test_combinations(report):
    assert [c.name for c in report.combinations] == [name for name, _, _ in validation.COMBINATIONS]
    assert all(c.options.rut_plate == tw.RutPlate.CONTACT_LENGTH for c in report.combinations[1:])
    # an override that is already the baseline's leaves its combination out (it would repeat a single reading)
    contact = tw.ModelOptions(rut_plate=tw.RutPlate.CONTACT_LENGTH)
    assert [n for n, _, _ in validation.combined_readings(contact)] == [validation.COMBINATIONS[0][0]]
    assert validation.combined_readings(peripheral_speed="energy-consistent")[0][0] == validation.COMBINATIONS[1][0]


def test_noticeable_changes(report):
    assert report.noticeable["eccentricity_moment=LITERAL"] == ["ecc_min"]
    assert report.noticeable["corrected_entry=LITERAL"] == ["ecc_min"]
    assert report.noticeable["rut_plate=CONTACT_LENGTH"] == [
        "td_max", "td_max_slip", "td_zero_slip", "td_opt", "slip_opt", "s_rapid_slip", "theta_f_min_slip", "e2_0",
        "e4_max", "eff_0", "eff_zero_slip", "branch_end"]
    for name, moved in report.noticeable.items():
        for key in moved:
            change = report.changes[name][key]
            limit = validation.NOTICEABLE_SLIP if validation.QUANTITY[key].slip else validation.NOTICEABLE_RELATIVE
            assert abs(change) > limit


# --- files and the command


def test_tables_are_written(report):
    path = {os.path.basename(p): p for p in report.files}
    assert sorted(path) == ["readings.csv", "readings.md", "readings_long.csv", "table.csv", "table.md"]
    assert all(os.path.getsize(p) > 0 for p in report.files)
    with open(path["table.csv"], encoding="utf-8", newline="") as stream:
        rows = list(csv.DictReader(stream))
    assert len(rows) == len(validation.QUANTITIES)
    td_max = next(r for r in rows if r["quantity"] == "td_max")
    assert float(td_max["paper"]) == 0.127 and float(td_max["model"]) == pytest.approx(report.baseline.value("td_max"))
    with open(path["table.md"], encoding="utf-8") as stream:
        text = stream.read()
    assert "| Td_max | kN | 0.127 |" in text and "27.02 cm/s" in text
    with open(path["readings.md"], encoding="utf-8") as stream:
        matrix = stream.read()
    assert "`compaction_speed=NONE`" in matrix and "## Combined readings" in matrix
    with open(path["readings.csv"], encoding="utf-8", newline="") as stream:
        wide = list(csv.reader(stream))
    assert len(wide) == 2 + 1 + len(report.readings) + len(report.combinations)  # header, paper, baseline, ...


def test_figures(tmp_path, monkeypatch, report):
    pytest.importorskip("matplotlib")
    monkeypatch.delenv("DISPLAY", raising=False)
    monkeypatch.delenv("WAYLAND_DISPLAY", raising=False)
    had_pyplot = "matplotlib.pyplot" in sys.modules
    files = validation.write_figures(report.baseline, tmp_path)
    assert [os.path.basename(p) for p in files] == [f"fig{k}.png" for k in range(10, 18)]
    for path in files:
        with open(path, "rb") as stream:
            data = stream.read()
        assert data[:8] == b"\x89PNG\r\n\x1a\n"
        width, height = struct.unpack(">II", data[16:24])
        assert width > 300 and height > 200
        assert b"Matplotlib" in data[:4096]  # the Agg writer's Software tag
    from matplotlib.backends.backend_agg import FigureCanvasAgg

    assert isinstance(validation._figure().canvas, FigureCanvasAgg)
    assert had_pyplot or "matplotlib.pyplot" not in sys.modules  # no pyplot, no GUI backend


def test_cli_validate(tmp_path):
    out = tmp_path / "v"
    assert cli.main(["validate", "--output", str(out), "--no-readings", "--no-figures",
                     "--speed", "energy-consistent"]) == 0
    text = (out / "table.md").read_text(encoding="utf-8")
    assert "speed=energy-consistent, Rω = 27.02 cm/s" in text
    assert not (out / "readings.md").exists() and not (out / "fig10.png").exists()


def test_validate_bad_arguments(capsys):
    assert validation.main(["--speed", "fast"]) == 2
    assert "invalid choice" in capsys.readouterr().err


def test_run_accepts_a_speed_in_m_per_s(tmp_path):
    r = validation.run(tmp_path, peripheral_speed=0.0707, readings=False, figures=False)
    assert r.baseline.name == "default" and math.isclose(r.baseline.peripheral_speed, 0.0707)
    with pytest.raises(ValueError):
        validation.run(tmp_path, peripheral_speed="fast")
