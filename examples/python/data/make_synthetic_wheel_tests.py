# SPDX-License-Identifier: MIT
"""Write the SYNTHETIC wheel-test CSV file of the example calibrate_from_wheel_tests.py.

Not measurements: the wheel model's Td and sinkage for the paper's wheel on the made-up soil of
make_synthetic_plate_tests.py, at three loads and seven slips, with normal errors of 2 N and 0.2 mm, written in a
laboratory's units. It stands in for a user's own wheel tests so that the example, and CI, can run from a file.

Usage: python examples/python/data/make_synthetic_wheel_tests.py [--output DIR]   (default: beside this script)
"""

import argparse
import os

import numpy as np

import terrawheel as tw
from terrawheel.identify import synthetic

from make_synthetic_plate_tests import SOIL

SEED = 2024
SLIPS = (0.02, 0.05, 0.08, 0.11, 0.14, 0.17, 0.2)
LOADS = (1000.0, 1520.0, 2000.0)  # N
SIGMAS = {"td": 2.0, "s": 2e-4}  # N, m


def main(output):
    table = synthetic.wheel_test(tw.presets.muro1993_wheel(), tw.units.terrain_from_paper(SOIL), SLIPS, LOADS,
                                 SIGMAS, rng=np.random.default_rng(SEED))
    os.makedirs(output, exist_ok=True)
    path = os.path.join(output, "wheel_tests.csv")
    synthetic.write_csv(path, table, {"load": "kN", "s": "mm", "sigma_s": "mm"}, notes=[
        f"SYNTHETIC DATA, not measurements: made by {os.path.basename(__file__)} (seed {SEED}) from the wheel model "
        f"of Muro (1993) for the paper's wheel on a made-up soil, with Gaussian errors of 2 N (Td) and 0.2 mm (s)",
        "driven-wheel tests: effective driving force and rut depth against slip at three axle loads"])
    print(f"wrote {path}")


if __name__ == "__main__":
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--output", default=os.path.dirname(os.path.abspath(__file__)), metavar="DIR")
    main(parser.parse_args().output)
