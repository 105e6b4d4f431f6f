# SPDX-License-Identifier: MIT
"""The plate traction test -> ca, tan_phi, a (Janosi-Hanamoto, eq. 19).

Shear stress against shear displacement at several normal stresses sigma: tau = (ca + sigma tan_phi)(1 - exp(-a j)).
The adhesion of a cohesionless soil lies on its physical zero: the fit then holds ca = 0 (``at_bound``).
"""

import numpy as np

from .. import laws
from .errors import IdentificationError
from .fit import FitResult, Parameter, record_sigma, solve
from .table import distinct, load

NAMES = ("ca", "tan_phi", "a")


class TractionFit(FitResult):
    """`FitResult` of the plate traction test."""

    def predict(self, j, sigma):
        """The fitted law: shear stress at displacement j under the normal stress sigma [m, Pa] -> [Pa].

        Returns
        -------
        numpy.ndarray
        """
        c = self.constants
        return laws.shear_stress(j=j, sigma=sigma, ca=c["ca"], tan_phi=c["tan_phi"], a=c["a"])

    def _draw(self, data, residuals):
        t = self.table
        self._draw_curves(data, residuals, t.columns["displacement"], t.columns["shear_stress"],
                          t.columns["normal_stress"], 1e-3, lambda sigma: f"sigma = {sigma / 1e3:g} kPa")
        data.set_ylabel("shear stress tau [kPa]")
        data.set_title("Plate traction (Janosi-Hanamoto, eq. 19)")
        residuals.set_xlabel("shear displacement j [cm]")
        residuals.set_ylabel("residual [kPa]")


def fit_traction(data=None, *, displacement=None, shear_stress=None, normal_stress=None, curve=None,
                 error_model="constant"):
    """Fit the plate traction test: ca, tan_phi, a.

    Parameters
    ----------
    data : str, os.PathLike, pandas.DataFrame, Mapping, or a list of them, optional
        CSV files or tables with ``displacement [unit]``, ``shear stress [unit]`` and ``normal stress [unit]``
        (a column or a file constant), optionally ``curve`` and ``sigma shear stress [unit]`` (each record's
        standard deviation, up to a common factor).
    displacement, shear_stress, normal_stress, curve : array_like or float, optional
        Without `data`: the columns in SI (m, Pa, Pa). With `data`: one SI value for sources without that column.
    error_model : {"constant", "proportional"}, default "constant"
        Errors of one standard deviation, or proportional to the reading (`terrawheel.identify.fit.record_sigma`).

    Returns
    -------
    TractionFit
        ca [Pa], tan_phi [-], a [1/m].

    Raises
    ------
    IdentificationError
        For a single normal stress (ca and tan_phi cannot be separated), too few points, and bad data.
    """
    table = load(data, ("displacement", "shear_stress", "normal_stress"), per_curve=("normal_stress",),
                 optional=("curve", "sigma_shear_stress"), test="traction", displacement=displacement,
                 shear_stress=shear_stress, normal_stress=normal_stress, curve=curve)
    weights = record_sigma(table, "shear_stress", error_model, "traction")
    j, tau, sigma = table.columns["displacement"], table.columns["shear_stress"], table.columns["normal_stress"]
    stresses = distinct(sigma)
    if len(stresses) < 2:
        raise IdentificationError(f"traction: a single normal stress ({stresses[0] / 1e3:g} kPa): ca and tan_phi "
                                  f"cannot be separated; the strength ca + sigma tan_phi needs at least 2 normal "
                                  f"stresses")

    # Starting values: the strength of each curve (its largest shear stress) against sigma; a from the
    # displacement at which each curve reaches 1 - 1/e of its strength
    strength, scales = [], []
    for rows in table.curves:
        top = float(tau[rows].max())
        strength.append((float(sigma[rows[0]]), top))
        reached = j[rows][tau[rows] >= (1.0 - np.exp(-1.0)) * top]
        if reached.size and reached.min() > 0:
            scales.append(float(reached.min()))
    tan_phi0, ca0 = np.polyfit([s for s, _ in strength], [t for _, t in strength], 1)
    tau_scale = float(np.max(np.abs(tau)))
    a0 = 1.0 / float(np.median(scales)) if scales else 1.0 / float(np.median(j[j > 0]))
    parameters = [
        Parameter("ca", max(ca0, 1e-3 * tau_scale), tau_scale, 0.0, np.inf, may_vanish=True),
        Parameter("tan_phi", float(np.clip(tan_phi0, 0.05, 4.9)), 1.0, 0.0, 5.0),
        Parameter("a", a0, a0, 0.0, np.inf),
    ]

    def residual(x, _):
        return tau - laws.shear_stress(j=j, sigma=sigma, ca=x[0], tan_phi=x[1], a=x[2])

    s = solve(residual, parameters, "traction", sigma=weights)
    return TractionFit(test="traction", names=NAMES, values=s.values, covariance=s.covariance,
                       residuals=s.residuals, dof=s.dof, quantity=("shear stress", "Pa"), table=table,
                       at_bound=s.at_bound, extras={"normal_stresses": stresses, "error_model": error_model})


__all__ = ["NAMES", "TractionFit", "fit_traction"]
