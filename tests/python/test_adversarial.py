# SPDX-License-Identifier: MIT
"""Adversarial input beyond test_api.py: wrong types, odd arrays, extreme magnitudes, mixed sweeps, the branch end.

Every call either gives a clean error (TypeError for a wrong type, ValueError for an invalid value, the documented
NoEquilibriumError / SolverError) or a clean status, never a crash, a hang or a non-finite value in a converged
result; sweeps across the end of the equilibrium branch never jump to another root.
"""

import math
import time
import warnings

import numpy as np
import pytest

import terrawheel as tw
from terrawheel.sweep import FIELDS


def nan_equal(a, b, rel=0.0):
    """Equal arrays to `rel`, NaN equal to NaN."""
    return np.allclose(a, b, rtol=rel, atol=0.0, equal_nan=True)

#: The paper's case with the default options: the branch ends where Td reaches -W (docs/model.md, "The equilibrium
#: branch"), located to about 1e-10 in slip, whatever was solved before.
BRANCH_END = 0.5357195094
END_ACCURACY = 1e-9
#: The reason of a NoEquilibriumError for each status that says no equilibrium exists.
REASONS = {
    tw.Status.FOLD: "fold",
    tw.Status.TRACTION_LIMIT: "traction_limit",
    tw.Status.CONTACT_VANISHES: "contact_vanishes",
    tw.Status.SINKS_PAST_RADIUS: "sinks_past_radius",
    tw.Status.NO_REST_STATE: "no_rest_state",
}
#: The inputs of a Result, given back whether or not it converged.
INPUTS = ("slip", "load", "peripheral_speed")
TOLERANCE = tw.NumericalOptions().tolerance

#: Values that are not numbers, for any float or int argument.
NOT_NUMBERS = ["0.16", None, [0.16], (0.16,), {"x": 0.16}, 0.16j, object(), b"1", np.array([0.16])]
#: Values that are numbers (numpy scalars, a 0-d array, bool): accepted as float(value).
NUMBER_LIKE = [np.float64(0.5), np.float32(0.5), np.int64(1), np.int32(1), np.uint8(1), np.array(0.5), True]
EXTREMES = [1e300, 1e-300]


@pytest.fixture
def paper_dict(paper):
    wheel, terrain = paper
    return wheel.to_dict(), terrain.to_dict()


def assert_clean(result, solver):
    """A Result is either converged with every output finite, its warnings those of its values and its equilibrium
    solved, or failed with a reason and NaN outputs."""
    assert isinstance(result.status, tw.Status)
    if not result.converged:
        assert result.reason and result.warnings == 0
        assert all(math.isnan(getattr(result, name)) for name in FIELDS if name not in INPUTS)
        return
    assert result.reason == ""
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
    extrapolated = result.max_loading_speed > solver.terrain.rate_speed_max  # False while the range is unknown
    assert bool(result.warnings & tw.Warning.RATE_LAW_EXTRAPOLATED) == extrapolated
    assert bool(result.warnings & tw.Warning.REBOUND_EXCEEDS_SINKAGE) == (result.u0 > result.s0)
    assert abs(result.td) < result.load
    assert max(abs(x) for x in result.residual) <= 10 * solver.numerics.tolerance


def solve_or_documented_error(solver, slip, load=None):
    """solve(): a converged Result or a documented error, consistent with try_solve on a fresh solver."""
    fresh = tw.Solver(solver.wheel.copy(), solver.terrain.copy(), solver.options.copy(), solver.numerics.copy())
    expected = fresh.try_solve(slip, load)
    try:
        result = solver.solve(slip, load)
    except tw.NoEquilibriumError as error:
        assert tw.no_equilibrium(expected.status) and error.reason == REASONS[expected.status]
        assert error.slip == slip and expected.reason in str(error)
        assert error.last_solved_slip == pytest.approx(expected.last_solved_slip, abs=END_ACCURACY, nan_ok=True)
        return None
    except tw.SolverError as error:
        assert isinstance(error.flag, int) and error.message
        assert expected.status in (tw.Status.SOLVER_FAILURE, tw.Status.WORK_LIMIT)
        return None
    assert_clean(result, solver)
    assert expected.converged and expected.td == pytest.approx(result.td, rel=1e-9, abs=1e-9 * result.load)
    return result


# --- wrong types for every constructor argument


@pytest.mark.parametrize("bad", NOT_NUMBERS, ids=repr)
@pytest.mark.parametrize("record,field", [("wheel", f) for f in tw.Wheel.fields] + [("terrain", f) for f in tw.Terrain.fields])
def test_records_reject_non_numbers(paper_dict, record, field, bad):
    cls, values = (tw.Wheel, paper_dict[0]) if record == "wheel" else (tw.Terrain, paper_dict[1])
    with pytest.raises(TypeError):
        cls(**{**values, field: bad})
    obj = cls(**values)
    with pytest.raises(TypeError):
        setattr(obj, field, bad)
    assert obj == cls(**values)  # a failed assignment changes nothing
    with pytest.raises(TypeError):
        cls.from_dict({**values, field: bad})


@pytest.mark.parametrize("value", NUMBER_LIKE, ids=repr)
@pytest.mark.parametrize("field", ["radius", "kappa", "ca"])
def test_records_accept_numpy_scalars_and_bool_as_floats(paper_dict, field, value):
    record = tw.Wheel if field in tw.Wheel.fields else tw.Terrain
    values = paper_dict[0] if record is tw.Wheel else paper_dict[1]
    obj = record(**{**values, field: value})
    assert getattr(obj, field) == float(value) and type(getattr(obj, field)) is float


def test_false_is_zero_and_validated(paper_dict):
    with pytest.raises(ValueError, match=r"wheel\.radius = 0 is invalid"):
        tw.Wheel(**{**paper_dict[0], "radius": False})
    assert tw.Terrain(**{**paper_dict[1], "ca": False}).ca == 0.0  # ca may be 0


@pytest.mark.parametrize(
    "field,bad",
    [
        ("switch_point", "MAX_STRESS"),
        ("switch_point", None),
        ("switch_point", tw.RutPlate.WHEEL_ADVANCE),  # a member of another option
        ("velocity_effect", 1),
        ("slip_sinkage_steps", 7.0),
        ("slip_sinkage_steps", "7"),
        ("slip_sinkage_steps", None),
        ("slip_sinkage_steps", 10**30),
        ("rut_plate", 0.0),
    ],
    ids=repr,
)
def test_model_options_reject_wrong_types(field, bad):
    with pytest.raises(TypeError):
        tw.ModelOptions(**{field: bad})
    with pytest.raises(TypeError):
        tw.ModelOptions.from_dict({field: bad})


@pytest.mark.parametrize(
    "field,bad",
    [("quadrature_nodes", 24.0), ("quadrature_nodes", "24"), ("tolerance", "1e-9"), ("tolerance", None),
     ("tolerance", 1e-9j), ("max_iterations", 3.5), ("max_iterations", [30]), ("max_iterations", 2**70)],
    ids=repr,
)
def test_numerical_options_reject_wrong_types(field, bad):
    with pytest.raises(TypeError):
        tw.NumericalOptions(**{field: bad})


def test_integer_options_accept_numpy_integers_and_bool():
    assert tw.ModelOptions(slip_sinkage_steps=np.int64(7)).slip_sinkage_steps == 7
    assert tw.NumericalOptions(quadrature_nodes=np.int32(40)).quadrature_nodes == 40
    assert tw.NumericalOptions(max_iterations=True).max_iterations == 1


@pytest.mark.parametrize(
    "args,kwargs",
    [
        (("terrain", "wheel"), {}),  # swapped
        (("wheel_dict", "terrain"), {}),
        ((None, "terrain"), {}),
        (("wheel", None), {}),
        (("wheel", "terrain"), {"options": None}),
        (("wheel", "terrain"), {"numerics": None}),
        (("wheel", "terrain"), {"options": tw.NumericalOptions()}),
        (("wheel", "terrain"), {"numerics": tw.ModelOptions()}),
        (("wheel", "terrain", tw.ModelOptions(), tw.NumericalOptions(), 1), {}),
        (("wheel", "terrain"), {"load": 1.0}),
    ],
)
def test_solver_rejects_wrong_arguments(paper, args, kwargs):
    wheel, terrain = paper
    named = {"wheel": wheel, "terrain": terrain, "wheel_dict": wheel.to_dict()}
    with pytest.raises(TypeError):
        tw.Solver(*(named.get(a, a) if isinstance(a, str) else a for a in args), **kwargs)


# --- wrong types for every method argument


@pytest.mark.parametrize("bad", NOT_NUMBERS, ids=repr)
def test_methods_reject_non_numbers(solver, bad):
    for call in (
        lambda: solver.solve(bad),
        lambda: solver.try_solve(bad),
        lambda: solver.evaluate(bad, 0.6, 0.2, 0.0),
        lambda: solver.evaluate(0.1, bad, 0.2, 0.0),
        lambda: solver.evaluate(0.1, 0.6, bad, 0.0),
        lambda: solver.evaluate(0.1, 0.6, 0.2, bad),
    ):
        with pytest.raises(TypeError):
            call()
    if bad is not None:  # load=None is the documented default
        for call in (lambda: solver.solve(0.1, bad), lambda: solver.try_solve(0.1, load=bad),
                     lambda: solver.evaluate(0.1, 0.6, 0.2, 0.0, load=bad)):
            with pytest.raises(TypeError):
                call()
    assert solver.solve(0.1).td == pytest.approx(tw.Solver(solver.wheel, solver.terrain).solve(0.1).td, rel=1e-9)


@pytest.mark.parametrize(
    "slip,load",
    [(np.float64(0.1), np.float64(1520.0)), (np.float32(0.1), np.float32(1520.0)), (np.int64(0), np.int64(1520)),
     (np.int8(0), np.uint16(1520)), (np.array(0.1), np.array(1520.0))],
    ids=lambda v: type(v).__name__,
)
def test_methods_accept_numpy_scalars(solver, slip, load):
    r = solver.solve(slip, load)
    assert r.slip == float(slip) and r.load == float(load)
    assert r.td == pytest.approx(tw.Solver(solver.wheel, solver.terrain).solve(float(slip)).td, rel=1e-9)


def test_bool_slip_is_a_number(solver):
    assert solver.solve(False).slip == 0.0
    with pytest.raises(ValueError, match=r"^slip = 1 is invalid"):
        solver.solve(True)


@pytest.mark.parametrize("bad", ["2", 2.0, 2.5, np.float64(2.0), [2], 10**30], ids=repr)
def test_threads_must_be_an_int(solver, bad):
    with pytest.raises(TypeError):
        solver.sweep([0.1], threads=bad)
    with pytest.raises(TypeError):
        solver.solve_batch([0.1], [1520.0], threads=bad)


@pytest.mark.parametrize("threads", [-1, -(2**31)])
def test_negative_threads(solver, threads):
    with pytest.raises(ValueError, match="threads = "):
        solver.sweep([0.1], threads=threads)


def test_threads_accept_numpy_int_and_many(solver):
    ref = solver.sweep([0.05, 0.1], threads=1)
    for threads in (np.int64(2), True, 64):
        assert np.array_equal(solver.sweep([0.05, 0.1], threads=threads).td, ref.td)


@pytest.mark.parametrize("progress", [5, "progress", lambda: None, lambda done: None], ids=repr)
def test_bad_progress_callbacks_raise_type_error(solver, progress):
    with pytest.raises(TypeError):
        solver.sweep([0.1, 0.2], progress=progress)
    assert solver.sweep([0.1], progress=None).converged.all()


@pytest.mark.parametrize("bad", [None, "result", 0.1, "wheel"], ids=repr)
def test_distribution_rejects_non_results(solver, paper, bad):
    with pytest.raises(TypeError):
        solver.distribution(paper[0] if bad == "wheel" else bad)


@pytest.mark.parametrize("points", [10.0, "10", None, 2**70, [10]], ids=repr)
def test_distribution_points_must_be_an_int(solver, points):
    with pytest.raises(TypeError):
        solver.distribution(solver.solve(0.1), points=points)


@pytest.mark.parametrize("points", [0, -5, True, 1_000_001, 2**31 - 1])
def test_distribution_points_out_of_range(solver, points):
    with pytest.raises(ValueError, match="points"):
        solver.distribution(solver.solve(0.1), points=points)


def test_forged_result_states_raise_cleanly(solver):
    state = solver.solve(0.1).__getstate__()
    for forged, error in [
        (state[:3], RuntimeError),  # too short
        (("converged",) + state[1:], RuntimeError),
        ((0, state[1][:3]) + state[2:], IndexError),  # too few fields
    ]:
        result = tw.Result.__new__(tw.Result)
        with pytest.raises(error):
            result.__setstate__(forged)
    result = tw.Result.__new__(tw.Result)
    result.__setstate__((99,) + state[1:])  # not a Status: accepted, but reading it raises
    with pytest.raises(ValueError, match="99 is not a valid Status"):
        result.status
    assert not result.converged
    with pytest.raises(ValueError, match="did not converge"):
        solver.distribution(result)
    with pytest.raises(TypeError):
        tw.Result()


@pytest.mark.parametrize(
    "slip,theta_f,theta_r,td,load",
    [
        (math.nan, 0.6, 0.2, 0.0, None),
        (1.0, 0.6, 0.2, 0.0, None),
        (-5.0, 0.6, 0.2, 0.0, None),
        (0.1, math.nan, math.nan, math.nan, None),
        (0.1, 0.6, 0.2, math.inf, None),
        (0.1, 0.6, 0.2, -1e300, None),
        (0.1, 1e300, -1e300, 0.0, None),
        (0.1, 0.6, 0.2, 0.0, 0.0),
        (0.1, 0.6, 0.2, 0.0, -1.0),
        (0.1, 0.6, 0.2, 0.0, math.nan),
        (0.1, 5e-324, 0.0, 0.0, None),
    ],
)
def test_evaluate_never_crashes(solver, slip, theta_f, theta_r, td, load):
    f = solver.evaluate(slip, theta_f, theta_r, td, load)
    assert isinstance(f["domain"], tw.Domain)
    if f["domain"] == tw.Domain.INSIDE:
        assert all(math.isfinite(x) for x in f["residual"])


# --- arrays for sweep and solve_batch


@pytest.mark.parametrize(
    "slips,loads,error",
    [
        (np.zeros((2, 1)), np.ones((2, 1)), ValueError),
        (np.full((2, 2), 0.1), [1.0, 1.0], ValueError),
        (0.1, 1520.0, ValueError),
        (np.array(0.1), [1520.0], ValueError),
        ([0.1], np.array(1520.0), ValueError),
        ([], [1520.0], ValueError),
        ([0.1, 0.2, 0.3], [1520.0, 1520.0], ValueError),
        ([[0.1], [0.2, 0.3]], [1.0, 1.0], TypeError),  # ragged
        (np.array([0.1, "a"], dtype=object), [1.0, 1.0], TypeError),
        ((x for x in [0.1]), [1.0], TypeError),
        ([0.1], b"\x00", TypeError),
    ],
)
def test_batch_rejects_bad_arrays(solver, slips, loads, error):
    with pytest.raises(error):
        solver.solve_batch(slips, loads)


def test_none_in_an_object_array_is_an_invalid_point(solver):
    batch = solver.solve_batch([0.1, 0.2], np.array([1520.0, None], dtype=object))  # None becomes NaN
    assert batch.status.tolist() == [tw.Status.CONVERGED, tw.Status.INVALID_INPUT] and math.isnan(batch.load[1])


@pytest.mark.parametrize("shape", [(0, 3), (3, 1), (1, 1, 1)])
def test_sweep_rejects_other_shapes(solver, shape):
    with pytest.raises(ValueError, match=r"1-D array, got shape"):
        solver.sweep(np.full(shape, 0.1))


def test_empty_batch(solver):
    batch = solver.solve_batch(np.array([]), np.array([]))
    assert len(batch) == 0 and batch.residual.shape == (0, 3)


SLIPS = np.round(np.linspace(0.0, 0.34, 35), 12)


@pytest.fixture(scope="module")
def reference():
    """A contiguous float64 sweep of SLIPS and a batch at two loads."""
    solver = tw.Solver(*tw.presets.muro1993())
    loads = np.where(np.arange(len(SLIPS)) % 2, 1520.0, 1200.0)
    return solver.sweep(SLIPS, threads=1), solver.solve_batch(SLIPS, loads, threads=1), loads


def layouts(values):
    """The same values as other array layouts: reversed twice, strided column, Fortran column, big-endian, object."""
    table = np.stack([values, -values], axis=1)  # (n, 2), C order: a column is strided
    return {
        "double reversal": values[::-1].copy()[::-1],
        "strided column": table[:, 0],
        "fortran column": np.asfortranarray(table)[:, 0],
        "big-endian": values.astype(">f8"),
        "object": values.astype(object),
        "list": values.tolist(),
        "memoryview": memoryview(np.ascontiguousarray(values)),
    }


@pytest.mark.parametrize("layout", list(layouts(SLIPS)))
def test_any_layout_gives_the_same_sweep(solver, reference, layout):
    sweep = solver.sweep(layouts(SLIPS)[layout], threads=2)
    assert np.array_equal(sweep.slip, SLIPS)
    for name in FIELDS:
        assert np.array_equal(getattr(sweep, name), getattr(reference[0], name), equal_nan=True), name


@pytest.mark.parametrize("layout", ["strided column", "big-endian", "object"])
def test_any_layout_gives_the_same_batch(solver, reference, layout):
    _, batch_ref, loads = reference
    batch = solver.solve_batch(layouts(SLIPS)[layout], layouts(loads)[layout], threads=2)
    assert np.array_equal(batch.load, loads) and np.array_equal(batch.td, batch_ref.td, equal_nan=True)


def test_reversed_view_keeps_the_order_and_the_states(solver, reference):
    backwards = solver.sweep(SLIPS[::-1], threads=2)
    assert np.array_equal(backwards.slip, SLIPS[::-1])
    assert backwards.converged.all()
    # continuation downwards reaches the same states within the solver tolerance
    np.testing.assert_allclose(backwards.td[::-1], reference[0].td, rtol=0, atol=1e-8 * 1520.0)
    np.testing.assert_allclose(backwards.theta_f[::-1], reference[0].theta_f, rtol=0, atol=1e-9)


def test_float32_and_integer_arrays_are_converted(solver):
    slips32 = np.array([0.05, 0.1, 0.2], dtype=np.float32)
    sweep = solver.sweep(slips32)
    assert np.array_equal(sweep.slip, slips32.astype(np.float64))  # the float32 values exactly
    assert np.array_equal(sweep.td, solver.sweep(slips32.astype(np.float64)).td)
    batch = solver.solve_batch(np.array([0, 0], dtype=np.uint8), np.array([1520, 1000], dtype=np.int64))
    assert batch.converged.all() and np.array_equal(batch.load, [1520.0, 1000.0])
    flags = solver.sweep(np.array([False, True]))  # bools are 0 and 1
    assert flags.status.tolist() == [tw.Status.CONVERGED, tw.Status.INVALID_INPUT]


# --- extreme magnitudes


def extreme_cases():
    wheel, terrain = tw.presets.muro1993()
    for record, values in (("wheel", wheel.to_dict()), ("terrain", terrain.to_dict())):
        for field in values:
            for value in EXTREMES:
                yield pytest.param(record, field, value, id=f"{field}={value:g}")


@pytest.mark.parametrize("record,field,value", list(extreme_cases()))
def test_extreme_parameter_gives_a_clean_error_or_status(paper_dict, record, field, value):
    wheel_values, terrain_values = paper_dict
    if field.startswith("rate_speed_"):  # one end of a known range (both unknown is the default)
        terrain_values = {**terrain_values, "rate_speed_min": 0.001, "rate_speed_max": 0.2}
    values = wheel_values if record == "wheel" else terrain_values
    try:
        obj = (tw.Wheel if record == "wheel" else tw.Terrain)(**{**values, field: value})
    except ValueError as error:  # an exponent (or tan phi) beyond its valid range, or an empty rate-speed range
        assert f"{record}.{'rate_speed_max' if field.startswith('rate_speed_') else field} = " in str(error)
        return
    wheel = obj if record == "wheel" else tw.Wheel(**wheel_values)
    terrain = obj if record == "terrain" else tw.Terrain(**terrain_values)
    solver = tw.Solver(wheel, terrain)
    start = time.perf_counter()
    for slip in (0.0, 0.1, 0.3):
        assert_clean(solver.try_solve(slip), solver)
        solve_or_documented_error(solver, slip)
    sweep = solver.sweep([0.0, 0.1, 0.3, 0.9], threads=2)
    ok = sweep.converged
    assert np.isfinite(sweep.td[ok]).all() and np.isnan(sweep.td[~ok]).all()
    assert np.all(np.abs(sweep.td[ok]) < wheel.load)
    assert time.perf_counter() - start < 60.0  # no hang


@pytest.mark.parametrize("load", [1e300, 1e-300, 5e-324, 1e-30, 1e12])
def test_extreme_load(solver, load):
    assert_clean(solver.try_solve(0.1, load), solver)
    solve_or_documented_error(solver, 0.1, load)
    assert_clean(solver.try_solve(0.1), solver)  # back to the wheel's load


@pytest.mark.parametrize("slip", [5e-324, 1e-300, 1e-12, 1.0 - 2**-53, 0.999])
def test_extreme_slip(solver, slip):
    result = solver.try_solve(slip)
    assert result.slip == slip
    assert_clean(result, solver)
    if slip < 1e-6:  # the same state as at slip 0
        assert result.td == pytest.approx(solver.solve(0.0).td, rel=1e-6)
    else:  # far past the end of the branch
        assert result.status == tw.Status.TRACTION_LIMIT
        assert result.last_solved_slip == pytest.approx(BRANCH_END, abs=END_ACCURACY)


@pytest.mark.parametrize(
    "numerics",
    [
        dict(tolerance=1e-15),
        dict(tolerance=1e-3),
        dict(quadrature_nodes=2),
        dict(quadrature_nodes=256),
        dict(max_iterations=10000),
        dict(max_iterations=1, tolerance=1e-3),
    ],
    ids=repr,
)
def test_extreme_numerics(paper, numerics):
    solver = tw.Solver(*paper, numerics=tw.NumericalOptions(**numerics))
    for slip in (0.0, 0.1, 0.3, 0.55):
        assert_clean(solver.try_solve(slip), solver)


# --- sweeps with invalid points


def test_invalid_slips_are_marked_and_valid_ones_still_come_back(solver):
    valid = np.round(np.linspace(0.0, 0.3, 31), 12)
    slips = []
    for k, s in enumerate(valid):  # an invalid slip after every valid one, across several sweep blocks
        slips += [s, (-1.5, 1.0, 2.0, -1.0000001, 1e300)[k % 5]]
    slips = np.array(slips)
    for threads in (1, 3):
        sweep = solver.sweep(slips, threads=threads)
        assert np.array_equal(sweep.slip, slips)
        invalid = (slips < -1) | (slips >= 1)
        assert (sweep.status[invalid] == tw.Status.INVALID_INPUT).all()
        assert (sweep.status[~invalid] == tw.Status.CONVERGED).all()
        for name in FIELDS:
            if name not in INPUTS:
                assert np.isnan(getattr(sweep, name)[invalid]).all(), name
        assert (sweep.iterations[invalid] == 0).all() and np.isnan(sweep.last_solved_slip[invalid]).all()
        assert np.isnan(sweep.residual[invalid]).all()
        for s, td in zip(slips[~invalid], sweep.td[~invalid]):
            assert td == pytest.approx(tw.Solver(solver.wheel, solver.terrain).solve(s).td, rel=1e-8), s
        assert sweep.optimum is not None and 0.0 <= sweep.optimum.slip <= 0.3


def test_non_finite_points_are_marked_and_the_others_still_come_back(solver):
    before = solver.solve(0.1)
    for bad in ([0.1, math.nan, 0.2], [0.1, -1.5, math.inf], np.array([0.1, 2.0, -math.inf])):
        for threads in (1, 2):
            sweep = solver.sweep(bad, threads=threads)
            assert sweep.status.tolist() == [tw.Status.CONVERGED, tw.Status.INVALID_INPUT,
                                             tw.Status.INVALID_INPUT if bad[2] != 0.2 else tw.Status.CONVERGED]
            assert sweep.td[0] == pytest.approx(before.td, rel=1e-9)
            assert np.isnan(sweep.td[1]) and np.isnan(sweep.residual[1]).all() and sweep.iterations[1] == 0
            batch = solver.solve_batch(bad, np.full(3, 1520.0), threads=threads)
            assert batch.status.tolist() == sweep.status.tolist()
            assert nan_equal(batch.td, sweep.td, rel=1e-8)
    loads = np.array([1520.0, math.nan, math.inf, -math.inf, 1520.0])
    batch = solver.solve_batch(np.full(5, 0.1), loads)
    assert batch.status.tolist() == [tw.Status.CONVERGED] + [tw.Status.INVALID_INPUT] * 3 + [tw.Status.CONVERGED]
    assert nan_equal(batch.load, loads) and batch.td[4] == pytest.approx(before.td, rel=1e-9)
    assert solver.solve(0.1).td == pytest.approx(before.td, rel=1e-12)  # the solver is as before


def test_batch_marks_invalid_loads_and_slips(solver):
    slips = np.array([0.1, 0.1, 0.1, 1.0, 0.1, -1.5, 0.2, 0.1])
    loads = np.array([1520.0, 0.0, -1.0, 1520.0, 1e-300, 1520.0, 1520.0, 5e-324])
    batch = solver.solve_batch(slips, loads, threads=2)
    S = tw.Status
    assert batch.status[[1, 2, 3, 5]].tolist() == [S.INVALID_INPUT] * 4
    assert batch.status[[0, 6]].tolist() == [S.CONVERGED] * 2
    assert batch.td[0] == pytest.approx(solver.solve(0.1).td, rel=1e-8)
    assert batch.td[6] == pytest.approx(solver.solve(0.2).td, rel=1e-8)
    for k in (4, 7):  # a positive, tiny load is valid input: some clean status
        assert batch.status[k] in set(S)
        assert np.isfinite(batch.td[k]) == (batch.status[k] == S.CONVERGED)


def test_points_past_the_end_between_valid_ones(solver):
    slips = np.array([0.1, 0.7, 0.1, 0.9, 0.2, 0.55, 0.3])
    sweep = solver.sweep(slips, threads=1)
    past = slips > BRANCH_END
    assert (sweep.status[past] == tw.Status.TRACTION_LIMIT).all()
    assert sweep.last_solved_slip[past] == pytest.approx(BRANCH_END, abs=END_ACCURACY)
    assert sweep.converged[~past].all()
    for s, td in zip(slips[~past], sweep.td[~past]):
        assert td == pytest.approx(tw.Solver(solver.wheel, solver.terrain).solve(s).td, rel=1e-8)


# --- across the end of the equilibrium branch


END_SLIPS = np.unique(np.round(np.concatenate([np.arange(0.48, 0.5801, 0.002), np.arange(0.5350, 0.5364, 0.00002)]), 8))


@pytest.fixture(scope="module")
def cold_end():
    """A fresh Solver's solve at each slip of END_SLIPS."""
    wheel, terrain = tw.presets.muro1993()
    return [tw.Solver(wheel, terrain).try_solve(s) for s in END_SLIPS]


def sequential(order):
    solver = tw.Solver(*tw.presets.muro1993())
    results = {s: solver.try_solve(s) for s in END_SLIPS[order]}
    return [results[s] for s in END_SLIPS]


def sweep_results(order, threads):
    solver = tw.Solver(*tw.presets.muro1993())
    sweep = solver.sweep(END_SLIPS[order], threads=threads)
    index = np.empty_like(order)
    index[order] = np.arange(len(order))
    return sweep, index


@pytest.mark.parametrize("direction", ["up", "down"])
@pytest.mark.parametrize("how", ["solve", "sweep1", "sweep2"])
def test_no_jump_to_another_root_across_the_branch_end(cold_end, direction, how):
    order = np.arange(len(END_SLIPS)) if direction == "up" else np.arange(len(END_SLIPS))[::-1]
    if how == "solve":
        results = sequential(order)
        status = np.array([r.status for r in results])
        td = np.array([r.td for r in results])
        theta_f = np.array([r.theta_f for r in results])
        last = np.array([r.last_solved_slip for r in results])
    else:
        sweep, index = sweep_results(order, int(how[-1]))
        status, td, theta_f, last = (sweep.status[index], sweep.td[index], sweep.theta_f[index],
                                     sweep.last_solved_slip[index])
    W = 1520.0
    converged = status == tw.Status.CONVERGED
    # before the end every point converges, past it none, in both directions
    assert converged[END_SLIPS < BRANCH_END - END_ACCURACY].all()
    assert not converged[END_SLIPS > BRANCH_END + END_ACCURACY].any()
    past = ~converged
    assert (status[past] == tw.Status.TRACTION_LIMIT).all()
    assert np.all(np.abs(last[past] - BRANCH_END) <= END_ACCURACY)
    # every converged point is the state a cold solve finds: the same branch
    for k in np.flatnonzero(converged):
        assert abs(td[k]) < W
        assert cold_end[k].converged, END_SLIPS[k]
        assert td[k] == pytest.approx(cold_end[k].td, abs=1e-7 * W), END_SLIPS[k]
        assert theta_f[k] == pytest.approx(cold_end[k].theta_f, abs=1e-9), END_SLIPS[k]
    # and the branch is smooth: Td falls monotonically, with steps bounded by its slope (-15 kN at the end)
    slips, values = END_SLIPS[converged], td[converged]
    assert np.all(np.diff(values) < 0)
    assert np.all(-np.diff(values) <= 80e3 * np.diff(slips))


def test_cold_solves_past_the_end_find_no_root(paper):
    for slip in np.arange(0.55, 0.96, 0.05):
        r = tw.Solver(*paper).try_solve(slip)
        assert r.status == tw.Status.TRACTION_LIMIT
        assert r.last_solved_slip == pytest.approx(BRANCH_END, abs=END_ACCURACY)


def test_warm_start_far_past_the_end(solver):
    solver.solve(0.52)
    assert solver.try_solve(0.9).status == tw.Status.TRACTION_LIMIT
    assert solver.solve(0.52).converged  # back on the branch


# --- bugs found (each test fails until the fix in docs/robustness.md is applied)

#: Two light wheels on stiff soils (found by a census of random cases): the branch from the rest state keeps a
#: shallow contact (theta_f -> 0, Td/W ~ 0.25) up to high slip, while a second root with a deep contact
#: (theta_f ~ 0.3, Td/W < 0) exists at the same slips.
TWO_ROOTS = tw.Wheel(load=22.45241505398406, radius=0.050391385293086045, width=0.4512097424001194,
                     peripheral_speed=0.004796660650695305), tw.Terrain(
    kc1=6933014.664859096, kphi1=27992753.901393056, n1=1.7285562695176557, kc2=102409.50678151142,
    kphi2=5655834.588940185, n2=0.7360855186248922, lam=608.6571448175131, kappa=2.7079073961270335,
    v0=0.0023708313492592486, ca=0.0, tan_phi=0.2514489080551773, a=452.01710802831167, c0=2.488891552190345e-13,
    c1=3.0169359277826002, c2=3.115019228113744)
BRANCH_FLIPS = tw.Wheel(load=57.56273078303689, radius=0.2985633047660452, width=0.05015374530415808,
                        peripheral_speed=0.0010038689149949168), tw.Terrain(
    kc1=250353.01847377204, kphi1=2624262.7613309594, n1=1.1121539549238855, kc2=38450776.10370278,
    kphi2=307724021.041467, n2=1.9927054207270352, lam=3.704472666703475, kappa=0.29020964601757865,
    v0=0.00045253897557965774, ca=162.3732798517837, tan_phi=0.22536453023766245, a=285.42146442359126,
    c0=1.5050133778294955e-15, c1=3.2325396981316614, c2=2.0440432675087687)


def test_cold_solve_lands_on_the_branch_of_continuation():
    warm = tw.Solver(*TWO_ROOTS)
    for slip in np.arange(0.0, 0.951, 0.05):  # continuation in small steps
        branch = warm.solve(slip)
    cold = tw.Solver(*TWO_ROOTS).try_solve(0.95)
    assert cold.status == branch.status
    assert cold.td == pytest.approx(branch.td, abs=1e-7 * TWO_ROOTS[0].load)


def test_small_slip_steps_do_not_flip_between_roots():
    solver = tw.Solver(*BRANCH_FLIPS)
    W = BRANCH_FLIPS[0].load
    previous = None
    for slip in np.arange(0.80, 0.83, 0.001):
        r = solver.try_solve(slip)
        if not r.converged:
            break  # the branch may end; it must not come back on another root
        if previous is not None:
            assert abs(r.td - previous) < 0.02 * W, slip  # 0.001 in slip moves Td by far less than W / 50
        previous = r.td


#: Adhesion clamps sigma at 0 near the exit (where q < ca g sin(alpha + theta)): a kink of every integrand.
CLAMPED = tw.Wheel(load=13.627268940376464, radius=0.3420456981481028, width=0.03226637491916393,
                   peripheral_speed=0.13161844477516108), tw.Terrain(
    kc1=668292.663052659, kphi1=17839180.761366285, n1=1.50917437639154, kc2=12552470.204017073,
    kphi2=196286834.17628995, n2=1.7262358789777599, lam=12.259322623851604, kappa=1.1359767337733435,
    v0=0.00012623129918494822, ca=3179.58266221516, tan_phi=0.08407357555996803, a=591.5362358791544,
    c0=5.4059441172254215e-18, c1=2.9750638104593583, c2=0.6133754082685197), 0.13762807253548698


def test_equilibrium_where_adhesion_clamps_sigma_at_zero():
    from test_properties import equilibrium_errors

    wheel, terrain, slip = CLAMPED
    solver = tw.Solver(wheel, terrain)
    result = solver.solve(slip)
    sigma = solver.distribution(result, points=1001)["sigma"]
    assert (sigma[1:-1] == 0.0).any()  # the clamp is inside the contact
    for name in ("vertical", "torque"):  # the returned stresses balance W and give Qd
        error, tolerance = equilibrium_errors(solver, result)[name]
        assert error <= tolerance, f"{name}: {error:.3g} > {tolerance:.3g}"


def test_unloading_too_soft_for_a_rest_state_is_explained(paper_dict):
    wheel, terrain = paper_dict
    soft = tw.Terrain(**{**terrain, "kc2": terrain["kc2"] * 0.05, "kphi2": terrain["kphi2"] * 0.05})
    solver = tw.Solver(tw.Wheel(**wheel), soft)
    with pytest.raises(tw.NoEquilibriumError) as info:
        solver.solve(0.1)
    assert info.value.reason == "no_rest_state" and math.isnan(info.value.last_solved_slip)
    assert "rest state" in str(info.value) and "KINSOL" not in str(info.value)
    r = solver.try_solve(0.0)  # not even at rest
    assert r.status == tw.Status.NO_REST_STATE and "rest state" in r.reason and math.isnan(r.last_solved_slip)


# Open bugs of the branch-following solver: the promise of cpp/include/terrawheel/solver.hpp is that every call
# returns the state of the branch at its operating point, whatever was solved before, and that the end it reports
# (last_solved_slip, end_state) is where the branch ends.

#: A light wheel whose branch ends where Td reaches +W at a slip of about 7 %, steeply (dTd/di_d = 32 W).
STEEP_TRACTION_LIMIT = tw.Wheel(load=43.62829092552899, radius=0.5230132529566255, width=0.755519696152498,
                                peripheral_speed=0.0015309059120638666), tw.Terrain(
    kc1=19836.72374089252, kphi1=679057.9703832502, n1=1.15, kc2=4261.943261127718, kphi2=716663.514375485,
    n2=0.38498258598273616, lam=1.4993421056130785, kappa=0.1, v0=3.5000000000000004e-05, ca=5154.263871712647,
    tan_phi=0.1387102287601854, a=57.06909279486176, c0=2.5700812036108466e-15, c1=2.5500000000000003, c2=0.1)
#: A heavy narrow wheel on stiff soil whose branch folds back at a slip of about 11.6 %.
EARLY_FOLD = tw.Wheel(load=18989.307040366082, radius=0.13415222482453243, width=0.9999608805351321,
                      peripheral_speed=0.001), tw.Terrain(
    kc1=4067174.5550669567, kphi1=328449725.98623073, n1=1.9068107806899008, kc2=2236005.9523975034,
    kphi2=5120196188.8229475, n2=1.829541621424194, lam=1861.9014009963998, kappa=3.0, v0=0.0003799994301786448,
    ca=0.0, tan_phi=1.149670715165895, a=323.35570429826095, c0=7.880866237490586e-22, c1=5.0,
    c2=3.8890520930234693)


@pytest.mark.parametrize("case, below", [
    (STEEP_TRACTION_LIMIT, 1e-4), (STEEP_TRACTION_LIMIT, 1e-6),
    (EARLY_FOLD, 1e-4), (EARLY_FOLD, 1e-6), (EARLY_FOLD, END_ACCURACY)],
    ids=["traction_limit-1e-4", "traction_limit-1e-6", "fold-1e-4", "fold-1e-6", "fold-accuracy"])
def test_the_branch_reaches_its_located_end(case, below):
    """Every slip before the located end has an equilibrium, and the end state is the end condition."""
    wheel, terrain = case
    past = tw.Solver(wheel, terrain).try_solve(0.5)
    assert tw.no_equilibrium(past.status)
    end = past.last_solved_slip
    r = tw.Solver(wheel, terrain).try_solve(end - below)
    assert r.converged, f"{r.status.name} at slip {end - below!r}, before the end at {end!r}"
    if past.status == tw.Status.TRACTION_LIMIT:
        assert abs(past.end_state[2]) == pytest.approx(wheel.load, rel=1e-6)


def test_the_rounding_floor_below_a_steep_end():
    """Open (docs/robustness.md): within ~1e-8 below the steep end of STEEP_TRACTION_LIMIT (dTd/di_d = 32 W) the
    residuals' rounding floor (~1.5e-11) lies just above the solver tolerance (1e-11), so which slips there converge
    is decided by rounding. Each slip either converges to an equilibrium or fails as SolverFailure (never another
    status); some fail while the problem is open, so fixing it (or making it worse) shows here."""
    wheel, terrain = STEEP_TRACTION_LIMIT
    end = tw.Solver(wheel, terrain).try_solve(0.5).last_solved_slip
    results = [tw.Solver(wheel, terrain).try_solve(end - below) for below in (1e-8, 3e-9, 1e-9, 5e-10, 2e-10, 1e-10)]
    statuses = {r.status for r in results}
    assert statuses <= {tw.Status.CONVERGED, tw.Status.SOLVER_FAILURE}
    converged = sum(r.converged for r in results)
    assert 2 <= converged < len(results)  # measured: 4 of 6 converge (the set changes with the last digits)
    assert all(max(abs(v) for v in r.residual) <= 1e-10 for r in results if r.converged)


#: A 10 N wheel on a soil of low unloading exponent: cold solves converge at 5 % and 10 % slip.
ORDER_DEPENDENT = tw.Wheel(load=10.0, radius=0.05, width=0.08450125452829088, peripheral_speed=1.9667579574639127),\
    tw.Terrain(kc1=30405.94947571391, kphi1=144725.18073136036, n1=0.7091489128251078, kc2=358832.35245135485,
               kphi2=9135790.117145803, n2=0.3630328147864418, lam=25.295369289240234, kappa=1.6941646391565277,
               v0=0.0035000000000000005, ca=42.68565470130581, tan_phi=0.3931084792400347, a=175.948493960812,
               c0=5.580720321511658e-15, c1=4.274715814947421, c2=5.0)


def test_the_answer_does_not_depend_on_the_order_of_calls():
    wheel, terrain = ORDER_DEPENDENT
    slips = (0.0, 0.05, 0.1, 0.15)
    cold = [tw.Solver(wheel, terrain).try_solve(slip) for slip in slips]
    assert all(r.converged for r in cold)
    warm = tw.Solver(wheel, terrain)
    for slip, reference in zip(slips, cold):
        r = warm.try_solve(slip)
        assert r.status == reference.status, f"{r.status.name} at slip {slip} after the smaller slips: {r.reason}"
        assert r.td == pytest.approx(reference.td, abs=1e-8 * wheel.load)
    sweep = tw.Solver(wheel, terrain).sweep(slips, threads=1)
    assert sweep.status.tolist() == [r.status for r in cold]


def test_complex_slips_are_rejected(solver):
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")  # numpy's ComplexWarning is not an error for a user
        with pytest.raises(TypeError):
            solver.sweep(np.array([0.1 + 0.5j, 0.2]))
        with pytest.raises(TypeError):
            solver.solve_batch([0.1], np.array([1520.0 + 1j]))
