# SPDX-License-Identifier: MIT
"""``terrawheel uncertainty``: uncertainty bands over slip from the covariance of a fit.

    terrawheel uncertainty --fit fit.json --draws 2000 --seed 1 --csv bands.csv --plot bands.png

It uses the wheel and model options recorded in a calibration's report.
"""

import csv
import enum
import json
import math
import sys

import numpy as np

from .._core import BekkerSoil, ModelOptions, ReeceSoil, Terrain, Wheel, WongReeceOptions, __version__
from . import args as shared


def register(subparsers):
    parser = subparsers.add_parser(
        "uncertainty", parents=[shared.problem_parser()],
        help="uncertainty bands of Td, s and the efficiency over slip",
        description="Propagate the covariance of a fit (fit.json of terrawheel fit --report, or the --report of "
                    "terrawheel calibrate) to Td, s and the efficiency over slip, by Monte Carlo (seeded) and by "
                    "linearisation (docs/identification.md, 'Uncertainty').")
    parser.add_argument("--fit", required=True, metavar="FILE",
                        help="JSON with the terrain and its covariance: fit.json of 'terrawheel fit --report' or "
                             "the --report of 'terrawheel calibrate' (whose wheel and model options are used)")
    shared.add_slip_range(parser, 0.3, 0.02)
    parser.add_argument("--method", choices=("both", "monte-carlo", "linearised"), default="both",
                        help="Monte Carlo, linearised with the sensitivities, or both (default)")
    parser.add_argument("--draws", type=shared.positive_int, default=1000, metavar="N",
                        help="Monte Carlo draws (default 1000)")
    parser.add_argument("--seed", type=int, default=0, metavar="S", help="seed of the draws (default 0)")
    parser.add_argument("--quantiles", default="0.05,0.5,0.95", metavar="P,...",
                        help="probabilities of the band's quantiles (default 0.05,0.5,0.95)")
    parser.add_argument("--outputs", metavar="NAMES",
                        help="comma-separated outputs (default td,s,efficiency; td,qd,wheel_sinkage for a "
                             "Wong-Reece calibration)")
    shared.add_threads(parser)
    parser.add_argument("--scheduler", metavar="ADDRESS",
                        help="solve the draws on the dask.distributed cluster of this scheduler, e.g. "
                             "tcp://host:8786 (needs terrawheel[cluster])")
    parser.add_argument("--csv", metavar="FILE", help="write the bands as CSV ('-': stdout)")
    parser.add_argument("--json", metavar="FILE", help="write the bands as JSON ('-': stdout)")
    parser.add_argument("--plot", metavar="FILE", help="draw the bands into FILE (.png, .pdf, .svg; needs matplotlib)")


def read_fit(path):
    """(Terrain, covariance, names) of a fit's JSON: 'names', 'values' (None: unknown) and 'covariance'.

    Raises
    ------
    ValueError
        Naming the file and what is missing or wrong, and a calibration whose covariance is undetermined (a
        pinned branch end, a constant without a finite interval).
    """
    terrain, covariance, names, _ = read_fit_report(path)
    return terrain, covariance, names


def read_fit_report(path):
    """(Terrain, covariance, names, recorded) of a fit's JSON; `recorded` is (Wheel, ModelOptions) of a
    calibration's report, None for a fit of plate tests (no wheel). Of a Wong-Reece calibration: (soil,
    covariance, names, (Wheel, WongReeceOptions with its c1 and c2)).

    Raises
    ------
    ValueError
        As `read_fit`.
    """
    try:
        with open(path, encoding="utf-8") as stream:
            document = json.load(stream)
    except OSError as error:
        raise ValueError(f"{path}: cannot read the file: {error.strerror}") from None
    except json.JSONDecodeError as error:
        raise ValueError(f"{path}: not JSON: {error}") from None
    kind = document.get("model", "muro")
    if kind not in ("muro", "wong-reece"):
        raise ValueError(f"{path}: a calibration of an unknown model {kind!r}")
    missing = [key for key in ("names", "values", "covariance") if key not in document]
    if missing:
        raise ValueError(f"{path}: no {', '.join(missing)}: expected the fit.json of 'terrawheel fit --report' or "
                         f"the --report of 'terrawheel calibrate'")
    values = {n: (math.nan if v is None else float(v)) for n, v in zip(document["names"], document["values"])}
    coefficients = {n: values.pop(n) for n in ("c1", "c2") if kind == "wong-reece" and n in values}
    try:
        terrain = (Terrain if kind == "muro" else BekkerSoil if "kc" in values else ReeceSoil)(**values)
    except (TypeError, ValueError) as error:
        raise ValueError(f"{path}: the {'terrain' if kind == 'muro' else 'soil'} is invalid: {error}") from None
    calibration = document.get("calibration") or {}
    covariance = np.array([[math.nan if c is None else c for c in row] for row in document["covariance"]],
                          dtype=float)
    if not np.all(np.isfinite(covariance)):
        flags = calibration.get("flags") or {}
        why = "; ".join(f"{n}: {f}" for n, f in flags.items()) or "non-finite entries"
        raise ValueError(f"{path}: the fit did not determine the covariance of its constants ({why}): there is "
                         f"nothing to propagate; recalibrate on data that determine them")
    recorded = None
    if "wheel" in calibration:
        try:
            wheel = Wheel.from_dict(calibration["wheel"])
            cls = ModelOptions if kind == "muro" else WongReeceOptions
            defaults = cls()
            fields = {n: type(getattr(defaults, n))[v] if isinstance(getattr(defaults, n), enum.Enum) else v
                      for n, v in calibration.get("options", {}).items()}
            options = cls(**{**fields, **coefficients})
        except (TypeError, ValueError, KeyError) as error:
            raise ValueError(f"{path}: the wheel or options of the calibration are invalid: {error}") from None
        recorded = (wheel, options)
    return terrain, covariance, tuple(document["names"]), recorded


def _write_bands_csv(target, results):
    rows = [{"method": b.method, **row} for b in results for row in b.to_records()]
    stream = sys.stdout if target == "-" else open(target, "w", encoding="utf-8", newline="")
    try:
        stream.write(f"# terrawheel {__version__} uncertainty bands, SI units (td [N], s [m], efficiency [-]); "
                     "q<p>: the quantile of probability p\n")
        writer = csv.DictWriter(stream, fieldnames=list(rows[0]))
        writer.writeheader()
        for row in rows:
            writer.writerow({k: ("" if isinstance(v, float) and math.isnan(v) else v) for k, v in row.items()})
    finally:
        if stream is not sys.stdout:
            stream.close()


def _run(args):
    from .. import plot, uncertainty
    from ..solver import Solver

    if args.terrain or args.params:
        print("terrawheel uncertainty: warning: the terrain is that of --fit; the terrain of --params/--terrain "
              "is not used", file=sys.stderr)
    shared.check_outputs(args)
    wheel, _, options = shared.problem(args)
    terrain, covariance, names, recorded = read_fit_report(args.fit)
    if recorded is not None:
        wheel, options = _recorded_problem(args, wheel, options, recorded)
    slips = shared.slips(args)
    levels = [float(q) for q in shared.names(args.quantiles, "--quantiles")]
    outputs = shared.names(args.outputs, "--outputs") if args.outputs else None
    if isinstance(terrain, Terrain):
        solver = Solver(wheel, terrain, options)
    else:  # a Wong-Reece calibration: its soil, c1 and c2
        from ..wong_reece import WongReece

        o = options
        solver = WongReece(wheel, terrain, o.c1, o.c2, o.rear_angle_ratio, o.skid_transition, o.quadrature_nodes)
        if args.scheduler:
            raise shared.UsageError("--scheduler: the draws of a Wong-Reece calibration are solved locally")
    results = []
    if args.method in ("both", "monte-carlo"):
        solve = None
        if args.scheduler:
            from .. import cluster

            try:
                from dask.distributed import Client
            except ImportError as error:
                raise shared.UsageError(f"--scheduler needs dask.distributed: pip install terrawheel[cluster] "
                                        f"({error})")
            solve = cluster.Runner(Client(args.scheduler))
        results.append(uncertainty.monte_carlo(solver, covariance, slips, names, args.draws, args.seed, levels,
                                               outputs, args.threads, solve))
    if args.method in ("both", "linearised"):
        results.append(uncertainty.linearised(solver, covariance, slips, names, levels, outputs, args.threads))
    if args.csv:
        _write_bands_csv(args.csv, results)
    if args.json:
        document = {"terrawheel": __version__, "fit": args.fit, "bands": [b.to_dict() for b in results]}
        stream = sys.stdout if args.json == "-" else open(args.json, "w", encoding="utf-8")
        try:
            json.dump(document, stream, indent=1, allow_nan=False)
            stream.write("\n")
        finally:
            if stream is not sys.stdout:
                stream.close()
    if args.plot:
        try:
            plot.save(plot.bands(*results), args.plot)
        except ImportError as error:
            raise shared.UsageError(f"--plot needs matplotlib: pip install terrawheel[plot] ({error})") from None
    if "-" not in (args.csv, args.json):
        _print_bands(results, results[0].outputs)
    return 0


def _recorded_problem(args, wheel, options, recorded):
    """The wheel and options of a calibration's report, with --load and --speed as the operating point; a notice
    of what is used, and a warning for every other wheel or model option given that the report overrides."""
    fit_wheel, fit_options = recorded
    ignored = [f"--{o}" for o in ("radius", "width") if getattr(args, o, None) is not None]
    ignored += ["--params"] * bool(args.params) + ["--wheel"] * bool(getattr(args, "wheel", None))
    given = any(getattr(args, name, None) is not None for name in ModelOptions.fields)
    if given and options.to_dict() != fit_options.to_dict():
        ignored.append("the model options given")
    if ignored:
        print(f"terrawheel uncertainty: warning: {', '.join(ignored)} ignored: the wheel and model options are "
              f"those the fit was calibrated with", file=sys.stderr)
    if args.load is not None:
        fit_wheel.load = wheel.load
    if args.speed is not None:
        fit_wheel.peripheral_speed = wheel.peripheral_speed
    print(f"terrawheel uncertainty: the wheel of {args.fit}: radius {fit_wheel.radius:g} m, width "
          f"{fit_wheel.width:g} m, load {fit_wheel.load:g} N, peripheral speed {fit_wheel.peripheral_speed:g} m/s",
          file=sys.stderr)
    return fit_wheel, fit_options


def _print_bands(results, outputs):
    """Per slip and output: nominal, then mean +- std of each method."""
    head = ["slip"] + [f"{o} {b.method}" for o in outputs for b in results]
    print("  ".join(f"{h:>24}" if k else f"{h:>6}" for k, h in enumerate(head)))
    for k, slip in enumerate(results[0].slips):
        cells = [f"{slip:6.3f}"]
        for o in outputs:
            for b in results:
                cells.append(f"{b.mean[o][k]:>12.5g} +- {b.std[o][k]:<9.3g}")
        print("  ".join(cells))
    for b in results:
        if b.method == "monte-carlo":
            print(f"\nMonte Carlo: {b.draws} draws (seed {b.seed}) of {', '.join(b.names)}; converged draws per "
                  f"slip {int(b.converged.min())}-{int(b.converged.max())}")


def run(args):
    with shared.reported(ValueError, ImportError):
        return _run(args)


__all__ = ["read_fit", "read_fit_report"]
