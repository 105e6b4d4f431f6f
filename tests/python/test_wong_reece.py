# SPDX-License-Identifier: MIT
"""The Wong-Reece wheel from Python: agreement with the public pyTerramechanics implementation (its numbers recorded
in data/pyterramechanics_reference.json), the towed-wheel compaction resistance of Wong & Reece Part II, the
interface shared with Solver (solve, try_solve, sweep, solve_batch, sensitivities) and its errors."""

import json
import math
import pathlib

import numpy as np
import pytest

import terrawheel as tw

REFERENCE = json.loads((pathlib.Path(__file__).parent / "data" / "pyterramechanics_reference.json").read_text())
DRY_SAND = tw.BekkerSoil(n=1.1, kc=990.0, kphi=1528430.0, cohesion=1040.0, friction_angle=math.radians(28.0),
                         shear_deformation_modulus=0.01)
WHEEL = tw.Wheel(load=80.0, radius=0.157, width=0.165, peripheral_speed=0.05)


def _wheel(case):
    w = case["wheel"]
    return tw.Wheel(load=w["load"], radius=w["radius"], width=w["width"], peripheral_speed=0.05)


def _compare(model, points, load):
    worst = 0.0
    for point in points:
        r = model.solve(point["slip"])
        for name, scale in (("theta_f", 1.0), ("td", load), ("qd", load * model.wheel.radius),
                            ("wheel_sinkage", model.wheel.radius)):
            diff = abs(getattr(r, name) - point[name]) / max(abs(point[name]), 0.01 * scale)
            worst = max(worst, diff)
    return worst


@pytest.mark.parametrize("name", sorted(REFERENCE["cases"]))
def test_agrees_with_pyterramechanics_reece_form(name):
    # the peer's driven wheel: Reece's form, theta_m = (c1 + c2 i) theta_1, no rear contact (our defaults but c1)
    case = REFERENCE["cases"][name]
    model = tw.WongReece(_wheel(case), tw.ReeceSoil(**case["soil"]), c1=case["c1"], c2=case["c2"])
    assert _compare(model, case["points"], case["wheel"]["load"]) < 1e-8  # measured: 3.4e-11 at most


def test_agrees_with_pyterramechanics_bekker_classical():
    # the peer's Bekker wheel has no theta_m: the whole contact on the loading curve, our c1 = c2 = 0
    case = REFERENCE["bekker_classical"]
    model = tw.WongReece(_wheel(case), tw.BekkerSoil(**case["soil"]), c1=0.0, c2=0.0)
    assert _compare(model, case["points"], case["wheel"]["load"]) < 1e-8  # measured: 3.4e-11 at most


def test_towed_wheel_compaction_resistance_of_part_ii():
    # Wong & Reece Part II: the towed wheel's motion resistance is about Bekker's compaction resistance
    # R_c = b (kc/b + kphi) z0^(n+1)/(n+1) at its sinkage; exactly so on a frictionless soil with theta_m = 0
    smooth = tw.BekkerSoil(**{**DRY_SAND.to_dict(), "cohesion": 0.0, "friction_angle": 0.0})
    r = tw.WongReece(WHEEL, smooth, c1=0.0, c2=0.0).solve(-0.2)
    k = smooth.kc / WHEEL.width + smooth.kphi
    assert -r.td == pytest.approx(WHEEL.width * k * r.wheel_sinkage ** 2.1 / 2.1, rel=1e-12)
    # the towed state (zero torque) on dry sand: its resistance against R_c at its sinkage
    model = tw.WongReece(WHEEL, DRY_SAND)
    lo, hi = -0.5, 0.0
    for _ in range(60):
        mid = 0.5 * (lo + hi)
        lo, hi = (mid, hi) if model.solve(mid).qd < 0.0 else (lo, mid)
    towed = model.solve(hi)
    assert abs(towed.qd) < 1e-9
    assert -towed.td == pytest.approx(towed.lcd, rel=0.2)  # measured: 18.0 N against 21.0 N
    assert towed.lcd == pytest.approx(WHEEL.width * (DRY_SAND.kc / WHEEL.width + DRY_SAND.kphi)
                                      * towed.wheel_sinkage ** 2.1 / 2.1, rel=1e-12)


def test_braked_trends_and_signs():
    sweep = tw.WongReece(WHEEL, DRY_SAND).sweep(np.linspace(-0.8, -0.15, 14))
    assert sweep.converged.all()
    assert (sweep.qd < 0).all()
    assert (np.diff(-sweep.td) < 0).all()           # braking force rises with the skid (slip falling)
    assert (np.diff(sweep.wheel_sinkage) < 0).all()  # so does the sinkage


def test_sweep_keeps_good_points_and_marks_bad_ones():
    model = tw.WongReece(WHEEL, DRY_SAND)
    sweep = model.sweep([0.1, 1.5, float("nan"), 0.3], threads=2)
    assert list(sweep.converged) == [True, False, False, True]
    assert sweep.status[1] == int(tw.Status.INVALID_INPUT)
    assert sweep.td[3] == model.solve(0.3).td
    heavy = model.solve_batch([0.1, 0.1], [80.0, 1e7])
    assert heavy.status[1] == int(tw.Status.SINKS_PAST_RADIUS) and math.isnan(heavy.td[1])
    with pytest.raises(tw.NoEquilibriumError):
        model.solve(0.1, load=1e7)
    r = model.try_solve(0.1, load=1e7)
    assert r.status == tw.Status.SINKS_PAST_RADIUS and r.reason


def test_sensitivities_match_the_interface_of_the_solver():
    model = tw.WongReece(WHEEL, DRY_SAND)
    assert model.parameters == ("slip", "load", "n", "kc", "kphi", "cohesion", "friction_angle",
                                "shear_deformation_modulus", "c1", "c2")
    slips = np.array([0.1, 0.3])
    sweep = model.solve_batch(slips, np.full(2, 80.0), np.full(2, 0.05), threads=1,
                              sensitivities=tw.Sensitivities.ALL)
    h = 1e-4 * DRY_SAND.kphi
    up = tw.WongReece(WHEEL, tw.BekkerSoil(**{**DRY_SAND.to_dict(), "kphi": DRY_SAND.kphi + h})).sweep(slips)
    down = tw.WongReece(WHEEL, tw.BekkerSoil(**{**DRY_SAND.to_dict(), "kphi": DRY_SAND.kphi - h})).sweep(slips)
    np.testing.assert_allclose(sweep.derivative("td", "kphi"), (up.td - down.td) / (2 * h), rtol=1e-6)
    one = model.solve(0.1, sensitivities=tw.Sensitivities.OPERATING_POINT)
    assert model.derivative(one, "td", "slip") == pytest.approx(sweep.derivative("td", "slip")[0], rel=1e-12)
    with pytest.raises(ValueError, match=r"d\(td\)/d\(kphi\) was not computed.*Sensitivities.ALL"):
        model.derivative(one, "td", "kphi")  # not requested
    with pytest.raises(ValueError, match="wrt = 'kc1'"):
        sweep.derivative("td", "kc1")


def test_reece_parameters_and_bad_input():
    reece = tw.ReeceSoil(n=0.8, k1=0.0, k2=4.1e5, cohesion=234.0, friction_angle=math.radians(30.0),
                         shear_deformation_modulus=0.013)
    assert tw.WongReece(WHEEL, reece).parameters[2:5] == ("n", "k1", "k2")
    with pytest.raises(ValueError, match="soil.friction_angle = 30"):
        tw.ReeceSoil(**{**reece.to_dict(), "friction_angle": 30.0})
    with pytest.raises(ValueError, match="options.c2"):
        tw.WongReece(WHEEL, DRY_SAND, c2=0.8)
    with pytest.raises(ValueError, match="slip = 1"):
        tw.WongReece(WHEEL, DRY_SAND).solve(1.0)
    with pytest.raises(TypeError, match="BekkerSoil or a ReeceSoil"):
        tw.WongReece(WHEEL, tw.presets.muro1993_terrain())
    with pytest.raises(TypeError, match="missing keyword 'shear_deformation_modulus'"):
        tw.BekkerSoil(n=1.0, kc=0.0, kphi=1e6, cohesion=0.0, friction_angle=0.5)


def test_constants_and_replace_for_calibration():
    model = tw.WongReece(WHEEL, DRY_SAND, rear_angle_ratio=0.1)
    assert tuple(model.constants) == model.parameters[2:]
    changed = model.replace(kphi=2e6, c1=0.3)
    assert changed.soil.kphi == 2e6 and changed.options.c1 == 0.3 and changed.options.rear_angle_ratio == 0.1
    assert changed.soil.kc == DRY_SAND.kc and model.soil.kphi == DRY_SAND.kphi
    with pytest.raises(TypeError, match="unknown constant 'kc1'"):
        model.replace(kc1=1.0)
    with pytest.raises(ValueError, match="soil.n = 3"):
        model.replace(n=3.0)


def test_sensitivities_drive_a_calibration_to_the_true_constants():
    # the calls of a wheel-test calibration: solve_batch with ALL, the derivatives as the Jacobian, replace() for
    # the trial model; Gauss-Newton in log space recovers kphi and c1 from noise-free synthetic tests
    slips = np.linspace(0.05, 0.6, 8)
    loads = np.full(slips.size, WHEEL.load)
    truth = tw.WongReece(WHEEL, DRY_SAND)
    outputs = ("td", "qd", "wheel_sinkage")
    scales = np.repeat([WHEEL.load, WHEEL.load * WHEEL.radius, WHEEL.radius], slips.size)
    data = np.concatenate([getattr(truth.solve_batch(slips, loads), name) for name in outputs])
    names, u = ("kphi", "c1"), np.log([1.5 * DRY_SAND.kphi, 0.3])
    for _ in range(20):
        trial = truth.replace(**dict(zip(names, np.exp(u))))
        sweep = trial.solve_batch(slips, loads, threads=2, sensitivities=tw.Sensitivities.ALL)
        residual = (np.concatenate([getattr(sweep, name) for name in outputs]) - data) / scales
        jac = np.column_stack([np.concatenate([sweep.derivative(name, c) for name in outputs]) * v
                               for c, v in zip(names, np.exp(u))]) / scales[:, None]
        u = u - np.linalg.lstsq(jac, residual, rcond=None)[0]
    assert np.exp(u) == pytest.approx([DRY_SAND.kphi, 0.43], rel=1e-9)
