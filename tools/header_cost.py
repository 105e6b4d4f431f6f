# SPDX-License-Identifier: MIT
"""What including <terrawheel/terrawheel.hpp> costs an embedder: compile time and macros.

Compiles three one-line translation units with -std=c++17 -O2 -c (the CPU time of the compiler, user + system,
the least of --repeat runs, so a loaded machine changes it little):

    terrawheel   #include <terrawheel/terrawheel.hpp>
    eigen        #include <Eigen/Dense>
    baseline     #include <Eigen/Dense> and #include <bits/stdc++.h> (every standard header)

and counts the macros the first defines beyond those of the baseline and beyond TERRAWHEEL_* (g++ -dM -E). A
standard header included alone may leave a macro that the whole set does not (clang 14 with glibc: <string> leaves
__need___va_list): the macros of each standard header the public headers include, alone, count as the standard
library's.
Prints a table; with --max-ratio R and --max-macros N it fails (exit 1) when terrawheel / baseline exceeds R or
the extra macros exceed N.

    python tools/header_cost.py [--cxx g++] [--repeat 1] [--max-ratio 3] [--max-macros 0] [--json out.json]
"""

import argparse
import json
import os
import resource
import subprocess
import sys
import tempfile

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
UNITS = {
    "terrawheel": "#include <terrawheel/terrawheel.hpp>\n",
    "eigen": "#include <Eigen/Dense>\n",
    "baseline": "#include <Eigen/Dense>\n#include <bits/stdc++.h>\n",
}
OWN_PREFIXES = ("TERRAWHEEL_",)


def flags(work):
    return ["-std=c++17", f"-I{os.path.join(ROOT, 'cpp', 'include')}", f"-I{work}", "-isystem",
            "/usr/include/eigen3"]


def version_header(work):
    """terrawheel/version.hpp as CMake would generate it (the version does not matter here)."""
    os.makedirs(os.path.join(work, "terrawheel"), exist_ok=True)
    with open(os.path.join(ROOT, "cmake", "version.hpp.in")) as f:
        text = f.read()
    for key, value in (("@PROJECT_VERSION_MAJOR@", "0"), ("@PROJECT_VERSION_MINOR@", "0"),
                       ("@PROJECT_VERSION_PATCH@", "0"), ("@PROJECT_VERSION@", "0.0.0")):
        text = text.replace(key, value)
    with open(os.path.join(work, "terrawheel", "version.hpp"), "w") as f:
        f.write(text)


def cpu_seconds(command):
    """User + system CPU time of the command and its children [s]."""
    before = resource.getrusage(resource.RUSAGE_CHILDREN)
    subprocess.run(command, check=True)
    after = resource.getrusage(resource.RUSAGE_CHILDREN)
    return (after.ru_utime - before.ru_utime) + (after.ru_stime - before.ru_stime)


def macros(cxx, work, source):
    out = subprocess.run([cxx, *flags(work), "-dM", "-E", source], check=True, capture_output=True, text=True)
    return {line.split()[1].split("(")[0] for line in out.stdout.splitlines() if line.startswith("#define ")}


def standard_headers():
    """The standard headers the public headers include (#include <name> without a directory)."""
    names = set()
    for folder, _, files in os.walk(os.path.join(ROOT, "cpp", "include", "terrawheel")):
        for name in files:
            with open(os.path.join(folder, name)) as f:
                for line in f:
                    line = line.strip()
                    if line.startswith("#include <") and "/" not in line:
                        names.add(line[len("#include <"):line.index(">")])
    return sorted(names)


def standard_macros(cxx, work):
    """The macros of each standard header of standard_headers(), included alone."""
    out = set()
    for header in standard_headers():
        source = os.path.join(work, "standard.cpp")
        with open(source, "w") as f:
            f.write(f"#include <{header}>\n")
        out |= macros(cxx, work, source)
    return out


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--cxx", default="g++")
    parser.add_argument("--repeat", type=int, default=1, help="compilations per unit, the least time kept")
    parser.add_argument("--max-ratio", type=float, help="fail when terrawheel / baseline compile time exceeds it")
    parser.add_argument("--max-macros", type=int, help="fail when the extra macros exceed it")
    parser.add_argument("--json", metavar="FILE", help="write the numbers")
    args = parser.parse_args(argv)
    with tempfile.TemporaryDirectory() as work:
        version_header(work)
        times, defined = {}, {}
        for name, text in UNITS.items():
            source = os.path.join(work, f"{name}.cpp")
            with open(source, "w") as f:
                f.write(text)
            command = [args.cxx, *flags(work), "-O2", "-c", source, "-o", os.path.join(work, f"{name}.o")]
            times[name] = min(cpu_seconds(command) for _ in range(max(args.repeat, 1)))
            defined[name] = macros(args.cxx, work, source)
        standard = standard_macros(args.cxx, work)
    extra = sorted(m for m in defined["terrawheel"] - defined["baseline"] - standard
                   if not m.startswith(OWN_PREFIXES))
    ratio = times["terrawheel"] / times["baseline"]
    version = subprocess.run([args.cxx, "--version"], capture_output=True, text=True).stdout.splitlines()[0]
    print(f"compiler: {version}")
    for name in UNITS:
        print(f"  {name:10s} {times[name]:7.2f} s CPU   {UNITS[name].strip()!r}")
    print(f"  terrawheel / baseline: {ratio:.2f}")
    print(f"  macros beyond TERRAWHEEL_* and the baseline's: {len(extra)}"
          + (f" (e.g. {', '.join(extra[:12])})" if extra else ""))
    if args.json:
        with open(args.json, "w") as f:
            json.dump({"compiler": version, "cpu_seconds": times, "ratio": ratio, "extra_macros": extra}, f,
                      indent=2)
    failed = (args.max_ratio is not None and ratio > args.max_ratio) or (
        args.max_macros is not None and len(extra) > args.max_macros)
    return 1 if failed else 0


if __name__ == "__main__":
    sys.exit(main())
