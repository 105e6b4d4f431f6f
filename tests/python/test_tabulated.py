# SPDX-License-Identifier: MIT
"""TabulatedWheel from Python: against the solver off the build grid, numpy broadcasting, the end of the branch as
the box's boundary, files, errors."""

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
    assert one.td.shape == ()
    assert one.td == got.td[1, 2]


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
    got = table.evaluate([0.1, 0.1, -0.1, math.nan], [0.5 * W, W, W, W], [V, 3 * V, V, V])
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
