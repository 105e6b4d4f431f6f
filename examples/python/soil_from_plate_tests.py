# SPDX-License-Identifier: MIT
"""From plate-test CSV files to a terrain file to a sweep of the paper's wheel on that soil.

1. Fit the four plate tests of the paper (docs/identification.md): quasi-static loading/unloading on plates of
   three widths -> kc1, kphi1, n1, kc2, kphi2, n2 (and V0); loading at five speeds -> lam, kappa; plate traction
   at three normal stresses -> ca, tan_phi, a; slip sinkage at three pressures -> c0, c1, c2.
2. Assemble the terrain with the joint covariance of its constants and write it as a terrain file (TOML, SI, with
   a provenance note), with a report: one figure per test (data, fit, residuals) and fit.json.
3. Sweep the wheel of Muro (1993) (W = 1.52 kN, R = 16 cm, B = 9.5 cm) over slip on the fitted soil.
4. Carry the covariance of the fitted constants to bands of Td, s and the efficiency over slip: Monte Carlo
   (seeded) and linearised with the exact sensitivities; a figure of both (bands.png).

The data shipped in examples/python/data/ are SYNTHETIC (made by data/make_synthetic_plate_tests.py from a
made-up soil); point --data at a directory of your own files with the same names and columns.

Usage: python examples/python/soil_from_plate_tests.py [--data DIR] [--output DIR]
"""

import argparse
import os

import numpy as np

import terrawheel as tw
from terrawheel import identify, uncertainty

HERE = os.path.dirname(os.path.abspath(__file__))


def main(data, output, draws=300):
    path = lambda name: os.path.join(data, name)  # noqa: E731
    plate = identify.fit_plate(path("plate_loading.csv"))
    dynamic = identify.fit_dynamic(path("plate_dynamic.csv"), quasi_static=plate)  # propagates plate's covariance
    traction = identify.fit_traction(path("plate_traction.csv"))
    slip = identify.fit_slip_sinkage(path("slip_sinkage.csv"))
    terrain_fit = identify.assemble_terrain(plate, dynamic, traction, slip)

    os.makedirs(output, exist_ok=True)
    terrain_file = os.path.join(output, "terrain.toml")
    terrain_fit.write(terrain_file)
    report = identify.write_report(os.path.join(output, "report"), terrain_fit)
    for test, fit in terrain_fit.fits.items():
        print(f"## {test} test\n\n{fit.summary()}\n")
    print(f"wrote {terrain_file} and {report}\n")

    # The sweep reads the terrain back from its file, as a user's own program would.
    wheel = tw.presets.muro1993_wheel()
    solver = tw.Solver(wheel, tw.load_terrain(terrain_file))
    sweep = solver.sweep(np.round(np.arange(0.0, 0.41, 0.05), 12))
    print(f"{'slip':>6} {'Td [N]':>10} {'s [mm]':>8} {'efficiency':>10}")
    for i, td, s, eff, ok in zip(sweep.slip, sweep.td, sweep.s, sweep.efficiency, sweep.converged):
        print(f"{i:6.2f} {td:10.1f} {s * 1e3:8.2f} {eff:10.3f}" if ok else f"{i:6.2f}  no equilibrium")
    if sweep.optimum is not None:
        print(f"\noptimum slip (max E4) {sweep.optimum.slip:.3f}, Td_opt = {sweep.optimum.td:.1f} N")

    # 4. Uncertainty bands: the joint covariance of the fitted constants carried to Td, s and the efficiency, by
    # Monte Carlo (seeded draws of the constants, each a case of one batch) and by linearisation with the exact
    # sensitivities.
    slips = np.round(np.arange(0.02, 0.23, 0.04), 12)
    mc = uncertainty.monte_carlo(solver, terrain_fit.covariance, slips, draws=draws, seed=1993)
    linear = uncertainty.linearised(solver, terrain_fit.covariance, slips)
    print(f"\n90 % bands: Monte Carlo ({draws} draws) | linearised")
    print(f"{'slip':>6} {'Td [N]':>29} {'s [mm]':>29} {'efficiency':>33}")
    for k, slip in enumerate(slips):
        cells = []
        for name, factor, form in (("td", 1.0, "6.1f"), ("s", 1e3, "6.2f"), ("efficiency", 1.0, "7.4f")):
            mc_low, mc_high = mc.quantiles[name][[0, -1], k] * factor
            low, high = linear.quantiles[name][[0, -1], k] * factor
            cells.append(f"[{mc_low:{form}}, {mc_high:{form}}] | [{low:{form}}, {high:{form}}]")
        print(f"{slip:6.2f} " + " ".join(cells))
    figure = os.path.join(output, "bands.png")
    try:
        tw.plot.save(tw.plot.bands(mc, linear), figure)
        print(f"\nwrote {figure}")
    except ImportError:
        print("\nno figure of the bands: matplotlib is not installed")
    return terrain_fit, sweep, mc, linear


if __name__ == "__main__":
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--data", default=os.path.join(HERE, "data"), metavar="DIR",
                        help="directory of plate_loading.csv, plate_dynamic.csv, plate_traction.csv, slip_sinkage.csv")
    parser.add_argument("--output", default="soil_from_plate_tests", metavar="DIR",
                        help="directory for terrain.toml and report/ (default ./soil_from_plate_tests)")
    args = parser.parse_args()
    main(args.data, args.output)
