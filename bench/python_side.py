# SPDX-License-Identifier: MIT
"""The measurements taken from Python (bench/run.py calls them): the package's sweep and per-call overhead, and
the SciPy baseline's timings, accuracy and agreement with the engine."""

import math
import os
import statistics
import time

import numpy as np

import report
import scipy_baseline


def summary(values):
    """median, min, max, quartiles and count of a list of numbers."""
    v = sorted(values)
    q = statistics.quantiles(v, n=4, method="inclusive") if len(v) > 1 else [v[0]] * 3
    return {"median": statistics.median(v), "min": v[0], "max": v[-1], "q1": q[0], "q3": q[2], "n": len(v)}


def timed(fn, repeats, calls=1):
    """Wall time per call of fn over `calls` calls, `repeats` times."""
    out = []
    for _ in range(repeats):
        t0 = time.perf_counter()
        for _ in range(calls):
            fn()
        out.append((time.perf_counter() - t0) / calls)
    return summary(out)


def package(repeats, cxx_invalid_s, cxx_warm_s):
    """The Python package: Solver.sweep of the CLI's default slips on one thread, and the per-call overhead of
    Solver.try_solve. Returns (measurements, report lines, the default options as the package prints them)."""
    import terrawheel as tw

    wheel, terrain = tw.presets.muro1993()
    slips = np.linspace(0.0, 0.6, 61)

    def sweep(solver):
        r = solver.sweep(slips, threads=1)
        return r.optimum, r.td_max

    sweep(tw.Solver(wheel, terrain))  # imports and caches (quadrature rules) out of the timing
    m = {"python.sweep_61_new_solver_s": timed(lambda: sweep(tw.Solver(wheel, terrain)), repeats)}
    solver = tw.Solver(wheel, terrain)
    m["python.sweep_61_same_solver_s"] = timed(lambda: sweep(solver), repeats)
    res = solver.sweep(slips, threads=1)
    converged = int(np.count_nonzero(np.asarray(res.status) == tw.Status.CONVERGED))

    # The overhead: a call at an invalid slip does no C++ work beyond the input check (BM_InvalidInput), so the
    # Python time minus that C++ time is the binding's cost: the wrapper, argument conversion, the Result object.
    calls = 2000
    if solver.try_solve(1.5).status is not tw.Status.INVALID_INPUT:  # slip -1, the locked wheel, is a solve
        raise RuntimeError("slip 1.5 is not refused: the overhead would include a solve")
    invalid = timed(lambda: solver.try_solve(1.5), repeats, calls)
    m["python.try_solve_invalid_s"] = invalid
    m["python.try_solve_overhead_s"] = {k: (v - cxx_invalid_s if k != "n" else v) for k, v in invalid.items()}
    core = solver._core  # the compiled object behind the Python wrapper
    m["python.core_try_solve_invalid_s"] = timed(lambda: core.try_solve(1.5, None, None, tw.Sensitivities.NONE),
                                                 repeats, calls)
    flip = [0.1, 0.101]
    solver.try_solve(0.1)
    k = iter(range(10**9))
    warm = timed(lambda: solver.try_solve(flip[next(k) & 1]), repeats, 200)
    m["python.try_solve_warm_s"] = warm
    # past the located end while the load moves by up to 2 % (BM_PastEndMovingLoad): the end tracked in load
    mover = tw.Solver(wheel, terrain)
    speed, spin = 0.1 * wheel.peripheral_speed, wheel.peripheral_speed / wheel.radius  # slip 0.9
    mover.try_solve_motion(speed, spin, wheel.load)  # locates the end at the wheel's load
    j = iter(range(10**9))
    m["python.past_end_moving_load_s"] = timed(
        lambda: mover.try_solve_motion(speed, spin, wheel.load * (1.0 + 0.02 * math.sin(0.1 * next(j)))), repeats, 2000)
    # a user's loop: try_solve over 3001 slips in order to just below the branch end, on one Solver
    walk = np.linspace(0.0, 0.5, 3001).tolist()
    walker = tw.Solver(wheel, terrain)

    def loop():
        for x in walk:
            walker.try_solve(x)
    loop()
    m["python.try_solve_walk_s"] = {k: (v / len(walk) if k != "n" else v) for k, v in timed(loop, repeats).items()}
    m["python.cold_s"] = timed(lambda: tw.Solver(wheel, terrain).try_solve(0.1), repeats, 20)
    table_lines = tabulated(m, repeats, tw, wheel, terrain) + wong_reece(m, repeats, tw, wheel, terrain)
    lines = [
        "`Solver(...).sweep(np.linspace(0, 0.6, 61), threads=1)`, optimum and Td_max read: %s with a new Solver each "
        "time, %s on the same Solver (median of %d); %d of the 61 points converge, the others lie past the branch end"
        % (fmt_s(m["python.sweep_61_new_solver_s"]), fmt_s(m["python.sweep_61_same_solver_s"]), repeats, converged),
        "`Solver.try_solve(1.5)` (invalid slip, no solve): %s per call, of which C++ %s: overhead %s; through the "
        "compiled object directly: %s" % (fmt_s(invalid), fmt_s(cxx_invalid_s),
                                          fmt_s(m["python.try_solve_overhead_s"]),
                                          fmt_s(m["python.core_try_solve_invalid_s"])),
        "`Solver.try_solve` warm (slip 0.100 <-> 0.101): %s per call; C++ BM_WarmSolve/step_1e-4:10: %s (their "
        "difference is the same overhead with a converged Result, but lost in the noise of two larger numbers)"
        % (fmt_s(warm), fmt_s(cxx_warm_s)),
        "`Solver.try_solve_motion` at slip 0.9 (past the end) with the load moving by up to 2 %%: %s per call"
        % fmt_s(m["python.past_end_moving_load_s"]),
        "`Solver.try_solve` over np.linspace(0, 0.5, 3001) in order on one Solver: %s per call; a cold solve "
        "(`Solver(...)` + `try_solve(0.1)`): %s" % (fmt_s(m["python.try_solve_walk_s"]), fmt_s(m["python.cold_s"])),
    ] + table_lines
    return m, lines, {"model": repr(tw.ModelOptions()), "numerics": repr(tw.NumericalOptions())}


def wong_reece(m, repeats, tw, wheel, terrain):
    """The Wong-Reece wheel (docs/wong_reece.md), the classic model a user would pick instead: the paper's wheel on
    the paper's sand in Bekker's form (tw.soils "muro1993"), both from Python at their defaults, along the slips
    0, 0.01, ... 0.50 in order (Muro's on one Solver, warm; Wong-Reece's is stateless) and cold, with each one's
    largest |dTd| / W there against its own converged reference (128 nodes; Muro's at tol 1e-14). Adds to `m`;
    returns the report lines."""
    soil = tw.soils.get("muro1993").soil
    slips = np.linspace(0.0, 0.5, 51).tolist()
    model, solver = tw.WongReece(wheel, soil), tw.Solver(wheel, terrain)

    def walk(solve):
        return [solve(x).td for x in slips]

    def error(values, reference):
        return max(abs(a - b) for a, b in zip(values, reference) if math.isfinite(a) and math.isfinite(b)) / wheel.load

    muro_td, wr_td = walk(solver.try_solve), walk(model.try_solve)
    fine = tw.NumericalOptions(quadrature_nodes=128, tolerance=1e-14)
    muro_err = error(muro_td, walk(tw.Solver(wheel, terrain, numerics=fine).try_solve))
    wr_err = error(wr_td, walk(tw.WongReece(wheel, soil, quadrature_nodes=128).try_solve))
    per_point = {"muro": timed(lambda: walk(solver.try_solve), repeats),
                 "wong_reece": timed(lambda: walk(model.try_solve), repeats)}
    cold = {"muro": timed(lambda: tw.Solver(wheel, terrain).try_solve(0.1), repeats, 20),
            "wong_reece": timed(lambda: tw.WongReece(wheel, soil).try_solve(0.1), repeats, 20)}
    for name in per_point:
        m["python.%s_walk_51_s" % name] = {k: (v / len(slips) if k != "n" else v) for k, v in per_point[name].items()}
        m["python.%s_cold_s" % name] = cold[name]
    m["python.wong_reece_error_over_load"] = wr_err
    m["python.muro_error_over_load"] = muro_err
    m["python.muro_over_wong_reece"] = per_point["muro"]["median"] / per_point["wong_reece"]["median"]
    m["python.muro_over_wong_reece_cold"] = cold["muro"]["median"] / cold["wong_reece"]["median"]
    ratio, cold_ratio = m["python.muro_over_wong_reece"], m["python.muro_over_wong_reece_cold"]
    return [
        "Against Wong-Reece (the paper's sand in Bekker's form, tw.soils \"muro1993\"; one unknown, theta_f, and no "
        "rate effect, unloading curve or slip sinkage), the same wheel and slips 0, 0.01, ... 0.50 from Python: "
        "Muro %s per point (warm, one Solver), Wong-Reece %s (stateless): Muro / Wong-Reece %.2f; cold (a new "
        "Solver or model and one solve) %s against %s: %.2f; max |dTd|/W against each model's own reference (128 "
        "nodes): Muro %.1e, Wong-Reece %.1e"
        % (fmt_s(m["python.muro_walk_51_s"]), fmt_s(m["python.wong_reece_walk_51_s"]), ratio, fmt_s(cold["muro"]),
           fmt_s(cold["wong_reece"]), cold_ratio, muro_err, wr_err),
    ]


def tabulated(m, repeats, tw, wheel, terrain):
    """TabulatedWheel.evaluate of the paper's table from Python: one point given as floats, and 100,000 points
    as arrays (per point). Adds to `m`; returns the report lines."""
    # the box and the points of bench_tabulated's BM_TableEvaluate: load and speed log-uniform, the slip uniform
    # from 0 to the branch's end (driving half)
    box = tw.TableBox(slip_max=0.6, load_min=0.9 * wheel.load, load_max=1.1 * wheel.load,
                      speed_min=wheel.peripheral_speed / math.sqrt(2.0), speed_max=wheel.peripheral_speed * math.sqrt(2.0))
    table = tw.TabulatedWheel.build(tw.Solver(wheel, terrain), box)
    rng = np.random.default_rng(42)
    n = 100_000
    load = np.exp(rng.uniform(math.log(box.load_min), math.log(box.load_max), n))
    speed = np.exp(rng.uniform(math.log(box.speed_min), math.log(box.speed_max), n))
    slip = np.array([table.top_slip(w, v) for w, v in zip(load.tolist(), speed.tolist())]) * rng.uniform(0.0, 1.0, n)
    points = list(zip(slip[:200].tolist(), load[:200].tolist(), speed[:200].tolist()))
    k = iter(range(10**9))
    m["python.table_evaluate_scalar_s"] = timed(lambda: table.evaluate(*points[next(k) % 200]), repeats, 2000)
    vec = timed(lambda: table.evaluate(slip, load, speed), repeats)  # threads=None: all hardware threads
    m["python.table_evaluate_vector_per_point_s"] = {kk: (v / n if kk != "n" else v) for kk, v in vec.items()}
    # 1 and 2 threads, the CPU time of the process beside the wall time, the load average around them
    load0, per = os.getloadavg()[0], {}
    for threads in (1, 2):
        wall, cpu = [], []
        for _ in range(repeats):
            c0, t0 = time.process_time(), time.perf_counter()
            table.evaluate(slip, load, speed, threads=threads)
            wall.append((time.perf_counter() - t0) / n), cpu.append((time.process_time() - c0) / n)
        per[threads] = (statistics.median(wall), statistics.median(cpu))
        m["python.table_evaluate_vector_%d_thread_per_point_s" % threads] = summary(wall)
    load1 = os.getloadavg()[0]
    return ["`TabulatedWheel.evaluate` of the paper's table: one point given as floats %s per call; %d points as "
            "arrays %s per point (all hardware threads)" % (fmt_s(m["python.table_evaluate_scalar_s"]), n,
                                                           fmt_s(m["python.table_evaluate_vector_per_point_s"])),
            "the same %d points on 1 thread %s, on 2 threads %s per point: 2 threads / 1 thread throughput %.2fx, CPU "
            "time per point %.2fx; load average (1 min) %.2f before, %.2f after, on %d CPUs"
            % (n, report.fmt(per[1][0], "s"), report.fmt(per[2][0], "s"), per[1][0] / per[2][0],
               per[2][1] / per[1][1], load0, load1, os.cpu_count())]


def fmt_s(x):
    return report.fmt(report.median(x), "s")


def worst(rows, ref, load):
    """Largest |dtheta_f|, |dtheta_r| [rad], |dTd|/W and theta_f relative difference of two lists of solutions."""
    e = {"theta_f_abs": 0.0, "theta_r_abs": 0.0, "td_over_load": 0.0, "theta_f": 0.0}
    for a, b in zip(rows, ref):
        e["theta_f_abs"] = max(e["theta_f_abs"], abs(a["theta_f"] - b["theta_f"]))
        e["theta_r_abs"] = max(e["theta_r_abs"], abs(a["theta_r"] - b["theta_r"]))
        e["td_over_load"] = max(e["td_over_load"], abs(a["td"] - b["td"]) / load)
        e["theta_f"] = max(e["theta_f"], abs(a["theta_f"] - b["theta_f"]) / abs(b["theta_f"]))
    return e


def scipy(slips, repeats, cold_slip, cxx_default, cxx_reference):
    """The baseline's warm sweep (per point, the cold first point excluded) and cold solve, its error against the
    engine's converged reference and its agreement with the engine at the same nodes (both from bench/cpp/cases)."""
    wheel, terrain = scipy_baseline.paper_case()
    model = scipy_baseline.Model(wheel, terrain)
    per_point, rows = [], None
    for _ in range(repeats):
        first = model.solve(slips[0])
        t0 = time.perf_counter()
        rows = [first] + model.sweep_from(first, slips[1:])
        per_point.append((time.perf_counter() - t0) / (len(slips) - 1))
    cold = timed(lambda: model.solve(cold_slip), repeats)
    if any(r is None for r in rows):
        raise RuntimeError("the SciPy baseline did not solve every slip of the sweep")
    W = wheel["load"]
    agree = worst(rows, cxx_default, W)
    return {
        "nodes": scipy_baseline.NODES,
        "measurements": {"scipy.warm_per_point_s": summary(per_point), "scipy.cold_s": cold,
                         "scipy.agreement": max(agree["theta_f_abs"], agree["theta_r_abs"], agree["td_over_load"])},
        "agreement_parts": agree,
        "error": worst(rows, cxx_reference, W),
        "nfev_per_warm": statistics.mean(r["nfev"] for r in rows[1:]),
    }
