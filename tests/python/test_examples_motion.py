# SPDX-License-Identifier: MIT
"""The drive-cycle rover and the towed roller of examples/python run, and what they report holds."""

import importlib.util
import math
import pathlib

import pytest

import terrawheel as tw

EXAMPLES = pathlib.Path(__file__).resolve().parents[2] / "examples" / "python"


def load(name):
    spec = importlib.util.spec_from_file_location(name, EXAMPLES / f"{name}.py")
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module


def phases(lines):
    """The phases the cycle printed, in order, with the travel speed at each one's first step."""
    out = {}
    for line in lines:
        if line.startswith("t = ") and ": " in line:
            name = line.split(": ", 1)[1][:9].strip()
            out[name] = float(line.split("V = ")[1].split()[0])
    return out


# on 10 degrees the rover is over the hill when it coasts; on 20 it coasts on the hill and rolls back down it
@pytest.mark.parametrize("slope, rate, order", [
    (10.0, 500.0, ["drive off", "climb", "drive", "coast", "brake", "stand"]),
    (20.0, 200.0, ["drive off", "climb", "coast", "brake", "stand"])])
def test_rover_drive_cycle_brakes_to_a_stop_and_stands_still(slope, rate, order):
    cycle = load("rover_drive_cycle")
    lines = []
    out = cycle.run(duration=6.0, rate=rate, slope=slope, echo=lines.append)  # brakes from 5.1 s
    seen = phases(lines)
    assert list(seen) == order
    assert abs(seen["brake"]) > 0.01  # the brakes take a moving rover (on 20 degrees: rolling back down the hill)
    assert out["brakes"] > 0.0  # and absorb work
    # at rest: the wheels locked (never driven backward by their brakes) and the rover standing
    assert out["speed"] == 0.0 and out["omega"] == [0.0] * 4
    assert abs(out["residual"]) <= 1e-2 * out["motors"]
    if slope == 10.0:
        assert out["x"] > 0.2  # over the hill
        assert out["potential"] == pytest.approx(100.0 * 9.81 * 0.15 * math.sin(math.radians(slope)), rel=1e-2)


def test_towed_roller():
    roller = load("towed_roller")
    rows = roller.table()
    assert (rows[:, 2] < 0).all()  # in the braked half
    assert (rows[:, 3] > 0).all()  # a resistance
    for v in roller.SPEEDS:  # heavier rollers resist more and leave deeper ruts
        sel = rows[rows[:, 1] == v]
        assert (sel[1:, 3] > sel[:-1, 3]).all() and (sel[1:, 5] > sel[:-1, 5]).all()
