# SPDX-License-Identifier: MIT
"""The Python API: results, errors, input validation, sweeps, distributions, conversions to other containers."""

import copy
import enum
import math
import pickle
import pydoc
import sys

import numpy as np
import pytest

import terrawheel as tw
from terrawheel.sweep import DIAGNOSTICS, FIELDS, RESIDUAL_COLUMNS

from conftest import PAPER_SLIPS

BAD_NUMBERS = [math.nan, math.inf, -math.inf, -1.0]
trapezoid = getattr(np, "trapezoid", None) or np.trapz  # numpy < 2 has only trapz
#: Terrain fields that may be zero (moduli, lambda, adhesion, c0, the slowest rate-law speed); every other field
#: must be > 0.
ZERO_ALLOWED = {"kc1", "kphi1", "kc2", "kphi2", "lam", "ca", "c0", "rate_speed_min"}
#: A known range of rate-law speeds [m/s], so that each end can be tested alone (both NaN is the other valid case).
RATE_SPEED_RANGE = dict(rate_speed_min=0.001, rate_speed_max=0.2)
#: The end of the equilibrium branch of the paper's case with the default options, where Td reaches -W
#: (docs/model.md, "The equilibrium branch"), a slip before it and one past it.
BRANCH_END = 0.5357195094
BEFORE_BRANCH_END = 0.52
PAST_BRANCH_END = 0.56


def nan_equal(a, b):
    """Equal values, NaN equal to NaN, for scalars and arrays."""
    return np.array_equal(np.asarray(a), np.asarray(b), equal_nan=True)


# --- Result


def test_result_fields_are_finite_at_10_percent(solver):
    r = solver.solve(0.1)
    assert r.converged and r.status == tw.Status.CONVERGED
    assert tw.status_text(r.status) == "converged"
    assert [field.name for field in tw.result_fields] == list(FIELDS)
    for name in FIELDS:
        assert math.isfinite(getattr(r, name)), name
    assert r.slip == 0.1 and r.load == solver.wheel.load
    assert max(abs(x) for x in r.residual) < 1e-9
    assert r.iterations > 0 and r.evaluations > 0 and r.kinsol_flag >= 0
    assert 0.0 < r.td < r.driving_force  # a driving wheel at 10 % slip pulls


def test_result_is_read_only(solver):
    r = solver.solve(0.1)
    with pytest.raises(AttributeError):
        r.td = 0.0


def test_result_to_dict_repr_and_pickle(solver):
    r = solver.solve(0.1, sensitivities=tw.Sensitivities.OPERATING_POINT)
    d = r.to_dict()
    assert set(d) == set(FIELDS) | set(DIAGNOSTICS) | {"reason", "end_state", "end_qd", "end_s"}
    assert d["status"] is tw.Status.CONVERGED and d["td"] == r.td and d["residual"] == r.residual
    assert d["reason"] == "" and d["warnings"] == 0
    assert repr(r).startswith("Result(status=CONVERGED, slip=0.1, load=1520, peripheral_speed=0.0707, ")
    past = solver.try_solve(PAST_BRANCH_END)
    for result in (r, past):  # a converged one with sensitivities, and a failed one with its reason and end
        for other in (pickle.loads(pickle.dumps(result)), copy.deepcopy(result)):
            assert other.status == result.status and other.reason == result.reason
            assert other.warnings == result.warnings
            for key in d:
                mine, theirs = getattr(other, key), getattr(result, key)
                assert mine == theirs or nan_equal(mine, theirs), key
            assert nan_equal(other.sensitivity, result.sensitivity)
    assert np.isfinite(r.sensitivity[:, :3]).all() and np.isnan(past.sensitivity).all()


# --- errors


def test_solve_raises_past_the_branch_end(solver):
    assert solver.solve(BEFORE_BRANCH_END).converged
    with pytest.raises(tw.NoEquilibriumError) as info:
        solver.solve(PAST_BRANCH_END)
    error = info.value
    assert isinstance(error, RuntimeError)
    assert error.reason == "traction_limit"
    assert error.slip == PAST_BRANCH_END
    assert error.last_solved_slip == pytest.approx(BRANCH_END, abs=1e-9)
    assert f"no equilibrium at slip {PAST_BRANCH_END} (load 1520 N, peripheral speed 0.0707 m/s)" in str(error)
    assert f"the equilibrium branch ends at slip {BRANCH_END}" in str(error)


def test_try_solve_reports_the_branch_end(solver):
    r = solver.try_solve(PAST_BRANCH_END)
    assert r.status == tw.Status.TRACTION_LIMIT and not r.converged and tw.no_equilibrium(r.status)
    assert tw.status_text(r.status) == "traction limit" and "|Td| < W" in r.reason
    assert r.last_solved_slip == pytest.approx(BRANCH_END, abs=1e-9)
    theta_f, theta_r, td = r.end_state
    assert td == pytest.approx(-solver.wheel.load, rel=1e-9)  # the end: Td reaches -W
    assert 0.0 < theta_f < math.pi / 2 and abs(theta_r) < theta_f
    assert all(math.isnan(getattr(r, name)) for name in FIELDS if name not in ("slip", "load", "peripheral_speed"))
    assert repr(r) == f"Result(status=TRACTION_LIMIT, slip={PAST_BRANCH_END}, load=1520, peripheral_speed=0.0707, " \
                      f"last_solved_slip={BRANCH_END})"
    near = solver.solve(BRANCH_END - 1e-6)  # just before the end, Td is close to -W
    assert near.converged and -solver.wheel.load < near.td < -0.99 * solver.wheel.load


def test_no_equilibrium_is_true_for_the_ends_only():
    ends = {tw.Status.FOLD, tw.Status.TRACTION_LIMIT, tw.Status.CONTACT_VANISHES, tw.Status.SINKS_PAST_RADIUS,
            tw.Status.NO_REST_STATE}
    assert {status for status in tw.Status if tw.no_equilibrium(status)} == ends
    assert len({tw.status_text(status) for status in tw.Status}) == len(tw.Status)


def test_sinks_past_radius(solver):
    with pytest.raises(tw.NoEquilibriumError) as info:
        solver.solve(0.1, load=1e5)
    assert info.value.reason == "sinks_past_radius"
    assert "sinks to its axle at rest" in str(info.value)
    r = solver.try_solve(0.1, load=1e5)
    assert r.status == tw.Status.SINKS_PAST_RADIUS and "sinks to its axle" in r.reason
    assert math.isnan(r.last_solved_slip)  # at rest already: there is no branch


def test_solver_error_has_flag_and_message(paper):
    solver = tw.Solver(*paper, numerics=tw.NumericalOptions(max_iterations=1))
    with pytest.raises(tw.SolverError) as info:
        solver.solve(0.1)
    assert isinstance(info.value, RuntimeError)
    assert info.value.flag < 0
    assert "KINSOL" in info.value.message and info.value.message == str(info.value)


def test_bad_slip_and_load_raise_value_error(solver):
    for slip in (-1.1, 1.0, 1.5, math.nan, math.inf):
        with pytest.raises(ValueError, match=r"^slip = .* is invalid: must be in \[-1, 1\)"):
            solver.solve(slip)
        assert solver.try_solve(slip).status == tw.Status.INVALID_INPUT
    for load in (0.0, -1.0, math.nan, math.inf):
        with pytest.raises(ValueError, match="^load = "):
            solver.solve(0.1, load=load)


# --- parameters


@pytest.mark.parametrize("field", tw.Wheel.fields)
@pytest.mark.parametrize("bad", BAD_NUMBERS + [0.0])
def test_bad_wheel_field_raises_naming_it(paper, field, bad):
    wheel, terrain = paper
    values = wheel.to_dict()
    values[field] = bad
    with pytest.raises(ValueError, match=rf"^wheel\.{field} = .* is invalid: must be finite and > 0"):
        tw.Wheel(**values)
    setattr(wheel, field, bad)  # attributes are not checked until used
    with pytest.raises(ValueError, match=rf"^wheel\.{field} = "):
        tw.Solver(wheel, terrain)


@pytest.mark.parametrize("field", tw.Terrain.fields)
@pytest.mark.parametrize("bad", BAD_NUMBERS + [0.0])
def test_bad_terrain_field_raises_naming_it(paper, field, bad):
    wheel, terrain = paper
    values = {**terrain.to_dict(), **RATE_SPEED_RANGE}
    terrain = tw.Terrain(**values)
    values[field] = bad
    if bad == 0.0 and field in ZERO_ALLOWED:
        assert tw.Terrain(**values).to_dict()[field] == 0.0
        return
    with pytest.raises(ValueError, match=rf"^terrain\.{field} = .* is invalid: must be "):
        tw.Terrain(**values)
    setattr(terrain, field, bad)
    with pytest.raises(ValueError, match=rf"^terrain\.{field} = "):
        tw.Solver(wheel, terrain)


def test_rate_speed_range_is_unknown_or_a_range(paper):
    values = paper[1].to_dict()
    assert math.isnan(values["rate_speed_min"]) and math.isnan(values["rate_speed_max"])  # unknown by default
    assert tw.Terrain(**{**values, **RATE_SPEED_RANGE}).rate_speed_max == 0.2
    with pytest.raises(ValueError, match=r"^terrain\.rate_speed_max = nan is invalid: .* together with"):
        tw.Terrain(**{**values, "rate_speed_min": 0.001})
    with pytest.raises(ValueError, match=r"^terrain\.rate_speed_min = nan is invalid: .* together with"):
        tw.Terrain(**{**values, "rate_speed_max": 0.2})
    with pytest.raises(ValueError, match=r"^terrain\.rate_speed_max = 0\.25 is invalid: must be finite and > "):
        tw.Terrain(**{**values, "rate_speed_min": 0.25, "rate_speed_max": 0.25})


def test_terrain_must_resist_loading_and_unloading(paper):
    values = paper[1].to_dict()
    with pytest.raises(ValueError, match=r"terrain\.kc1 \+ terrain\.kphi1"):
        tw.Terrain(**{**values, "kc1": 0.0, "kphi1": 0.0})
    with pytest.raises(ValueError, match=r"terrain\.kc2 \+ terrain\.kphi2"):
        tw.Terrain(**{**values, "kc2": 0.0, "kphi2": 0.0})


def test_constructors_need_every_field_by_keyword(paper):
    wheel, _ = paper
    with pytest.raises(TypeError):
        tw.Wheel(load=1.0, radius=1.0, width=1.0)
    with pytest.raises(TypeError):
        tw.Wheel(1.0, 1.0, 1.0, 1.0)
    with pytest.raises(TypeError):
        tw.Wheel(**wheel.to_dict(), diameter=1.0)


@pytest.mark.parametrize(
    "record",
    [
        tw.presets.muro1993()[0],
        tw.presets.muro1993()[1],
        tw.Terrain(**{**tw.presets.muro1993()[1].to_dict(), **RATE_SPEED_RANGE}),
        tw.ModelOptions(switch_point=tw.SwitchPoint.MAX_STRESS, slip_sinkage_steps=7),
        tw.NumericalOptions(quadrature_nodes=40, tolerance=1e-10),
    ],
    ids=lambda r: type(r).__name__,
)
def test_records_round_trip(record):
    cls = type(record)
    assert pickle.loads(pickle.dumps(record)) == record
    assert copy.deepcopy(record) == record
    assert cls.from_dict(record.to_dict()) == record
    assert eval(repr(record), {**vars(tw), "nan": math.nan}) == record  # unknown fields print as nan
    assert repr(record).startswith(cls.__name__ + "(")
    assert list(record.to_dict()) == list(cls.fields)
    with pytest.raises(TypeError):
        hash(record)  # mutable: not hashable


def test_records_compare_by_value(paper):
    wheel, terrain = paper
    other = tw.Wheel(**wheel.to_dict())
    assert other == wheel and other is not wheel
    other.load += 1.0
    assert other != wheel
    assert wheel != terrain
    assert tw.ModelOptions() == tw.ModelOptions()
    other = next(plate for plate in tw.RutPlate if plate != tw.ModelOptions().rut_plate)
    assert tw.ModelOptions(rut_plate=other) != tw.ModelOptions()


def test_from_dict_rejects_missing_and_unknown_fields(paper):
    values = paper[0].to_dict()
    with pytest.raises(ValueError, match="missing field 'width'"):
        tw.Wheel.from_dict({k: v for k, v in values.items() if k != "width"})
    with pytest.raises(ValueError, match="unknown field 'diameter'"):
        tw.Wheel.from_dict({**values, "diameter": 1.0})
    with pytest.raises(ValueError, match=r"wheel\.radius"):
        tw.Wheel.from_dict({**values, "radius": -1.0})
    assert tw.ModelOptions.from_dict({}) == tw.ModelOptions()  # options have defaults


def test_option_validation():
    with pytest.raises(ValueError, match="options.slip_sinkage_steps"):
        tw.ModelOptions(slip_sinkage_steps=0)
    with pytest.raises(ValueError, match="numerics.quadrature_nodes"):
        tw.NumericalOptions(quadrature_nodes=1)
    with pytest.raises(ValueError, match="numerics.tolerance"):
        tw.NumericalOptions(tolerance=math.nan)
    with pytest.raises(TypeError):
        tw.ModelOptions(switch_point=0)


OPTION_VARIANTS = [
    (field, member)
    for field, enum in [
        ("switch_point", tw.SwitchPoint),
        ("velocity_effect", tw.VelocityEffect),
        ("slip_sinkage", tw.SlipSinkage),
        ("compaction_speed", tw.CompactionSpeed),
        ("rut_plate", tw.RutPlate),
        ("eccentricity_moment", tw.EccentricityMoment),
        ("resultant_angle", tw.ResultantAngle),
        ("corrected_entry", tw.CorrectedEntry),
    ]
    for member in enum
]


@pytest.mark.parametrize("field,member", OPTION_VARIANTS, ids=lambda v: getattr(v, "name", v))
def test_every_option_solves_at_10_percent(paper, field, member):
    options = tw.ModelOptions(**{field: member})
    assert getattr(options, field) is member
    solver = tw.Solver(*paper, options=options)
    assert solver.options == options
    r = solver.solve(0.1)
    assert r.converged and all(math.isfinite(getattr(r, name)) for name in FIELDS if name != "ld")


# --- Solver


def test_solver_properties_are_read_only(paper):
    wheel, terrain = paper
    solver = tw.Solver(wheel, terrain, tw.ModelOptions(), tw.NumericalOptions())
    assert solver.wheel == wheel and solver.terrain == terrain
    assert solver.options == tw.ModelOptions() and solver.numerics == tw.NumericalOptions()
    for name in ("wheel", "terrain", "options", "numerics"):
        view = getattr(solver, name)
        field = type(view.copy()).fields[0]
        with pytest.raises(AttributeError, match=rf"^Solver\.{name} is read-only: build a new Solver"):
            setattr(view, field, getattr(view, field))
    with pytest.raises(AttributeError, match="can also be passed to solve"):
        solver.wheel.load = 1.0
    with pytest.raises(AttributeError):
        solver.wheel = wheel
    modified = solver.wheel.copy()  # a modifiable copy, detached from the solver
    modified.load = 1.0
    assert modified.load == 1.0 and solver.wheel.load == wheel.load == 1520.0
    wheel.load = 2.0  # the solver copied its wheel too
    assert solver.wheel.load == 1520.0 and solver.solve(0.1).load == 1520.0
    assert repr(solver).startswith("Solver(wheel=Wheel(load=1520.0")


def test_solver_properties_copy_and_pickle_as_plain_values(paper):
    solver = tw.Solver(*paper)
    for name in ("wheel", "terrain", "options", "numerics"):
        view = getattr(solver, name)
        for plain in (copy.copy(view), copy.deepcopy(view), pickle.loads(pickle.dumps(view))):
            assert type(plain) is type(view.copy()) and plain == view
    plain = copy.copy(solver.wheel)
    plain.load = 1.0  # modifiable, detached
    assert solver.wheel.load == 1520.0


def test_load_defaults_to_the_wheel(solver):
    heavy = solver.solve(0.1, load=2000.0)
    assert heavy.load == 2000.0
    default = solver.solve(0.1)
    assert default.load == solver.wheel.load == 1520.0
    assert heavy.s > default.s  # a heavier wheel sinks deeper


def test_reset_and_continuation_agree(solver):
    warm = [solver.solve(s).td for s in (0.05, 0.1, 0.2)]
    solver.reset()
    cold = solver.solve(0.2).td
    assert cold == pytest.approx(warm[-1], rel=1e-9)


def test_evaluate_at_an_equilibrium(solver):
    r = solver.solve(0.1)
    f = solver.evaluate(0.1, r.theta_f, r.theta_r, r.td)
    assert f["domain"] is tw.Domain.INSIDE
    assert max(abs(x) for x in f["residual"]) < 1e-9
    assert f["load"] == pytest.approx(r.load, rel=1e-9)
    assert f["torque"] == pytest.approx(r.qd, rel=1e-12)
    assert f["compaction"] == pytest.approx(r.lcd, rel=1e-12)
    assert f["sinkage"] == pytest.approx(r.s, rel=1e-12)
    assert f["td_model"] == pytest.approx(r.td, rel=1e-9)
    outside = solver.evaluate(0.1, 2.0, r.theta_r, r.td)
    assert outside["domain"] is not tw.Domain.INSIDE


# --- distribution


def test_distribution_shapes(solver):
    r = solver.solve(0.1)
    d = solver.distribution(r)
    assert set(d) == {"theta", "sigma", "tau", "p", "q", "delta", "d", "jd", "vp"}
    for values in d.values():
        assert isinstance(values, np.ndarray) and values.shape == (101,) and values.dtype == np.float64
    assert d["theta"][0] == -r.theta_r and d["theta"][-1] == r.theta_f
    assert np.all(np.diff(d["theta"]) > 0)
    assert np.max(d["sigma"]) <= r.sigma_max * (1 + 1e-12)
    assert solver.distribution(r, points=7)["tau"].shape == (7,)


@pytest.mark.parametrize("slip", [0.0, 0.1, 0.3])
def test_distribution_reproduces_the_vertical_balance(solver, slip):
    r = solver.solve(slip)
    d = solver.distribution(r, points=20001)
    wheel = solver.wheel
    vertical = d["sigma"] * np.cos(d["theta"]) + d["tau"] * np.sin(d["theta"])  # eq. 21
    load = wheel.width * wheel.radius * trapezoid(vertical, d["theta"])
    torque = wheel.width * wheel.radius**2 * trapezoid(d["tau"], d["theta"])  # eq. 22
    assert load == pytest.approx(r.load, rel=1e-6)
    assert torque == pytest.approx(r.qd, rel=1e-6)


def test_distribution_rejects_failed_results_and_bad_points(solver):
    with pytest.raises(ValueError, match="did not converge"):
        solver.distribution(solver.try_solve(PAST_BRANCH_END))
    with pytest.raises(ValueError, match="points"):
        solver.distribution(solver.solve(0.1), points=1)


# --- sweeps and batches


def test_sweep_of_the_paper_case(paper_sweep):
    sweep = paper_sweep
    assert isinstance(sweep, tw.SweepResult) and len(sweep) == 61
    for name in FIELDS:
        values = getattr(sweep, name)
        assert values.shape == (61,) and values.dtype == np.float64
    assert np.array_equal(sweep.slip, PAPER_SLIPS)
    assert sweep.residual.shape == (61, 3)
    assert sweep.converged[sweep.slip < BRANCH_END].all()
    assert (sweep.status[sweep.slip > BRANCH_END] == tw.Status.TRACTION_LIMIT).all()
    assert sweep.last_solved_slip[sweep.slip > BRANCH_END] == pytest.approx(BRANCH_END, abs=1e-9)
    assert np.isnan(sweep.last_solved_slip[sweep.converged]).all()
    assert np.isnan(sweep.td[~sweep.converged]).all()
    assert np.isfinite(sweep.td[sweep.converged]).all()
    assert sweep.status_text[-1] == "traction limit"
    best = np.nanargmax(sweep.e4)
    assert abs(sweep.optimum.slip - sweep.slip[best]) <= 0.01
    assert sweep.optimum.e4 >= sweep.e4[best]
    assert sweep.td_max.td >= np.nanmax(sweep.td)
    assert "61 points" in repr(sweep)


def test_sweep_matches_single_solves(paper_sweep, solver):
    for k in (0, 10, 30):
        r = solver.solve(paper_sweep.slip[k])
        for name in FIELDS:
            # theta_n is the argmax of a smooth maximum of sigma: located to ~sqrt(machine epsilon)
            rel = 1e-6 if name == "theta_n" else 1e-8
            assert getattr(paper_sweep, name)[k] == pytest.approx(getattr(r, name), rel=rel, abs=1e-12), name


def test_sweep_marks_invalid_slips_without_raising(solver):
    slips = [-1.1, 0.05, 1.0, 0.1, 1.5, PAST_BRANCH_END, math.nan, math.inf, -math.inf]
    sweep = solver.sweep(slips)
    S = tw.Status
    expected = [S.INVALID_INPUT, S.CONVERGED, S.INVALID_INPUT, S.CONVERGED, S.INVALID_INPUT, S.TRACTION_LIMIT,
                S.INVALID_INPUT, S.INVALID_INPUT, S.INVALID_INPUT]
    assert sweep.status.tolist() == expected
    assert sweep.converged.tolist() == [False, True, False, True, False, False, False, False, False]
    assert nan_equal(sweep.slip, slips)  # the slip of every point, valid or not
    assert np.isnan(sweep.td[~sweep.converged]).all()
    assert sweep.td[3] == pytest.approx(solver.solve(0.1).td, rel=1e-9)
    assert sweep.status_text[0] == "invalid input"


def test_serial_and_threaded_sweeps_are_identical(paper_sweep, solver):
    threaded = solver.sweep(PAPER_SLIPS, threads=2)
    for name in FIELDS + DIAGNOSTICS:
        assert nan_equal(getattr(threaded, name), getattr(paper_sweep, name)), name
    assert threaded.optimum == paper_sweep.optimum
    assert threaded.td_max == paper_sweep.td_max


def test_sweep_input_validation(solver):
    with pytest.raises(TypeError, match="slips must be an array of numbers, not None"):
        solver.sweep(None)
    with pytest.raises(ValueError, match=r"1-D array, got shape \(2, 2\)"):
        solver.sweep(np.zeros((2, 2)))
    with pytest.raises(ValueError, match=r"1-D array, got shape \(\)"):
        solver.sweep(0.1)
    with pytest.raises(TypeError, match="slips must be an array of numbers"):
        solver.sweep(["a", "b"])
    with pytest.raises(TypeError, match="slips must be an array of numbers, not dict"):
        solver.sweep({})
    with pytest.raises(ValueError, match="threads = 0"):
        solver.sweep([0.1], threads=0)


def test_empty_sweep(solver):
    sweep = solver.sweep(np.array([]))
    assert len(sweep) == 0 and sweep.optimum is None and sweep.td_max is None
    assert sweep.to_records().shape == (0,)


def test_sweep_accepts_any_numeric_sequence(solver, paper_sweep):
    for slips in (PAPER_SLIPS[:3].tolist(), tuple(PAPER_SLIPS[:3]), PAPER_SLIPS[::-1][::-1][:3]):
        assert np.array_equal(solver.sweep(slips).td, paper_sweep.td[:3])
    assert np.array_equal(solver.sweep(np.array([0, 1])).slip, [0.0, 1.0])  # integers are converted
    strided = solver.sweep(PAPER_SLIPS[::10])  # a non-contiguous view
    assert strided.td[:3] == pytest.approx(paper_sweep.td[:30:10], rel=1e-8)


def test_progress_is_reported(solver):
    calls = []
    solver.sweep(np.linspace(0.0, 0.3, 301), threads=1, progress=lambda done, total: calls.append((done, total)))
    assert calls == [(301, 301)]  # a sweep is solved in one call
    calls.clear()
    n = 3000  # more points than one chunk of a batch
    solver.solve_batch(np.full(n, 0.1), np.linspace(1000.0, 2000.0, n), threads=1,
                       progress=lambda done, total: calls.append((done, total)))
    assert calls[-1] == (n, n)
    assert len(calls) > 1 and all(a[0] < b[0] for a, b in zip(calls, calls[1:]))

    def fail(done, total):
        raise KeyError("stop")

    with pytest.raises(KeyError, match="stop"):
        solver.sweep(np.linspace(0.0, 0.3, 301), threads=1, progress=fail)
    with pytest.raises(KeyError, match="stop"):
        solver.solve_batch([0.1], [1520.0], threads=1, progress=fail)


def test_solve_batch(solver):
    slips = np.array([0.1, 0.1, 0.2, 0.1, 1.2])
    loads = np.array([1520.0, 2000.0, 1000.0, -5.0, 1520.0])
    batch = solver.solve_batch(slips, loads, threads=2)
    assert isinstance(batch, tw.SweepResult) and batch.optimum is None and batch.td_max is None
    S = tw.Status
    assert batch.status.tolist() == [S.CONVERGED, S.CONVERGED, S.CONVERGED, S.INVALID_INPUT, S.INVALID_INPUT]
    assert np.array_equal(batch.load, loads)
    for k in range(3):
        r = tw.Solver(solver.wheel, solver.terrain).solve(slips[k], load=loads[k])
        assert batch.td[k] == pytest.approx(r.td, rel=1e-8)
    with pytest.raises(ValueError, match="differ in length: 2, 1 and 2"):
        solver.solve_batch([0.1, 0.2], [1520.0])
    with pytest.raises(ValueError, match="differ in length: 1, 1 and 2"):
        solver.solve_batch([0.1], [1520.0], peripheral_speeds=[0.07, 0.08])
    odd = solver.solve_batch([0.1, 0.1, 0.1, math.nan], [math.nan, math.inf, 1520.0, 1520.0],
                             peripheral_speeds=[0.0707, 0.0707, math.nan, 0.0707])
    assert (odd.status == S.INVALID_INPUT).all()  # each point alone, none raises


def test_solve_batch_at_other_peripheral_speeds(solver):
    speeds = np.array([0.0707, 0.2, 0.5])
    batch = solver.solve_batch(np.full(3, 0.1), np.full(3, 1520.0), peripheral_speeds=speeds, threads=1)
    assert batch.converged.all() and np.array_equal(batch.peripheral_speed, speeds)
    for k, speed in enumerate(speeds):
        r = solver.solve(0.1, peripheral_speed=speed)
        assert batch.td[k] == pytest.approx(r.td, rel=1e-8)
        assert r.speed == pytest.approx(speed * 0.9, rel=1e-14)  # eq. 2: V = (1 - i_d) R omega
    # faster loading stiffens the soil (the velocity effect of eq. 16): less sinkage
    assert np.all(np.diff(batch.s) < 0)


# --- containers


def test_to_dict_and_records(paper_sweep):
    d = paper_sweep.to_dict()
    assert list(d) == list(FIELDS + DIAGNOSTICS)
    records = paper_sweep.to_records()
    assert records.shape == (61,)
    assert records.dtype.names == (*FIELDS, *DIAGNOSTICS[:-1], *RESIDUAL_COLUMNS)
    assert nan_equal(records["td"], paper_sweep.td)
    assert np.array_equal(records["status"], paper_sweep.status)
    assert nan_equal(records["residual_exit"], paper_sweep.residual[:, 1])


def test_to_dataframe(paper_sweep):
    import pandas as pd

    df = paper_sweep.to_dataframe()
    assert isinstance(df, pd.DataFrame) and df.shape == (61, len(FIELDS) + len(DIAGNOSTICS) - 1 + 3)
    assert nan_equal(df["e4"].to_numpy(), paper_sweep.e4)
    assert isinstance(df["status"].dtype, pd.CategoricalDtype)
    assert list(df["status"].cat.categories) == [tw.status_text(s) for s in tw.Status]
    assert (df["status"] == "converged").sum() == paper_sweep.converged.sum()
    assert df.attrs["units"]["td"] == "N" and df.attrs["units"]["residual_exit"] == "-"
    assert df.attrs["fields"]["ed"]["symbol"] == "ed" and df.attrs["fields"]["efficiency"]["symbol"] == "Ed"
    # every column is named in the glossary: an output or a diagnostic, with its meaning in the metadata
    glossary = {f.name for f in tw.result_fields} | {f.name for f in tw.diagnostic_fields}
    assert set(df.columns) <= glossary and set(df.columns) == set(df.attrs["fields"])
    inputs = df.attrs["inputs"]
    wheel, terrain = tw.presets.muro1993()
    known = {key: value for key, value in terrain.to_dict().items() if not math.isnan(value)}
    assert inputs["wheel"] == wheel.to_dict() and inputs["terrain"] == known  # the unknown rate-law range left out
    assert len(known) == len(tw.Terrain.fields) - 2
    assert inputs["options"]["switch_point"] == "MAX_DEFORMATION" and inputs["terrawheel"] == tw.__version__
    assert inputs["numerics"] == tw.NumericalOptions().to_dict()


def test_to_dataframe_without_pandas(paper_sweep, monkeypatch):
    monkeypatch.setitem(sys.modules, "pandas", None)
    with pytest.raises(ImportError, match="pip install pandas"):
        paper_sweep.to_dataframe()


def test_version():
    assert tw.__version__ == "0.1.0"


# --- type stubs


def stub_classes():
    """Class name -> (base names, annotated and assigned names) of terrawheel/_core.pyi."""
    import ast
    import pathlib

    tree = ast.parse((pathlib.Path(tw.__file__).parent / "_core.pyi").read_text(encoding="utf-8"))
    classes = {}
    for node in tree.body:
        if isinstance(node, ast.ClassDef):
            names = {target.id for item in node.body if isinstance(item, ast.Assign) for target in item.targets}
            names |= {item.target.id for item in node.body if isinstance(item, ast.AnnAssign)}
            names |= {item.name for item in node.body if isinstance(item, ast.FunctionDef)}
            classes[node.name] = ({ast.unparse(base) for base in node.bases}, names)
    return classes


def test_type_stubs_match_the_module():
    classes = stub_classes()
    for enum in (tw.Status, tw.Warning, tw.Sensitivities, tw.Domain, tw.SwitchPoint, tw.CompactionSpeed):
        assert classes[enum.__name__][1] == set(enum.__members__), enum.__name__
    for record in (tw.Wheel, tw.Terrain, tw.ModelOptions, tw.NumericalOptions):
        assert set(record.fields) <= classes[record.__name__][1], record.__name__
    result = classes["Result"][1]
    assert set(FIELDS) | {"status", "reason", "warnings", "end_state", "sensitivity", "derivative"} <= result
    assert {"solve", "try_solve", "sweep", "solve_batch", "distribution", "evaluate"} <= classes["Solver"][1]


def test_every_numerical_option_is_a_keyword():
    # the table of NumericalOptions drives the binding: max_evaluations, named by WORK_LIMIT's messages, is settable
    numerics = tw.NumericalOptions(max_evaluations=10)
    assert numerics.max_evaluations == 10 and "max_evaluations" in tw.NumericalOptions.fields
    assert tw.NumericalOptions.from_dict(numerics.to_dict()) == numerics
    with pytest.raises(ValueError, match=r"^numerics\.max_evaluations = 9 is invalid: must be an integer in \[10, "):
        tw.NumericalOptions(max_evaluations=9)


@pytest.mark.parametrize("record", [tw.Wheel, tw.Terrain, tw.ModelOptions, tw.NumericalOptions, tw.TableBox,
                                    tw.TableResolution, tw.BekkerSoil, tw.ReeceSoil, tw.WongReeceOptions])
def test_record_signature_names_every_field(record):
    import inspect

    parameters = inspect.signature(record).parameters
    assert tuple(parameters) == record.fields
    assert all(p.kind is inspect.Parameter.KEYWORD_ONLY for p in parameters.values())
    assert all(p.annotation in (float, int) or issubclass(p.annotation, enum.Enum) for p in parameters.values())
    defaults = {name: p.default for name, p in parameters.items() if p.default is not inspect.Parameter.empty}
    if defaults and len(defaults) == len(parameters):  # a record of settings: the defaults build the default record
        assert record(**defaults) == record()
    assert "pybind11_detail" not in pydoc.render_doc(record, renderer=pydoc.plaintext)


def test_a_derivative_not_requested_raises_and_says_what_to_request():
    wheel, terrain = tw.presets.muro1993()
    solver = tw.Solver(wheel, terrain)
    with pytest.raises(ValueError, match=r"d\(td\)/d\(slip\) was not computed.*Sensitivities.OPERATING_POINT"):
        solver.solve(0.1).derivative("td", "slip")
    some = solver.solve(0.1, sensitivities=tw.Sensitivities.OPERATING_POINT)
    assert math.isfinite(some.derivative("td", "slip")) and math.isfinite(some.derivative("qd", "load"))
    with pytest.raises(ValueError, match="Sensitivities.ALL"):
        some.derivative("td", "kphi1")  # a terrain constant: ALL only
    assert math.isfinite(solver.solve(0.1, sensitivities=tw.Sensitivities.ALL).derivative("td", "kphi1"))
    failed = solver.try_solve(0.9, sensitivities=tw.Sensitivities.ALL)  # past the end of the branch
    assert not failed.converged and math.isnan(failed.derivative("td", "slip"))
    with pytest.raises(ValueError, match="output = 'nope'"):
        some.derivative("nope", "slip")


def test_states_the_paper_does_not_show_are_named_in_the_warnings():
    """docs/model.md, "States the paper does not show": a rut that gets shallower with |slip|, a rebound beyond the
    static sinkage; checked against the slope of s from the sensitivities and against u0 and s0."""
    falls, rebound = tw.Warning.SINKAGE_FALLS_WITH_SLIP, tw.Warning.REBOUND_EXCEEDS_SINKAGE
    wheel, terrain = tw.presets.muro1993()
    paper = tw.Solver(wheel, terrain).sweep(np.r_[np.linspace(0.01, 0.53, 27), -np.linspace(0.01, 0.7, 24)],
                                            sensitivities=tw.Sensitivities.OPERATING_POINT)
    soft = tw.Solver(tw.Wheel(**{**wheel.to_dict(), "width": 0.19}),
                     tw.Terrain(**{**terrain.to_dict(), "kc1": terrain.kc1 / 2})).sweep(
        np.linspace(0.01, 0.6, 30), sensitivities=tw.Sensitivities.OPERATING_POINT)
    for sweep in (paper, soft):
        ok = sweep.converged
        flags = np.array([int(w) for w in sweep.warnings])
        slope = sweep.derivative("s", "slip") * np.sign(sweep.slip)  # ds/d|i|
        assert np.array_equal((flags & falls) != 0, ok & (slope < 0))
        assert np.array_equal((flags & rebound) != 0, ok & (sweep.u0 > sweep.s0))
    driven = paper.slip > 0
    assert not np.any(np.array([int(w) for w in paper.warnings])[driven] & falls)  # the paper's rut deepens
    assert np.any((np.array([int(w) for w in soft.warnings]) & falls) != 0)  # the softer soil's does not
    assert np.any((np.array([int(w) for w in paper.warnings]) & rebound) != 0)  # braked beyond ~48 %
    assert tw.Solver(wheel, terrain).solve(0.0).warnings & falls == 0  # slip 0: the slope is singular, not flagged
