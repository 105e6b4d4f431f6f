# SPDX-License-Identifier: MIT
"""Census of random cases: which share solves, why the others do not, and how accurate the converged ones are.

Not a test: run it by hand (``python tests/robustness_census.py [--cases N] [--seed S]``); its numbers are quoted in
docs/robustness.md. The cases are those of the property tests (`test_properties.make_case`), drawn with a seeded
numpy generator.

For every case it reports the outcome of ``Solver.solve`` (converged; NoEquilibriumError 'fold' or
'sinks_past_radius'; SolverError, split into the failures where no rest state exists, i.e. KINSOL never ran,
and KINSOL's own flags), whether each converged result passes the independent checks of
`test_properties.check_result`, the engine's discretisation error (residuals at 256 Gauss-Legendre nodes of
the 24-node solution), and, for every tenth case, whether a sweep over slip agrees with cold solves.
"""

import argparse
import collections
import math
import os
import sys
import time

import numpy as np

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))

import terrawheel as tw  # noqa: E402
from test_properties import SAME_BRANCH, SPACE, check_result, make_case  # noqa: E402


def outcome(solver, slip):
    """(label, result or None) of one solve."""
    try:
        return "converged", solver.solve(slip)
    except tw.NoEquilibriumError as error:
        return f"no equilibrium: {error.reason}", None
    except tw.SolverError as error:
        r = solver.try_solve(slip)
        if error.flag == 0 and r.iterations == 0:
            return "solver error: no rest state (KINSOL not run)", None
        return f"solver error: KINSOL flag {error.flag}", None


def no_exit_at_rest(solver):
    """True if no entry angle has an exit angle below pi/2 at rest (slip 0, alpha 0): the unloading curve never
    brings the stress back to 0 behind the axle."""
    for theta_f in np.linspace(1e-3, math.pi / 2 - 1e-3, 60):
        f = solver.evaluate(0.0, theta_f, math.pi / 2 - 1e-9, 0.0)
        if f["domain"] == tw.Domain.INSIDE and f["residual"][1] < 0.0:
            return False
    return True


def branch_check(wheel, terrain):
    """Compares a sweep from 0 to 0.95 with cold solves at its 20 slips: counts of (points where both converged,
    points where their Td differ by more than SAME_BRANCH W, points where they differ by more than 1e-7 W but less,
    points where their statuses differ)."""
    slips = np.linspace(0.0, 0.95, 20)
    sweep = tw.Solver(wheel, terrain).sweep(slips, threads=1)
    counts = np.zeros(4, dtype=int)
    for k, slip in enumerate(slips):
        cold = tw.Solver(wheel, terrain).try_solve(slip)
        if int(sweep.status[k]) != int(cold.status):
            counts[3] += 1
        elif cold.converged:
            counts[0] += 1
            difference = abs(sweep.td[k] - cold.td) / wheel.load
            counts[1] += difference > SAME_BRANCH
            counts[2] += 1e-7 < difference <= SAME_BRANCH
    return counts


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--cases", type=int, default=1000)
    parser.add_argument("--seed", type=int, default=1993)
    args = parser.parse_args(argv)
    rng = np.random.default_rng(args.seed)
    outcomes = collections.Counter()
    failed_checks = collections.Counter()
    rest_reason = collections.Counter()
    adhesion = collections.Counter()
    engine = collections.defaultdict(list)
    branch = np.zeros(4, dtype=int)
    branch_cases = np.zeros(2, dtype=int)  # cases compared, cases with a jump or a status difference
    fine = tw.NumericalOptions(quadrature_nodes=256)
    start = time.perf_counter()
    for case in range(args.cases):
        wheel, terrain, slip = make_case(rng.random(len(SPACE)))
        solver = tw.Solver(wheel, terrain)
        label, result = outcome(solver, slip)
        outcomes[label] += 1
        if label.startswith("solver error: no rest"):
            rest_reason["no exit angle below pi/2 at rest" if no_exit_at_rest(solver) else "other"] += 1
        if result is not None:
            adhesion[terrain.ca > 0] += 1
            try:
                check_result(solver, result)
            except AssertionError as error:
                failed_checks[(str(error).split(":")[0] or "assertion", terrain.ca > 0)] += 1
            f = tw.Solver(wheel, terrain, numerics=fine).evaluate(slip, result.theta_f, result.theta_r, result.td)
            for name, value in zip(("vertical", "exit", "td"), f["residual"]):
                engine[(name, terrain.ca > 0)].append(abs(value))
        if case % 10 == 0:
            counts = branch_check(wheel, terrain)
            branch += counts
            branch_cases += (1, counts[1] + counts[3] > 0)
    elapsed = time.perf_counter() - start

    n = args.cases
    print(f"{n} random cases (seed {args.seed}), {elapsed:.1f} s\n")
    print("| outcome of Solver.solve | cases | share |\n|---|---:|---:|")
    for label, count in sorted(outcomes.items(), key=lambda item: -item[1]):
        print(f"| {label} | {count} | {100.0 * count / n:.1f} % |")
    print(f"\nno rest state: {dict(rest_reason)}")
    converged = outcomes["converged"]
    print(f"\nconverged: {converged} ({adhesion[False]} with ca = 0, {adhesion[True]} with ca > 0)")
    print(f"independent checks failed (check, ca > 0): {dict(failed_checks) or 'none'}")
    print("\nengine discretisation error at the solution (24 nodes against 256), max / 99th percentile:")
    for (name, with_ca), values in sorted(engine.items()):
        v = np.sort(values)
        print(f"  {name:8s} ca {'> 0' if with_ca else '= 0'}: {v[-1]:.1e} / {v[int(0.99 * (len(v) - 1))]:.1e}")
    print(f"\nsweep against cold solves ({branch_cases[0]} cases x 20 slips): {branch[0]} points converged in both, "
          f"{branch[1]} differ in Td by more than {SAME_BRANCH:g} W (another root), {branch[2]} by 1e-7 to "
          f"{SAME_BRANCH:g} W (a nearby root), {branch[3]} differ in status; {branch_cases[1]} cases affected")


if __name__ == "__main__":
    main()
