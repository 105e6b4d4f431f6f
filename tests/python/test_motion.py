# SPDX-License-Identifier: MIT
"""The wheel in motion from Python: the signed slip, solve_motion, the static state, the low-speed treatment,
reversing, the towed wheel and the end tracked in load and speed (docs/model.md, "The wheel in motion")."""

import math
import pickle
import time

import pytest

import terrawheel as tw

OP = tw.Sensitivities.OPERATING_POINT


@pytest.fixture()
def solver():
    wheel, terrain = tw.presets.muro1993()
    return tw.Solver(wheel, terrain)


def test_signed_slip_ratio():
    assert tw.slip_ratio(0.9, 1.0) == pytest.approx(0.1, rel=1e-15)
    assert tw.slip_ratio(1.0, 0.9) == pytest.approx(-0.1, rel=1e-14)
    assert tw.slip_ratio(2.0, 0.0) == -1.0
    assert tw.slip_ratio(0.0, 2.0) == 1.0
    assert tw.slip_ratio(0.0, 0.0) == 0.0
    assert tw.slip_ratio(-0.9, -1.0) == tw.slip_ratio(0.9, 1.0)
    assert tw.slip_ratio(1.0, -1.0) == -2.0  # opposite signs: not clamped
    with pytest.raises(ValueError, match="travel_speed"):
        tw.slip_ratio(math.nan, 1.0)
    with pytest.raises(ValueError, match="peripheral_speed"):
        tw.slip_ratio(1.0, math.inf)


def test_driving_motion_is_try_solve_at_the_signed_slip(solver):
    wheel = solver.wheel
    r_omega = wheel.peripheral_speed
    for slip in (0.0, 0.1, 0.3):
        v = r_omega * (1.0 - slip)
        m = solver.solve_motion(v, r_omega / wheel.radius)
        r = tw.Solver(*tw.presets.muro1993()).solve(tw.slip_ratio(v, r_omega))
        assert m.slip == tw.slip_ratio(v, r_omega)
        assert m.td == pytest.approx(r.td, rel=1e-9)
        assert m.speed == v and m.peripheral_speed == r_omega


def test_static_state(solver):
    st = solver.static_state(sensitivities=OP)
    assert st.converged and st.td == 0.0 and st.qd == 0.0
    assert st.theta_f == st.theta_r and st.s == st.s0
    assert abs(st.residual[0]) < 1e-12
    h = 1.0
    ds = (solver.static_state(solver.wheel.load + h).s - solver.static_state(solver.wheel.load - h).s) / (2 * h)
    assert st.derivative("s", "load") == pytest.approx(ds, rel=1e-6)
    at_rest = solver.solve_motion(0.0, 0.0)
    assert at_rest.td == 0.0 and at_rest.s == st.s and tw.Warning.LOW_SPEED in at_rest.warnings
    with pytest.raises(ValueError, match="load"):
        solver.static_state(-1.0)
    with pytest.raises(tw.NoEquilibriumError):
        solver.static_state(1e9)


def test_low_speed_is_continuous_through_rest(solver):
    radius, ve = solver.wheel.radius, tw.default_low_speed
    assert ve == 1e-3
    rest = solver.solve_motion(0.0, 0.0)
    previous = rest.td
    for k in range(1, 40):  # drive-off at 20 % slip from rest, to twice v_eps
        r_omega = 2 * ve * k / 40
        r = solver.solve_motion(0.8 * r_omega, r_omega / radius)
        assert abs(r.td - previous) < 0.05 * solver.wheel.load
        previous = r.td
    tiny = solver.solve_motion(0.8e-9, 1e-9 / radius)
    assert abs(tiny.td - rest.td) < 1e-5 * solver.wheel.load
    assert abs(tiny.s - rest.s) < 1e-5 * solver.wheel.radius
    a = solver.solve_motion(0.8 * ve * (1 - 1e-10), ve * (1 - 1e-10) / radius)
    b = solver.solve_motion(0.8 * ve * (1 + 1e-10), ve * (1 + 1e-10) / radius)
    assert a.td == pytest.approx(b.td, rel=1e-8)
    with pytest.raises(ValueError, match="low_speed"):
        solver.solve_motion(0.0, 0.0, low_speed=0.0)


def test_reversing_mirrors_the_forces(solver):
    radius = solver.wheel.radius
    for r_omega, slip in ((0.05, 0.1), (0.0005, 0.2)):
        v = r_omega * (1 - slip)
        f = solver.solve_motion(v, r_omega / radius, sensitivities=OP)
        b = tw.Solver(*tw.presets.muro1993()).solve_motion(-v, -r_omega / radius, sensitivities=OP)
        assert b.td == -f.td and b.qd == -f.qd and b.s == f.s and b.theta_f == f.theta_f
        assert b.derivative("td", "travel_speed") == f.derivative("td", "travel_speed")
        assert b.derivative("s", "angular_velocity") == -f.derivative("s", "angular_velocity")


def test_speed_derivatives_against_differences(solver):
    radius = solver.wheel.radius
    v, omega = 0.04, 0.05 / radius
    r = solver.solve_motion(v, omega, sensitivities=OP)
    fd = tw.Solver(*tw.presets.muro1993())
    hv, hw = 1e-7, 1e-7 / radius
    dv = (fd.solve_motion(v + hv, omega).td - fd.solve_motion(v - hv, omega).td) / (2 * hv)
    dw = (fd.solve_motion(v, omega + hw).td - fd.solve_motion(v, omega - hw).td) / (2 * hw)
    assert r.derivative("td", "travel_speed") == pytest.approx(dv, rel=1e-5)
    assert r.derivative("td", "angular_velocity") == pytest.approx(dw, rel=1e-5)
    assert r.motion_sensitivity.shape == (len(tw.sensitivity_outputs), 2)
    assert tw.motion_parameters == ("travel_speed", "angular_velocity")
    back = pickle.loads(pickle.dumps(r))
    assert back.derivative("td", "travel_speed") == r.derivative("td", "travel_speed")


def test_named_errors(solver):
    with pytest.raises(ValueError, match="opposite signs"):
        solver.solve_motion(0.05, -0.5)
    with pytest.raises(ValueError, match="spinning in place"):
        solver.solve_motion(0.0, 0.5)
    with pytest.raises(ValueError, match="travel_speed"):
        solver.solve_motion(math.nan, 0.5)
    assert solver.try_solve_motion(0.0, 0.5).status is tw.Status.INVALID_INPUT


def test_past_the_end_with_a_moving_load_answers_at_once(solver):
    w = solver.wheel
    u = w.peripheral_speed
    omega = u / w.radius
    first = solver.try_solve_motion(0.1 * u, omega)  # slip 0.9
    assert tw.no_equilibrium(first.status) and math.isfinite(first.end_qd)
    times = []
    for k in range(200):
        load = w.load * (1 + 0.02 * math.sin(k / 10))
        t0 = time.perf_counter()
        r = solver.try_solve_motion(0.1 * u, omega, load)
        times.append(time.perf_counter() - t0)
        assert r.status is first.status and r.evaluations == 0
        assert abs(r.last_solved_slip - first.last_solved_slip) < 0.05
    times.sort()
    assert times[len(times) // 2] < 50e-6  # a few microseconds on an idle machine; generous for shared CI
    fresh = tw.Solver(*tw.presets.muro1993()).try_solve(0.9, 1.02 * w.load)
    tracked = solver.try_solve_motion(0.1 * u, omega, 1.02 * w.load)
    assert tracked.last_solved_slip == pytest.approx(fresh.last_solved_slip, abs=1e-3)
    assert solver.try_solve(0.9, 1.02 * w.load).last_solved_slip == fresh.last_solved_slip  # located, exact


def test_towed_wheel(solver):
    towed = solver.try_solve_towed()
    with pytest.raises(ValueError, match="travel_speed"):
        solver.solve_towed(travel_speed=-1.0)
    assert towed.converged and towed.slip < 0 and towed.td < 0
    assert abs(towed.qd) <= 1e-10 * solver.wheel.load * solver.wheel.radius
