# SPDX-License-Identifier: MIT
"""Figures of a sweep over slip, of uncertainty bands and of the stress distributions along the rim (matplotlib,
the ``plot`` extra).

>>> import terrawheel as tw
>>> solver = tw.Solver(*tw.presets.muro1993())
>>> axes = tw.plot.sweep(solver.sweep([0.0, 0.05, 0.1, 0.15, 0.2]), label="default")
>>> tw.plot.save(axes, "sweep.png")
>>> tw.plot.save(tw.plot.distribution(solver.distribution(solver.solve(0.1))), "stresses.png")

Each function draws into the axes it is given, so two sweeps (two readings, two soils) drawn into the same axes
compare directly; without axes it makes a new figure on the Agg canvas (no display needed). Axis labels are the
paper's symbols and units from `terrawheel.result_fields`.
"""

import numpy as np

from ._core import result_fields
from .units import paper_display

#: The quantities of the sweep figure, one panel each.
SWEEP_PANELS = ("td", "driving_force", "s", "efficiency")
_FIELDS = {field.name: field for field in result_fields}
_OPTIMUM = "optimum slip (max E4)"


def _figure(rows, cols, size):
    """A new figure on the Agg canvas and its axes (an array of shape (rows, cols), squeezed)."""
    try:
        from matplotlib.backends.backend_agg import FigureCanvasAgg
        from matplotlib.figure import Figure
    except ImportError as error:
        raise ImportError("terrawheel.plot needs matplotlib: pip install terrawheel[plot]") from error
    fig = Figure(figsize=size, layout="constrained")
    FigureCanvasAgg(fig)
    return fig.subplots(rows, cols, squeeze=False)


def _scale(unit, paper_units):
    """(shown unit, factor from SI) of an SI unit."""
    return paper_display(unit) if paper_units else (unit, 1.0)


def _label(name, paper_units):
    """'Td [N]': the paper's symbol and the unit shown."""
    field = _FIELDS[name]
    return f"{field.symbol} [{_scale(field.unit, paper_units)[0]}]"


def _title(name):
    """The first words of a field's description: 'effective driving force'."""
    return _FIELDS[name].description.split(":")[0].split(" (")[0].split(",")[0]


def sweep(result, axes=None, label=None, paper_units=False, **line):
    """Td, Qd/R, the sinkage s and the tractive power efficiency Ed against the slip, one panel each.

    Failed points (NaN) leave gaps; the optimum slip (argmax of E4), if the sweep has one, is marked by a dotted
    vertical line of the sweep's colour in every panel.

    Parameters
    ----------
    result : SweepResult
        From `Solver.sweep`.
    axes : array of 4 matplotlib Axes, optional
        Where to draw (e.g. the return value of an earlier call, to compare); a new 2 x 2 figure if omitted.
    label : str, optional
        Legend entry of this sweep (a legend is drawn in the first panel when given).
    paper_units : bool, default False
        Slip and efficiency in %, forces in kN, sinkage in cm, as in the paper; SI otherwise.
    **line
        Passed to ``Axes.plot`` (color, linestyle, ...).

    Returns
    -------
    numpy.ndarray of matplotlib.axes.Axes
        Shape (2, 2); ``axes.flat[0].figure`` is the figure.
    """
    if axes is None:
        axes = _figure(2, 2, (8.0, 6.0))
    axes = np.asarray(axes)
    slip_unit, slip_factor = _scale(_FIELDS["slip"].unit, paper_units)
    slips = np.asarray(result.slip) * slip_factor
    for k, (ax, name) in enumerate(zip(axes.flat, SWEEP_PANELS)):
        factor = _scale(_FIELDS[name].unit, paper_units)[1]
        (drawn,) = ax.plot(slips, np.asarray(getattr(result, name)) * factor, label=label, **line)
        if result.optimum is not None:
            x = result.optimum.slip * slip_factor
            # named once: in the legend when sweeps are compared, else by a note beside the line
            marked = k == 0 and not any(l.get_label() == _OPTIMUM for l in ax.get_lines())
            ax.axvline(x, color=drawn.get_color(), linestyle=":", linewidth=1,
                       label=_OPTIMUM if marked and label is not None else "_nolegend_")
            if marked and label is None:
                ax.annotate(" " + _OPTIMUM, (x, 1.0), xycoords=("data", "axes fraction"), va="top", rotation=90,
                            fontsize="x-small", color=drawn.get_color())
        ax.set_xlabel(f"slip i_d [{slip_unit}]")
        ax.set_ylabel(_label(name, paper_units))
        ax.set_title(_title(name), fontsize="medium")
        ax.grid(True, alpha=0.3)
    if label is not None:
        axes.flat[0].legend(fontsize="small")
    return axes


def distribution(stresses, ax=None, label=None, paper_units=False):
    """The normal stress sigma and the shear stress tau along the contact, against the angle theta.

    theta runs from -theta_r (exit, behind the bottom-dead-centre) to theta_f (entry, in front of it).

    Parameters
    ----------
    stresses : dict of numpy.ndarray
        From `Solver.distribution` ('theta' [rad], 'sigma' and 'tau' [Pa]).
    ax : matplotlib.axes.Axes, optional
        Where to draw; a new figure if omitted.
    label : str, optional
        Prefix of the legend entries ('default: sigma').
    paper_units : bool, default False
        Stresses in kPa (the angle is in degrees either way).

    Returns
    -------
    matplotlib.axes.Axes
    """
    if ax is None:
        ax = _figure(1, 1, (6.4, 4.0))[0, 0]
    unit, factor = _scale("Pa", paper_units)
    theta = np.degrees(np.asarray(stresses["theta"]))
    prefix = "" if label is None else f"{label}: "
    (normal,) = ax.plot(theta, np.asarray(stresses["sigma"]) * factor, label=f"{prefix}sigma (normal)")
    ax.plot(theta, np.asarray(stresses["tau"]) * factor, color=normal.get_color(), linestyle="--",
            label=f"{prefix}tau (shear)")
    ax.axvline(0.0, color="0.5", linewidth=0.8)
    ax.set_xlabel("theta [deg] (exit -theta_r ... entry theta_f)")
    ax.set_ylabel(f"stress [{unit}]")
    ax.set_title("stresses along the rim", fontsize="medium")
    ax.grid(True, alpha=0.3)
    ax.legend(fontsize="small")
    return ax


def bands(*results, paper_units=False):
    """Uncertainty bands of `terrawheel.uncertainty` against the slip, one panel per output.

    Each Bands draws its outermost quantiles as a shaded band (Monte Carlo) or dashed lines (linearised) about
    the nominal curve.

    Parameters
    ----------
    *results : Bands
        One or more, of the same outputs (e.g. the Monte Carlo and the linearised bands).
    paper_units : bool, default False

    Returns
    -------
    numpy.ndarray of matplotlib.axes.Axes
        Shape (1, number of outputs).
    """
    if not results:
        raise ValueError("bands: give at least one Bands")
    outputs = results[0].outputs
    axes = _figure(1, len(outputs), (4.0 * len(outputs), 3.6))
    slip_unit, slip_factor = _scale(_FIELDS["slip"].unit, paper_units)
    for ax, name in zip(axes.flat, outputs):
        factor = _scale(_FIELDS[name].unit, paper_units)[1]
        for k, b in enumerate(results):
            x = np.asarray(b.slips) * slip_factor
            low, high = b.quantiles[name][0] * factor, b.quantiles[name][-1] * factor
            span = f"{b.levels[0]:g}-{b.levels[-1]:g}"
            if k == 0:
                ax.plot(x, b.nominal[name] * factor, color="k", lw=1.2, label="nominal")
            if b.method == "monte-carlo":
                ax.fill_between(x, low, high, color=f"C{k}", alpha=0.3, lw=0,
                                label=f"Monte Carlo {span} ({b.draws} draws)")
            else:
                ax.plot(x, low, color=f"C{k}", ls="--", lw=1, label=f"linearised {span}")
                ax.plot(x, high, color=f"C{k}", ls="--", lw=1)
        ax.set_xlabel(f"slip i_d [{slip_unit}]")
        ax.set_ylabel(_label(name, paper_units))
        ax.set_title(_title(name), fontsize="medium")
        ax.grid(True, alpha=0.3)
    axes.flat[0].legend(fontsize="x-small")
    return axes


def save(axes, path, dpi=120):
    """Write the figure of `axes` (as returned by `sweep` or `distribution`) to an image file.

    Parameters
    ----------
    axes : matplotlib Axes or array of them
    path : str or os.PathLike
        The file; its suffix gives the format (.png, .pdf, .svg).
    dpi : int, default 120
    """
    first = np.asarray(axes).flat[0]
    first.figure.savefig(path, dpi=dpi)


__all__ = ["SWEEP_PANELS", "bands", "distribution", "save", "sweep"]
