# SPDX-License-Identifier: MIT
"""The paper's numbers: every value the section "Experimental verification" of Muro (1993) reports for its case
(W = 1.52 kN, R = 16 cm, B = 9.5 cm, Table 1), the axis ranges of its Figs. 10-17, and what the numbers imply
about each other by arithmetic alone (`paper_arithmetic`)."""

import math
from dataclasses import dataclass
from typing import Optional

from .. import presets
from .._core import CompactionFactor, CompactionSpeed, ModelOptions, RutPlate
from ..solver import Solver
from ..units import cm, kN

#: The groups of the score (docs/validation.md, "The score"), in the order of the tables.
GROUPS = ("stress", "slips", "forces", "energies", "geometry")
GROUP_LABELS = {"stress": "stress shape", "slips": "slips", "forces": "forces", "energies": "energies",
                "geometry": "geometry"}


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
    group : str
        One of `GROUPS`.
    slip : bool
        True for a slip location (compared in percentage points).
    scored : bool
        False for a number the score leaves out because another scored number determines it (`same_as`).
    same_as : str
        Why an unscored number is not independent.
    """

    key: str
    label: str
    unit: str
    paper: Optional[float]
    paper_text: str
    group: str
    slip: bool = False
    scored: bool = True
    same_as: str = ""


#: Every number of the section "Experimental verification" for the case of Table 1, in the order of the text.
QUANTITIES = (
    Quantity("td_max", "Td_max", "kN", 0.127, "0.127", "forces"),
    Quantity("td_max_slip", "slip of Td_max", "%", 21.0, "21", "slips", slip=True),
    Quantity("td_zero_slip", "slip where Td = 0", "%", 43.0, "43", "slips", slip=True),
    Quantity("td_opt", "Td_opt (Td at argmax E4)", "kN", 0.097, "0.097", "forces"),
    Quantity("slip_opt", "i_d,opt (argmax E4)", "%", 10.0, "10", "slips", slip=True),
    Quantity("qd_rapid_slip", "Qd/R starts rising rapidly", "%", 55.0, "~55", "slips", slip=True),
    Quantity("s_rapid_slip", "s starts rising rapidly", "%", 55.0, "~55", "slips", slip=True),
    Quantity("ecc_min", "ed min", "cm", 4.2, "4.2", "geometry"),
    Quantity("ecc_min_slip", "slip of ed min", "%", 0.0, "0", "slips", slip=True),
    Quantity("theta_f_min", "theta_f min", "rad", 0.629, "0.629", "geometry"),
    Quantity("theta_f_min_slip", "slip of theta_f min", "%", None, "illegible ('≈70' in the scan)", "slips",
             slip=True),
    Quantity("theta_r_0", "theta_r at 0 %", "rad", 0.175, "0.175", "geometry"),
    Quantity("theta_r_max", "theta_r max", "rad", 0.244, "0.244", "geometry"),
    Quantity("e1_rapid_slip", "E1 starts rising rapidly", "%", 55.0, "~55", "slips", slip=True, scored=False,
             same_as="E1 = (Qd/R) Rω: the onset of Qd/R"),
    Quantity("e2_0", "E2 at 0 %", "kN cm/s", 0.934, "0.934", "energies"),
    Quantity("e3_rapid_slip", "E3 starts rising rapidly", "%", 55.0, "~55", "slips", slip=True),
    Quantity("e4_max", "E4max", "kN cm/s", 2.359, "2.359", "energies"),
    Quantity("eff_0", "Ed at 0 %", "%", 68.1, "68.1", "energies"),
    Quantity("eff_max_slip", "slip of Ed max", "%", 0.0, "0", "slips", slip=True),
    Quantity("eff_zero_slip", "slip where Ed turns negative", "%", 43.0, "43", "slips", slip=True, scored=False,
             same_as="Ed = Td R(1 − i_d)/Qd: the root of Td"),
    Quantity("sigma_max_10", "sigma_max at 10 %", "kPa", 156.2, "156.2", "stress"),
    Quantity("theta_n_10", "theta_N at 10 %", "rad", 0.300, "0.300", "stress"),
    Quantity("ratio_10", "theta_N/theta_f at 10 %", "-", 0.450, "0.450", "stress"),
    Quantity("theta_f_10", "theta_f at 10 %", "rad", 0.300 / 0.450, "0.667 (= 0.300/0.450)", "geometry",
             scored=False, same_as="θN/(θN/θf) at 10 %: both are scored"),
    Quantity("eq5_a", "eq. 5 a", "-", 0.391, "0.391", "stress"),
    Quantity("eq5_b", "eq. 5 b", "1/%", 1.82e-3, "1.82e-3", "stress"),
    Quantity("branch_end", "end of branch (cannot move)", "%", 55.0, "~55", "slips", slip=True),
)
QUANTITY = {q.key: q for q in QUANTITIES}

#: The axis ranges of the paper's figures as printed (x: slip in %, or θ in degrees for Fig. 16).
AXES = {
    "fig10": {"x": (0.0, 60.0), "y": (-1.5, 1.5)},    # Td, Qd/R [kN]
    "fig11": {"x": (0.0, 60.0), "y": (0.0, 15.0)},    # s [cm]
    "fig12": {"x": (0.0, 60.0), "y": (0.0, 15.0)},    # ed [cm]
    "fig13": {"x": (0.0, 60.0), "y": (0.0, 90.0)},    # θf, θr [deg]
    "fig14": {"x": (0.0, 60.0), "y": (-5.0, 10.0)},   # E1-E4 [kN cm/s]
    "fig15": {"x": (0.0, 60.0), "y": (-100.0, 100.0)},  # Ed [%]
    "fig16": {"x": (-20.0, 40.0), "y": (0.0, 200.0)},   # σ, τ [kPa] against θ [deg]
    "fig17": {"x": (0.0, 50.0), "y": (0.0, 1.0)},     # θN/θf
}


def paper_values():
    """dict: quantity key -> the paper's value (None where illegible)."""
    return {q.key: q.paper for q in QUANTITIES}


def _compaction_at_rest(options, speed_cm_s):
    """Lcd [kN] of eq. 31 at the paper's own angles at rest (θf = θf,min, θr = θr(0), Td = 0), from the engine."""
    wheel, terrain = presets.muro1993()
    wheel.peripheral_speed = speed_cm_s * cm
    P = paper_values()
    forces = Solver(wheel, terrain, options).evaluate(0.0, P["theta_f_min"], P["theta_r_0"], 0.0)
    return forces["compaction"] / kN


#: The readings of eq. 31 of `paper_arithmetic` (5): name -> ModelOptions overrides.
EQ31_READINGS = {
    "none": dict(compaction_speed=CompactionSpeed.NONE),
    "direct": dict(compaction_speed=CompactionSpeed.DEPTH_FROM_SURFACE, compaction_factor=CompactionFactor.DIRECT),
    "inverted": dict(compaction_speed=CompactionSpeed.DEPTH_FROM_SURFACE,
                     compaction_factor=CompactionFactor.INVERTED),
}


def paper_arithmetic():
    """What the paper's reported numbers imply about each other (docs/validation.md, "The paper's numbers").

    Uses the values of `QUANTITIES`, the wheel and Table 1 in the paper's units, and the relations
    E4 = Td V, V = R omega (1 - i_d), E2 = Lcd V, Ed = Td/(Qd/R) at i_d = 0 (eq. 43) and
    Td = (Qd/R) cos(theta_ed) - Lcd (eq. 35) with theta_ed = asin(ed/R) (or 0); eq. 31 is evaluated by the
    engine at the paper's own angles at rest.

    Returns
    -------
    dict
        name -> value, in kN, cm, cm/s, kN cm/s, rad or as a fraction; see the keys.
    """
    P = paper_values()
    wheel = presets.muro1993_wheel_paper_units()
    R = wheel.radius
    speeds = {"printed": wheel.peripheral_speed, "consistent": presets.energy_consistent_speed_cm_s}
    eff0, i_opt, i_m = P["eff_0"] / 100.0, P["slip_opt"] / 100.0, P["td_max_slip"] / 100.0
    out = {}
    # (1) resolution (a): E4max and Td_opt give the wheel speed at the optimum, hence R omega
    out["v_at_optimum"] = P["e4_max"] / P["td_opt"]
    out["speed_from_e4"] = out["v_at_optimum"] / (1.0 - i_opt)
    out["speed_ratio"] = out["speed_from_e4"] / speeds["printed"]
    # resolution (b): the printed speed holds, so E4max gives Td_opt; Td_max >= Td_opt
    out["td_opt_from_e4_printed"] = P["e4_max"] / (speeds["printed"] * (1.0 - i_opt))
    out["td_opt_factor_printed"] = out["td_opt_from_e4_printed"] / P["td_opt"]
    out["td_max_factor_printed"] = out["td_opt_from_e4_printed"] / P["td_max"]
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
    # (5) eq. 31 at the paper's own angles at rest, s(0) = R(cos θr - cos θf), for each reading of its velocity
    # factor and each rut plate: Lcd(0) and E2(0) = Lcd(0) R omega at both speeds
    tf, tr = P["theta_f_min"], P["theta_r_0"]  # theta_f(0) >= theta_f min
    out["s_at_rest"] = R * (math.cos(tr) - math.cos(tf))
    for factor, overrides in EQ31_READINGS.items():
        for plate, rut in (("advance", RutPlate.WHEEL_ADVANCE), ("contact", RutPlate.CONTACT_LENGTH)):
            options = ModelOptions(rut_plate=rut, **overrides)
            for name, v in speeds.items():
                lcd = _compaction_at_rest(options, v)
                out[f"lcd0_{factor}_{plate}_{name}"] = lcd
                out[f"e2_0_{factor}_{plate}_{name}"] = lcd * v
    lcd = out["lcd0_none_advance_printed"]  # the floor of every factor >= 1
    out["td0_floor_advance"] = eff0 * lcd / (cos_ed - eff0)
    out["td0_floor_advance_zero_angle"] = eff0 * lcd / (1.0 - eff0)
    # (6) theta_N and theta_N/theta_f at 10 % give theta_f(10 %); eq. 5 at 10 %
    out["theta_f_10"] = P["theta_n_10"] / P["ratio_10"]
    out["eq5_at_10"] = P["eq5_a"] + 10.0 * P["eq5_b"]
    return out


def arithmetic_markdown(a=None):
    """`paper_arithmetic` as a Markdown list (docs/validation.md, "The paper's numbers")."""
    a = paper_arithmetic() if a is None else a
    P = paper_values()
    v = a["speed_from_e4"]
    lines = [
        f"1. **Resolution (a), the printed speed is wrong.** E4max = {P['e4_max']} kN cm/s with Td_opt = "
        f"{P['td_opt']} kN gives V = {a['v_at_optimum']:.2f} cm/s at i_d = {P['slip_opt']:.0f} %, i.e. "
        f"Rω = V/(1 − i_d) = {v:.2f} cm/s, {a['speed_ratio']:.3f} times the printed 7.07 cm/s.",
        f"2. **Resolution (b), the printed speed holds and the two printed Td are the outliers.** At 7.07 cm/s "
        f"E4max gives Td_opt = E4max/(Rω (1 − 0.10)) = {a['td_opt_from_e4_printed']:.3f} kN, "
        f"{a['td_opt_factor_printed']:.2f} times the printed {P['td_opt']} kN and, as Td_max >= Td_opt, at least "
        f"{a['td_max_factor_printed']:.2f} times the printed Td_max = {P['td_max']} kN.",
        f"3. Ed(0) = {P['eff_0']} % with Td(0) <= Td_max = {P['td_max']} kN bounds Qd/R(0) = Td(0)/Ed(0) <= "
        f"{a['qd_r0_bound']:.3f} kN.",
        f"4. E2(0) = {P['e2_0']} kN cm/s gives Lcd(0) = E2/Rω = {a['lcd0_printed']:.3f} kN at 7.07 cm/s and "
        f"{a['lcd0_consistent']:.4f} kN at {v:.2f} cm/s. With Ed(0) = Td/(Qd/R) = cos θed − Lcd/(Qd/R) and "
        f"θed = asin(ed,min/R) = {a['theta_ed0']:.3f} rad: at 7.07 cm/s Qd/R(0) = {a['qd_r0_printed']:.3f} kN and "
        f"Td(0) = {a['td0_printed']:.3f} kN (θed = 0: {a['td0_printed_zero_angle']:.3f} kN), above the printed "
        f"Td_max but below the Td_opt of resolution (b), {a['td_opt_from_e4_printed']:.3f} kN: E2(0), Ed(0) and "
        f"E4max agree with each other at the printed speed; at {v:.2f} cm/s Qd/R(0) = "
        f"{a['qd_r0_consistent']:.3f} kN and Td(0) = {a['td0_consistent']:.3f} kN "
        f"(θed = 0: {a['td0_consistent_zero_angle']:.3f} kN), below the printed Td_max: they agree with "
        f"resolution (a). E2(0) fits Ed(0) and the printed Td_max only for Rω >= {a['speed_min_for_e2']:.1f} cm/s "
        f"({a['speed_min_for_e2_zero_angle']:.1f} cm/s with θed = 0).",
        f"5. **The optimum against Td_max, at any speed.** E4 = Td V: E4(21 %)/E4(10 %) = Td_max (1 − 0.21)/"
        f"(Td_opt (1 − 0.10)) = {a['e4_ratio_21_10']:.3f} > 1, so E4 cannot be largest at 10 % if "
        f"Td = {P['td_max']} kN at 21 %: that needs Td(21 %) <= {a['td_21_max_for_opt_10']:.4f} kN. At an optimum "
        f"dTd/di_d = Td/(1 − i_d) = {a['td_slope_at_opt']:.3f} kN per unit slip, but Td must still rise by "
        f"{P['td_max'] - P['td_opt']:.3f} kN to 21 %, a mean slope of {a['td_mean_slope_10_21']:.3f}. A parabola "
        f"with its vertex at (21 %, {P['td_max']} kN) through Td(10 %) = {P['td_opt']} kN puts the optimum at "
        f"{100 * a['parabola_slip_opt']:.1f} % with Td_opt = {a['parabola_td_opt']:.4f} kN.",
        f"6. **E2(0) against eq. 31, by its velocity factor.** Eq. 31 at the paper's own angles at rest "
        f"(θf = θf,min = {P['theta_f_min']}, θr = {P['theta_r_0']} rad: s(0) = R(cos θr − cos θf) = "
        f"{a['s_at_rest']:.3f} cm; θf(0) >= θf,min, so these are lower bounds where the factor is >= 1) gives, "
        f"with the plate 2πR(1 − i_d) (contact length in brackets):",
    ]
    for factor, text in (("none", "no velocity factor"), ("direct", "the factor of eq. 17 (direct)"),
                         ("inverted", "the factor inverted, as the OCR shows it")):
        lines.append(
            f"   - {text}: Lcd(0) = {a[f'lcd0_{factor}_advance_printed']:.3f} kN "
            f"({a[f'lcd0_{factor}_contact_printed']:.3f}) at 7.07 cm/s, E2(0) = "
            f"{a[f'e2_0_{factor}_advance_printed']:.3f} kN cm/s ({a[f'e2_0_{factor}_contact_printed']:.3f}); "
            f"Lcd(0) = {a[f'lcd0_{factor}_advance_consistent']:.4f} kN at {v:.2f} cm/s, E2(0) = "
            f"{a[f'e2_0_{factor}_advance_consistent']:.3f} kN cm/s ({a[f'e2_0_{factor}_contact_consistent']:.3f});")
    none_p, none_c = a["e2_0_none_advance_printed"], a["e2_0_none_advance_consistent"]
    inv_p, inv_c = a["e2_0_inverted_advance_printed"], a["e2_0_inverted_advance_consistent"]
    lines += [
        f"   so with a factor >= 1 the printed E2(0) = {P['e2_0']} lies {100 * (1 - P['e2_0'] / none_p):.0f} % below "
        f"the floor at 7.07 cm/s but {100 * (1 - P['e2_0'] / none_c):.0f} % below it at {v:.2f} cm/s: E2(0) "
        f"favours the printed speed, and with Ed(0) = {P['eff_0']} % the floor gives Td(0) >= "
        f"{a['td0_floor_advance']:.3f} kN ({a['td0_floor_advance_zero_angle']:.3f} kN with θed = 0), against the "
        f"printed Td_max. With the inverted factor (< 1 above V0) there is no such floor: E2(0) = {inv_p:.3f} "
        f"({100 * (inv_p / P['e2_0'] - 1):+.0f} %) at 7.07 cm/s and {inv_c:.3f} ({100 * (inv_c / P['e2_0'] - 1):+.0f} %) "
        f"at {v:.2f} cm/s: both near the printed value, so E2(0) no longer tells the speeds apart.",
        f"7. θN = {QUANTITY['theta_n_10'].paper_text} rad with θN/θf = {QUANTITY['ratio_10'].paper_text} at 10 % "
        f"gives θf(10 %) = {a['theta_f_10']:.3f} rad, {100 * (a['theta_f_10'] / P['theta_f_min'] - 1):.0f} % above "
        f"θf,min = {P['theta_f_min']} rad (θf rises after its minimum, Fig. 13). The reported ratio lies "
        f"{100 * (P['ratio_10'] / a['eq5_at_10'] - 1):.0f} % above the paper's own eq. 5 line "
        f"({a['eq5_at_10']:.3f} at 10 %): one point off a fitted line, not an inconsistency.",
    ]
    return "\n".join(lines) + "\n"


__all__ = ["AXES", "EQ31_READINGS", "GROUPS", "GROUP_LABELS", "QUANTITIES", "QUANTITY", "Quantity",
           "arithmetic_markdown", "paper_arithmetic", "paper_values"]
