# SPDX-License-Identifier: MIT
"""Write the SYNTHETIC plate-test CSV files of the example soil_from_plate_tests.py.

These are not measurements: they are the curves of the laws of Muro (1993) for the made-up soil below, with
normal measurement errors (terrawheel.identify.synthetic), written in a laboratory's units. They stand in for a
user's own test records so that the example, and CI, can run from files.

Usage: python examples/python/data/make_synthetic_plate_tests.py [--output DIR]   (default: beside this script)
"""

import argparse
import os

import numpy as np

import terrawheel as tw
from terrawheel.identify import synthetic

#: The made-up soil (a loam), in the paper's units (N/cm^(n+1), N/cm^(n+2), cm/s, kPa, 1/cm).
SOIL = tw.Terrain(kc1=8.0, kphi1=7.5, n1=0.95, kc2=30.0, kphi2=55.0, n2=0.62, lam=0.35, kappa=0.9, v0=0.05,
                  ca=1.5, tan_phi=0.62, a=1.1, c0=2e-4, c1=1.6, c2=0.9)
SEED = 1993
UNITS = {"sinkage": "cm", "pressure": "kPa", "plate_width": "cm", "loading_speed": "cm/s", "displacement": "cm",
         "shear_stress": "kPa", "normal_stress": "kPa"}


def main(output):
    terrain = tw.units.terrain_from_paper(SOIL)
    rng = np.random.default_rng(SEED)
    note = [f"SYNTHETIC DATA, not measurements: made by {os.path.basename(__file__)} (seed {SEED}) from the laws of "
            f"Muro (1993) for a made-up soil, with Gaussian errors of 1 % of the largest value (0.5 % for the slip sinkage)"]
    tests = {
        "plate_loading.csv": (synthetic.plate_test(terrain, widths=(0.05, 0.1, 0.2), depths=(0.02, 0.04), rng=rng),
                              "quasi-static plate loading and unloading"),
        "plate_dynamic.csv": (synthetic.dynamic_test(terrain, speeds=(0.005, 0.01, 0.025, 0.05, 0.1), depth=0.04,
                                                     rng=rng), "plate loading at several loading speeds"),
        "plate_traction.csv": (synthetic.traction_test(terrain, rng=rng), "plate traction at three normal stresses"),
        "slip_sinkage.csv": (synthetic.slip_sinkage_test(terrain, rng=rng), "slip sinkage at three pressures"),
    }
    os.makedirs(output, exist_ok=True)
    for name, (table, what) in tests.items():
        units = {**UNITS, "sinkage": "mm"} if name == "slip_sinkage.csv" else UNITS
        synthetic.write_csv(os.path.join(output, name), table, units, notes=note + [what])
        print(f"wrote {os.path.join(output, name)}")


if __name__ == "__main__":
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--output", default=os.path.dirname(os.path.abspath(__file__)), metavar="DIR")
    main(parser.parse_args().output)
