# SPDX-License-Identifier: MIT
"""Muro's braked and towed wheel beside the classic references (docs/validation.md, "The braked and the towed wheel
beside Wong"): the trends of Wong's textbook braked (skidding) rigid wheel, with the Janosi-Hanamoto shear of the
signed slip displacement, and the towed wheel of Wong & Reece (1967) Part II, whose motion resistance is Bekker's
compaction resistance R_c = b (kc/b + kphi) z^(n+1)/(n+1) at its sinkage. The Wong-Reece wheel of this package
(tw.WongReece, validated against pyTerramechanics in test_wong_reece.py) on the same wheels and Bekker-Wong soils is
the second reference; Muro's model reads the soils through the bridge (docs/soils.md)."""

import math

import numpy as np
import pytest

import terrawheel as tw

WHEELS = {"light": tw.Wheel(load=80.0, radius=0.157, width=0.165, peripheral_speed=0.05),
          "medium": tw.Wheel(load=500.0, radius=0.25, width=0.15, peripheral_speed=0.05)}
SOILS = ("dry_sand", "sandy_loam_llo_15", "clayey_soil_thailand_38", "lete_sand", "lunar_nominal",
         "dlr_mars_simulant")
CASES = [(wheel, soil) for wheel in WHEELS for soil in SOILS]
SKIDS = np.linspace(0.0, -1.0, 41)

# The towed state of each case as docs/validation.md tabulates it: Muro's slip, rolling resistance / W and wheel
# sinkage s0 + s_s [mm], then the same of the Wong-Reece wheel.
TOWED = {
    ("light", "dry_sand"): (-0.0224, 0.0495, 9.56, -0.0546, 0.2252, 16.21),
    ("light", "sandy_loam_llo_15"): (-0.0052, 0.0393, 1.99, -0.0105, 0.0980, 3.18),
    ("light", "clayey_soil_thailand_38"): (-0.0019, 0.0165, 0.69, -0.0056, 0.0728, 1.74),
    ("light", "lete_sand"): (-0.0019, 0.0122, 0.74, -0.0058, 0.0724, 1.75),
    ("light", "lunar_nominal"): (-0.0254, 0.0612, 10.65, -0.0607, 0.2379, 17.87),
    ("light", "dlr_mars_simulant"): (-0.0348, 0.0763, 14.10, -0.0842, 0.2866, 24.91),
    ("medium", "dry_sand"): (-0.0405, 0.0669, 27.73, -0.1040, 0.3174, 48.02),
    ("medium", "sandy_loam_llo_15"): (-0.0140, 0.0695, 8.65, -0.0276, 0.1598, 13.17),
    ("medium", "clayey_soil_thailand_38"): (-0.0106, 0.0629, 6.11, -0.0195, 0.1357, 9.46),
    ("medium", "lete_sand"): (-0.0059, 0.0312, 3.71, -0.0136, 0.1110, 6.50),
    ("medium", "lunar_nominal"): (-0.0493, 0.0862, 33.30, -0.1246, 0.3512, 57.08),
    ("medium", "dlr_mars_simulant"): (-0.0899, 0.1406, 59.05, -0.2207, 0.4939, 98.47),
}


def _soil(name):
    return tw.soils.get(name).soil


def _muro(case, **bridge):
    wheel, soil = WHEELS[case[0]], _soil(case[1])
    return tw.Solver(wheel, tw.Terrain.from_bekker(soil, wheel, **bridge))


def _wong_reece_towed(model):
    """The Wong-Reece wheel's zero-torque state, by bisection on Qd (its Qd rises with the slip)."""
    lo, hi = -0.6, 0.2
    assert model.solve(lo).qd < 0.0 < model.solve(hi).qd
    for _ in range(60):
        mid = 0.5 * (lo + hi)
        lo, hi = (mid, hi) if model.solve(mid).qd < 0.0 else (lo, mid)
    return model.solve(hi)


@pytest.fixture(scope="module")
def braked():
    """Each case's braked half, from slip 0 to the locked wheel or the end of the branch."""
    out = {}
    for case in CASES:
        solver = _muro(case)
        sweep = solver.sweep(SKIDS)
        ok = sweep.converged
        assert ok[0] and (ok.all() or not ok[np.argmin(ok):].any())  # one run from slip 0, then past the end
        out[case] = (solver, sweep, ok)
    return out


@pytest.mark.parametrize("case", CASES, ids=lambda c: f"{c[0]}-{c[1]}")
def test_braking_force_and_torque_follow_wong(braked, case):
    # Wong: past the towed state the torque is negative and the braking force -Td rises with the skid
    solver, sweep, ok = braked[case]
    towed = solver.solve_towed()
    slip, td, qd = SKIDS[ok], sweep.td[ok], sweep.qd[ok]
    past = slip < towed.slip
    assert past.sum() >= 8  # the branch reaches well past the towed state: at least -0.4 on every case
    assert np.all(td[past] < 0.0) and np.all(qd[past] < 0.0)
    peak = int(np.argmax(-td))
    assert np.all(np.diff(-td[: peak + 1]) > 0.0)  # rising up to its peak ...
    assert slip[peak] <= -0.35
    assert -td[-1] >= 0.9 * -td[peak]  # ... and nearly level past it (measured: 8.8 % down at most, medium DLR)


def test_braking_force_of_the_paper_case_levels_off_below_its_peak():
    # the paper's sand and wheel: -Td peaks near 40 % skid and falls 7.6 % to the locked wheel, where Wong's form of
    # the shear (and the Wong-Reece wheel) keep rising; docs/validation.md gives the reason
    solver = tw.Solver(*tw.presets.muro1993())
    sweep = solver.sweep(SKIDS)
    assert sweep.converged.all()
    peak = int(np.argmax(-sweep.td))
    assert SKIDS[peak] == pytest.approx(-0.4, abs=0.03)
    assert -sweep.td[peak] / solver.wheel.load == pytest.approx(0.444, abs=0.003)
    assert sweep.td[-1] / sweep.td[peak] == pytest.approx(0.924, abs=0.003)


@pytest.mark.parametrize("case", CASES, ids=lambda c: f"{c[0]}-{c[1]}")
def test_sinkage_with_skid_agreement_and_difference(braked, case):
    # agreement: the slip sinkage rises with the skid (Wong's slip sinkage, A9 MAGNITUDE);
    # difference: Muro's entry angle falls with the skid (the resultant tilts backward, alpha < 0), so its static
    # part s0 falls, where the Wong-Reece wheel's entry angle and sinkage rise
    _, sweep, ok = braked[case]
    assert np.all(np.diff(sweep.ss[ok]) > 0.0)
    assert np.all(np.diff(sweep.theta_f[ok]) < 0.0)
    wong_reece = tw.WongReece(WHEELS[case[0]], _soil(case[1])).sweep(np.linspace(-0.05, -0.4, 8))
    assert wong_reece.converged.all()
    assert np.all(np.diff(wong_reece.theta_f) > 0.0) and np.all(np.diff(wong_reece.wheel_sinkage) > 0.0)


@pytest.mark.parametrize("case", CASES, ids=lambda c: f"{c[0]}-{c[1]}")
def test_towed_resistance_is_the_compaction_resistance_of_part_ii(case):
    # eq. 35 at Qd = 0: the rolling resistance -Td is the compaction resistance Lcd (eq. 31), Bekker's R_c with
    # kc1, kphi1, n1 at the rut depth s, kc1 divided by the rut plate of A5 (the advance per turn 2 pi R V/(R omega))
    wheel = WHEELS[case[0]]
    solver = _muro(case)
    t, r = solver.terrain, solver.solve_towed()
    assert abs(r.qd) <= 1e-9 * wheel.load * wheel.radius
    assert -r.td == pytest.approx(r.lcd, rel=1e-8)
    advance = 2.0 * math.pi * wheel.radius / (1.0 + r.slip)  # braking: V/(R omega) = 1/(1 + i)
    part_ii = wheel.width * (t.kc1 / advance + t.kphi1) * r.s ** (t.n1 + 1.0) / (t.n1 + 1.0)
    assert -r.td == pytest.approx(part_ii, rel=1e-8)
    # with the size effect at the wheel's width (kc1 = 0, kphi1 = kc/B + kphi): Part II's formula with the soil's
    # own Bekker constants, b = B, exactly
    soil = _soil(case[1])
    w = _muro(case, size_effect="wheel_width").solve_towed()
    bekker = wheel.width * (soil.kc / wheel.width + soil.kphi) * w.s ** (soil.n + 1.0) / (soil.n + 1.0)
    assert -w.td == pytest.approx(bekker, rel=1e-8)


@pytest.mark.parametrize("case", CASES, ids=lambda c: f"{c[0]}-{c[1]}")
def test_towed_state_beside_wong_reece(case):
    wheel = WHEELS[case[0]]
    muro = _muro(case).solve_towed()
    wong_reece = _wong_reece_towed(tw.WongReece(wheel, _soil(case[1])))
    measured = (muro.slip, -muro.td / wheel.load, 1e3 * muro.wheel_sinkage,
                wong_reece.slip, -wong_reece.td / wheel.load, 1e3 * wong_reece.wheel_sinkage)
    assert measured == pytest.approx(TOWED[case], rel=0.01, abs=1e-4)  # the table of docs/validation.md
    # agreement: both towed states lie in the braked half; difference: Muro's wheel sinks less and rolls easier
    assert muro.slip < 0.0 and wong_reece.slip < 0.0
    assert muro.slip > wong_reece.slip
    assert muro.wheel_sinkage < tw.soils.rigid_wheel_sinkage(_soil(case[1]), wheel) < wong_reece.wheel_sinkage
    assert -muro.td < -wong_reece.td
