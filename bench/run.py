# SPDX-License-Identifier: MIT
"""The benchmark suite in one command: ``python bench/run.py`` (``--quick`` for a short run).

Builds the C++ benchmarks (CMake, Release, TERRAWHEEL_BUILD_BENCHMARKS=ON) into build/bench, runs them, the
Python package's measurements and the SciPy baseline, judges every target of bench/targets.toml (PASS, MISS or
not measured), prints the table and writes bench/results/results.json and results.md; ``--write-results`` also
regenerates bench/RESULTS.md, ``--profile`` adds the callgrind profile (a second, -g build). The exit status is
nonzero only when something fails to run, not on a MISS.
"""

import argparse
import datetime
import importlib
import json
import os
import platform
import re
import shutil
import subprocess
import sys
import time
from pathlib import Path

import profiling
import python_side
import report

ROOT = Path(__file__).resolve().parent.parent
BENCH = ROOT / "bench"
COLD_SLIP = 0.1
SPDX = {"SPDX-License-Identifier": "MIT"}  # JSON has no comments: the licence is the first key
UNIT_S = {"ns": 1e-9, "us": 1e-6, "ms": 1e-3, "s": 1.0}
# Google Benchmark's own keys; every other number of a benchmark is a counter
GBENCH_KEYS = {"name", "family_index", "per_family_instance_index", "run_name", "run_type", "repetitions",
               "repetition_index", "threads", "iterations", "real_time", "cpu_time", "time_unit"}


def log(msg=""):
    print(msg, flush=True)


def rel(path):
    """A path relative to the repository: no machine paths in the outputs."""
    try:
        return str(Path(path).resolve().relative_to(ROOT))
    except ValueError:
        return str(path)


def run(cmd, **kw):
    return subprocess.run([str(c) for c in cmd], check=True, text=True, **kw)


def build(build_dir, jobs, flags=None, target=None):
    cmd = ["cmake", "-S", ROOT, "-B", build_dir, "-DCMAKE_BUILD_TYPE=Release", "-DTERRAWHEEL_BUILD_BENCHMARKS=ON",
           "-DTERRAWHEEL_BUILD_TESTS=OFF", "-DTERRAWHEEL_BUILD_PYTHON=OFF"]
    if flags:
        cmd.append("-DCMAKE_CXX_FLAGS=" + flags)
    if not (Path(build_dir) / "CMakeCache.txt").exists() and shutil.which("ninja"):
        cmd += ["-G", "Ninja"]
    log("build: %s (%d jobs)" % (rel(build_dir), jobs))
    run(cmd, stdout=subprocess.DEVNULL)
    run(["cmake", "--build", build_dir, "--parallel", str(jobs)] + (["--target", target] if target else []),
        stdout=subprocess.DEVNULL)
    return Path(build_dir) / "bench"


def machine(build_dir):
    info = {"logical_cpus": os.cpu_count(), "usable_cpus": len(os.sched_getaffinity(0)),
            "os": "%s %s" % (platform.system(), platform.release()), "python": platform.python_version()}
    m = re.search(r"^model name\s*:\s*(.*)$", Path("/proc/cpuinfo").read_text(), re.M)
    info["cpu_model"] = m.group(1).strip() if m else platform.processor()
    cache = dict(re.findall(r"^([A-Za-z0-9_]+):[A-Z]+=(.*)$", (Path(build_dir) / "CMakeCache.txt").read_text(), re.M))
    cxx = cache.get("CMAKE_CXX_COMPILER", "c++")
    info["compiler"] = run([cxx, "--version"], capture_output=True).stdout.splitlines()[0]
    info["build_type"] = cache.get("CMAKE_BUILD_TYPE")
    info["cxx_flags"] = " ".join(filter(None, (cache.get("CMAKE_CXX_FLAGS"), cache.get("CMAKE_CXX_FLAGS_RELEASE"))))
    git = ["git", "-C", ROOT]
    info["git_commit"] = run(git + ["rev-parse", "--short", "HEAD"], capture_output=True).stdout.strip()
    info["engine_commit"] = run(git + ["log", "-1", "--format=%h", "--", "cpp/include"],
                                capture_output=True).stdout.strip()
    info["dirty"] = bool(run(git + ["status", "--porcelain", "--", "cpp/include"], capture_output=True).stdout.strip())
    for mod in ("numpy", "scipy"):
        info[mod] = importlib.import_module(mod).__version__
    return info


def gbench(binary, outdir, repetitions, min_time, bench_filter=None):
    """One Google Benchmark binary, repeated and interleaved: {"gbench.<binary>.<run>.<field>": summary}."""
    out = outdir / ("%s.json" % binary.name)
    cmd = [binary, "--benchmark_repetitions=%d" % repetitions, "--benchmark_min_time=%g" % min_time,
           "--benchmark_enable_random_interleaving=true", "--benchmark_out=%s" % out, "--benchmark_out_format=json"]
    if bench_filter:
        cmd.append("--benchmark_filter=%s" % bench_filter)
    run(cmd, stdout=subprocess.DEVNULL)
    raw = json.loads(out.read_text())
    out.unlink()
    runs = {}
    for b in raw["benchmarks"]:
        if b.get("run_type") != "iteration":
            continue
        if b.get("error_occurred"):
            raise RuntimeError("%s %s: %s" % (binary.name, b["run_name"], b.get("error_message")))
        r = runs.setdefault(b["run_name"].replace("/real_time", ""), {})
        scale = UNIT_S[b["time_unit"]]
        r.setdefault("real_time", []).append(b["real_time"] * scale)
        r.setdefault("cpu_time", []).append(b["cpu_time"] * scale)
        for k, v in b.items():
            if k not in GBENCH_KEYS and isinstance(v, (int, float)) and not isinstance(v, bool):
                r.setdefault(k, []).append(float(v))
    return {"gbench.%s.%s.%s" % (binary.name, name, field): python_side.summary(v)
            for name, fields in runs.items() for field, v in fields.items()}


def allocations(bindir):
    p = subprocess.run([bindir / "alloc_check"], capture_output=True, text=True)
    rows = re.findall(r"^(\w+)\s+\d+\s+\d+\s+(\d+)\s+(\d+)\s", p.stdout, re.M)
    if p.returncode and not any(int(a) + int(b) for _, a, b in rows):
        raise RuntimeError("alloc_check failed:\n" + p.stdout + p.stderr)
    return sum(int(a) + int(b) for _, a, b in rows)


def cases(bindir, slips, nodes=None, tol=None):
    """The engine's warm sweep over `slips` (bench/cpp/cases.cpp) at the given numerical settings."""
    cmd = [bindir / "cases", "--slips", ",".join(repr(s) for s in slips)]
    if nodes:
        cmd += ["--nodes", str(nodes), "--tol", repr(tol)]
    return json.loads(run(cmd, capture_output=True).stdout)["sweep"]


def cheapest_as_accurate(settings, td_err, theta_f_err):
    """The fastest setting of the accuracy study at least as accurate as the given errors (within a factor 2:
    'equal accuracy'), or None."""
    ok = [s for s in settings if s["all_converged"] and s["td_err_over_load"] <= 2 * td_err
          and s["theta_f_rel_err"] <= 2 * theta_f_err]
    return min(ok, key=lambda s: s["warm_solve_s_median"]) if ok else None


def gbench_rows(meas):
    rows = []
    for key in sorted(k for k in meas if k.startswith("gbench.") and k.endswith(".real_time")):
        base = key[: -len(".real_time")]
        rt, ct, ev = meas[key], meas.get(base + ".cpu_time"), meas.get(base + ".evals")
        rows.append("| `%s` | %s | %s .. %s | %s | %s |" % (
            base[len("gbench."):], report.fmt(rt["median"], "s"), report.fmt(rt["min"], "s"),
            report.fmt(rt["max"], "s"), report.fmt(ct["median"], "s"), "%.1f" % ev["median"] if ev else ""))
    return rows


def threads(bindir, outdir, reps):
    """solve_batch on 1 and 2 threads, in a run of its own so that the load average brackets it."""
    log("threads: solve_batch, 1 and 2 threads")
    load0 = os.getloadavg()[0]
    batch = gbench(bindir / "bench_solver", outdir, reps["gbench"], reps["min_time"], "BM_Batch10k")
    load1 = os.getloadavg()[0]
    one, two = ("gbench.bench_solver.BM_Batch10k/threads:%d." % n for n in (1, 2))
    speed = batch[two + "items_per_second"]["median"] / batch[one + "items_per_second"]["median"]
    cpu = batch[two + "process_cpu_s_per_point"]["median"] / batch[one + "process_cpu_s_per_point"]["median"]
    line = ("2 threads / 1 thread: throughput %.2fx, CPU time of all threads per point %.2fx (1.00 = no parallel "
            "overhead; 2 idle cores would give %.2fx); results identical: %s; load average (1 min) %.2f before, %.2f "
            "after, on %d CPUs" % (speed, cpu, 2.0 / cpu, batch[two + "identical_1_vs_2_threads"]["median"] == 1.0,
                                   load0, load1, os.cpu_count()))
    return dict(batch, **{"threads.speedup": speed, "threads.cpu_ratio": cpu}), {"line": line}


def warm_sweep(bindir, outdir, rounds):
    """The accuracy-vs-cost study along the warm sweep; its default row is the warm-sweep target."""
    log("accuracy vs cost along the warm sweep (%d rounds)" % rounds)
    path = outdir / "accuracy.json"
    log(run([bindir / "accuracy", "--json", path, "--rounds", rounds], capture_output=True).stdout)
    acc = json.loads(path.read_text())
    path.unlink()
    d = acc["defaults"]
    s = next(s for s in acc["settings"] if s["quadrature_nodes"] == d["quadrature_nodes"]
             and s["tolerance"] == d["tolerance"])
    return {"warm_sweep.per_point_s": {"median": s["warm_solve_s_median"], "min": s["warm_solve_s_min"],
                                       "max": s["warm_solve_s_max"], "n": rounds},
            "warm_sweep.cpu_per_point_s": s["warm_solve_cpu_s_median"],
            "warm_sweep.td_err_over_load": s["td_err_over_load"]}, acc


def census(bindir, outdir, cases_):
    log("cold solves over the census (%d cases)" % cases_)
    path = outdir / "census.json"
    log(run([bindir / "census_cold", "--cases", cases_, "--json", path], capture_output=True).stdout.rstrip())
    c = json.loads(path.read_text())
    path.unlink()
    return {"census.median_s": {"median": c["median_s"], "min": c["min_s"], "max": c["max_s"],
                                "n": c["cases"] - c["without_branch"]}}


def rover(bindir, outdir, repeats):
    """The drive-cycle rover (examples/cpp/rover_drive_cycle.cpp), 4 wheels solved per step at 1 kHz: p99 and
    median of the wall time per step, one value per run."""
    log("drive-cycle rover (%d runs)" % repeats)
    p99, median, cpu_p99 = [], [], []

    def numbers(line):
        return [float(w) for w in line.replace(",", " ").split() if w.replace(".", "", 1).isdigit()]

    for _ in range(repeats):
        out = run([bindir / "rover_cycle", outdir / "rover_cycle.csv"], capture_output=True).stdout
        wall = next(x for x in out.splitlines() if x.startswith("wall time per step"))
        cpu = next(x for x in out.splitlines() if x.startswith("CPU time per step"))
        median.append(1e-6 * numbers(wall)[0]), p99.append(1e-6 * numbers(wall)[1])
        cpu_p99.append(1e-6 * numbers(cpu)[1])
        log("  " + wall)
        log("  " + cpu)
    (outdir / "rover_cycle.csv").unlink()
    return {"rover.p99_step_s": python_side.summary(p99), "rover.median_step_s": python_side.summary(median),
            "rover.p99_step_cpu_s": python_side.summary(cpu_p99)}


def scipy_comparison(bindir, acc, meas, repeats):
    """The SciPy baseline on the warm sweep's slips; its ratios to the engine at equal accuracy (the cheapest
    setting of the accuracy study) and for a cold solve (a new Solver). Adds to `meas`."""
    log("SciPy baseline (%d sweeps)" % repeats)
    slips, ref = acc["slips"], acc["reference"]
    sp = python_side.scipy(slips, repeats, COLD_SLIP, cases(bindir, slips),
                           cases(bindir, slips, ref["quadrature_nodes"], ref["tolerance"]))
    meas.update(sp.pop("measurements"))
    eq = cheapest_as_accurate(acc["settings"], sp["error"]["td_over_load"], sp["error"]["theta_f"])
    meas["cxx.equal_accuracy_warm_s"] = eq["warm_solve_s_median"] if eq else None
    eq_label = "%d nodes, tol %.0e" % (eq["quadrature_nodes"], eq["tolerance"]) if eq else "none as accurate"
    sp["rows"] = [("warm solve along the sweep, per point", "scipy.warm_per_point_s", "cxx.equal_accuracy_warm_s",
                   "at equal accuracy: " + eq_label),
                  ("cold solve at slip %.1f" % COLD_SLIP, "scipy.cold_s",
                   "gbench.bench_solver.BM_ColdSolve_Construct.real_time", "a new Solver")]
    sp["ratios"] = {key: report.median(meas[key]) / report.median(meas[c]) for _, key, c, _ in sp["rows"]
                    if meas.get(c)}
    for _, key, c, _ in sp["rows"][:1]:
        if key in sp["ratios"]:
            meas["scipy.warm_ratio"] = sp["ratios"][key]
    sp["agreement"] = meas["scipy.agreement"]
    return sp


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--quick", action="store_true", help="fewer repetitions and cases (about a minute)")
    ap.add_argument("--build-dir", default=str(ROOT / "build" / "bench"))
    ap.add_argument("--jobs", type=int, default=2, help="parallel build jobs")
    ap.add_argument("--no-build", action="store_true", help="use the existing build")
    ap.add_argument("--profile", action="store_true", help="add the callgrind profile (a second, -g build)")
    ap.add_argument("--write-results", action="store_true", help="regenerate bench/RESULTS.md from this run")
    ap.add_argument("--out", default=str(BENCH / "results"))
    args = ap.parse_args()
    reps = {"gbench": 3 if args.quick else 5, "min_time": 0.05 if args.quick else 0.1,
            "rounds": 7 if args.quick else 31, "census": 40 if args.quick else 200, "python": 5 if args.quick else 15,
            "scipy": 1 if args.quick else 3}

    started = time.perf_counter()
    outdir = Path(args.out)
    outdir.mkdir(parents=True, exist_ok=True)
    command = " ".join(["python bench/run.py"] + sys.argv[1:])
    data = {"command": command, "date": datetime.datetime.now(datetime.timezone.utc).strftime("%Y-%m-%d %H:%M UTC"),
            "load_before": round(os.getloadavg()[0], 2), "settings": reps}
    bindir = Path(args.build_dir) / "bench" if args.no_build else build(args.build_dir, args.jobs)
    data["machine"] = machine(args.build_dir)
    meas = {}

    log("allocations (bench/cpp/alloc_check)")
    meas["allocations.count"] = allocations(bindir)

    log("Google Benchmark (%d repetitions)" % reps["gbench"])
    meas.update(gbench(bindir / "bench_solver", outdir, reps["gbench"], reps["min_time"], "-BM_Batch10k"))
    for other in sorted(bindir.glob("bench_*")):  # e.g. bench_tabulated, when it is built
        if other.name != "bench_solver" and os.access(other, os.X_OK) and other.is_file():
            meas.update(gbench(other, outdir, reps["gbench"], reps["min_time"]))
    meas_threads, data["threads"] = threads(bindir, outdir, reps)
    meas.update(meas_threads)
    meas_warm, acc = warm_sweep(bindir, outdir, reps["rounds"])
    data["accuracy"] = acc
    meas.update(meas_warm)
    meas.update(census(bindir, outdir, reps["census"]))
    meas.update(rover(bindir, outdir, 1 if args.quick else 3))

    log("Python package")
    gb = "gbench.bench_solver."
    pmeas, lines, data["defaults"] = python_side.package(reps["python"],
                                                         meas[gb + "BM_InvalidInput.real_time"]["median"],
                                                         meas[gb + "BM_WarmSolve/step_1e-4:10.real_time"]["median"])
    meas.update(pmeas)
    data["python"] = {"lines": lines}
    data["scipy"] = scipy_comparison(bindir, acc, meas, reps["scipy"])

    if args.profile:
        log("callgrind profile")
        prof = profiling.profile(build(str(args.build_dir) + "-profile", args.jobs, "-g", "profile_driver"), outdir)
        data["profile"] = prof
        if prof is None:
            log("valgrind not found: no profile")

    data["load_after"] = round(os.getloadavg()[0], 2)
    data["run_seconds"] = time.perf_counter() - started
    data["measurements"] = meas
    data["gbench_rows"] = gbench_rows(meas)
    rows = report.judged(report.load_targets(), meas)
    data["targets"] = [{k: r[k] for k in ("id", "verdict", "value", "limit", "comparison", "unit")} for r in rows]
    (outdir / "results.json").write_text(json.dumps(dict(SPDX, **data), indent=1) + "\n")
    (outdir / "results.md").write_text(report.results_md(data, rows))
    if args.write_results:
        path = BENCH / "RESULTS.md"
        path.write_text(report.results_summary_md(data, rows, path.read_text() if path.exists() else ""))
    log()
    log(report.terminal_table(rows))
    log("\n%.0f s; wrote %s, %s%s" % (data["run_seconds"], rel(outdir / "results.json"), rel(outdir / "results.md"),
                                     ", bench/RESULTS.md" if args.write_results else ""))


if __name__ == "__main__":
    main()
