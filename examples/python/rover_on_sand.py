# SPDX-License-Identifier: MIT
"""A four-wheel vehicle drives off from rest on the sand of Muro (1993), Table 1.

Longitudinal dynamics, every wheel driven with the same torque T(t) (ramped from 0 over 2 s):

    vehicle   m dV/dt = sum_k Td_k - 0.5 rho CdA V^2
    wheel k   I domega_k/dt = T(t) - Qd_k

Td_k and Qd_k come from one terrawheel.Solver per wheel, built once and called every step with
try_solve(slip_k, load_k), warm-started from that wheel's previous state. The slip is
terrawheel.slip_ratio(V, R omega_k) (eq. 2, regularised near rest). The axle loads carry the load transfer of
the vehicle's acceleration a: W_front/rear = m g / 2 -/+ m a h / L per axle, half per wheel.

Integration at 1 kHz: the wheel-spin mode is stiff (dQd/domega is large where the slip is regularised), so each
wheel's omega is advanced linearly implicitly, with the slope dQd/di from a second warm-started solve at
i + 1e-4 (refreshed every 10 steps); V is advanced explicitly with the new forces.

Rest: even at i = 0 the model gives Td > 0 and Qd > 0 (the rim slides through the contact, docs/model.md). So
omega >= 0 and V >= 0 are constraints (the soil resists motion but does not drive it backwards), and Td is faded in
with the wheel's rotation, min(1, R omega / v_eps) Td: a wheel at rest starts turning once T > Qd(i = 0).

No equilibrium: past the end of a wheel's equilibrium branch (about 35 % slip at the static load), try_solve reports
NO_EQUILIBRIUM. The example then keeps that wheel's last converged forces (its traction saturates at the branch
end: the wheel spins), counts those steps and reports them; the run goes on.

Usage: python examples/python/vehicle_on_sand.py [--torque 75] [--duration 10] [--csv out.csv] [--plot out.png]
"""

from __future__ import annotations

import argparse
import time

import numpy as np

import terrawheel as tw

G = 9.81


def simulate(torque, duration, rate, mass=620.0, inertia=0.5, cg_height=0.5, wheelbase=1.6, cda=0.8, ramp=2.0):
    """Integrate the vehicle; returns a dict of time series and counters."""
    wheel, terrain = tw.presets.muro1993()
    radius = wheel.radius
    solvers = [tw.Solver(wheel, terrain) for _ in range(4)]  # 0, 1 front; 2, 3 rear
    dt = 1.0 / rate
    steps = int(round(duration * rate))
    omega = np.zeros(4)
    speed, accel = 0.0, 0.0
    last = [s.try_solve(0.0, mass * G / 4) for s in solvers]
    slope = np.zeros(4)  # dQd/di
    out = {k: np.zeros((steps, 4)) for k in ("slip", "td", "qd", "sinkage")}
    out["time"], out["speed"] = np.zeros(steps), np.zeros(steps)
    spinning_steps, walls = 0, np.zeros(steps)
    for n in range(steps):
        t = n * dt
        drive = torque * min(1.0, t / ramp)
        axle = np.array([mass * G / 2 - mass * accel * cg_height / wheelbase,
                         mass * G / 2 + mass * accel * cg_height / wheelbase])
        loads = np.repeat(np.maximum(axle, 1.0) / 2, 2)
        tick = time.perf_counter()
        td = np.zeros(4)
        for k, solver in enumerate(solvers):
            rim = radius * omega[k]
            slip = tw.slip_ratio(speed, rim)
            r = solver.try_solve(slip, loads[k])
            if r.converged:
                last[k] = r
                if n % 10 == 0:
                    up = solver.try_solve(min(slip + 1e-4, 0.99), loads[k])
                    if up.converged:
                        slope[k] = max((up.qd - r.qd) / (up.slip - r.slip), 0.0)
            else:
                spinning_steps += 1
            state = last[k]
            # slope of the slip in omega: (1 - i)/omega where R omega > v_eps, R/v_eps below (regularised)
            di_domega = (1.0 - state.slip) / omega[k] if rim > tw.default_slip_speed else radius / tw.default_slip_speed
            stiffness = slope[k] * di_domega / inertia
            omega[k] = max(0.0, omega[k] + dt * (drive - state.qd) / inertia / (1.0 + dt * stiffness))
            td[k] = min(1.0, radius * omega[k] / tw.default_slip_speed) * state.td
            out["slip"][n, k], out["td"][n, k], out["qd"][n, k], out["sinkage"][n, k] = (
                state.slip, state.td, state.qd, state.s)
        walls[n] = time.perf_counter() - tick
        drag = 0.5 * 1.2 * cda * speed * speed
        accel = (td.sum() - drag) / mass
        speed = max(0.0, speed + dt * accel)
        out["time"][n], out["speed"][n] = t, speed
    out["spinning_steps"] = spinning_steps
    out["step_wall_median"] = float(np.median(walls))
    return out


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--torque", type=float, default=75.0, help="drive torque per wheel [N m] (default 75)")
    parser.add_argument("--duration", type=float, default=10.0, help="simulated time [s] (default 10)")
    parser.add_argument("--rate", type=float, default=1000.0, help="steps per second (default 1000)")
    parser.add_argument("--csv", default="vehicle_on_sand_py.csv", help="output CSV")
    parser.add_argument("--plot", default="vehicle_on_sand.png", help="speed and slip plot (PNG; needs matplotlib)")
    args = parser.parse_args(argv)
    res = simulate(args.torque, args.duration, args.rate)
    columns = [res["time"], res["speed"]] + [res[q][:, k] for q in ("slip", "td", "qd", "sinkage") for k in range(4)]
    header = "time_s,speed_m_s," + ",".join(f"{q}_{k}" for q in ("slip", "td_N", "qd_Nm", "sinkage_m") for k in range(4))
    np.savetxt(args.csv, np.column_stack(columns), delimiter=",", header=header, comments="")
    print(f"torque {args.torque:g} N m: final speed {res['speed'][-1]:.3f} m/s, "
          f"slips front {res['slip'][-1, 0]:.4f} rear {res['slip'][-1, 2]:.4f}, "
          f"wheel steps past the branch end {res['spinning_steps']}, "
          f"median wall time per step {res['step_wall_median'] * 1e6:.0f} us (4 wheels); wrote {args.csv}")
    try:
        import matplotlib

        matplotlib.use("Agg")
        import matplotlib.pyplot as plt
    except ImportError:
        print("matplotlib is not installed: no plot (pip install 'terrawheel[plot]')")
        return 0
    fig, (ax1, ax2) = plt.subplots(2, 1, sharex=True, figsize=(7, 6))
    ax1.plot(res["time"], res["speed"])
    ax1.set_ylabel("speed V [m/s]")
    ax1.set_title(f"four-wheel vehicle on the sand of Muro (1993), drive torque {args.torque:g} N m per wheel")
    ax2.plot(res["time"], res["slip"][:, 0] * 100, label="front")
    ax2.plot(res["time"], res["slip"][:, 2] * 100, label="rear")
    ax2.set_ylabel("slip i_d [%]")
    ax2.set_xlabel("time [s]")
    ax2.legend()
    fig.tight_layout()
    fig.savefig(args.plot, dpi=120)
    print(f"wrote {args.plot}")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
