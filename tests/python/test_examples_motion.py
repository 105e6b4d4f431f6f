# SPDX-License-Identifier: MIT
"""The drive-cycle rover and the towed roller of examples/python run, and what they report holds."""

import importlib.util
import pathlib

import pytest

import terrawheel as tw

EXAMPLES = pathlib.Path(__file__).resolve().parents[2] / "examples" / "python"


def load(name):
    spec = importlib.util.spec_from_file_location(name, EXAMPLES / f"{name}.py")
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module


def braked_half():
    return tw.Solver(*tw.presets.muro1993()).try_solve(-0.02).status is not tw.Status.INVALID_INPUT


def test_rover_drive_cycle_closes_its_energy_ledger():
    cycle = load("rover_drive_cycle")
    lines = []
    if braked_half():  # the whole cycle: drive off, climb, coast to a stop (the soil stops it first), stand still
        out = cycle.run(duration=8.0, rate=500.0, coast=5.0, brake=6.0, echo=lines.append)
        assert abs(out["speed"]) < 1e-5 and max(abs(w) for w in out["omega"]) < 1e-3
        assert any("stand" in line for line in lines)
    else:  # the driving half only: drive off and climb
        out = cycle.run(duration=5.0, rate=500.0, coast=5.0, brake=5.0, echo=lines.append)
        assert out["speed"] > 0.01
    assert out["x"] > 0.2  # over the hill
    assert out["potential"] == pytest.approx(100.0 * 9.81 * 0.15 * 0.17364817766693033, rel=1e-2)
    assert abs(out["residual"]) <= 1e-2 * out["motors"]
    assert any("climb" in line for line in lines)


def test_towed_roller():
    roller = load("towed_roller")
    if not braked_half():
        with pytest.raises(ValueError, match="slip"):
            roller.table()
        return
    rows = roller.table()
    assert (rows[:, 2] < 0).all()  # in the braked half
    assert (rows[:, 3] > 0).all()  # a resistance
    for v in roller.SPEEDS:  # heavier rollers resist more and leave deeper ruts
        sel = rows[rows[:, 1] == v]
        assert (sel[1:, 3] > sel[:-1, 3]).all() and (sel[1:, 5] > sel[:-1, 5]).all()
