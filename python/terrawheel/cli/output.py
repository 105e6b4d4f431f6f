# SPDX-License-Identifier: MIT
"""The outputs of ``terrawheel sweep`` and ``terrawheel solve``: the points as records in SI or paper units, and
their CSV and JSON files. Both name each column as `result_fields` and `SweepResult.to_dataframe` do ('td', not
'td [N]') and carry the units in their metadata: CSV in its '# ' header lines, JSON in its Table Schema."""

import csv
import json
import math

from .._core import Status, Warning, result_fields, status_text
from ..sweep import describe_inputs
from ..units import paper_display
from .args import open_output

FIELDS = {field.name: field for field in result_fields}
UNITS = {field.name: field.unit for field in result_fields}


def units(paper):
    """name -> (unit, factor from SI) for every result field."""
    return {name: paper_display(unit) if paper else (unit, 1.0) for name, unit in UNITS.items()}


def warning_name(member):
    """A Warning as text, e.g. 'no input power'."""
    return member.name.lower().replace("_", " ")


def records(points, paper):
    """One dict per point of a list of `Result.to_dict()`-like dicts: 'status' as text, 'warnings' as a list of
    names and every result field, in the chosen units (NaN where the point failed)."""
    unit = units(paper)
    return [
        {
            "status": status_text(Status(int(point["status"]))),
            "warnings": [warning_name(member) for member in Warning if int(point["warnings"]) & member],
            **{name: float(point[name]) * unit[name][1] for name in UNITS},
        }
        for point in points
    ]


def format_number(x):
    return f"{x:.5g}"


def write_csv(target, rows, paper, problem):
    """CSV: '# ' lines with the version, inputs, options and each column's unit and meaning, then a header of the
    field names, 'status' and 'warnings', then one row per point (empty where it failed; the warnings joined by
    '; '). pandas reads it with ``read_csv(path, comment="#")``, with the column names of `to_dataframe`."""
    unit = units(paper)
    inputs = describe_inputs(*problem)
    stream, close = open_output(target)
    try:
        stream.write(f"# terrawheel {inputs['terrawheel']}, {'paper' if paper else 'SI'} units\n")
        for table in ("wheel", "terrain"):
            unit_of = inputs["input_units"][table]
            stream.write(f"# {table} (SI): " + ", ".join(f"{key} = {value!r} {unit_of[key]}"
                                                         for key, value in inputs[table].items()) + "\n")
        stream.write("# options: " + ", ".join(f"{k} = {v}" for k, v in inputs["options"].items()) + "\n")
        for name in UNITS:
            stream.write(f"# {name} [{unit[name][0]}]: {FIELDS[name].symbol}, {FIELDS[name].description}\n")
        writer = csv.writer(stream)
        writer.writerow([*UNITS, "status", "warnings"])
        for row in rows:
            writer.writerow(["" if math.isnan(row[name]) else repr(row[name]) for name in UNITS]
                            + [row["status"], "; ".join(row["warnings"])])
    finally:
        if close:
            stream.close()


def write_json(target, rows, paper, problem, optimum=None, td_max=None):
    """JSON: the version, inputs and options, the unit system, the optimum and Td_max, and the points as a Table
    Schema document ('schema': each field's name, type, unit, symbol and description; 'data': the points, null
    where failed, with their status and warnings), so that ``pandas.read_json(path, orient="table")`` reads the
    points with the column names of `to_dataframe`."""
    unit = units(paper)

    def number(x):
        return None if math.isnan(x) else x

    def maximum(opt):
        if opt is None:
            return None
        return {"slip": opt.slip * unit["slip"][1], "td": opt.td * unit["td"][1], "e4": opt.e4 * unit["e4"][1]}

    fields = [{"name": name, "type": "number", "unit": unit[name][0], "symbol": FIELDS[name].symbol,
               "description": FIELDS[name].description} for name in UNITS]
    fields += [{"name": "status", "type": "string", "description": "how the solve ended"},
               {"name": "warnings", "type": "any", "description": "the warnings of the point, as names"}]
    document = {
        **describe_inputs(*problem),
        "units": "paper" if paper else "si",
        "optimum": maximum(optimum),
        "td_max": maximum(td_max),
        "schema": {"fields": fields},
        "data": [{**{name: number(r[name]) for name in UNITS}, "status": r["status"], "warnings": r["warnings"]}
                 for r in rows],
    }
    stream, close = open_output(target)
    try:
        json.dump(document, stream, indent=1, allow_nan=False)
        stream.write("\n")
    finally:
        if close:
            stream.close()


def write_outputs(args, problem, rows, optimum=None, td_max=None):
    """--csv and --json; False if one of them took stdout."""
    if args.csv:
        write_csv(args.csv, rows, args.paper_units, problem)
    if args.json:
        write_json(args.json, rows, args.paper_units, problem, optimum, td_max)
    return "-" not in (args.csv, args.json)
