# SPDX-License-Identifier: MIT
"""The ``terrawheel`` command: sweeps over slip and single solves, for the paper's case or parameter files, and
the glossary of the outputs.

Exit status: 0 when the command ran and found an equilibrium (a sweep: at least one point converged), 1 when a
single solve or every point of a sweep found none, 2 for bad arguments or parameter files.
"""

import argparse
import contextlib
import csv
import enum
import json
import math
import os
import sys

import numpy as np
from tqdm import tqdm

from . import __version__, cli_wheel, presets, validation
from .identify import command as fit_command
from ._core import ModelOptions, NoEquilibriumError, SolverError, Status, Warning, result_fields, status_text
from .params import ParameterFileError, load_parameters
from .solver import Solver
from .sweep import describe_inputs
from .units import paper_display

FIELDS = {field.name: field for field in result_fields}
UNITS = {field.name: field.unit for field in result_fields}
#: Columns of the printed sweep table (CSV and JSON carry every field of `result_fields`).
TABLE_COLUMNS = ("slip", "theta_f", "theta_r", "td", "driving_force", "lcd", "qd", "s", "ss", "ed", "e4",
                 "efficiency")


class UsageError(Exception):
    """A bad argument or parameter file: reported in one line, exit status 2."""


def _positive_int(text):
    try:
        value = int(text)
    except ValueError:
        value = 0
    if value < 1:
        raise argparse.ArgumentTypeError(f"expected an integer >= 1, got {text!r}")
    return value


def _choice(member):
    """The command-line spelling of an option's value: MAX_DEFORMATION -> max-deformation."""
    return member.name.lower().replace("_", "-")


def _flag(name):
    return "--" + name.replace("_", "-")


def _help(text):
    return text.replace("%", "%%")


def _add_model_options(parser):
    """One flag per field of `ModelOptions`, generated from the options' enum tables (docs/model.md, A1-A8)."""
    group = parser.add_argument_group("model options: readings of the paper's ambiguities (docs/model.md, A1-A8)")
    defaults = ModelOptions()
    for name in ModelOptions.fields:
        default = getattr(defaults, name)
        summary = getattr(ModelOptions, name).__doc__
        if isinstance(default, enum.Enum):
            values = "; ".join(f"{_choice(m)}: {m.__doc__}" for m in type(default))
            group.add_argument(_flag(name), dest=name, choices=[_choice(m) for m in type(default)],
                               metavar="{" + ",".join(_choice(m) for m in type(default)) + "}",
                               help=_help(f"{summary} {values} (default {_choice(default)})"))
        else:
            group.add_argument(_flag(name), dest=name, type=int, metavar="N",
                               help=_help(f"{summary} (default {default})"))


def _options(args):
    """The ModelOptions of the flags; every flag not given keeps its default."""
    given = {}
    for name in ModelOptions.fields:
        value = getattr(args, name, None)
        if value is None:
            continue
        default = getattr(ModelOptions(), name)
        given[name] = type(default)[value.upper().replace("-", "_")] if isinstance(default, enum.Enum) else value
    try:
        return ModelOptions(**given)
    except ValueError as error:
        raise UsageError(str(error)) from None


def _epilog():
    """The meaning of each column of the printed table, from `result_fields`."""
    rows = [(name, FIELDS[name].symbol, f"[{FIELDS[name].unit}]") for name in TABLE_COLUMNS]
    widths = [max(len(row[j]) for row in rows) for j in range(3)]
    lines = ["columns of the table (terrawheel fields lists every output; CSV and JSON carry them all):"]
    lines += ["  " + "  ".join(cell.ljust(w) for cell, w in zip(row, widths)) + "  " + FIELDS[row[0]].description
              for row in rows]
    return _help("\n".join(lines))


def build_parser():
    """The argument parser of the ``terrawheel`` command.

    Returns
    -------
    argparse.ArgumentParser
    """
    parser = argparse.ArgumentParser(
        prog="terrawheel",
        description="Tractive performance of a driven rigid wheel on soft ground (Muro 1993).",
    )
    parser.add_argument("--version", action="version", version=f"terrawheel {__version__}")
    commands = parser.add_subparsers(dest="command", metavar="COMMAND", required=True)

    problem = argparse.ArgumentParser(add_help=False)
    case = problem.add_argument_group("wheel and terrain (default: the paper's case, Table 1)")
    case.add_argument("--params", metavar="FILE", help="TOML parameter file with a [wheel] and a [terrain] table")
    case.add_argument("--wheel", metavar="FILE", help="the [wheel] table of a parameter file")
    case.add_argument("--terrain", metavar="FILE", help="the [terrain] table of a parameter file")
    case.add_argument("--load", type=float, metavar="N", help="axle load W [N]")
    case.add_argument("--radius", type=float, metavar="M", help="wheel radius R [m]")
    case.add_argument("--width", type=float, metavar="M", help="wheel width B [m]")
    case.add_argument("--speed", type=float, metavar="M/S", help="peripheral speed R*omega [m/s]")
    _add_model_options(problem)
    common = argparse.ArgumentParser(add_help=False, parents=[problem])
    output = common.add_argument_group("output")
    output.add_argument("--paper-units", action="store_true",
                        help="kN, cm, kPa, kN cm/s, degrees and %% as in the paper (default: SI)")
    output.add_argument("--csv", metavar="FILE", help="also write CSV to FILE ('-': to stdout, instead of the table)")
    output.add_argument("--json", metavar="FILE", help="also write JSON to FILE ('-': to stdout, instead of the table)")

    sweep = commands.add_parser("sweep", parents=[common], help="sweep over slip (default 0 to 60 %% in 1 %% steps)",
                                description="Solve the wheel at every slip of a range and print a table.",
                                epilog=_epilog(), formatter_class=argparse.RawDescriptionHelpFormatter)
    grid = sweep.add_argument_group("slip range (fractions)")
    grid.add_argument("--slip-min", type=float, default=0.0, metavar="I", help="first slip (default 0)")
    grid.add_argument("--slip-max", type=float, default=0.6, metavar="I", help="last slip (default 0.6)")
    grid.add_argument("--slip-step", type=float, default=0.01, metavar="I", help="slip step (default 0.01)")
    sweep.add_argument("--threads", type=_positive_int, metavar="N", help="worker threads (default: all cores)")
    sweep.add_argument("--plot", metavar="FILE",
                       help="also draw Td, Qd/R, s and the efficiency against the slip into FILE (.png, .pdf, .svg; "
                            "needs matplotlib)")

    solve = commands.add_parser("solve", parents=[common], help="solve one slip",
                                description="Solve the wheel at one slip and print its state.")
    solve.add_argument("--slip", type=float, required=True, metavar="I",
                       help="signed slip in [-1, 1): driving >= 0, braking < 0 (-1 the locked wheel)")

    fields = commands.add_parser("fields", help="what every output means: symbol, unit, description",
                                 description="The glossary of the outputs (the columns of CSV and JSON).")
    fields.add_argument("--paper-units", action="store_true", help="the units of --paper-units output")
    fields.add_argument("--markdown", action="store_true", help="as a Markdown page (docs/glossary.md)")

    validate = commands.add_parser(
        "validate", help="compare with the numbers the paper reports; write figures 10-17, tables and the ranking",
        description="Solve the paper's case, compare it with every number the paper reports, score and rank the "
                    "readings of its ambiguities, and write figures 10-17 and the tables (docs/validation.md).")
    validate.add_argument("--output", "-o", metavar="DIR", default="validation",
                          help="output directory (default: ./validation)")
    validate.add_argument("--speed", choices=("printed", "energy-consistent"), default="printed",
                          help="peripheral speed of the baseline: the printed 7.07 cm/s or the energy-consistent "
                               "27.02 cm/s (default: printed)")
    validate.add_argument("--no-readings", action="store_true", help="skip the one-at-a-time readings")
    validate.add_argument("--no-grid", action="store_true", help="skip the ranked grid of readings (minutes)")
    validate.add_argument("--no-figures", action="store_true", help="only the tables, not the figures")
    validate.add_argument("--threads", type=_positive_int, metavar="N", help="worker threads (default: all cores)")
    fit_command.add_arguments(commands.add_parser(
        "fit", help="terrain constants from plate-test CSV files, into a terrain file",
        description="Fit the plate tests (docs/identification.md) and write a terrain file: complete with all four "
                    "tests, else merged into --base."))
    cli_wheel.add_calibrate_arguments(commands.add_parser(
        "calibrate", parents=[problem], help="terrain constants from measured wheel data (Td, Qd, s, theta_f)",
        description="Fit chosen terrain constants of the --terrain (or --params) file to wheel tests by least "
                    "squares with the exact sensitivities; write the fitted terrain file and a JSON report with the "
                    "covariance (docs/identification.md, 'Wheel-level calibration')."))
    cli_wheel.add_uncertainty_arguments(commands.add_parser(
        "uncertainty", parents=[problem], help="uncertainty bands of Td, s and the efficiency over slip",
        description="Propagate the covariance of a fit (fit.json of terrawheel fit --report, or the --report of "
                    "terrawheel calibrate) to Td, s and the efficiency over slip, by Monte Carlo (seeded) and by "
                    "linearisation (docs/identification.md, 'Uncertainty')."))
    return parser


def _warn(args, message):
    print(f"terrawheel {args.command}: warning: {message}", file=sys.stderr)


def _tables(args):
    """The wheel and terrain of --params, --wheel and --terrain (None where not given), warning about every
    table of a file that is not used and every table --params lacks."""
    if args.params and (args.wheel or args.terrain):
        raise UsageError("--params reads both tables: give it alone, or --wheel and/or --terrain")
    if args.params:
        tables = load_parameters(args.params)
        for name, table in zip(("wheel", "terrain"), tables):
            if table is None:
                _warn(args, f"{args.params} has no [{name}] table: the paper's {name} is used")
        return tables
    tables = [None, None]
    for k, name in enumerate(("wheel", "terrain")):
        path = getattr(args, name)
        if not path:
            continue
        read = load_parameters(path)
        if read[k] is None:
            raise ParameterFileError(path, f"no [{name}] table")
        tables[k] = read[k]
        other = ("wheel", "terrain")[1 - k]
        if read[1 - k] is not None and getattr(args, other) != path:
            _warn(args, f"the [{other}] table of {path} is ignored (--params {path} reads both)")
    return tables


def _problem(args):
    """The wheel, terrain and model options of the arguments: files, then the SI overrides, then validation."""
    wheel, terrain = presets.muro1993()
    file_wheel, file_terrain = _tables(args)
    wheel = wheel if file_wheel is None else file_wheel
    terrain = terrain if file_terrain is None else file_terrain
    for option, name in (("load", "load"), ("radius", "radius"), ("width", "width"), ("speed", "peripheral_speed")):
        value = getattr(args, option)
        if value is not None:
            setattr(wheel, name, value)
    try:
        wheel.validate()
    except ValueError as error:
        raise UsageError(str(error)) from None
    return wheel, terrain, _options(args)


def _slips(args):
    """The slip grid from --slip-min/--slip-max/--slip-step, both ends included."""
    lo, hi, step = args.slip_min, args.slip_max, args.slip_step
    if not all(math.isfinite(v) for v in (lo, hi, step)):
        raise UsageError("--slip-min, --slip-max and --slip-step must be finite")
    if not step > 0:
        raise UsageError(f"--slip-step must be > 0, got {step:g}")
    if hi < lo:
        raise UsageError(f"--slip-max ({hi:g}) is below --slip-min ({lo:g})")
    count = int(math.floor((hi - lo) / step + 1e-9)) + 1
    if count > 10_000_000:
        raise UsageError(f"{count} slips is too many; use a larger --slip-step")
    return np.round(lo + step * np.arange(count), 12)


def _units(paper):
    """name -> (unit, factor from SI) for every result field."""
    return {name: paper_display(unit) if paper else (unit, 1.0) for name, unit in UNITS.items()}


def _warning_name(member):
    """A Warning as text, e.g. 'no input power'."""
    return member.name.lower().replace("_", " ")


def _warning_names(flags):
    """The Warning flags set in `flags`, as text."""
    return [_warning_name(member) for member in Warning if int(flags) & member]


def _records(points, paper):
    """One dict per point of a list of `Result.to_dict()`-like dicts: 'status' as text, 'warnings' as a list of
    names and every result field, in the chosen units (NaN where the point failed)."""
    units = _units(paper)
    return [
        {
            "status": status_text(Status(int(point["status"]))),
            "warnings": _warning_names(point["warnings"]),
            **{name: float(point[name]) * units[name][1] for name in UNITS},
        }
        for point in points
    ]


def _sweep_points(sweep):
    """The points of a SweepResult as dicts of SI values."""
    arrays = sweep.to_dict()
    names = (*UNITS, "status", "warnings")
    return [{name: arrays[name][k] for name in names} for k in range(len(sweep))]


def _open(target):
    """A text stream for FILE and whether to close it; stdout for '-'."""
    if target == "-":
        return sys.stdout, False
    try:
        return open(target, "w", encoding="utf-8", newline=""), True
    except OSError as error:
        raise UsageError(f"cannot write {target}: {error.strerror}") from None


def _inputs(problem):
    """What produced the output: the version, the wheel and terrain (SI, with units; an unknown optional field
    left out, as in a parameter file) and the model options."""
    return describe_inputs(*problem)


def _write_csv(target, records, paper, problem):
    """CSV: '# ' lines with the version, inputs, options and the meaning of each column, then a header
    'name [unit]' per field, 'status' and 'warnings', then one row per point (empty where it failed; the warnings
    joined by '; '). pandas reads it with ``read_csv(path, comment="#")``."""
    units = _units(paper)
    inputs = _inputs(problem)
    stream, close = _open(target)
    try:
        stream.write(f"# terrawheel {inputs['terrawheel']}, {'paper' if paper else 'SI'} units\n")
        for table in ("wheel", "terrain"):
            unit_of = inputs["input_units"][table]
            stream.write(f"# {table} (SI): " + ", ".join(f"{key} = {value!r} {unit_of[key]}"
                                                         for key, value in inputs[table].items()) + "\n")
        stream.write("# options: " + ", ".join(f"{k} = {v}" for k, v in inputs["options"].items()) + "\n")
        for name in UNITS:
            stream.write(f"# {name} [{units[name][0]}]: {FIELDS[name].symbol}, {FIELDS[name].description}\n")
        writer = csv.writer(stream)
        writer.writerow([f"{name} [{units[name][0]}]" for name in UNITS] + ["status", "warnings"])
        for record in records:
            writer.writerow(["" if math.isnan(record[name]) else repr(record[name]) for name in UNITS]
                            + [record["status"], "; ".join(record["warnings"])])
    finally:
        if close:
            stream.close()


def _write_json(target, records, paper, problem, optimum=None, td_max=None):
    """JSON: the version, inputs and options, the unit system, each field's unit, symbol and description, the
    points (null where failed, with their status and warnings), the optimum and Td_max."""
    units = _units(paper)

    def number(x):
        return None if math.isnan(x) else x

    def maximum(opt):
        if opt is None:
            return None
        return {"slip": opt.slip * units["slip"][1], "td": opt.td * units["td"][1], "e4": opt.e4 * units["e4"][1]}

    document = {
        **_inputs(problem),
        "units": "paper" if paper else "si",
        "fields": {name: {"unit": units[name][0], "symbol": FIELDS[name].symbol,
                          "description": FIELDS[name].description} for name in UNITS},
        "points": [{"status": r["status"], "warnings": r["warnings"], **{name: number(r[name]) for name in UNITS}}
                   for r in records],
        "optimum": maximum(optimum),
        "td_max": maximum(td_max),
    }
    stream, close = _open(target)
    try:
        json.dump(document, stream, indent=1, allow_nan=False)
        stream.write("\n")
    finally:
        if close:
            stream.close()


def _format(x):
    return f"{x:.5g}"


def _check_outputs(args):
    if args.csv == "-" and args.json == "-":
        raise UsageError("--csv - and --json - would both write to stdout: give a file to one of them")


def _write_outputs(args, problem, records, optimum=None, td_max=None):
    """--csv and --json; False if one of them took stdout."""
    if args.csv:
        _write_csv(args.csv, records, args.paper_units, problem)
    if args.json:
        _write_json(args.json, records, args.paper_units, problem, optimum, td_max)
    return "-" not in (args.csv, args.json)


def _print_table(records, paper):
    """The points as an aligned table; a failed point shows its status instead of numbers."""
    units = _units(paper)
    cells = [[_format(record[name]) for name in TABLE_COLUMNS] for record in records]
    widths = [max(len(name), len(units[name][0]) + 2, *(len(row[j]) for row in cells))
              for j, name in enumerate(TABLE_COLUMNS)]
    print("  ".join(name.rjust(w) for name, w in zip(TABLE_COLUMNS, widths)))
    print("  ".join(f"[{units[name][0]}]".rjust(w) for name, w in zip(TABLE_COLUMNS, widths)))
    for record, row in zip(records, cells):
        if record["status"] == status_text(Status.CONVERGED):
            print("  ".join(cell.rjust(w) for cell, w in zip(row, widths)))
        else:
            print(f"{row[0].rjust(widths[0])}  {record['status']}")


def _print_summary(sweep, paper):
    """The optimum slip, Td_max and the count of converged and failed points."""
    units = _units(paper)

    def show(name, value):
        unit = units[name][0]
        return _format(value * units[name][1]) + ("" if unit == "-" else f" {unit}")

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
    warned = {_warning_name(member): int(np.count_nonzero(sweep.warnings & member)) for member in Warning}
    if any(warned.values()):
        print("warnings: " + "; ".join(f"{count} {name}" for name, count in warned.items() if count))
    ends = np.unique(sweep.last_solved_slip[~np.isnan(sweep.last_solved_slip)])
    if ends.size:
        print("the equilibrium branch ends at slip " + ", ".join(show("slip", end) for end in ends))


def _plot(path, sweep, paper):
    """--plot FILE: the sweep figure of `terrawheel.plot`."""
    from . import plot

    try:
        plot.save(plot.sweep(sweep, paper_units=paper), path)
    except ImportError as error:
        raise UsageError(f"--plot needs matplotlib: pip install terrawheel[plot] ({error})") from None
    except (OSError, ValueError) as error:
        raise UsageError(f"cannot write {path}: {error}") from None


@contextlib.contextmanager
def _progress_bar(unit="point"):
    """A ``progress(done, total)`` callback drawing a bar on a terminal only (disable=None), redrawn after every
    call (each is a large chunk of work) and erased when done."""
    with tqdm(file=sys.stderr, disable=None, leave=False, unit=unit, mininterval=0, miniters=1) as bar:
        def progress(done, total):
            bar.total = total
            bar.update(done - bar.n)

        yield progress


def _run_sweep(args):
    _check_outputs(args)
    problem = _problem(args)
    slips = _slips(args)
    solver = Solver(*problem)
    with _progress_bar() as progress:
        sweep = solver.sweep(slips, threads=args.threads, progress=progress)
    records = _records(_sweep_points(sweep), args.paper_units)
    if args.plot:
        _plot(args.plot, sweep, args.paper_units)
    if _write_outputs(args, problem, records, sweep.optimum, sweep.td_max):
        _print_table(records, args.paper_units)
        _print_summary(sweep, args.paper_units)
    if not sweep.converged.any():
        print(f"terrawheel sweep: no point of the {len(sweep)} converged", file=sys.stderr)
        return 1
    return 0


def _run_solve(args):
    _check_outputs(args)
    problem = _problem(args)
    try:
        result = Solver(*problem).solve(args.slip)
    except ValueError as error:
        raise UsageError(str(error)) from None
    except (NoEquilibriumError, SolverError) as error:
        print(f"terrawheel solve: {error}", file=sys.stderr)
        return 1
    records = _records([result.to_dict()], args.paper_units)
    if _write_outputs(args, problem, records):
        units = _units(args.paper_units)
        width = max(len(name) for name in UNITS)
        print(f"{'status'.ljust(width)}  {records[0]['status']}")
        if records[0]["warnings"]:
            print(f"{'warnings'.ljust(width)}  {'; '.join(records[0]['warnings'])}")
        for name in UNITS:
            print(f"{name.ljust(width)}  {_format(records[0][name]):>12}  {units[name][0]}")
    return 0


def _run_validate(args):
    try:
        with _progress_bar("reading") as progress:
            report = validation.run(args.output, peripheral_speed=args.speed, readings=not args.no_readings,
                                    grid=not args.no_grid, figures=False if args.no_figures else None,
                                    threads=args.threads, progress=progress)
    except OSError as error:
        print(f"terrawheel validate: error: cannot write {args.output}: {error.strerror}", file=sys.stderr)
        return 2
    print(report.table_markdown())
    if report.ranking is not None:
        print(f"ranked {len(report.ranking.entries)} readings in {report.ranking.seconds:.0f} s; best: "
              f"{report.ranking.entries[0].name}")
    if not report.figures and not args.no_figures:
        print("figures skipped: matplotlib is not installed (pip install terrawheel[plot])", file=sys.stderr)
    print(f"wrote {len(report.files)} files to {args.output}")
    return 0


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
    return "\n".join(lines) + "\n"


def _run_fields(args):
    if args.markdown:
        sys.stdout.write(glossary_markdown())
        return 0
    units = _units(args.paper_units)
    rows = [(f.name, f.symbol, f"[{units[f.name][0]}]", f.description) for f in result_fields]
    widths = [max(len(row[j]) for row in rows) for j in range(3)]
    for row in rows:
        print("  ".join(cell.ljust(w) for cell, w in zip(row, widths)) + "  " + row[3])
    return 0


def main(argv=None):
    """Run the ``terrawheel`` command.

    Parameters
    ----------
    argv : list of str, optional
        The arguments after the program name; ``sys.argv[1:]`` if omitted.

    Returns
    -------
    int
        The exit status: 0 when the command ran and found an equilibrium, 1 when a single solve or every
        point of a sweep found none, 2 for bad arguments or parameter files.
    """
    parser = build_parser()
    try:
        args = parser.parse_args(argv)
    except SystemExit as exit_:  # argparse has printed its message (or --help / --version)
        return int(exit_.code or 0)
    if args.command == "validate":
        return _run_validate(args)
    if args.command == "fit":
        return fit_command.main(args)
    if args.command in ("calibrate", "uncertainty"):
        return cli_wheel.main(args)
    run = {"sweep": _run_sweep, "solve": _run_solve, "fields": _run_fields}[args.command]
    try:
        return run(args)
    except (UsageError, ParameterFileError) as error:
        print(f"terrawheel {args.command}: error: {error}", file=sys.stderr)
        return 2
    except BrokenPipeError:  # e.g. piped into head: stop quietly
        devnull = os.open(os.devnull, os.O_WRONLY)
        os.dup2(devnull, sys.stdout.fileno())
        return 1
    except KeyboardInterrupt:
        print(file=sys.stderr)
        return 130


__all__ = ["build_parser", "glossary_markdown", "main"]
