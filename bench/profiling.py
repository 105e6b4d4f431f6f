# SPDX-License-Identifier: MIT
"""The callgrind profile of the engine (``python bench/run.py --profile``): fixed work of bench/cpp/profile_driver.cpp
(warm solves, cold solves, a sweep, constructions) with instrumentation on the timed part only, summarised per
function. Instruction counts are exact, so the profile is the part of a run that another tenant's load does not
disturb."""

import re
import shutil
import subprocess
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
CASES = (("warm", 100), ("cold", 50), ("sweep", 4), ("construct", 10))


def run(cmd, **kw):
    return subprocess.run([str(c) for c in cmd], check=True, text=True, **kw)


def profile(bindir, outdir, cases=CASES):
    """Runs profile_driver under callgrind for each case; writes bench/results/profile_<case>.txt (exclusive,
    then inclusive costs) and returns the per-function costs. None if valgrind is not installed."""
    if not shutil.which("valgrind") or not shutil.which("callgrind_annotate"):
        return None
    result = {"flags": "-O3 -DNDEBUG -g", "cases": {}}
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
            "# SPDX-License-Identifier: MIT\n# callgrind, %s x %d (profile_driver), exclusive then inclusive\n\n%s\n\n"
            "%s"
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
