# SPDX-License-Identifier: MIT
"""Least squares for the plate tests, and the result every fit returns.

Each fit minimises the sum of squared residuals (measured minus law) of the measured quantity in SI with
`scipy.optimize.least_squares`, over scaled unknowns (each divided by a magnitude of its starting value, so that
constants as different as kphi ~ 1e6 and c0 ~ 1e-11 have steps of the same size). The covariance is the
Gauss-Newton one, s^2 (J^T J)^-1 with s^2 = RSS / dof: independent errors of one standard deviation within a
test, and a law that is linear enough over the interval (docs/identification.md). Constants held fixed with a
covariance of their own (the quasi-static constants in the dynamic fit) add their share by the implicit-function
theorem: d(estimate)/d(fixed) = -(J^T J)^-1 J^T J_fixed.
"""

import math
from dataclasses import dataclass, field
from typing import Dict, Optional, Sequence

import numpy as np

from .errors import IdentificationError
from .table import distinct

#: The data determine no combination of the scaled unknowns whose singular value is below this fraction of the
#: largest (its variance would be 1e20 times that of the best-determined one).
_RANK_TOLERANCE = 1e-10


def _least_squares():
    try:
        from scipy.optimize import least_squares
    except ImportError:  # pragma: no cover - scipy is a test dependency
        raise ImportError("terrawheel.identify needs scipy: pip install 'terrawheel[identify]'") from None
    return least_squares


def t_quantile(level, dof):
    """The two-sided Student-t quantile of a confidence level with `dof` degrees of freedom."""
    from scipy.stats import t

    return float(t.ppf(0.5 + 0.5 * level, dof))


@dataclass
class Parameter:
    """An unknown of a fit: its name, starting value, magnitude (for scaling), bounds, and whether it may end on
    its lower bound (a constant whose zero is physical, e.g. the adhesion)."""

    name: str
    start: float
    scale: float
    lower: float = -math.inf
    upper: float = math.inf
    may_vanish: bool = False


@dataclass
class Solution:
    """Estimates and covariance of a least-squares problem."""

    values: np.ndarray  # every unknown, in the order of the parameters
    covariance: np.ndarray  # of every unknown (rows of unknowns held at a bound are 0)
    residuals: np.ndarray  # measured - law at the estimate
    dof: int
    at_bound: tuple  # names held on a bound
    cross_covariance: Optional[np.ndarray] = None  # unknowns x fixed constants


def solve(residual, parameters: Sequence[Parameter], test, fixed=None, fixed_covariance=None, sigma=None):
    """Minimise ``sum((residual(x, f) / sigma)**2)`` over the parameters x, with fixed constants f.

    Parameters
    ----------
    residual : callable
        ``residual(x, f)`` -> measured minus law (numpy array), for the unknowns x and the fixed values f.
    parameters : sequence of Parameter
    test : str
        Name of the test, for messages.
    fixed : numpy.ndarray, optional
        Values of constants the law needs but the fit does not estimate.
    fixed_covariance : numpy.ndarray, optional
        Their covariance: propagated into the covariance of the estimates.
    sigma : numpy.ndarray, optional
        The standard deviation of each residual's error, up to a common factor (the weights of the fit; the
        factor is estimated from the weighted residuals); equal errors if omitted.

    Returns
    -------
    Solution

    Raises
    ------
    IdentificationError
        If there are not more data than unknowns, an unknown without a physical zero ends on a bound, or the
        data do not determine a combination of the unknowns.
    """
    fixed = np.zeros(0) if fixed is None else np.asarray(fixed, dtype=float)
    if sigma is not None:
        measured = residual
        weight = 1.0 / np.asarray(sigma, dtype=float)

        def residual(x, f):
            return measured(x, f) * weight
    names = [p.name for p in parameters]
    scale = np.array([p.scale for p in parameters])
    lower = np.array([p.lower for p in parameters]) / scale
    upper = np.array([p.upper for p in parameters]) / scale
    inside = 1e-9 * np.maximum(1.0, np.abs(np.where(np.isfinite(lower), lower, 0.0)))
    start = np.clip(np.array([p.start for p in parameters]) / scale, lower + inside, upper - inside)
    points = residual(start * scale, fixed).size
    if points <= len(parameters):
        raise IdentificationError(f"{test}: too few points: {points} for {len(parameters)} unknowns "
                                  f"({', '.join(names)}); at least {len(parameters) + 1} are needed")
    result = _least_squares()(lambda u: residual(u * scale, fixed), start, bounds=(lower, upper), method="trf",
                              jac="3-point", x_scale=1.0, ftol=1e-14, xtol=1e-14, gtol=1e-14, max_nfev=2000)
    values = result.x * scale
    free = result.active_mask == 0
    held = [p for p, f in zip(parameters, free) if not f]
    for p in held:
        value = values[names.index(p.name)]
        if not (p.may_vanish and p.lower == 0.0 and abs(value) <= 1e-6 * p.scale):
            bound = p.lower if abs(value - p.lower) < abs(value - p.upper) else p.upper
            raise IdentificationError(f"{test}: {p.name} ran to its bound {bound:g}: the data do not follow the "
                                      f"law there (check the data and their units)")
        values[names.index(p.name)] = 0.0
    residuals = residual(values, fixed)  # weighted
    dof = points - int(free.sum())
    s2 = float(residuals @ residuals) / dof
    # J_u = d residual / d(x / scale) = U S V^T: the covariance of x is s^2 D V S^-2 V^T D, D = diag(scale)
    _, sv, vt = np.linalg.svd(result.jac[:, free], full_matrices=False)
    if sv.size and not sv[-1] > _RANK_TOLERANCE * sv[0]:
        weights = np.abs(vt[-1])
        worst = [n for n, w in zip(np.array(names)[free], weights) if w > 0.3 * weights.max()]
        raise IdentificationError(f"{test}: the data do not determine {' and '.join(worst)} separately")
    d = scale[free]
    inverse = np.outer(d, d) * ((vt.T / sv**2) @ vt)  # (J_x^T J_x)^-1
    covariance = np.zeros((len(parameters), len(parameters)))
    covariance[np.ix_(free, free)] = s2 * inverse
    cross = None
    if fixed.size and fixed_covariance is not None:
        fixed_covariance = np.asarray(fixed_covariance, dtype=float)
        fscale = np.where(fixed != 0.0, np.abs(fixed), 1.0)
        jac_fixed = _jacobian(lambda f: residual(values, f), fixed, fscale)
        jac_free = result.jac[:, free] / d  # d residual / d x
        sensitivity = np.zeros((len(parameters), fixed.size))  # d estimate / d fixed
        sensitivity[free] = -inverse @ (jac_free.T @ jac_fixed)
        covariance = covariance + sensitivity @ fixed_covariance @ sensitivity.T
        cross = sensitivity @ fixed_covariance
    covariance = 0.5 * (covariance + covariance.T)  # exactly symmetric despite round-off
    if sigma is not None:
        residuals = measured(values, fixed)
    return Solution(values, covariance, residuals, dof, tuple(p.name for p in held), cross)


#: The error models of the plate tests: the measured quantity's errors of one standard deviation for every record
#: ("constant"), or proportional to the measured value ("proportional", floored at `PROPORTIONAL_FLOOR` of the
#: largest reading so that readings near zero keep a finite weight); a ``sigma <quantity>`` column gives each
#: record its own.
ERROR_MODELS = ("constant", "proportional")
PROPORTIONAL_FLOOR = 0.02


def record_sigma(table, key, error_model, test):
    """The sigma of each record of the measured column `key` (up to a common factor), or None for equal errors:
    the ``sigma_<key>`` column if given, else the error model.

    Raises
    ------
    IdentificationError
        For an unknown error model, or a sigma column together with the proportional model.
    """
    if error_model not in ERROR_MODELS:
        raise IdentificationError(f"{test}: error_model = {error_model!r} is invalid: one of "
                                  f"{', '.join(ERROR_MODELS)}")
    given = table.columns.get(f"sigma_{key}")
    if given is not None:
        if error_model != "constant":
            raise IdentificationError(f"{test}: a 'sigma {key.replace('_', ' ')}' column and "
                                      f"error_model = {error_model!r}: give one of them")
        return given
    if error_model == "proportional":
        y = np.abs(table.columns[key])
        return np.maximum(y, PROPORTIONAL_FLOOR * y.max())
    return None


def _jacobian(fun, x, scale, step=1e-6):
    """Central-difference Jacobian of fun at x, with steps `step` times `scale`."""
    columns = []
    for k in range(x.size):
        h = step * scale[k]
        up, down = x.copy(), x.copy()
        up[k] += h
        down[k] -= h
        columns.append((fun(up) - fun(down)) / (2.0 * h))
    return np.column_stack(columns)


class Estimates:
    """What every fit's result offers over its `names`, `values`, weighted `residuals` and `dof`."""

    def __getitem__(self, name):
        return float(self.values[self.names.index(name)])

    @property
    def constants(self):
        """dict of str to float: name -> estimate (SI)."""
        return {n: float(v) for n, v in zip(self.names, self.values)}

    def __repr__(self):
        """The estimates and the degrees of freedom on one line; `summary()` gives the table, `to_dict()` all."""
        head = f"test={self.test!r}, " if hasattr(self, "test") else ""
        values = ", ".join(f"{n}={v:.6g}" for n, v in zip(self.names, self.values))
        return f"{type(self).__name__}({head}{values}, dof={self.dof})"


@dataclass(repr=False)  # Estimates.__repr__: one line, not the residuals
class FitResult(Estimates):
    """The constants of one plate test, in SI, with their uncertainty.

    Attributes
    ----------
    test : str
        ``"plate"``, ``"dynamic"``, ``"traction"`` or ``"slip-sinkage"``.
    names : tuple of str
        The constants (fields of `terrawheel.Terrain`).
    values : numpy.ndarray
        Their estimates in SI.
    covariance : numpy.ndarray
        Their covariance (SI); a constant held on its lower bound (`at_bound`) has a zero row and column.
    residuals : numpy.ndarray
        Measured minus fitted value of the measured quantity, per data row [SI unit of `quantity`].
    dof : int
        Degrees of freedom of the residuals: rows minus estimated unknowns (including nuisance unknowns).
    quantity : tuple of (str, str)
        The fitted quantity and its SI unit, e.g. ``("pressure", "Pa")``.
    table : Table
        The data, in SI.
    at_bound : tuple of str
        Constants that the data put on their physical zero (e.g. ``ca`` of a cohesionless soil): held there.
    extras : dict
        Test metadata and results that are not constants (e.g. ``v0``, ``rate_speed_min``).
    """

    test: str
    names: tuple
    values: np.ndarray
    covariance: np.ndarray
    residuals: np.ndarray
    dof: int
    quantity: tuple
    table: object = field(repr=False)
    at_bound: tuple = ()
    extras: Dict[str, object] = field(default_factory=dict)


    @property
    def standard_errors(self):
        """dict of str to float: name -> standard error (SI)."""
        return {n: float(math.sqrt(max(v, 0.0))) for n, v in zip(self.names, np.diag(self.covariance))}

    @property
    def correlation(self):
        """numpy.ndarray: the correlation matrix (NaN in the rows of constants held on a bound)."""
        sd = np.sqrt(np.clip(np.diag(self.covariance), 0.0, None))
        with np.errstate(invalid="ignore", divide="ignore"):
            return self.covariance / np.outer(sd, sd)

    @property
    def residual_std(self):
        """float: the standard deviation of the measurement errors, sqrt(RSS / dof) [SI unit of `quantity`]."""
        return float(math.sqrt(self.residuals @ self.residuals / self.dof))

    def intervals(self, level=0.95):
        """Confidence intervals: estimate -/+ t(level, dof) standard error.

        Parameters
        ----------
        level : float, default 0.95

        Returns
        -------
        dict of str to tuple of (float, float)
        """
        if not 0.0 < level < 1.0:
            raise ValueError(f"level = {level!r} is invalid: must be in (0, 1)")
        t = t_quantile(level, self.dof)
        se = self.standard_errors
        return {n: (v - t * se[n], v + t * se[n]) for n, v in self.constants.items()}

    def summary(self, level=0.95):
        """A Markdown table of the constants (SI and the paper's units), standard errors and intervals, and the
        fit quality.

        Returns
        -------
        str
        """
        from .report import constants_table

        return constants_table(self, level)

    def to_dict(self):
        """The result as plain data (JSON-serialisable): constants, standard errors, covariance, correlation,
        degrees of freedom, residual standard deviation, extras, sources.

        Returns
        -------
        dict
        """
        corr = self.correlation
        return {
            "test": self.test,
            "names": list(self.names),
            "values": [float(v) for v in self.values],
            "standard_errors": [self.standard_errors[n] for n in self.names],
            "covariance": self.covariance.tolist(),
            "correlation": [[None if math.isnan(c) else float(c) for c in row] for row in corr],
            "dof": int(self.dof),
            "points": int(self.residuals.size),
            "residual_std": self.residual_std,
            "quantity": list(self.quantity),
            "at_bound": list(self.at_bound),
            "extras": {k: v for k, v in self.extras.items() if v is None or isinstance(v, (int, float, str, list, dict))},
            "sources": list(self.table.sources),
        }

    def figure(self):
        """Data, fitted law and residuals (matplotlib, no display needed).

        Returns
        -------
        matplotlib.figure.Figure
        """
        from matplotlib.figure import Figure

        figure = Figure(figsize=(6.4, 5.6), layout="constrained")
        data, residuals = figure.subplots(2, 1, sharex=True, height_ratios=(3, 1))
        self._draw(data, residuals)
        residuals.axhline(0.0, color="0.5", lw=0.8)
        data.legend(fontsize="small")
        return figure

    def _draw(self, data, residuals):
        """Draw the data and the fitted law on `data`, the residuals on `residuals`: each test's fit class overrides
        this (the base class draws nothing of its own)."""
        raise NotImplementedError

    def _draw_curves(self, data, residuals, x, y, by, scale, label):
        """Each curve of the table (its rows at one value of `by`): y(x) measured as points and `predict`ed as a
        line on `data`, its residuals on `residuals`, one colour per distinct value of `by`; x drawn in cm, y and
        the residuals times `scale`, `label(value of by)` in the legend."""
        levels = distinct(by)
        for rows in self.table.curves:
            level = by[rows[0]]
            colour = f"C{int(np.argmin([abs(v - level) for v in levels])) % 10}"
            data.plot(x[rows] * 100, y[rows] * scale, "o", ms=3, color=colour, label=label(level))
            dense = np.linspace(0.0, x[rows].max(), 100)
            data.plot(dense * 100, self.predict(dense, level) * scale, "-", color=colour, lw=1)
            residuals.plot(x[rows] * 100, self.residuals[rows] * scale, "o", ms=3, color=colour)


__all__ = ["ERROR_MODELS", "FitResult", "Parameter", "Solution", "record_sigma", "solve", "t_quantile"]
