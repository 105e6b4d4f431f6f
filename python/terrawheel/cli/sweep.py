# SPDX-License-Identifier: MIT
"""``terrawheel sweep``: the wheel over a range of slip, as a table, CSV, JSON and a figure."""

import argparse
import sys

import numpy as np

from .._core import Status, Warning, status_text
from ..solver import Solver
from . import args as shared
from .output import FIELDS, format_number, records, units, warning_name, write_outputs

#: Columns of the printed sweep table (CSV and JSON carry every field of `result_fields`).
TABLE_COLUMNS = ("slip", "theta_f", "theta_r", "td", "driving_force", "lcd", "qd", "s", "ss", "ed", "e4",
                 "efficiency")


def _epilog():
    """The meaning of each column of the printed table, from `result_fields`."""
    rows = [(name, FIELDS[name].symbol, f"[{FIELDS[name].unit}]") for name in TABLE_COLUMNS]
    widths = [max(len(row[j]) for row in rows) for j in range(3)]
    lines = ["columns of the table (terrawheel fields lists every output; CSV and JSON carry them all):"]
    lines += ["  " + "  ".join(cell.ljust(w) for cell, w in zip(row, widths)) + "  " + FIELDS[row[0]].description
              for row in rows]
    return shared.escape("\n".join(lines))


def register(subparsers):
    parser = subparsers.add_parser("sweep", parents=[shared.output_parser(shared.problem_parser())],
                                   help="sweep over slip (default 0 to 60 %% in 1 %% steps)",
                                   description="Solve the wheel at every slip of a range and print a table.",
                                   epilog=_epilog(), formatter_class=argparse.RawDescriptionHelpFormatter)
    shared.add_slip_range(parser, 0.6, 0.01)
    shared.add_threads(parser)
    parser.add_argument("--plot", metavar="FILE",
                        help="also draw Td, Qd/R, s and the efficiency against the slip into FILE (.png, .pdf, "
                             ".svg; needs matplotlib)")


def _points(sweep):
    """The points of a SweepResult as dicts of SI values."""
    arrays = sweep.to_dict()
    names = (*FIELDS, "status", "warnings")
    return [{name: arrays[name][k] for name in names} for k in range(len(sweep))]


def _print_table(rows, paper):
    """The points as an aligned table; a failed point shows its status instead of numbers."""
    unit = units(paper)
    cells = [[format_number(row[name]) for name in TABLE_COLUMNS] for row in rows]
    widths = [max(len(name), len(unit[name][0]) + 2, *(len(row[j]) for row in cells))
              for j, name in enumerate(TABLE_COLUMNS)]
    print("  ".join(name.rjust(w) for name, w in zip(TABLE_COLUMNS, widths)))
    print("  ".join(f"[{unit[name][0]}]".rjust(w) for name, w in zip(TABLE_COLUMNS, widths)))
    for row, line in zip(rows, cells):
        if row["status"] == status_text(Status.CONVERGED):
            print("  ".join(cell.rjust(w) for cell, w in zip(line, widths)))
        else:
            print(f"{line[0].rjust(widths[0])}  {row['status']}")


def _print_summary(sweep, paper):
    """The optimum slip, Td_max and the count of converged and failed points."""
    unit = units(paper)

    def show(name, value):
        return format_number(value * unit[name][1]) + ("" if unit[name][0] == "-" else f" {unit[name][0]}")

    print()
    if sweep.optimum is not None:
        o = sweep.optimum
        print(f"optimum slip (max E4): {show('slip', o.slip)}   Td_opt = {show('td', o.td)}   "
              f"E4max = {show('e4', o.e4)}")
    if sweep.td_max is not None:
        print(f"Td_max = {show('td', sweep.td_max.td)} at slip {show('slip', sweep.td_max.slip)}")
    failed = {}
    for text, ok in zip(sweep.status_text, sweep.converged):
        if not ok:
            failed[text] = failed.get(text, 0) + 1
    line = f"{int(np.count_nonzero(sweep.converged))} of {len(sweep)} points converged"
    print(line + "".join(f"; {count} {text}" for text, count in failed.items()))
    warned = {warning_name(member): int(np.count_nonzero(sweep.warnings & member)) for member in Warning}
    if any(warned.values()):
        print("warnings: " + "; ".join(f"{count} {name}" for name, count in warned.items() if count))
    ends = np.unique(sweep.last_solved_slip[~np.isnan(sweep.last_solved_slip)])
    if ends.size:
        print("the equilibrium branch ends at slip " + ", ".join(show("slip", end) for end in ends))


def _plot(path, sweep, paper):
    """--plot FILE: the sweep figure of `terrawheel.plot`."""
    from .. import plot

    try:
        plot.save(plot.sweep(sweep, paper_units=paper), path)
    except ImportError as error:
        raise shared.UsageError(f"--plot needs matplotlib: pip install terrawheel[plot] ({error})") from None
    except (OSError, ValueError) as error:
        raise shared.UsageError(f"cannot write {path}: {error}") from None


def run(args):
    shared.check_outputs(args)
    problem = shared.problem(args)
    slips = shared.slips(args)
    with shared.progress_bar() as progress:
        sweep = Solver(*problem).sweep(slips, threads=args.threads, progress=progress)
    rows = records(_points(sweep), args.paper_units)
    if args.plot:
        _plot(args.plot, sweep, args.paper_units)
    if write_outputs(args, problem, rows, sweep.optimum, sweep.td_max):
        _print_table(rows, args.paper_units)
        _print_summary(sweep, args.paper_units)
    if not sweep.converged.any():
        print(f"terrawheel sweep: no point of the {len(sweep)} converged", file=sys.stderr)
        return 1
    return 0
