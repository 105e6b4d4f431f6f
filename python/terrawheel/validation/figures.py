# SPDX-License-Identifier: MIT
"""Figures 10-17 of the paper for a case, drawn with matplotlib's Agg canvas (no pyplot, no display).

Every figure uses the paper's axis ranges (`paper.AXES`) and units, one angle unit (degrees in Figs. 13 and 16,
as the paper's), the model's curves up to the end of its equilibrium branch, and the paper's values in one style
(`PAPER_COLOR`, open diamonds; a value with a single coordinate as a dashed line). Figs. 10, 14 and 15 overlay a
second reading (dashed), Fig. 17 the fit of eq. 5 with and without the slips near the end of the branch.
"""

import math
import os

import numpy as np

from ..units import cm, kN, kPa
from .cases import EQ5_RANGE, EQ5_TRIM, KN_CM_S, td_fall_onset
from .paper import AXES, QUANTITY
from .readings import short_name

#: The colour of every value of the paper (no model curve uses it).
PAPER_COLOR = "#c000c0"
PAPER_MARKER = dict(linestyle="none", marker="D", markersize=7, markerfacecolor="none",
                    markeredgecolor=PAPER_COLOR, markeredgewidth=1.6, clip_on=False, zorder=5)
PAPER_LINE = dict(color=PAPER_COLOR, linestyle="--", linewidth=1.1)
DEG = 180.0 / math.pi


def _figure():
    """A matplotlib Figure on the Agg canvas (no pyplot, no display)."""
    from matplotlib.backends.backend_agg import FigureCanvasAgg
    from matplotlib.figure import Figure

    fig = Figure(figsize=(6.4, 6.2), dpi=110)
    FigureCanvasAgg(fig)
    return fig


def _finish(fig, ax, key, path, title):
    ax.set_xlim(*AXES[key]["x"])
    ax.set_ylim(*AXES[key]["y"])
    ax.set_title(title, fontsize=9)
    ax.grid(True, alpha=0.3)
    longest = max(len(label) for label in ax.get_legend_handles_labels()[1])
    ax.legend(fontsize=7, loc="upper center", bbox_to_anchor=(0.5, -0.13), ncol=1 if longest > 48 else 2,
              frameon=False)
    fig.tight_layout()
    fig.savefig(path)
    return path


def _branch(case):
    """The converged grid points up to the end of the branch: (slip in %, field getter)."""
    sw = case.sweep
    slip = np.asarray(sw.slip)
    keep = np.asarray(sw.converged).copy()
    if case.branch_end is not None:
        keep &= slip <= case.branch_end + 1e-12

    def field(name):
        return np.asarray(getattr(sw, name))[keep]

    return 100.0 * slip[keep], field


def _mark_branch_end(ax, case, label="model", linestyle=":"):
    if case.branch_end is not None:
        ax.axvline(100 * case.branch_end, color="0.45", linestyle=linestyle, linewidth=1,
                   label=f"{label}: branch ends ({100 * case.branch_end:.1f} %)")


def _paper(key):
    return QUANTITY[key].paper


def write_figures(case, output_dir, alternative=None, other_speed=None):
    """Figures 10-17 of the paper for one case, as PNG files in output_dir.

    Parameters
    ----------
    case : Case
        The reading drawn in full.
    output_dir : str or os.PathLike
    alternative : Case, optional
        A second reading, overlaid (dashed) on Figs. 10, 14 and 15.
    other_speed : Case, optional
        The case's options at the other speed (the other resolution of the paper's numbers), overlaid (dotted) on
        Figs. 10, 14, 15 and 17.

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
    i, f = _branch(case)
    subtitle = f"({case.name}, Rω = {case.peripheral_speed / cm:.2f} cm/s)"
    others = [(other, tag, style) for other, tag, style in ((alternative, "alternative", "--"),
                                                             (other_speed, "other speed", ":")) if other is not None]
    files = []

    def out(name):
        return os.path.join(os.fspath(output_dir), name)

    def overlay(ax, curves, scale, which=("alternative", "other speed")):
        """The other cases' curves: (field, colour, label) dashed (the alternative) or dotted (the other speed),
        and their ends of the branch."""
        for other, tag, style in others:
            if tag not in which:
                continue
            ia, fa = _branch(other)
            label = f"{short_name(other.name)}, Rω = {other.peripheral_speed / cm:.2f} cm/s"
            for k, (name, color, text) in enumerate(curves):
                text = text.replace("alternative", tag)
                ax.plot(ia, fa(name) / scale(name), style, color=color, linewidth=1.1,
                        label=f"{text} ({label})" if k == 0 else text)
            _mark_branch_end(ax, other, tag, "-.")

    # Fig. 10
    fig = _figure()
    ax = fig.add_subplot()
    ax.plot(i, f("driving_force") / kN, "-", color="C0", label="model: Qd/R")
    ax.plot(i, f("td") / kN, "-", color="C1", label="model: Td")
    overlay(ax, (("driving_force", "C0", "alternative: Qd/R"), ("td", "C1", "alternative: Td")), lambda _: kN)
    ax.plot([_paper("td_max_slip"), _paper("slip_opt"), _paper("td_zero_slip")],
            [_paper("td_max"), _paper("td_opt"), 0.0], **PAPER_MARKER,
            label="paper: Td_max 0.127 kN at 21 %, Td_opt 0.097 kN at 10 %, Td = 0 at 43 %")
    ax.axvline(55.0, **PAPER_LINE, label="paper: Qd/R rises rapidly, cannot move (~55 %)")
    fall = td_fall_onset(case.sweep, case.branch_end)
    if fall is not None:
        ax.axvline(100.0 * fall, color="C1", linestyle=(0, (1, 3)), linewidth=1.0,
                   label=f"model: Td falls rapidly from {100 * fall:.1f} % (the chord rule)")
    _mark_branch_end(ax, case)
    ax.axhline(0.0, color="k", linewidth=0.6)
    ax.set_xlabel("slip ratio i_d (%)")
    ax.set_ylabel("Qd/R, Td (kN)")
    files.append(_finish(fig, ax, "fig10", out("fig10.png"),
                         f"Fig. 10: driving force and effective driving force {subtitle}"))

    # Fig. 11
    fig = _figure()
    ax = fig.add_subplot()
    ax.plot(i, f("s") / cm, "-", color="C0", label="model: total sinkage s")
    ax.plot(i, f("ss") / cm, "-", color="C2", label="model: slip sinkage s_s")
    ax.axvline(55.0, **PAPER_LINE, label="paper: s rises rapidly from ~55 %")
    _mark_branch_end(ax, case)
    ax.set_xlabel("slip ratio i_d (%)")
    ax.set_ylabel("s (cm)")
    files.append(_finish(fig, ax, "fig11", out("fig11.png"), f"Fig. 11: total sinkage {subtitle}"))

    # Fig. 12
    fig = _figure()
    ax = fig.add_subplot()
    ax.plot(i, f("ed") / cm, "-", color="C0", label="model: e_d")
    ax.plot([_paper("ecc_min_slip")], [_paper("ecc_min")], **PAPER_MARKER, label="paper: e_d,min 4.2 cm at 0 %")
    _mark_branch_end(ax, case)
    ax.set_xlabel("slip ratio i_d (%)")
    ax.set_ylabel("e_d (cm)")
    files.append(_finish(fig, ax, "fig12", out("fig12.png"),
                         f"Fig. 12: eccentricity of the vertical reaction {subtitle}"))

    # Fig. 13 (degrees, as the paper's figure)
    fig = _figure()
    ax = fig.add_subplot()
    ax.plot(i, f("theta_f") * DEG, "-", color="C0", label="model: θf")
    ax.plot(i, f("theta_r") * DEG, "-", color="C1", label="model: θr")
    ax.axhline(_paper("theta_f_min") * DEG, **PAPER_LINE,
               label=f"paper: θf,min {_paper('theta_f_min') * DEG:.1f}° (slip illegible), "
                     f"θr,max {_paper('theta_r_max') * DEG:.1f}°")
    ax.axhline(_paper("theta_r_max") * DEG, **PAPER_LINE)
    ax.plot([0.0, 10.0], [_paper("theta_r_0") * DEG, _paper("theta_f_10") * DEG], **PAPER_MARKER,
            label=f"paper: θr {_paper('theta_r_0') * DEG:.1f}° at 0 %, θf {_paper('theta_f_10') * DEG:.1f}° at "
                  f"10 % (Fig. 16)")
    _mark_branch_end(ax, case)
    ax.set_xlabel("slip ratio i_d (%)")
    ax.set_ylabel("θf, θr (deg)")
    files.append(_finish(fig, ax, "fig13", out("fig13.png"), f"Fig. 13: entry and exit angles {subtitle}"))

    # Fig. 14
    fig = _figure()
    ax = fig.add_subplot()
    energies = (("e1", "C0", "E1 input"), ("e2", "C1", "E2 rut making"), ("e3", "C2", "E3 slip"),
                ("e4", "C3", "E4 drawbar"))
    for name, color, label in energies:
        ax.plot(i, f(name) / KN_CM_S, "-", color=color, label=f"model: {label}")
    overlay(ax, tuple((n, c, f"alternative: {label.split()[0]}") for n, c, label in energies), lambda _: KN_CM_S)
    ax.plot([0.0, _paper("slip_opt")], [_paper("e2_0"), _paper("e4_max")], **PAPER_MARKER,
            label="paper: E2 0.934 kN cm/s at 0 %, E4max 2.359 kN cm/s at 10 %")
    ax.axvline(55.0, **PAPER_LINE, label="paper: E1, E3 rise rapidly from ~55 %")
    _mark_branch_end(ax, case)
    ax.axhline(0.0, color="k", linewidth=0.6)
    ax.set_xlabel("slip ratio i_d (%)")
    ax.set_ylabel("E1, E2, E3, E4 (kN cm/s)")
    files.append(_finish(fig, ax, "fig14", out("fig14.png"), f"Fig. 14: energies per second {subtitle}"))

    # Fig. 15
    fig = _figure()
    ax = fig.add_subplot()
    ax.plot(i, 100.0 * f("efficiency"), "-", color="C0", label="model: Ed")
    overlay(ax, (("efficiency", "C0", "alternative: Ed"),), lambda _: 0.01)
    ax.plot([0.0, _paper("eff_zero_slip")], [_paper("eff_0"), 0.0], **PAPER_MARKER,
            label="paper: Ed,max 68.1 % at 0 %, Ed = 0 at 43 %")
    _mark_branch_end(ax, case)
    ax.axhline(0.0, color="k", linewidth=0.6)
    ax.set_xlabel("slip ratio i_d (%)")
    ax.set_ylabel("Ed (%)")
    files.append(_finish(fig, ax, "fig15", out("fig15.png"), f"Fig. 15: tractive power efficiency {subtitle}"))

    # Fig. 16 (degrees, as the paper's figure)
    fig = _figure()
    ax = fig.add_subplot()
    if case.distribution is not None:
        dist = case.distribution
        ax.plot(dist["theta"] * DEG, dist["sigma"] / kPa, "-", color="C0", label="model: σ(θ)")
        ax.plot(dist["theta"] * DEG, dist["tau"] / kPa, "-", color="C1", label="model: τ(θ)")
        ax.plot([case.value("theta_n_10") * DEG], [case.value("sigma_max_10")], "x", color="C0",
                label=f"model: σmax {case.value('sigma_max_10'):.1f} kPa at {case.value('theta_n_10') * DEG:.1f}°")
    ax.plot([_paper("theta_n_10") * DEG], [_paper("sigma_max_10")], **PAPER_MARKER,
            label=f"paper: σmax 156.2 kPa at θN {_paper('theta_n_10') * DEG:.1f}°")
    ax.axvline(_paper("theta_f_10") * DEG, **PAPER_LINE,
               label=f"paper: θf {_paper('theta_f_10') * DEG:.1f}° (= θN/0.450)")
    ax.axvline(0.0, color="k", linewidth=0.6)
    ax.set_xlabel("central angle θ (deg), + towards the front")
    ax.set_ylabel("σ, τ (kPa)")
    files.append(_finish(fig, ax, "fig16", out("fig16.png"), f"Fig. 16: stresses at i_d = 10 % {subtitle}"))

    # Fig. 17
    fig = _figure()
    ax = fig.add_subplot()
    ratio = f("theta_n") / f("theta_f")
    upto = i <= 100 * EQ5_RANGE[1] + 1e-9
    ax.plot(i[upto], ratio[upto], ".", color="C0", label="model: θN/θf")
    fits = [(case.fits["all"], "-", "C0", "model fit"),
            (case.fits["trimmed"], "-.", "C2", f"model fit without the last {EQ5_TRIM:g} pp before the branch end")]
    if other_speed is not None:
        io, fo = _branch(other_speed)
        within = io <= 100 * EQ5_RANGE[1] + 1e-9
        speed = f"Rω = {other_speed.peripheral_speed / cm:.2f} cm/s"
        ax.plot(io[within], (fo("theta_n") / fo("theta_f"))[within], ".", color="C1",
                label=f"other speed: θN/θf ({speed})")
        fits.append((other_speed.fits["all"], ":", "C1", f"other speed: fit ({speed})"))
    for fit, style, color, text in fits:
        if fit is None:
            continue
        a, b, first, last = fit
        x = np.linspace(100.0 * first, 100.0 * last, 2)
        ax.plot(x, a + b * x, style, color=color,
                label=f"{text} ({100 * first:.0f}-{100 * last:.0f} %): {a:.3f} {'+' if b >= 0 else '−'} "
                      f"{abs(b):.2e} i_d")
    line = np.linspace(0.0, 50.0, 2)
    ax.plot(line, _paper("eq5_a") + _paper("eq5_b") * line, **PAPER_LINE, label="paper eq. 5: 0.391 + 1.82e-3 i_d")
    ax.plot([10.0], [_paper("ratio_10")], **PAPER_MARKER, label="paper: 0.450 at 10 % (Fig. 16)")
    _mark_branch_end(ax, case)
    ax.set_xlabel("slip ratio i_d (%)")
    ax.set_ylabel("θN/θf")
    files.append(_finish(fig, ax, "fig17", out("fig17.png"),
                         f"Fig. 17: position of the largest normal stress {subtitle}"))
    return files


__all__ = ["PAPER_COLOR", "write_figures"]
