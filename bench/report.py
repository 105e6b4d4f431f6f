# SPDX-License-Identifier: MIT
"""Verdicts and reports of a benchmark run: the targets of bench/targets.toml judged on the measurements of
bench/run.py, as a terminal table, bench/results/results.md and the table of bench/RESULTS.md."""

import math
from pathlib import Path

try:
    import tomllib
except ImportError:  # Python < 3.11
    import tomli as tomllib

BENCH = Path(__file__).resolve().parent
PASS, MISS, NOT_MEASURED = "PASS", "MISS", "not measured"


def load_targets(path=BENCH / "targets.toml"):
    with open(path, "rb") as f:
        targets = tomllib.load(f)["target"]
    for t in targets:
        missing = {"id", "description", "limit", "unit", "comparison", "measurement"} - t.keys()
        if missing or t["comparison"] not in ("<=", ">=", "=="):
            raise ValueError("target %s: missing %s or bad comparison" % (t.get("id"), sorted(missing)))
    return targets


def median(m):
    """The judged value of a measurement: the median of a summary, or the number itself."""
    return m["median"] if isinstance(m, dict) else m


def verdict(target, measurements):
    """(verdict, value): PASS or MISS on the median, NOT_MEASURED when the measurement is absent."""
    m = measurements.get(target["measurement"])
    value = None if m is None else median(m)
    if value is None or (isinstance(value, float) and math.isnan(value)):
        return NOT_MEASURED, None
    limit = target["limit"]
    ok = {"<=": value <= limit, ">=": value >= limit, "==": value == limit}[target["comparison"]]
    return (PASS if ok else MISS), value


def fmt(value, unit):
    if value is None:
        return "-"
    if unit == "s":
        for name, scale in (("s", 1.0), ("ms", 1e-3), ("us", 1e-6), ("ns", 1e-9)):
            if abs(value) >= scale or name == "ns":
                return "%.3g %s" % (value / scale, name)
    if unit == "x":
        return "%.2fx" % value
    if isinstance(value, int) or float(value).is_integer():
        return "%d" % value
    return "%.2g" % value


def spread(m, unit):
    """'min .. max (n)' of a summary, '' for a single number."""
    if not isinstance(m, dict) or m.get("n", 1) < 2:
        return ""
    return "%s .. %s (%d)" % (fmt(m["min"], unit), fmt(m["max"], unit), m["n"])


def judged(targets, measurements):
    rows = []
    for t in targets:
        v, value = verdict(t, measurements)
        rows.append(dict(t, verdict=v, value=value, spread=spread(measurements.get(t["measurement"]), t["unit"])))
    return rows


def terminal_table(rows):
    w = max(len(r["id"]) for r in rows)
    out = ["%-*s  %-12s  %-10s  %-24s  %s" % (w, "target", "verdict", "limit", "measured (min .. max, n)", "")]
    for r in rows:
        out.append("%-*s  %-12s  %-10s  %-24s  %s" % (w, r["id"], r["verdict"], r["comparison"] + " "
                                                      + fmt(r["limit"], r["unit"]), fmt(r["value"], r["unit"])
                                                      + (" (%s)" % r["spread"] if r["spread"] else ""),
                                                      r["description"]))
    return "\n".join(out)


def target_table_md(rows):
    out = ["| target | what | measured (median) | min .. max (n) | limit | verdict |", "|---|---|---|---|---|---|"]
    for r in rows:
        out.append("| `%s` | %s | %s | %s | %s %s | **%s** |" % (
            r["id"], r["description"].replace("|", "\\|"), fmt(r["value"], r["unit"]), r["spread"], r["comparison"],
            fmt(r["limit"], r["unit"]), r["verdict"]))
    return out


def machine_md(data):
    m = data["machine"]
    return [
        "- CPU: %s, %s logical CPUs (%s usable); load average (1 min) before / after the run: %s / %s"
        % (m.get("cpu_model"), m.get("logical_cpus"), m.get("usable_cpus"), data.get("load_before"),
           data.get("load_after")),
        "- %s; %s; build type %s, flags `%s`" % (m.get("os"), m.get("compiler"), m.get("build_type"),
                                                  m.get("cxx_flags")),
        "- Python %s, NumPy %s, SciPy %s; commit %s, engine headers (cpp/include) of %s%s" % (
            m.get("python"), m.get("numpy"), m.get("scipy"), m.get("git_commit"), m.get("engine_commit"),
            " with uncommitted changes" if m.get("dirty") else ""),
        "- options in force, the defaults: `%s`, `%s`" % (data["defaults"]["model"], data["defaults"]["numerics"]),
    ]


def accuracy_md(acc):
    out = ["| nodes | tol | max abs(dTd)/W | theta_f rel. err | evals / solve | warm solve median | q1 .. q3 "
           "| CPU median |",
           "|---|---|---|---|---|---|---|---|"]
    d = acc["defaults"]
    for s in acc["settings"]:
        default = s["quadrature_nodes"] == d["quadrature_nodes"] and s["tolerance"] == d["tolerance"]
        out.append("| %d | %.0e | %.1e | %.1e | %.2f | %s%s | %s .. %s | %s |" % (
            s["quadrature_nodes"], s["tolerance"], s["td_err_over_load"], s["theta_f_rel_err"],
            s["evals_per_warm_solve"], fmt(s["warm_solve_s_median"], "s"), " (default)" if default else "",
            fmt(s["warm_solve_s_q1"], "s"), fmt(s["warm_solve_s_q3"], "s"), fmt(s["warm_solve_cpu_s_median"], "s")))
    return out


def details_md(data):
    out = []
    acc = data.get("accuracy")
    if acc:
        out += ["## Accuracy vs cost", "",
                "Warm sweep 0, 0.01, ... %.2f (the branch ends at %.4f, %s), one Solver; errors against %d nodes at "
                "tol %.0e; %d interleaved rounds." % (acc["slips"][-1], acc["branch_end"]["slip"],
                                                      acc["branch_end"]["status"],
                                                      acc["reference"]["quadrature_nodes"],
                                                      acc["reference"]["tolerance"], acc["rounds"]), ""]
        out += accuracy_md(acc) + [""]
    sp = data.get("scipy")
    if sp:
        out += ["## SciPy baseline (bench/scipy_baseline.py)", "",
                "Fixed Gauss-Legendre, %d nodes per piece with the end-point map, vectorised; brentq for the rest "
                "state, MINPACK hybr from a secant predictor; the same warm sweep as above, %d repeats. Its error "
                "against the reference: max abs(dTd)/W %.1e, theta_f %.1e; agreement with the engine at the same "
                "nodes %.1e; %.1f evaluations per warm solve. Equal accuracy: the fastest setting of the table above "
                "whose errors are at most twice SciPy's." % (
                    sp["nodes"], data["settings"]["scipy"], sp["error"]["td_over_load"], sp["error"]["theta_f"],
                    sp["agreement"], sp["nfev_per_warm"]), ""]
    py = data.get("python")
    if py:
        out += ["## Python package", ""] + ["- " + line for line in py["lines"]] + [""]
    thr = data.get("threads")
    if thr:
        out += ["## Threads", "", "- " + thr["line"], ""]
    gb = data.get("gbench_rows")
    if gb:
        out += ["## Google Benchmark", "", "| benchmark | wall median | min .. max | CPU median | evals / solve |",
                "|---|---|---|---|---|"]
        out += gb + [""]
    prof = data.get("profile")
    if prof:
        out += ["## Profile (callgrind, Ir)", ""]
        for case, p in prof["cases"].items():
            top = ", ".join("%s %.0f%%" % (r["function"], r["percent"]) for r in p["exclusive"][:8])
            out.append("- %s: %.3g instructions per call; exclusive: %s" % (case, p["ir_per_call"] or 0, top))
        out.append("")
    return out


CPU_TIMES = (("warm sweep per point", "warm_sweep.cpu_per_point_s"),
             ("cold paper case", "gbench.bench_solver.BM_ColdSolve_Construct.cpu_time"),
             ("past the branch end", "gbench.bench_solver.BM_PastBranchEnd.cpu_time"))


def notes_md(data):
    """The figures the targets do not show: threads (CPU-time ratio, load), the SciPy and the Wong-Reece ratios."""
    meas = data["measurements"]
    cpu = [(label, meas.get(key)) for label, key in CPU_TIMES]
    out = ["- CPU-time medians, which other tenants disturb least: " + ", ".join(
        "%s %s" % (label, fmt(median(m), "s")) for label, m in cpu if m is not None)]
    if data.get("threads"):
        out.append("- threads: " + data["threads"]["line"])
    sp = data.get("scipy")
    if sp:
        out.append("- SciPy baseline (bench/scipy_baseline.py, vectorised fixed Gauss-Legendre, %d nodes): "
                   % sp["nodes"] + "; ".join("%s %s vs C++ %s (%s): %s" % (
                       label, fmt(median(meas.get(key)), "s"), fmt(median(meas.get(cxx)), "s"), cxx_label,
                       fmt(sp["ratios"].get(key), "x")) for label, key, cxx, cxx_label in sp["rows"]))
    if "python.muro_over_wong_reece" in meas:
        s = {k: fmt(median(meas["python.%s" % k]), "s")
             for k in ("wong_reece_walk_51_s", "muro_walk_51_s", "wong_reece_cold_s", "muro_cold_s")}
        out.append("- Wong-Reece (the paper's sand in Bekker's form, the same wheel, from Python): warm per point %s "
                   "against Muro's %s (Muro / Wong-Reece %.2f), cold %s against %s (%.2f); max |dTd|/W %.1e and "
                   "Muro's %.1e against their own references" % (
                       s["wong_reece_walk_51_s"], s["muro_walk_51_s"], meas["python.muro_over_wong_reece"],
                       s["wong_reece_cold_s"], s["muro_cold_s"], meas["python.muro_over_wong_reece_cold"],
                       meas["python.wong_reece_error_over_load"], meas["python.muro_error_over_load"]))
    return out


def results_md(data, rows):
    """bench/results/results.md: everything of one run."""
    out = ["<!-- SPDX-License-Identifier: MIT -->", "# Benchmark results", "",
           "`%s`, %s, %.0f s." % (data["command"], data["date"], data["run_seconds"]), ""]
    out += machine_md(data) + ["", "## Targets", ""] + target_table_md(rows) + [""] + notes_md(data) + [""]
    out += details_md(data)
    return "\n".join(out) + "\n"


HISTORY = "## History"


def results_summary_md(data, rows, previous):
    """bench/RESULTS.md: the machine, the command and one table of the targets; the history section of the
    previous file is kept as it is."""
    history = previous[previous.index(HISTORY):] if HISTORY in previous else HISTORY + "\n"
    out = ["<!-- SPDX-License-Identifier: MIT -->", "# Benchmark results", "",
           "Generated by `%s` (%s, %.0f s); the run's details, the accuracy-vs-cost table, the SciPy comparison and "
           "the profiles are in [results/results.md](results/results.md). The targets and their limits are in "
           "[targets.toml](targets.toml). The machine is shared: the load average says how busy it was." % (
               data["command"], data["date"], data["run_seconds"]), ""]
    out += machine_md(data) + [""] + target_table_md(rows) + [""] + notes_md(data) + [""]
    return "\n".join(out) + "\n" + history
