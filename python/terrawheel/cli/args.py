# SPDX-License-Identifier: MIT
"""The arguments every subcommand shares: the wheel, terrain and model options of a problem, the slip range,
the outputs, and the errors and progress of a command."""

import argparse
import contextlib
import enum
import math
import sys

import numpy as np
from tqdm import tqdm

from .. import presets
from .._core import ModelOptions
from ..params import ParameterFileError, load_parameters


class UsageError(Exception):
    """A bad argument, file or data: reported in one line, exit status 2."""


def positive_int(text):
    """argparse type: an integer >= 1."""
    try:
        value = int(text)
    except ValueError:
        value = 0
    if value < 1:
        raise argparse.ArgumentTypeError(f"expected an integer >= 1, got {text!r}")
    return value


def escape(text):
    """Help text with its '%' escaped for argparse."""
    return text.replace("%", "%%")


def _choice(member):
    """The command-line spelling of an option's value: MAX_DEFORMATION -> max-deformation."""
    return member.name.lower().replace("_", "-")


def _add_model_options(parser):
    """One flag per field of `ModelOptions`, generated from the options' enum tables (docs/model.md, A1-A8)."""
    group = parser.add_argument_group("model options: readings of the paper's ambiguities (docs/model.md, A1-A8)")
    defaults = ModelOptions()
    for name in ModelOptions.fields:
        default = getattr(defaults, name)
        summary = getattr(ModelOptions, name).__doc__
        flag = "--" + name.replace("_", "-")
        if isinstance(default, enum.Enum):
            values = "; ".join(f"{_choice(m)}: {m.__doc__}" for m in type(default))
            group.add_argument(flag, dest=name, choices=[_choice(m) for m in type(default)],
                               metavar="{" + ",".join(_choice(m) for m in type(default)) + "}",
                               help=escape(f"{summary} {values} (default {_choice(default)})"))
        else:
            group.add_argument(flag, dest=name, type=int, metavar="N", help=escape(f"{summary} (default {default})"))


def problem_parser():
    """A parent parser of the wheel, terrain and model options (read by `problem`)."""
    parser = argparse.ArgumentParser(add_help=False)
    case = parser.add_argument_group("wheel and terrain (default: the paper's case, Table 1)")
    case.add_argument("--params", metavar="FILE", help="TOML parameter file with a [wheel] and a [terrain] table")
    case.add_argument("--wheel", metavar="FILE", help="the [wheel] table of a parameter file")
    case.add_argument("--terrain", metavar="FILE", help="the [terrain] table of a parameter file")
    case.add_argument("--load", type=float, metavar="N", help="axle load W [N]")
    case.add_argument("--radius", type=float, metavar="M", help="wheel radius R [m]")
    case.add_argument("--width", type=float, metavar="M", help="wheel width B [m]")
    case.add_argument("--speed", type=float, metavar="M/S", help="peripheral speed R*omega [m/s]")
    _add_model_options(parser)
    return parser


def output_parser(problem):
    """A parent parser of a problem and its table outputs: --paper-units, --csv, --json."""
    parser = argparse.ArgumentParser(add_help=False, parents=[problem])
    output = parser.add_argument_group("output")
    output.add_argument("--paper-units", action="store_true",
                        help="kN, cm, kPa, kN cm/s, degrees and %% as in the paper (default: SI)")
    output.add_argument("--csv", metavar="FILE", help="also write CSV to FILE ('-': to stdout, instead of the table)")
    output.add_argument("--json", metavar="FILE", help="also write JSON to FILE ('-': to stdout, instead of the table)")
    return parser


def add_slip_range(parser, slip_max, slip_step):
    """--slip-min, --slip-max and --slip-step (read by `slips`)."""
    grid = parser.add_argument_group("slip range (fractions)")
    grid.add_argument("--slip-min", type=float, default=0.0, metavar="I", help="first slip (default 0)")
    grid.add_argument("--slip-max", type=float, default=slip_max, metavar="I", help=f"last slip (default {slip_max:g})")
    grid.add_argument("--slip-step", type=float, default=slip_step, metavar="I",
                      help=f"slip step (default {slip_step:g})")


def add_threads(parser):
    parser.add_argument("--threads", type=positive_int, metavar="N", help="worker threads (default: all cores)")


def warn(args, message):
    print(f"terrawheel {args.command}: warning: {message}", file=sys.stderr)


def options(args):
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


def tables(args):
    """The wheel and terrain of --params, --wheel and --terrain (None where not given), warning about every
    table of a file that is not used and every table --params lacks."""
    if args.params and (args.wheel or args.terrain):
        raise UsageError("--params reads both tables: give it alone, or --wheel and/or --terrain")
    if args.params:
        read = load_parameters(args.params)
        for name, table in zip(("wheel", "terrain"), read):
            if table is None:
                warn(args, f"{args.params} has no [{name}] table: the paper's {name} is used")
        return read
    found = [None, None]
    for k, name in enumerate(("wheel", "terrain")):
        path = getattr(args, name)
        if not path:
            continue
        read = load_parameters(path)
        if read[k] is None:
            raise ParameterFileError(path, f"no [{name}] table")
        found[k] = read[k]
        other = ("wheel", "terrain")[1 - k]
        if read[1 - k] is not None and getattr(args, other) != path:
            warn(args, f"the [{other}] table of {path} is ignored (--params {path} reads both)")
    return found


def problem(args):
    """The wheel, terrain and model options of the arguments: files, then the SI overrides, then validation."""
    wheel, terrain = presets.muro1993()
    file_wheel, file_terrain = tables(args)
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
    return wheel, terrain, options(args)


def slips(args):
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


def open_output(target):
    """A text stream for FILE and whether to close it; stdout for '-'."""
    if target == "-":
        return sys.stdout, False
    try:
        return open(target, "w", encoding="utf-8", newline=""), True
    except OSError as error:
        raise UsageError(f"cannot write {target}: {error.strerror}") from None


def check_outputs(args):
    if args.csv == "-" and args.json == "-":
        raise UsageError("--csv - and --json - would both write to stdout: give a file to one of them")


@contextlib.contextmanager
def progress_bar(unit="point"):
    """A ``progress(done, total)`` callback drawing a bar on a terminal only (disable=None), redrawn after every
    call (each is a large chunk of work) and erased when done."""
    with tqdm(file=sys.stderr, disable=None, leave=False, unit=unit, mininterval=0, miniters=1) as bar:
        def progress(done, total):
            bar.total = total
            bar.update(done - bar.n)

        yield progress


@contextlib.contextmanager
def reported(*errors):
    """Errors of these kinds (e.g. bad data) become a UsageError, and so does an OSError, naming the file."""
    try:
        yield
    except errors as error:
        raise UsageError(str(error)) from None
    except OSError as error:
        raise UsageError(f"cannot write {error.filename}: {error.strerror}") from None


def names(text, what):
    """The comma-separated names of an argument, or ValueError."""
    found = [n.strip() for n in text.split(",") if n.strip()]
    if not found:
        raise ValueError(f"{what}: no names given")
    return found
