# SPDX-License-Identifier: MIT
"""``terrawheel solve``: the wheel at one slip."""

import sys

from .._core import NoEquilibriumError, SolverError
from ..solver import Solver
from . import args as shared
from .output import UNITS, format_number, records, units, write_outputs


def register(subparsers):
    parser = subparsers.add_parser("solve", parents=[shared.output_parser(shared.problem_parser())],
                                   help="solve one slip",
                                   description="Solve the wheel at one slip and print its state.")
    parser.add_argument("--slip", type=float, required=True, metavar="I",
                        help="signed slip in [-1, 1): driving >= 0, braking < 0 (-1 the locked wheel)")


def run(args):
    shared.check_outputs(args)
    problem = shared.problem(args)
    try:
        result = Solver(*problem).solve(args.slip)
    except ValueError as error:
        raise shared.UsageError(str(error)) from None
    except (NoEquilibriumError, SolverError) as error:
        print(f"terrawheel solve: {error}", file=sys.stderr)
        return 1
    row = records([result.to_dict()], args.paper_units)
    if write_outputs(args, problem, row):
        unit = units(args.paper_units)
        width = max(len(name) for name in UNITS)
        print(f"{'status'.ljust(width)}  {row[0]['status']}")
        if row[0]["warnings"]:
            print(f"{'warnings'.ljust(width)}  {'; '.join(row[0]['warnings'])}")
        for name in UNITS:
            print(f"{name.ljust(width)}  {format_number(row[0][name]):>12}  {unit[name][0]}")
    return 0
