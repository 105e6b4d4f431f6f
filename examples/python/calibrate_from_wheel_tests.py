# SPDX-License-Identifier: MIT
"""Wheel-level calibration: terrain constants from driven-wheel tests, with intervals, then uncertainty bands.

1. Read wheel tests (Td and the rut depth s against slip at three loads, with their sigmas) from CSV.
2. Fit tan_phi, a and c0 of a base terrain (here the made-up soil with those three guessed 25 % high) by least
   squares with the solver's exact sensitivities (terrawheel.identify.calibrate), and write the fitted terrain.
3. Carry the fit's covariance to Td, s and the efficiency over slip, by Monte Carlo and by linearisation.

The data shipped in examples/python/data/wheel_tests.csv are SYNTHETIC (made by
data/make_synthetic_wheel_tests.py from the made-up soil), so the fitted constants can be compared with the truth.

Usage: python examples/python/calibrate_from_wheel_tests.py [--data FILE] [--output DIR]
"""

import argparse
import os
import sys

import numpy as np

import terrawheel as tw
from terrawheel import identify, uncertainty

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, os.path.join(HERE, "data"))
from make_synthetic_plate_tests import SOIL  # noqa: E402  (the made-up soil: the truth of the synthetic data)

FIT = ("tan_phi", "a", "c0")


def main(data, output, draws=400):
    truth = tw.units.terrain_from_paper(SOIL)
    guess = tw.Terrain(**{**truth.to_dict(), **{n: 1.25 * getattr(truth, n) for n in FIT}})
    wheel = tw.presets.muro1993_wheel()
    fit = identify.calibrate(wheel, guess, data, FIT)
    print(fit.summary() + "\n")
    intervals = fit.intervals(0.95)
    print(f"{'constant':>9} {'true':>11} {'start':>11} {'fitted':>11}  95 % interval")
    for n in FIT:
        lo, hi = intervals[n]
        print(f"{n:>9} {getattr(truth, n):11.5g} {getattr(guess, n):11.5g} {fit[n]:11.5g}  [{lo:.5g}, {hi:.5g}]"
              + ("" if lo < getattr(truth, n) < hi else "  (truth outside)"))
    os.makedirs(output, exist_ok=True)
    terrain_file = os.path.join(output, "calibrated.toml")
    tw.save_parameters(terrain_file, terrain=fit.terrain, units="si",
                       notes=[f"calibrated on {', '.join(fit.table.sources)}: {', '.join(FIT)}"])
    print(f"\nwrote {terrain_file}\n")

    solver = tw.Solver(wheel, fit.terrain)
    slips = np.round(np.arange(0.02, 0.21, 0.03), 12)
    mc = uncertainty.monte_carlo(solver, fit.covariance, slips, names=FIT, draws=draws, seed=1)
    linear = uncertainty.linearised(solver, fit.covariance, slips, names=FIT)
    print(f"{'slip':>6} {'Td [N]':>8} {'MC 90 % band':>17} {'linearised':>17}")
    for k, slip in enumerate(slips):
        print(f"{slip:6.2f} {linear.nominal['td'][k]:8.1f} [{mc.quantiles['td'][0, k]:7.1f}, "
              f"{mc.quantiles['td'][-1, k]:7.1f}] [{linear.quantiles['td'][0, k]:7.1f}, "
              f"{linear.quantiles['td'][-1, k]:7.1f}]")
    return fit, mc, linear


if __name__ == "__main__":
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--data", default=os.path.join(HERE, "data", "wheel_tests.csv"), metavar="FILE")
    parser.add_argument("--output", default="calibrate_from_wheel_tests", metavar="DIR")
    args = parser.parse_args()
    main(args.data, args.output)
