# SPDX-License-Identifier: MIT
"""TabulatedWheel from Python: against the solver off the build grid on both halves of the signed slip range, numpy
broadcasting, the ends of the branch as the box's boundaries, continuity at slip 0, the towed state, files, errors;
the API mirrors the C++ one."""

import math
import pickle
import threading

import numpy as np
import pytest

import terrawheel as tw


@pytest.fixture(scope="module")
def paper():
    wheel, terrain = tw.presets.muro1993()
    return wheel, terrain, tw.Solver(wheel, terrain)


@pytest.fixture(scope="module")
def box(paper):
    wheel = paper[0]
    v = wheel.peripheral_speed
    return tw.TableBox(slip_max=0.6, load_min=0.9 * wheel.load, load_max=1.1 * wheel.load,
                       speed_min=v / math.sqrt(2), speed_max=v * math.sqrt(2))


@pytest.fixture(scope="module")
def table(paper, box):
    return tw.TabulatedWheel.build(paper[2], box)


def random_points(table, n, seed):
    rng = np.random.default_rng(seed)
    b = table.box
    loads = np.exp(rng.uniform(math.log(b.load_min), math.log(b.load_max), n))
    speeds = np.exp(rng.uniform(math.log(b.speed_min), math.log(b.speed_max), n))
    tops = np.array([table.top_slip(w, v) for w, v in zip(loads, speeds)])
    slips = rng.uniform(0.0, 1.0, n) * tops
    return slips, loads, speeds


def test_every_field_within_1e6_of_its_scale_off_the_grid(paper, table):
    wheel, _, solver = paper
    slips, loads, speeds = random_points(table, 150, seed=3)
    got = table.evaluate(slips, loads, speeds)
    assert got.converged.all()
    R = wheel.radius
    for k, (i, w, v) in enumerate(zip(slips, loads, speeds)):
        r = solver.solve(i, load=w, peripheral_speed=v, sensitivities=tw.Sensitivities.OPERATING_POINT)
        assert abs(got.td[k] - r.td) <= 1e-6 * w
        assert abs(got.qd[k] - r.qd) <= 1e-6 * w * R
        assert abs(got.s[k] - r.s) <= 1e-6 * R
        # derivatives: in slip from the Hermite pieces, in load and speed from the Chebyshev sums
        assert abs(got.dtd[k, 0] - r.derivative("td", "slip")) <= 2e-3 * w
        assert abs(got.dtd[k, 1] - r.derivative("td", "load")) * w <= 5e-4 * w
        assert abs(got.dqd[k, 2] - r.derivative("qd", "peripheral_speed")) * v <= 5e-4 * w * R


def test_broadcasting_and_scalars(table, paper):
    wheel = paper[0]
    slips = np.linspace(0.0, 0.4, 6).reshape(2, 3)
    got = table.evaluate(slips, wheel.load, wheel.peripheral_speed)
    assert got.td.shape == (2, 3) and got.dtd.shape == (2, 3, 3) and got.status.shape == (2, 3)
    one = table.evaluate(float(slips[1, 2]), wheel.load, wheel.peripheral_speed)
    assert type(one.td) is float and type(one.status) is int and one.dtd == tuple(got.dtd[1, 2])
    assert one.td == got.td[1, 2] and one.converged
    assert wheel.load == 1520.0  # an int load below: the paper's 1.52 kN
    assert table.evaluate(np.float64(slips[1, 2]), 1520, wheel.peripheral_speed).td == one.td
    zero_d = table.evaluate(np.array(slips[1, 2]), wheel.load, wheel.peripheral_speed)  # a 0-d array: arrays
    assert zero_d.td.shape == () and zero_d.td == one.td


def same(a, b):
    return a == b or (isinstance(a, float) and math.isnan(a) and math.isnan(b))


def test_a_point_given_as_numbers_is_the_array_answer_bit_for_bit(table, paper):
    """The scalar calls (no arrays built) answer exactly what the arrays do, at values, past the ends, outside
    the box and at NaN, for evaluate and for towed."""
    wheel = paper[0]
    W, V = wheel.load, wheel.peripheral_speed
    slips, loads, speeds = random_points(table, 60, seed=11)
    slips = np.concatenate([slips, [0.7, 0.9, -0.0, -0.5, -1.0, -1.1, math.nan, 0.1, 0.1]])
    loads = np.concatenate([loads, [W] * 7 + [0.5 * W, W]])
    speeds = np.concatenate([speeds, [V] * 8 + [3.0 * V]])
    many = table.evaluate(slips, loads, speeds)
    towed_many = table.towed(speeds, loads)
    statuses = set()
    for k, (i, w, v) in enumerate(zip(slips.tolist(), loads.tolist(), speeds.tolist())):
        for one, arrays in ((table.evaluate(i, w, v), many), (table.towed(v, w), towed_many)):
            for name in tw.TabulatedValues.__dataclass_fields__:
                want = getattr(arrays, name)[k]
                got = getattr(one, name)
                if np.ndim(want):
                    assert all(same(g, x) for g, x in zip(got, want.tolist())), (name, k)
                else:
                    assert same(got, want.item()), (name, k, got, want)
        statuses.add(table.evaluate(i, w, v).status)
    assert {int(tw.Status.CONVERGED), int(tw.Status.INVALID_INPUT)} < statuses  # and the end past slip 0.7


def test_past_the_end_the_status_names_it_and_says_where(table, paper):
    wheel, _, solver = paper
    r = solver.try_solve(0.59, load=wheel.load, peripheral_speed=wheel.peripheral_speed)
    assert r.status == tw.Status.TRACTION_LIMIT
    assert table.end == tw.Status.TRACTION_LIMIT
    got = table.evaluate([r.last_solved_slip - 1e-4, r.last_solved_slip + 1e-4], wheel.load, wheel.peripheral_speed)
    assert got.status.tolist() == [tw.Status.CONVERGED, tw.Status.TRACTION_LIMIT]
    assert math.isnan(got.td[1])
    assert got.last_solved_slip[1] == pytest.approx(r.last_solved_slip, rel=1e-6)


def test_outside_the_box_is_invalid_input_not_an_extrapolation(table, paper):
    wheel = paper[0]
    W, V = wheel.load, wheel.peripheral_speed
    got = table.evaluate([0.1, 0.1, -1.1, math.nan], [0.5 * W, W, W, W], [V, 3 * V, V, V])
    assert (got.status == tw.Status.INVALID_INPUT).all()
    assert np.isnan(got.td).all() and np.isnan(got.dqd).all()
    # above slip_max where the branch has ended inside the box: the end, with where it is
    above = table.evaluate([0.7], W, V)
    assert above.status.tolist() == [table.end] and math.isfinite(above.last_solved_slip[0])


def test_saved_and_loaded_bit_for_bit(table, paper, tmp_path):
    path = tmp_path / "paper.twt"
    table.save(path)
    back = tw.TabulatedWheel.load(path)
    assert back.to_bytes() == table.to_bytes() == path.read_bytes()
    assert back.wheel == paper[0] and back.terrain == paper[1]
    assert back.box == table.box and back.resolution == table.resolution
    slips, loads, speeds = random_points(table, 50, seed=8)
    a, b = table.evaluate(slips, loads, speeds), back.evaluate(slips, loads, speeds)
    for name in ("td", "qd", "s", "dtd", "dqd", "ds"):
        assert getattr(a, name).tobytes() == getattr(b, name).tobytes()
    assert pickle.loads(pickle.dumps(table)).to_bytes() == table.to_bytes()


def test_bad_files_are_table_file_errors_saying_why(table, tmp_path):
    data = bytearray(table.to_bytes())
    data[len(data) // 2] ^= 0x01
    with pytest.raises(tw.TableFileError, match="corrupt"):
        tw.TabulatedWheel.from_bytes(bytes(data))
    newer = bytearray(table.to_bytes())
    newer[8] = 7
    with pytest.raises(tw.TableFileError, match="version 7"):
        tw.TabulatedWheel.from_bytes(bytes(newer))
    with pytest.raises(tw.TableFileError, match="not a terrawheel table"):
        tw.TabulatedWheel.from_bytes(b"# a CSV file\n1,2,3\n")
    with pytest.raises(OSError):
        tw.TabulatedWheel.load(tmp_path / "missing.twt")


def test_bad_boxes_and_resolutions_name_the_parameter_value_and_range(paper, box):
    with pytest.raises(ValueError, match=r"box.load_min = -1 is invalid: must be finite and > 0"):
        tw.TableBox(load_min=-1.0, load_max=2.0, speed_min=0.05, speed_max=0.1)
    with pytest.raises(ValueError, match=r"box.load_max = 1 is invalid: must be finite and >= box.load_min"):
        tw.TableBox(load_min=2.0, load_max=1.0, speed_min=0.05, speed_max=0.1)
    with pytest.raises(ValueError, match=r"box.speed_min = nan"):
        tw.TableBox(load_min=1.0, load_max=2.0, speed_min=math.nan, speed_max=0.1)
    with pytest.raises(ValueError, match=r"resolution.load_nodes = 0 is invalid: must be an integer in \[1, 16\]"):
        tw.TableResolution(load_nodes=0)
    jumps = tw.TableBox(slip_max=0.7, load_min=800.0, load_max=1600.0, speed_min=0.05, speed_max=0.1)
    with pytest.raises(ValueError, match="ends differently within the box"):
        tw.TabulatedWheel.build(paper[2], jumps)
    with pytest.raises(TypeError):
        tw.TabulatedWheel(None)


def test_threads_share_one_table(table):
    slips, loads, speeds = random_points(table, 2000, seed=5)
    want = table.evaluate(slips, loads, speeds).td
    results = [None] * 4

    def work(k):
        results[k] = table.evaluate(slips, loads, speeds).td

    threads = [threading.Thread(target=work, args=(k,)) for k in range(4)]
    for t in threads:
        t.start()
    for t in threads:
        t.join()
    for r in results:
        assert r.tobytes() == want.tobytes()


def test_the_braked_half_within_1e6_of_scale_off_the_grid(paper, table):
    wheel, _, solver = paper
    assert table.box.slip_min == -1.0 and table.braked_end == tw.Status.CONVERGED
    rng = np.random.default_rng(17)
    b = table.box
    loads = np.exp(rng.uniform(math.log(b.load_min), math.log(b.load_max), 120))
    speeds = np.exp(rng.uniform(math.log(b.speed_min), math.log(b.speed_max), 120))
    slips = rng.uniform(0.0, 1.0, 120) * np.array([table.bottom_slip(w, v) for w, v in zip(loads, speeds)])
    got = table.evaluate(slips, loads, speeds)
    assert got.converged.all() and (got.slip == slips).all()
    R = wheel.radius
    for k, (i, w, v) in enumerate(zip(slips, loads, speeds)):
        r = solver.solve(i, load=w, peripheral_speed=v, sensitivities=tw.Sensitivities.OPERATING_POINT)
        assert abs(got.td[k] - r.td) <= 1e-6 * w
        assert abs(got.qd[k] - r.qd) <= 1e-6 * w * R
        assert abs(got.s[k] - r.s) <= 1e-6 * R
        assert abs(got.wheel_sinkage[k] - r.wheel_sinkage) <= 1e-6 * R
        assert abs(got.dtd[k, 0] - r.derivative("td", "slip")) <= 2e-3 * w
        assert abs(got.dqd[k, 1] - r.derivative("qd", "load")) * w <= 5e-4 * w * R


def test_continuous_at_0_with_each_sides_slip_derivative(paper, table):
    wheel = paper[0]
    W, V, R = wheel.load, wheel.peripheral_speed, wheel.radius
    got = table.evaluate([0.0, -0.0, 1e-12, -1e-12], W, V)
    assert got.converged.all()
    assert abs(got.td[0] - got.td[1]) <= 1e-12 * W and abs(got.s[0] - got.s[1]) <= 1e-12 * R
    assert abs(got.td[2] - got.td[3]) <= 1e-9 * W and abs(got.qd[2] - got.qd[3]) <= 1e-9 * W * R
    assert abs(got.wheel_sinkage[2] - got.wheel_sinkage[3]) <= 1e-9 * R
    # -0.0 is the braked half's 0: its slip derivative is the braked side's, as the solver's at -0.0
    solver = paper[2]
    braked = solver.solve(-1e-3, load=W, peripheral_speed=V)
    driving = solver.solve(1e-3, load=W, peripheral_speed=V)
    rest = table.evaluate([-1e-3, 1e-3], W, V)
    assert abs(rest.td[0] - braked.td) <= 1e-6 * W and abs(rest.td[1] - driving.td) <= 1e-6 * W


def test_towed_against_try_solve_towed_within_the_tables_error(paper, table):
    wheel, _, solver = paper
    R = wheel.radius
    rng = np.random.default_rng(29)
    speeds = wheel.peripheral_speed * rng.uniform(0.75, 1.4, 8)
    loads = wheel.load * rng.uniform(0.9, 1.1, 8)
    got = table.towed(speeds, loads)
    assert got.converged.all() and (got.slip < 0.0).all()
    assert (np.abs(got.qd) <= 1e-12 * loads * R).all()
    for k, (v, w) in enumerate(zip(speeds, loads)):
        r = solver.solve_towed(v, w, sensitivities=tw.Sensitivities.OPERATING_POINT)
        di = abs(got.slip[k] - r.slip)
        assert di <= 1e-6 * w * R / abs(r.derivative("qd", "slip"))
        assert abs(got.td[k] - r.td) <= 1e-6 * w + abs(r.derivative("td", "slip")) * di
    # broadcasting, and a scalar
    one = table.towed(float(speeds[0]), float(loads[0]))
    assert type(one.slip) is float and one.slip == got.slip[0]
    assert table.towed(speeds[:3], wheel.load).td.shape == (3,)
    outside = table.towed(9.0 * wheel.peripheral_speed, wheel.load)
    assert outside.status == tw.Status.INVALID_INPUT


def test_slip_min_bounds_and_the_braking_options_in_the_file(paper, tmp_path):
    wheel, terrain, _ = paper
    W, V = wheel.load, wheel.peripheral_speed
    options = tw.ModelOptions(skid_sinkage=tw.SkidSinkage.NONE, braking_efficiency=tw.BrakingEfficiency.NO_INPUT)
    solver = tw.Solver(wheel, terrain, options)
    box = tw.TableBox(slip_min=-0.3, slip_max=0.3, load_min=W, load_max=W, speed_min=V, speed_max=V)
    table = tw.TabulatedWheel.build(solver, box)
    assert table.bottom_slip(W, V) == -0.3
    got = table.evaluate([-0.3, -0.3001, -2.0], W, V)
    assert got.status.tolist() == [tw.Status.CONVERGED, tw.Status.INVALID_INPUT, tw.Status.INVALID_INPUT]
    r = solver.solve(-0.2, load=W, peripheral_speed=V)
    at = table.evaluate(-0.2, W, V)
    assert abs(at.s - r.s) <= 1e-6 * wheel.radius and abs(at.wheel_sinkage - r.wheel_sinkage) <= 1e-6 * wheel.radius
    path = tmp_path / "braked.twt"
    table.save(path)
    back = tw.TabulatedWheel.load(path)
    assert back.to_bytes() == table.to_bytes()
    assert back.options == options and back.box == box and back.box.slip_min == -0.3
    assert back.evaluate(-0.2, W, V).td == at.td
    # no braked half: slip_min 0, -0.0 its slip 0, the towed state refused
    driving = tw.TabulatedWheel.build(solver, tw.TableBox(slip_min=0.0, slip_max=0.3, load_min=W, load_max=W,
                                                          speed_min=V, speed_max=V))
    assert driving.evaluate(-0.1, W, V).status == tw.Status.INVALID_INPUT
    assert driving.evaluate(-0.0, W, V).td == driving.evaluate(0.0, W, V).td
    assert driving.towed(V, W).status == tw.Status.INVALID_INPUT
    with pytest.raises(ValueError, match=r"box.slip_min = -1.5 is invalid: must be in \[-1, 0\]"):
        tw.TableBox(slip_min=-1.5, load_min=1.0, load_max=2.0, speed_min=0.05, speed_max=0.1)


def test_an_older_file_version_is_refused_saying_rebuild(table):
    older = bytearray(table.to_bytes())
    older[8] = 1
    with pytest.raises(tw.TableFileError, match=r"format version 1; this terrawheel reads version 2 \(rebuild"):
        tw.TabulatedWheel.from_bytes(bytes(older))


def test_the_python_api_mirrors_the_cpp_one(table):
    for name in ("evaluate", "towed", "top_slip", "bottom_slip", "end", "braked_end", "box", "save", "load"):
        assert hasattr(tw.TabulatedWheel, name) and hasattr(tw._core.TabulatedWheel, name)
    assert set(tw.TableBox.fields) == {"slip_min", "slip_max", "load_min", "load_max", "speed_min", "speed_max"}
    assert {"slip", "wheel_sinkage", "dwheel_sinkage"} <= set(tw.TabulatedValues.__dataclass_fields__)


def test_the_arrays_are_the_same_on_any_number_of_threads(table, paper):
    """Enough points to be shared out (2048 per worker): every field, bit for bit, on 1, 2 and 3 threads and with
    the default (all hardware threads), for evaluate and for towed."""
    wheel = paper[0]
    rng = np.random.default_rng(8)
    n = 3 * 2048 + 5
    b = table.box
    loads = np.exp(rng.uniform(math.log(0.99 * b.load_min), math.log(1.01 * b.load_max), n))
    speeds = np.exp(rng.uniform(math.log(0.99 * b.speed_min), math.log(1.01 * b.speed_max), n))
    slips = rng.uniform(-1.05, 0.65, n)
    slips[:3] = [-0.0, math.nan, 0.0]
    for call, args in ((table.evaluate, (slips, loads, speeds)), (table.towed, (speeds, loads))):
        one = call(*args, threads=1)
        assert 0 < np.count_nonzero(one.converged) < n
        for threads in (2, 3, None):
            other = call(*args, threads=threads)
            for name in tw.TabulatedValues.__dataclass_fields__:
                a, c = getattr(one, name), getattr(other, name)
                assert a.dtype == c.dtype and a.tobytes() == c.tobytes(), (call.__name__, threads, name)
    with pytest.raises(ValueError, match="threads = 0 is invalid"):
        table.evaluate(slips, loads, speeds, threads=0)
    assert table.evaluate(0.1, wheel.load, wheel.peripheral_speed).converged


def test_every_status_array_is_nameable_in_one_call(table, paper):
    """status_text names each status as SweepResult.status_text and the sweep's DataFrame do, in the shape of
    the status array; a str at one point."""
    wheel = paper[0]
    W, V = wheel.load, wheel.peripheral_speed
    got = table.evaluate(np.array([[0.1, 0.7], [math.nan, 0.2]]), W, V)
    assert got.status_text.shape == (2, 2)
    assert got.status_text.tolist() == [[tw.status_text(tw.Status.CONVERGED), tw.status_text(table.end)],
                                        [tw.status_text(tw.Status.INVALID_INPUT),
                                         tw.status_text(tw.Status.CONVERGED)]]
    point = table.evaluate(0.1, W, V)
    assert point.status_text == tw.status_text(tw.Status.CONVERGED)
    assert isinstance(point, tw.TabulatedValues) and repr(pickle.loads(pickle.dumps(point))) == repr(point)
    with pytest.raises(AttributeError):
        point.td = 0.0  # frozen, as the arrays' TabulatedValues
    assert table.towed(V, W).status_text == "converged"
    assert table.towed([V, 10 * V], W).status_text.tolist() == ["converged", tw.status_text(tw.Status.INVALID_INPUT)]
    sweep_text = tw.Solver(*paper[:2]).sweep([0.1, 0.7], threads=1).status_text
    assert sweep_text == table.evaluate([0.1, 0.7], W, V).status_text.tolist()


def test_the_point_calls_refuse_bad_arguments_without_crashing(table):
    from terrawheel.tabulated import _POINT
    core = table._core
    with pytest.raises(TypeError):
        tw._core._evaluate_point(None, 0.1, 1.0, 1.0, _POINT)
    with pytest.raises(TypeError):
        tw._core._evaluate_point(core, 0.1, 1.0, _POINT)
    with pytest.raises(TypeError):
        tw._core._evaluate_point(core, "0.1", 1.0, 1.0, _POINT)
    with pytest.raises(TypeError):
        tw._core._towed_point(core, 0.1, 1.0, (tw.TabulatedValues,))
    assert tw._core._towed_point(core, 0.1, 1.0, _POINT).status == tw.Status.INVALID_INPUT
