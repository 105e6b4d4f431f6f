# SPDX-License-Identifier: MIT
"""Validation against the paper: the reported numbers of T. Muro (1993), section "Experimental verification".

`run` solves the paper's case (Table 1) from 0 to 60 % slip in 1 % steps, refines the extrema, roots and the end
of the equilibrium branch by a fine search, and writes into a directory:

- ``fig10.png`` ... ``fig17.png``: one figure per figure of the paper, in the paper's units, with the values the
  paper's text reports marked (needs matplotlib, the ``plot`` extra; drawn with the Agg backend, no display);
- ``table.md``, ``table.csv``: every number the text reports for the case, the model's value beside it and the
  difference;
- ``readings.md``, ``readings.csv``, ``readings_long.csv``: the same numbers for every alternative reading of the
  paper's ambiguities (each non-default `ModelOptions` value, one at a time, and the other peripheral speed) and
  for a few `COMBINATIONS`, with the numbers that move noticeably marked.

`paper_arithmetic` checks the paper's reported numbers against each other.

Definitions (docs/validation.md):

- *rapid rise* of Qd/R or s: the first slip where the slope over a 1 % step exceeds `RAPID_FACTOR` times the mean
  slope over 0-20 % slip (the chord), interpolated between the midpoints of the steps;
- *noticeable*: a number that moves by more than `NOTICEABLE_RELATIVE` of its baseline value (a slip: by more than
  `NOTICEABLE_SLIP` percentage points), or that exists under one reading and not under the other;
- *reproduced*: within `AGREE_RELATIVE` of the paper's value (a slip: within `AGREE_SLIP` percentage points);
- the *end of the branch*: the largest slip at which an equilibrium exists (bisected to `BRANCH_END_TOLERANCE`);
- eq. 5: theta_N/theta_f = a + b i_d (i_d in %), least squares over the converged grid slips 0-50 %.
"""

import argparse
import csv
import math
import os
import sys
from dataclasses import dataclass, field
from typing import Dict, List, Optional, Tuple

import numpy as np

from . import presets
from ._core import ModelOptions, PaperSpeed, Status, status_text
from .solver import Solver
from .units import cm, kN, kPa

#: The paper's sweep: 0 to 60 % slip in 1 % steps.
SLIPS = np.round(np.arange(61) * 0.01, 12)
#: A rise is "rapid" where the slope exceeds this multiple of the mean slope over `RAPID_REFERENCE`.
RAPID_FACTOR = 3.0
#: Slip range (fractions) of the reference ("gradual") slope of the rapid-rise criterion.
RAPID_REFERENCE = (0.0, 0.20)
#: A reported number moves noticeably beyond this fraction of its baseline value ...
NOTICEABLE_RELATIVE = 0.05
#: ... or, for a slip, beyond this many percentage points (the sweep's step).
NOTICEABLE_SLIP = 1.0
#: A model value agrees with (reproduces) the paper's within this fraction ...
AGREE_RELATIVE = 0.05
#: ... or, for a slip, within this many percentage points (the paper states slips to the whole percent, some only
#: approximately).
AGREE_SLIP = 2.0
#: Slip range (fractions) of the least-squares fit of eq. 5.
EQ5_RANGE = (0.0, 0.50)
#: Slip at which the stress distribution of Fig. 16 and sigma_max, theta_N are reported.
FIG16_SLIP = 0.10
#: Tolerance (slip fraction) of the bisection for the end of the equilibrium branch.
BRANCH_END_TOLERANCE = 1e-4

KN_CM_S = kN * cm  # 1 kN cm/s in W


@dataclass(frozen=True)
class Quantity:
    """A number the paper's text reports for its example case.

    Attributes
    ----------
    key : str
        Identifier (column of the CSV files).
    label : str
        Name in the tables.
    unit : str
        The paper's unit ("%" for slips and efficiencies).
    paper : float or None
        The paper's value (None where the text does not give a legible number).
    paper_text : str
        The value as the paper states it.
    slip : bool
        True for a slip location (compared in percentage points).
    """

    key: str
    label: str
    unit: str
    paper: Optional[float]
    paper_text: str
    slip: bool = False


#: Every number of the section "Experimental verification" for the case of Table 1 (W = 1.52 kN, R = 16 cm,
#: B = 9.5 cm), in the order of the text.
QUANTITIES = (
    Quantity("td_max", "Td_max", "kN", 0.127, "0.127"),
    Quantity("td_max_slip", "slip of Td_max", "%", 21.0, "21", slip=True),
    Quantity("td_zero_slip", "slip where Td = 0", "%", 43.0, "43", slip=True),
    Quantity("td_opt", "Td_opt (Td at argmax E4)", "kN", 0.097, "0.097"),
    Quantity("slip_opt", "i_d,opt (argmax E4)", "%", 10.0, "10", slip=True),
    Quantity("qd_rapid_slip", "Qd/R starts rising rapidly", "%", 55.0, "~55", slip=True),
    Quantity("s_rapid_slip", "s starts rising rapidly", "%", 55.0, "~55", slip=True),
    Quantity("ecc_min", "ed min", "cm", 4.2, "4.2"),
    Quantity("ecc_min_slip", "slip of ed min", "%", 0.0, "0", slip=True),
    Quantity("theta_f_min", "theta_f min", "rad", 0.629, "0.629"),
    Quantity("theta_f_min_slip", "slip of theta_f min", "%", None, "illegible ('≈70' in the scan)", slip=True),
    Quantity("theta_r_0", "theta_r at 0 %", "rad", 0.175, "0.175"),
    Quantity("theta_r_max", "theta_r max", "rad", 0.244, "0.244"),
    Quantity("e2_0", "E2 at 0 %", "kN cm/s", 0.934, "0.934"),
    Quantity("e4_max", "E4max", "kN cm/s", 2.359, "2.359"),
    Quantity("eff_0", "Ed at 0 %", "%", 68.1, "68.1"),
    Quantity("eff_max_slip", "slip of Ed max", "%", 0.0, "0", slip=True),
    Quantity("eff_zero_slip", "slip where Ed turns negative", "%", 43.0, "43", slip=True),
    Quantity("sigma_max_10", "sigma_max at 10 %", "kPa", 156.2, "156.2"),
    Quantity("theta_n_10", "theta_N at 10 %", "rad", 0.300, "0.300"),
    Quantity("ratio_10", "theta_N/theta_f at 10 %", "-", 0.450, "0.450"),
    Quantity("eq5_a", "eq. 5 a", "-", 0.391, "0.391"),
    Quantity("eq5_b", "eq. 5 b", "1/%", 1.82e-3, "1.82e-3"),
    Quantity("branch_end", "end of branch (cannot move)", "%", 55.0, "~55", slip=True),
)
QUANTITY = {q.key: q for q in QUANTITIES}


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
    """

    quantity: Quantity
    model: Optional[float]
    note: str = ""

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
    def agrees(self):
        """bool or None: the model reproduces the paper's value (within `AGREE_RELATIVE`, a slip within
        `AGREE_SLIP` percentage points); None where either value is missing."""
        d = self.difference
        if d is None:
            return None
        if self.quantity.slip:
            return abs(d) <= AGREE_SLIP
        return abs(d) <= AGREE_RELATIVE * abs(self.quantity.paper)


@dataclass
class Case:
    """The paper's case solved under one reading.

    Attributes
    ----------
    name : str
        Short name of the reading ("default", "switch_point=MAX_STRESS", "speed=energy-consistent", ...).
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
        Why no equilibrium exists past it (``status_text``).
    fit_range : tuple of float
        The converged slips (fractions) the eq. 5 fit used: first and last.
    distribution : dict or None
        `Solver.distribution` at `FIG16_SLIP` (None if it does not converge there).
    rapid_reference : dict
        The reference slopes of the rapid-rise criterion (per unit slip, in kN and cm) by quantity key.
    """

    name: str
    options: ModelOptions
    peripheral_speed: float
    sweep: object
    rows: List[Row]
    branch_end: Optional[float]
    branch_end_reason: str
    fit_range: Tuple[float, float]
    distribution: Optional[dict]
    rapid_reference: Dict[str, float] = field(default_factory=dict)

    @property
    def agreeing(self):
        """list of str: the keys of the quantities the model reproduces (`Row.agrees`)."""
        return [r.quantity.key for r in self.rows if r.agrees]

    def row(self, key):
        """The Row of a quantity key."""
        return next(r for r in self.rows if r.quantity.key == key)

    def value(self, key):
        """The model's value of a quantity (paper units), or None."""
        return self.row(key).model


@dataclass
class ValidationReport:
    """What `run` computed and wrote.

    Attributes
    ----------
    baseline : Case
        The paper's case under the options and speed given to `run`.
    readings : list of Case
        One per alternative reading.
    changes : dict
        reading name -> {quantity key: change against the baseline}; a change is relative (a fraction) for a
        number, in percentage points for a slip, and ``math.inf`` where the number exists under only one of the two.
    noticeable : dict
        reading name -> list of quantity keys that move noticeably.
    files : list of str
        Every file written.
    figures : list of str
        The PNG files among them (empty when matplotlib is not installed).
    combinations : list of Case
        One per entry of `COMBINATIONS` (its changes and noticeable numbers are in `changes` and `noticeable` too).
    """

    baseline: Case
    readings: List[Case]
    changes: Dict[str, Dict[str, float]]
    noticeable: Dict[str, List[str]]
    files: List[str] = field(default_factory=list)
    figures: List[str] = field(default_factory=list)
    combinations: List[Case] = field(default_factory=list)

    @property
    def rows(self):
        """list of Row: the table of the baseline."""
        return self.baseline.rows

    def reading(self, name):
        """The Case of a reading (or a combination) by name."""
        return next(c for c in self.readings + self.combinations if c.name == name)

    def table_markdown(self):
        """str: the baseline's table (paper vs model) as Markdown."""
        return table_markdown(self.baseline)

    def matrix_markdown(self):
        """str: readings x reported numbers as Markdown."""
        return matrix_markdown(self)


# --- formatting


def _format(key, value):
    """A value of quantity `key` in the paper's unit, with a sensible number of digits."""
    if value is None:
        return "—"
    unit = QUANTITY[key].unit
    if key == "eq5_b":
        return f"{value:.2e}"
    if unit == "%":
        return f"{value:.1f}"
    if unit == "kPa":
        return f"{value:.1f}"
    if unit in ("cm",):
        return f"{value:.2f}"
    return f"{value:.3f}"


def _format_relative(x):
    return "—" if x is None else f"{100.0 * x:+.0f} %"


def _format_difference(row):
    d = row.difference
    if d is None:
        return "—"
    if row.quantity.slip:
        return f"{d:+.1f} pp"
    return ("+" if d >= 0 else "") + _format(row.quantity.key, d)


def table_markdown(case):
    """The table of one case as Markdown: quantity, unit, paper, model, model - paper, relative, note."""
    lines = [
        "| quantity | unit | paper | model | model − paper | relative | reproduced | note |",
        "|---|---|---|---|---|---|---|---|",
    ]
    for row in case.rows:
        q = row.quantity
        agrees = {True: "yes", False: "no", None: "—"}[row.agrees]
        lines.append(
            f"| {q.label} | {q.unit} | {q.paper_text} | {_format(q.key, row.model)} | {_format_difference(row)} "
            f"| {_format_relative(row.relative)} | {agrees} | {row.note} |"
        )
    return "\n".join(lines) + "\n"


def _change(q, base, other, base_a=None):
    """Change of a quantity between the baseline and a reading (see `ValidationReport.changes`).

    The slope b of eq. 5 is compared through its fitted line: the change of b times the 50 % of slip of the fit,
    relative to the baseline's intercept a (a small slope has no meaningful relative change of its own).
    """
    if base is None and other is None:
        return 0.0
    if base is None or other is None:
        return math.inf
    if q.slip:
        return other - base
    if q.key == "eq5_b" and base_a:
        return (other - base) * 100.0 * EQ5_RANGE[1] / abs(base_a)
    if base == 0.0:
        return 0.0 if other == 0.0 else math.inf
    return (other - base) / abs(base)


def _is_noticeable(q, change):
    limit = NOTICEABLE_SLIP if q.slip else NOTICEABLE_RELATIVE
    return abs(change) > limit


#: Short column headers of the matrix: the ambiguity of docs/model.md and the reading.
_SHORT_FIELD = {"switch_point": "A1", "velocity_effect": "A2", "speed": "A3", "slip_sinkage": "A4",
                "compaction_speed": "A5", "rut_plate": "A5 plate", "eccentricity_moment": "A6",
                "resultant_angle": "A7", "corrected_entry": "A8"}
_SHORT_VALUE = {"BOTTOM_DEAD_CENTRE": "BDC", "MAX_STRESS": "max q", "MAX_DEFORMATION": "max d",
                "LOADING_AND_UNLOADING": "both", "LOADING_ONLY": "loading", "LITERAL_SUM": "sum",
                "INTEGRAL": "integral", "LITERAL": "literal", "NONE": "none", "DEPTH_FROM_SURFACE": "depth",
                "WHEEL_ADVANCE": "2πR(1−i)", "CONTACT_LENGTH": "contact", "MOMENT_BALANCE": "moment",
                "FROM_ECCENTRICITY": "asin", "ZERO": "0", "VERTICAL_TRACTION": "vertical", "WHEEL_DEPTH": "depth",
                "energy-consistent": "27 cm/s", "printed": "7.07 cm/s"}


def short_name(name):
    """A compact header for a reading's name, e.g. 'A5 none' for 'compaction_speed=NONE'."""
    parts = []
    for part in name.split(", "):
        if "=" not in part:
            parts.append(part)
            continue
        key, value = part.split("=", 1)
        if key == "N":
            parts.append(f"N={value}")
            continue
        parts.append(f"{_SHORT_FIELD.get(key, key)} {_SHORT_VALUE.get(value, value)}")
    return " + ".join(parts)


def matrix_markdown(report, cases=None, label="(%d)"):
    """Reported numbers (rows) x readings (columns) as Markdown; a noticeable change is shown in bold.

    Parameters
    ----------
    report : ValidationReport
    cases : list of Case, optional
        The readings to show (default: ``report.readings``, those that move no number noticeably listed below the
        matrix with their largest change).
    label : str
        Format of the column headers, with the column's number.
    """
    if cases is None:
        shown = [c for c in report.readings if report.noticeable[c.name]]
        quiet = [c for c in report.readings if not report.noticeable[c.name]]
    else:
        shown, quiet = list(cases), []
    head = ["quantity", "unit", "paper", short_name(report.baseline.name)]
    head += [f"{label % (k + 1)} {short_name(c.name)}" for k, c in enumerate(shown)]
    lines = ["| " + " | ".join(head) + " |", "|" + "---|" * len(head)]
    for q in QUANTITIES:
        cells = [q.label, q.unit, q.paper_text, _format(q.key, report.baseline.value(q.key))]
        for case in shown:
            text = _format(q.key, case.value(q.key))
            if q.key in report.noticeable.get(case.name, ()):
                text = f"**{text}**"
            cells.append(text)
        lines.append("| " + " | ".join(cells) + " |")
    counted = [r for r in report.baseline.rows if r.quantity.paper is not None]
    cells = [f"reproduced (of {len(counted)})", "", "", str(len(report.baseline.agreeing))]
    cells += [str(len(case.agreeing)) for case in shown]
    lines.append("| " + " | ".join(cells) + " |")
    lines.append("")
    for k, case in enumerate(shown):
        count = len(report.noticeable.get(case.name, ()))
        lines.append(f"{label % (k + 1)} `{case.name}` (Rω = {case.peripheral_speed / cm:.4g} cm/s): {count} "
                     f"number{'s' if count != 1 else ''} move{'' if count != 1 else 's'} noticeably.  ")
    if quiet:
        lines.append("")
        lines.append("No reported number moves noticeably under:")
        lines.append("")
        for case in quiet:
            key, change = max(report.changes[case.name].items(), key=lambda kv: abs(kv[1]))
            unit = "pp" if QUANTITY[key].slip else "%"
            size = change if QUANTITY[key].slip else 100.0 * change
            lines.append(f"- `{case.name}` (largest change: {QUANTITY[key].label}, {size:+.2f} {unit})")
    return "\n".join(lines) + "\n"


# --- the paper's own numbers


def paper_arithmetic():
    """What the paper's reported numbers imply about each other, by arithmetic alone (docs/validation.md).

    Uses the values of `QUANTITIES`, the wheel and Table 1 in the paper's units, and the relations
    E4 = Td V, V = R omega (1 - i_d), E2 = Lcd V, Ed = Td/(Qd/R) at i_d = 0 (eq. 43) and
    Td = (Qd/R) cos(theta_ed) - Lcd (eq. 35) with theta_ed = asin(ed/R) (or 0).

    Returns
    -------
    dict
        name -> value, in kN, cm, cm/s, kN cm/s, rad or as a fraction; see the keys.
    """
    P = {q.key: q.paper for q in QUANTITIES}
    wheel = presets.muro1993_wheel_paper_units()
    soil = presets.muro1993_terrain_paper_units()
    R, B = wheel.radius, wheel.width
    speeds = {"printed": wheel.peripheral_speed, "consistent": presets.energy_consistent_speed_cm_s}
    eff0, i_opt, i_m = P["eff_0"] / 100.0, P["slip_opt"] / 100.0, P["td_max_slip"] / 100.0
    out = {}
    # (1) E4max and Td_opt give the wheel speed at the optimum, hence R omega
    out["v_at_optimum"] = P["e4_max"] / P["td_opt"]
    out["speed_from_e4"] = out["v_at_optimum"] / (1.0 - i_opt)
    out["speed_ratio"] = out["speed_from_e4"] / speeds["printed"]
    # (2) Ed(0) and Td_max bound the driving force at rest: Td(0) <= Td_max
    out["qd_r0_bound"] = P["td_max"] / eff0
    theta_ed0 = math.asin(P["ecc_min"] / R)
    out["theta_ed0"] = theta_ed0
    cos_ed = math.cos(theta_ed0)
    # (3) E2(0) gives Lcd(0) = E2(0)/R omega; with Ed(0) and eq. 35 it gives Qd/R(0) and Td(0)
    for name, v in speeds.items():
        lcd = P["e2_0"] / v
        out[f"lcd0_{name}"] = lcd
        for tag, c in (("", cos_ed), ("_zero_angle", 1.0)):
            qd = lcd / (c - eff0)
            out[f"qd_r0_{name}{tag}"] = qd
            out[f"td0_{name}{tag}"] = eff0 * qd
    # the least R omega at which E2(0) is compatible with Ed(0) and Td(0) <= Td_max
    out["speed_min_for_e2"] = P["e2_0"] / (out["qd_r0_bound"] * (cos_ed - eff0))
    out["speed_min_for_e2_zero_angle"] = P["e2_0"] / (out["qd_r0_bound"] * (1.0 - eff0))
    # (4) the optimum against Td_max: E4 = Td V at 21 % and at 10 %, at any R omega
    out["e4_ratio_21_10"] = P["td_max"] * (1.0 - i_m) / (P["td_opt"] * (1.0 - i_opt))
    out["td_21_max_for_opt_10"] = P["td_opt"] * (1.0 - i_opt) / (1.0 - i_m)
    out["td_slope_at_opt"] = P["td_opt"] / (1.0 - i_opt)  # dTd/di_d where dE4/di_d = 0 [kN per unit slip]
    out["td_mean_slope_10_21"] = (P["td_max"] - P["td_opt"]) / (i_m - i_opt)
    # a parabola through Td_max (vertex at 21 %) and Td(10 %) = Td_opt: where is argmax Td (1 - i_d)?
    c = (P["td_max"] - P["td_opt"]) / (i_m - i_opt) ** 2
    x = (2.0 * c * (1.0 - i_m) - math.sqrt(4.0 * c * c * (1.0 - i_m) ** 2 + 12.0 * c * P["td_max"])) / (6.0 * c)
    out["parabola_slip_opt"] = i_m + x
    out["parabola_td_opt"] = P["td_max"] - c * x * x
    out["parabola_e4_per_speed"] = out["parabola_td_opt"] * (1.0 - i_m - x)  # E4max / R omega [kN]
    # (5) eq. 31 without any velocity factor (F >= 1 for V >= V0) at the paper's own angles at rest: a floor on Lcd(0)
    tf, tr = P["theta_f_min"], P["theta_r_0"]  # theta_f(0) >= theta_f min
    s0 = R * (math.cos(tr) - math.cos(tf))
    out["s_at_rest"] = s0
    for plate, b in (("contact", R * (math.sin(tf) + math.sin(tr))), ("advance", 2.0 * math.pi * R)):
        k1 = soil.kc1 / b + soil.kphi1  # N/cm^(n1+2)
        lcd = B * k1 * s0 ** (soil.n1 + 1.0) / (soil.n1 + 1.0) / 1000.0  # kN
        out[f"lcd0_floor_{plate}"] = lcd
        for name, v in speeds.items():
            out[f"e2_0_floor_{plate}_{name}"] = lcd * v
        qd = lcd / (cos_ed - eff0)
        out[f"td0_floor_{plate}"] = eff0 * qd
        out[f"td0_floor_{plate}_zero_angle"] = eff0 * lcd / (1.0 - eff0)
    # (6) theta_N and theta_N/theta_f at 10 % give theta_f(10 %); eq. 5 at 10 %
    out["theta_f_10"] = P["theta_n_10"] / P["ratio_10"]
    out["eq5_at_10"] = P["eq5_a"] + 10.0 * P["eq5_b"]
    return out


def arithmetic_markdown(a=None):
    """`paper_arithmetic` as a Markdown list (the inconsistencies of the paper's numbers)."""
    a = paper_arithmetic() if a is None else a
    P = {q.key: q.paper for q in QUANTITIES}
    lines = [
        f"1. E4max = {P['e4_max']} kN cm/s with Td_opt = {P['td_opt']} kN gives V = {a['v_at_optimum']:.2f} cm/s at "
        f"i_d = {P['slip_opt']:.0f} %, i.e. Rω = V/(1 − i_d) = {a['speed_from_e4']:.2f} cm/s, "
        f"{a['speed_ratio']:.3f} times the printed 7.07 cm/s.",
        f"2. Ed(0) = {P['eff_0']} % with Td(0) <= Td_max = {P['td_max']} kN bounds Qd/R(0) = Td(0)/Ed(0) <= "
        f"{a['qd_r0_bound']:.3f} kN.",
        f"3. E2(0) = {P['e2_0']} kN cm/s gives Lcd(0) = E2/Rω = {a['lcd0_printed']:.3f} kN at 7.07 cm/s and "
        f"{a['lcd0_consistent']:.4f} kN at {a['speed_from_e4']:.2f} cm/s. With Ed(0) = Td/(Qd/R) = cos θed − "
        f"Lcd/(Qd/R) and θed = asin(ed,min/R) = {a['theta_ed0']:.3f} rad: at 7.07 cm/s Qd/R(0) = "
        f"{a['qd_r0_printed']:.3f} kN and Td(0) = {a['td0_printed']:.3f} kN "
        f"(θed = 0: {a['td0_printed_zero_angle']:.3f} kN), above Td_max = {P['td_max']} kN: incompatible; "
        f"at {a['speed_from_e4']:.2f} cm/s Qd/R(0) = "
        f"{a['qd_r0_consistent']:.3f} kN and Td(0) = {a['td0_consistent']:.3f} kN "
        f"(θed = 0: {a['td0_consistent_zero_angle']:.3f} kN): compatible. E2(0) fits Ed(0) and Td_max only for "
        f"Rω >= {a['speed_min_for_e2']:.1f} cm/s ({a['speed_min_for_e2_zero_angle']:.1f} cm/s with θed = 0).",
        f"4. E4 = Td V: E4(21 %)/E4(10 %) = Td_max (1 − 0.21)/(Td_opt (1 − 0.10)) = {a['e4_ratio_21_10']:.3f} "
        f"> 1 at any Rω, so E4 cannot be largest at 10 % if Td = {P['td_max']} kN at 21 %: that needs Td(21 %) <= "
        f"{a['td_21_max_for_opt_10']:.4f} kN. At an optimum dTd/di_d = Td/(1 − i_d) = {a['td_slope_at_opt']:.3f} kN "
        f"per unit slip, but Td must still rise by {P['td_max'] - P['td_opt']:.3f} kN to 21 %, a mean slope of "
        f"{a['td_mean_slope_10_21']:.3f}: Td(i_d) would have to curve upwards there, against its maximum at 21 %. "
        f"A parabola with its vertex at (21 %, {P['td_max']} kN) through Td(10 %) = {P['td_opt']} kN puts the "
        f"optimum at {100 * a['parabola_slip_opt']:.1f} % with Td_opt = {a['parabola_td_opt']:.4f} kN and "
        f"E4max = {a['parabola_e4_per_speed']:.4f} kN × Rω ({a['parabola_e4_per_speed'] * 7.07:.3f} kN cm/s at "
        f"7.07 cm/s, {a['parabola_e4_per_speed'] * a['speed_from_e4']:.3f} at {a['speed_from_e4']:.2f} cm/s).",
        f"5. Eq. 31 without any velocity factor (the factor is >= 1 for speeds >= V0, and at most 0.2 % below 1 "
        f"under them) at the paper's own angles at "
        f"rest (θf >= θf,min = {P['theta_f_min']}, θr = {P['theta_r_0']} rad: s(0) = R(cos θr − cos θf) = "
        f"{a['s_at_rest']:.3f} cm) gives Lcd(0) >= {a['lcd0_floor_advance']:.3f} kN (plate length 2πR; "
        f"{a['lcd0_floor_contact']:.3f} kN with the contact length), i.e. E2(0) >= "
        f"{a['e2_0_floor_advance_printed']:.3f} kN cm/s at 7.07 cm/s and {a['e2_0_floor_advance_consistent']:.2f} at "
        f"{a['speed_from_e4']:.2f} cm/s: the printed {P['e2_0']} is below both. With Ed(0) = {P['eff_0']} % that "
        f"floor gives Td(0) >= {a['td0_floor_advance']:.3f} kN ({a['td0_floor_advance_zero_angle']:.3f} kN with "
        f"θed = 0), above Td_max = {P['td_max']} kN at any Rω.",
        f"6. θN = {QUANTITY['theta_n_10'].paper_text} rad with θN/θf = {QUANTITY['ratio_10'].paper_text} at 10 % "
        f"gives θf(10 %) = {a['theta_f_10']:.3f} rad, {100 * (a['theta_f_10'] / P['theta_f_min'] - 1):.0f} % above "
        f"θf,min = {P['theta_f_min']} rad; the reported {QUANTITY['ratio_10'].paper_text} lies "
        f"{100 * (P['ratio_10'] / a['eq5_at_10'] - 1):.0f} % above the paper's own eq. 5 line, which gives "
        f"{a['eq5_at_10']:.3f} at 10 %.",
    ]
    return "\n".join(lines) + "\n"


# --- the fine searches


class _Probe:
    """Single solves of one reading at arbitrary slips inside the branch, memoised."""

    def __init__(self, wheel, terrain, options):
        self.args = (wheel, terrain, options)
        self.solver = Solver(*self.args)
        self.memo = {}

    def result(self, slip):
        slip = float(slip)
        if slip not in self.memo:
            r = self.solver.try_solve(slip)
            self.memo[slip] = r if r.converged else None
        return self.memo[slip]

    def value(self, slip, fn):
        r = self.result(slip)
        return math.nan if r is None else fn(r)


def _golden(f, a, b, maximise, iterations=48):
    """Golden-section search of the extremum of f on [a, b]; returns (x, f(x)), the best point evaluated."""
    sign = -1.0 if maximise else 1.0
    g = (math.sqrt(5.0) - 1.0) / 2.0
    c, d = b - g * (b - a), a + g * (b - a)
    fc, fd = sign * f(c), sign * f(d)
    best = [(sign * fc, c), (sign * fd, d), (f(a), a), (f(b), b)]
    for _ in range(iterations):
        if not (fc > fd):  # NaN (a failed solve) counts as worse
            b, d, fd = d, c, fc
            c = b - g * (b - a)
            fc = sign * f(c)
            best.append((sign * fc, c))
        else:
            a, c, fc = c, d, fd
            d = a + g * (b - a)
            fd = sign * f(d)
            best.append((sign * fd, d))
        if b - a < 1e-7:
            break
    finite = [(v, x) for v, x in best if math.isfinite(v)]
    v, x = (max if maximise else min)(finite)
    return x, v


def _extremum(probe, slips, values, fn, maximise):
    """The extremum of a field over the converged grid, refined between the neighbours of the best point."""
    ok = np.isfinite(values)
    idx = np.flatnonzero(ok)
    k = idx[np.argmax(values[idx])] if maximise else idx[np.argmin(values[idx])]
    lo = slips[k - 1] if k - 1 >= 0 and ok[k - 1] else slips[k]
    hi = slips[k + 1] if k + 1 < len(slips) and ok[k + 1] else slips[k]
    if hi <= lo:
        return float(slips[k]), float(values[k])
    return _golden(lambda s: probe.value(s, fn), lo, hi, maximise)


def _root(probe, slips, values, fn):
    """The first slip where a field falls from > 0 to <= 0 along the converged grid, refined (Illinois).

    Returns (slip or None, note).
    """
    ok = np.isfinite(values)
    if ok[0] and values[0] <= 0.0:
        return None, "< 0 at every slip"
    for k in range(len(slips) - 1):
        if not (ok[k] and ok[k + 1]):
            break
        if values[k] > 0.0 >= values[k + 1]:
            a, b, fa, fb = slips[k], slips[k + 1], values[k], values[k + 1]
            side = 0
            for _ in range(60):
                x = (a * fb - b * fa) / (fb - fa)
                fx = probe.value(x, fn)
                if not math.isfinite(fx):
                    break
                if fx > 0.0:
                    a, fa = x, fx
                    if side == 1:
                        fb *= 0.5
                    side = 1
                else:
                    b, fb = x, fx
                    if side == -1:
                        fa *= 0.5
                    side = -1
                if abs(b - a) < 1e-9 or fx == 0.0:
                    break
            return float(x), ""
    return None, "stays > 0 to the end of the branch"


def _branch_end(wheel, terrain, options, slips, converged):
    """The largest slip with an equilibrium, bisected between the last converged and the first failed grid slip.

    Returns (slip or None, reason text: the status past the end and Td at the end).
    """
    failed = np.flatnonzero(~converged)
    if failed.size == 0:
        return None, ""
    hi = float(slips[failed[0]])
    if failed[0] == 0:
        return 0.0, "no equilibrium at 0 %"
    lo = float(slips[failed[0] - 1])
    reason, td_end = "", math.nan
    while hi - lo > BRANCH_END_TOLERANCE:
        mid = 0.5 * (lo + hi)
        solver = Solver(wheel, terrain, options)  # fresh: the end a failed solve remembers is conservative
        r_lo = solver.try_solve(lo)
        r = solver.try_solve(mid)
        if r.converged:
            lo, td_end = mid, r.td
        else:
            hi = mid
            reason = _status_text(r.status)
            td_end = r_lo.td if r_lo.converged else td_end
    if not reason:
        reason = _status_text(Solver(wheel, terrain, options).try_solve(hi).status)
    if math.isfinite(td_end):
        reason += f" beyond; Td = {td_end / kN:.3f} kN there (W = {wheel.load / kN:.3f} kN)"
    return lo, reason


def _status_text(code):
    return status_text(Status(int(code)))


def _rapid_onset(slips, values, branch_end):
    """The first slip past RAPID_REFERENCE where the slope over a grid step exceeds RAPID_FACTOR x the mean slope
    over RAPID_REFERENCE (the chord), interpolated between the midpoints of the steps.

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
    slope = np.diff(x) / np.diff(s)
    middle = 0.5 * (s[1:] + s[:-1])
    threshold = RAPID_FACTOR * reference
    for k in range(len(slope)):
        if middle[k] > i1 and slope[k] > threshold:
            if k == 0 or middle[k - 1] <= i1:
                return float(middle[k]), reference, ""
            t = (threshold - slope[k - 1]) / (slope[k] - slope[k - 1])
            return float(middle[k - 1] + t * (middle[k] - middle[k - 1])), reference, ""
    end = "" if branch_end is None else f" at {100 * branch_end:.1f} %"
    return None, reference, f"no rapid rise before the branch ends{end}"


# --- one case


def _speed(peripheral_speed):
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


def solve_case(name="default", options=None, peripheral_speed=PaperSpeed.PRINTED, slips=SLIPS):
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
    slips : array_like
        The sweep grid (fractions); default 0-60 % in 1 % steps.

    Returns
    -------
    Case
    """
    options = ModelOptions() if options is None else options
    wheel, terrain = presets.muro1993()
    wheel.peripheral_speed = _speed(peripheral_speed)
    slips = np.asarray(slips, dtype=float)
    sweep = Solver(wheel, terrain, options).sweep(slips, threads=1)
    conv = sweep.converged
    probe = _Probe(wheel, terrain, options)

    def grid(name_):
        return np.where(conv, getattr(sweep, name_), np.nan)

    rows = {}
    end, end_reason = _branch_end(wheel, terrain, options, slips, conv)

    def put(key, value, note=""):
        rows[key] = Row(QUANTITY[key], None if value is None or not math.isfinite(value) else float(value), note)

    if not conv.any():
        for q in QUANTITIES:
            put(q.key, None, "no equilibrium at any slip")
        return Case(name, options, wheel.peripheral_speed, sweep, [rows[q.key] for q in QUANTITIES], end,
                    end_reason, (math.nan, math.nan), None)

    # Fig. 10: Td_max, the optimum, Td = 0, the rapid rise of Qd/R
    put("td_max", sweep.td_max.td / kN)
    put("td_max_slip", 100.0 * sweep.td_max.slip)
    opt_note = "E4 < 0 at every slip" if sweep.optimum.e4 < 0.0 else ""
    put("td_opt", sweep.optimum.td / kN, opt_note)
    put("slip_opt", 100.0 * sweep.optimum.slip, opt_note)
    put("e4_max", sweep.optimum.e4 / KN_CM_S, opt_note)
    slip0, note = _root(probe, slips, grid("td"), lambda r: r.td)
    put("td_zero_slip", None if slip0 is None else 100.0 * slip0, note)
    slip0, note = _root(probe, slips, grid("efficiency"), lambda r: r.efficiency)
    put("eff_zero_slip", None if slip0 is None else 100.0 * slip0, note)
    reference = {}
    for key, fieldname, scale in (("qd_rapid_slip", "driving_force", kN), ("s_rapid_slip", "s", cm)):
        onset, ref, note = _rapid_onset(slips, grid(fieldname) / scale, end)
        reference[key] = ref
        put(key, None if onset is None else 100.0 * onset, note)

    # Figs. 11-15: extrema and values at 0 %
    slip, value = _extremum(probe, slips, grid("ed"), lambda r: r.ed, maximise=False)
    put("ecc_min", value / cm)
    put("ecc_min_slip", 100.0 * slip)
    slip, value = _extremum(probe, slips, grid("theta_f"), lambda r: r.theta_f, maximise=False)
    put("theta_f_min", value)
    put("theta_f_min_slip", 100.0 * slip)
    slip, value = _extremum(probe, slips, grid("theta_r"), lambda r: r.theta_r, maximise=True)
    put("theta_r_max", value, f"at {100 * slip:.1f} %")
    slip, value = _extremum(probe, slips, grid("efficiency"), lambda r: r.efficiency, maximise=True)
    put("eff_max_slip", 100.0 * slip, f"Ed max {100 * value:.1f} %")
    at0 = conv[0] and slips[0] == 0.0
    put("theta_r_0", sweep.theta_r[0] if at0 else None)
    put("e2_0", sweep.e2[0] / KN_CM_S if at0 else None)
    put("eff_0", 100.0 * sweep.efficiency[0] if at0 else None)

    # Figs. 16, 17: the stress peak at 10 %, eq. 5
    distribution = None
    r10 = probe.result(FIG16_SLIP)
    if r10 is not None:
        put("sigma_max_10", r10.sigma_max / kPa)
        put("theta_n_10", r10.theta_n)
        put("ratio_10", r10.theta_n / r10.theta_f)
        distribution = probe.solver.distribution(r10, 181)
    else:
        for key in ("sigma_max_10", "theta_n_10", "ratio_10"):
            put(key, None, "no equilibrium at 10 %")
    ratio = grid("theta_n") / grid("theta_f")
    use = np.isfinite(ratio) & (slips >= EQ5_RANGE[0] - 1e-12) & (slips <= EQ5_RANGE[1] + 1e-12)
    if np.count_nonzero(use) >= 2:
        b, a = np.polyfit(100.0 * slips[use], ratio[use], 1)
        fit_range = (float(slips[use][0]), float(slips[use][-1]))
        note = f"fit over {100 * fit_range[0]:.0f}-{100 * fit_range[1]:.0f} %"
        put("eq5_a", a, note)
        put("eq5_b", b, note)
    else:
        fit_range = (math.nan, math.nan)
        put("eq5_a", None, "fewer than 2 converged slips")
        put("eq5_b", None, "fewer than 2 converged slips")
    if end is None:
        put("branch_end", None, f"equilibrium at every slip up to {100 * slips[-1]:.0f} %")
    else:
        put("branch_end", 100.0 * end, end_reason)
    return Case(name, options, wheel.peripheral_speed, sweep, [rows[q.key] for q in QUANTITIES], end, end_reason,
                fit_range, distribution, reference)


# --- the readings


def _options_with(options, name, value):
    d = options.to_dict()
    d[name] = value
    return ModelOptions.from_dict(d)


def alternative_readings(options=None, peripheral_speed=PaperSpeed.PRINTED):
    """Every alternative reading of the paper's ambiguities, one at a time against a baseline.

    Each enumerated field of `ModelOptions` takes each of its other values; ``slip_sinkage=LITERAL_SUM`` is taken
    with the baseline's ``slip_sinkage_steps`` and with 10 steps (the printed sum depends on N); the peripheral
    speed takes the other of the printed and the energy-consistent value.

    Returns
    -------
    list of (str, ModelOptions, float)
        Name, options and R omega [m/s] of each reading.
    """
    options = ModelOptions() if options is None else options
    speed = _speed(peripheral_speed)
    out = []
    for name in ModelOptions.fields:
        current = getattr(options, name)
        if name == "slip_sinkage_steps":
            continue
        for value in type(current):
            if value == current:
                continue
            out.append((f"{name}={value.name}", _options_with(options, name, value), speed))
            if name == "slip_sinkage" and value.name == "LITERAL_SUM":
                steps = 10 if options.slip_sinkage_steps != 10 else 100
                o = _options_with(_options_with(options, name, value), "slip_sinkage_steps", steps)
                out.append((f"{name}={value.name}, N={steps}", o, speed))
    printed, consistent = (_speed(PaperSpeed.PRINTED), _speed(PaperSpeed.ENERGY_CONSISTENT))
    if math.isclose(speed, printed, rel_tol=1e-12):
        out.append(("speed=energy-consistent", options, consistent))
    elif math.isclose(speed, consistent, rel_tol=1e-12):
        out.append(("speed=printed", options, printed))
    else:
        out.append(("speed=printed", options, printed))
        out.append(("speed=energy-consistent", options, consistent))
    return out


#: Readings combined, against the default options: (name, option overrides, peripheral speed or None for the
#: baseline's). Without the velocity factor of eq. 31 (A5), at the energy-consistent speed (A3), and with the
#: contact-length plate of eq. 17 in eq. 31 (the other rut plate of A5).
COMBINATIONS = (
    ("compaction_speed=NONE, speed=energy-consistent", {"compaction_speed": "NONE"}, PaperSpeed.ENERGY_CONSISTENT),
    ("compaction_speed=NONE, rut_plate=CONTACT_LENGTH", {"compaction_speed": "NONE", "rut_plate": "CONTACT_LENGTH"},
     None),
    ("compaction_speed=NONE, rut_plate=CONTACT_LENGTH, speed=energy-consistent",
     {"compaction_speed": "NONE", "rut_plate": "CONTACT_LENGTH"}, PaperSpeed.ENERGY_CONSISTENT),
)


def combined_readings(options=None, peripheral_speed=PaperSpeed.PRINTED):
    """The readings of `COMBINATIONS` against a baseline.

    A combination is left out where one of its overrides (or its speed) is already the baseline's: it would repeat
    a single reading or a smaller combination under a name that does not describe it.

    Returns
    -------
    list of (str, ModelOptions, float)
        Name, options and R omega [m/s] of each combination.
    """
    options = ModelOptions() if options is None else options
    speed = _speed(peripheral_speed)
    out = []
    for name, overrides, combo_speed in COMBINATIONS:
        o = options
        redundant = False
        for field_name, value in overrides.items():
            value = type(getattr(options, field_name))[value]
            redundant = redundant or value == getattr(options, field_name)
            o = _options_with(o, field_name, value)
        v = speed if combo_speed is None else _speed(combo_speed)
        redundant = redundant or (combo_speed is not None and math.isclose(v, speed, rel_tol=1e-12))
        if not redundant:
            out.append((name, o, v))
    return out


def _baseline_name(options, speed):
    parts = [f"{n}={getattr(options, n).name}" for n in ModelOptions.fields
             if n != "slip_sinkage_steps" and getattr(options, n) != getattr(ModelOptions(), n)]
    if options.slip_sinkage_steps != ModelOptions().slip_sinkage_steps:
        parts.append(f"N={options.slip_sinkage_steps}")
    if not math.isclose(speed, _speed(PaperSpeed.PRINTED), rel_tol=1e-12):
        consistent = math.isclose(speed, _speed(PaperSpeed.ENERGY_CONSISTENT), rel_tol=1e-12)
        parts.append("speed=energy-consistent" if consistent else f"speed={speed / cm:.4g} cm/s")
    return ", ".join(parts) if parts else "default"


# --- figures


def _figure():
    """A matplotlib Figure on the Agg canvas (no pyplot, no display)."""
    from matplotlib.backends.backend_agg import FigureCanvasAgg
    from matplotlib.figure import Figure

    fig = Figure(figsize=(6.4, 4.4), dpi=110)
    FigureCanvasAgg(fig)
    return fig


PAPER_STYLE = dict(linestyle="none", marker="o", markersize=7, markerfacecolor="none", markeredgecolor="crimson",
                   markeredgewidth=1.6)


def _finish(fig, ax, path, title):
    ax.set_title(title, fontsize=10)
    ax.grid(True, alpha=0.3)
    ax.legend(fontsize=8, loc="best")
    fig.tight_layout()
    fig.savefig(path)
    return path


def _mark_branch_end(ax, case):
    if case.branch_end is not None:
        ax.axvline(100 * case.branch_end, color="0.4", linestyle=":", linewidth=1,
                   label=f"model: branch ends ({100 * case.branch_end:.1f} %)")


def _mark_paper_slip(ax, slip, text):
    ax.axvline(slip, color="crimson", linestyle="--", linewidth=1, alpha=0.7, label=text)


def write_figures(case, output_dir):
    """Figures 10-17 of the paper for one case, as PNG files in output_dir.

    Returns
    -------
    list of str
        The files written.

    Raises
    ------
    ImportError
        If matplotlib is not installed (``pip install terrawheel[plot]``).
    """
    try:
        import matplotlib  # noqa: F401
    except ImportError as error:
        raise ImportError("the validation figures need matplotlib: pip install terrawheel[plot]") from error
    sw, ok = case.sweep, case.sweep.converged
    i = 100.0 * np.asarray(sw.slip)[ok]

    def f(name):
        return np.asarray(getattr(sw, name))[ok]

    speed = f"Rω = {case.peripheral_speed / cm:.2f} cm/s"
    subtitle = f"({case.name}, {speed})"
    files = []

    def out(name):
        return os.path.join(output_dir, name)

    def paper(key):
        return QUANTITY[key].paper

    # Fig. 10
    fig = _figure()
    ax = fig.add_subplot()
    ax.plot(i, f("driving_force") / kN, "-", color="C0", label="model: Qd/R")
    ax.plot(i, f("td") / kN, "-", color="C1", label="model: Td")
    ax.plot([paper("td_max_slip")], [paper("td_max")], **PAPER_STYLE, label="paper: Td_max 0.127 kN at 21 %")
    ax.plot([paper("slip_opt")], [paper("td_opt")], **{**PAPER_STYLE, "marker": "s"},
            label="paper: Td_opt 0.097 kN at 10 %")
    ax.plot([paper("td_zero_slip")], [0.0], **{**PAPER_STYLE, "marker": "^"}, label="paper: Td = 0 at 43 %")
    _mark_paper_slip(ax, 55.0, "paper: rapid rise, cannot move (~55 %)")
    _mark_branch_end(ax, case)
    ax.axhline(0.0, color="k", linewidth=0.6)
    ax.set_xlim(0, 60)
    ax.set_xlabel("slip ratio i_d (%)")
    ax.set_ylabel("Qd/R, Td (kN)")
    files.append(_finish(fig, ax, out("fig10.png"), f"Fig. 10: driving force and effective driving force {subtitle}"))

    # Fig. 11
    fig = _figure()
    ax = fig.add_subplot()
    ax.plot(i, f("s") / cm, "-", color="C0", label="model: total sinkage s")
    ax.plot(i, f("ss") / cm, "--", color="C2", label="model: slip sinkage s_s")
    _mark_paper_slip(ax, 55.0, "paper: s rises rapidly from ~55 %")
    _mark_branch_end(ax, case)
    ax.set_xlim(0, 60)
    ax.set_ylim(bottom=0.0)
    ax.set_xlabel("slip ratio i_d (%)")
    ax.set_ylabel("s (cm)")
    files.append(_finish(fig, ax, out("fig11.png"), f"Fig. 11: total sinkage {subtitle}"))

    # Fig. 12
    fig = _figure()
    ax = fig.add_subplot()
    ax.plot(i, f("ed") / cm, "-", color="C0", label="model: e_d")
    ax.plot([paper("ecc_min_slip")], [paper("ecc_min")], **PAPER_STYLE, label="paper: e_d,min 4.2 cm at 0 %")
    _mark_branch_end(ax, case)
    ax.set_xlim(0, 60)
    ax.set_ylim(bottom=0.0)
    ax.set_xlabel("slip ratio i_d (%)")
    ax.set_ylabel("e_d (cm)")
    files.append(_finish(fig, ax, out("fig12.png"), f"Fig. 12: eccentricity of the vertical reaction {subtitle}"))

    # Fig. 13 (degrees, as the paper's figure)
    deg = 180.0 / math.pi
    fig = _figure()
    ax = fig.add_subplot()
    ax.plot(i, f("theta_f") * deg, "-", color="C0", label="model: θf")
    ax.plot(i, f("theta_r") * deg, "-", color="C1", label="model: θr")
    ax.axhline(paper("theta_f_min") * deg, color="C0", linestyle="--", linewidth=1, alpha=0.7,
               label="paper: θf,min 0.629 rad (slip illegible)")
    ax.axhline(paper("theta_r_max") * deg, color="C1", linestyle="--", linewidth=1, alpha=0.7,
               label="paper: θr,max 0.244 rad")
    ax.plot([0.0], [paper("theta_r_0") * deg], **PAPER_STYLE, label="paper: θr 0.175 rad at 0 %")
    _mark_branch_end(ax, case)
    ax.set_xlim(0, 60)
    ax.set_xlabel("slip ratio i_d (%)")
    ax.set_ylabel("θf, θr (deg)")
    files.append(_finish(fig, ax, out("fig13.png"), f"Fig. 13: entry and exit angles {subtitle}"))

    # Fig. 14
    fig = _figure()
    ax = fig.add_subplot()
    for k, (name, label) in enumerate((("e1", "E1 input"), ("e2", "E2 rut making"), ("e3", "E3 slip"),
                                       ("e4", "E4 drawbar"))):
        ax.plot(i, f(name) / KN_CM_S, "-", color=f"C{k}", label=f"model: {label}")
    ax.plot([0.0], [paper("e2_0")], **PAPER_STYLE, label="paper: E2 0.934 kN cm/s at 0 %")
    ax.plot([paper("slip_opt")], [paper("e4_max")], **{**PAPER_STYLE, "marker": "s"},
            label="paper: E4max 2.359 kN cm/s at 10 %")
    _mark_paper_slip(ax, 55.0, "paper: E1, E3 rise rapidly from ~55 %")
    _mark_branch_end(ax, case)
    ax.axhline(0.0, color="k", linewidth=0.6)
    ax.set_xlim(0, 60)
    ax.set_xlabel("slip ratio i_d (%)")
    ax.set_ylabel("E1, E2, E3, E4 (kN cm/s)")
    files.append(_finish(fig, ax, out("fig14.png"), f"Fig. 14: energies per second {subtitle}"))

    # Fig. 15
    fig = _figure()
    ax = fig.add_subplot()
    ax.plot(i, 100.0 * f("efficiency"), "-", color="C0", label="model: Ed")
    ax.plot([0.0], [paper("eff_0")], **PAPER_STYLE, label="paper: Ed,max 68.1 % at 0 %")
    ax.plot([paper("eff_zero_slip")], [0.0], **{**PAPER_STYLE, "marker": "^"}, label="paper: Ed = 0 at 43 %")
    _mark_branch_end(ax, case)
    ax.axhline(0.0, color="k", linewidth=0.6)
    ax.set_xlim(0, 60)
    ax.set_ylim(max(-100.0, ax.get_ylim()[0]), 100.0)
    ax.set_xlabel("slip ratio i_d (%)")
    ax.set_ylabel("Ed (%)")
    files.append(_finish(fig, ax, out("fig15.png"), f"Fig. 15: tractive power efficiency {subtitle}"))

    # Fig. 16 (theta in degrees)
    fig = _figure()
    ax = fig.add_subplot()
    if case.distribution is not None:
        dist = case.distribution
        ax.plot(dist["theta"] * deg, dist["sigma"] / kPa, "-", color="C0", label="model: σ(θ)")
        ax.plot(dist["theta"] * deg, dist["tau"] / kPa, "-", color="C1", label="model: τ(θ)")
        ax.plot([case.value("theta_n_10") * deg], [case.value("sigma_max_10")], "x", color="C0",
                label=f"model: σmax {case.value('sigma_max_10'):.1f} kPa at {case.value('theta_n_10'):.3f} rad")
    ax.plot([paper("theta_n_10") * deg], [paper("sigma_max_10")], **PAPER_STYLE,
            label="paper: σmax 156.2 kPa at θN 0.300 rad")
    ax.axvline(0.0, color="k", linewidth=0.6)
    ax.set_ylim(bottom=0.0)
    ax.set_xlabel("central angle θ (deg), + towards the front")
    ax.set_ylabel("σ, τ (kPa)")
    files.append(_finish(fig, ax, out("fig16.png"), f"Fig. 16: stresses at i_d = 10 % {subtitle}"))

    # Fig. 17
    fig = _figure()
    ax = fig.add_subplot()
    ratio = f("theta_n") / f("theta_f")
    upto = i <= 100 * EQ5_RANGE[1] + 1e-9
    ax.plot(i[upto], ratio[upto], ".", color="C0", label="model: θN/θf")
    line = np.linspace(0.0, 50.0, 2)
    a, b = case.value("eq5_a"), case.value("eq5_b")
    if a is not None:
        fitted = np.linspace(100.0 * case.fit_range[0], 100.0 * case.fit_range[1], 2)
        ax.plot(fitted, a + b * fitted, "-", color="C0",
                label=f"model fit: {a:.3f} {'+' if b >= 0 else '−'} {abs(b):.2e} i_d")
    ax.plot(line, paper("eq5_a") + paper("eq5_b") * line, "--", color="crimson",
            label="paper eq. 5: 0.391 + 1.82e-3 i_d")
    ax.plot([10.0], [paper("ratio_10")], **PAPER_STYLE, label="paper: 0.450 at 10 %")
    ax.set_xlim(0, 50)
    ax.set_ylim(0.0, 1.0)
    ax.set_xlabel("slip ratio i_d (%)")
    ax.set_ylabel("θN/θf")
    files.append(_finish(fig, ax, out("fig17.png"), f"Fig. 17: position of the largest normal stress {subtitle}"))
    return files


# --- files


def _write_table_csv(path, cases):
    """Long CSV: one line per (reading, quantity)."""
    with open(path, "w", encoding="utf-8", newline="") as stream:
        writer = csv.writer(stream)
        writer.writerow(["reading", "peripheral_speed_cm_s", "quantity", "label", "unit", "paper", "model",
                         "difference", "relative", "note"])
        for case in cases:
            for row in case.rows:
                q = row.quantity

                def num(x):
                    return "" if x is None else repr(float(x))

                writer.writerow([case.name, f"{case.peripheral_speed / cm:.6g}", q.key, q.label, q.unit,
                                 num(q.paper), num(row.model), num(row.difference), num(row.relative), row.note])
    return path


def _write_matrix_csv(path, report):
    """Wide CSV: one line per reading, one column per quantity, with the change against the baseline."""
    with open(path, "w", encoding="utf-8", newline="") as stream:
        writer = csv.writer(stream)
        keys = [q.key for q in QUANTITIES]
        writer.writerow(["reading", "peripheral_speed_cm_s", "noticeable"] + keys)
        writer.writerow(["paper", "", ""] + ["" if q.paper is None else repr(q.paper) for q in QUANTITIES])
        for case in [report.baseline] + report.readings + report.combinations:
            flagged = report.noticeable.get(case.name, [])
            writer.writerow([case.name, f"{case.peripheral_speed / cm:.6g}", " ".join(flagged)]
                            + ["" if case.value(k) is None else repr(case.value(k)) for k in keys])
    return path


def _definitions():
    return (
        f"Slips and Ed in %, angles in rad. 'Rapid rise': the first slip where the slope over a 1 % step exceeds "
        f"{RAPID_FACTOR:g} x the mean slope over {100 * RAPID_REFERENCE[0]:.0f}-{100 * RAPID_REFERENCE[1]:.0f} %. "
        f"eq. 5: least squares of θN/θf = a + b i_d (i_d in %) over the converged slips "
        f"{100 * EQ5_RANGE[0]:.0f}-{100 * EQ5_RANGE[1]:.0f} %. End of branch: the largest slip with an equilibrium "
        f"(bisected to {BRANCH_END_TOLERANCE:g}). A change is noticeable above {100 * NOTICEABLE_RELATIVE:g} % of the "
        f"baseline value (a slip: above {NOTICEABLE_SLIP:g} percentage point), or where a number exists under only "
        f"one reading.\n"
    )


def run(output_dir, options=None, peripheral_speed=PaperSpeed.PRINTED, readings=True, figures=None):
    """Validate the model against the numbers of the paper's section "Experimental verification".

    Parameters
    ----------
    output_dir : str or os.PathLike
        Directory for the figures and tables (created if missing).
    options : ModelOptions, optional
        The baseline reading (default: ``ModelOptions()``).
    peripheral_speed : PaperSpeed, str or float, default PaperSpeed.PRINTED
        ``PaperSpeed.PRINTED`` (7.07 cm/s), ``PaperSpeed.ENERGY_CONSISTENT`` (27.02 cm/s), 'printed',
        'energy-consistent', or R omega in m/s.
    readings : bool, default True
        Also solve every alternative reading (`alternative_readings`) and the `COMBINATIONS`, and write the
        matrix.
    figures : bool, optional
        Draw the figures; by default only if matplotlib is installed. True requires it.

    Returns
    -------
    ValidationReport
    """
    options = ModelOptions() if options is None else options
    speed = _speed(peripheral_speed)
    output_dir = os.fspath(output_dir)
    os.makedirs(output_dir, exist_ok=True)
    baseline = solve_case(_baseline_name(options, speed), options, speed)
    single = [solve_case(n, o, v) for n, o, v in (alternative_readings(options, speed) if readings else [])]
    combined = [solve_case(n, o, v) for n, o, v in (combined_readings(options, speed) if readings else [])]
    changes, noticeable = {}, {}
    for case in single + combined:
        changes[case.name] = {q.key: _change(q, baseline.value(q.key), case.value(q.key), baseline.value("eq5_a"))
                              for q in QUANTITIES}
        noticeable[case.name] = [k for k, c in changes[case.name].items() if _is_noticeable(QUANTITY[k], c)]
    report = ValidationReport(baseline, single, changes, noticeable, combinations=combined)

    if figures is None:
        try:
            import matplotlib  # noqa: F401

            figures = True
        except ImportError:
            figures = False
    if figures:
        report.figures = write_figures(baseline, output_dir)
    files = list(report.figures)
    header = (f"# Validation against Muro (1993): {baseline.name}, Rω = {speed / cm:.4g} cm/s\n\n" + _definitions()
              + "\n")
    path = os.path.join(output_dir, "table.md")
    with open(path, "w", encoding="utf-8") as stream:
        stream.write(header + table_markdown(baseline))
        stream.write("\n## What the paper's numbers imply about each other\n\n" + arithmetic_markdown())
    files.append(path)
    files.append(_write_table_csv(os.path.join(output_dir, "table.csv"), [baseline]))
    if readings:
        path = os.path.join(output_dir, "readings.md")
        with open(path, "w", encoding="utf-8") as stream:
            stream.write(header + "## Readings x reported numbers (one at a time)\n\n" + matrix_markdown(report))
            stream.write("\n## Combined readings\n\n" + matrix_markdown(report, combined, "[%d]"))
            for case in single + combined:
                if noticeable[case.name]:
                    stream.write(f"\n## {case.name} (Rω = {case.peripheral_speed / cm:.4g} cm/s)\n\n")
                    stream.write(table_markdown(case))
        files.append(path)
        files.append(_write_matrix_csv(os.path.join(output_dir, "readings.csv"), report))
        files.append(_write_table_csv(os.path.join(output_dir, "readings_long.csv"), [baseline] + single + combined))
    report.files = files
    return report


def build_parser(prog="terrawheel validate"):
    """The argument parser of ``terrawheel validate``."""
    parser = argparse.ArgumentParser(
        prog=prog,
        description="Solve the paper's case, compare every number its text reports, and write figures 10-17 and "
                    "the tables (Markdown, CSV), for the defaults and for each alternative reading.",
    )
    add_arguments(parser)
    return parser


def add_arguments(parser):
    """Add the options of ``terrawheel validate`` to an argparse parser (e.g. a subparser)."""
    parser.add_argument("--output", "-o", metavar="DIR", default="validation",
                        help="output directory (default: ./validation)")
    parser.add_argument("--speed", choices=("printed", "energy-consistent"), default="printed",
                        help="peripheral speed: the printed 7.07 cm/s or the energy-consistent 27.02 cm/s "
                             "(default: printed)")
    parser.add_argument("--no-readings", action="store_true", help="only the baseline, not the alternative readings")
    parser.add_argument("--no-figures", action="store_true", help="only the tables, not the figures")
    return parser


def main(argv=None):
    """Run ``terrawheel validate [--output DIR] [--speed printed|energy-consistent]``.

    Parameters
    ----------
    argv : list of str or argparse.Namespace, optional
        The arguments after ``validate`` (``sys.argv[1:]`` if omitted), or the namespace a parser with
        `add_arguments` has parsed them into.

    Returns
    -------
    int
        0 when the report was written, 2 for bad arguments or an unwritable directory.
    """
    if isinstance(argv, argparse.Namespace):
        args = argv
    else:
        try:
            args = build_parser().parse_args(argv)
        except SystemExit as exit_:
            return int(exit_.code or 0)
    try:
        report = run(args.output, peripheral_speed=args.speed, readings=not args.no_readings,
                     figures=False if args.no_figures else None)
    except OSError as error:
        print(f"terrawheel validate: error: cannot write {args.output}: {error.strerror}", file=sys.stderr)
        return 2
    print(report.table_markdown())
    if not report.figures and not args.no_figures:
        print("figures skipped: matplotlib is not installed (pip install terrawheel[plot])", file=sys.stderr)
    print(f"wrote {len(report.files)} files to {args.output}")
    return 0


__all__ = [
    "Case",
    "QUANTITIES",
    "Quantity",
    "Row",
    "SLIPS",
    "ValidationReport",
    "COMBINATIONS",
    "alternative_readings",
    "add_arguments",
    "arithmetic_markdown",
    "combined_readings",
    "paper_arithmetic",
    "build_parser",
    "main",
    "run",
    "short_name",
    "solve_case",
    "write_figures",
]
