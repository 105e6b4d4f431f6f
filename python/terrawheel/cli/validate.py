# SPDX-License-Identifier: MIT
"""``terrawheel validate``: the comparison with the paper (docs/validation.md)."""

import sys

from .. import validation
from . import args as shared


def register(subparsers):
    parser = subparsers.add_parser(
        "validate", help="compare with the numbers the paper reports; write figures 10-17, tables and the ranking",
        description="Solve the paper's case, compare it with every number the paper reports, score and rank the "
                    "readings of its ambiguities, and write figures 10-17 and the tables (docs/validation.md).")
    parser.add_argument("--output", "-o", metavar="DIR", default="validation",
                        help="output directory (default: ./validation)")
    parser.add_argument("--speed", choices=("printed", "energy-consistent"), default="printed",
                        help="peripheral speed of the baseline: the printed 7.07 cm/s or the energy-consistent "
                             "27.02 cm/s (default: printed)")
    parser.add_argument("--no-readings", action="store_true", help="skip the one-at-a-time readings")
    parser.add_argument("--no-grid", action="store_true", help="skip the ranked grid of readings (minutes)")
    parser.add_argument("--no-figures", action="store_true", help="only the tables, not the figures")
    shared.add_threads(parser)


def run(args):
    try:
        with shared.progress_bar("reading") as progress:
            report = validation.run(args.output, peripheral_speed=args.speed, readings=not args.no_readings,
                                    grid=not args.no_grid, figures=False if args.no_figures else None,
                                    threads=args.threads, progress=progress)
    except OSError as error:
        raise shared.UsageError(f"cannot write {args.output}: {error.strerror}") from None
    print(report.table_markdown())
    if report.ranking is not None:
        print(f"ranked {len(report.ranking.entries)} readings in {report.ranking.seconds:.0f} s; best: "
              f"{report.ranking.entries[0].name}")
    if not report.figures and not args.no_figures:
        print("figures skipped: matplotlib is not installed (pip install terrawheel[plot])", file=sys.stderr)
    print(f"wrote {len(report.files)} files to {args.output}")
    return 0
