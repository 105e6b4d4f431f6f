# SPDX-License-Identifier: MIT
"""Wheel-level calibration: terrain constants from measured wheel data (Td, Qd, s or theta_f against slip at
given loads), by least squares with the solver's exact sensitivities as the Jacobian.

The chosen constants are fitted as u = ln(constant) (every terrain constant is positive where it matters; a
constant whose starting value is 0 needs a positive `start`). The residual of a measured value y at its operating
point is (y - model) / sigma, with the sigma of its column (``sigma td [N]``, ...) or 1 when no sigma is given;
its Jacobian is -(d model / d constant) * constant / sigma from `Sensitivities.ALL`. The covariance of u is
(J^T J)^-1 at the estimate, times s^2 = RSS / dof when no sigmas were given (one output only: the errors are then
estimated from the residuals). A condition number of the column-normalised J above `CONDITION_LIMIT` raises a
`NotIdentifiableWarning` naming the constants of the weakest direction.
"""

import math
import warnings
from dataclasses import dataclass, field
from typing import Dict, Optional

import numpy as np

from .._core import ModelOptions, NumericalOptions, Sensitivities, Status, Terrain, sensitivity_parameters
from ..solver import Solver
from .errors import IdentificationError, NotIdentifiableWarning
from .fit import Estimates, _least_squares, t_quantile
from .table import load

#: The measured outputs a wheel test may give (columns and outputs of the solver), with their sigma columns.
OUTPUTS = ("td", "qd", "s", "theta_f")
#: The constants a calibration may fit: the terrain constants of the sensitivities.
CONSTANTS = tuple(sensitivity_parameters[3:])
#: Above this condition number of the column-normalised Jacobian (1e10 for the information matrix J^T J) the
#: data do not determine the weakest combination of the constants: a relative error of 1e-5 in the data moves it
#: by order one.
CONDITION_LIMIT = 1e5
#: Residual, in units of sigma, of a data point where a trial terrain has no equilibrium (or is invalid): so large
#: that the least-squares step that led there is refused.
_PENALTY = 1e6


def load_wheel_data(data=None, **columns):
    """Read wheel-test data: slip, load, optionally the peripheral speed, the measured outputs and their sigmas.

    Parameters
    ----------
    data : str, os.PathLike, pandas.DataFrame, Mapping, or a list of them, optional
        CSV files or tables with ``slip [-]`` (or ``[%]``), ``load [N]`` (or kN), optionally
        ``peripheral speed [m/s]``, one or more of ``td [N]``, ``qd [N m]``, ``s [m]``, ``theta f [rad]`` (or
        deg), and optionally ``sigma td [N]``, ... per measured output (a column or a file constant).
    **columns : float or array_like
        Without `data`: the columns in SI by key (``slip``, ``load``, ``td``, ``sigma_td``, ...). With `data`:
        one SI value for sources without that column (e.g. ``sigma_td=2.0``).

    Returns
    -------
    Table

    Raises
    ------
    IdentificationError
        Naming the source, column and row of a missing, unknown or out-of-range value; for no measured output,
        or a sigma column without its output.
    """
    optional = ("peripheral_speed", *OUTPUTS, *(f"sigma_{name}" for name in OUTPUTS))
    table = load(data, ("slip", "load"), optional=optional, **columns)
    measured = [name for name in OUTPUTS if name in table.columns]
    if not measured:
        raise IdentificationError(f"{', '.join(table.sources)}: no measured output: give one or more of the columns "
                                  f"{', '.join(n.replace('_', ' ') for n in OUTPUTS)}")
    for name in OUTPUTS:
        if f"sigma_{name}" in table.columns and name not in table.columns:
            raise IdentificationError(f"{', '.join(table.sources)}: sigma {name.replace('_', ' ')} without a "
                                      f"column {name.replace('_', ' ')}")
    bad = np.flatnonzero(table.columns["slip"] >= 1.0)
    if bad.size:
        raise IdentificationError(f"{table.where(bad[0])}: slip = {table.columns['slip'][bad[0]]:g} (must be in "
                                  f"[0, 1))")
    return table


@dataclass
class WheelCalibration(Estimates):
    """Terrain constants fitted to wheel data, with their uncertainty.

    Attributes
    ----------
    names : tuple of str
        The fitted constants.
    values : numpy.ndarray
        Their estimates (SI).
    log_covariance : numpy.ndarray
        Covariance of their logarithms.
    terrain : Terrain
        The base terrain with the fitted constants.
    base : Terrain
        The terrain the fit started from (its other constants are held).
    outputs : tuple of str
        The measured outputs fitted.
    residuals : numpy.ndarray
        Weighted residuals (measured - model) / sigma, output by output, at the estimate.
    dof : int
        Measured values minus fitted constants.
    sigmas_given : bool
        True when the data gave the sigmas (the covariance is then not rescaled by the residuals).
    condition_number : float
        Of the column-normalised Jacobian at the estimate.
    weakest : tuple of str
        The constants of the worst-determined direction.
    identifiable : bool
        False when `condition_number` exceeds `CONDITION_LIMIT` (a `NotIdentifiableWarning` was issued).
    options : ModelOptions
        The reading of the paper the model used.
    wheel : Wheel
    evaluations : int
        Model evaluations (batches of solves) of the fit.
    """

    names: tuple
    values: np.ndarray
    log_covariance: np.ndarray
    terrain: Terrain
    base: Terrain
    outputs: tuple
    residuals: np.ndarray
    dof: int
    sigmas_given: bool
    condition_number: float
    weakest: tuple
    identifiable: bool
    options: ModelOptions
    wheel: object
    evaluations: int
    table: object = field(repr=False, default=None)


    @property
    def covariance(self):
        """numpy.ndarray: the covariance of the constants (SI), linearised: diag(x) Cov(ln x) diag(x)."""
        return self.log_covariance * np.outer(self.values, self.values)

    @property
    def standard_errors(self):
        """dict of str to float: name -> standard error (SI, linearised)."""
        return {n: float(math.sqrt(v)) for n, v in zip(self.names, np.diag(self.covariance))}

    @property
    def correlation(self):
        """numpy.ndarray: the correlation matrix of the constants (that of their logarithms)."""
        sd = np.sqrt(np.diag(self.log_covariance))
        return self.log_covariance / np.outer(sd, sd)

    @property
    def cost(self):
        """float: half the sum of the squared weighted residuals at the estimate."""
        return 0.5 * float(self.residuals @ self.residuals)

    @property
    def residual_std(self):
        """float: sqrt(RSS / dof) of the weighted residuals (about 1 when the sigmas are right)."""
        return float(math.sqrt(self.residuals @ self.residuals / self.dof))

    def intervals(self, level=0.95):
        """Confidence intervals, symmetric in the logarithm: exp(ln x -/+ q se(ln x)), q the normal quantile when
        the sigmas were given, else Student's t with `dof` degrees of freedom.

        Parameters
        ----------
        level : float, default 0.95

        Returns
        -------
        dict of str to tuple of (float, float)
        """
        if not 0.0 < level < 1.0:
            raise ValueError(f"level = {level!r} is invalid: must be in (0, 1)")
        q = _normal_quantile(level) if self.sigmas_given else t_quantile(level, self.dof)
        se = np.sqrt(np.diag(self.log_covariance))
        return {n: (float(v * math.exp(-q * s)), float(v * math.exp(q * s)))
                for n, v, s in zip(self.names, self.values, se)}

    def terrain_covariance(self):
        """The covariance over `Terrain.fields` (SI): the fitted block, zero rows elsewhere.

        Returns
        -------
        numpy.ndarray
        """
        fields = list(Terrain.fields)
        out = np.zeros((len(fields), len(fields)))
        index = [fields.index(n) for n in self.names]
        out[np.ix_(index, index)] = self.covariance
        return out

    def summary(self, level=0.95):
        """A Markdown table of the fitted constants, standard errors and intervals, the fit quality and the
        correlation matrix.

        Returns
        -------
        str
        """
        intervals, se = self.intervals(level), self.standard_errors
        lines = [f"{self.residuals.size} measured values ({', '.join(self.outputs)}), {self.dof} degrees of freedom, "
                 f"weighted residual standard deviation {self.residual_std:.4g}; condition number "
                 f"{self.condition_number:.3g}" + ("" if self.identifiable else " (NOT identifiable)"), "",
                 f"| constant | value (SI) | SI unit | standard error | {level:.0%} interval |", "|---|---|---|---|---|"]
        for n in self.names:
            lo, hi = intervals[n]
            lines.append(f"| {n} | {self[n]:.6g} | {Terrain.units[n]} | {se[n]:.3g} | [{lo:.6g}, {hi:.6g}] |")
        lines += ["", "Correlation:", "", "| | " + " | ".join(self.names) + " |", "|---" * (len(self.names) + 1) + "|"]
        for n, row in zip(self.names, self.correlation):
            lines.append(f"| {n} | " + " | ".join(f"{c:+.3f}" for c in row) + " |")
        return "\n".join(lines)

    def to_dict(self):
        """Plain data (JSON-serialisable), with the keys of `TerrainFit.to_dict` that `terrawheel uncertainty`
        reads: 'names' (`Terrain.fields`), 'values', 'covariance' (over them), 'fitted'; and the fit itself.

        Returns
        -------
        dict
        """
        intervals = self.intervals()
        return {
            "names": list(Terrain.fields),
            "values": [None if math.isnan(getattr(self.terrain, n)) else float(getattr(self.terrain, n))
                       for n in Terrain.fields],
            "covariance": self.terrain_covariance().tolist(),
            "fitted": list(self.names),
            "calibration": {
                "outputs": list(self.outputs),
                "estimates": self.constants,
                "standard_errors": self.standard_errors,
                "intervals_95": {n: list(v) for n, v in intervals.items()},
                "log_covariance": self.log_covariance.tolist(),
                "correlation": self.correlation.tolist(),
                "dof": int(self.dof),
                "points": int(self.residuals.size),
                "residual_std": self.residual_std,
                "sigmas_given": self.sigmas_given,
                "condition_number": self.condition_number,
                "identifiable": self.identifiable,
                "weakest": list(self.weakest),
                "options": {n: getattr(v, "name", v) for n, v in self.options.to_dict().items()},
                "wheel": self.wheel.to_dict(),
                "sources": list(self.table.sources) if self.table is not None else [],
            },
        }


def _normal_quantile(level):
    from scipy.stats import norm

    return float(norm.ppf(0.5 + 0.5 * level))


class _Model:
    """The model at the data's operating points for trial constants, with the weighted residuals and their
    Jacobian in log space from one batch of solves per trial (cached for the Jacobian call at the same point)."""

    def __init__(self, wheel, base, table, names, options, numerics, threads):
        self.wheel, self.base, self.names = wheel, base, tuple(names)
        self.options, self.numerics, self.threads = options, numerics, threads
        c = table.columns
        self.slip, self.load = c["slip"], c["load"]
        self.speed = c.get("peripheral_speed", np.full(len(self.slip), wheel.peripheral_speed))
        self.outputs = tuple(name for name in OUTPUTS if name in c)
        self.measured = np.concatenate([c[name] for name in self.outputs])
        self.sigmas_given = all(f"sigma_{name}" in c for name in self.outputs)
        if not self.sigmas_given and any(f"sigma_{name}" in c for name in self.outputs):
            missing = [name for name in self.outputs if f"sigma_{name}" not in c]
            raise IdentificationError(f"{', '.join(table.sources)}: sigmas are given for some outputs but not for "
                                      f"{', '.join(missing)}: give all or none")
        if not self.sigmas_given and len(self.outputs) > 1:
            raise IdentificationError(f"{', '.join(table.sources)}: {len(self.outputs)} measured outputs "
                                      f"({', '.join(self.outputs)}) need their sigmas (columns 'sigma td [N]', ...) "
                                      f"to be weighed against each other")
        self.sigma = (np.concatenate([c[f"sigma_{name}"] for name in self.outputs]) if self.sigmas_given
                      else np.ones_like(self.measured))
        self.evaluations = 0
        self._cache = (None, None, None, None)

    def terrain(self, values):
        """The base terrain with `values` of the fitted constants, or None if that is no valid terrain."""
        fields = self.base.to_dict()
        fields.update(zip(self.names, (float(v) for v in values)))
        try:
            return Terrain(**fields)
        except ValueError:
            return None

    def evaluate(self, u):
        """(weighted residuals, Jacobian d residual / d u, status of each operating point) at u = ln(values)."""
        key = np.asarray(u, dtype=float).tobytes()
        if self._cache[0] == key:
            return self._cache[1:]
        values = np.exp(u)
        terrain = self.terrain(values)
        n = len(self.slip)
        if terrain is None:
            status = np.full(n, int(Status.INVALID_INPUT))
            out = (np.full(self.measured.size, _PENALTY), np.zeros((self.measured.size, len(u))), status)
        else:
            self.evaluations += 1
            sweep = Solver(self.wheel, terrain, self.options, self.numerics).solve_batch(
                self.slip, self.load, self.speed, threads=self.threads, sensitivities=Sensitivities.ALL)
            model = np.concatenate([getattr(sweep, name) for name in self.outputs])
            jac = np.column_stack([
                np.concatenate([sweep.derivative(name, constant) for name in self.outputs]) * value
                for constant, value in zip(self.names, values)]) / -self.sigma[:, None]
            residuals = (self.measured - model) / self.sigma
            failed = ~np.tile(sweep.converged, len(self.outputs))
            residuals[failed] = _PENALTY
            jac[failed] = 0.0
            out = (residuals, jac, sweep.status)
        self._cache = (key, *out)
        return out


def calibrate(wheel, terrain, data, fit, options=None, numerics=None, start=None, threads=None):
    """Fit terrain constants to measured wheel data.

    Parameters
    ----------
    wheel : Wheel
        The tested wheel (its load and peripheral speed are the defaults of rows without those columns; the load
        column is required).
    terrain : Terrain
        The base terrain: the starting values of the fitted constants and the values of the others.
    data : str, os.PathLike, pandas.DataFrame, Mapping, list of them, or Table
        The wheel tests (`load_wheel_data`).
    fit : sequence of str
        The constants to fit (`CONSTANTS`).
    options : ModelOptions, optional
        The reading of the paper (the defaults of docs/model.md).
    numerics : NumericalOptions, optional
    start : mapping of str to float, optional
        Starting values that replace the base terrain's (needed for a constant that is 0 there).
    threads : int, optional
        Threads of each batch of solves.

    Returns
    -------
    WheelCalibration

    Warns
    -----
    NotIdentifiableWarning
        When the information matrix is near-singular at the estimate (`CONDITION_LIMIT`).

    Raises
    ------
    IdentificationError
        For an unknown constant, a starting value that is not > 0, too few data, operating points without an
        equilibrium on the starting terrain, or several outputs without sigmas.
    """
    options = ModelOptions() if options is None else options
    numerics = NumericalOptions() if numerics is None else numerics
    table = data if hasattr(data, "columns") and hasattr(data, "origin") else load_wheel_data(data)
    names = tuple(fit)
    if not names:
        raise IdentificationError("fit: no constants chosen (e.g. fit=['tan_phi', 'a'])")
    for name in names:
        if name not in CONSTANTS:
            raise IdentificationError(f"fit: {name!r} is not a terrain constant (one of {', '.join(CONSTANTS)})")
    if len(set(names)) != len(names):
        raise IdentificationError(f"fit: a constant is named twice in {', '.join(names)}")
    begin = {n: float(getattr(terrain, n)) for n in names}
    begin.update({n: float(v) for n, v in dict(start or {}).items() if n in names})
    for n, v in begin.items():
        if not (math.isfinite(v) and v > 0.0):
            raise IdentificationError(f"{n} = {v:g} is invalid as a starting value: must be finite and > 0 (it is "
                                      f"fitted as its logarithm; give start={{'{n}': ...}})")
    model = _Model(wheel, terrain, table, names, options, numerics, threads)
    if model.measured.size <= len(names):
        raise IdentificationError(f"too few measured values: {model.measured.size} for {len(names)} constants "
                                  f"({', '.join(names)})")
    u0 = np.log([begin[n] for n in names])
    residuals, _, status = model.evaluate(u0)
    bad = np.flatnonzero(np.asarray(status) != int(Status.CONVERGED))
    if bad.size:
        raise IdentificationError(f"{table.where(bad[0])}: no equilibrium on the starting terrain at slip "
                                  f"{model.slip[bad[0]]:g}, load {model.load[bad[0]]:g} N ({bad.size} such rows): "
                                  f"start nearer the soil, or leave those rows out")
    result = _least_squares()(lambda u: model.evaluate(u)[0], u0, jac=lambda u: model.evaluate(u)[1],
                              method="trf", x_scale=1.0, ftol=1e-12, xtol=1e-12, gtol=1e-12, max_nfev=200)
    residuals, jac, status = model.evaluate(result.x)
    values = np.exp(result.x)
    dof = residuals.size - len(names)
    norms = np.linalg.norm(jac, axis=0)
    if not np.all(norms > 0.0):
        flat = [n for n, v in zip(names, norms) if not v > 0.0]
        condition, weakest = math.inf, tuple(flat)
        log_covariance = np.full((len(names), len(names)), math.inf)
    else:
        _, sv, vt = np.linalg.svd(jac / norms, full_matrices=False)
        condition = float(sv[0] / sv[-1]) if sv[-1] > 0.0 else math.inf
        weights = np.abs(vt[-1])
        weakest = tuple(n for n, w in zip(names, weights) if w > 0.3 * weights.max())
        with np.errstate(divide="ignore"):
            inverse = (vt.T / sv**2) @ vt / np.outer(norms, norms)
        scale = 1.0 if model.sigmas_given else float(residuals @ residuals) / max(dof, 1)
        log_covariance = 0.5 * (inverse + inverse.T) * scale
    identifiable = condition <= CONDITION_LIMIT
    if not identifiable:
        warnings.warn(f"the wheel data do not determine {' and '.join(weakest)} separately (condition number "
                      f"{condition:.3g} of the normalised Jacobian, above {CONDITION_LIMIT:g}): their covariance is "
                      f"unreliable; fit fewer constants or add data that separate them (other loads, slips or "
                      f"outputs)", NotIdentifiableWarning, stacklevel=2)
    return WheelCalibration(names, values, log_covariance, model.terrain(values), terrain, model.outputs,
                            residuals, dof, model.sigmas_given, condition, weakest, identifiable, options, wheel,
                            model.evaluations, table)


@dataclass
class RankedReading:
    """A reading of the paper with the cost its calibration reached (None and the error if it failed)."""

    name: str
    cost: Optional[float]
    calibration: Optional[WheelCalibration]
    error: Optional[str] = None


def rank_readings(wheel, terrain, data, fit, readings: Dict[str, ModelOptions], numerics=None, start=None,
                  threads=None):
    """Calibrate under each reading of the paper and rank the readings by the cost each reaches.

    Parameters
    ----------
    wheel, terrain, data, fit, numerics, start, threads
        As for `calibrate`.
    readings : mapping of str to ModelOptions
        Name -> reading.

    Returns
    -------
    list of RankedReading
        Best (lowest cost) first; readings whose fit failed last, with the error.
    """
    table = data if hasattr(data, "columns") and hasattr(data, "origin") else load_wheel_data(data)
    ranked = []
    for name, options in readings.items():
        try:
            with warnings.catch_warnings():
                warnings.simplefilter("ignore", NotIdentifiableWarning)  # recorded in the calibration
                calibration = calibrate(wheel, terrain, table, fit, options, numerics, start, threads)
            ranked.append(RankedReading(name, calibration.cost, calibration))
        except IdentificationError as error:
            ranked.append(RankedReading(name, None, None, str(error)))
    return sorted(ranked, key=lambda r: (r.cost is None, r.cost if r.cost is not None else 0.0))


__all__ = ["CONDITION_LIMIT", "CONSTANTS", "OUTPUTS", "RankedReading", "WheelCalibration", "calibrate",
           "load_wheel_data", "rank_readings"]
