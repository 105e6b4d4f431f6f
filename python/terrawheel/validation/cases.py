# SPDX-License-Identifier: MIT
"""The paper's case solved under one reading, and every reported number extracted from it.

`solve_case` sweeps 0-60 % slip in 1 % steps and refines the extrema, the roots and the end of the equilibrium
branch by local sweeps (which release the GIL, so cases run in parallel threads):

- an extremum: 11 points between the grid neighbours of the best grid point, then the vertex of the parabola
  through the best of them and its neighbours (Td_max and the optimum come refined from the sweep itself);
- a root (Td = 0, Ed = 0): 11 points across the grid step where the sign changes, then inverse quadratic
  interpolation;
- the end of the branch: where the solver locates it (to about 1e-10 in slip, `Result.last_solved_slip`), with Td
  there (`Result.end_state`);
- a *rapid rise* (Qd/R, s, E1, E3): the first slip past `RAPID_REFERENCE` where the slope over a grid step exceeds
  `RAPID_FACTOR` times the mean slope over `RAPID_REFERENCE` (the chord), interpolated between step midpoints;
- eq. 5: theta_N/theta_f = a + b i_d (i_d in %), least squares over the converged grid slips of `EQ5_RANGE`, and
  again without the slips within `EQ5_TRIM` percentage points of the end of the branch.
"""

import math
from dataclasses import dataclass
from typing import Dict, List, Optional, Tuple

import numpy as np

from .. import presets
from .._core import ModelOptions, NumericalOptions, PaperSpeed, status_text
from ..solver import Solver
from ..units import cm, kN, kPa
from .paper import QUANTITIES, QUANTITY, Quantity
from .score import deviation, score

#: The paper's sweep: 0 to 60 % slip in 1 % steps.
SLIPS = np.round(np.arange(61) * 0.01, 12)
#: A rise is "rapid" where the slope exceeds this multiple of the mean slope over `RAPID_REFERENCE`.
RAPID_FACTOR = 3.0
#: Slip range (fractions) of the reference ("gradual") slope of the rapid-rise criterion.
RAPID_REFERENCE = (0.0, 0.20)
#: Slip range (fractions) of the least-squares fit of eq. 5.
EQ5_RANGE = (0.0, 0.50)
#: The second fit of eq. 5 leaves out the slips within this many percentage points of the end of the branch.
EQ5_TRIM = 5.0
#: Slip at which the stress distribution of Fig. 16 and sigma_max, theta_N are reported.
FIG16_SLIP = 0.10
#: Points of the local sweep that refines an extremum or a root.
REFINE_POINTS = 11

KN_CM_S = kN * cm  # 1 kN cm/s in W


@dataclass
class Row:
    """One reported number: the paper's value and the model's.

    Attributes
    ----------
    quantity : Quantity
    model : float or None
        The model's value in the paper's unit; None where the model has no such value (see `note`).
    note : str
        Why the value is missing, or how it was found.
    bound : float or None
        Where `model` is None because the value lies beyond the sweep: that bound (the score uses it).
    """

    quantity: Quantity
    model: Optional[float]
    note: str = ""
    bound: Optional[float] = None

    @property
    def difference(self):
        """float or None: model - paper, in the paper's unit."""
        if self.model is None or self.quantity.paper is None:
            return None
        return self.model - self.quantity.paper

    @property
    def relative(self):
        """float or None: (model - paper)/|paper|; None where the paper's value is 0 or missing."""
        if self.difference is None or self.quantity.paper == 0.0:
            return None
        return self.difference / abs(self.quantity.paper)

    @property
    def deviation(self):
        """float or None: `score.deviation` (tolerance units); None where the paper gives no legible value."""
        if self.quantity.paper is None:
            return None
        return deviation(self.quantity.key, self.model if self.model is not None else self.bound)

    @property
    def agrees(self):
        """bool or None: the model reproduces the paper's value (deviation <= 1); None where either value is
        missing."""
        if self.model is None or self.quantity.paper is None:
            return None
        return self.deviation <= 1.0


@dataclass
class Case:
    """The paper's case solved under one reading.

    Attributes
    ----------
    name : str
        Short name of the reading ("default", "compaction_speed=NONE", "speed=energy-consistent", ...).
    options : ModelOptions
    peripheral_speed : float
        R omega [m/s].
    sweep : SweepResult
        The sweep over `SLIPS`.
    rows : list of Row
        One per entry of `QUANTITIES`.
    branch_end : float or None
        End of the equilibrium branch (slip fraction); None if the branch reaches past the sweep.
    branch_end_reason : str
        Why no equilibrium exists past it (``status_text``) and Td at the end.
    fits : dict
        "all" and "trimmed" -> (a, b, first slip, last slip) of eq. 5, or None (fewer than 2 slips).
    distribution : dict or None
        `Solver.distribution` at `FIG16_SLIP` (None if it does not converge there).
    rapid_reference : dict
        The reference slopes of the rapid-rise criterion (per unit slip, in kN, cm, kN cm/s) by quantity key.
    """

    name: str
    options: ModelOptions
    peripheral_speed: float
    sweep: object
    rows: List[Row]
    branch_end: Optional[float]
    branch_end_reason: str
    fits: Dict[str, Optional[Tuple[float, float, float, float]]]
    distribution: Optional[dict]
    rapid_reference: Dict[str, float]

    @property
    def agreeing(self):
        """list of str: the keys of the scored quantities the model reproduces."""
        return [r.quantity.key for r in self.rows if r.quantity.scored and r.agrees]

    @property
    def fit_range(self):
        """(first, last) converged slip (fractions) of the eq. 5 fit over `EQ5_RANGE`."""
        fit = self.fits["all"]
        return (math.nan, math.nan) if fit is None else fit[2:]

    def row(self, key):
        """The Row of a quantity key."""
        return next(r for r in self.rows if r.quantity.key == key)

    def value(self, key):
        """The model's value of a quantity (paper units), or None."""
        return self.row(key).model

    def score(self):
        """`score.Score` of this case (a value beyond the sweep scored at its bound)."""
        return score({r.quantity.key: r.model if r.model is not None else r.bound for r in self.rows})


# --- the local searches


def _local_sweep(problem, lo, hi, points):
    """`points` slips from lo to hi (both included) and their sweep (one block: continued point to point)."""
    slips = np.linspace(lo, hi, points)
    return slips, Solver(*problem).sweep(slips, threads=1)


def _field(sweep, name):
    """A field of a sweep with NaN where the point failed."""
    return np.where(sweep.converged, np.asarray(getattr(sweep, name), dtype=float), np.nan)


def _parabola_vertex(x, y, k):
    """The vertex (x, y) of the parabola through points k-1, k, k+1 (equally spaced); point k if degenerate."""
    if k == 0 or k == len(x) - 1 or not np.isfinite(y[k - 1 : k + 2]).all():
        return float(x[k]), float(y[k])
    h = x[k + 1] - x[k]
    curvature = y[k + 1] - 2.0 * y[k] + y[k - 1]
    if curvature == 0.0:
        return float(x[k]), float(y[k])
    t = 0.5 * (y[k - 1] - y[k + 1]) / curvature  # in steps from x[k], |t| <= 1/2 at an interior extremum
    return float(x[k] + t * h), float(y[k] - 0.25 * (y[k - 1] - y[k + 1]) * t)


def _extremum(problem, slips, values, name, maximise):
    """The extremum of a field over the converged grid, refined between the neighbours of the best point."""
    sign = 1.0 if maximise else -1.0
    ok = np.isfinite(values)
    idx = np.flatnonzero(ok)
    k = idx[np.argmax(sign * values[idx])]
    lo = slips[k - 1] if k - 1 >= 0 and ok[k - 1] else slips[k]
    hi = slips[k + 1] if k + 1 < len(slips) and ok[k + 1] else slips[k]
    if hi <= lo:
        return float(slips[k]), float(values[k])
    x, sweep = _local_sweep(problem, lo, hi, REFINE_POINTS)
    y = _field(sweep, name)
    if not np.isfinite(y).any():
        return float(slips[k]), float(values[k])
    j = int(np.nanargmax(sign * y))
    slip, value = _parabola_vertex(x, sign * y, j)
    return slip, sign * value


def _inverse_interpolation(x, y, j):
    """The root between points j and j + 1 (y[j] > 0 >= y[j + 1]): inverse quadratic interpolation through them
    and a third neighbour where it is monotone there, else linear."""
    k = j - 1 if j > 0 else j + 2
    if k < len(x) and np.isfinite(y[k]) and (y[k] > y[j] if k < j else y[k] < y[j + 1]):
        (x0, y0), (x1, y1), (x2, y2) = (x[k], y[k]), (x[j], y[j]), (x[j + 1], y[j + 1])
        return float(x0 * y1 * y2 / ((y0 - y1) * (y0 - y2)) + x1 * y0 * y2 / ((y1 - y0) * (y1 - y2))
                     + x2 * y0 * y1 / ((y2 - y0) * (y2 - y1)))
    return float(x[j] + (x[j + 1] - x[j]) * y[j] / (y[j] - y[j + 1]))


def _root(problem, slips, values, name):
    """The first slip where a field falls from > 0 to <= 0 along the converged grid, refined.

    Returns (slip or None, note).
    """
    ok = np.isfinite(values)
    if ok[0] and values[0] <= 0.0:
        return None, "< 0 at every slip"
    for k in range(len(slips) - 1):
        if not (ok[k] and ok[k + 1]):
            break
        if values[k] > 0.0 >= values[k + 1]:
            x, sweep = _local_sweep(problem, slips[k], slips[k + 1], REFINE_POINTS)
            y = _field(sweep, name)
            for j in range(len(x) - 1):
                if y[j] > 0.0 >= y[j + 1]:
                    return _inverse_interpolation(x, y, j), ""
            a, b = values[k], values[k + 1]
            return float(slips[k] + (slips[k + 1] - slips[k]) * a / (a - b)), ""
    return None, "stays > 0 to the end of the branch"


def _branch_end(problem, slips, sweep):
    """The end of the equilibrium branch where the solver locates it, past the grid's last converged slip.

    Returns (slip or None, reason: how the branch ends and Td there). Without a branch the end is 0; where a solve
    failed rather than found an end, the last converged grid slip.
    """
    failed = np.flatnonzero(~np.asarray(sweep.converged))
    if failed.size == 0:
        return None, ""
    past = Solver(*problem).try_solve(float(slips[failed[0]]))
    reason = status_text(past.status)
    if math.isnan(past.last_solved_slip):  # no branch at all, or no answer at that slip
        return (0.0, f"{reason} at 0 %") if failed[0] == 0 else (float(slips[failed[0] - 1]), f"{reason} beyond")
    wheel = problem[0]
    return past.last_solved_slip, (f"{reason} beyond; Td = {past.end_state[2] / kN:.3f} kN there "
                                   f"(W = {wheel.load / kN:.3f} kN)")


def _rapid_onset(slips, values, branch_end, fall=False):
    """The first slip past RAPID_REFERENCE where the slope over a grid step exceeds RAPID_FACTOR x the mean slope
    over RAPID_REFERENCE (the chord), interpolated between the midpoints of the steps; with `fall`, where the
    slope falls below -RAPID_FACTOR x the chord (a quantity that rises over RAPID_REFERENCE, then falls rapidly).

    Returns (slip or None, reference slope per unit slip, note).
    """
    ok = np.isfinite(values)
    n = int(np.argmin(ok)) if not ok.all() else len(values)  # converged prefix
    s, x = slips[:n], values[:n]
    i0, i1 = RAPID_REFERENCE
    inside = (s >= i0 - 1e-12) & (s <= i1 + 1e-12)
    if np.count_nonzero(inside) < 2:
        return None, math.nan, "branch too short for the criterion"
    j = np.flatnonzero(inside)
    reference = (x[j[-1]] - x[j[0]]) / (s[j[-1]] - s[j[0]])
    if not reference > 0.0:
        return None, reference, "does not rise over 0-20 %"
    slope = (-1.0 if fall else 1.0) * np.diff(x) / np.diff(s)
    middle = 0.5 * (s[1:] + s[:-1])
    threshold = RAPID_FACTOR * reference
    for k in range(len(slope)):
        if middle[k] > i1 and slope[k] > threshold:
            if k == 0 or middle[k - 1] <= i1:
                return float(middle[k]), reference, ""
            t = (threshold - slope[k - 1]) / (slope[k] - slope[k - 1])
            return float(middle[k - 1] + t * (middle[k] - middle[k - 1])), reference, ""
    end = "" if branch_end is None else f" at {100 * branch_end:.1f} %"
    return None, reference, f"no rapid {'fall' if fall else 'rise'} before the branch ends{end}"


def td_fall_onset(sweep, branch_end):
    """Where Td starts falling rapidly (the rapid-rise rule on its fall: the slope below -RAPID_FACTOR x its chord
    over RAPID_REFERENCE), as a slip fraction; None if it does not before the end of the branch."""
    return _rapid_onset(np.asarray(sweep.slip), _field(sweep, "td") / kN, branch_end, fall=True)[0]


def _eq5_fit(slips, ratio, branch_end, trim):
    """Least squares of eq. 5 over the converged slips of EQ5_RANGE (without the last `trim` pp before the end of
    the branch); (a, b, first, last) or None."""
    use = np.isfinite(ratio) & (slips >= EQ5_RANGE[0] - 1e-12) & (slips <= EQ5_RANGE[1] + 1e-12)
    if trim and branch_end is not None:
        use &= slips < branch_end - trim / 100.0
    if np.count_nonzero(use) < 2:
        return None
    b, a = np.polyfit(100.0 * slips[use], ratio[use], 1)
    return float(a), float(b), float(slips[use][0]), float(slips[use][-1])


# --- one case


def peripheral_speed_of(peripheral_speed):
    """R omega [m/s] from a PaperSpeed, 'printed'/'energy-consistent' or a number [m/s]."""
    if isinstance(peripheral_speed, str):
        names = {"printed": PaperSpeed.PRINTED, "energy-consistent": PaperSpeed.ENERGY_CONSISTENT,
                 "energy_consistent": PaperSpeed.ENERGY_CONSISTENT}
        try:
            peripheral_speed = names[peripheral_speed.lower()]
        except KeyError:
            raise ValueError(f"unknown peripheral speed {peripheral_speed!r}: 'printed' or 'energy-consistent'")
    if isinstance(peripheral_speed, PaperSpeed):
        return presets.muro1993(peripheral_speed)[0].peripheral_speed
    speed = float(peripheral_speed)
    if not (math.isfinite(speed) and speed > 0.0):
        raise ValueError(f"peripheral speed must be a finite number > 0 [m/s], got {peripheral_speed!r}")
    return speed


def solve_case(name="default", options=None, peripheral_speed=PaperSpeed.PRINTED, numerics=None, slips=SLIPS):
    """Solve the paper's case under one reading and extract every reported number.

    Parameters
    ----------
    name : str
        Name of the reading.
    options : ModelOptions, optional
        Default: ``ModelOptions()``.
    peripheral_speed : PaperSpeed, str or float
        ``PaperSpeed.PRINTED`` (7.07 cm/s), ``PaperSpeed.ENERGY_CONSISTENT``, 'printed', 'energy-consistent', or
        R omega in m/s.
    numerics : NumericalOptions, optional
        Default: ``NumericalOptions()``.
    slips : array_like
        The sweep grid (fractions); default 0-60 % in 1 % steps.

    Returns
    -------
    Case
    """
    options = ModelOptions() if options is None else options
    numerics = NumericalOptions() if numerics is None else numerics
    wheel, terrain = presets.muro1993()
    wheel.peripheral_speed = peripheral_speed_of(peripheral_speed)
    problem = (wheel, terrain, options, numerics)
    slips = np.asarray(slips, dtype=float)
    sweep = Solver(*problem).sweep(slips, threads=1)
    conv = np.asarray(sweep.converged)

    def grid(name_):
        return _field(sweep, name_)

    rows = {}
    end, end_reason = _branch_end(problem, slips, sweep)

    def put(key, value, note="", bound=None):
        missing = value is None or not math.isfinite(value)
        rows[key] = Row(QUANTITY[key], None if missing else float(value), note, bound)

    if not conv.any():
        for q in QUANTITIES:
            put(q.key, None, "no equilibrium at any slip")
        return Case(name, options, wheel.peripheral_speed, sweep, [rows[q.key] for q in QUANTITIES], end,
                    end_reason, {"all": None, "trimmed": None}, None, {})

    # Fig. 10: Td_max, the optimum, Td = 0, the rapid rises
    put("td_max", sweep.td_max.td / kN)
    put("td_max_slip", 100.0 * sweep.td_max.slip)
    opt_note = "E4 < 0 at every slip" if sweep.optimum.e4 < 0.0 else ""
    put("td_opt", sweep.optimum.td / kN, opt_note)
    put("slip_opt", 100.0 * sweep.optimum.slip, opt_note)
    put("e4_max", sweep.optimum.e4 / KN_CM_S, opt_note)
    for key, fieldname in (("td_zero_slip", "td"), ("eff_zero_slip", "efficiency")):
        slip0, note = _root(problem, slips, grid(fieldname), fieldname)
        put(key, None if slip0 is None else 100.0 * slip0, note)
    reference = {}
    for key, fieldname, scale in (("qd_rapid_slip", "driving_force", kN), ("s_rapid_slip", "s", cm),
                                  ("e1_rapid_slip", "e1", KN_CM_S), ("e3_rapid_slip", "e3", KN_CM_S)):
        onset, ref, note = _rapid_onset(slips, grid(fieldname) / scale, end)
        reference[key] = ref
        put(key, None if onset is None else 100.0 * onset, note)

    # Figs. 11-15: extrema and values at 0 %
    slip, value = _extremum(problem, slips, grid("ed"), "ed", maximise=False)
    put("ecc_min", value / cm)
    put("ecc_min_slip", 100.0 * slip)
    slip, value = _extremum(problem, slips, grid("theta_f"), "theta_f", maximise=False)
    put("theta_f_min", value)
    put("theta_f_min_slip", 100.0 * slip)
    slip, value = _extremum(problem, slips, grid("theta_r"), "theta_r", maximise=True)
    put("theta_r_max", value, f"at {100 * slip:.1f} %")
    slip, value = _extremum(problem, slips, grid("efficiency"), "efficiency", maximise=True)
    put("eff_max_slip", 100.0 * slip, f"Ed max {100 * value:.1f} %")
    at0 = conv[0] and slips[0] == 0.0
    put("theta_r_0", sweep.theta_r[0] if at0 else None)
    put("e2_0", sweep.e2[0] / KN_CM_S if at0 else None)
    put("eff_0", 100.0 * sweep.efficiency[0] if at0 else None)

    # Figs. 16, 17: the stress peak at 10 %, eq. 5
    distribution = None
    solver = Solver(*problem)
    r10 = solver.try_solve(FIG16_SLIP)
    if r10.converged:
        put("sigma_max_10", r10.sigma_max / kPa)
        put("theta_n_10", r10.theta_n)
        put("ratio_10", r10.theta_n / r10.theta_f)
        put("theta_f_10", r10.theta_f)
        distribution = solver.distribution(r10, 181)
    else:
        for key in ("sigma_max_10", "theta_n_10", "ratio_10", "theta_f_10"):
            put(key, None, "no equilibrium at 10 %")
    ratio = grid("theta_n") / grid("theta_f")
    fits = {"all": _eq5_fit(slips, ratio, end, 0.0), "trimmed": _eq5_fit(slips, ratio, end, EQ5_TRIM)}
    if fits["all"] is None:
        put("eq5_a", None, "fewer than 2 converged slips")
        put("eq5_b", None, "fewer than 2 converged slips")
    else:
        a, b, first, last = fits["all"]
        note = f"fit over {100 * first:.0f}-{100 * last:.0f} %"
        trimmed = fits["trimmed"]
        if trimmed is not None and trimmed[3] < last:
            note += (f"; without the last {EQ5_TRIM:g} pp before the end of the branch "
                     f"({100 * trimmed[2]:.0f}-{100 * trimmed[3]:.0f} %): a = {trimmed[0]:.3f}, "
                     f"b = {trimmed[1]:.2e}")
        put("eq5_a", a, note)
        put("eq5_b", b, note)
    if end is None:
        put("branch_end", None, f"equilibrium at every slip up to {100 * slips[-1]:.0f} %",
            bound=100.0 * slips[-1])
    else:
        fall = td_fall_onset(sweep, end)
        put("branch_end", 100.0 * end, end_reason + ("" if fall is None else
                                                     f"; Td falls rapidly from {100 * fall:.1f} % (the chord rule)"))
    return Case(name, options, wheel.peripheral_speed, sweep, [rows[q.key] for q in QUANTITIES], end, end_reason,
                fits, distribution, reference)


__all__ = ["Case", "EQ5_RANGE", "EQ5_TRIM", "FIG16_SLIP", "KN_CM_S", "RAPID_FACTOR",
           "RAPID_REFERENCE", "Row", "SLIPS", "peripheral_speed_of", "solve_case", "td_fall_onset"]
