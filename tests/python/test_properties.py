# SPDX-License-Identifier: MIT
"""Properties over random wheels, terrains and slips (hypothesis).

Every solve either returns a converged Result that satisfies its own equilibrium, checked independently of the
engine's quadrature by integrating the returned stress distribution, with every output finite and its warnings
those of its values; or it raises one of the documented errors (NoEquilibriumError with the reason of an end of the
equilibrium branch, or SolverError). A sweep returns the state of the branch that cold solves return.

The random cases (`make_case`) span:

- wheel: W 10 N - 50 kN, R 0.05 - 1 m, B 0.02 - 1 m, R omega 0.001 - 5 m/s (log-uniform);
- terrain: each constant a log-uniform factor 0.1 - 10 around the paper's preset (Table 1 in SI); adhesion ca is
  0 (the preset) or 10 Pa - 10 kPa; the exponents uniform in n1, n2 in [0.3, 2] (plate tests give 0.5-1.3; below 0.3 the unloading curve is a step), kappa in [0.1, 3], c1, c2 in
  [0.1, 5] (their valid ranges from 0.1 up). A law whose exponent changes keeps its coefficient's physical meaning:
  the coefficient is rescaled so that the law gives the preset's value (times the random factor) at a reference
  state, e.g. kc1 = kc1_preset f (z_ref)^(n1_preset - n1), so that k1 z^n1 at z_ref = 3 cm is f times the preset's;
- slip ratio uniform in [0, 0.95]; default model options and numerics.
"""

import math
import warnings

import numpy as np
import pytest
from hypothesis import HealthCheck, Phase, given, note, settings
from hypothesis import strategies as st

with warnings.catch_warnings():
    # hypothesis' pytest plugin imports this to report a failing example; its import warns (libcst uses a deprecated
    # mypy_extensions name), which the warnings-as-errors configuration would turn into an INTERNALERROR
    warnings.simplefilter("ignore", DeprecationWarning)
    try:
        import hypothesis.extra._patching  # noqa: F401
    except ImportError:
        pass

import terrawheel as tw
from terrawheel.sweep import FIELDS

PRESET_WHEEL, PRESET_TERRAIN = tw.presets.muro1993()
PRESET = PRESET_TERRAIN.to_dict()

#: Reference states at which a law keeps the preset's value when its exponent changes (see the module docstring).
Z_REF = 0.03  # sinkage [m], for k z^n of the plate loading and unloading curves
V_REF = 0.05  # loading speed [m/s], for lambda V^kappa
P_REF = 1e5  # pressure [Pa] and
J_REF = 0.01  # slip [m], for c0 p^c1 j^c2

#: The random space: (name, low, high, log-uniform). Each case is made from one unit number per entry.
SPACE = (
    ("load", 10.0, 5e4, True),
    ("radius", 0.05, 1.0, True),
    ("width", 0.02, 1.0, True),
    ("peripheral_speed", 1e-3, 5.0, True),
    ("f_kc1", 0.1, 10.0, True),
    ("f_kphi1", 0.1, 10.0, True),
    ("n1", 0.3, 2.0, False),
    ("f_kc2", 0.1, 10.0, True),
    ("f_kphi2", 0.1, 10.0, True),
    ("n2", 0.3, 2.0, False),
    ("f_lam", 0.1, 10.0, True),
    ("kappa", 0.1, 3.0, False),
    ("f_v0", 0.1, 10.0, True),
    ("ca", 10.0, 1e4, True),  # the lower half of the unit interval gives ca = 0
    ("f_tan_phi", 0.1, 10.0, True),
    ("f_a", 0.1, 10.0, True),
    ("f_c0", 0.1, 10.0, True),
    ("c1", 0.1, 5.0, False),
    ("c2", 0.1, 5.0, False),
    ("slip", 0.0, 0.95, False),
)


def make_case(units):
    """A (Wheel, Terrain, slip) from one number in [0, 1] per entry of `SPACE`."""
    v = {}
    for (name, lo, hi, log), u in zip(SPACE, units):
        if name == "ca":
            if u < 0.5:
                v[name] = 0.0
                continue
            u = 2.0 * u - 1.0
        v[name] = lo * (hi / lo) ** u if log else lo + (hi - lo) * u
    wheel = tw.Wheel(load=v["load"], radius=v["radius"], width=v["width"], peripheral_speed=v["peripheral_speed"])
    t = {}
    for k in ("1", "2"):
        n = v["n" + k]
        t["n" + k] = n
        for modulus in ("kc", "kphi"):
            t[modulus + k] = PRESET[modulus + k] * v["f_" + modulus + k] * Z_REF ** (PRESET["n" + k] - n)
    t["kappa"] = v["kappa"]
    t["lam"] = PRESET["lam"] * v["f_lam"] * V_REF ** (PRESET["kappa"] - v["kappa"])
    t["v0"] = PRESET["v0"] * v["f_v0"]
    t["ca"] = v["ca"]
    t["tan_phi"] = min(5.0, PRESET["tan_phi"] * v["f_tan_phi"])  # the valid range ends at 5
    t["a"] = PRESET["a"] * v["f_a"]
    t["c1"], t["c2"] = v["c1"], v["c2"]
    t["c0"] = PRESET["c0"] * v["f_c0"] * P_REF ** (PRESET["c1"] - v["c1"]) * J_REF ** (PRESET["c2"] - v["c2"])
    return wheel, tw.Terrain(**t), v["slip"]


CASES = st.tuples(*(st.floats(0.0, 1.0) for _ in SPACE)).map(make_case)

#: The engine's own discretisation error (24 Gauss-Legendre nodes per smooth piece), relative to W for the
#: vertical force and to W R for the torque: below 3e-8 over 1000 random cases of `make_case` (against 256 nodes),
#: except where adhesion clamps sigma at 0 inside a piece (up to 7e-5, a bug:
#: docs/robustness.md). The nonlinear tolerance alone (1e-11) is out of reach of any quadrature of the returned
#: distribution: the check is this accuracy plus the solver's acceptance 10 * tolerance.
ENGINE_ACCURACY = 1e-6

#: Nodes of the returned distribution used for the independent integrals (about this many).
GRID = 2**16


def simpson(y, h):
    """Composite Simpson rule on an odd number of equally spaced values (0 for a single value)."""
    if len(y) < 3:
        return 0.0
    return h / 3.0 * (y[0] + y[-1] + 4.0 * y[1:-1:2].sum() + 2.0 * y[2:-1:2].sum())


def aligned_grid(result, target=GRID):
    """Number of points of the distribution, and the node index of the switch theta_s, with theta_s on a node.

    The integrands have algebraic singularities at the switch (the velocity factor Vp^kappa on the loading side,
    (d_s - d)^n2 on the unloading side), at the entry (d^n1) and near the exit. With theta_s on a node (to about
    1e-8 of the node spacing) every singular point is an end of one of the two sides integrated separately; the node
    count and the switch index are multiples of 4, so that both sides also have an even number of intervals on the
    grid of every other point (the Richardson estimate of `integral`).
    """
    span = result.theta_f + result.theta_r
    f = (result.theta_switch + result.theta_r) / span
    quarter = np.arange(target // 8, target // 4 + 1)  # candidates for (points - 1) / 4
    k = np.rint(f * quarter)
    best = int(np.argmin(np.abs(f * quarter - k)))
    return 4 * int(quarter[best]) + 1, 4 * int(k[best])


def integral(y, switch, h):
    """Simpson on both sides of the switch node, and the Richardson estimate of its error.

    Returns (value, error bound). For an integrand smooth inside each side, with end-point singularities x^beta
    (beta > 0), Simpson's error is c h^(1 + beta) + O(h^2) with the same c on the grid of every other point, so the
    error of the fine rule is |fine - coarse| / (2^(1 + beta) - 1) <= |fine - coarse|. The bound returned is twice
    that difference: the margin covers the kinks that are not nodes (with adhesion, where sigma is clamped at 0 and
    where p_v crosses 0), whose O(h^2) error does not follow the expansion.
    """
    fine = simpson(y[: switch + 1], h) + simpson(y[switch:], h)
    coarse = simpson(y[: switch + 1 : 2], 2 * h) + simpson(y[switch::2], 2 * h)
    return fine, 2.0 * abs(fine - coarse)


def equilibrium_errors(solver, result):
    """Independent residuals of a converged result from its returned distribution and fields.

    Returns a dict of (error, tolerance) pairs: 'vertical' (eq. 21, N), 'torque' (eq. 22, N m), 'td' (eq. 35, N)
    and 'exit' (q at the exit over the largest q, eq. 17).
    """
    wheel = solver.wheel
    W, R, B, tol = result.load, wheel.radius, wheel.width, solver.numerics.tolerance
    points, switch = aligned_grid(result)
    d = solver.distribution(result, points=points)
    theta = d["theta"]
    h = (result.theta_f + result.theta_r) / (points - 1)
    vertical, vertical_err = integral(d["sigma"] * np.cos(theta) + d["tau"] * np.sin(theta), switch, h)
    shear, shear_err = integral(d["tau"], switch, h)
    accept = 10.0 * tol  # the solver accepts a state whose scaled residuals are below this
    td_model = result.qd / R * math.cos(result.theta_ed) - result.lcd
    rounding = 8 * np.finfo(float).eps * (abs(result.qd / R) + abs(result.lcd) + abs(result.td))
    return {
        "vertical": (abs(B * R * vertical - W), (accept + ENGINE_ACCURACY) * W + B * R * vertical_err),
        "torque": (abs(B * R * R * shear - result.qd), (accept + ENGINE_ACCURACY) * W * R + B * R * R * shear_err),
        "td": (abs(result.td - td_model), accept * W + rounding),
        # the exit residual (<= 10 tol, in d/R) moves q(-theta_r) by far less than 1e-6 of the peak
        "exit": (d["q"][0] / d["q"].max(), 1e-6),
        "distribution_finite": (0.0 if all(np.isfinite(a).all() for a in d.values()) else 1.0, 0.5),
        "sigma_non_negative": (max(0.0, -d["sigma"].min()), 0.0),
    }


#: The reason of a NoEquilibriumError for each status that says no equilibrium exists.
REASONS = {
    tw.Status.FOLD: "fold",
    tw.Status.TRACTION_LIMIT: "traction_limit",
    tw.Status.CONTACT_VANISHES: "contact_vanishes",
    tw.Status.SINKS_PAST_RADIUS: "sinks_past_radius",
    tw.Status.NO_REST_STATE: "no_rest_state",
}

#: Accuracy in slip of a located end of the branch (about 1e-10), with a margin.
END_ACCURACY = 1e-8
#: The statuses of a solve that found no answer (neither an equilibrium nor an end of the branch).
FAILURES = (tw.Status.SOLVER_FAILURE, tw.Status.WORK_LIMIT)


def check_outputs(result, terrain):
    """Asserts that a converged Result has every output finite, no reason, and the warnings of its values."""
    assert result.converged and result.status == tw.Status.CONVERGED and result.reason == ""
    for name in FIELDS:
        assert math.isfinite(getattr(result, name)), name
    # Ed = E4/E1 (eq. 43) and ld = W ed/Lcd (eq. 37) are undefined at Qd <= 0 and Lcd = 0: 0 and a warning
    # Ed = E1/E4 where the vehicle pushes (Qd <= 0, Td < 0: braking_efficiency AXLE_OVER_DRAWBAR, the default, A10)
    no_power = result.qd <= 0.0 and not result.td < 0.0
    no_compaction = result.lcd == 0.0
    assert bool(result.warnings & tw.Warning.NO_INPUT_POWER) == no_power
    assert bool(result.warnings & tw.Warning.NO_COMPACTION) == no_compaction
    assert not no_power or result.efficiency == 0.0
    assert not no_compaction or result.ld == 0.0
    extrapolated = result.max_loading_speed > terrain.rate_speed_max  # False while the range is unknown
    assert bool(result.warnings & tw.Warning.RATE_LAW_EXTRAPOLATED) == extrapolated


def check_result(solver, result):
    """Asserts everything a converged Result promises (see the module docstring)."""
    W, R = result.load, solver.wheel.radius
    tol = solver.numerics.tolerance
    check_outputs(result, solver.terrain)
    assert abs(result.td) < W
    assert 0.0 < result.theta_f < math.pi / 2
    assert -result.theta_f < result.theta_r < math.pi / 2
    assert -result.theta_r < result.theta_switch < result.theta_f
    assert max(abs(x) for x in result.residual) <= 10 * tol
    # relations between the returned fields (eqs. 2, 12, 13, 30, 39-43, alpha = atan(Td/W))
    close = dict(rel_tol=1e-12, abs_tol=1e-300)
    speed = solver.wheel.peripheral_speed * (1.0 - result.slip)
    assert math.isclose(result.speed, speed, **close)
    assert math.isclose(result.alpha, math.atan(result.td / W), rel_tol=1e-12, abs_tol=1e-15)
    assert math.isclose(result.s0, R * (1.0 - math.cos(result.theta_f)), rel_tol=1e-12, abs_tol=1e-15 * R)
    assert math.isclose(result.u0, R * (1.0 - math.cos(result.theta_r)), rel_tol=1e-12, abs_tol=1e-15 * R)
    assert math.isclose(result.s, result.s0 - result.u0 + result.ss, rel_tol=1e-9, abs_tol=1e-15 * R)
    assert math.isclose(result.e4, result.td * speed, **close)
    # eq. 38 holds only when cos(theta_ed) = 1; the identity holds to the Td residual and the energies' rounding
    lost = speed * result.qd / R * (1.0 - math.cos(result.theta_ed))
    energies = result.e1 + result.e2 + result.e3 + abs(result.e4)
    assert abs(result.energy_residual - lost) <= speed * 10 * tol * W + 8 * np.finfo(float).eps * energies
    for name, (error, tolerance) in equilibrium_errors(solver, result).items():
        assert error <= tolerance, f"{name}: {error:.3g} > {tolerance:.3g}"


#: Derandomized and without a database, so that every run of the same test files draws the same examples (hypothesis
#: also draws constants found in the loaded test modules: running this file alone draws other examples than the full
#: suite); not shrunk, so that a failing run stays as short as a passing one (the note gives the failing case).
PHASES = (Phase.explicit, Phase.generate)


@settings(
    max_examples=300,
    deadline=None,
    derandomize=True,
    database=None,
    phases=PHASES,
    suppress_health_check=[HealthCheck.too_slow],
)
@given(case=CASES)
@pytest.mark.xfail(strict=True, reason="open (docs/robustness.md): on a 10 N wheel with c1 = 0.1, c2 = 5 the located "
                   "fold moves by up to 5e-4 in slip with the target of the call, and a solve 1e-9 below it fails")
def test_random_case_is_an_equilibrium_or_a_documented_error(case):
    wheel, terrain, slip = case
    note(f"wheel = {wheel!r}\nterrain = {terrain!r}\nslip = {slip!r}")
    solver = tw.Solver(wheel, terrain)
    try:
        result = solver.solve(slip)
    except tw.NoEquilibriumError as error:
        same = tw.Solver(wheel, terrain).try_solve(slip)
        assert tw.no_equilibrium(same.status) and error.reason == REASONS[same.status]
        assert error.slip == slip and same.reason in str(error)
        if math.isnan(same.last_solved_slip):  # no branch at all: no rest state, or the wheel sinks at rest
            assert same.status in (tw.Status.NO_REST_STATE, tw.Status.SINKS_PAST_RADIUS)
            assert math.isnan(error.last_solved_slip)
        else:  # the end of the branch, before the slip asked for, with the branch up to it
            assert 0.0 <= error.last_solved_slip <= slip
            assert error.last_solved_slip == same.last_solved_slip
            assert all(math.isfinite(x) for x in same.end_state)
            before = tw.Solver(wheel, terrain).try_solve(max(0.0, error.last_solved_slip - END_ACCURACY))
            assert before.converged, f"{before.status.name} before the end at {error.last_solved_slip!r}"
            if same.status == tw.Status.TRACTION_LIMIT:
                assert abs(same.end_state[2]) == pytest.approx(wheel.load, rel=1e-6)
            if same.status == tw.Status.CONTACT_VANISHES:
                assert same.end_state[0] == pytest.approx(tw.min_entry_angle, rel=1e-6)
        return
    except tw.SolverError as error:
        assert isinstance(error.flag, int) and error.flag <= 0
        assert error.message == str(error) and error.message
        assert tw.Solver(wheel, terrain).try_solve(slip).status in (tw.Status.SOLVER_FAILURE, tw.Status.WORK_LIMIT)
        return
    check_result(solver, result)
    same = tw.Solver(wheel, terrain).try_solve(slip)  # try_solve reports the same state
    assert same.converged and same.td == result.td and same.theta_f == result.theta_f


#: Td of two solves of the same slip on the same branch, relative to W: both are solved to the solver tolerance
#: (1e-11 in the scaled residuals), so they agree to far better; a jump to another root moves Td by 0.05 W to 0.4 W.
SAME_BRANCH = 1e-6


@settings(max_examples=40, deadline=None, derandomize=True, database=None, phases=PHASES)
@given(case=CASES)
def test_sweep_stays_on_the_branch_of_cold_solves(case):
    """A sweep and cold solves at the same slips return the same thing: the same status, the same end of the
    branch past it, and where they converge the same state (no jump to another root). The census of
    tests/cpp/test_branch.cpp checks every other way of asking on more cases."""
    wheel, terrain, _ = case
    note(f"wheel = {wheel!r}\nterrain = {terrain!r}")
    slips = np.linspace(0.0, 0.95, 20)
    sweep = tw.Solver(wheel, terrain).sweep(slips, threads=1)
    for k, slip in enumerate(slips):
        cold = tw.Solver(wheel, terrain).try_solve(slip)
        if cold.status in FAILURES:  # no answer either way: which failure may depend on the path
            assert sweep.status[k] in FAILURES, slip
            continue
        assert sweep.status[k] == cold.status, slip
        assert sweep.last_solved_slip[k] == pytest.approx(cold.last_solved_slip, abs=1e-9, nan_ok=True), slip
        if cold.converged:
            assert abs(sweep.td[k] - cold.td) <= SAME_BRANCH * wheel.load, slip
            assert abs(sweep.td[k]) < wheel.load
            assert np.all(np.abs(sweep.residual[k]) <= 10 * tw.NumericalOptions().tolerance)
