# SPDX-License-Identifier: MIT
"""A terrain from the fits of the plate tests: all four, or some merged into a base terrain.

The joint covariance over the fields of `Terrain` holds each fit's covariance and, when the dynamic fit used the
plate fit of the same terrain, the covariance of lam and kappa with kc1, kphi1 and n1; constants taken from a base
terrain count as exact (zero rows).
"""

import datetime
import math
import os
from dataclasses import dataclass, field
from typing import Dict, Optional

import numpy as np

from .._core import Terrain
from ..params import load_terrain, save_parameters
from .dynamic import QUASI_STATIC, DynamicFit
from .errors import IdentificationError
from .fit import FitResult
from .plate import PlateFit
from .slip_sinkage import SlipSinkageFit
from .traction import TractionFit

#: The tests, in the order of the paper, with the type of their fit.
TESTS = {"plate": PlateFit, "dynamic": DynamicFit, "traction": TractionFit, "slip-sinkage": SlipSinkageFit}


@dataclass
class TerrainFit:
    """A terrain with the fits it was made from.

    Attributes
    ----------
    terrain : Terrain
        In SI, with the range of loading speeds of the dynamic test (``rate_speed_min``, ``rate_speed_max``; those
        of the base terrain without a dynamic fit).
    covariance : numpy.ndarray
        Joint covariance over `Terrain.fields` (SI); zero rows for constants not fitted.
    fits : dict of str to FitResult
        Test -> its fit.
    base : str or None
        The base terrain the fits were merged into (a file name, or ``"Terrain"``).
    date : str
        ISO date of the assembly.
    """

    terrain: Terrain
    covariance: np.ndarray
    fits: Dict[str, FitResult]
    base: Optional[str] = None
    date: str = field(default_factory=lambda: datetime.date.today().isoformat())

    @property
    def names(self):
        """tuple of str: the rows of `covariance`, `Terrain.fields`."""
        return tuple(Terrain.fields)

    @property
    def fitted(self):
        """tuple of str: the constants that come from a fit."""
        return tuple(n for fit in self.fits.values() for n in fit.names)

    @property
    def standard_errors(self):
        """dict of str to float: name -> standard error (0 for constants not fitted)."""
        return {n: float(math.sqrt(max(v, 0.0))) for n, v in zip(self.names, np.diag(self.covariance))}

    def provenance(self, level=0.95):
        """Lines of the provenance note: date, base, and per test its data files, fit quality and constants.

        Returns
        -------
        list of str
        """
        lines = [f"fitted by terrawheel.identify on {self.date} (docs/identification.md)"]
        if self.base:
            lines.append(f"base terrain: {self.base} (the constants no test below gives are taken from it)")
        for test, fit in self.fits.items():
            unit = fit.quantity[1]
            lines.append(f"{test} test: {', '.join(fit.table.sources)}: {fit.residuals.size} points, {fit.dof} dof, "
                         f"residual std {fit.residual_std:.4g} {unit}"
                         + ("; loading speeds {:.4g}-{:.4g} m/s".format(fit.rate_speed_min, fit.rate_speed_max)
                            if test == "dynamic" else ""))
            intervals, se = fit.intervals(level), fit.standard_errors
            for name in fit.names:
                lo, hi = intervals[name]
                held = " (held at its physical zero by the data)" if name in fit.at_bound else ""
                lines.append(f"  {name} = {fit[name]:.6g} +- {se[name]:.3g} [{Terrain.units[name]}], "
                             f"{level:.0%} interval [{lo:.6g}, {hi:.6g}]{held}")
        return lines

    def write(self, path, level=0.95):
        """Write the terrain file: SI units, the provenance note as comments.

        Parameters
        ----------
        path : str or os.PathLike
        level : float, default 0.95
            Level of the intervals in the note.
        """
        save_parameters(path, terrain=self.terrain, units="si", notes=self.provenance(level))

    def to_dict(self):
        """Plain data (JSON-serialisable): the terrain, the joint covariance and each fit's `FitResult.to_dict`.

        Returns
        -------
        dict
        """
        return {
            "date": self.date,
            "base": self.base,
            "names": list(self.names),
            "values": [None if math.isnan(getattr(self.terrain, n)) else float(getattr(self.terrain, n))
                       for n in self.names],  # None: an unknown rate-law speed
            "covariance": self.covariance.tolist(),
            "fitted": list(self.fitted),
            "fits": {test: fit.to_dict() for test, fit in self.fits.items()},
        }


def _base(base):
    """(Terrain, its name) of a base given as a Terrain or a terrain file."""
    if base is None:
        return None, None
    if isinstance(base, Terrain):
        return base, "Terrain"
    return load_terrain(base), os.path.basename(os.fspath(base))


def assemble_terrain(plate=None, dynamic=None, traction=None, slip_sinkage=None, base=None):
    """A terrain from the fits of the plate tests.

    Parameters
    ----------
    plate, dynamic, traction, slip_sinkage : FitResult, optional
        The fits (`fit_plate`, `fit_dynamic`, `fit_traction`, `fit_slip_sinkage`).
    base : Terrain, str or os.PathLike, optional
        A terrain (or terrain file) whose constants the fits replace; without it all four fits are needed.

    Returns
    -------
    TerrainFit

    Raises
    ------
    IdentificationError
        If a test is missing without a base, a fit is of the wrong test, the dynamic fit used another V0 or
        other quasi-static constants than the terrain has, or the constants make no valid terrain.
    ParameterFileError
        If the base file cannot be read.
    """
    given = {"plate": plate, "dynamic": dynamic, "traction": traction, "slip-sinkage": slip_sinkage}
    fits = {test: fit for test, fit in given.items() if fit is not None}
    for test, fit in fits.items():
        if not isinstance(fit, TESTS[test]):
            raise IdentificationError(f"{test}: expected a {TESTS[test].__name__}, got a {type(fit).__name__}")
    terrain, base_name = _base(base)
    missing = [test for test in TESTS if test not in fits]
    if terrain is None and missing:
        raise IdentificationError(f"a complete terrain needs all four tests; missing: {', '.join(missing)} (or give "
                                  f"a base terrain to merge the fitted constants into)")
    values = terrain.to_dict() if terrain is not None else {}
    for fit in fits.values():
        values.update(fit.constants)
    if plate is not None:
        values["v0"] = plate.extras["v0"]
    if dynamic is not None:
        v0 = dynamic.extras["v0"]
        if abs(v0 - values.get("v0", v0)) > 1e-9 * v0:
            raise IdentificationError(f"dynamic: fitted with V0 = {v0:g} m/s, but the terrain's quasi-static test "
                                      f"has V0 = {values['v0']:g} m/s")
        values["v0"] = v0
        values["rate_speed_min"], values["rate_speed_max"] = dynamic.rate_speed_min, dynamic.rate_speed_max
        used = dynamic.extras["quasi_static"]
        for name in QUASI_STATIC:
            if abs(used[name] - values[name]) > 1e-9 * abs(values[name]):
                raise IdentificationError(f"dynamic: fitted with {name} = {used[name]:g}, but the terrain has "
                                          f"{name} = {values[name]:g} (fit the dynamic test with the quasi-static "
                                          f"constants of this terrain)")
    try:
        result = Terrain(**values)
    except ValueError as error:
        raise IdentificationError(f"the fitted constants make no valid terrain: {error}") from None

    names = list(Terrain.fields)
    covariance = np.zeros((len(names), len(names)))
    for fit in fits.values():
        index = [names.index(n) for n in fit.names]
        covariance[np.ix_(index, index)] = fit.covariance
    if plate is not None and dynamic is not None:
        rows, cols = [names.index(n) for n in dynamic.names], [names.index(n) for n in QUASI_STATIC]
        cross = np.asarray(dynamic.extras["cross_covariance"])
        covariance[np.ix_(rows, cols)] = cross
        covariance[np.ix_(cols, rows)] = cross.T
    return TerrainFit(result, covariance, fits, base_name)


__all__ = ["TESTS", "TerrainFit", "assemble_terrain"]
