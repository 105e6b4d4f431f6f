# SPDX-License-Identifier: MIT
"""Python threads: own solvers, sweeps beside solves, one solver shared by threads, the GIL.

`Solver.solve` and `try_solve` release the GIL while they solve (python/src/solver.cpp), like `sweep` and
`solve_batch` while their worker threads solve, so they run beside other Python threads. Calls on one Solver are
serialised by its mutex (cpp/include/terrawheel/solver.hpp), so sharing one is safe, and every call returns the
state of the branch at its operating point whichever state the last call left.
"""

import threading
import time

import numpy as np
import pytest

import terrawheel as tw
from terrawheel.sweep import DIAGNOSTICS, FIELDS

#: Slips of the paper's case: the branch and, from 0.55, past its end (0.5357).
SLIPS = np.round(np.concatenate([np.arange(0.0, 0.525, 0.01), [0.55, 0.6]]), 12)
W = 1520.0


def run_threads(targets):
    """Runs each callable in its own thread, all released together; returns their values, re-raising any error."""
    barrier = threading.Barrier(len(targets))
    values, errors = [None] * len(targets), []

    def run(k):
        try:
            barrier.wait()
            values[k] = targets[k]()
        except BaseException as error:  # noqa: BLE001 - re-raised in the main thread
            errors.append(error)

    threads = [threading.Thread(target=run, args=(k,)) for k in range(len(targets))]
    for t in threads:
        t.start()
    for t in threads:
        t.join(timeout=300)
        assert not t.is_alive(), "a thread hangs"
    if errors:
        raise errors[0]
    return values


def snapshot(result):
    """Everything a Result holds, as a comparable tuple (NaN compares equal through repr)."""
    return repr((int(result.status), [getattr(result, name) for name in FIELDS], result.residual,
                 result.iterations, result.evaluations, result.kinsol_flag, result.last_solved_slip))


def sweep_snapshot(sweep):
    return repr([getattr(sweep, name).tolist() for name in FIELDS + DIAGNOSTICS] + [sweep.optimum, sweep.td_max])


def own_solver_work(k):
    """The work of thread k on its own Solver: solves in a thread-specific order and load, a sweep, a batch, and
    an error past the branch end; deterministic, so any run gives the same values."""
    wheel, terrain = tw.presets.muro1993()
    wheel.load = W * (1.0 + 0.05 * k)
    solver = tw.Solver(wheel, terrain)
    order = np.random.default_rng(k).permutation(len(SLIPS)) if k % 3 == 2 else (
        np.arange(len(SLIPS)) if k % 3 == 0 else np.arange(len(SLIPS))[::-1])
    out = [snapshot(solver.try_solve(SLIPS[i])) for i in order]
    ident = threading.get_ident()
    calls = []

    def progress(done, total):
        calls.append((done, total, threading.get_ident() == ident))

    out.append(sweep_snapshot(solver.sweep(np.linspace(0.0, 0.6, 81), threads=1 + k % 2, progress=progress)))
    assert calls and all(same for _, _, same in calls) and calls[-1][:2] == (81, 81)
    out.append(sweep_snapshot(solver.solve_batch(SLIPS, np.linspace(500.0, 3000.0, len(SLIPS)), threads=2)))
    slip = 0.6 + 0.01 * k
    with pytest.raises(tw.NoEquilibriumError) as info:
        solver.solve(slip)
    assert info.value.slip == slip and info.value.reason == "traction_limit"  # this thread's error, not another's
    out.append(info.value.last_solved_slip)
    return out


def test_threads_with_their_own_solvers_give_the_serial_results():
    serial = [own_solver_work(k) for k in range(8)]
    threaded = run_threads([lambda k=k: own_solver_work(k) for k in range(8)])
    for k in range(8):
        assert threaded[k] == serial[k], k


def test_sweep_on_two_threads_while_other_threads_solve(paper):
    slips = np.linspace(0.0, 0.6, 1201)
    reference = sweep_snapshot(tw.Solver(*paper).sweep(slips, threads=1))
    solving = threading.Event()

    def sweeper():
        sweep = tw.Solver(*paper).sweep(slips, threads=2)
        solving.clear()
        return sweep_snapshot(sweep)

    def solver_loop(k):
        solver = tw.Solver(*paper)
        sequence = []
        solving.wait(timeout=60)
        while solving.is_set() or len(sequence) < 50:
            slip = SLIPS[len(sequence) % len(SLIPS)]
            sequence.append((slip, snapshot(solver.try_solve(slip))))
        return sequence

    solving.set()
    values = run_threads([sweeper] + [lambda k=k: solver_loop(k) for k in range(3)])
    assert values[0] == reference  # the threaded sweep equals the serial one
    for sequence in values[1:]:  # and each solving thread got what a serial replay gets
        replay = tw.Solver(*paper)
        assert [snapshot(replay.try_solve(slip)) for slip, _ in sequence] == [s for _, s in sequence]


@pytest.fixture(scope="module")
def cold():
    """A fresh Solver's result at each of SLIPS."""
    paper = tw.presets.muro1993()
    return {slip: tw.Solver(*paper).try_solve(slip) for slip in SLIPS}


def test_one_solver_shared_by_threads(paper, cold):
    shared = tw.Solver(*paper)

    def solves(k):
        rng = np.random.default_rng(100 + k)
        out = []
        for _ in range(150):
            slip = SLIPS[rng.integers(len(SLIPS))]
            if k == 0 and rng.random() < 0.1:
                shared.reset()
            try:
                result = shared.solve(slip)
            except tw.NoEquilibriumError as error:
                assert error.slip == slip
                out.append((slip, None))
                continue
            d = shared.distribution(result, points=11)  # distribution beside other threads' solves
            assert d["theta"][0] == -result.theta_r and d["theta"][-1] == result.theta_f
            out.append((slip, result))
        return out

    def sweeps():  # a sweep on the shared Solver builds its own solvers: it is the serial sweep
        return [sweep_snapshot(shared.sweep(SLIPS, threads=2)) for _ in range(3)]

    values = run_threads([lambda k=k: solves(k) for k in range(4)] + [sweeps])
    for sequence in values[:-1]:
        for slip, result in sequence:
            reference = cold[slip]
            if result is None:
                assert reference.status == tw.Status.TRACTION_LIMIT, slip
                continue
            # valid whichever state the call started from: the state a cold solve finds
            assert reference.converged, slip
            assert abs(result.td) < result.load
            assert result.td == pytest.approx(reference.td, abs=1e-8 * W), slip
            assert result.theta_f == pytest.approx(reference.theta_f, abs=1e-10), slip
            assert max(abs(x) for x in result.residual) <= 10 * shared.numerics.tolerance
    serial = sweep_snapshot(tw.Solver(*paper).sweep(SLIPS, threads=1))
    assert values[-1] == [serial] * 3


# --- the GIL


def longest_pause(call):
    """Calls `call` while a pure-Python thread records time stamps; returns (longest pause of that thread within
    the call, duration of the call) in seconds.

    While a call keeps the GIL, the other thread cannot run any Python code, whatever the machine's load: its stamps
    pause for nearly the whole call (all but the few ms in which it takes the GIL back between the C++ part and the
    call's return). While a call releases the GIL, the other thread runs: its pauses are the scheduler's, a small
    part of a long call.
    """
    stamps, stop, running = [], threading.Event(), threading.Event()

    def ticker():
        running.set()
        while not stop.is_set():
            stamps.append(time.perf_counter())

    thread = threading.Thread(target=ticker)
    thread.start()
    running.wait()
    time.sleep(0.01)
    begin = time.perf_counter()
    call()
    end = time.perf_counter()
    stop.set()
    thread.join()
    inside = np.array([begin] + [t for t in stamps if begin < t < end] + [end])
    return float(np.diff(inside).max()), end - begin


def test_solve_releases_the_gil(paper):
    # calls of tens of ms: a call of a few ms is within the GIL's switch interval (5 ms) of its own overheads.
    # At a quarter of the paper's load the branch runs to a fold near 86 % slip.
    slow = tw.NumericalOptions(quadrature_nodes=256)
    wheel, terrain = paper
    light = tw.Wheel(load=wheel.load / 4, radius=wheel.radius, width=wheel.width,
                     peripheral_speed=wheel.peripheral_speed)
    for call in (
        lambda: tw.Solver(light, terrain, numerics=slow).try_solve(0.95),  # a cold solve past the end of the branch
        lambda: tw.Solver(light, terrain, numerics=slow).solve(0.85),
    ):
        pause, duration = longest_pause(call)
        assert pause < 0.5 * duration, f"the GIL was kept: longest pause {pause:.3f} s of {duration:.3f} s"


def test_sweep_and_batch_release_the_gil(paper):
    slow = tw.NumericalOptions(quadrature_nodes=256)
    slips = np.linspace(0.0, 0.34, 300)
    for call in (
        lambda: tw.Solver(*paper, numerics=slow).sweep(slips, threads=1),
        lambda: tw.Solver(*paper, numerics=slow).solve_batch(slips, np.full(len(slips), W), threads=1),
    ):
        pause, duration = longest_pause(call)
        assert pause < 0.5 * duration, f"the GIL was kept: longest pause {pause:.3f} s of {duration:.3f} s"


def test_two_threads_on_two_solvers_give_the_serial_results(paper):
    """Solves on two threads give each thread's serial results; since solve releases the GIL they may run in
    parallel (the wall times are measured, not asserted: the machine's load decides them)."""
    slips = np.tile(SLIPS[:30], 20)

    def work():
        solver = tw.Solver(*paper)
        return [solver.try_solve(s).td for s in slips]

    start = time.perf_counter()
    serial = [work(), work()]
    serial_time = time.perf_counter() - start
    start = time.perf_counter()
    threaded = run_threads([work, work])
    threaded_time = time.perf_counter() - start
    assert threaded == serial
    print(f"2 x {len(slips)} solves: serial {serial_time:.3f} s, 2 threads {threaded_time:.3f} s")
