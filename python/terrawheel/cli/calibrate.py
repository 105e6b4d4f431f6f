# SPDX-License-Identifier: MIT
"""``terrawheel calibrate``: terrain constants from wheel tests.

    terrawheel calibrate wheel_tests.csv --terrain soil.toml --fit tan_phi,a,c0 -o fitted.toml --report fit.json

It names the wheel it uses and writes it into the calibrated TOML; a fit the data do not determine (a pinned
branch end, a flagged constant) is written with its flags and warned, not refused. Its report is the input of
``terrawheel uncertainty``.
"""

import json
import sys
import warnings

import numpy as np

from .._core import __version__
from . import args as shared


def register(subparsers):
    parser = subparsers.add_parser(
        "calibrate", parents=[shared.problem_parser()],
        help="terrain constants from measured wheel data (Td, Qd, s, theta_f)",
        description="Fit chosen terrain constants of the --terrain (or --params) file to wheel tests by least "
                    "squares with the exact sensitivities; write the fitted terrain file and a JSON report with the "
                    "covariance (docs/identification.md, 'Wheel-level calibration').")
    parser.add_argument("data", nargs="+", metavar="CSV",
                        help="wheel tests: slip, load, and td / qd / s / wheel sinkage / theta_f with units in the "
                             "header, optionally their sigmas (docs/identification.md)")
    parser.add_argument("--fit", required=True, metavar="NAMES",
                        help="comma-separated terrain constants to fit, e.g. tan_phi,a,c0")
    parser.add_argument("-o", "--output", required=True, metavar="FILE",
                        help="the fitted terrain file to write (TOML, SI)")
    parser.add_argument("--report", metavar="FILE",
                        help="write the fit as JSON: the terrain, its covariance (the input of terrawheel "
                             "uncertainty), correlations, condition number")
    parser.add_argument("--start", action="append", default=[], metavar="NAME=VALUE",
                        help="starting value (SI) of a fitted constant instead of the terrain's; may repeat")
    parser.add_argument("--bound", action="append", default=[], metavar="NAME=LOW:HIGH",
                        help="bounds (SI) of a fitted constant instead of its plausible range "
                             "(docs/identification.md, 'Bounds'); may repeat")
    parser.add_argument("--starts", type=shared.positive_int, default=1, metavar="N",
                        help="starts of the fit: the given one and N-1 drawn about it (default 1)")
    parser.add_argument("--seed", type=int, default=0, metavar="S", help="seed of the extra starts (default 0)")
    parser.add_argument("--level", type=float, default=0.95, metavar="P",
                        help="confidence level of the intervals (default 0.95)")
    shared.add_threads(parser)


def _start(items):
    out = {}
    for item in items:
        name, sep, value = item.partition("=")
        try:
            out[name.strip()] = float(value)
        except ValueError:
            sep = ""
        if not sep:
            raise ValueError(f"--start {item!r}: expected NAME=VALUE with a number in SI")
    return out


def _bounds(items):
    out = {}
    for item in items:
        name, sep, rest = item.partition("=")
        low, colon, high = rest.partition(":")
        try:
            out[name.strip()] = (float(low), float(high))
        except ValueError:
            colon = ""
        if not (sep and colon):
            raise ValueError(f"--bound {item!r}: expected NAME=LOW:HIGH with numbers in SI")
    return out


def _wheel_notice(args, wheel):
    """Which wheel a command uses, and where it comes from: a file, or the paper's wheel completed by options."""
    given = [f"--{o}" for o in ("radius", "width") if getattr(args, o, None) is not None]
    source = ("the paper's wheel" + (f" completed by {' and '.join(given)}" if given else "")
              if shared.tables(args)[0] is None else "the wheel of the parameter file")
    return (f"the wheel: radius {wheel.radius:g} m, width {wheel.width:g} m ({source}; the load and peripheral "
            f"speed of each data row are the data's)")


def _run(args):
    from ..identify import NotIdentifiableWarning, calibrate
    from ..params import save_parameters

    if not 0.0 < args.level < 1.0:
        raise ValueError(f"--level = {args.level:g} is invalid: must be in (0, 1)")
    wheel, terrain, options = shared.problem(args)
    print(f"terrawheel calibrate: {_wheel_notice(args, wheel)}", file=sys.stderr)
    names = shared.names(args.fit, "--fit")
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always", NotIdentifiableWarning)
        result = calibrate(wheel, terrain, list(args.data), names, options, start=_start(args.start),
                           threads=args.threads, bounds=_bounds(args.bound), starts=args.starts, seed=args.seed)
    for warning in caught:
        print(f"terrawheel calibrate: warning: {warning.message}", file=sys.stderr)
    intervals = result.intervals(args.level)
    notes = [f"calibrated by terrawheel.identify.calibrate on wheel tests {', '.join(result.table.sources)}: "
             f"{result.residuals.size} values of {', '.join(result.outputs)}, {result.dof} dof, weighted residual "
             f"std {result.residual_std:.4g}, condition number {result.condition_number:.3g}"
             + ("" if result.identifiable else " (NOT identifiable: see the flags)")]
    notes += [f"  {n} = {result[n]:.6g} +- {result.standard_errors[n]:.3g}, {args.level:.0%} interval "
              f"[{intervals[n][0]:.6g}, {intervals[n][1]:.6g}]"
              + (f" ({result.flags[n]})" if n in result.flags else "") for n in result.names]
    notes += [f"  {end}" for end in result.branch_ends]
    for column, name in (("load", "load"), ("peripheral_speed", "peripheral_speed")):  # the tests' operating point
        values = np.unique(result.table.columns.get(column, []))
        if values.size == 1:
            setattr(wheel, name, float(values[0]))
    save_parameters(args.output, wheel=wheel, terrain=result.terrain, units="si", notes=notes)
    if args.report:
        with open(args.report, "w", encoding="utf-8") as stream:
            json.dump({"terrawheel": __version__, **result.to_dict()}, stream, indent=1, allow_nan=False)
            stream.write("\n")
    print(result.summary(args.level))
    print(f"\nwrote {args.output}" + (f" and {args.report}" if args.report else ""))
    return 0


def run(args):
    with shared.reported(ValueError, ImportError):
        return _run(args)
