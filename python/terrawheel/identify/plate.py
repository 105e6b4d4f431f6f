# SPDX-License-Identifier: MIT
"""The quasi-static plate loading/unloading test -> kc1, kphi1, n1, kc2, kphi2, n2 (and V0 as its metadata).

Loading (eq. 17 with the size effect): p = (kc1/b + kphi1) z^n1. Unloading from the turning point (z_m, p_m) of
each curve: p = p_m - (kc2/b + kphi2)(z_m - z)^n2. A curve is loaded to its largest sinkage z_m and may then be
unloaded; the sinkage is taken as exact and the pressure as measured with errors, so p_m of each unloading branch
is estimated with the constants (a nuisance unknown) rather than taken from one noisy reading.
"""

import numpy as np

from .. import laws
from .errors import IdentificationError
from .fit import FitResult, Parameter, record_sigma, solve
from .table import distinct, load

NAMES = ("kc1", "kphi1", "n1", "kc2", "kphi2", "n2")


class PlateFit(FitResult):
    """`FitResult` of the quasi-static plate test. ``extras``: ``v0`` [m/s], ``plate_widths`` [m], and per
    unloading branch its turning sinkage ``turning_sinkage`` [m] and fitted turning pressure
    ``turning_pressure`` [Pa]."""

    def predict(self, z, b, turning=None):
        """The fitted law: loading pressure at sinkage z on a plate of width b, or the unloading pressure from
        ``turning = (z_m, p_m)``.

        Parameters
        ----------
        z, b : float or array_like
            Sinkage and plate width [m].
        turning : tuple of (float, float), optional
            The turning point [m], [Pa]; None for the loading branch.

        Returns
        -------
        numpy.ndarray
            Pressure [Pa].
        """
        c = self.constants
        if turning is None:
            return laws.loading_pressure(z=z, k=laws.size_effect(kc=c["kc1"], kphi=c["kphi1"], b=b), n=c["n1"])
        return laws.unloading_pressure(z=z, z_max=turning[0], p_max=turning[1],
                                       k2=laws.size_effect(kc=c["kc2"], kphi=c["kphi2"], b=b), n2=c["n2"])

    def _draw(self, data, residuals):
        t = self.table
        z, p, b = t.columns["sinkage"], t.columns["pressure"], t.columns["plate_width"]
        colours = {w: f"C{k}" for k, w in enumerate(distinct(b))}
        turning = dict(zip(self.extras["unloading_curves"], zip(self.extras["turning_sinkage"],
                                                                 self.extras["turning_pressure"])))
        labelled = set()
        for c, rows in enumerate(t.curves):
            width = b[rows[0]]
            colour = colours[min(colours, key=lambda w: abs(w - width))]
            label = None if width in labelled else f"b = {width * 100:g} cm"
            labelled.add(width)
            data.plot(z[rows] * 100, p[rows] / 1e3, "o", ms=3, color=colour, label=label)
            top = int(rows[np.argmax(z[rows])])
            dense = np.linspace(0.0, z[top], 100)
            data.plot(dense * 100, self.predict(dense, width) / 1e3, "-", color=colour, lw=1)
            if c in turning:
                zm, pm = turning[c]
                dense = np.linspace(z[rows[rows > top]].min(), zm, 100)
                data.plot(dense * 100, self.predict(dense, width, (zm, pm)) / 1e3, "--", color=colour, lw=1)
            residuals.plot(z[rows] * 100, self.residuals[rows] / 1e3, "o", ms=3, color=colour)
        data.set_ylabel("pressure p [kPa]")
        data.set_title("Plate loading (solid) and unloading (dashed)")
        residuals.set_xlabel("sinkage z [cm]")
        residuals.set_ylabel("residual [kPa]")


def _pooled_power_law(branches):
    """Starting values of y = k_c x^n with one n for all branches: log-log least squares with one intercept per
    branch. branches: list of (x, y) arrays; returns (n, list of k_c)."""
    xs, ys = [], []
    for x, y in branches:
        keep = (x > 0) & (y > 0.05 * y.max())
        xs.append(np.log(x[keep]))
        ys.append(np.log(y[keep]))
    num = sum(float(((x - x.mean()) * (y - y.mean())).sum()) for x, y in zip(xs, ys) if x.size > 1)
    den = sum(float(((x - x.mean()) ** 2).sum()) for x in xs if x.size > 1)
    n = float(np.clip(num / den if den > 0 else 1.0, 0.1, 1.9))
    return n, [float(np.exp((y - n * x).mean())) for x, y in zip(xs, ys)]


def _size_effect_start(widths, moduli):
    """Starting kc, kphi from k = kc/b + kphi over the branches (linear least squares), kept positive."""
    design = np.column_stack([1.0 / np.asarray(widths), np.ones(len(widths))])
    (kc, kphi), *_ = np.linalg.lstsq(design, np.asarray(moduli), rcond=None)
    k_mean, b_mean = float(np.mean(moduli)), float(np.mean(widths))
    return max(kc, 1e-3 * k_mean * b_mean), max(kphi, 1e-3 * k_mean), k_mean, b_mean


def fit_plate(data=None, *, v0=None, sinkage=None, pressure=None, plate_width=None, curve=None,
              turning_sinkage=None, error_model="constant"):
    """Fit the quasi-static plate loading/unloading test: kc1, kphi1, n1, kc2, kphi2, n2.

    Parameters
    ----------
    data : str, os.PathLike, pandas.DataFrame, Mapping, or a list of them, optional
        CSV files or tables with the columns ``sinkage [unit]``, ``pressure [unit]`` and ``plate width [unit]``
        (a column, or a constant of the file: ``# plate width [cm] = 10``), optionally ``curve`` and
        ``loading speed [unit]`` (V0), ``sigma pressure [unit]`` (each record's standard deviation, up to a
        common factor) and ``turning sinkage [unit]`` (per curve: the depth z_m where its unloading began,
        for a curve whose turning point was not read; the curve is then its loading readings below z_m, if
        any, followed by its unloading readings). Rows in the order measured; each curve is loaded to its
        largest sinkage and then, optionally, unloaded.
    v0 : float, optional
        The quasi-static loading speed V0 of the test [m/s], if the data do not give ``loading speed``.
    sinkage, pressure, plate_width, curve, turning_sinkage : array_like or float, optional
        Without `data`: the columns in SI (m, Pa, m). With `data`: `plate_width` (or `turning_sinkage`) may
        give one SI value for sources without that column.
    error_model : {"constant", "proportional"}, default "constant"
        Pressure errors of one standard deviation, or proportional to the reading
        (`terrawheel.identify.fit.record_sigma`).

    Returns
    -------
    PlateFit
        Constants in SI with their covariance; ``extras["v0"]``.

    Raises
    ------
    IdentificationError
        For plates of a single width (kc and kphi cannot be separated), no unloading branch, a non-monotone
        loading branch, reloading after unloading, too few points, a missing V0, and bad data (missing or
        unknown units, NaN, negative sinkage).
    """
    table = load(data, ("sinkage", "pressure", "plate_width"), per_curve=("plate_width", "turning_sinkage"),
                 optional=("curve", "loading_speed", "sigma_pressure", "turning_sinkage"), test="plate",
                 sinkage=sinkage, pressure=pressure, plate_width=plate_width, curve=curve,
                 turning_sinkage=turning_sinkage)
    z, p, b = table.columns["sinkage"], table.columns["pressure"], table.columns["plate_width"]
    turning_given = table.columns.get("turning_sinkage")
    v0 = _loading_speed(table, v0)
    weights = record_sigma(table, "pressure", error_model, "plate")

    loading_rows, unloading = [], []  # unloading: (curve, rows, turning row, turning sinkage)
    for c, rows in enumerate(table.curves):
        z_m = float(turning_given[rows[0]]) if turning_given is not None else None
        if z_m is not None and z[rows].max() > z_m * (1.0 + 1e-9):
            raise IdentificationError(f"plate: {table.where(rows[int(np.argmax(z[rows]))])}: sinkage "
                                      f"{z[rows].max():g} m is deeper than the curve's turning sinkage {z_m:g} m")
        # with a turning depth given, the loading branch is the rising run the curve starts with (maybe none)
        top = int(np.argmax(z[rows])) if z_m is None else _rising_run(z[rows], p[rows])
        up, down = rows[: top + 1], rows[top + 1:]
        fall = np.flatnonzero(np.diff(z[up]) < 0)
        if fall.size:
            raise IdentificationError(
                f"plate: non-monotone loading branch: the sinkage falls at {table.where(up[fall[0] + 1])} before "
                f"its maximum at {table.where(up[-1])}; a curve is one loading to its largest sinkage, then "
                f"unloading (give each loading-unloading cycle its own curve label)")
        rise = np.flatnonzero(np.diff(z[down]) > 0) if down.size else []
        if len(rise):
            raise IdentificationError(
                f"plate: the sinkage rises again at {table.where(down[rise[0] + 1])} after unloading began at "
                f"{table.where(up[-1])}: reloading is not part of the laws (give each loading-unloading cycle its "
                f"own curve label)")
        if z_m is None or up.size > 1:
            if np.count_nonzero(z[up] > 0) < 2:
                raise IdentificationError(f"plate: too few points: the loading branch ending at "
                                          f"{table.where(up[-1])} has fewer than 2 points below the surface")
            loading_rows.append(up)
        elif up.size:
            down = rows  # a single reading before the fall: part of the unloading branch
        if down.size == 1:
            raise IdentificationError(f"plate: too few points: the unloading branch at {table.where(down[0])} has 1 "
                                      f"point; an unloading branch needs at least 2")
        if down.size:
            unloading.append((c, down, int(up[-1]) if up.size and z_m is None else int(down[0]),
                              float(z[up[-1]]) if z_m is None else z_m))
        elif z_m is not None:
            raise IdentificationError(f"plate: the curve of {table.where(rows[0])} has a turning sinkage but no "
                                      f"unloading readings")

    for which, branches, names in (("loading", [r[-1] for r in loading_rows], "kc1 and kphi1"),
                                   ("unloading", [turn for _, _, turn, _ in unloading], "kc2 and kphi2")):
        if not branches:
            raise IdentificationError("plate: no unloading branch: kc2, kphi2 and n2 need curves that are unloaded "
                                      "after loading (the sinkage falls after its maximum), on plates of at least "
                                      "2 widths")
        widths = distinct(b[branches])
        if len(widths) < 2:
            raise IdentificationError(
                f"plate: one plate width ({widths[0] * 100:g} cm) in the {which} branches: {names} cannot be "
                f"separated; the size effect k = kc/b + kphi needs plates of at least 2 widths")

    n1, k1 = _pooled_power_law([(z[r], p[r]) for r in loading_rows])
    kc1, kphi1, k1_mean, b1_mean = _size_effect_start([b[r[0]] for r in loading_rows], k1)
    n2, k2 = _pooled_power_law([(zm - z[r], p[r].max() - p[r]) for _, r, _, zm in unloading])
    kc2, kphi2, k2_mean, b2_mean = _size_effect_start([b[turn] for _, _, turn, _ in unloading], k2)
    p_scale = float(np.max(np.abs(p)))
    parameters = [
        Parameter("kc1", kc1, k1_mean * b1_mean, 0.0, np.inf, may_vanish=True),
        Parameter("kphi1", kphi1, k1_mean, 0.0, np.inf, may_vanish=True),
        Parameter("n1", n1, 1.0, 0.0, 2.0),
        Parameter("kc2", kc2, k2_mean * b2_mean, 0.0, np.inf, may_vanish=True),
        Parameter("kphi2", kphi2, k2_mean, 0.0, np.inf, may_vanish=True),
        Parameter("n2", n2, 1.0, 0.0, 2.0),
    ] + [Parameter(f"p_m{k}", float(max(p[turn], p[r].max())), p_scale) for k, (_, r, turn, _) in
         enumerate(unloading)]

    load_rows = np.concatenate(loading_rows) if loading_rows else np.zeros(0, dtype=int)
    unload_rows = np.concatenate([r for _, r, _, _ in unloading])
    z_max = np.concatenate([np.full(r.size, zm) for _, r, _, zm in unloading])
    branch = np.concatenate([np.full(r.size, k) for k, (_, r, _, _) in enumerate(unloading)])
    order = np.concatenate([load_rows, unload_rows])  # residuals back in row order
    inverse = np.empty_like(order)
    inverse[order] = np.arange(order.size)

    def residual(x, _):
        k1 = laws.size_effect(kc=x[0], kphi=x[1], b=b[load_rows])
        k2 = laws.size_effect(kc=x[3], kphi=x[4], b=b[unload_rows])
        law = np.concatenate([
            laws.loading_pressure(z=z[load_rows], k=k1, n=x[2]),
            laws.unloading_pressure(z=z[unload_rows], z_max=z_max, p_max=x[6 + branch], k2=k2, n2=x[5]),
        ])
        return (p[order] - law)[inverse]

    s = solve(residual, parameters, "plate", sigma=weights)
    return PlateFit(
        test="plate", names=NAMES, values=s.values[:6], covariance=s.covariance[:6, :6], residuals=s.residuals,
        dof=s.dof, quantity=("pressure", "Pa"), table=table, at_bound=s.at_bound,
        extras={
            "v0": v0,
            "plate_widths": distinct(b),
            "unloading_curves": [c for c, _, _, _ in unloading],
            "turning_sinkage": [zm for _, _, _, zm in unloading],
            "error_model": error_model,
            "turning_pressure": [float(v) for v in s.values[6:]],
        })


def _rising_run(z, p):
    """Index of the last row of the loading run a curve starts with: until the sinkage or the pressure falls (0
    if it falls from its first row). Without a reading at the turning point, the first unloading reading may lie
    deeper than the last loading one; its pressure has fallen."""
    fall = np.flatnonzero((np.diff(z) < 0) | (np.diff(p) < 0))
    return int(fall[0]) if fall.size else len(z) - 1


def _loading_speed(table, v0):
    """V0 of the test: the keyword, or the single value of the data's loading speed."""
    speeds = distinct(table.columns["loading_speed"]) if "loading_speed" in table.columns else []
    if len(speeds) > 1:
        raise IdentificationError(f"plate: the quasi-static test has one loading speed V0; the data give "
                                  f"{', '.join(f'{v:g}' for v in speeds)} m/s (curves at other speeds belong to "
                                  f"the dynamic test)")
    if v0 is not None and speeds and abs(v0 - speeds[0]) > 1e-9 * v0:
        raise IdentificationError(f"plate: v0 = {v0:g} m/s differs from the data's loading speed {speeds[0]:g} m/s")
    v0 = v0 if v0 is not None else (speeds[0] if speeds else None)
    if v0 is None:
        raise IdentificationError("plate: the quasi-static loading speed V0 is missing: give v0 [m/s] or a "
                                  "'loading speed [cm/s]' column or file constant ('# loading speed [cm/s] = 0.035')")
    if not (np.isfinite(v0) and v0 > 0):
        raise IdentificationError(f"plate: v0 = {v0!r} is invalid: must be finite and > 0 [m/s]")
    return float(v0)


__all__ = ["NAMES", "PlateFit", "fit_plate"]
