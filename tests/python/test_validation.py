# SPDX-License-Identifier: MIT
"""Validation against the paper (docs/validation.md): the default options' numbers, the readings, the files.

Every number the paper reports for its case has a test: the ones the defaults reproduce within the tolerance of
the score (`validation.score`), the others within a band around the value documented in docs/validation.md, so that
a change that silently moves the model is caught. The score function itself is tested in test_validation_score.py.
"""

import csv
import math
import os
import pathlib
import struct
import sys

import pytest

import terrawheel as tw
from terrawheel import cli, validation
from terrawheel.validation import figures

#: Reproduced by the default options (deviation <= 1: within 5 %, a slip within 2 percentage points).
REPRODUCED = ("td_max_slip", "td_zero_slip", "eff_zero_slip", "ecc_min_slip", "theta_r_0", "theta_r_max",
              "sigma_max_10", "ratio_10", "branch_end")

#: Not reproduced: the model's value documented in docs/validation.md (paper units).
DOCUMENTED = {
    "td_max": 0.341,
    "td_opt": 0.327,
    "slip_opt": 12.8,
    "s_rapid_slip": 27.7,
    "ecc_min": 3.53,
    "theta_f_min": 0.560,
    "theta_f_min_slip": 33.5,
    "e2_0": 1.127,
    "e4_max": 2.017,
    "eff_0": 54.7,
    "eff_max_slip": 5.0,
    "theta_n_10": 0.267,
    "theta_f_10": 0.603,
    "eq5_a": 0.433,
    "eq5_b": -6.69e-4,
}
#: Reported by the paper, absent from the model (documented why).
ABSENT = {"qd_rapid_slip": "no rapid rise before the branch ends", "e1_rapid_slip": "no rapid rise",
          "e3_rapid_slip": "no rapid rise"}

#: Band of a documented value: 2 % (a slip: 0.5 percentage point). The documented values are rounded to 3 digits.
BAND_RELATIVE = 0.02
BAND_SLIP = 0.5


@pytest.fixture(scope="module")
def report(tmp_path_factory):
    """The paper's case with every one-at-a-time reading, solved once (no grid, no figures)."""
    return validation.run(tmp_path_factory.mktemp("validation"), grid=False, figures=False)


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
        assert abs(row.model - paper) <= 2.0
    else:
        assert abs(row.model / paper - 1.0) <= 0.05
    assert row.agrees and row.deviation <= 1.0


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


def test_the_default_score(report):
    s = report.baseline.score()
    assert s.reproduced == 8 and s.count == 23
    assert s.total == pytest.approx(6.26, abs=0.02)
    medians = {g: s.groups[g].median for g in validation.GROUPS}
    assert medians == pytest.approx({"stress": 2.11, "slips": 1.42, "forces": 22.58, "energies": 3.86,
                                     "geometry": 1.34}, abs=0.01)


def test_the_defaults_score_better_than_every_one_at_a_time_alternative(report):
    best = report.baseline.score().total
    for case in report.readings:
        assert case.score().total > best, case.name


def test_branch_end_is_where_td_reaches_minus_w(report):
    case = report.baseline
    assert case.branch_end_reason == "traction limit beyond; Td = -1.520 kN there (W = 1.520 kN)"
    wheel, terrain = tw.presets.muro1993()
    solver = tw.Solver(wheel, terrain)
    solver.solve(case.branch_end - 0.01)
    r = solver.solve(case.branch_end - 1e-9)
    assert -wheel.load < r.td < -0.999 * wheel.load  # the resultant tilts back 45 degrees: the wheel must be pushed
    with pytest.raises(tw.NoEquilibriumError) as info:
        solver.solve(case.branch_end + 1e-9)
    assert info.value.reason == "traction_limit"
    assert info.value.last_solved_slip == pytest.approx(case.branch_end, abs=1e-10)  # the same end, either way


def test_td_and_ed_roots_agree(report):
    # Ed = Td R (1 - i_d)/Qd with Qd > 0: the same root
    # (refined separately, each by inverse quadratic interpolation on a 0.1 % grid: to about 1e-5 pp)
    assert report.baseline.value("td_zero_slip") == pytest.approx(report.baseline.value("eff_zero_slip"), abs=1e-5)


def test_e1_rises_like_qd_r():
    # E1 = (Qd/R) R omega: the rapid-rise criterion is scale-free, so the onsets agree wherever they exist
    case = validation.solve_case("A1 max q", tw.ModelOptions(switch_point=tw.SwitchPoint.MAX_STRESS))
    assert case.value("qd_rapid_slip") == pytest.approx(case.value("e1_rapid_slip"), abs=1e-9)


def test_eq5_fits(report):
    fits = report.baseline.fits
    assert fits["all"][2:] == (0.0, pytest.approx(0.50))
    # without the slips within 5 pp of the end of the branch (53.6 %): 0-48 %
    assert fits["trimmed"][2:] == (0.0, pytest.approx(0.48))
    assert fits["trimmed"][1] < 0.0  # the slope stays negative: the sign of b is not an end-of-branch effect


# --- the paper's own numbers


def test_paper_arithmetic():
    a = validation.paper_arithmetic()
    assert a["speed_from_e4"] == pytest.approx(tw.presets.energy_consistent_speed_cm_s, rel=1e-12)
    assert a["v_at_optimum"] == pytest.approx(24.32, abs=0.01)
    assert a["td_opt_from_e4_printed"] == pytest.approx(0.371, abs=5e-4)  # resolution (b)
    assert a["td_max_factor_printed"] == pytest.approx(2.92, abs=0.01)
    assert a["qd_r0_bound"] == pytest.approx(0.1865, abs=1e-4)
    assert a["lcd0_printed"] == pytest.approx(0.132, abs=5e-4)
    assert a["lcd0_consistent"] == pytest.approx(0.0346, abs=1e-4)
    assert 0.127 < a["td0_printed"] < a["td_opt_from_e4_printed"]  # agrees with (b), not with the printed Td_max
    assert a["td0_consistent"] < 0.127 and a["td0_consistent_zero_angle"] < 0.127  # agrees with (a)
    assert 7.07 < a["speed_min_for_e2_zero_angle"] < a["speed_min_for_e2"] < a["speed_from_e4"]
    assert a["e4_ratio_21_10"] == pytest.approx(1.149, abs=1e-3)  # > 1 at any speed
    assert a["parabola_slip_opt"] == pytest.approx(0.179, abs=1e-3)
    # eq. 31 at the paper's angles at rest, from the engine: no factor is the closed form B k1 s^(n1+1)/(n1+1)
    assert a["s_at_rest"] == pytest.approx(2.818, abs=1e-3)
    assert a["lcd0_none_advance_printed"] == pytest.approx(0.1743, abs=1e-4)
    assert a["lcd0_none_advance_consistent"] == a["lcd0_none_advance_printed"]
    assert a["e2_0_none_advance_printed"] == pytest.approx(1.232, abs=1e-3)
    assert a["e2_0_direct_advance_printed"] == pytest.approx(2.056, abs=1e-3)  # 2.2 x the printed E2(0)
    assert a["e2_0_inverted_advance_printed"] == pytest.approx(0.755, abs=1e-3)
    assert a["e2_0_inverted_advance_consistent"] == pytest.approx(1.021, abs=1e-3)
    assert a["lcd0_none_contact_printed"] > a["lcd0_none_advance_printed"]  # the shorter plate is stiffer
    assert a["theta_f_10"] == pytest.approx(2.0 / 3.0)
    assert a["eq5_at_10"] == pytest.approx(0.4092)
    text = validation.arithmetic_markdown(a)
    assert "27.02 cm/s" in text and "1.149" in text and "Resolution (b)" in text


# --- the readings


def test_energy_consistent_speed(report):
    case = report.reading("speed=energy-consistent")
    assert case.peripheral_speed == pytest.approx(0.2702176403)
    assert within_band("td_max", case.value("td_max"), 0.322)
    assert within_band("e4_max", case.value("e4_max"), 7.19)
    assert within_band("eff_0", case.value("eff_0"), 66.6)
    assert within_band("sigma_max_10", case.value("sigma_max_10"), 256.5)  # the loading velocity factor: +64 %
    assert within_band("theta_f_min", case.value("theta_f_min"), 0.428)


@pytest.mark.parametrize("name, key, documented", [
    ("compaction_speed=DEPTH_FROM_SURFACE", "td_max", 0.184),
    ("compaction_speed=DEPTH_FROM_SURFACE", "td_max_slip", 11.3),
    ("compaction_speed=DEPTH_FROM_SURFACE", "td_zero_slip", 27.1),
    ("compaction_speed=DEPTH_FROM_SURFACE", "e2_0", 1.809),
    ("compaction_speed=DEPTH_FROM_SURFACE", "branch_end", 35.2),
    ("compaction_speed=DEPTH_FROM_SURFACE, compaction_factor=INVERTED", "td_max", 0.445),
    ("compaction_speed=DEPTH_FROM_SURFACE, compaction_factor=INVERTED", "e2_0", 0.708),
    ("compaction_speed=DEPTH_FROM_SURFACE, compaction_factor=INVERTED", "eff_0", 70.8),
    ("compaction_speed=DEPTH_FROM_SURFACE, compaction_factor=INVERTED", "td_zero_slip", 58.2),
    ("compaction_speed=LITERAL", "td_max", 0.147),
    ("rut_plate=CONTACT_LENGTH", "td_max", 0.295),
    ("rut_plate=CONTACT_LENGTH", "td_zero_slip", 39.1),
    ("rut_plate=CONTACT_LENGTH", "branch_end", 48.0),
    ("switch_point=MAX_STRESS", "theta_r_0", 0.282),
    ("switch_point=MAX_STRESS", "theta_n_10", -0.250),
    ("resultant_angle=ZERO", "eff_0", 57.1),
])
def test_documented_reading(report, name, key, documented):
    case = report.reading(name)
    assert within_band(key, case.value(key), documented, case.value("eq5_a")), (name, key, case.value(key))


def test_inverted_factor_has_no_end_of_the_branch_before_60_percent(report):
    case = report.reading("compaction_speed=DEPTH_FROM_SURFACE, compaction_factor=INVERTED")
    row = case.row("branch_end")
    assert row.model is None and row.bound == 60.0 and row.deviation == pytest.approx(2.5)


def test_noticeable_changes(report):
    assert report.noticeable["eccentricity_moment=LITERAL"] == ["ecc_min"]
    assert report.noticeable["resultant_angle=MOMENT_BALANCE"] == ["branch_end"]
    for name, moved in report.noticeable.items():
        for key in moved:
            change = report.changes[name][key]
            limit = (validation.report.NOTICEABLE_SLIP if validation.QUANTITY[key].slip
                     else validation.report.NOTICEABLE_RELATIVE)
            assert abs(change) > limit


def test_the_alternative_is_the_best_scoring_reading(report):
    assert report.alternative.name == "eccentricity_moment=LITERAL"
    assert report.alternative.score().total == min(c.score().total for c in report.readings)


# --- files and the command


def test_tables_are_written(report):
    path = {os.path.basename(p): p for p in report.files}
    assert sorted(path) == ["readings.csv", "readings.md", "readings_long.csv", "table.csv", "table.md"]
    with open(path["table.csv"], encoding="utf-8", newline="") as stream:
        rows = list(csv.DictReader(stream))
    assert len(rows) == len(validation.QUANTITIES)
    td_max = next(r for r in rows if r["quantity"] == "td_max")
    assert float(td_max["paper"]) == 0.127 and float(td_max["model"]) == pytest.approx(report.baseline.value("td_max"))
    assert float(td_max["deviation"]) == pytest.approx(report.baseline.row("td_max").deviation)
    with open(path["table.md"], encoding="utf-8") as stream:
        text = stream.read()
    assert "| Td_max | kN | forces | 0.127 |" in text and "Resolution (b)" in text and "## Score" in text
    with open(path["readings.md"], encoding="utf-8") as stream:
        assert "`compaction_speed=DEPTH_FROM_SURFACE`" in stream.read()
    with open(path["readings.csv"], encoding="utf-8", newline="") as stream:
        wide = list(csv.reader(stream))
    assert len(wide) == 2 + 1 + len(report.readings)  # header, paper, baseline, readings


def test_figures(tmp_path, monkeypatch, report):
    pytest.importorskip("matplotlib")
    monkeypatch.delenv("DISPLAY", raising=False)
    monkeypatch.delenv("WAYLAND_DISPLAY", raising=False)
    had_pyplot = "matplotlib.pyplot" in sys.modules
    files = figures.write_figures(report.baseline, tmp_path, report.alternative)
    assert [os.path.basename(p) for p in files] == [f"fig{k}.png" for k in range(10, 18)]
    for path in files:
        with open(path, "rb") as stream:
            data = stream.read()
        assert data[:8] == b"\x89PNG\r\n\x1a\n"
        width, height = struct.unpack(">II", data[16:24])
        assert width > 300 and height > 200
        assert b"Matplotlib" in data[:4096]  # the Agg writer's Software tag
    assert had_pyplot or "matplotlib.pyplot" not in sys.modules  # no pyplot, no GUI backend


def test_figures_use_the_papers_axes_and_one_paper_colour(tmp_path):
    pytest.importorskip("matplotlib")
    for key, axes in validation.paper.AXES.items():
        fig = figures._figure()
        ax = fig.add_subplot()
        ax.plot([0.0, 100.0], [-1e3, 1e3], "-", color="C0", label="a curve beyond the paper's axes")
        figures._finish(fig, ax, key, str(tmp_path / f"{key}.png"), key)
        assert ax.get_xlim() == axes["x"] and ax.get_ylim() == axes["y"]
    # the paper's values are drawn in a colour that no model curve uses
    assert figures.PAPER_MARKER["markeredgecolor"] == figures.PAPER_LINE["color"] == figures.PAPER_COLOR
    from matplotlib.colors import to_hex

    assert figures.PAPER_COLOR not in {to_hex(f"C{k}") for k in range(4)}


def test_curves_stop_at_the_end_of_the_branch(report):
    slip, field = figures._branch(report.baseline)
    assert slip.max() <= 100 * report.baseline.branch_end and len(field("td")) == len(slip)


def test_cli_validate(tmp_path):
    out = tmp_path / "v"
    assert cli.main(["validate", "--output", str(out), "--no-readings", "--no-grid", "--no-figures",
                     "--speed", "energy-consistent"]) == 0
    text = (out / "table.md").read_text(encoding="utf-8")
    assert "speed=energy-consistent, Rω = 27.02 cm/s" in text
    assert not (out / "readings.md").exists() and not (out / "fig10.png").exists()
    assert not (out / "ranking.md").exists()


def test_validate_bad_arguments(capsys):
    assert cli.main(["validate", "--speed", "fast"]) == 2
    assert "invalid choice" in capsys.readouterr().err


def test_run_accepts_a_speed_in_m_per_s(tmp_path):
    r = validation.run(tmp_path, peripheral_speed=0.0707, readings=False, grid=False, figures=False)
    assert r.baseline.name == "default" and math.isclose(r.baseline.peripheral_speed, 0.0707)
    with pytest.raises(ValueError):
        validation.run(tmp_path, peripheral_speed="fast")


# --- the committed outputs (docs/validation/, regenerated by `terrawheel validate --output docs/validation`)

COMMITTED = os.path.join(os.path.dirname(__file__), os.pardir, os.pardir, "docs", "validation")
NUMBER = r"-?\d+(?:\.\d+)?(?:e[-+]?\d+)?"


def same_numbers(committed, fresh, relative):
    """Equal text with equal numbers: within `relative` (CSV, every digit written) or, with relative=None, within
    one unit of the committed number's last printed digit (Markdown)."""
    import re

    parts = re.split(f"({NUMBER})", committed), re.split(f"({NUMBER})", fresh)
    assert len(parts[0]) == len(parts[1]) and parts[0][::2] == parts[1][::2]
    for a, b in zip(parts[0][1::2], parts[1][1::2]):
        if relative is None:
            digits = len(a.split("e")[0].partition(".")[2])
            scale = 10.0 ** float(a.split("e")[1]) if "e" in a else 1.0
            assert abs(float(a) - float(b)) <= 1.01 * 10.0 ** -digits * scale, (a, b)
        else:
            assert float(a) == pytest.approx(float(b), rel=relative, abs=1e-12), (a, b)


@pytest.mark.parametrize("name", ["table.md", "table.csv", "readings.md", "readings.csv", "readings_long.csv"])
def test_the_committed_tables_are_those_of_a_fresh_run(report, name):
    """The tables of the defaults, of the other speed and of the one-at-a-time readings: what this module's fixture
    solves (the grid of ranking.* takes minutes: its best reading is checked below)."""
    fresh = {os.path.basename(p): p for p in report.files}[name]
    with open(os.path.join(COMMITTED, name), encoding="utf-8") as a, open(fresh, encoding="utf-8") as b:
        same_numbers(a.read(), b.read(), 1e-6 if name.endswith(".csv") else None)


def test_the_committed_ranking_starts_with_the_defaults_of_a_fresh_run(report):
    with open(os.path.join(COMMITTED, "ranking.csv"), encoding="utf-8", newline="") as stream:
        best = next(csv.DictReader(stream))
    score = report.baseline.score()
    assert best["reading"] == report.baseline.name and int(best["reproduced"]) == score.reproduced
    assert float(best["score"]) == pytest.approx(score.total, abs=6e-4)
    for q in validation.QUANTITIES:
        value = report.baseline.value(q.key)
        if value is not None and best.get(q.key):
            assert float(best[q.key]) == pytest.approx(value, rel=1e-5), q.key


def test_td_falls_rapidly_between_its_peak_and_its_root(report):
    for case in (report.baseline, report.other_speed):
        fall = 100 * validation.cases.td_fall_onset(case.sweep, case.branch_end)
        assert case.value("td_max_slip") < fall < case.value("td_zero_slip") < 100 * case.branch_end
    assert 100 * validation.cases.td_fall_onset(report.baseline.sweep, report.baseline.branch_end) == \
        pytest.approx(37.5, abs=0.05)  # docs/validation.md


def test_the_readme_states_the_numbers_of_this_table():
    """The README's fidelity paragraph quotes the numbers tested above (so they change together)."""
    readme = (pathlib.Path(__file__).parents[2] / "README.md").read_text(encoding="utf-8")
    text = " ".join(readme.split())
    for quoted in ("8 of the paper's 23 legible numbers", f"θN {DOCUMENTED['theta_n_10']:.3f} rad against 0.300",
                   f"({DOCUMENTED['slip_opt']:.1f} % against 10 %)", f"{DOCUMENTED['eff_0']:.1f} % against 68.1 %",
                   "E2 at rest +21 %", "E4max −14 %", "the minimum entry angle (−11 %) and eccentricity (−16 %)",
                   "(158.6 kPa against 156.2)", "(θN/θf 0.443 against 0.450)", "(53.6 % against ≈ 55 %)"):
        assert quoted in text, quoted
