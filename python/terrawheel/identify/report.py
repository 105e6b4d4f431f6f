# SPDX-License-Identifier: MIT
"""Reports of fits: a Markdown table per test, figures, and the joint covariance as JSON."""

import json
import os

from .. import units as _units
from .._core import Terrain, __version__

#: Constant -> its value in the paper's units, from its SI value and the other constants of the fit.
_TO_PAPER = {
    "kc1": lambda v, c: _units.kc_to_paper(v, c["n1"]),
    "kphi1": lambda v, c: _units.kphi_to_paper(v, c["n1"]),
    "kc2": lambda v, c: _units.kc_to_paper(v, c["n2"]),
    "kphi2": lambda v, c: _units.kphi_to_paper(v, c["n2"]),
    "lam": lambda v, c: _units.lam_to_paper(v, c["kappa"]),
    "ca": lambda v, c: v / _units.kPa,
    "a": lambda v, c: v * _units.cm,
    "c0": lambda v, c: _units.c0_to_paper(v, c["c1"], c["c2"]),
}


def constants_table(fit, level=0.95):
    """Markdown: the fit quality, then one row per constant (SI value, standard error, interval, the value in
    the paper's units), then the correlation matrix.

    Parameters
    ----------
    fit : FitResult
    level : float, default 0.95

    Returns
    -------
    str
    """
    name, unit = fit.quantity
    intervals, se, values = fit.intervals(level), fit.standard_errors, fit.constants
    lines = [f"{fit.residuals.size} points, {fit.dof} degrees of freedom, residual standard deviation "
             f"{fit.residual_std:.4g} {unit} ({name}); data: {', '.join(fit.table.sources)}", "",
             f"| constant | value (SI) | SI unit | standard error | {level:.0%} interval | paper's units |",
             "|---|---|---|---|---|---|"]
    for n in fit.names:
        lo, hi = intervals[n]
        paper = _TO_PAPER[n](values[n], values) if n in _TO_PAPER else values[n]
        note = " (held at 0 by the data)" if n in fit.at_bound else ""
        lines.append(f"| {n} | {values[n]:.6g}{note} | {Terrain.units[n]} | {se[n]:.3g} | [{lo:.6g}, {hi:.6g}] | "
                     f"{float(paper):.6g} {Terrain.paper_units[n]} |")
    lines += ["", "Correlation:", "", "| | " + " | ".join(fit.names) + " |", "|---" * (len(fit.names) + 1) + "|"]
    for n, row in zip(fit.names, fit.correlation):
        lines.append(f"| {n} | " + " | ".join("-" if c != c else f"{c:+.3f}" for c in row) + " |")
    return "\n".join(lines)


def write_report(directory, terrain_fit, level=0.95, dpi=90):
    """Write ``report.md``, one figure per test (``<test>.png``) and ``fit.json`` (the joint covariance).

    Parameters
    ----------
    directory : str or os.PathLike
        Created if missing.
    terrain_fit : TerrainFit
    level : float, default 0.95
    dpi : int, default 90

    Returns
    -------
    str
        The path of ``report.md``.
    """
    directory = os.fspath(directory)
    os.makedirs(directory, exist_ok=True)
    lines = ["# Terrain constants from plate tests", ""] + [f"- {line.strip()}" for line in
                                                             terrain_fit.provenance(level) if not line.startswith("  ")]
    for test, fit in terrain_fit.fits.items():
        image = f"{test}.png"
        fit.figure().savefig(os.path.join(directory, image), dpi=dpi)
        lines += ["", f"## {test} test", "", constants_table(fit, level), "", f"![{test} test]({image})"]
    lines += ["", "The joint covariance of the terrain's constants (SI, rows in the order of `Terrain.fields`) is "
                  "in `fit.json`."]
    with open(os.path.join(directory, "fit.json"), "w", encoding="utf-8") as stream:
        json.dump({"terrawheel": __version__, **terrain_fit.to_dict()}, stream, indent=1, allow_nan=False)
        stream.write("\n")
    path = os.path.join(directory, "report.md")
    with open(path, "w", encoding="utf-8") as stream:
        stream.write("\n".join(lines) + "\n")
    return path


__all__ = ["constants_table", "write_report"]
