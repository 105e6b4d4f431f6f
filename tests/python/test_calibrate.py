# SPDX-License-Identifier: MIT
"""Wheel-level calibration: chosen terrain constants recovered from synthetic wheel tests within the reported
intervals, the covariance, the warning of a set the data cannot determine, the ranking of readings, and the
command line (terrawheel calibrate, terrawheel uncertainty)."""

import json
import math
import warnings

import numpy as np
import pytest

import terrawheel as tw
from terrawheel import cli, identify
from terrawheel.identify import synthetic

FIT = ("tan_phi", "a", "c0")
SLIPS = (0.02, 0.05, 0.08, 0.12, 0.16, 0.2, 0.25)


@pytest.fixture(scope="module")
def truth():
    return tw.presets.muro1993()


@pytest.fixture(scope="module")
def data(truth):
    wheel, terrain = truth
    return synthetic.wheel_test(wheel, terrain, SLIPS, loads=(1200.0, 1520.0, 1900.0),
                                sigmas={"td": 2.0, "s": 2e-4}, rng=np.random.default_rng(11))


def shifted(terrain, factor=1.25, names=FIT):
    """The terrain with the constants `names` wrong by `factor`: the start of a calibration."""
    return tw.Terrain(**{**terrain.to_dict(), **{n: getattr(terrain, n) * factor for n in names}})


@pytest.fixture(scope="module")
def calibration(truth, data):
    wheel, terrain = truth
    return identify.calibrate(wheel, shifted(terrain), data, FIT)


def test_constants_recovered_within_their_intervals(truth, calibration):
    _, terrain = truth
    assert calibration.identifiable and calibration.sigmas_given
    intervals = calibration.intervals(0.997)
    for name in FIT:
        lo, hi = intervals[name]
        assert lo < getattr(terrain, name) < hi, (name, lo, getattr(terrain, name), hi)
        # and the interval is informative: a few per cent wide at most
        assert hi / lo < 1.2, name
    assert 0.6 < calibration.residual_std < 1.5  # the sigmas of the data are the errors
    assert calibration.dof == calibration.residuals.size - len(FIT)
    assert calibration.terrain.kphi1 == terrain.kphi1  # constants not fitted are the base's


def test_covariance_is_that_of_the_logarithms_scaled(calibration):
    cov, log_cov, x = calibration.covariance, calibration.log_covariance, calibration.values
    np.testing.assert_allclose(cov, log_cov * np.outer(x, x))
    assert np.allclose(np.diag(calibration.correlation), 1.0)
    assert np.all(np.abs(calibration.correlation) <= 1.0 + 1e-12)
    full = calibration.terrain_covariance()
    k = list(tw.Terrain.fields).index("tan_phi")
    assert full[k, k] == pytest.approx(calibration.standard_errors["tan_phi"] ** 2)
    assert json.loads(json.dumps(calibration.to_dict()))["fitted"] == list(FIT)


def test_without_sigmas_the_errors_come_from_the_residuals(truth, data):
    wheel, terrain = truth
    only_td = {k: v for k, v in data.items() if k in ("slip [-]", "load [N]", "td [N]")}
    fit = identify.calibrate(wheel, shifted(terrain, 1.1, ("tan_phi", "a")), only_td, ("tan_phi", "a"))
    assert not fit.sigmas_given
    assert fit.residual_std == pytest.approx(2.0, rel=0.35)  # the residuals estimate sigma_td in N
    lo, hi = fit.intervals(0.997)["tan_phi"]
    assert lo < terrain.tan_phi < hi


def test_a_set_the_data_cannot_determine_is_warned(truth):
    wheel, terrain = truth
    # one operating point measured five times: one number for two constants
    data = synthetic.wheel_test(wheel, terrain, [0.1] * 5, sigmas={"td": 2.0}, rng=np.random.default_rng(2))
    with pytest.warns(identify.NotIdentifiableWarning, match="do not determine"):
        fit = identify.calibrate(wheel, terrain, data, ("tan_phi", "a"))
    assert not fit.identifiable and fit.condition_number > identify.wheel.CONDITION_LIMIT


def test_bad_requests_are_clear(truth, data):
    wheel, terrain = truth
    with pytest.raises(identify.IdentificationError, match="'tanphi' is not a terrain constant"):
        identify.calibrate(wheel, terrain, data, ("tanphi",))
    with pytest.raises(identify.IdentificationError, match="ca = 0 is invalid as a starting value"):
        identify.calibrate(wheel, terrain, data, ("ca",))
    two = {k: v for k, v in data.items() if not k.startswith("sigma")}
    with pytest.raises(identify.IdentificationError, match="need their sigmas"):
        identify.calibrate(wheel, terrain, two, ("tan_phi",))
    with pytest.raises(identify.IdentificationError, match="no measured output"):
        identify.load_wheel_data({"slip [-]": [0.1, 0.2], "load [N]": [1e3, 1e3]})
    with pytest.raises(identify.IdentificationError, match=r"unknown unit 'lb'"):
        identify.load_wheel_data({"slip [-]": [0.1], "load [lb]": [1e3], "td [N]": [1.0]})


def test_readings_ranked_by_the_cost_they_reach(truth, data):
    wheel, terrain = truth
    readings = {"default": tw.ModelOptions(),
                "switch at the bottom": tw.ModelOptions(switch_point=tw.SwitchPoint.BOTTOM_DEAD_CENTRE)}
    ranked = identify.rank_readings(wheel, shifted(terrain, 1.1), data, FIT, readings)
    assert [r.name for r in ranked] == ["default", "switch at the bottom"]  # the data were made with the default
    assert ranked[1].cost is None or ranked[0].cost < ranked[1].cost


def test_command_line_calibrate_then_uncertainty(tmp_path, truth, data, capsys):
    wheel, terrain = truth
    synthetic.write_csv(tmp_path / "wheel.csv", data, {"load": "kN", "s": "mm"}, notes=["SYNTHETIC DATA"])
    tw.save_parameters(tmp_path / "base.toml", terrain=shifted(terrain), units="si")
    code = cli.main(["calibrate", str(tmp_path / "wheel.csv"), "--terrain", str(tmp_path / "base.toml"),
                     "--fit", ",".join(FIT), "-o", str(tmp_path / "fitted.toml"), "--report",
                     str(tmp_path / "fit.json")])
    assert code == 0, capsys.readouterr().err
    assert "| tan_phi |" in capsys.readouterr().out
    fitted = tw.load_terrain(tmp_path / "fitted.toml")
    assert fitted.tan_phi == pytest.approx(terrain.tan_phi, rel=0.03)
    code = cli.main(["uncertainty", "--fit", str(tmp_path / "fit.json"), "--slip-max", "0.2", "--slip-step", "0.1",
                     "--draws", "20", "--seed", "4", "--csv", str(tmp_path / "bands.csv"), "--json",
                     str(tmp_path / "bands.json")])
    assert code == 0, capsys.readouterr().err
    bands = json.loads((tmp_path / "bands.json").read_text())["bands"]
    assert [b["method"] for b in bands] == ["monte-carlo", "linearised"]
    assert bands[0]["constants"] == list(FIT) and bands[0]["draws"] == 20
    assert [p["slip"] for p in bands[1]["points"]] == [0.0, 0.1, 0.2]
    header = [line for line in (tmp_path / "bands.csv").read_text().splitlines() if not line.startswith("#")][0]
    assert header.startswith("method,slip,converged,td_nominal,td_mean,td_std,td_q0.05")
    assert cli.main(["calibrate", str(tmp_path / "wheel.csv"), "--fit", "nope", "-o", str(tmp_path / "x.toml")]) == 2
    assert "'nope' is not a terrain constant" in capsys.readouterr().err
    assert cli.main(["uncertainty", "--fit", str(tmp_path / "wheel.csv")]) == 2
    assert "not JSON" in capsys.readouterr().err


def test_a_calibration_prints_on_one_line(calibration):
    text = repr(calibration)
    assert "\n" not in text and text.startswith("WheelCalibration(") and f"dof={calibration.dof}" in text
    assert all(f"{name}=" in text for name in calibration.names)
