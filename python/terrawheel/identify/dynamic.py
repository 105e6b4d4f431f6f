# SPDX-License-Identifier: MIT
"""The dynamic plate loading test -> lam, kappa of the velocity factor (eq. 17).

Loading curves at several loading speeds V: p = F(V) (kc1/b + kphi1) z^n1 with
F(V) = (1 + lam V^kappa) / (1 + lam V0^kappa), the quasi-static constants kc1, kphi1, n1 and V0 taken from the
quasi-static test. Their covariance is propagated into that of lam and kappa.
"""

import numpy as np

from .. import laws
from .._core import Terrain
from .errors import IdentificationError
from .fit import FitResult, Parameter, solve
from .plate import PlateFit
from .table import distinct, load

NAMES = ("lam", "kappa")
QUASI_STATIC = ("kc1", "kphi1", "n1")


class DynamicFit(FitResult):
    """`FitResult` of the dynamic plate test. ``extras``: ``v0`` [m/s]; ``rate_speed_min``, ``rate_speed_max``
    [m/s], the range of loading speeds tested; ``quasi_static`` (kc1, kphi1, n1 used); ``cross_covariance``
    (2 x 3: lam, kappa against kc1, kphi1, n1; zeros without a quasi-static covariance)."""

    @property
    def rate_speed_min(self):
        """float: the lowest loading speed tested [m/s]."""
        return self.extras["rate_speed_min"]

    @property
    def rate_speed_max(self):
        """float: the highest loading speed tested [m/s]."""
        return self.extras["rate_speed_max"]

    def predict(self, z, b, v):
        """The fitted law: the pressure at sinkage z on a plate of width b loaded at speed v [m, m, m/s] -> [Pa].

        Returns
        -------
        numpy.ndarray
        """
        q = self.extras["quasi_static"]
        k = laws.size_effect(kc=q["kc1"], kphi=q["kphi1"], b=b)
        f = laws.velocity_factor(v=v, lam=self["lam"], kappa=self["kappa"], v0=self.extras["v0"])
        return laws.loading_pressure(z=z, k=k, n=q["n1"], factor=f)

    def _draw(self, data, residuals):
        t = self.table
        z, p = t.columns["sinkage"], t.columns["pressure"]
        b, v = t.columns["plate_width"], t.columns["loading_speed"]
        speeds = distinct(v)
        for rows in t.curves:
            k = int(np.argmin([abs(s - v[rows[0]]) for s in speeds]))
            colour = f"C{k % 10}"
            data.plot(z[rows] * 100, p[rows] / 1e3, "o", ms=3, color=colour,
                      label=f"V = {v[rows[0]] * 100:g} cm/s, b = {b[rows[0]] * 100:g} cm")
            dense = np.linspace(0.0, z[rows].max(), 100)
            data.plot(dense * 100, self.predict(dense, b[rows[0]], v[rows[0]]) / 1e3, "-", color=colour, lw=1)
            residuals.plot(z[rows] * 100, self.residuals[rows] / 1e3, "o", ms=3, color=colour)
        data.set_ylabel("pressure p [kPa]")
        data.set_title("Dynamic plate loading")
        residuals.set_xlabel("sinkage z [cm]")
        residuals.set_ylabel("residual [kPa]")


def _quasi_static(quasi_static, covariance, v0):
    """(kc1, kphi1, n1) values, their covariance (or None) and V0 from a PlateFit, a Terrain or a mapping."""
    if isinstance(quasi_static, PlateFit):
        if covariance is not None:
            raise IdentificationError("dynamic: covariance is taken from the PlateFit; do not give it as well")
        index = [quasi_static.names.index(n) for n in QUASI_STATIC]
        values = quasi_static.values[index]
        covariance = quasi_static.covariance[np.ix_(index, index)]
        v0 = quasi_static.extras["v0"] if v0 is None else v0
    else:
        mapping = quasi_static.to_dict() if isinstance(quasi_static, Terrain) else dict(quasi_static)
        missing = [n for n in QUASI_STATIC if n not in mapping]
        if missing:
            raise IdentificationError(f"dynamic: the quasi-static constants lack {', '.join(missing)}")
        values = np.array([float(mapping[n]) for n in QUASI_STATIC])
        v0 = mapping.get("v0") if v0 is None else v0
        if covariance is not None:
            covariance = np.asarray(covariance, dtype=float)
            if covariance.shape != (3, 3) or not np.all(np.isfinite(covariance)):
                raise IdentificationError(f"dynamic: covariance must be a finite 3 x 3 matrix of kc1, kphi1, n1 "
                                          f"(got shape {covariance.shape})")
    if v0 is None or not (np.isfinite(v0) and v0 > 0):
        raise IdentificationError(f"dynamic: V0 = {v0!r} is invalid: the quasi-static loading speed must be "
                                  f"finite and > 0 [m/s]")
    return values, covariance, float(v0)


def fit_dynamic(data=None, *, quasi_static, covariance=None, v0=None, sinkage=None, pressure=None,
                plate_width=None, loading_speed=None, curve=None):
    """Fit the dynamic plate loading test: lam, kappa.

    Parameters
    ----------
    data : str, os.PathLike, pandas.DataFrame, Mapping, or a list of them, optional
        CSV files or tables with ``sinkage [unit]``, ``pressure [unit]``, ``loading speed [unit]`` and
        ``plate width [unit]`` (columns or file constants), optionally ``curve``. Each curve is one loading at one
        speed, its sinkage never falling.
    quasi_static : PlateFit, Terrain or Mapping
        kc1, kphi1, n1 (and V0) of the quasi-static test, in SI; a PlateFit brings its covariance.
    covariance : array_like, optional
        3 x 3 covariance of kc1, kphi1, n1 when `quasi_static` is not a PlateFit (otherwise they count as exact).
    v0 : float, optional
        V0 [m/s], if `quasi_static` does not carry it.
    sinkage, pressure, plate_width, loading_speed, curve : array_like or float, optional
        Without `data`: the columns in SI. With `data`: one SI value for sources without that column.

    Returns
    -------
    DynamicFit
        lam [(m/s)^-kappa] and kappa, with the quasi-static covariance propagated; ``rate_speed_min``,
        ``rate_speed_max``.

    Raises
    ------
    IdentificationError
        For a single loading speed (lam and kappa cannot be separated), a falling sinkage, too few points, and
        bad data.
    """
    q, q_cov, v0 = _quasi_static(quasi_static, covariance, v0)
    table = load(data, ("sinkage", "pressure", "plate_width", "loading_speed"),
                 per_curve=("plate_width", "loading_speed"), optional=("curve",), test="dynamic",
                 sinkage=sinkage, pressure=pressure, plate_width=plate_width, loading_speed=loading_speed, curve=curve)
    z, p = table.columns["sinkage"], table.columns["pressure"]
    b, v = table.columns["plate_width"], table.columns["loading_speed"]
    for rows in table.curves:
        fall = np.flatnonzero(np.diff(z[rows]) < 0)
        if fall.size:
            raise IdentificationError(f"dynamic: non-monotone loading branch: the sinkage falls at "
                                      f"{table.where(rows[fall[0] + 1])}; each curve of the dynamic test is one "
                                      f"loading (give each its own curve label)")
    speeds = [s for s in distinct(v) if abs(s - v0) > 1e-6 * v0]
    if len(speeds) < 2:
        found = ", ".join(f"{s * 100:g} cm/s" for s in distinct(v))
        raise IdentificationError(
            f"dynamic: a single loading speed other than V0 = {v0 * 100:g} cm/s ({found}): lam and kappa cannot be "
            f"separated; the velocity factor needs curves at at least 2 loading speeds")

    # Starting values: the ratio F of each curve to the quasi-static law, then ln(F - 1) ~ ln lam + kappa ln V
    base = laws.loading_pressure(z=z, k=laws.size_effect(kc=q[0], kphi=q[1], b=b), n=q[2])
    ratios = {}
    for rows in table.curves:
        keep = rows[base[rows] > 0.2 * base[rows].max()]
        if keep.size:
            ratios.setdefault(float(v[rows[0]]), []).append(float(np.median(p[keep] / base[keep])))
    rising = [(s, np.mean(f) - 1.0) for s, f in ratios.items() if np.mean(f) > 1.0 and s > v0]
    if len(rising) >= 2:
        slope, intercept = np.polyfit(np.log([s for s, _ in rising]), np.log([f for _, f in rising]), 1)
        kappa0, lam0 = float(np.clip(slope, 0.1, 2.9)), float(np.exp(intercept))
    else:
        kappa0 = 1.0
        lam0 = max(float(np.mean([f for _, f in rising])) / max(speeds) if rising else 1.0, 1e-6)
    parameters = [Parameter("lam", lam0, lam0, 0.0, np.inf), Parameter("kappa", kappa0, 1.0, 0.0, 3.0)]

    def residual(x, f):
        k = laws.size_effect(kc=f[0], kphi=f[1], b=b)
        factor = laws.velocity_factor(v=v, lam=x[0], kappa=x[1], v0=v0)
        return p - laws.loading_pressure(z=z, k=k, n=f[2], factor=factor)

    s = solve(residual, parameters, "dynamic", fixed=q, fixed_covariance=q_cov)
    cross = s.cross_covariance if s.cross_covariance is not None else np.zeros((2, 3))
    return DynamicFit(
        test="dynamic", names=NAMES, values=s.values, covariance=s.covariance, residuals=s.residuals, dof=s.dof,
        quantity=("pressure", "Pa"), table=table, at_bound=s.at_bound,
        extras={
            "v0": v0,
            "rate_speed_min": float(min(distinct(v))),
            "rate_speed_max": float(max(distinct(v))),
            "quasi_static": dict(zip(QUASI_STATIC, map(float, q))),
            "quasi_static_covariance": None if q_cov is None else np.asarray(q_cov).tolist(),
            "cross_covariance": cross.tolist(),
        })


__all__ = ["DynamicFit", "NAMES", "fit_dynamic"]
