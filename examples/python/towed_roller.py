# SPDX-License-Identifier: MIT
"""A towed compaction roller on the sand of Muro (1993): rolling resistance and rut depth against load and speed.

The paper's introduction starts from the towed rigid wheel, the compaction roller. A towed wheel carries no torque
(Qd = 0); ``Solver.solve_towed(travel_speed, load)`` finds that state of the equilibrium branch directly (Newton's
method in slip with the exact dQd/dslip), in the braked half of the branch on this soil (docs/model.md, "The towed
wheel"). Its rolling resistance is -Td; the rut it leaves is s (eq. 30), the roller's own depth s0 + s_s.

Usage: python examples/python/towed_roller.py [--csv out.csv] [--plot out.png]
"""

from __future__ import annotations

import argparse

import numpy as np

import terrawheel as tw

LOADS = np.linspace(0.5, 2.0, 7)   # times the paper's wheel load
SPEEDS = (0.02, 0.0707, 0.2)       # travel speeds [m/s]


def table():
    """Rows (load [N], speed [m/s], slip, rolling resistance [N], coefficient -Td/W, rut depth [m])."""
    wheel, terrain = tw.presets.muro1993()
    solver = tw.Solver(wheel, terrain)
    rows = []
    for v in SPEEDS:
        for factor in LOADS:
            load = factor * wheel.load
            r = solver.solve_towed(travel_speed=v, load=load)
            rows.append((load, v, r.slip, -r.td, -r.td / load, r.s))
    return np.array(rows)


def main(argv=None):
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--csv", default=None)
    p.add_argument("--plot", default=None)
    args = p.parse_args(argv)
    rows = table()
    print(f"{'W [N]':>8} {'V [m/s]':>8} {'slip':>8} {'-Td [N]':>9} {'-Td/W':>7} {'s [mm]':>7}")
    for load, v, slip, resistance, coefficient, rut in rows:
        print(f"{load:8.1f} {v:8.4f} {slip:8.4f} {resistance:9.2f} {coefficient:7.4f} {1e3 * rut:7.2f}")
    if args.csv:
        np.savetxt(args.csv, rows, delimiter=",", header="load,speed,slip,rolling_resistance,coefficient,rut_depth")
    if args.plot:
        import matplotlib

        matplotlib.use("Agg")
        import matplotlib.pyplot as plt

        fig, (ax1, ax2) = plt.subplots(1, 2, figsize=(9, 3.5))
        for v in SPEEDS:
            sel = rows[:, 1] == v
            ax1.plot(rows[sel, 0], rows[sel, 3], "o-", label=f"V = {v:g} m/s")
            ax2.plot(rows[sel, 0], 1e3 * rows[sel, 5], "o-")
        ax1.set(xlabel="load W [N]", ylabel="rolling resistance -Td [N]")
        ax2.set(xlabel="load W [N]", ylabel="rut depth s [mm]")
        ax1.legend()
        fig.tight_layout()
        fig.savefig(args.plot, dpi=120)


if __name__ == "__main__":
    main()
