# SPDX-License-Identifier: MIT
"""terrawheel.plot: the figures draw the numbers of the sweep and of the distribution, in the units asked for."""

import math
import struct

import numpy as np
import pytest

import terrawheel as tw


def curves(ax):
    """The solid lines of an Axes (the data, not the optimum marker)."""
    return [line for line in ax.get_lines() if line.get_linestyle() == "-"]


def test_sweep_draws_the_four_quantities(paper_sweep):
    axes = tw.plot.sweep(paper_sweep)
    assert axes.shape == (2, 2)
    for ax, name in zip(axes.flat, tw.plot.SWEEP_PANELS):
        (line,) = curves(ax)
        assert np.array_equal(line.get_xdata(), paper_sweep.slip)
        assert np.array_equal(line.get_ydata(), getattr(paper_sweep, name), equal_nan=True)  # NaN: a gap
        field = next(f for f in tw.result_fields if f.name == name)
        assert ax.get_ylabel() == f"{field.symbol} [{field.unit}]"
        marker = [line for line in ax.get_lines() if line.get_linestyle() == ":"]
        assert marker and marker[0].get_xdata()[0] == paper_sweep.optimum.slip
    assert axes[1, 1].get_ylabel() == "Ed [-]"  # the efficiency, not the eccentricity ed


def test_sweep_in_paper_units(paper_sweep):
    axes = tw.plot.sweep(paper_sweep, paper_units=True)
    (line,) = curves(axes[0, 0])
    assert np.allclose(line.get_xdata(), paper_sweep.slip * 100)
    assert np.allclose(line.get_ydata(), paper_sweep.td / 1000, equal_nan=True)
    assert axes[0, 0].get_ylabel() == "Td [kN]" and axes[1, 0].get_ylabel() == "s [cm]"


def test_two_readings_in_one_figure(paper_sweep):
    other = tw.Solver(*tw.presets.muro1993(), tw.ModelOptions(rut_plate=tw.RutPlate.CONTACT_LENGTH))
    axes = tw.plot.sweep(paper_sweep, label="default")
    assert tw.plot.sweep(other.sweep(paper_sweep.slip, threads=1), axes=axes, label="contact length") is axes
    assert [len(curves(ax)) for ax in axes.flat] == [2, 2, 2, 2]
    legend = [t.get_text() for t in axes[0, 0].get_legend().get_texts()]
    assert legend == ["default", "optimum slip (max E4)", "contact length"]


def test_distribution_spans_the_contact(solver):
    result = solver.solve(0.1)
    stresses = solver.distribution(result)
    ax = tw.plot.distribution(stresses, label="10 %", paper_units=True)
    sigma, tau = ax.get_lines()[:2]
    assert sigma.get_xdata()[0] == pytest.approx(-math.degrees(result.theta_r))
    assert sigma.get_xdata()[-1] == pytest.approx(math.degrees(result.theta_f))
    assert np.allclose(sigma.get_ydata(), stresses["sigma"] / 1000) and np.allclose(tau.get_ydata(),
                                                                                     stresses["tau"] / 1000)
    assert max(sigma.get_ydata()) == pytest.approx(result.sigma_max / 1000, rel=1e-3)
    assert ax.get_ylabel() == "stress [kPa]"
    assert [t.get_text() for t in ax.get_legend().get_texts()] == ["10 %: sigma (normal)", "10 %: tau (shear)"]


def test_save_writes_a_png(tmp_path, paper_sweep):
    path = tmp_path / "sweep.png"
    tw.plot.save(tw.plot.sweep(paper_sweep), path)
    data = path.read_bytes()
    assert data[:8] == b"\x89PNG\r\n\x1a\n"
    assert struct.unpack(">II", data[16:24]) == (960, 720)  # 8 x 6 in at 120 dpi


def test_without_matplotlib(paper_sweep, monkeypatch):
    import sys

    for name in ("matplotlib", "matplotlib.figure", "matplotlib.backends.backend_agg"):
        monkeypatch.setitem(sys.modules, name, None)
    with pytest.raises(ImportError, match=r"pip install terrawheel\[plot\]"):
        tw.plot.sweep(paper_sweep)
