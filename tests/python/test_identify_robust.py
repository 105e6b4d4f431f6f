# SPDX-License-Identifier: MIT
"""Calibration that survives measured data: the wheel's own sinkage as an output and a target, bounds and
multi-start, a fit pinned on a branch end reported as such (never with intervals), no exception that loses the
report, constants flagged whose interval spans more than a decade, the wheel of a calibration carried into the
uncertainty bands, and the plate fits' error models, turning depths, near-zero readings and messages."""

import json
import math
import warnings

import numpy as np
import pytest

import terrawheel as tw
from terrawheel import cli, identify
from terrawheel.identify import BranchEndWarning, IdentificationError, NotIdentifiableWarning, synthetic
from terrawheel.identify import wheel as wheel_fit
from terrawheel.identify.models import Muro

SLIPS = (0.05, 0.1, 0.15, 0.2, 0.25)


@pytest.fixture(scope="module")
def paper():
    return tw.presets.muro1993()


def shifted(terrain, factor, names):
    return tw.Terrain(**{**terrain.to_dict(), **{n: getattr(terrain, n) * factor for n in names}})


# --- the wheel's own sinkage ------------------------------------------------------------------------------------

def test_wheel_sinkage_is_s0_plus_slip_sinkage_on_every_result(paper):
    wheel, terrain = paper
    result = tw.Solver(wheel, terrain).solve(0.2)
    assert result.wheel_sinkage == pytest.approx(result.s0 + result.ss, rel=1e-14)
    assert result.wheel_sinkage == pytest.approx(result.s + result.u0, rel=1e-12)  # s = s0 - u0 + s_s (eq. 30)
    assert result.wheel_sinkage == pytest.approx(wheel.radius * (1 - math.cos(result.theta_f)) + result.ss, rel=1e-12)
    sweep = tw.Solver(wheel, terrain).sweep([0.0, 0.1, 0.3])
    np.testing.assert_allclose(sweep.wheel_sinkage, sweep.s0 + sweep.ss, rtol=1e-14)
    assert "wheel_sinkage" in {f.name for f in tw.result_fields}


def test_wheel_sinkage_derivative_is_exact(paper):
    """d(s0 + s_s)/d constant = R sin(theta_f) d theta_f + d s_s, against central differences of the solves."""
    wheel, terrain = paper
    slips = np.array([0.05, 0.2, 0.4])
    sweep = tw.Solver(wheel, terrain).sweep(slips, sensitivities=tw.Sensitivities.ALL)
    for name in ("tan_phi", "c0", "kphi1"):
        exact = Muro(wheel, terrain).derivative(sweep, "wheel_sinkage", name)
        h = 1e-6 * getattr(terrain, name)
        up = tw.Solver(wheel, shifted(terrain, 1 + 1e-6, (name,))).sweep(slips).wheel_sinkage
        down = tw.Solver(wheel, shifted(terrain, 1 - 1e-6, (name,))).sweep(slips).wheel_sinkage
        np.testing.assert_allclose(exact, (up - down) / (2 * h), rtol=2e-5, err_msg=name)


def test_wheel_sinkage_is_a_calibration_target(paper):
    wheel, terrain = paper
    data = synthetic.wheel_test(wheel, terrain, SLIPS, loads=(1200.0, 1520.0),
                                sigmas={"td": 2.0, "wheel_sinkage": 2e-4}, rng=np.random.default_rng(3))
    assert "wheel sinkage [m]" in data
    fit = identify.calibrate(wheel, shifted(terrain, 1.2, ("tan_phi", "c0")), data, ("tan_phi", "c0"))
    assert fit.outputs == ("td", "wheel_sinkage") and fit.identifiable
    for name, (lo, hi) in fit.intervals(0.997).items():
        assert lo < getattr(terrain, name) < hi, name


# --- bounds and starts ------------------------------------------------------------------------------------------

def test_every_constant_has_plausible_bounds_that_hold_the_paper_soil(paper):
    _, terrain = paper
    assert set(wheel_fit.BOUNDS) == set(wheel_fit.CONSTANTS)
    for name, (lo, hi) in wheel_fit.BOUNDS.items():
        value = getattr(terrain, name)
        assert value == 0.0 or lo < value < hi, name  # ca = 0 in Table 1: fitted from a positive start


def test_bounds_hold_and_a_constant_on_its_bound_is_flagged(paper):
    wheel, terrain = paper
    data = synthetic.wheel_test(wheel, terrain, SLIPS, sigmas={"td": 2.0}, rng=np.random.default_rng(4))
    with pytest.raises(IdentificationError, match=r"tan_phi = .* outside its bounds \[0.1, 0.3\]"):
        identify.calibrate(wheel, terrain, data, ("tan_phi",), bounds={"tan_phi": (0.1, 0.3)})
    upper = 0.97 * terrain.tan_phi
    with pytest.warns(NotIdentifiableWarning, match="tan_phi: on its upper bound"):
        fit = identify.calibrate(wheel, shifted(terrain, 0.8, ("tan_phi",)), data, ("tan_phi",),
                                 bounds={"tan_phi": (0.05, upper)})
    assert fit["tan_phi"] == pytest.approx(upper, rel=1e-9)
    assert "upper bound" in fit.flags["tan_phi"] and not fit.identifiable
    with pytest.raises(IdentificationError, match=r"bounds: 'a' is not a fitted constant"):
        identify.calibrate(wheel, terrain, data, ("tan_phi",), bounds={"a": (1.0, 2.0)})


def test_multi_start_records_every_start_and_keeps_the_best(paper):
    wheel, terrain = paper
    data = synthetic.wheel_test(wheel, terrain, SLIPS, sigmas={"td": 2.0}, rng=np.random.default_rng(5))
    fit = identify.calibrate(wheel, shifted(terrain, 1.3, ("tan_phi", "a")), data, ("tan_phi", "a"), starts=3, seed=1)
    assert len(fit.start_costs) == 3
    finite = [c for c in fit.start_costs if math.isfinite(c)]
    assert fit.cost == pytest.approx(min(finite), rel=1e-9)
    assert "3 starts" in fit.summary()
    with pytest.raises(IdentificationError, match=r"starts = 0 is invalid"):
        identify.calibrate(wheel, terrain, data, ("tan_phi",), starts=0)


# --- what the data do not determine -----------------------------------------------------------------------------

@pytest.fixture(scope="module")
def at_the_fold(paper):
    """Td and s of the paper's case up to 2e-4 short of the end of its branch: the last slip pins the end."""
    wheel, terrain = paper
    end = tw.Solver(wheel, terrain).try_solve(0.7).last_solved_slip
    slips = (0.1, 0.2, 0.3, 0.4, end - 2e-4)
    return end, synthetic.wheel_test(wheel, terrain, slips, sigmas={"td": 2.0, "s": 2e-4},
                                     rng=np.random.default_rng(6))


def test_a_fit_at_a_branch_end_is_reported_as_such_without_intervals(paper, at_the_fold):
    wheel, terrain = paper
    end, data = at_the_fold
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        fit = identify.calibrate(wheel, terrain, data, ("tan_phi", "c0"))
    messages = [str(w.message) for w in caught if issubclass(w.category, NotIdentifiableWarning)]
    assert any(issubclass(w.category, BranchEndWarning) for w in caught)
    assert any("pins the end of its branch" in m and "data row 5" in m for m in messages)
    assert not any("not determine" in m and "separately" in m for m in messages)  # the fold, not the pair
    assert fit.pinned and not fit.identifiable
    (pin,) = fit.branch_ends
    assert pin.row == 4 and pin.end_slip == pytest.approx(end, abs=1e-3) and pin.status in ("fold", "traction limit")
    assert all(v == (0.0, math.inf) for v in fit.intervals().values())
    document = json.loads(json.dumps(fit.to_dict(), allow_nan=False))  # strict JSON
    assert document["calibration"]["branch_ends"][0]["row"] == 4
    assert document["covariance"][0][0] is None or all(v is None for v in
                                                        document["calibration"]["intervals_95"]["c0"][1:])
    assert "pins the end of its branch" in fit.summary()


def test_intervals_never_overflow_and_an_undetermined_constant_is_marked(paper):
    wheel, terrain = paper
    fit = identify.calibrate(wheel, terrain, synthetic.wheel_test(wheel, terrain, SLIPS, sigmas={"td": 2.0},
                                                                   rng=np.random.default_rng(7)), ("tan_phi",))
    fit.log_covariance = np.array([[1e6]])  # a log standard error of 1000: exp(1960) overflows
    assert fit.intervals()["tan_phi"] == (0.0, math.inf)
    json.dumps(fit.to_dict(), allow_nan=False)
    fit.log_covariance = np.array([[math.inf]])
    assert fit.intervals()["tan_phi"] == (0.0, math.inf)
    assert "tan_phi" in fit.summary()


def test_a_constant_known_to_worse_than_a_decade_is_flagged_at_a_small_condition_number(paper):
    """An adhesion of 1 kPa under Td errors of 20 N: one constant (condition number 1), an interval of a factor 28."""
    wheel, terrain = paper
    sticky = tw.Terrain(**{**terrain.to_dict(), "ca": 1000.0})
    data = synthetic.wheel_test(wheel, sticky, SLIPS, sigmas={"td": 20.0}, rng=np.random.default_rng(9))
    with pytest.warns(NotIdentifiableWarning, match=r"ca: 95 % interval spans a factor"):
        fit = identify.calibrate(wheel, sticky, data, ("ca",))
    assert fit.condition_number == pytest.approx(1.0)
    lo, hi = fit.intervals()["ca"]
    assert lo < 1000.0 < hi and hi / lo > 10 and "more than a decade" in fit.flags["ca"] and not fit.identifiable


def test_a_start_past_the_branch_end_names_the_row_and_the_end(paper, at_the_fold):
    wheel, terrain = paper
    _, data = at_the_fold
    weaker = shifted(terrain, 0.8, ("tan_phi",))
    with pytest.raises(IdentificationError, match=r"data row 5: no equilibrium on the starting terrain at slip .*: "
                                                  r"its branch ends \((fold|traction limit)\) at slip 0\.\d+"):
        identify.calibrate(wheel, weaker, data, ("tan_phi",))


# --- the command line: the report survives, the wheel is carried -------------------------------------------------

def test_calibrate_at_a_fold_writes_its_report_and_uncertainty_refuses_it(tmp_path, paper, at_the_fold, capsys):
    _, data = at_the_fold
    path = tmp_path / "tests.csv"
    synthetic.write_csv(path, data)
    out, report = tmp_path / "fitted.toml", tmp_path / "fit.json"
    status = cli.main(["calibrate", str(path), "--fit", "tan_phi,c0", "-o", str(out), "--report", str(report)])
    captured = capsys.readouterr()
    assert status == 0, captured.err
    assert "pins the end of its branch" in captured.err and "the paper's wheel" in captured.err
    assert out.exists() and report.exists()
    assert json.loads(report.read_text())["calibration"]["branch_ends"]
    status = cli.main(["uncertainty", "--fit", str(report), "--draws", "10"])
    assert status == 2 and "did not determine the covariance" in capsys.readouterr().err


def test_the_wheel_of_a_calibration_is_recorded_and_used_by_uncertainty(tmp_path, paper, capsys):
    wheel, terrain = paper
    tested = tw.Wheel(radius=0.20, width=0.12, load=1200.0, peripheral_speed=wheel.peripheral_speed)
    data = synthetic.wheel_test(tested, terrain, SLIPS, sigmas={"td": 2.0, "s": 2e-4}, rng=np.random.default_rng(9))
    path = tmp_path / "tests.csv"
    synthetic.write_csv(path, data)
    out, report = tmp_path / "fitted.toml", tmp_path / "fit.json"
    status = cli.main(["calibrate", str(path), "--fit", "tan_phi,a", "--radius", "0.20", "--width", "0.12",
                       "-o", str(out), "--report", str(report)])
    assert status == 0
    err = capsys.readouterr().err
    assert "radius 0.2 m, width 0.12 m (the paper's wheel completed by --radius and --width" in err
    read_wheel, read_terrain = tw.load_parameters(out)
    assert read_wheel.radius == 0.20 and read_wheel.width == 0.12  # the [wheel] table is kept
    assert read_wheel.load == 1200.0  # one load in the data: the wheel's (the paper's is 1520 N)
    assert json.loads(report.read_text())["calibration"]["wheel"]["radius"] == 0.20
    bands = tmp_path / "bands.json"
    status = cli.main(["uncertainty", "--fit", str(report), "--method", "linearised", "--slip-min", "0.1",
                       "--slip-max", "0.1", "--json", str(bands), "--radius", "0.16"])
    err = capsys.readouterr().err
    assert status == 0 and "--radius ignored" in err and "radius 0.2 m, width 0.12 m" in err
    td = json.loads(bands.read_text())["bands"][0]["points"][0]["td_nominal"]
    assert td == pytest.approx(tw.Solver(tested, read_terrain).solve(0.1).td, rel=1e-9)
    assert abs(td - tw.Solver(wheel, read_terrain).solve(0.1).td) > 5.0  # not the paper's wheel


# --- cross-validation -------------------------------------------------------------------------------------------

def test_interpolation_is_exact_on_linear_data_and_extrapolates():
    table = identify.load_wheel_data(slip=np.array([0.1, 0.2, 0.3, 0.4]), load=np.full(4, 100.0),
                                     td=np.array([1.0, 2.0, 3.0, 4.0]))
    from terrawheel.identify.crossval import interpolate

    np.testing.assert_allclose(interpolate(table, [0, 2, 3], [1], "td"), [2.0])
    np.testing.assert_allclose(interpolate(table, [0, 1, 2], [3], "td"), [4.0])  # beyond the last: linear
    np.testing.assert_allclose(interpolate(table, [1, 2, 3], [0], "td"), [1.0])
    assert math.isnan(interpolate(identify.load_wheel_data(slip=[0.1, 0.2], load=[1.0, 2.0], td=[1.0, 2.0]),
                                  [0], [1], "td")[0])  # no training row of that load


def test_folds_partition_the_slips():
    from terrawheel.identify.crossval import folds_of

    slips = np.array([0.0, 0.0011, 0.1, 0.2, 0.3, 0.3, 0.5])  # 0 and 0.0011: repeated trials of one slip
    name, folds, group, means = folds_of(slips)
    assert name == "leave-one-slip-out" and len(folds) == 5 and group[0] == group[1]
    _, folds, _, _ = folds_of(slips, "k-fold", k=2, seed=3)
    assert sorted(g for f in folds for g in f) == list(range(5))
    _, folds, _, _ = folds_of(slips, [[0.1, 0.5]])
    assert [means[g] for g in folds[0]] == pytest.approx([0.1, 0.5])
    with pytest.raises(IdentificationError, match="every held-out slip must be a slip of the data"):
        folds_of(slips, [[0.15]])


def test_cross_validation_ranks_the_true_model_above_interpolation(paper):
    wheel, terrain = paper
    data = synthetic.wheel_test(wheel, terrain, (0.02, 0.06, 0.12, 0.2, 0.3), sigmas={"td": 2.0, "s": 2e-4},
                                rng=np.random.default_rng(10))
    models = identify.muro_readings(shifted(terrain, 1.2, ("tan_phi", "c0")), ("tan_phi", "c0"),
                                    {"defaults": tw.ModelOptions()})
    cv = identify.cross_validate(wheel, data, models)
    assert len(cv.folds) == 5 and cv.outputs == ("td", "s")
    model, baseline = cv.scores["defaults"], cv.scores["interpolation"]
    assert model.failures == 0 and model.errors.size == baseline.errors.size == 10
    assert model.sum_of_squares < 0.5 * baseline.sum_of_squares
    assert model.sum_of_squares < 3 * 10  # about chi^2 with 10 values
    assert [name for name, _ in identify.rank_models(cv)] == ["defaults", "interpolation"]
    assert "| defaults |" in cv.table()
    json.dumps(cv.to_dict(), allow_nan=False)


# --- plate fits -------------------------------------------------------------------------------------------------

LOAM = tw.units.terrain_from_paper(tw.Terrain(
    kc1=8.0, kphi1=7.5, n1=0.95, kc2=30.0, kphi2=55.0, n2=0.62, lam=0.35, kappa=0.9, v0=0.05,
    ca=1.5, tan_phi=0.62, a=1.1, c0=2e-4, c1=1.6, c2=0.9))


def _proportional(table, key, rel, rng):
    out = dict(table)
    y = np.asarray(table[key])
    out[key] = y * (1 + rel * rng.standard_normal(y.size))
    return out


def test_plate_fit_with_a_proportional_error_model():
    rng = np.random.default_rng(12)
    clean = synthetic.plate_test(LOAM, noise=0.0, rng=rng)
    noisy = _proportional(clean, "pressure [Pa]", 0.02, rng)
    fit = identify.fit_plate(noisy, error_model="proportional")
    assert fit.extras["error_model"] == "proportional"
    for name in ("kc1", "kphi1", "n1"):
        lo, hi = fit.intervals(0.997)[name]
        assert lo < getattr(LOAM, name) < hi, name
    sigma = dict(noisy, **{"sigma pressure [Pa]": np.maximum(np.abs(noisy["pressure [Pa]"]),
                                                               0.02 * np.abs(noisy["pressure [Pa]"]).max())})
    same = identify.fit_plate(sigma)  # the same weights as a column
    np.testing.assert_allclose(same.values, fit.values, rtol=1e-6)
    with pytest.raises(IdentificationError, match="plate: a 'sigma pressure' column and error_model"):
        identify.fit_plate(sigma, error_model="proportional")
    with pytest.raises(IdentificationError, match="plate: error_model = 'relative' is invalid"):
        identify.fit_plate(noisy, error_model="relative")


def test_unloading_branch_with_its_turning_depth_given():
    table = synthetic.plate_test(LOAM, noise=0.0, rng=np.random.default_rng(13))
    full = identify.fit_plate(table)
    z, curve = np.asarray(table["sinkage [m]"]), np.asarray(table["curve"])
    keep = np.ones(z.size, dtype=bool)
    turning = np.zeros(z.size)
    for c in np.unique(curve):
        rows = np.flatnonzero(curve == c)
        top = rows[np.argmax(z[rows])]
        keep[top] = False  # the reading at the turning point is missing
        turning[rows] = z[top]
    cut = {k: (np.asarray(v)[keep] if np.ndim(v) else v) for k, v in table.items()}
    cut["turning sinkage [m]"] = turning[keep]
    fit = identify.fit_plate(cut)
    np.testing.assert_allclose(fit.values, full.values, rtol=1e-6)
    np.testing.assert_allclose(fit.extras["turning_sinkage"], full.extras["turning_sinkage"])
    deeper = dict(cut, **{"turning sinkage [m]": turning[keep] * 0.9})
    with pytest.raises(IdentificationError, match=r"plate: .* is deeper than the curve's turning sinkage"):
        identify.fit_plate(deeper)


def test_slip_sinkage_readings_slightly_below_zero_are_measurements():
    table = synthetic.slip_sinkage_test(LOAM, rng=np.random.default_rng(14))
    s = np.asarray(table["sinkage [m]"]).copy()
    small = np.argmin(s)
    s[small] = -0.01 * s.max()
    fit = identify.fit_slip_sinkage(dict(table, **{"sinkage [m]": s}))
    assert fit.residuals.size == s.size
    s[small] = -0.2 * s.max()
    with pytest.raises(IdentificationError, match=r"slip-sinkage: .*negative sinkage: .* deeper below zero than 5%"):
        identify.fit_slip_sinkage(dict(table, **{"sinkage [m]": s}))


def test_messages_name_the_test_and_its_own_columns():
    table = synthetic.plate_test(LOAM, rng=np.random.default_rng(15))
    with pytest.raises(IdentificationError) as error:
        identify.fit_plate(dict(table, **{"td [N]": np.zeros(len(table["curve"]))}))
    message = str(error.value)
    assert message.startswith("plate: ") and "unknown column 'td [N]'" in message
    assert "slip" not in message and "sigma td" not in message and "plate width" in message
    with pytest.raises(IdentificationError, match=r"^traction: .*no column 'normal stress'"):
        identify.fit_traction({"displacement [m]": [0.0, 0.01], "shear stress [Pa]": [0.0, 1.0]})


# --- validation on published single-wheel tests (docs/validation-real.md) ----------------------------------------

def test_real_data_table_regenerates_and_shows_which_output_muro_cannot_follow():
    """The fast version of docs/validation-real.md: the CMU smooth wheel, calibrated on slips 0, 0.5 and 0.9,
    predicts 0.23 and 0.75. Muro's model fitted to Td alone predicts the held-out Td better than interpolation;
    the wheel's sinkage, which grows with slip in the data, it cannot follow."""
    import pathlib

    from terrawheel.identify import validation_real

    directory = pathlib.Path(__file__).resolve().parents[2] / "docs" / "validation-real"
    table = validation_real.run(str(directory), fast=True)
    rows = {line.split("|")[1].strip(): [c.strip() for c in line.split("|")[2:-1]]
            for line in table.splitlines() if line.startswith("| ") and not line.startswith("| model")}
    td, sinkage, failures = 0, 1, 3  # columns: td, wheel_sinkage, total, failures
    value = {name: [math.nan if c == "-" else float(c) for c in cells] for name, cells in rows.items()}
    assert value["Muro, defaults, td only"][td] < value["interpolation"][td]
    assert value["Muro, defaults"][sinkage] > 10 * value["interpolation"][sinkage]
    assert all(v[failures] == 0 for v in value.values())
    assert value["Wong-Reece"][sinkage] < value["Muro, defaults"][sinkage]  # Wong-Reece follows its rise better


def test_fit_command_takes_the_error_model(tmp_path):
    rng = np.random.default_rng(16)
    table = _proportional(synthetic.traction_test(LOAM, noise=0.0, rng=rng), "shear stress [Pa]", 0.02, rng)
    path = tmp_path / "traction.csv"
    synthetic.write_csv(path, table)
    base, out = tmp_path / "base.toml", tmp_path / "soil.toml"
    tw.save_parameters(base, terrain=LOAM)
    assert cli.main(["fit", "traction", str(path), "--base", str(base), "-o", str(out),
                     "--error-model", "proportional"]) == 0
    expected = identify.fit_traction(str(path), error_model="proportional")
    assert tw.load_terrain(out).tan_phi == pytest.approx(expected["tan_phi"], rel=1e-6)
    assert expected["tan_phi"] != pytest.approx(identify.fit_traction(str(path))["tan_phi"], rel=1e-6)


# --- the Wong-Reece model in the calibration and the cross-validation -------------------------------------------

@pytest.fixture(scope="module")
def wong_reece_tests():
    wheel = tw.Wheel(load=80.0, radius=0.157, width=0.165, peripheral_speed=0.05)
    soil = tw.soils.get("dry_sand").soil
    slips = np.array([0.05, 0.1, 0.2, 0.3, 0.4, 0.5])
    truth = tw.WongReece(wheel, soil).solve_batch(slips, np.full(slips.size, 80.0))
    rng = np.random.default_rng(17)
    data = {"slip [-]": slips, "load [N]": np.full(slips.size, 80.0), "td [N]": truth.td + rng.normal(0, 0.5, 6),
            "wheel sinkage [m]": truth.wheel_sinkage + rng.normal(0, 2e-4, 6), "sigma td [N]": 0.5,
            "sigma wheel sinkage [m]": 2e-4}
    start = tw.WongReece(wheel, tw.BekkerSoil(**{**soil.to_dict(), "kphi": 1.3 * soil.kphi,
                                                    "friction_angle": 0.9 * soil.friction_angle}))
    return wheel, soil, data, start


def test_wong_reece_constants_and_c1_are_recovered_by_the_calibration(wong_reece_tests):
    wheel, soil, data, start = wong_reece_tests
    fit = identify.calibrate(wheel, start, data, ("kphi", "friction_angle", "c1"))
    assert fit.kind == "wong-reece" and fit.identifiable and isinstance(fit.terrain, tw.BekkerSoil)
    truth = {"kphi": soil.kphi, "friction_angle": soil.friction_angle, "c1": 0.43}
    for name, (lo, hi) in fit.intervals(0.997).items():
        assert lo < truth[name] < hi, name
    assert fit.model.options.c1 == pytest.approx(fit["c1"])
    document = json.loads(json.dumps(fit.to_dict(), allow_nan=False))
    assert document["model"] == "wong-reece" and document["names"][-2:] == ["c1", "c2"]
    with pytest.raises(IdentificationError, match=r"'tan_phi' is not a constant of the wong-reece model"):
        identify.calibrate(wheel, start, data, ("tan_phi",))


def test_wong_reece_is_a_candidate_of_the_cross_validation_and_of_the_uncertainty_command(wong_reece_tests, tmp_path):
    wheel, _, data, start = wong_reece_tests
    cv = identify.cross_validate(wheel, data, [identify.Candidate("wong-reece", start, ("kphi", "friction_angle"))],
                                 scheme="k-fold", k=3, seed=2)
    assert len(cv.folds) == 3 and cv.scores["wong-reece"].failures == 0
    assert identify.rank_models(cv)[0][0] == "wong-reece"  # the model of the data beats interpolation
    fit = identify.calibrate(wheel, start, data, ("kphi", "c1"))
    report = tmp_path / "fit.json"
    report.write_text(json.dumps(fit.to_dict()))
    bands = tmp_path / "bands.json"
    assert cli.main(["uncertainty", "--fit", str(report), "--method", "linearised", "--slip-min", "0.2",
                     "--slip-max", "0.2", "--json", str(bands)]) == 0
    point = json.loads(bands.read_text())["bands"][0]["points"][0]
    assert point["td_nominal"] == pytest.approx(fit.model.solve(0.2).td, rel=1e-9)  # its soil, c1 and wheel
    assert point["wheel_sinkage_std"] > 0 and "efficiency_nominal" not in point


def test_uncertainty_bands_of_a_wong_reece_calibration(wong_reece_tests):
    """The linearised bands of a Wong-Reece calibration agree with Monte Carlo draws of its covariance."""
    from terrawheel import uncertainty

    wheel, _, data, start = wong_reece_tests
    fit = identify.calibrate(wheel, start, data, ("kphi", "friction_angle"))
    model, slips = fit.model, np.array([0.1, 0.3])
    linear = uncertainty.linearised(model, fit.covariance, slips, names=fit.names)
    mc = uncertainty.monte_carlo(model, fit.covariance, slips, names=fit.names, draws=400, seed=3)
    assert linear.outputs == ("td", "qd", "wheel_sinkage") and mc.converged.min() == 400
    for out in linear.outputs:
        assert np.all(linear.std[out] > 0)
        np.testing.assert_allclose(mc.std[out], linear.std[out], rtol=0.2, err_msg=out)  # 400 draws: 3.5 % se
        np.testing.assert_allclose(mc.mean[out], linear.nominal[out], atol=4 * linear.std[out].max() / 20)


def test_the_proportional_error_model_gives_intervals_of_the_right_width():
    """2 % proportional errors of the pressure and the shear stress: weighted equally, the z-scores of kc1, kphi1
    and tan phi spread wider than 1 (the intervals are too narrow); with the proportional model, about 1 (pooled
    root-mean-square z over 30 seeded repetitions of short tests)."""
    rng = np.random.default_rng(18)
    z = {"constant": [], "proportional": []}
    for _ in range(30):
        for make, key, names, fit in ((lambda r: synthetic.plate_test(LOAM, widths=(0.05, 0.2), depths=(0.05,),
                                                                      points=10, noise=0.0, rng=r),
                                       "pressure [Pa]", ("kc1", "kphi1"), identify.fit_plate),
                                      (lambda r: synthetic.traction_test(LOAM, points=12, noise=0.0, rng=r),
                                       "shear stress [Pa]", ("tan_phi",), identify.fit_traction)):
            noisy = _proportional(make(rng), key, 0.02, rng)
            for model in z:
                result = fit(noisy, error_model=model)
                z[model] += [(result[n] - getattr(LOAM, n)) / result.standard_errors[n] for n in names]
    rms = {model: float(np.sqrt(np.mean(np.square(v)))) for model, v in z.items()}
    assert 0.8 < rms["proportional"] < 1.2, rms
    assert rms["constant"] > 1.25 * rms["proportional"], rms
