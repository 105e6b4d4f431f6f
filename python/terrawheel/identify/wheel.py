# SPDX-License-Identifier: MIT
"""Wheel-level calibration: terrain constants from measured wheel data (Td, Qd, the rut depth s, the wheel's own
sinkage s0 + s_s or theta_f against slip at given loads), by least squares with the solver's exact sensitivities
as the Jacobian.

The chosen constants are fitted as u = ln(constant) within plausible bounds (`BOUNDS`; every terrain constant is
positive where it matters; a constant whose starting value is 0 needs a positive `start`). The residual of a
measured value y at its operating point is (y - model) / sigma, with the sigma of its column (``sigma td [N]``,
...) or 1 when no sigma is given; its Jacobian is -(d model / d constant) * constant / sigma from
`Sensitivities.ALL`. The covariance of u is (J^T J)^-1 at the estimate, times s^2 = RSS / dof when no sigmas were
given (one output only: the errors are then estimated from the residuals).

What a calibration reports besides the estimates (docs/identification.md, "When the data do not determine the
fit"): the data points that pin an end of the equilibrium branch (`WheelCalibration.branch_ends`: the estimate
then sits where the model stops having an equilibrium, its sensitivities are unbounded and its covariance means
nothing: every interval is reported as undetermined), the constants that end on a bound, have no finite interval
or an interval wider than a decade (`WheelCalibration.flags`), and a condition number of the column-normalised J
above `CONDITION_LIMIT`; each raises a `NotIdentifiableWarning` (a `BranchEndWarning` for a pinned end) and marks
the fit `identifiable = False`. None of them is an exception: the fit and its report are always returned.
"""

import math
import warnings
from dataclasses import dataclass, field
from typing import Dict, Optional

import numpy as np

from .._core import ModelOptions, Sensitivities, Status, Terrain
from .errors import BranchEndWarning, IdentificationError, NotIdentifiableWarning
from .fit import Estimates, _least_squares, t_quantile
from .models import MURO_BOUNDS, MURO_CONSTANTS, family_of
from .table import Table, load

#: The measured outputs a wheel test may give (columns and outputs of the solver), with their sigma columns:
#: drawbar pull, torque, rut depth s = s0 - u0 + s_s, the wheel's own depth below the original surface s0 + s_s,
#: entry angle.
OUTPUTS = ("td", "qd", "s", "wheel_sinkage", "theta_f")
#: The constants a calibration of Muro's model may fit (`models.MURO_CONSTANTS`), and their plausible ranges
#: (`models.MURO_BOUNDS`; those of the Wong-Reece model: `models.WONG_REECE_BOUNDS`).
CONSTANTS = MURO_CONSTANTS
BOUNDS = MURO_BOUNDS
#: Above this condition number of the column-normalised Jacobian (1e10 for the information matrix J^T J) the
#: data do not determine the weakest combination of the constants: a relative error of 1e-5 in the data moves it
#: by order one.
CONDITION_LIMIT = 1e5
#: A constant whose 95 % interval spans more than this factor (hi / lo) is flagged as poorly determined, whatever
#: the condition number: the data fix its order of magnitude at best.
DECADE = 10.0
#: A data point whose load's branch ends less than this far (in slip) past it pins that end.
END_GAP = 1e-3
#: Residual, in units of sigma, of a data point where a trial terrain has no equilibrium (or is invalid): so large
#: that the least-squares step that led there is refused.
_PENALTY = 1e6
#: Spread of ln(constant) of the extra starts of a multi-start fit (a factor of about 2 each way, 1 sigma).
_START_SPREAD = math.log(2.0)


def load_wheel_data(data=None, **columns):
    """Read wheel-test data: slip, load, optionally the peripheral speed, the measured outputs and their sigmas.

    Parameters
    ----------
    data : str, os.PathLike, pandas.DataFrame, Mapping, or a list of them, optional
        CSV files or tables with ``slip [-]`` (or ``[%]``), ``load [N]`` (or kN), optionally
        ``peripheral speed [m/s]``, one or more of ``td [N]``, ``qd [N m]``, ``s [m]`` (the rut depth),
        ``wheel sinkage [m]`` (the wheel's own depth below the original surface, s0 + s_s), ``theta f [rad]``
        (or deg), and optionally ``sigma td [N]``, ... per measured output (a column or a file constant).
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
    table = load(data, ("slip", "load"), optional=optional, test="wheel test", **columns)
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


def subset(table, rows):
    """The rows `rows` of a table (in that order), with their origins: for held-out data."""
    rows = np.asarray(rows, dtype=int)
    return Table({k: v[rows] for k, v in table.columns.items()}, table.curve[rows], table.sources, table.notes,
                 [table.origin[r] for r in rows])


@dataclass(frozen=True)
class BranchEnd:
    """A data point that pins an end of the equilibrium branch: the branch of its load ends at `end_slip` (how:
    `status`), less than `END_GAP` past the point's slip."""

    row: int            # index into the data
    where: str          # 'file data row 7'
    slip: float
    load: float
    end_slip: float     # where the branch ends (NaN if the solver could not say)
    status: str         # how it ends: 'fold', 'traction limit', ... or why the probe failed

    def __str__(self):
        end = f"at slip {self.end_slip:.10g}" if math.isfinite(self.end_slip) else "within reach"
        return (f"{self.where} (slip {self.slip:g}, load {self.load:g} N) pins the end of its branch: "
                f"{self.status} {end}")


@dataclass(repr=False)  # Estimates.__repr__: one line, not the residuals
class WheelCalibration(Estimates):
    """Terrain constants fitted to wheel data, with their uncertainty and what limits it.

    Attributes
    ----------
    names : tuple of str
        The fitted constants.
    values : numpy.ndarray
        Their estimates (SI).
    log_covariance : numpy.ndarray
        Covariance of their logarithms (inf where the data do not determine a constant).
    terrain : Terrain, BekkerSoil or ReeceSoil
        The base terrain with the fitted constants (of a Wong-Reece calibration: its soil; c1 and c2 are in
        `constants` when fitted, and `model` has them).
    base : Terrain or WongReece
        The model the fit started from (its other constants are held).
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
        False when the data do not determine the fit: a pinned branch end, a flagged constant, or a condition
        number above `CONDITION_LIMIT` (a `NotIdentifiableWarning` was issued).
    options : ModelOptions
        The reading of the paper the model used.
    wheel : Wheel
    evaluations : int
        Model evaluations (batches of solves) of the fit.
    table : Table
        The data.
    flags : dict of str to str
        Constant -> why its interval is not to be trusted (on a bound, undetermined, wider than a decade, a
        pinned branch end).
    branch_ends : tuple of BranchEnd
        The data points that pin an end of the equilibrium branch at the estimate.
    start_costs : tuple of float
        The cost each start of the fit reached (NaN: a start without an equilibrium at every data point).
    bounds : dict of str to tuple of (float, float)
        The bounds of the fitted constants.
    family : object
        The model family (`terrawheel.identify.models`).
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
    flags: Dict[str, str] = field(default_factory=dict)
    branch_ends: tuple = ()
    start_costs: tuple = ()
    bounds: Dict[str, tuple] = field(default_factory=dict)
    family: object = field(repr=False, default=None)

    @property
    def kind(self):
        """str: the model calibrated: ``"muro"`` (`terrain` is a Terrain) or ``"wong-reece"`` (a soil)."""
        return self.family.kind if self.family is not None else "muro"

    @property
    def model(self):
        """The calibrated model: a `Solver` (Muro's) or a `terrawheel.WongReece`, at the estimates."""
        return self.family.build(self.names, self.values)

    @property
    def pinned(self):
        """bool: the estimate sits at an end of the equilibrium branch (`branch_ends`)."""
        return bool(self.branch_ends)

    @property
    def covariance(self):
        """numpy.ndarray: the covariance of the constants (SI), linearised: diag(x) Cov(ln x) diag(x)."""
        with np.errstate(invalid="ignore", over="ignore"):
            return self.log_covariance * np.outer(self.values, self.values)

    @property
    def standard_errors(self):
        """dict of str to float: name -> standard error (SI, linearised; inf where undetermined and for every
        constant of a `pinned` fit)."""
        if self.pinned:
            return {n: math.inf for n in self.names}
        return {n: float(math.sqrt(v)) if v >= 0.0 else math.nan for n, v in zip(self.names, np.diag(self.covariance))}

    @property
    def correlation(self):
        """numpy.ndarray: the correlation matrix of the constants (that of their logarithms; NaN where a constant
        is undetermined)."""
        sd = np.sqrt(np.diag(self.log_covariance))
        with np.errstate(invalid="ignore", divide="ignore"):
            out = self.log_covariance / np.outer(sd, sd)
        return np.where(np.isfinite(out), out, np.nan)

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
        the sigmas were given, else Student's t with `dof` degrees of freedom. (0, inf) where the data do not
        determine a constant (an infinite or overflowing standard error) and for every constant of a fit that
        pins a branch end (`pinned`); see `flags`.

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
        variances = np.diag(self.log_covariance)
        out = {}
        for n, v, var in zip(self.names, self.values, variances):
            half = q * math.sqrt(var) if var >= 0.0 else math.nan
            if self.pinned or not half < 700.0:  # exp(700) is near the largest float: beyond, no interval
                out[n] = (0.0, math.inf)
            else:
                out[n] = (float(v * math.exp(-half)), float(v * math.exp(half)))
        return out

    @property
    def fields(self):
        """tuple of str: the rows of `terrain_covariance`: `Terrain.fields`, or the Wong-Reece constants."""
        return tuple(Terrain.fields) if self.kind == "muro" else tuple(self.family.constants)

    def terrain_covariance(self):
        """The covariance over `fields` (SI): the fitted block, zero rows elsewhere (inf or NaN where the data do
        not determine a constant, and everywhere for a `pinned` fit: nothing to propagate).

        Returns
        -------
        numpy.ndarray
        """
        fields = list(self.fields)
        out = np.zeros((len(fields), len(fields)))
        index = [fields.index(n) for n in self.names]
        out[np.ix_(index, index)] = np.full((len(index),) * 2, math.nan) if self.pinned else self.covariance
        return out

    def summary(self, level=0.95):
        """A Markdown table of the fitted constants, standard errors and intervals, the fit quality, what limits
        it (pinned branch ends, flagged constants) and the correlation matrix.

        Returns
        -------
        str
        """
        intervals, se = self.intervals(level), self.standard_errors
        lines = [f"{self.residuals.size} measured values ({', '.join(self.outputs)}), {self.dof} degrees of freedom, "
                 f"weighted residual standard deviation {self.residual_std:.4g}; condition number "
                 f"{self.condition_number:.3g}" + ("" if self.identifiable else " (NOT identifiable)")]
        if len(self.start_costs) > 1:
            lines.append(f"{len(self.start_costs)} starts, costs {', '.join(f'{c:.6g}' for c in self.start_costs)}; "
                         f"the best is reported")
        lines += [f"- {end}: the fit sits where the model stops having an equilibrium; its sensitivities there are "
                  f"unbounded, so no interval is given" for end in self.branch_ends]
        lines += ["", f"| constant | value (SI) | SI unit | standard error | {level:.0%} interval | flag |",
                  "|---|---|---|---|---|---|"]
        for n in self.names:
            lo, hi = intervals[n]
            lines.append(f"| {n} | {self[n]:.6g} | {Terrain.units[n]} | {se[n]:.3g} | [{lo:.6g}, {hi:.6g}] | "
                         f"{self.flags.get(n, '')} |")
        lines += ["", "Correlation:", "", "| | " + " | ".join(self.names) + " |", "|---" * (len(self.names) + 1) + "|"]
        for n, row in zip(self.names, self.correlation):
            lines.append(f"| {n} | " + " | ".join("-" if c != c else f"{c:+.3f}" for c in row) + " |")
        return "\n".join(lines)

    def to_dict(self):
        """Plain data (JSON-serialisable; inf and NaN as None), with the keys of `TerrainFit.to_dict` that
        `terrawheel uncertainty` reads: 'names' (`Terrain.fields`), 'values', 'covariance' (over them), 'fitted';
        and the fit itself, with the whole wheel and the options it was made with.

        Returns
        -------
        dict
        """
        intervals = self.intervals()
        values = ([getattr(self.terrain, n) for n in Terrain.fields] if self.kind == "muro" else
                  [self.constants.get(n, self.family.value(n)) for n in self.fields])
        return {
            "model": self.kind,
            "names": list(self.fields),
            "values": [_plain(v) for v in values],  # None: an unknown rate-law speed
            "covariance": _plain(self.terrain_covariance()),
            "fitted": list(self.names),
            "calibration": {
                "outputs": list(self.outputs),
                "estimates": self.constants,
                "standard_errors": _plain(self.standard_errors),
                "intervals_95": {n: _plain(list(v)) for n, v in intervals.items()},
                "log_covariance": _plain(self.log_covariance),
                "correlation": _plain(self.correlation),
                "dof": int(self.dof),
                "points": int(self.residuals.size),
                "residual_std": self.residual_std,
                "sigmas_given": self.sigmas_given,
                "condition_number": _plain(self.condition_number),
                "identifiable": self.identifiable,
                "weakest": list(self.weakest),
                "flags": dict(self.flags),
                "branch_ends": [{"row": e.row, "where": e.where, "slip": e.slip, "load": e.load,
                                 "end_slip": _plain(e.end_slip), "status": e.status} for e in self.branch_ends],
                "start_costs": _plain(list(self.start_costs)),
                "bounds": {n: list(b) for n, b in self.bounds.items()},
                "options": {n: getattr(v, "name", v) for n, v in self.options.to_dict().items()},
                "wheel": self.wheel.to_dict(),
                "sources": list(self.table.sources) if self.table is not None else [],
            },
        }


def _plain(x):
    """x as JSON-serialisable data: arrays as lists, inf and NaN as None."""
    if isinstance(x, dict):
        return {k: _plain(v) for k, v in x.items()}
    if isinstance(x, (list, tuple, np.ndarray)):
        return [_plain(v) for v in (x.tolist() if isinstance(x, np.ndarray) else x)]
    if isinstance(x, (float, np.floating)):
        return float(x) if math.isfinite(x) else None
    return x


def _normal_quantile(level):
    from scipy.stats import norm

    return float(norm.ppf(0.5 + 0.5 * level))


class _Model:
    """The model at the data's operating points for trial constants, with the weighted residuals and their
    Jacobian in log space from one batch of solves per trial (cached for the Jacobian call at the same point)."""

    def __init__(self, family, table, names, threads):
        self.family, self.wheel, self.names, self.threads = family, family.wheel, tuple(names), threads
        self.table = table
        c = table.columns
        self.slip, self.load = c["slip"], c["load"]
        self.speed = c.get("peripheral_speed", np.full(len(self.slip), self.wheel.peripheral_speed))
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

    def solver(self, values):
        """The model of `values` of the fitted constants, or None if they are invalid."""
        return self.family.build(self.names, values)

    def evaluate(self, u):
        """(weighted residuals, Jacobian d residual / d u, status of each operating point) at u = ln(values).
        A point without an equilibrium, or whose sensitivities are not finite (at a fold), gets the penalty."""
        key = np.asarray(u, dtype=float).tobytes()
        if self._cache[0] == key:
            return self._cache[1:]
        values = np.exp(u)
        solver = self.solver(values)
        n = len(self.slip)
        if solver is None:
            status = np.full(n, int(Status.INVALID_INPUT))
            out = (np.full(self.measured.size, _PENALTY), np.zeros((self.measured.size, len(u))), status)
        else:
            self.evaluations += 1
            sweep = solver.solve_batch(self.slip, self.load, self.speed, threads=self.threads,
                                       sensitivities=Sensitivities.ALL)
            model = np.concatenate([getattr(sweep, name) for name in self.outputs])
            jac = np.column_stack([
                np.concatenate([self.family.derivative(sweep, name, constant) for name in self.outputs])
                * value for constant, value in zip(self.names, values)]) / -self.sigma[:, None]
            residuals = (self.measured - model) / self.sigma
            failed = ~np.tile(sweep.converged, len(self.outputs)) | ~np.all(np.isfinite(jac), axis=1)
            residuals[failed] = _PENALTY
            jac[failed] = 0.0
            status = np.asarray(sweep.status, dtype=int).copy()
            status[np.any(failed.reshape(len(self.outputs), n), axis=0) & (status == int(Status.CONVERGED))] = \
                int(Status.SOLVER_FAILURE)
            out = (residuals, jac, status)
        self._cache = (key, *out)
        return out

    def probe(self, values, row):
        """(converged, status, where the branch ends) of the model of `values` at a data row."""
        return self.family.probe(self.solver(values), self.slip[row], self.load[row], self.speed[row])

    def branch_ends(self, values):
        """The data points that pin an end of the branch on the terrain of `values`: per load and speed, the point
        of the largest slip if the branch ends less than `END_GAP` past it."""
        solver = self.solver(values)
        out = []
        groups = {}
        for k, key in enumerate(zip(self.load, self.speed)):
            groups.setdefault(key, []).append(k)
        for (load, speed), rows in groups.items():
            k = max(rows, key=lambda r: self.slip[r])
            converged, status, end = self.family.probe(solver, min(self.slip[k] + END_GAP, 1.0 - 1e-9), load, speed)
            if converged:
                continue
            out.append(BranchEnd(int(k), self.table.where(k), float(self.slip[k]), float(load),
                                 end if math.isfinite(end) else math.nan, _status_text(Status(int(status)))))
        return out


def _status_text(status):
    from .._core import status_text

    return status_text(status)


def _bounds(names, bounds, plausible):
    """(lower, upper) of the fitted constants: the plausible ranges with the caller's replacements, checked."""
    given = dict(bounds or {})
    for n in given:
        if n not in names:
            raise IdentificationError(f"bounds: {n!r} is not a fitted constant (fit: {', '.join(names)})")
    out = {}
    for n in names:
        lo, hi = (float(v) for v in given.get(n, plausible[n]))
        if not (0.0 < lo < hi and math.isfinite(hi)):
            raise IdentificationError(f"bounds of {n} = ({lo:g}, {hi:g}) are invalid: need 0 < lower < upper < inf "
                                      f"(the constant is fitted as its logarithm)")
        out[n] = (lo, hi)
    return out


def calibrate(wheel, terrain, data, fit, options=None, numerics=None, start=None, threads=None, bounds=None,
              starts=1, seed=0):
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
    bounds : mapping of str to (float, float), optional
        Bounds that replace the plausible ranges `BOUNDS` of some fitted constants.
    starts : int, default 1
        Starts of the fit: the given one and ``starts - 1`` more, each constant drawn log-normally about its
        starting value (a factor of 2 each way, one sigma; seeded by `seed`) within its bounds. The best is
        returned; `WheelCalibration.start_costs` has the cost each reached.
    seed : int, default 0

    Returns
    -------
    WheelCalibration
        Always, once a start has an equilibrium at every data point: a fit the data do not determine is marked
        (`identifiable`, `flags`, `branch_ends`), not raised.

    Warns
    -----
    BranchEndWarning
        When data points pin an end of the equilibrium branch at the estimate (naming them and the end).
    NotIdentifiableWarning
        When the information matrix is near-singular at the estimate (`CONDITION_LIMIT`), or a constant ends on
        a bound or has an interval wider than a decade (`DECADE`).

    Raises
    ------
    IdentificationError
        For an unknown constant, a starting value that is not > 0 or outside the bounds, too few data, operating
        points without an equilibrium on the starting terrain (naming them and where their branch ends), or
        several outputs without sigmas.
    """
    try:
        family = family_of(wheel, terrain, options, numerics)
    except TypeError as error:
        raise IdentificationError(str(error)) from None
    table = data if isinstance(data, Table) else load_wheel_data(data)
    names = tuple(fit)
    if not names:
        raise IdentificationError("fit: no constants chosen (e.g. fit=['tan_phi', 'a'])")
    for name in names:
        if name not in family.constants:
            what = "terrain constant" if family.kind == "muro" else f"constant of the {family.kind} model"
            raise IdentificationError(f"fit: {name!r} is not a {what} (one of {', '.join(family.constants)})")
    if len(set(names)) != len(names):
        raise IdentificationError(f"fit: a constant is named twice in {', '.join(names)}")
    if not (isinstance(starts, (int, np.integer)) and starts >= 1):
        raise IdentificationError(f"starts = {starts!r} is invalid: must be an integer >= 1")
    limits = _bounds(names, bounds, family.bounds)
    begin = {n: family.value(n) for n in names}
    begin.update({n: float(v) for n, v in dict(start or {}).items() if n in names})
    for n, v in begin.items():
        if not (math.isfinite(v) and v > 0.0):
            raise IdentificationError(f"{n} = {v:g} is invalid as a starting value: must be finite and > 0 (it is "
                                      f"fitted as its logarithm; give start={{'{n}': ...}})")
        lo, hi = limits[n]
        if not lo <= v <= hi:
            raise IdentificationError(f"{n} = {v:g} is invalid as a starting value: outside its bounds "
                                      f"[{lo:g}, {hi:g}] (give bounds={{'{n}': (lower, upper)}} to widen them)")
    model = _Model(family, table, names, threads)
    if model.measured.size <= len(names):
        raise IdentificationError(f"too few measured values: {model.measured.size} for {len(names)} constants "
                                  f"({', '.join(names)})")
    lower = np.log([limits[n][0] for n in names])
    upper = np.log([limits[n][1] for n in names])
    u0 = np.log([begin[n] for n in names])
    _check_start(model, u0)
    rng = np.random.default_rng(seed)
    trials = [u0] + [np.clip(u0 + rng.normal(0.0, _START_SPREAD, u0.size), lower, upper) for _ in range(starts - 1)]
    best, costs = None, []
    for k, u in enumerate(trials):
        if k and np.any(np.asarray(model.evaluate(u)[2]) != int(Status.CONVERGED)):
            costs.append(math.nan)  # this start leaves the branch at a data point: no fit from it
            continue
        inside = np.clip(u, lower + 1e-12, upper - 1e-12)
        result = _least_squares()(lambda v: model.evaluate(v)[0], inside, jac=lambda v: model.evaluate(v)[1],
                                  bounds=(lower, upper), method="trf", x_scale=1.0, ftol=1e-12, xtol=1e-12,
                                  gtol=1e-12, max_nfev=200)
        costs.append(float(result.cost))
        if best is None or result.cost < best.cost:
            best = result
    return _report(model, best, terrain, limits, tuple(costs))


def _check_start(model, u0):
    """Refuse a start without an equilibrium at every data point, naming the points and where their branch ends."""
    _, _, status = model.evaluate(u0)
    bad = np.flatnonzero(np.asarray(status) != int(Status.CONVERGED))
    if not bad.size:
        return
    k = int(bad[0])
    _, status, end = model.probe(np.exp(u0), k)
    why = (f"its branch ends ({_status_text(Status(int(status)))}) at slip {end:.10g}" if math.isfinite(end)
           else _status_text(Status(int(status))))
    raise IdentificationError(f"{model.table.where(k)}: no equilibrium on the starting terrain at slip "
                              f"{model.slip[k]:g}, load {model.load[k]:g} N: {why} ({bad.size} such rows): start "
                              f"nearer the soil, or leave those rows out")


def _report(model, result, terrain, limits, costs):
    """The WheelCalibration of the best least-squares result: covariance, flags, branch ends and warnings."""
    names = model.names
    residuals, jac, _ = model.evaluate(result.x)
    values = np.exp(result.x)
    dof = residuals.size - len(names)
    ends = model.branch_ends(values)
    norms = np.linalg.norm(jac, axis=0)
    flags = {}
    if not np.all(norms > 0.0):
        flat = [n for n, v in zip(names, norms) if not v > 0.0]
        condition, weakest = math.inf, tuple(flat)
        log_covariance = np.full((len(names), len(names)), math.inf)
    else:
        _, sv, vt = np.linalg.svd(jac / norms, full_matrices=False)
        condition = float(sv[0] / sv[-1]) if sv[-1] > 0.0 else math.inf
        weights = np.abs(vt[-1])
        weakest = tuple(n for n, w in zip(names, weights) if w > 0.3 * weights.max())
        with np.errstate(divide="ignore", invalid="ignore"):
            inverse = (vt.T / sv**2) @ vt / np.outer(norms, norms)
        scale = 1.0 if model.sigmas_given else float(residuals @ residuals) / max(dof, 1)
        log_covariance = 0.5 * (inverse + inverse.T) * scale
        log_covariance[~np.isfinite(log_covariance)] = math.inf
    for n, active, lo, hi in zip(names, result.active_mask, *zip(*(limits[m] for m in names))):
        if active:
            flags[n] = f"on its {'lower' if active < 0 else 'upper'} bound {lo if active < 0 else hi:g}"
    fitted = model.family.parameters(names, values)
    calibration = WheelCalibration(names, values, log_covariance, fitted if model.family.kind == "muro" else fitted[0],
                                   terrain, model.outputs, residuals, dof, model.sigmas_given, condition, weakest,
                                   True, model.family.options, model.wheel, model.evaluations, model.table, flags,
                                   tuple(ends), costs, limits, model.family)
    if ends:
        for n in names:
            flags.setdefault(n, "branch end pinned by the data")
        warnings.warn("; ".join(str(e) for e in ends) + ": the fit sits where the model stops having an "
                      "equilibrium (a fold of the branch, not a separation of the constants), so its sensitivities "
                      "are unbounded and its covariance means nothing: no interval is given. Leave those points "
                      "out, or fit constants that move the end of the branch past them", BranchEndWarning,
                      stacklevel=3)
    else:
        for n, (lo, hi) in calibration.intervals(0.95).items():
            if not math.isfinite(hi) or lo <= 0.0:
                flags.setdefault(n, "undetermined: no finite interval")
            elif hi / lo > DECADE:
                flags.setdefault(n, f"95 % interval spans a factor {hi / lo:.3g} (more than a decade)")
        messages = []
        if condition > CONDITION_LIMIT:
            messages.append(f"the wheel data do not determine {' and '.join(weakest)} separately (condition number "
                            f"{condition:.3g} of the normalised Jacobian, above {CONDITION_LIMIT:g}): their "
                            f"covariance is unreliable; fit fewer constants or add data that separate them (other "
                            f"loads, slips or outputs)")
        if flags:
            messages.append("poorly determined: " + "; ".join(f"{n}: {why}" for n, why in flags.items()))
        if messages:
            warnings.warn("; ".join(messages), NotIdentifiableWarning, stacklevel=3)
    calibration.identifiable = not ends and not flags and condition <= CONDITION_LIMIT
    return calibration


@dataclass
class RankedReading:
    """A reading of the paper with the cost its calibration reached (None and the error if it failed)."""

    name: str
    cost: Optional[float]
    calibration: Optional[WheelCalibration]
    error: Optional[str] = None


def rank_readings(wheel, terrain, data, fit, readings: Dict[str, ModelOptions], numerics=None, start=None,
                  threads=None, **kwargs):
    """Calibrate under each reading of the paper and rank the readings by the cost each reaches.

    Parameters
    ----------
    wheel, terrain, data, fit, numerics, start, threads
        As for `calibrate`.
    readings : mapping of str to ModelOptions
        Name -> reading.
    **kwargs
        Further arguments of `calibrate` (bounds, starts, seed).

    Returns
    -------
    list of RankedReading
        Best (lowest cost) first; readings whose fit failed last, with the error. A fit that pins a branch end
        is ranked with its cost (its calibration says so).
    """
    table = data if isinstance(data, Table) else load_wheel_data(data)
    ranked = []
    for name, options in readings.items():
        try:
            with warnings.catch_warnings():
                warnings.simplefilter("ignore", NotIdentifiableWarning)  # recorded in the calibration
                calibration = calibrate(wheel, terrain, table, fit, options, numerics, start, threads, **kwargs)
            ranked.append(RankedReading(name, calibration.cost, calibration))
        except IdentificationError as error:
            ranked.append(RankedReading(name, None, None, str(error)))
    return sorted(ranked, key=lambda r: (r.cost is None, r.cost if r.cost is not None else 0.0))


__all__ = ["BOUNDS", "CONDITION_LIMIT", "CONSTANTS", "DECADE", "END_GAP", "OUTPUTS", "BranchEnd", "RankedReading",
           "WheelCalibration", "calibrate", "load_wheel_data", "rank_readings", "subset"]
