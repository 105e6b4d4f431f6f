# SPDX-License-Identifier: MIT
"""Cross-validation of wheel-level calibrations: each model is calibrated on part of the slips and predicts the
slips held out, and so does linear interpolation of the same data (docs/identification.md, "Cross-validation").

A fold holds out every row at some slips (at every load): leave-one-slip-out holds out one distinct slip per fold,
k-fold a seeded random partition of the distinct slips into k groups, and explicit folds the slips given. Measured
slips of repeated trials differ a little: slips closer than `SLIP_TOLERANCE` to their neighbour count as one. The
held-out error of a value is (measured - predicted) / sigma, with the sigma of its column (1 when the data give
none). A value the model cannot predict (its fit failed, or the calibrated terrain has no equilibrium at the
held-out point) is counted as a failure, not given an error. Linear interpolation predicts a held-out slip from
the training rows of the same load (the mean of each slip group), linearly extrapolated beyond the first or last
of them (constant from a single one).
"""

import math
import warnings
from dataclasses import dataclass, field
from typing import Dict, List, Optional, Sequence

import numpy as np

from .._core import ModelOptions
from .errors import IdentificationError, NotIdentifiableWarning
from .table import Table
from .wheel import OUTPUTS, calibrate, load_wheel_data, subset

#: The name of the interpolation baseline among the scores.
INTERPOLATION = "interpolation"
#: Sorted slips closer than this to their neighbour are one slip of the folds (repeated trials).
SLIP_TOLERANCE = 5e-3


@dataclass
class Candidate:
    """A model to cross-validate: what is fitted to the training slips, and how.

    Attributes
    ----------
    name : str
    base : Terrain or WongReece
        The starting model: a terrain (Muro's model) or a `terrawheel.WongReece` (its soil, c1 and c2); its
        constants not in `fit` are held.
    fit : tuple of str
        The constants fitted in each fold.
    options : ModelOptions, optional
        The reading of the paper (Muro's model).
    kwargs : dict
        Further arguments of `calibrate` (start, bounds, starts, seed, numerics).
    """

    name: str
    base: object
    fit: tuple
    options: Optional[ModelOptions] = None
    kwargs: Dict[str, object] = field(default_factory=dict)

    def calibrate(self, wheel, table, threads):
        """(calibration, the calibrated model) on the training table."""
        calibration = calibrate(wheel, self.base, table, self.fit, self.options, threads=threads, **self.kwargs)
        return calibration, calibration.model


def muro_readings(terrain, fit, readings, **kwargs):
    """Candidates of Muro's model, one per reading of the paper.

    Parameters
    ----------
    terrain : Terrain
    fit : sequence of str
    readings : mapping of str to ModelOptions
        Name -> reading.
    **kwargs
        Arguments of `calibrate` (start, bounds, starts, seed, numerics).

    Returns
    -------
    list of Candidate
    """
    return [Candidate(name, terrain, tuple(fit), options, dict(kwargs)) for name, options in readings.items()]


@dataclass
class Score:
    """The held-out errors of one model over all folds.

    Attributes
    ----------
    name : str
    errors : numpy.ndarray
        (measured - predicted) / sigma of every held-out value, output by output, in the order of `rows`; NaN
        where the model gave no prediction.
    rows : numpy.ndarray
        The data row of each error.
    outputs : tuple of str
        The output of each error.
    notes : list of str
        Per fold, what went wrong (a failed fit, a pinned branch end, a held-out point without equilibrium).
    """

    name: str
    errors: np.ndarray
    rows: np.ndarray
    outputs: tuple
    notes: List[str] = field(default_factory=list)

    @property
    def failures(self):
        """int: held-out values without a prediction."""
        return int(np.count_nonzero(~np.isfinite(self.errors)))

    @property
    def sum_of_squares(self):
        """float: the sum of the squared held-out errors of the values predicted, in sigma units."""
        e = self.errors[np.isfinite(self.errors)]
        return float(e @ e)

    @property
    def rms(self):
        """float: the root-mean-square held-out error of the values predicted, in sigma units."""
        e = self.errors[np.isfinite(self.errors)]
        return float(math.sqrt(e @ e / e.size)) if e.size else math.nan

    def by_output(self):
        """dict of str to float: output -> its sum of squared held-out errors."""
        out = {}
        for name in dict.fromkeys(self.outputs):
            e = self.errors[(np.asarray(self.outputs) == name) & np.isfinite(self.errors)]
            out[name] = float(e @ e)
        return out


@dataclass
class CrossValidation:
    """Held-out errors of each model and of linear interpolation.

    Attributes
    ----------
    scheme : str
        ``"leave-one-slip-out"``, ``"k-fold"`` or ``"explicit"``.
    folds : list of tuple of float
        The slips held out by each fold.
    outputs : tuple of str
        The measured outputs.
    scores : dict of str to Score
        Model name -> its score; `INTERPOLATION` -> the interpolation's.
    """

    scheme: str
    folds: list
    outputs: tuple
    scores: Dict[str, Score]

    def table(self):
        """Markdown: per model (best first) the held-out sum of squares (in sigma units), its share per output,
        the RMS error and the failures."""
        lines = [f"| model | held-out sum of squares | {' | '.join(self.outputs)} | RMS [sigma] | failures |",
                 "|---" * (len(self.outputs) + 4) + "|"]
        for name, score in rank_models(self):
            parts = score.by_output()
            lines.append(f"| {name} | {score.sum_of_squares:.4g} | "
                         + " | ".join(f"{parts[o]:.4g}" for o in self.outputs)
                         + f" | {score.rms:.3g} | {score.failures} |")
        return "\n".join(lines)

    def to_dict(self):
        """Plain data (JSON-serialisable)."""
        return {"scheme": self.scheme, "folds": [list(f) for f in self.folds], "outputs": list(self.outputs),
                "scores": {n: {"sum_of_squares": s.sum_of_squares, "rms": None if math.isnan(s.rms) else s.rms,
                               "failures": s.failures, "by_output": s.by_output(), "notes": list(s.notes)}
                           for n, s in self.scores.items()}}


def rank_models(validation):
    """The models of a cross-validation, best first: fewest failures, then smallest held-out sum of squares.

    Parameters
    ----------
    validation : CrossValidation

    Returns
    -------
    list of (str, Score)
    """
    return sorted(validation.scores.items(), key=lambda item: (item[1].failures, item[1].sum_of_squares))


def slip_groups(slips, tolerance=SLIP_TOLERANCE):
    """(group of each row, mean slip of each group): sorted slips closer than `tolerance` to their neighbour are
    one group."""
    slips = np.asarray(slips, dtype=float)
    order = np.argsort(slips, kind="stable")
    group = np.empty(slips.size, dtype=int)
    label = 0
    for k, row in enumerate(order):
        if k and slips[row] - slips[order[k - 1]] >= tolerance:
            label += 1
        group[row] = label
    return group, np.array([slips[group == g].mean() for g in range(label + 1)])


def folds_of(slips, scheme="leave-one-slip-out", k=5, seed=0):
    """The held-out slip groups of each fold (`slip_groups`).

    Parameters
    ----------
    slips : array_like
        The slip of every data row.
    scheme : {"leave-one-slip-out", "k-fold"} or sequence of sequences of float
        Explicit folds: each a set of held-out slips (each must be a slip of the data).
    k : int, default 5
        Folds of the k-fold scheme (at most the number of distinct slips).
    seed : int, default 0
        Of the k-fold partition.

    Returns
    -------
    (str, list of tuple of int, numpy.ndarray, numpy.ndarray)
        The scheme's name, the groups held out by each fold, the group of each row and the mean slip of each
        group.
    """
    group, means = slip_groups(slips)
    distinct = list(range(means.size))
    if len(distinct) < 3:
        raise IdentificationError(f"cross-validation needs at least 3 distinct slips; the data have {len(distinct)}")
    if isinstance(scheme, str):
        if scheme == "leave-one-slip-out":
            return scheme, [(g,) for g in distinct], group, means
        if scheme == "k-fold":
            if not (isinstance(k, (int, np.integer)) and 2 <= k <= len(distinct)):
                raise IdentificationError(f"k = {k!r} is invalid: must be an integer in [2, {len(distinct)}] (the "
                                          f"distinct slips)")
            order = np.random.default_rng(seed).permutation(len(distinct))
            return scheme, [tuple(sorted(int(i) for i in part)) for part in np.array_split(order, k)], group, means
        raise IdentificationError(f"scheme = {scheme!r} is invalid: 'leave-one-slip-out', 'k-fold' or a list of "
                                  f"folds (each a list of held-out slips)")
    folds = []
    for fold in scheme:
        held = [int(np.argmin(np.abs(means - float(s)))) for s in fold]
        if not held or any(abs(means[g] - float(s)) >= SLIP_TOLERANCE for g, s in zip(held, fold)):
            raise IdentificationError(f"fold {list(fold)!r}: every held-out slip must be a slip of the data "
                                      f"({', '.join(f'{s:.4g}' for s in means)})")
        folds.append(tuple(sorted(set(held))))
    return "explicit", folds, group, means


def _sigma_of(table, output):
    return table.columns.get(f"sigma_{output}", np.ones(len(table)))


def interpolate(table, train, held, output, group=None):
    """Linear interpolation in slip of `output` at the held-out rows, from the training rows of the same load (the
    mean of each slip group: repeated trials), linearly extrapolated beyond them, constant from one group, NaN
    from none."""
    c = table.columns
    group = slip_groups(c["slip"])[0] if group is None else group
    out = np.full(len(held), math.nan)
    for k, row in enumerate(held):
        same = np.array([r for r in train if c["load"][r] == c["load"][row]], dtype=int)
        if not same.size:
            continue
        labels = np.unique(group[same])
        x = np.array([c["slip"][same][group[same] == g].mean() for g in labels])
        y = np.array([c[output][same][group[same] == g].mean() for g in labels])
        order = np.argsort(x)
        x, y = x[order], y[order]
        if x.size == 1:
            out[k] = float(y[0])
            continue
        s = c["slip"][row]
        j = int(np.clip(np.searchsorted(x, s) - 1, 0, x.size - 2))  # the bracketing (or nearest end) segment
        out[k] = float(y[j] + (y[j + 1] - y[j]) * (s - x[j]) / (x[j + 1] - x[j]))
    return out


def cross_validate(wheel, data, models: Sequence[Candidate], scheme="leave-one-slip-out", k=5, seed=0,
                   threads=None):
    """Held-out errors of each calibrated model, and of linear interpolation, over folds of the slips.

    Parameters
    ----------
    wheel : Wheel
        The tested wheel.
    data : str, os.PathLike, pandas.DataFrame, Mapping, list of them, or Table
        The wheel tests (`load_wheel_data`).
    models : sequence of Candidate
        The models (e.g. `muro_readings`), each calibrated afresh in every fold.
    scheme : {"leave-one-slip-out", "k-fold"} or sequence of sequences of float, default "leave-one-slip-out"
        See `folds_of`.
    k, seed : int
        Of the k-fold scheme.
    threads : int, optional

    Returns
    -------
    CrossValidation
        With a `Score` per model and one named `INTERPOLATION`.
    """
    table = data if isinstance(data, Table) else load_wheel_data(data)
    outputs = tuple(o for o in OUTPUTS if o in table.columns)
    name, folds, group, means = folds_of(table.columns["slip"], scheme, k, seed)
    names = [m.name for m in models]
    if INTERPOLATION in names or len(set(names)) != len(names):
        raise IdentificationError(f"the models need distinct names other than {INTERPOLATION!r}: {names}")
    c = table.columns
    speed = c.get("peripheral_speed", np.full(len(table), wheel.peripheral_speed))
    errors = {n: [] for n in (*names, INTERPOLATION)}
    notes = {n: [] for n in errors}
    rows, labels = [], []
    for fold in folds:
        held = np.flatnonzero(np.isin(group, fold))
        train = np.flatnonzero(~np.isin(group, fold))
        for output in outputs:
            rows.append(held)
            labels += [output] * held.size
            sigma = _sigma_of(table, output)[held]
            errors[INTERPOLATION].append((c[output][held] - interpolate(table, train, held, output, group)) / sigma)
        for model in models:
            where = f"fold of slip {', '.join(f'{means[g]:.4g}' for g in fold)}"
            try:
                with warnings.catch_warnings(record=True) as caught:
                    warnings.simplefilter("always", NotIdentifiableWarning)
                    calibration, solver = model.calibrate(wheel, subset(table, train), threads)
                if calibration.pinned:
                    notes[model.name].append(f"{where}: the fit pins a branch end ({calibration.branch_ends[0]})")
                elif caught:
                    notes[model.name].append(f"{where}: {caught[0].message}")
                sweep = solver.solve_batch(c["slip"][held], c["load"][held], speed[held], threads=threads)
                for output in outputs:
                    predicted = np.where(sweep.converged, getattr(sweep, output), math.nan)
                    errors[model.name].append((c[output][held] - predicted) / _sigma_of(table, output)[held])
                if not sweep.converged.all():
                    notes[model.name].append(f"{where}: no equilibrium at {int((~sweep.converged).sum())} held-out "
                                             f"points ({sweep.status_text[int(np.flatnonzero(~sweep.converged)[0])]})")
            except IdentificationError as error:
                notes[model.name].append(f"{where}: the fit failed: {error}")
                errors[model.name] += [np.full(held.size, math.nan) for _ in outputs]
    order = np.concatenate(rows) if rows else np.zeros(0, dtype=int)
    scores = {n: Score(n, np.concatenate(e), order, tuple(labels), notes[n]) for n, e in errors.items()}
    return CrossValidation(name, [tuple(float(means[g]) for g in fold) for fold in folds], outputs, scores)


__all__ = ["INTERPOLATION", "SLIP_TOLERANCE", "Candidate", "CrossValidation", "Score", "cross_validate", "folds_of",
           "interpolate", "muro_readings", "rank_models", "slip_groups"]
