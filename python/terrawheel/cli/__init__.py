# SPDX-License-Identifier: MIT
"""The ``terrawheel`` command: sweeps over slip and single solves, for the paper's case or parameter files, the
glossary of the outputs, the validation against the paper, and the identification of terrain constants from plate
tests and wheel tests with their uncertainty bands. One module per subcommand, each with ``register(subparsers)``
and ``run(args)``; `args` holds the arguments they share.

Exit status: 0 when the command ran and found an equilibrium (a sweep: at least one point converged), 1 when a
single solve or every point of a sweep found none, 2 for bad arguments, files or data.
"""

import argparse
import os
import sys

from .. import __version__
from ..params import ParameterFileError
from . import calibrate, fields, fit, solve, sweep, uncertainty, validate
from .args import UsageError
from .fields import glossary_markdown
from .sweep import TABLE_COLUMNS

#: The subcommands in the order of ``terrawheel --help``.
COMMANDS = {"sweep": sweep, "solve": solve, "fields": fields, "validate": validate, "fit": fit,
            "calibrate": calibrate, "uncertainty": uncertainty}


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
    subparsers = parser.add_subparsers(dest="command", metavar="COMMAND", required=True)
    for module in COMMANDS.values():
        module.register(subparsers)
    return parser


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
        point of a sweep found none, 2 for bad arguments, files or data.
    """
    parser = build_parser()
    try:
        args = parser.parse_args(argv)
    except SystemExit as exit_:  # argparse has printed its message (or --help / --version)
        return int(exit_.code or 0)
    try:
        return COMMANDS[args.command].run(args)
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


__all__ = ["TABLE_COLUMNS", "UsageError", "build_parser", "glossary_markdown", "main"]
