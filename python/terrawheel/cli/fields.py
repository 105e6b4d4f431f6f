# SPDX-License-Identifier: MIT
"""``terrawheel fields``: what every output means (docs/glossary.md is its Markdown)."""

import sys

from .._core import diagnostic_fields, result_fields
from ..units import paper_display
from .output import units


def register(subparsers):
    parser = subparsers.add_parser("fields", help="what every output means: symbol, unit, description",
                                   description="The glossary of the outputs and the diagnostics (the columns of "
                                               "CSV and JSON).")
    parser.add_argument("--paper-units", action="store_true", help="the units of --paper-units output")
    parser.add_argument("--markdown", action="store_true", help="as a Markdown page (docs/glossary.md)")


def glossary_markdown():
    """The glossary of the outputs as a Markdown page (docs/glossary.md is this text).

    Returns
    -------
    str
    """
    lines = [
        "# Glossary of the outputs",
        "",
        "Every output of a solve (`Result`, the columns of `SweepResult`, CSV and JSON) with the paper's symbol, the",
        "SI unit, the unit of `--paper-units` output and what it means. Generated from `result_fields`",
        "(`cpp/include/terrawheel/results.hpp`) by `terrawheel fields --markdown`; a test keeps this page equal to it.",
        "",
        "Beware: `ed` is the **eccentricity** (a length, eq. 33), while the paper's **Ed** (eq. 43) is the tractive",
        "power efficiency, `efficiency` here.",
        "",
        "| name | symbol | SI unit | paper unit | meaning |",
        "|---|---|---|---|---|",
    ]
    for field in result_fields:
        lines.append(f"| `{field.name}` | {field.symbol} | {field.unit} | {paper_display(field.unit)[0]} | "
                     f"{field.description} |")
    lines += ["", "## Diagnostics", "",
              "How each solve went, beside its outputs (`Result`, and the columns of `SweepResult.to_dataframe()`; CSV",
              "and JSON carry `status` and `warnings`). Generated from `diagnostic_fields` (the same header).", "",
              "| name | meaning |", "|---|---|"]
    lines += [f"| `{field.name}` | {field.description} |" for field in diagnostic_fields]
    return "\n".join(lines) + "\n"


def run(args):
    if args.markdown:
        sys.stdout.write(glossary_markdown())
        return 0
    unit = units(args.paper_units)
    rows = [(f.name, f.symbol, f"[{unit[f.name][0]}]", f.description) for f in result_fields]
    widths = [max(len(row[j]) for row in rows) for j in range(3)]
    for row in rows:
        print("  ".join(cell.ljust(w) for cell, w in zip(row, widths)) + "  " + row[3])
    print("\ndiagnostics:")
    width = max(len(f.name) for f in diagnostic_fields)
    for f in diagnostic_fields:
        print(f"{f.name.ljust(width)}  {f.description}")
    return 0
