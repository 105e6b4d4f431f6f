# SPDX-License-Identifier: MIT
"""The terrawheel benchmark suite in one command: ``python bench/run.py``.

1. configures and builds the C++ benchmarks (CMake, Release, TERRAWHEEL_BUILD_BENCHMARKS=ON) into build/bench;
2. checks that a steady-state solve allocates nothing (bench/cpp/alloc_check.cpp);
3. runs the Google Benchmark suite (bench/cpp/bench_solver.cpp), repeated, as JSON;
4. runs the accuracy-vs-cost study (bench/cpp/accuracy.cpp);
5. runs the SciPy baseline (bench/scipy_baseline.py) on the same cases, checks that it agrees with the engine
   (through the Python package if it imports, and through the C++ helper bench/cpp/cases.cpp) and times it;
6. if the Python package imports, times Solver.solve and Solver.sweep from Python;
7. prints a table with medians, spread and the speed ratio against SciPy, and PASS/MISS against the targets;
   writes bench/results/results.json and bench/results/results.md.

``--profile`` also builds with -g and runs callgrind on fixed work (warm solves, cold solves, a sweep) and writes
the per-function profile to bench/results/profile_*.txt.
"""

import argparse
import datetime
import importlib
import json
import math
import os
import platform
import re
import shutil
import statistics
import subprocess
import sys
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
BENCH = ROOT / "bench"
TARGETS_CXX = ["bench_solver", "alloc_check", "accuracy", "cases", "profile_driver"]

# The targets.
TARGET_WARM_S = 25e-6  # warm sweep, per point, at Td rel. error <= 1e-8
TARGET_WARM_TD_ERR = 1e-8
TARGET_COLD_S = 150e-6  # cold solve
TARGET_SCIPY_RATIO = 500.0  # at equal accuracy
TARGET_THREAD_SCALING = 1.8  # 2-thread vs 1-thread batch throughput
AGREEMENT_RTOL = 1e-6  # C++ vs SciPy on theta_f, theta_r, Td, s

BASELINE_SLIPS = [round(0.02 * k, 2) for k in range(1, 16)]  # 0.02..0.30
COLD_SLIP = 0.1
UNIT_S = {"ns": 1e-9, "us": 1e-6, "ms": 1e-3, "s": 1.0}
SPDX = {"SPDX-License-Identifier": "MIT"}  # first key of every JSON file written (JSON has no comments)


def log(msg):
    print(msg, flush=True)


def rel(path):
    """A path relative to the repository (no machine paths in the outputs)."""
    try:
        return str(Path(path).resolve().relative_to(ROOT))
    except ValueError:
        return str(path)


def run(cmd, **kw):
    return subprocess.run([str(c) for c in cmd], check=True, text=True, **kw)


def summary(values):
    """median, min, max and quartiles of a list of numbers."""
    v = sorted(x for x in values if x is not None and not math.isnan(x))
    if not v:
        return None
    if len(v) >= 2:
        q = statistics.quantiles(v, n=4, method="inclusive")
        q1, q3 = q[0], q[2]
    else:
        q1 = q3 = v[0]
    return {"median": statistics.median(v), "min": v[0], "max": v[-1], "q1": q1, "q3": q3, "n": len(v)}


def relerr(a, b):
    if a is None or b is None:
        return math.inf
    if b == 0.0:
        return abs(a)
    return abs(a - b) / abs(b)


def fmt_time(s):
    if s is None or (isinstance(s, float) and math.isnan(s)):
        return "-"
    for unit, scale in (("s", 1.0), ("ms", 1e-3), ("us", 1e-6), ("ns", 1e-9)):
        if abs(s) >= scale:
            return "%.3g %s" % (s / scale, unit)
    return "%.3g ns" % (s / 1e-9)


# ---------------------------------------------------------------------------------------------------------------
# Machine and build
# ---------------------------------------------------------------------------------------------------------------


def cmake_cache(build_dir):
    out = {}
    path = Path(build_dir) / "CMakeCache.txt"
    if path.exists():
        for line in path.read_text().splitlines():
            m = re.match(r"^([A-Za-z0-9_]+):[A-Z]+=(.*)$", line)
            if m:
                out[m.group(1)] = m.group(2)
    return out


def machine_info(build_dir):
    info = {"logical_cpus": os.cpu_count()}
    try:
        info["usable_cpus"] = len(os.sched_getaffinity(0))
    except AttributeError:
        pass
    try:
        text = Path("/proc/cpuinfo").read_text()
        m = re.search(r"^model name\s*:\s*(.*)$", text, re.M)
        info["cpu_model"] = m.group(1).strip() if m else platform.processor()
        m = re.search(r"^cpu MHz\s*:\s*(.*)$", text, re.M)
        if m:
            info["cpu_mhz"] = float(m.group(1))
        flags = re.search(r"^flags\s*:\s*(.*)$", text, re.M)
        if flags:
            have = set(flags.group(1).split())
            info["simd"] = [f for f in ("sse4_2", "avx", "avx2", "fma", "avx512f") if f in have]
    except OSError:
        info["cpu_model"] = platform.processor()
    info["os"] = "%s %s" % (platform.system(), platform.release())
    info["python"] = platform.python_version()
    cache = cmake_cache(build_dir)
    cxx = cache.get("CMAKE_CXX_COMPILER")
    if cxx:
        try:
            info["compiler"] = subprocess.run([cxx, "--version"], capture_output=True, text=True).stdout.splitlines()[0]
        except (OSError, IndexError):
            info["compiler"] = Path(cxx).name
    build_type = cache.get("CMAKE_BUILD_TYPE", "")
    flags = " ".join(x for x in (cache.get("CMAKE_CXX_FLAGS", ""),
                                 cache.get("CMAKE_CXX_FLAGS_" + build_type.upper(), "")) if x)
    info["build_type"] = build_type
    info["cxx_flags"] = (flags + " -Wall -Wextra -Wpedantic").strip()
    ninja = Path(build_dir) / "build.ninja"  # the flags the benchmark was really compiled with
    if ninja.exists():
        m = re.search(r"^build bench/CMakeFiles/bench_solver\.dir/cpp/bench_solver\.cpp\.o:.*?^\s+FLAGS = (.*?)$",
                      ninja.read_text(), re.M | re.S)
        if m:
            info["cxx_flags"] = m.group(1).strip()
    if "-std=" not in info["cxx_flags"]:
        info["cxx_flags"] += " (no -std: the compiler's default, gnu++17 for GCC 11+)"
    if "-march" not in info["cxx_flags"]:
        info["cxx_flags"] += " (no -march: baseline x86-64 code)"
    info["generator"] = cache.get("CMAKE_GENERATOR")
    try:
        info["git_commit"] = subprocess.run(["git", "rev-parse", "--short", "HEAD"], cwd=ROOT, capture_output=True,
                                            text=True).stdout.strip()
        dirty = subprocess.run(["git", "status", "--porcelain", "--", "cpp/include"], cwd=ROOT, capture_output=True,
                               text=True).stdout.strip()
        info["engine_headers_modified"] = bool(dirty)
    except OSError:
        pass
    for mod in ("numpy", "scipy"):
        try:
            info[mod] = importlib.import_module(mod).__version__
        except ImportError:
            info[mod] = None
    return info


def loadavg():
    try:
        return [float(x) for x in Path("/proc/loadavg").read_text().split()[:3]]
    except OSError:
        return None


def build(build_dir, jobs, extra_flags=None, build_type="Release"):
    build_dir = Path(build_dir)
    cmd = ["cmake", "-S", ROOT, "-B", build_dir, "-DCMAKE_BUILD_TYPE=" + build_type,
           "-DTERRAWHEEL_BUILD_BENCHMARKS=ON", "-DTERRAWHEEL_BUILD_TESTS=OFF",
           "-DTERRAWHEEL_BUILD_PYTHON=OFF"]
    if extra_flags is not None:
        cmd.append("-DCMAKE_CXX_FLAGS=" + extra_flags)
    if not (build_dir / "CMakeCache.txt").exists() and shutil.which("ninja"):
        cmd += ["-G", "Ninja"]
    log("configure: cmake -S . -B %s -DCMAKE_BUILD_TYPE=%s -DTERRAWHEEL_BUILD_BENCHMARKS=ON%s"
        % (rel(build_dir), build_type, (" -DCMAKE_CXX_FLAGS='%s'" % extra_flags) if extra_flags else ""))
    run(cmd, stdout=subprocess.DEVNULL)
    log("build: cmake --build %s --parallel %d" % (rel(build_dir), jobs))
    run(["cmake", "--build", build_dir, "--parallel", str(jobs), "--target"] + TARGETS_CXX)
    return build_dir / "bench"


# ---------------------------------------------------------------------------------------------------------------
# C++ parts
# ---------------------------------------------------------------------------------------------------------------


def alloc_check(bindir):
    p = subprocess.run([bindir / "alloc_check"], capture_output=True, text=True)
    log(p.stdout.rstrip())
    return {"passed": p.returncode == 0, "output": p.stdout.strip().splitlines()}


STANDARD_KEYS = {"name", "family_index", "per_family_instance_index", "run_name", "run_type", "repetitions",
                 "repetition_index", "threads", "iterations", "real_time", "cpu_time", "time_unit",
                 "aggregate_name", "aggregate_unit", "error_occurred", "error_message"}


def google_benchmarks(bindir, outdir, repetitions, min_time, bench_filter):
    out = outdir / "bench_solver.json"
    cmd = [bindir / "bench_solver", "--benchmark_repetitions=%d" % repetitions,
           "--benchmark_min_time=%g" % min_time, "--benchmark_enable_random_interleaving=true",
           "--benchmark_format=json", "--benchmark_out=%s" % out, "--benchmark_out_format=json"]
    if bench_filter:
        cmd.append("--benchmark_filter=%s" % bench_filter)
    log("run: %s" % " ".join([rel(cmd[0])] + [str(c) for c in cmd[1:] if "benchmark_out=" not in str(c)]))
    run(cmd, stdout=subprocess.DEVNULL)
    raw = json.loads(out.read_text())
    ctx = raw.get("context", {})
    ctx.pop("host_name", None)
    if "executable" in ctx:
        ctx["executable"] = rel(ctx["executable"])
    out.write_text(json.dumps(dict(SPDX, **raw), indent=1) + "\n")
    runs = {}
    for b in raw["benchmarks"]:
        if b.get("run_type") != "iteration":
            continue
        r = runs.setdefault(b["run_name"], {"real": [], "cpu": [], "counters": {}, "errors": []})
        if b.get("error_occurred"):
            r["errors"].append(b.get("error_message"))
            continue
        scale = UNIT_S[b["time_unit"]]
        r["real"].append(b["real_time"] * scale)
        r["cpu"].append(b["cpu_time"] * scale)
        for k, v in b.items():
            if k not in STANDARD_KEYS and isinstance(v, (int, float)):
                r["counters"].setdefault(k, []).append(float(v))
    result = {}
    for name, r in runs.items():
        result[name] = {
            "real_time_s": summary(r["real"]),
            "cpu_time_s": summary(r["cpu"]),
            "counters": {k: summary(v) for k, v in r["counters"].items()},
            "errors": sorted(set(e for e in r["errors"] if e)),
        }
    context = raw.get("context", {})
    return result, {k: context.get(k) for k in ("library_build_type", "num_cpus", "mhz_per_cpu", "caches")}


def accuracy_study(bindir, outdir, rounds):
    out = outdir / "accuracy.json"
    p = run([bindir / "accuracy", "--json", out, "--rounds", str(rounds)], capture_output=True)
    log(p.stdout.rstrip())
    return json.loads(out.read_text()), p.stdout


def cxx_cases(bindir, nodes=None, tol=None):
    cmd = [bindir / "cases", "--slips", ",".join("%.2f" % s for s in BASELINE_SLIPS), "--cold", str(COLD_SLIP)]
    if nodes:
        cmd += ["--nodes", str(nodes)]
    if tol:
        cmd += ["--tol", repr(tol)]
    return json.loads(run(cmd, capture_output=True).stdout)


# ---------------------------------------------------------------------------------------------------------------
# SciPy baseline and the Python package
# ---------------------------------------------------------------------------------------------------------------


def load_baseline():
    sys.path.insert(0, str(BENCH))
    try:
        return importlib.import_module("scipy_baseline")
    finally:
        sys.path.pop(0)


def scipy_runs(repeats, cold_repeats, epsrel=None, rtol=None):
    """The baseline's warm sweep (0.02..0.30) and cold solve, timed with perf_counter (and process_time).

    epsrel, rtol: the baseline's quadrature and root tolerances (None: as shipped)."""
    sb = load_baseline()
    wheel, terrain = sb.paper_case()
    saved = sb.EPSREL
    if epsrel is not None:
        sb.EPSREL = epsrel
    kw = {} if rtol is None else {"rtol": rtol}
    step = getattr(sb, "_continuation", None)

    def warm(prev, slip):
        if step is not None:  # what sb.sweep does between points
            return step(wheel, terrain, prev, slip, **kw)
        return sb.solve(wheel, terrain, slip, guess=(prev["theta_f"], prev["theta_r"], prev["Td"]), **kw)

    try:
        first, per_point, per_point_cpu, whole, rows = [], [], [], [], None
        for _ in range(repeats):
            t0 = time.perf_counter()
            r0 = sb.solve(wheel, terrain, BASELINE_SLIPS[0], **kw)
            t1, c1 = time.perf_counter(), time.process_time()
            rows = [r0]
            for s in BASELINE_SLIPS[1:]:
                rows.append(warm(rows[-1], s))
            t2, c2 = time.perf_counter(), time.process_time()
            first.append(t1 - t0)
            per_point.append((t2 - t1) / (len(BASELINE_SLIPS) - 1))
            per_point_cpu.append((c2 - c1) / (len(BASELINE_SLIPS) - 1))
            whole.append((t2 - t0) / len(BASELINE_SLIPS))
        cold, cold_cpu, cold_row = [], [], None
        for _ in range(cold_repeats):
            t0, c0 = time.perf_counter(), time.process_time()
            cold_row = sb.solve(wheel, terrain, COLD_SLIP, **kw)
            cold.append(time.perf_counter() - t0)
            cold_cpu.append(time.process_time() - c0)
    finally:
        sb.EPSREL = saved
    nfev = [r.get("nfev") for r in rows[1:] if r.get("nfev") is not None]
    pick = ("slip", "theta_f", "theta_r", "Td", "s")
    return {
        "epsrel": epsrel if epsrel is not None else saved,
        "rtol": rtol,
        "sweep": [{k: r[k] for k in pick} for r in rows],
        "cold": {k: cold_row[k] for k in pick} if cold_row else None,
        "warm_solve_s": summary(per_point),
        "warm_solve_cpu_s": summary(per_point_cpu),
        "first_point_s": summary(first),
        "sweep_per_point_s": summary(whole),
        "cold_solve_s": summary(cold),
        "cold_solve_cpu_s": summary(cold_cpu),
        "nfev_per_warm_solve": statistics.mean(nfev) if nfev else None,
        "repeats": repeats,
        "cold_repeats": cold_repeats,
    }


def compare_rows(scipy_rows, cxx_rows, key_map=None):
    """Largest relative difference per quantity (theta_f, theta_r, Td, s)."""
    key_map = key_map or {"theta_f": "theta_f", "theta_r": "theta_r", "Td": "td", "s": "s"}
    worst = {k: 0.0 for k in key_map}
    for a, b in zip(scipy_rows, cxx_rows):
        for ks, kc in key_map.items():
            worst[ks] = max(worst[ks], relerr(a[ks], b.get(kc) if isinstance(b, dict) else getattr(b, kc)))
    return worst


def python_package(scipy, cxx_bench, repeats):
    """Agreement and per-call overhead of the Python package, if it imports."""
    try:
        import numpy as np
        import terrawheel as tw
    except Exception as e:  # noqa: BLE001 - any import failure means "not available"
        return {"available": False, "reason": "%s: %s" % (type(e).__name__, e)}
    out = {"available": True, "version": getattr(tw, "__version__", None)}
    try:
        wheel, terrain = tw.presets.muro1993()
        solver = tw.Solver(wheel, terrain)
        rows = [solver.solve(s) for s in BASELINE_SLIPS]
        out["agreement"] = compare_rows(scipy["sweep"], [{"theta_f": r.theta_f, "theta_r": r.theta_r, "td": r.td,
                                                          "s": r.s} for r in rows])
        out["agreement_ok"] = all(v <= AGREEMENT_RTOL for v in out["agreement"].values())

        n_calls = 200
        solver.solve(0.1)
        per_call, per_call_cpu = [], []
        for _ in range(repeats):
            t0, c0 = time.perf_counter(), time.process_time()
            for k in range(n_calls):
                solver.solve(0.1 if k & 1 else 0.101)
            per_call.append((time.perf_counter() - t0) / n_calls)
            per_call_cpu.append((time.process_time() - c0) / n_calls)
        out["solve_s"] = summary(per_call)
        out["solve_cpu_s"] = summary(per_call_cpu)

        slips = np.linspace(0.0, 0.30, 31)
        sw = solver.sweep(slips, threads=1)
        td = np.asarray(sw.td)
        out["sweep_returns_numpy"] = isinstance(sw.td, np.ndarray) and td.shape == slips.shape
        per_sweep, per_sweep_cpu = [], []
        for _ in range(repeats):
            t0, c0 = time.perf_counter(), time.process_time()
            sw = solver.sweep(slips, threads=1)
            np.asarray(sw.td).sum()
            per_sweep.append(time.perf_counter() - t0)
            per_sweep_cpu.append(time.process_time() - c0)
        out["sweep_s"] = summary(per_sweep)
        out["sweep_cpu_s"] = summary(per_sweep_cpu)
        out["sweep_points"] = len(slips)

        # The binding's own cost, measured where the C++ side does (almost) nothing: try_solve at an invalid slip
        # returns at once, so its time is argument conversion, the call and the Result object; a sweep of invalid
        # slips gives the per-call and per-point cost of numpy in / numpy out (plus one Solver construction).
        n_calls = 2000
        floor = []
        for _ in range(repeats):
            t0 = time.perf_counter()
            for _k in range(n_calls):
                solver.try_solve(-1.0)
            floor.append((time.perf_counter() - t0) / n_calls)
        out["call_overhead_s"] = summary(floor)
        sweep_floor = {}
        for n in (1, 1001):
            bad = np.full(n, -1.0)
            ts = []
            for _ in range(repeats):
                t0 = time.perf_counter()
                np.asarray(solver.sweep(bad, threads=1).td).sum()
                ts.append(time.perf_counter() - t0)
            sweep_floor[n] = summary(ts)["median"]
        out["sweep_overhead_per_call_s"] = sweep_floor[1]
        out["sweep_overhead_per_point_s"] = (sweep_floor[1001] - sweep_floor[1]) / 1000.0
        cxx_warm = cxx_bench.get("BM_WarmSolve/step_1e-4:10", {}).get("real_time_s")
        cxx_sweep = cxx_bench.get("BM_SweepAPI_0_30/threads:1/real_time", {}).get("real_time_s")
        out["cxx_warm_solve_s"] = cxx_warm["median"] if cxx_warm else None
        out["cxx_sweep_s"] = cxx_sweep["median"] if cxx_sweep else None
    except Exception as e:  # noqa: BLE001 - the package is work in progress: report, do not fail the run
        out["error"] = "%s: %s" % (type(e).__name__, e)
    return out


# ---------------------------------------------------------------------------------------------------------------
# Profile
# ---------------------------------------------------------------------------------------------------------------


def profile(build_dir, jobs, outdir, cases=(("warm", 100), ("cold", 50), ("sweep", 4), ("construct", 10))):
    if not shutil.which("valgrind") or not shutil.which("callgrind_annotate"):
        return {"available": False, "reason": "valgrind/callgrind_annotate not found"}
    bindir = build(build_dir, jobs, extra_flags="-g")
    result = {"available": True, "flags": "-O3 -DNDEBUG -g", "cases": {}}
    for case, count in cases:
        cg = outdir / ("callgrind.%s.out" % case)
        run(["valgrind", "--tool=callgrind", "--instr-atstart=no", "--callgrind-out-file=%s" % cg,
             bindir / "profile_driver", case, str(count)], capture_output=True)
        text = {}
        for mode in ("no", "yes"):
            text[mode] = strip_paths(run(["callgrind_annotate", "--auto=no", "--inclusive=%s" % mode,
                                          "--threshold=99", cg], capture_output=True).stdout)
        total, rows = parse_callgrind(text["no"])
        _, incl = parse_callgrind(text["yes"], inclusive=True)
        (outdir / ("profile_%s.txt" % case)).write_text(
            "# SPDX-License-Identifier: MIT\n# callgrind, %s x %d (profile_driver), exclusive then inclusive\n\n%s\n\n%s"
            % (case, count, text["no"], text["yes"]))
        cg.unlink()
        result["cases"][case] = {"count": count, "total_ir": total, "ir_per_call": total / count if total else None,
                                 "exclusive": rows[:15], "inclusive": incl[:25]}
    return result


def strip_paths(text):
    """callgrind_annotate output without this machine's directories."""
    text = text.replace(str(ROOT) + "/", "")
    return re.sub(r"(?m)^(Profiled target:\s+)\S*/", r"\1", text)


def simplify_symbol(name):
    """A short function name: no file, object, namespace or argument list."""
    name = re.sub(r"\s+\[[^\]]*\]$", "", name.strip())  # object file
    if ":" in name and re.match(r"^[^ (<]*\.(?:c|h|cc|cpp|hpp|S|inc)?:", name) or name.startswith("???:"):
        name = name.split(":", 1)[1]
    for prefix in ("terrawheel::detail::", "terrawheel::", "detail::"):
        name = name.replace(prefix, "")
    out, depth = [], 0  # drop argument lists, keep template arguments
    for ch in name:
        if ch == "(":
            depth += 1
            if depth == 1:
                out.append("()")
            continue
        if ch == ")":
            depth -= 1
            continue
        if depth == 0:
            out.append(ch)
    name = "".join(out)
    name = re.sub(r"\{lambda\(\)#(\d+)\}", r"lambda#\1", name)
    name = name.replace("() const", "()").replace("()::", "::")
    return re.sub(r"@@GLIBC[_0-9.]*", "", name)[:120]


def parse_callgrind(text, inclusive=False):
    """Total Ir and per-function Ir. Inlined code appears once per source file: exclusive costs of those parts add
    up, inclusive costs overlap (the largest part is kept)."""
    total, acc = None, {}
    for line in text.splitlines():
        m = re.match(r"^\s*([\d,]+)\s+(?:\(\s*[\d.]+%\)\s+)?(.*)$", line)
        if not m or not m.group(2):
            continue
        ir = int(m.group(1).replace(",", ""))
        if "PROGRAM TOTALS" in m.group(2):
            total = ir
            continue
        rest = m.group(2)
        if rest.startswith("=>") or rest.startswith("*") or not re.search(r"[A-Za-z_]", rest):
            continue
        name = simplify_symbol(rest)
        if name in ("main", "0x") or name.startswith("0x") or name.startswith("_start") or "libc_start" in name:
            continue
        acc[name] = max(acc.get(name, 0), ir) if inclusive else acc.get(name, 0) + ir
    rows = sorted(({"ir": v, "percent": 100.0 * v / total if total else None, "function": k} for k, v in acc.items()),
                  key=lambda r: -r["ir"])
    return total, rows


# ---------------------------------------------------------------------------------------------------------------
# Targets and report
# ---------------------------------------------------------------------------------------------------------------


def med(bench, name, key="real_time_s"):
    b = bench.get(name)
    return b[key]["median"] if b and b.get(key) else None


def counter(bench, name, key):
    b = bench.get(name)
    c = b["counters"].get(key) if b else None
    return c["median"] if c else None


def find_setting(settings, nodes, tol):
    return next((s for s in settings if s["quadrature_nodes"] == nodes and s["tolerance"] == tol), None)


def cheapest_at_least_as_accurate(settings, td_err, theta_f_err):
    ok = [s for s in settings if s["all_converged"] and s["td_rel_err"] <= td_err and s["theta_f_rel_err"] <= theta_f_err]
    return min(ok, key=lambda s: s["warm_solve_s_median"]) if ok else None


def evaluate_targets(bench, acc, scipy_variants, alloc, agreement):
    """PASS/MISS per target, on wall-clock medians; single-thread targets also on CPU-time medians."""
    t = {}
    settings = acc["settings"]
    default = find_setting(settings, 24, 1e-11)

    # warm sweep per point at Td rel. error <= 1e-8: the default settings (1 % sweep), or the cheapest setting
    # of the accuracy study (2 % sweep) that reaches the accuracy
    cands = []
    if default and default["td_rel_err"] <= TARGET_WARM_TD_ERR and med(bench, "BM_Sweep_0_30"):
        cands.append({"setting": "default settings (24 nodes, tol 1e-11), BM_Sweep_0_30 (1 % steps)",
                      "value_s": med(bench, "BM_Sweep_0_30") / 31.0,
                      "cpu_s": med(bench, "BM_Sweep_0_30", "cpu_time_s") / 31.0, "td_rel_err": default["td_rel_err"]})
    best = cheapest_at_least_as_accurate([s for s in settings if not s.get("extra")], TARGET_WARM_TD_ERR, 1.0)
    if best:
        cands.append({"setting": "%d nodes, tol %.0e, accuracy study (2 %% steps)"
                                 % (best["quadrature_nodes"], best["tolerance"]),
                      "value_s": best["warm_solve_s_median"], "cpu_s": best.get("warm_solve_cpu_s_median"),
                      "td_rel_err": best["td_rel_err"]})
    if cands:
        c = min(cands, key=lambda c: c["value_s"])
        t["warm_sweep"] = dict(c, target="warm sweep <= 25 us per point at Td rel. error <= 1e-8", candidates=cands,
                               passed=c["value_s"] <= TARGET_WARM_S,
                               passed_cpu=min(x["cpu_s"] for x in cands if x["cpu_s"]) <= TARGET_WARM_S)
    else:
        t["warm_sweep"] = {"target": "warm sweep <= 25 us per point at Td rel. error <= 1e-8", "passed": False,
                           "passed_cpu": False, "value_s": None}
    # cold
    cold, cold_cpu = med(bench, "BM_ColdSolve"), med(bench, "BM_ColdSolve", "cpu_time_s")
    t["cold"] = {"target": "cold solve (reset + try_solve(0.1)) <= 150 us", "value_s": cold, "cpu_s": cold_cpu,
                 "construct_s": med(bench, "BM_ColdSolve_Construct"), "new_load_s": med(bench, "BM_ColdSolve_NewLoad"),
                 "passed": cold is not None and cold <= TARGET_COLD_S,
                 "passed_cpu": cold_cpu is not None and cold_cpu <= TARGET_COLD_S}
    # SciPy at equal accuracy: the cheapest C++ setting at least as accurate as each SciPy variant
    if scipy_variants:
        rows = []
        for v in scipy_variants:
            err = v["accuracy_vs_reference"]
            eq = cheapest_at_least_as_accurate(settings, err["Td"], err["theta_f"])
            rows.append({"scipy": v["label"], "scipy_td_rel_err": err["Td"], "scipy_theta_f_rel_err": err["theta_f"],
                         "scipy_warm_s": v["warm_solve_s"]["median"],
                         "scipy_warm_cpu_s": v["warm_solve_cpu_s"]["median"],
                         "cxx_setting": ("%d nodes, tol %.0e" % (eq["quadrature_nodes"], eq["tolerance"])) if eq
                         else None,
                         "cxx_td_rel_err": eq["td_rel_err"] if eq else None,
                         "cxx_warm_s": eq["warm_solve_s_median"] if eq else None,
                         "ratio": v["warm_solve_s"]["median"] / eq["warm_solve_s_median"] if eq else None,
                         "ratio_cpu": (v["warm_solve_cpu_s"]["median"] / eq["warm_solve_cpu_s_median"])
                         if eq and eq.get("warm_solve_cpu_s_median") else None})
        matched = [r for r in rows if r["ratio"]]
        tight = scipy_variants[0]
        cxx_cold, cxx_cold_cpu = med(bench, "BM_ColdSolve_Construct"), med(bench, "BM_ColdSolve_Construct", "cpu_time_s")
        cold_ratio = tight["cold_solve_s"]["median"] / cxx_cold if cxx_cold and tight.get("cold_solve_s") else None
        cold_ratio_cpu = (tight["cold_solve_cpu_s"]["median"] / cxx_cold_cpu
                          if cxx_cold_cpu and tight.get("cold_solve_cpu_s") else None)
        warm_ratio = min(r["ratio"] for r in matched) if matched else None
        warm_ratio_cpu = min(r["ratio_cpu"] for r in matched if r["ratio_cpu"]) if matched else None
        t["scipy"] = {"target": ">= 500x faster than SciPy at equal accuracy (warm sweep and cold solve)",
                      "warm": rows, "warm_ratio": warm_ratio, "cold_ratio": cold_ratio,
                      "warm_ratio_cpu": warm_ratio_cpu, "cold_ratio_cpu": cold_ratio_cpu,
                      "passed_cpu": bool(warm_ratio_cpu and cold_ratio_cpu
                                         and min(warm_ratio_cpu, cold_ratio_cpu) >= TARGET_SCIPY_RATIO),
                      "cold_ratio_reset": tight["cold_solve_s"]["median"] / cold if cold else None,
                      "passed": bool(warm_ratio and cold_ratio and min(warm_ratio, cold_ratio) >= TARGET_SCIPY_RATIO)}
    # threads
    one = counter(bench, "BM_Batch10k/threads:1/real_time", "items_per_second")
    two = counter(bench, "BM_Batch10k/threads:2/real_time", "items_per_second")
    identical = counter(bench, "BM_Batch10k/threads:2/real_time", "identical_1_vs_2_threads")
    if one and two:
        # work efficiency: CPU time of all threads per point, 1 thread over 2 threads (1 = no parallel overhead);
        # 2 x efficiency is the speed-up that two otherwise idle cores would give
        c1 = counter(bench, "BM_Batch10k/threads:1/real_time", "process_cpu_s_per_point")
        c2 = counter(bench, "BM_Batch10k/threads:2/real_time", "process_cpu_s_per_point")
        t["threads"] = {"target": "2-thread batch >= 1.8x 1-thread throughput, identical results",
                        "ratio": two / one, "items_per_s_1": one, "items_per_s_2": two,
                        "work_efficiency": c1 / c2 if c1 and c2 else None,
                        "identical": identical == 1.0,
                        "passed": two / one >= TARGET_THREAD_SCALING and identical == 1.0}
    t["allocations"] = {"target": "zero allocations per solve", "passed": alloc["passed"]}
    if agreement is not None:
        t["agreement"] = {"target": "C++ agrees with SciPy to 1e-6 relative (theta_f, theta_r, Td, s)",
                          "worst": agreement, "passed": all(v <= AGREEMENT_RTOL for v in agreement.values())}
    return t


BENCH_ROWS = [
    ("BM_ColdSolve", "cold: reset() + try_solve(0.1)", None),
    ("BM_ColdSolve_NewLoad", "cold, reset() + a new load each call", None),
    ("BM_ColdSolve_Construct", "cold, new Solver each time", None),
    ("BM_WarmSolve/step_1e-4:10", "warm, slip 0.100 <-> 0.101", None),
    ("BM_WarmSolve/step_1e-4:100", "warm, slip 0.10 <-> 0.11", None),
    ("BM_WarmSolve_Load", "warm, slip and load moving", None),
    ("BM_Sweep_0_30", "sweep 0..0.30 by hand (31 pts, all converge)", "s_per_point"),
    ("BM_Sweep_0_60", "sweep 0..0.60 by hand (61 pts, to past the fold)", "s_per_point"),
    ("BM_SweepAPI_0_30/threads:1/real_time", "terrawheel::sweep 0..0.30, 1 thread", "s_per_point"),
    ("BM_SweepAPI_0_30/threads:2/real_time", "terrawheel::sweep 0..0.30, 2 threads", "s_per_point"),
    ("BM_SweepAPI_0_60/threads:1/real_time", "terrawheel::sweep 0..0.60, 1 thread", "s_per_point"),
    ("BM_SweepAPI_0_60/threads:2/real_time", "terrawheel::sweep 0..0.60, 2 threads", "s_per_point"),
    ("BM_Sweep_Baseline", "baseline sweep 0.02..0.30 step 0.02", "s_per_point"),
    ("BM_Batch10k/threads:1/real_time", "solve_batch 10k pairs, 1 thread", "s_per_point"),
    ("BM_Batch10k/threads:2/real_time", "solve_batch 10k pairs, 2 threads", "s_per_point"),
    ("BM_Residual", "one evaluate_forces (cost floor)", None),
]


def pm(ok):
    return "PASS" if ok else "MISS"


def report(data):
    """Markdown: the tables and the targets."""
    bench, acc, targets = data["benchmarks"], data["accuracy"], data["targets"]
    m = data["machine"]
    L = ["<!-- SPDX-License-Identifier: MIT -->", "# terrawheel benchmark results", "", "Generated by `python bench/run.py` on %s." % data["date"], ""]
    L.append("- CPU: %s, %s logical CPUs (%s usable), SIMD: %s" % (m.get("cpu_model"), m.get("logical_cpus"),
                                                                m.get("usable_cpus"), ", ".join(m.get("simd", []))))
    L.append("- OS: %s; Python %s, NumPy %s, SciPy %s" % (m.get("os"), m.get("python"), m.get("numpy"),
                                                          m.get("scipy")))
    L.append("- compiler: %s; build type %s; flags `%s`" % (m.get("compiler"), m.get("build_type"),
                                                             m.get("cxx_flags")))
    L.append("- engine: commit %s%s; Google Benchmark library build type: %s"
             % (m.get("git_commit"), " (engine headers modified)" if m.get("engine_headers_modified") else "",
                data["benchmark_context"].get("library_build_type")))
    L.append("- load average (1, 5, 15 min) before / after: %s / %s" % (data.get("load_before"),
                                                                       data.get("load_after")))
    L.append("- %d repetitions per benchmark, interleaved, min time %.3g s each; medians and min..max over "
             "repetitions" % (data["settings"]["repetitions"], data["settings"]["min_time"]))
    L += ["", "## C++ engine (Google Benchmark)", ""]
    L.append("| benchmark | case | wall median | wall min .. max | CPU median | wall per point | evals/solve |")
    L.append("|---|---|---|---|---|---|---|")
    for name, label, per_point in BENCH_ROWS:
        b = bench.get(name)
        if not b or not b["real_time_s"]:
            continue
        rt, ct = b["real_time_s"], b["cpu_time_s"]
        npts = b["counters"].get("points")
        pp = rt["median"] / npts["median"] if per_point and npts else None
        ev = b["counters"].get("evals") or b["counters"].get("evals_per_point")
        conv, pts = b["counters"].get("converged"), b["counters"].get("points")
        if conv and pts and conv["median"] < pts["median"]:
            label += "; %d converge" % round(conv["median"])
        L.append("| `%s` | %s | %s | %s .. %s | %s | %s | %s |" % (
            name.replace("/real_time", ""), label, fmt_time(rt["median"]), fmt_time(rt["min"]), fmt_time(rt["max"]),
            fmt_time(ct["median"]), fmt_time(pp) if pp else "", "%.1f" % ev["median"] if ev else ""))
    L += ["", "## Accuracy vs cost", "",
          "Warm sweep 0.02..0.30 in 2 %% steps; errors are the largest relative error over the sweep against the "
          "reference (128 nodes, tol 1e-14); %s rounds, interleaved." % acc.get("rounds"), ""]
    L.append("| nodes | tol | Td rel. err | |dTd|/W | theta_f rel. err | evals/solve | warm solve median | "
             "q1 .. q3 | CPU median |")
    L.append("|---|---|---|---|---|---|---|---|---|")
    for s in acc["settings"]:
        L.append("| %d%s | %.0e | %.1e | %.1e | %.1e | %.2f | %s | %s .. %s | %s |%s" % (
            s["quadrature_nodes"], "*" if s.get("extra") else "", s["tolerance"], s["td_rel_err"],
            s.get("td_err_over_load", math.nan), s["theta_f_rel_err"], s["evals_per_warm_solve"],
            fmt_time(s["warm_solve_s_median"]), fmt_time(s["warm_solve_s_q1"]), fmt_time(s["warm_solve_s_q3"]),
            fmt_time(s.get("warm_solve_cpu_s_median")), "" if s["all_converged"] else " not all converged"))
    L.append("")
    L.append("(* beyond the study's grid, to match the accuracy of the SciPy baseline.)")
    L.append("")
    scipy = data.get("scipy") or []
    if scipy:
        L += ["## Against the SciPy baseline (same cases, same run)", ""]
        agr = data.get("agreement_cxx")
        if agr:
            L.append("SciPy (as shipped) vs C++ (default settings), largest relative difference over the sweep and "
                     "the cold solve: %s." % ", ".join("%s %.1e" % kv for kv in agr.items()))
            L.append("")
        L.append("| SciPy variant | its Td / theta_f error | SciPy warm solve (min .. max) | C++ at equal accuracy | "
                 "C++ warm solve | ratio (wall) | ratio (CPU) |")
        L.append("|---|---|---|---|---|---|---|")
        for r, v in zip(targets["scipy"]["warm"], scipy):
            L.append("| %s | %.1e / %.1e | %s (%s .. %s) | %s | %s | %s | %s |" % (
                r["scipy"], r["scipy_td_rel_err"], r["scipy_theta_f_rel_err"], fmt_time(r["scipy_warm_s"]),
                fmt_time(v["warm_solve_s"]["min"]), fmt_time(v["warm_solve_s"]["max"]),
                r["cxx_setting"] or "none in the study", fmt_time(r["cxx_warm_s"]),
                "%.0fx" % r["ratio"] if r["ratio"] else "-", "%.0fx" % r["ratio_cpu"] if r["ratio_cpu"] else "-"))
        L.append("")
        tight = scipy[0]
        L.append("| case | C++ median | SciPy median (min .. max) | SciPy / C++ |")
        L.append("|---|---|---|---|")
        default = find_setting(acc["settings"], 24, 1e-11)
        rows = [("cold solve at 0.1, new Solver", med(bench, "BM_ColdSolve_Construct"), tight["cold_solve_s"]),
                ("cold solve at 0.1, reset() + try_solve", med(bench, "BM_ColdSolve"), tight["cold_solve_s"]),
                ("warm sweep 0.02..0.30, per point, default settings",
                 default["warm_solve_s_median"] if default else None, tight["warm_solve_s"]),
                ("whole baseline sweep incl. its cold first point, per point",
                 (med(bench, "BM_Sweep_Baseline") or math.nan) / len(BASELINE_SLIPS), tight["sweep_per_point_s"])]
        for label, cxx, sp in rows:
            if not sp:
                continue
            L.append("| %s | %s | %s (%s .. %s) | %s |" % (label, fmt_time(cxx), fmt_time(sp["median"]),
                                                       fmt_time(sp["min"]), fmt_time(sp["max"]),
                                                       "%.0fx" % (sp["median"] / cxx) if cxx else "-"))
        L.append("")
    py = data.get("python_package")
    L += ["## Python package", ""]
    if not py or not py.get("available"):
        L.append("Not importable in this run (%s): skipped." % (py or {}).get("reason", "not tried"))
    elif py.get("error"):
        L.append("Imported, but the benchmark failed: %s" % py["error"])
    else:
        L.append("- `Solver.solve` per call (warm, slip 0.100 <-> 0.101): %s wall (%s CPU); the C++ try_solve "
                 "(BM_WarmSolve/10): %s wall" % (fmt_time(py["solve_s"]["median"]), fmt_time(py["solve_cpu_s"]["median"]),
                                                 fmt_time(py.get("cxx_warm_solve_s"))))
        L.append("- the binding's own cost per call (try_solve at an invalid slip, no C++ work): %s (min %s)"
                 % (fmt_time(py["call_overhead_s"]["median"]), fmt_time(py["call_overhead_s"]["min"])))
        L.append("- `Solver.sweep` of %d points (numpy in, numpy out: %s), 1 thread: %s wall (%s CPU); C++ "
                 "terrawheel::sweep: %s wall" % (py["sweep_points"], py.get("sweep_returns_numpy"),
                                                 fmt_time(py["sweep_s"]["median"]), fmt_time(py["sweep_cpu_s"]["median"]),
                                                 fmt_time(py.get("cxx_sweep_s"))))
        L.append("- `Solver.sweep` fixed cost per call %s (1 invalid slip: one Solver built, arrays out) and %s per "
                 "point (1001 invalid slips)" % (fmt_time(py["sweep_overhead_per_call_s"]),
                                                 fmt_time(py["sweep_overhead_per_point_s"])))
        L.append("- agreement with SciPy: %s" % ", ".join("%s %.1e" % kv for kv in py["agreement"].items()))
    L += ["", "## Targets", "", "Verdicts on wall-clock medians; `[CPU: ...]` is the verdict on CPU-time medians, "
          "which another tenant's load disturbs least.", ""]
    L += ["- " + line for line in target_lines(targets)]
    L.append("")
    prof = data.get("profile")
    if prof and prof.get("available"):
        L += ["## Profile (callgrind, %s)" % prof["flags"], ""]
        for case, p in prof["cases"].items():
            L += ["### %s x %d: %.3g instructions per call" % (case, p["count"], p["ir_per_call"] or 0), "",
                  "| inclusive Ir % | function | | exclusive Ir % | function |", "|---|---|---|---|---|"]
            incl = [r for r in p["inclusive"] if r["percent"] is not None and r["percent"] < 99.5][:12]
            excl = p["exclusive"][:12]
            for k in range(max(len(incl), len(excl))):
                a = incl[k] if k < len(incl) else None
                b = excl[k] if k < len(excl) else None
                L.append("| %s | %s | | %s | %s |" % ("%.1f" % a["percent"] if a else "", "`%s`" % a["function"] if a
                                                     else "", "%.1f" % b["percent"] if b else "",
                                                     "`%s`" % b["function"] if b else ""))
            L.append("")
    return "\n".join(L) + "\n"


def target_lines(targets):
    out = []
    w = targets["warm_sweep"]
    if w.get("value_s") is not None:
        out.append("%s  warm sweep <= 25 us/point at Td rel. err <= 1e-8: %s per point (%s, Td err %.1e) [CPU: %s]"
                   % (pm(w["passed"]), fmt_time(w["value_s"]), w["setting"], w["td_rel_err"], pm(w["passed_cpu"])))
        for c in w["candidates"]:
            out.append("      %s: %s wall, %s CPU per point" % (c["setting"], fmt_time(c["value_s"]),
                                                                fmt_time(c["cpu_s"])))
    else:
        out.append("MISS  warm sweep: no setting reached Td rel. err <= 1e-8")
    c = targets["cold"]
    out.append("%s  cold <= 150 us: %s wall, %s CPU (reset + try_solve); new Solver %s; new load %s [CPU: %s]"
               % (pm(c["passed"]), fmt_time(c["value_s"]), fmt_time(c["cpu_s"]), fmt_time(c["construct_s"]),
                  fmt_time(c["new_load_s"]), pm(c["passed_cpu"])))
    s = targets.get("scipy")
    if s:
        parts = []
        for r in s["warm"]:
            parts.append("%s: %s vs C++ %s" % (r["scipy"], "%.0fx" % r["ratio"] if r["ratio"] else "no C++ setting as "
                                               "accurate", r["cxx_setting"] or "-"))
        out.append("%s  >= 500x SciPy at equal accuracy: warm sweep %s; cold solve %s (new Solver; %s with reset) "
                   "[CPU: %s; warm %s, cold %s]"
                   % (pm(s["passed"]), "; ".join(parts), "%.0fx" % s["cold_ratio"] if s["cold_ratio"] else "-",
                      "%.0fx" % s["cold_ratio_reset"] if s["cold_ratio_reset"] else "-", pm(s.get("passed_cpu")),
                      "%.0fx" % s["warm_ratio_cpu"] if s.get("warm_ratio_cpu") else "-",
                      "%.0fx" % s["cold_ratio_cpu"] if s.get("cold_ratio_cpu") else "-"))
    t = targets.get("threads")
    if t:
        out.append("%s  2-thread batch >= 1.8x 1-thread: %.2fx (%.0f vs %.0f points/s), results identical: %s; "
                   "CPU time of all threads per point, 1 thread / 2 threads: %s (2 idle cores would give %s)"
                   % (pm(t["passed"]), t["ratio"], t["items_per_s_2"], t["items_per_s_1"], t["identical"],
                      "%.2f" % t["work_efficiency"] if t.get("work_efficiency") else "-",
                      "%.2fx" % (2 * t["work_efficiency"]) if t.get("work_efficiency") else "-"))
    a = targets["allocations"]
    out.append("%s  zero allocations per solve (operator new and malloc; warm, load change, cold, failure)"
               % pm(a["passed"]))
    g = targets.get("agreement")
    if g:
        out.append("%s  C++ vs SciPy to 1e-6 relative: %s" % (pm(g["passed"]), ", ".join("%s %.1e" % kv
                                                                                      for kv in g["worst"].items())))
    return out


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--build-dir", default=str(ROOT / "build" / "bench"), help="CMake build directory")
    ap.add_argument("--jobs", type=int, default=2, help="parallel build jobs")
    ap.add_argument("--repetitions", type=int, default=5, help="Google Benchmark repetitions")
    ap.add_argument("--min-time", type=float, default=0.1, help="--benchmark_min_time per repetition [s]")
    ap.add_argument("--filter", default=None, help="--benchmark_filter regex")
    ap.add_argument("--accuracy-rounds", type=int, default=31, help="timed rounds of the accuracy study")
    ap.add_argument("--scipy-repeats", type=int, default=3, help="repeats of the SciPy sweep (cold solve: +2)")
    ap.add_argument("--skip-scipy", action="store_true", help="do not run the SciPy baseline")
    ap.add_argument("--no-build", action="store_true", help="use the existing build")
    ap.add_argument("--profile", action="store_true", help="also profile with callgrind (a -g build, slower)")
    ap.add_argument("--out", default=str(BENCH / "results"), help="output directory")
    args = ap.parse_args()

    started = time.perf_counter()
    outdir = Path(args.out)
    outdir.mkdir(parents=True, exist_ok=True)
    data = {"date": datetime.datetime.now(datetime.timezone.utc).strftime("%Y-%m-%d %H:%M UTC"),
            "load_before": loadavg(),
            "settings": {"repetitions": args.repetitions, "min_time": args.min_time,
                         "accuracy_rounds": args.accuracy_rounds, "scipy_repeats": args.scipy_repeats,
                         "build_dir": rel(args.build_dir)}}
    bindir = Path(args.build_dir) / "bench" if args.no_build else build(args.build_dir, args.jobs)
    data["machine"] = machine_info(args.build_dir)
    t_built = time.perf_counter()

    stages = {}
    log("\n== allocations")
    data["allocations"] = alloc_check(bindir)
    log("\n== Google Benchmark (%d repetitions)" % args.repetitions)
    t0 = time.perf_counter()
    data["benchmarks"], data["benchmark_context"] = google_benchmarks(bindir, outdir, args.repetitions, args.min_time,
                                                                      args.filter)
    stages["google_benchmark"] = time.perf_counter() - t0
    log("(%.0f s)\n\n== accuracy vs cost" % stages["google_benchmark"])
    t0 = time.perf_counter()
    data["accuracy"], _ = accuracy_study(bindir, outdir, args.accuracy_rounds)
    stages["accuracy"] = time.perf_counter() - t0
    t0 = time.perf_counter()

    cxx_default = cxx_cases(bindir)
    cxx_ref = cxx_cases(bindir, nodes=128, tol=1e-14)
    data["cxx_cases"] = {"default": cxx_default, "reference": cxx_ref}
    agreement = None
    data["scipy"] = []
    if not args.skip_scipy:
        variants = [("as shipped (quad epsrel 1e-13, hybr xtol 1e-12)", None, None, args.scipy_repeats,
                     args.scipy_repeats + 2),
                    ("loosened (quad epsrel 1e-10, hybr xtol 1e-10)", 1e-10, 1e-10, max(1, args.scipy_repeats - 1), 0)]
        for label, epsrel, rtol, repeats, cold_repeats in variants:
            log("\n== SciPy baseline, %s: %d sweeps of %d points, %d cold solves"
                % (label, repeats, len(BASELINE_SLIPS), cold_repeats))
            v = scipy_runs(repeats, cold_repeats, epsrel, rtol)
            v["label"] = label
            v["accuracy_vs_reference"] = compare_rows(v["sweep"], cxx_ref["sweep"])
            log("warm solve %s median, cold solve %s; error vs the C++ reference: %s"
                % (fmt_time(v["warm_solve_s"]["median"]),
                   fmt_time(v["cold_solve_s"]["median"]) if v["cold_solve_s"] else "-",
                   ", ".join("%s %.1e" % kv for kv in v["accuracy_vs_reference"].items())))
            data["scipy"].append(v)
        tight = data["scipy"][0]
        agreement = compare_rows(tight["sweep"] + [tight["cold"]], cxx_default["sweep"] + cxx_default["cold"])
        data["agreement_cxx"] = agreement
        log("SciPy vs C++ (default settings): %s" % ", ".join("%s %.1e" % kv for kv in agreement.items()))
        log("\n== Python package")
        data["python_package"] = python_package(tight, data["benchmarks"], 7)
        pkg = data["python_package"]
        if pkg.get("available") and "agreement" in pkg:
            agreement = {k: max(v, pkg["agreement"][k]) for k, v in agreement.items()}
            log("imported; agreement with SciPy: %s" % ", ".join("%s %.1e" % kv for kv in pkg["agreement"].items()))
        else:
            log("skipped: %s" % pkg.get("reason", pkg.get("error")))
    else:
        data["python_package"] = {"available": False, "reason": "--skip-scipy"}

    stages["scipy_and_python"] = time.perf_counter() - t0
    data["targets"] = evaluate_targets(data["benchmarks"], data["accuracy"], data["scipy"], data["allocations"],
                                       agreement)
    data["load_after"] = loadavg()
    data["run_seconds"] = dict(stages, build=t_built - started, measure=time.perf_counter() - t_built)

    if args.profile:
        log("\n== callgrind profile")
        data["profile"] = profile(str(args.build_dir) + "-profile", args.jobs, outdir)

    (outdir / "results.json").write_text(json.dumps(dict(SPDX, **data), indent=1, default=str) + "\n")
    md = report(data)
    (outdir / "results.md").write_text(md)
    log("\n" + md)
    log("measured in %.0f s (build %.0f s); wrote %s and %s"
        % (data["run_seconds"]["measure"], data["run_seconds"]["build"], rel(outdir / "results.json"),
           rel(outdir / "results.md")))


if __name__ == "__main__":
    main()
