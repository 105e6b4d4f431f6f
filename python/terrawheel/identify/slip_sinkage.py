# SPDX-License-Identifier: MIT
"""The slip-sinkage test -> c0, c1, c2 (eq. 23).

Sinkage against slip displacement at several plate pressures p: s = c0 p^c1 j^c2, in SI (s in m from p in Pa and j
in m: c0 in m Pa^-c1 m^-c2; `terrawheel.units.c0_to_paper` gives the paper's value for s in cm, p in kPa, j in cm).
The sinkage is the one caused by slip, measured from the static sinkage under the pressure.
"""

import numpy as np

from .. import laws
from .errors import IdentificationError
from .fit import FitResult, Parameter, record_sigma, solve
from .table import distinct, load

NAMES = ("c0", "c1", "c2")
#: A negative slip-sinkage reading no deeper than this fraction of the largest reading is a measurement of a
#: sinkage near zero (its error reaching below the surface), fitted like any other; a deeper one is refused.
NEAR_ZERO = 0.05


class SlipSinkageFit(FitResult):
    """`FitResult` of the slip-sinkage test."""

    def predict(self, j, p):
        """The fitted law: slip sinkage after the slip displacement j under the pressure p [m, Pa] -> [m].

        Returns
        -------
        numpy.ndarray
        """
        c = self.constants
        return laws.slip_sinkage(j=j, p=p, c0=c["c0"], c1=c["c1"], c2=c["c2"])

    def _draw(self, data, residuals):
        t = self.table
        self._draw_curves(data, residuals, t.columns["displacement"], t.columns["sinkage"], t.columns["pressure"],
                          1e3, lambda p: f"p = {p / 1e3:g} kPa")
        data.set_ylabel("slip sinkage s [mm]")
        data.set_title("Slip sinkage (eq. 23)")
        residuals.set_xlabel("slip displacement j [cm]")
        residuals.set_ylabel("residual [mm]")


def fit_slip_sinkage(data=None, *, displacement=None, sinkage=None, pressure=None, curve=None,
                     error_model="constant"):
    """Fit the slip-sinkage test: c0, c1, c2.

    Parameters
    ----------
    data : str, os.PathLike, pandas.DataFrame, Mapping, or a list of them, optional
        CSV files or tables with ``displacement [unit]`` (the slip displacement), ``sinkage [unit]`` (the slip
        sinkage) and ``pressure [unit]`` (a column or a file constant), optionally ``curve`` and
        ``sigma sinkage [unit]`` (each record's standard deviation, up to a common factor). Readings near zero
        may be slightly negative (down to `NEAR_ZERO` of the largest): they are measurements.
    displacement, sinkage, pressure, curve : array_like or float, optional
        Without `data`: the columns in SI (m, m, Pa). With `data`: one SI value for sources without that column.
    error_model : {"constant", "proportional"}, default "constant"
        Errors of one standard deviation, or proportional to the reading (`terrawheel.identify.fit.record_sigma`).

    Returns
    -------
    SlipSinkageFit
        c0 [m Pa^-c1 m^-c2], c1, c2 [-].

    Raises
    ------
    IdentificationError
        For a single pressure (c0 and c1 cannot be separated), a pressure that is not > 0, too few points, and
        bad data.
    """
    table = load(data, ("displacement", "sinkage", "pressure"), per_curve=("pressure",),
                 optional=("curve", "sigma_sinkage"), test="slip-sinkage", signed=("sinkage",),
                 displacement=displacement, sinkage=sinkage, pressure=pressure, curve=curve)
    j, s, p = table.columns["displacement"], table.columns["sinkage"], table.columns["pressure"]
    bad = np.flatnonzero(s < -NEAR_ZERO * max(float(s.max()), 0.0))
    if bad.size:
        raise IdentificationError(f"slip-sinkage: {table.where(bad[0])}: negative sinkage: sinkage = "
                                  f"{s[bad[0]]:g} m, deeper below zero than {NEAR_ZERO:.0%} of the largest reading "
                                  f"({s.max():g} m): not a reading near zero (check the sign and the zero of the "
                                  f"gauge)")
    sigma = record_sigma(table, "sinkage", error_model, "slip-sinkage")
    bad = np.flatnonzero(p <= 0)
    if bad.size:
        raise IdentificationError(f"slip-sinkage: {table.where(bad[0])}: pressure = {p[bad[0]]:g} Pa (the plate "
                                  f"pressure must be > 0)")
    pressures = distinct(p)
    if len(pressures) < 2:
        raise IdentificationError(f"slip-sinkage: a single pressure ({pressures[0] / 1e3:g} kPa): c0 and c1 cannot "
                                  f"be separated; the law c0 p^c1 j^c2 needs at least 2 pressures")

    # Starting values: linear least squares of ln s = ln c0 + c1 ln p + c2 ln j
    keep = (j > 0) & (s > 0.05 * s.max())
    design = np.column_stack([np.ones(keep.sum()), np.log(p[keep]), np.log(j[keep])])
    (ln_c0, c1, c2), *_ = np.linalg.lstsq(design, np.log(s[keep]), rcond=None)
    c1, c2 = float(np.clip(c1, 0.05, 4.9)), float(np.clip(c2, 0.05, 4.9))
    c0 = float(np.exp(np.mean(np.log(s[keep]) - c1 * np.log(p[keep]) - c2 * np.log(j[keep]))))
    parameters = [Parameter("c0", c0, c0, 0.0, np.inf), Parameter("c1", c1, 1.0, 0.0, 5.0),
                  Parameter("c2", c2, 1.0, 0.0, 5.0)]

    def residual(x, _):
        return s - laws.slip_sinkage(j=j, p=p, c0=x[0], c1=x[1], c2=x[2])

    fit = solve(residual, parameters, "slip-sinkage", sigma=sigma)
    return SlipSinkageFit(test="slip-sinkage", names=NAMES, values=fit.values, covariance=fit.covariance,
                          residuals=fit.residuals, dof=fit.dof, quantity=("sinkage", "m"), table=table,
                          at_bound=fit.at_bound, extras={"pressures": pressures, "error_model": error_model})


__all__ = ["NAMES", "SlipSinkageFit", "fit_slip_sinkage"]
