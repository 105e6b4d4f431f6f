# SPDX-License-Identifier: MIT
"""``terrawheel fit``: terrain constants from plate-test CSV files, into a terrain file and a report.

    terrawheel fit plate loading.csv dynamic dynamic.csv traction shear.csv slip-sinkage slip.csv -o soil.toml
    terrawheel fit traction shear.csv --base muro1993.toml -o soil.toml --report report/

Each test name is followed by its CSV files (units in the header, docs/identification.md). With all four tests
the terrain file is complete; otherwise the fitted constants are merged into ``--base``. Exit status: 0 when the
terrain file was written, 2 for bad arguments or data that cannot determine the constants.
"""

from ..identify import IdentificationError
from ..identify.table import parse_quantity
from . import args as shared

#: Test name -> the keyword of `assemble_terrain`.
TESTS = {"plate": "plate", "dynamic": "dynamic", "traction": "traction", "slip-sinkage": "slip_sinkage"}


def register(subparsers):
    parser = subparsers.add_parser(
        "fit", help="terrain constants from plate-test CSV files, into a terrain file",
        description="Fit the plate tests (docs/identification.md) and write a terrain file: complete with all four "
                    "tests, else merged into --base.")
    parser.add_argument("items", nargs="+", metavar="TEST FILE",
                        help=f"a test ({', '.join(TESTS)}) followed by its CSV files; several tests may follow")
    parser.add_argument("-o", "--output", required=True, metavar="FILE", help="the terrain file to write (TOML, SI)")
    parser.add_argument("--base", metavar="FILE",
                        help="terrain file whose constants the fits replace (needed unless all four tests are given)")
    parser.add_argument("--v0", metavar="SPEED",
                        help="quasi-static loading speed of the plate test with its unit, e.g. '0.035 cm/s' (if the "
                             "plate data do not give it)")
    parser.add_argument("--error-model", choices=("constant", "proportional"), default="constant",
                        help="errors of the measured quantity of the plate, traction and slip-sinkage tests: of "
                             "one standard deviation (default), or proportional to the reading; a 'sigma "
                             "<quantity>' column gives each record its own")
    parser.add_argument("--report", metavar="DIR", help="write report.md, a figure per test and fit.json into DIR")
    parser.add_argument("--level", type=float, default=0.95, metavar="P",
                        help="confidence level of the intervals (default 0.95)")


def _groups(items):
    """{test: [files]} from 'TEST FILE... TEST FILE...'."""
    if items[0] not in TESTS:
        raise IdentificationError(f"expected a test ({', '.join(TESTS)}) before the files, got {items[0]!r}")
    groups, test = {}, None
    for item in items:
        if item in TESTS:
            test = item
            groups.setdefault(test, [])
        else:
            groups[test].append(item)
    empty = [test for test, files in groups.items() if not files]
    if empty:
        raise IdentificationError(f"{empty[0]}: no data files")
    return groups


def _fit(args):
    """Fit the tests of the arguments, write the terrain file; return the TerrainFit."""
    from ..identify import assemble_terrain, fit_dynamic, fit_plate, fit_slip_sinkage, fit_traction
    from ..params import load_terrain

    if not 0.0 < args.level < 1.0:
        raise IdentificationError(f"--level = {args.level:g} is invalid: must be in (0, 1)")
    groups = _groups(args.items)
    fits = {}
    if "plate" in groups:
        v0 = parse_quantity(args.v0, "loading_speed") if args.v0 else None
        fits["plate"] = fit_plate(groups["plate"], v0=v0, error_model=args.error_model)
    if "dynamic" in groups:
        if "plate" in fits:
            quasi_static = fits["plate"]
        elif args.base:
            quasi_static = load_terrain(args.base)
        else:
            raise IdentificationError("dynamic: needs the quasi-static constants kc1, kphi1, n1 and V0: give the "
                                      "plate test too, or --base")
        fits["dynamic"] = fit_dynamic(groups["dynamic"], quasi_static=quasi_static)
    if "traction" in groups:
        fits["traction"] = fit_traction(groups["traction"], error_model=args.error_model)
    if "slip-sinkage" in groups:
        fits["slip-sinkage"] = fit_slip_sinkage(groups["slip-sinkage"], error_model=args.error_model)
    terrain_fit = assemble_terrain(**{TESTS[test]: fit for test, fit in fits.items()}, base=args.base)
    terrain_fit.write(args.output, level=args.level)
    return terrain_fit


def run(args):
    """Fit, write the terrain file and the report, and print the constants.

    Returns
    -------
    int
        0 when the terrain file was written (bad arguments, files or data raise `UsageError`).
    """
    from ..identify.report import constants_table, write_report

    with shared.reported(IdentificationError, ImportError):
        terrain_fit = _fit(args)
        report = write_report(args.report, terrain_fit, args.level) if args.report else None
    for test, fit in terrain_fit.fits.items():
        print(f"## {test} test\n\n{constants_table(fit, args.level)}\n")
    print(f"wrote {args.output}" + (f" (merged into {terrain_fit.base})" if terrain_fit.base else "")
          + (f" and {report}" if report else ""))
    return 0
