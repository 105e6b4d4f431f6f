# SPDX-License-Identifier: MIT
"""Uncertainty bands over slip from a terrain and the covariance of its constants (docs/identification.md,
"Uncertainty").

Of Muro's model (a `Solver`: the terrain constants) or of the Wong-Reece model (a `terrawheel.WongReece`: its
soil constants and c1, c2). Two ways, which agree while the outputs are close to linear in the constants over their
spread:

- `monte_carlo`: draws of the constants from the normal distribution of that mean and covariance (seeded, so
  reproducible), each draw solved at every slip as a case of `terrawheel.cases.solve_cases` (or on a cluster,
  `terrawheel.cluster`); per slip the mean, standard deviation and quantiles of the converged draws;
- `linearised`: the standard deviation sqrt(g^T C g) from the exact sensitivities g = d output / d constant at the
  terrain itself, and normal quantiles about the nominal value.

`compare` gives, per slip, how far the Monte Carlo mean and standard deviation are from the linearised ones in
Monte Carlo standard errors.
"""

import math
import warnings
from dataclasses import dataclass
from typing import Dict, Optional, Sequence

import numpy as np

from . import cases as _cases
from ._core import Sensitivities, Terrain, sensitivity_parameters
from .solver import Solver

#: The outputs of the bands by default: the effective driving force, the sinkage, the tractive efficiency.
OUTPUTS = ("td", "s", "efficiency")
#: The constants whose uncertainty can be propagated (the terrain constants of the sensitivities).
CONSTANTS = tuple(sensitivity_parameters[3:])


@dataclass
class Bands:
    """Uncertainty bands of outputs over slip.

    Attributes
    ----------
    method : str
        ``"monte-carlo"`` or ``"linearised"``.
    slips : numpy.ndarray
    outputs : tuple of str
    levels : tuple of float
        The probabilities of the quantiles.
    nominal : dict of str to numpy.ndarray
        Each output at the terrain itself (NaN where it has no equilibrium).
    mean, std : dict of str to numpy.ndarray
        Per output and slip: the Monte Carlo mean and standard deviation of the converged draws, or the nominal
        value and sqrt(g^T C g).
    quantiles : dict of str to numpy.ndarray
        Per output, shape (len(levels), len(slips)).
    converged : numpy.ndarray
        Per slip, the number of converged draws (Monte Carlo), or 1/0 (linearised).
    draws : int
        Draws of the ensemble (0 for the linearised bands).
    seed : int or None
    names : tuple of str
        The constants with a nonzero variance: those propagated.
    """

    method: str
    slips: np.ndarray
    outputs: tuple
    levels: tuple
    nominal: Dict[str, np.ndarray]
    mean: Dict[str, np.ndarray]
    std: Dict[str, np.ndarray]
    quantiles: Dict[str, np.ndarray]
    converged: np.ndarray
    draws: int
    seed: Optional[int]
    names: tuple

    def standard_error(self, output):
        """Monte Carlo standard errors of the mean and of the standard deviation of `output`, per slip.

        Returns
        -------
        tuple of numpy.ndarray
            std / sqrt(n) and std / sqrt(2 (n - 1)), n the converged draws.
        """
        n = self.converged.astype(float)
        with np.errstate(divide="ignore", invalid="ignore"):
            return self.std[output] / np.sqrt(n), self.std[output] / np.sqrt(2.0 * (n - 1.0))

    def to_records(self):
        """One dict per slip: slip, converged, then per output nominal, mean, std and each quantile
        (``td_q0.05``, ...), SI.

        Returns
        -------
        list of dict
        """
        rows = []
        for k, slip in enumerate(self.slips):
            row = {"slip": float(slip), "converged": int(self.converged[k])}
            for out in self.outputs:
                row[f"{out}_nominal"] = float(self.nominal[out][k])
                row[f"{out}_mean"] = float(self.mean[out][k])
                row[f"{out}_std"] = float(self.std[out][k])
                for level, q in zip(self.levels, self.quantiles[out][:, k]):
                    row[f"{out}_q{level:g}"] = float(q)
            rows.append(row)
        return rows

    def to_dict(self):
        """Plain data (JSON-serialisable; NaN as None).

        Returns
        -------
        dict
        """
        def plain(x):
            return None if isinstance(x, float) and math.isnan(x) else x

        return {"method": self.method, "draws": self.draws, "seed": self.seed, "levels": list(self.levels),
                "constants": list(self.names), "outputs": list(self.outputs),
                "points": [{k: plain(v) for k, v in row.items()} for row in self.to_records()]}


def _model_of(solver):
    """(value of a constant by name, the constants that can be propagated, the outputs with sensitivities) of a
    Solver (Muro's model) or a `terrawheel.WongReece`."""
    if hasattr(solver, "terrain"):
        from ._core import sensitivity_outputs

        return (lambda n: getattr(solver.terrain, n)), CONSTANTS, tuple(sensitivity_outputs)
    from .wong_reece import OUTPUTS as wong_reece_outputs

    options, soil = solver.options, solver.soil
    return ((lambda n: getattr(options if n in ("c1", "c2") else soil, n)), tuple(solver.parameters[2:]),
            wong_reece_outputs)


def _propagated(terrain, covariance, names, value=None, constants=CONSTANTS):
    """(names, mean, covariance) of the constants with a nonzero variance, checked; `value` gives a constant's
    value by name (the terrain's if omitted), `constants` those that can be propagated."""
    value = (lambda n: getattr(terrain, n)) if value is None else value
    covariance = np.asarray(covariance, dtype=float)
    names = tuple(Terrain.fields if names is None and constants is CONSTANTS
                  and covariance.shape == (len(Terrain.fields),) * 2 else constants if names is None else names)
    if covariance.shape != (len(names), len(names)):
        raise ValueError(f"covariance has shape {covariance.shape}: must be ({len(names)}, {len(names)}) for the "
                         f"constants {', '.join(names)}")
    if not np.all(np.isfinite(covariance)) or not np.allclose(covariance, covariance.T, rtol=1e-9, atol=0.0):
        raise ValueError("covariance must be finite and symmetric")
    keep = [k for k, n in enumerate(names) if covariance[k, k] != 0.0]
    for k in keep:
        if names[k] not in constants:
            raise ValueError(f"{names[k]} has a variance but is not a constant that can be propagated "
                             f"(one of {', '.join(constants)})")
    out = tuple(names[k] for k in keep)
    sub = covariance[np.ix_(keep, keep)]
    if np.linalg.eigvalsh(sub).min() < -1e-9 * max(np.abs(np.diag(sub)).max(), 0.0):
        raise ValueError("covariance is not positive semi-definite")
    return out, np.array([value(n) for n in out], dtype=float), sub


def _slips(slips):
    slips = np.asarray(slips, dtype=float)
    if slips.ndim != 1 or slips.size == 0:
        raise ValueError(f"slips must be a non-empty 1-D array, got shape {slips.shape}")
    return slips


def _check_outputs(outputs, known=None):
    from ._core import sensitivity_outputs

    known = tuple(sensitivity_outputs) if known is None else tuple(known)
    for out in outputs:
        if out not in known:
            raise ValueError(f"output {out!r} is invalid: must be one of {known}")
    return tuple(outputs)


def _check_levels(levels):
    levels = tuple(float(q) for q in levels)
    for q in levels:
        if not 0.0 < q < 1.0:
            raise ValueError(f"quantile level {q!r} is invalid: must be in (0, 1)")
    return levels


def draw_terrains(terrain, covariance, draws, seed, names=None):
    """Draws of the constants from the normal distribution with mean `terrain` and the given covariance.

    Parameters
    ----------
    terrain : Terrain
    covariance : array_like
        Over `names`.
    draws : int
    seed : int
        Seed of ``numpy.random.default_rng``: the same seed gives the same draws.
    names : sequence of str, optional
        The rows of `covariance`: `Terrain.fields` for a 17 x 17 matrix (e.g. `TerrainFit.covariance`), the 15
        terrain constants for a 15 x 15 one, if omitted.

    Returns
    -------
    dict of str to numpy.ndarray
        Constant -> its `draws` values, for the constants with a nonzero variance.
    """
    return _draw(_propagated(terrain, covariance, names), draws, seed)


def _draw(propagated, draws, seed):
    """Constant -> its draws, from (names, mean, covariance) of `_propagated`."""
    names, mean, cov = propagated
    if not (isinstance(draws, (int, np.integer)) and draws >= 2):
        raise ValueError(f"draws = {draws!r} is invalid: must be an integer >= 2")
    w, v = np.linalg.eigh(cov)
    root = v * np.sqrt(np.clip(w, 0.0, None))
    z = np.random.default_rng(seed).standard_normal((int(draws), len(names)))
    values = mean + z @ root.T
    return {n: values[:, k] for k, n in enumerate(names)}


def monte_carlo(solver, covariance, slips, names=None, draws=1000, seed=0, levels=(0.05, 0.5, 0.95),
                outputs=None, threads=None, solve=None):
    """Monte Carlo bands: every draw of the constants solved at every slip.

    Parameters
    ----------
    solver : Solver or WongReece
        The wheel, the terrain (the mean of the draws), the options and the numerics; or a Wong-Reece model,
        whose soil constants and c1, c2 are drawn (`names`: those of its sensitivities, ``solver.parameters[2:]``).
    covariance : array_like
        Covariance of the constants (SI) over `names`; constants with zero variance are held.
    slips : array_like
    names : sequence of str, optional
        See `draw_terrains`.
    draws : int, default 1000
    seed : int, default 0
    levels : sequence of float, default (0.05, 0.5, 0.95)
        Probabilities of the quantiles.
    outputs : sequence of str, optional
        Default ("td", "s", "efficiency"); ("td", "qd", "wheel_sinkage") for a Wong-Reece model.
    threads : int, optional
        Threads of the local batch.
    solve : callable, optional
        ``solve(wheel, terrain, cases, options, numerics)`` -> SweepResult, e.g. `terrawheel.cluster.Runner`;
        `terrawheel.cases.solve_cases` on `threads` threads if omitted (Muro's model only).

    Returns
    -------
    Bands
        A draw without an equilibrium at a slip (or outside the valid range of a constant) is left out of that
        slip's statistics; `converged` counts the others.
    """
    value, constants, known = _model_of(solver)
    outputs = _default_outputs(solver) if outputs is None else outputs
    slips, outputs, levels = _slips(slips), _check_outputs(outputs, known), _check_levels(levels)
    values = _draw(_propagated(None, covariance, names, value, constants), draws, seed)
    nominal = solver.sweep(slips, threads=threads)
    if not hasattr(solver, "terrain"):
        ok, arrays = _wong_reece_draws(solver, values, slips, outputs, draws, threads)
    else:
        columns = {"slip": np.tile(slips, draws)}  # draw-major: the slips of one terrain are consecutive
        columns.update({n: np.repeat(v, slips.size) for n, v in values.items()})
        problem = (solver.wheel.copy(), solver.terrain.copy(), solver.options.copy(), solver.numerics.copy())
        if solve is None:
            result = _cases.solve_cases(*problem[:2], columns, *problem[2:], threads=threads)
        else:
            result = solve(problem[0], problem[1], columns, problem[2], problem[3])
        ok = result.converged.reshape(draws, slips.size)
        arrays = {out: getattr(result, out).reshape(draws, slips.size) for out in outputs}
    mean, std, quantiles = {}, {}, {}
    for out in outputs:
        y = np.where(ok, arrays[out], np.nan)
        with warnings.catch_warnings():  # a slip where no draw converged is NaN, by design
            warnings.simplefilter("ignore", RuntimeWarning)
            mean[out] = np.nanmean(y, axis=0)
            std[out] = np.nanstd(y, axis=0, ddof=1)
            quantiles[out] = np.nanquantile(y, levels, axis=0)
    return Bands("monte-carlo", slips, outputs, levels, {o: getattr(nominal, o) for o in outputs}, mean, std,
                 quantiles, ok.sum(axis=0), int(draws), seed, tuple(values))


def linearised(solver, covariance, slips, names=None, levels=(0.05, 0.5, 0.95), outputs=None, threads=None):
    """Linearised bands: sqrt(g^T C g) with the exact sensitivities g at the terrain, normal quantiles.

    Parameters
    ----------
    solver, covariance, slips, names, levels, outputs, threads
        As for `monte_carlo`.

    Returns
    -------
    Bands
    """
    from statistics import NormalDist

    value, constants, known = _model_of(solver)
    outputs = _default_outputs(solver) if outputs is None else outputs
    slips, outputs, levels = _slips(slips), _check_outputs(outputs, known), _check_levels(levels)
    names, _, cov = _propagated(None, covariance, names, value, constants)
    sweep = solver.sweep(slips, threads=threads, sensitivities=Sensitivities.ALL)
    z = np.array([NormalDist().inv_cdf(q) for q in levels])
    nominal, std, quantiles = {}, {}, {}
    for out in outputs:
        g = np.column_stack([sweep.derivative(out, n) for n in names]) if names else np.zeros((slips.size, 0))
        nominal[out] = getattr(sweep, out)
        std[out] = np.sqrt(np.einsum("ki,ij,kj->k", g, cov, g))
        quantiles[out] = nominal[out] + z[:, None] * std[out]
    return Bands("linearised", slips, outputs, levels, nominal, dict(nominal), std, quantiles,
                 sweep.converged.astype(int), 0, None, names)


def _default_outputs(solver):
    return OUTPUTS if hasattr(solver, "terrain") else ("td", "qd", "wheel_sinkage")


def _wong_reece_draws(model, values, slips, outputs, draws, threads):
    """(converged, output -> array draws x slips) of a Wong-Reece model at every draw of its constants (a draw
    outside the valid ranges counts as not converged)."""
    from .identify.models import WongReece

    family = WongReece(model.wheel, model)
    names = tuple(values)
    ok = np.zeros((draws, slips.size), dtype=bool)
    arrays = {out: np.full((draws, slips.size), np.nan) for out in outputs}
    for k in range(draws):
        drawn = family.build(names, [values[n][k] for n in names])
        if drawn is None:
            continue
        sweep = drawn.sweep(slips, threads=threads)
        ok[k] = sweep.converged
        for out in outputs:
            arrays[out][k] = getattr(sweep, out)
    return ok, arrays


def compare(mc, linear):
    """How far the Monte Carlo bands are from the linearised ones, in Monte Carlo standard errors.

    Parameters
    ----------
    mc : Bands
        From `monte_carlo`.
    linear : Bands
        From `linearised`, on the same slips.

    Returns
    -------
    dict of str to dict
        Per output: 'mean' = (MC mean - nominal) / (std / sqrt(n)) and 'std' = (MC std - linearised std) /
        (std / sqrt(2 (n - 1))), arrays over slip.
    """
    if not np.array_equal(mc.slips, linear.slips):
        raise ValueError("the bands are over different slips")
    out = {}
    for name in mc.outputs:
        se_mean, se_std = mc.standard_error(name)
        with np.errstate(divide="ignore", invalid="ignore"):
            out[name] = {"mean": (mc.mean[name] - linear.nominal[name]) / se_mean,
                         "std": (mc.std[name] - linear.std[name]) / se_std}
    return out


def relative_covariance(terrain, spread, names: Sequence[str]):
    """A diagonal covariance of the given constants, each with a standard deviation of `spread` times its value.

    Parameters
    ----------
    terrain : Terrain
    spread : float
        Relative standard deviation, e.g. 0.01.
    names : sequence of str

    Returns
    -------
    numpy.ndarray
        Over `CONSTANTS` (15 x 15).
    """
    if not (math.isfinite(spread) and spread >= 0.0):
        raise ValueError(f"spread = {spread!r} is invalid: must be finite and >= 0")
    cov = np.zeros((len(CONSTANTS), len(CONSTANTS)))
    for n in names:
        if n not in CONSTANTS:
            raise ValueError(f"{n!r} is not a terrain constant (one of {', '.join(CONSTANTS)})")
        k = CONSTANTS.index(n)
        cov[k, k] = (spread * getattr(terrain, n)) ** 2
    return cov


__all__ = ["Bands", "CONSTANTS", "OUTPUTS", "compare", "draw_terrains", "linearised", "monte_carlo",
           "relative_covariance"]
