# SPDX-License-Identifier: MIT
"""The signed slip range from Python (docs/model.md, "Braking"): braked and locked states, one branch through
slip 0 for solve and sweep alike, the options A9-A10, and the bad slips."""

import math

import numpy as np
import pytest

import terrawheel as tw


class Paper:
    """The paper's wheel and terrain."""

    def __init__(self):
        self.wheel, self.terrain = tw.presets.muro1993()

    def solver(self, **options):
        return tw.Solver(self.wheel, self.terrain, tw.ModelOptions(**options))


@pytest.fixture(scope="module")
def paper():
    return Paper()


def test_braked_and_locked_states(paper):
    solver = paper.solver()
    locked = solver.solve(-1.0)
    assert locked.converged
    assert locked.td < 0 and locked.qd < 0 and abs(locked.td) < solver.wheel.load
    assert locked.speed == solver.wheel.peripheral_speed  # braking: the reference speed is the travel speed
    assert locked.e1 == 0.0 and locked.efficiency == 0.0  # omega = 0: nothing reaches the brake
    braked = solver.solve(-0.3)
    assert braked.e3 >= 0.0  # slip dissipates power
    assert 0.0 <= braked.efficiency <= 1.0
    assert braked.warnings & int(tw.Warning.NO_INPUT_POWER) == 0


def test_sweep_through_zero_is_continuous_and_agrees_with_solve(paper):
    solver = paper.solver()
    slips = np.linspace(-1.0, 0.3, 66)
    sweep = solver.sweep(slips, threads=2)
    assert sweep.converged.all()
    td = sweep.td
    assert np.all(np.abs(np.diff(td)) < 0.1 * solver.wheel.load)  # no jump at 0 (steps of 0.02)
    for k in (0, 20, 49, 50, 65):
        cold = paper.solver().solve(slips[k])
        assert sweep.td[k] == pytest.approx(cold.td, rel=1e-9, abs=1e-9 * solver.wheel.load)


def test_continuity_of_the_one_sided_limits(paper):
    tight = tw.NumericalOptions(tolerance=1e-14)  # the gaps of the model, not of the solver's tolerance
    a = tw.Solver(paper.wheel, paper.terrain, tw.ModelOptions(), tight).solve(1e-12)
    b = tw.Solver(paper.wheel, paper.terrain, tw.ModelOptions(), tight).solve(-1e-12)
    W, R = paper.wheel.load, paper.wheel.radius
    assert abs(a.td - b.td) <= 1e-9 * W
    assert abs(a.qd - b.qd) <= 1e-9 * W * R
    assert abs(a.theta_f - b.theta_f) <= 1e-9 and abs(a.theta_r - b.theta_r) <= 1e-9
    assert abs(a.s - b.s) <= 1e-9 * R


def test_braking_options(paper):
    assert tw.ModelOptions().skid_sinkage == tw.SkidSinkage.MAGNITUDE
    assert tw.ModelOptions().braking_efficiency == tw.BrakingEfficiency.AXLE_OVER_DRAWBAR
    none = paper.solver(skid_sinkage=tw.SkidSinkage.NONE)
    assert none.solve(-0.2).ss == 0.0 and paper.solver().solve(-0.2).ss > 0.0
    plain = paper.solver(braking_efficiency=tw.BrakingEfficiency.NO_INPUT).solve(-0.3)
    assert plain.efficiency == 0.0 and plain.warnings & int(tw.Warning.NO_INPUT_POWER)


def test_bad_slips_name_the_range(paper):
    solver = paper.solver()
    for slip in (-1.0000001, -2.0, 1.0, math.nan):
        with pytest.raises(ValueError, match=r"^slip = .* is invalid: must be in \[-1, 1\)"):
            solver.solve(slip)
        assert solver.try_solve(slip).status == tw.Status.INVALID_INPUT
