# SPDX-License-Identifier: MIT
"""The four-wheel rover on the sand of Muro (1993) through a whole drive cycle: it drives off from rest, climbs a
10 degree hill, coasts, brakes to a stop and stands still.

The Python twin of examples/cpp/rover_drive_cycle.cpp (same rover, motors, brakes, hill, integrator and ledger;
that file's header comment gives the details). Each step every wheel is solved from what a simulator has:

    r = solver.try_solve_motion(V, omega, load, sensitivities=tw.Sensitivities.OPERATING_POINT)
    r.derivative("td", "travel_speed"), r.derivative("qd", "angular_velocity"), ...

the signed slip, the static state at rest and the low-speed treatment being the Solver's; past the end of a
wheel's branch the wheel saturates at the end's forces (r.end_state[2], r.end_qd).

Usage: python examples/python/rover_drive_cycle.py [--duration 10] [--rate 1000] [--slope 10] [--coast 5]
[--brake 6] [--ramp 1] [--csv out.csv]
"""

from __future__ import annotations

import argparse
import math
import time

import terrawheel as tw

M, G, INERTIA, RADIUS, WIDTH, WHEELBASE, CG_HEIGHT = 100.0, 9.81, 0.5, 0.15, 0.12, 0.8, 0.3
STALL, OMEGA_0, BRAKE_TORQUE, OMEGA_B = 50.0, 0.06 / 0.15, 60.0, 0.01


def run(duration=10.0, rate=1000.0, slope=10.0, coast=5.0, brake=6.0, ramp=1.0, csv=None, echo=print):
    """Runs the cycle; returns a dict of the final state, the energy ledger (J) and the step times (s)."""
    terrain = tw.presets.muro1993()[1]
    wheel = tw.Wheel(load=0.25 * M * G, radius=RADIUS, width=WIDTH, peripheral_speed=0.06)
    solvers = [tw.Solver(wheel, terrain) for _ in range(4)]
    op = tw.Sensitivities.OPERATING_POINT
    dt, steps = 1.0 / rate, round(duration * rate)
    speed = x = accel = 0.0
    omega = [0.0] * 4
    e_motor = e_brake = e_soil = e_potential = 0.0
    saturated, times, rows, phase = 0, [], [], ""
    for n in range(steps):
        t = n * dt
        beta = math.radians(slope) if 0.05 <= x < 0.20 else 0.0
        now = ("drive off" if x < 0.05 else "climb" if beta > 0 else "drive") if t < coast else \
            "coast" if t < brake else "brake" if speed > 1e-6 else "stand"
        if now != phase:
            echo(f"t = {t:6.3f} s: {now:<9} x = {x:.4f} m, V = {speed:.5f} m/s")
            phase = now
        start = time.perf_counter()
        normal, downhill = M * G * math.cos(beta), M * G * math.sin(beta)
        front = max(0.5 * (normal * 0.5 * WHEELBASE - (downhill + M * accel) * CG_HEIGHT) / (0.5 * WHEELBASE),
                    0.05 * normal)
        u = min(1.0, t / ramp) if ramp > 0 else 1.0
        f, a, b, c = [0.0] * 4, [0.0] * 4, [0.0] * 4, [0.0] * 4
        torque, slope_t, td, qd, td_v, td_w, qd_v, qd_w = ([0.0] * 4 for _ in range(8))
        d, fv = 0.0, -downhill
        for k in range(4):
            load = 0.5 * front if k < 2 else 0.5 * (normal - front)
            r = solvers[k].try_solve_motion(speed, omega[k], load, sensitivities=op)
            if r.converged:
                td[k], qd[k] = r.td, r.qd
                td_v[k], td_w[k] = r.derivative("td", "travel_speed"), r.derivative("td", "angular_velocity")
                qd_v[k], qd_w[k] = r.derivative("qd", "travel_speed"), r.derivative("qd", "angular_velocity")
            elif tw.no_equilibrium(r.status) and math.isfinite(r.end_qd):
                td[k], qd[k] = r.end_state[2], r.end_qd  # saturated at the end of the branch
                saturated += 1
            else:
                raise RuntimeError(f"t = {t:.3f} s, wheel {k} (V {speed:.6g} m/s, omega {omega[k]:.6g} rad/s, "
                                   f"W {load:.1f} N): {r.status.name} ({r.reason})")
            if t < coast:
                torque[k], slope_t[k] = STALL * (u - omega[k] / OMEGA_0), -STALL / OMEGA_0
            elif t >= brake:
                den = abs(omega[k]) + OMEGA_B
                torque[k], slope_t[k] = -BRAKE_TORQUE * omega[k] / den, -BRAKE_TORQUE * OMEGA_B / den ** 2
            # the soil's slopes only where they damp (the C++ twin's comment)
            qd_w[k], td_v[k] = max(qd_w[k], 0.0), min(td_v[k], 0.0)
            a[k], b[k], c[k] = (slope_t[k] - qd_w[k]) / INERTIA, -qd_v[k] / INERTIA, td_w[k] / M
            d += td_v[k] / M
            f[k] = (torque[k] - qd[k]) / INERTIA
            fv += td[k]
        fv /= M
        num, den = dt * fv, 1.0 - dt * d
        for k in range(4):
            diag = 1.0 - dt * a[k]
            num += dt * c[k] * dt * f[k] / diag
            den -= dt * c[k] * dt * b[k] / diag
        dv = num / den
        old = speed
        speed += dv
        mean_v = 0.5 * (old + speed)
        for k in range(4):
            dw = (dt * f[k] + dt * b[k] * dv) / (1.0 - dt * a[k])
            mean = omega[k] + 0.5 * dw
            applied = torque[k] + slope_t[k] * dw  # the torque the step applied (values plus their linear change)
            if t < brake:
                e_motor += applied * mean * dt
            else:
                e_brake -= applied * mean * dt
            e_soil += ((qd[k] + qd_w[k] * dw + qd_v[k] * dv) * mean
                       - (td[k] + td_w[k] * dw + td_v[k] * dv) * mean_v) * dt
            omega[k] += dw
        e_potential += downhill * mean_v * dt
        x += mean_v * dt
        accel = dv / dt
        times.append(time.perf_counter() - start)
        if csv:
            rows.append((t, x, speed, beta, omega[0], omega[2], td[0], td[2], qd[0], qd[2]))
        if not math.isfinite(speed):
            raise RuntimeError(f"the state became non-finite at t = {t:.3f} s")
    kinetic = 0.5 * M * speed ** 2 + sum(0.5 * INERTIA * w ** 2 for w in omega)
    residual = e_motor - e_soil - e_brake - kinetic - e_potential
    times.sort()
    out = dict(x=x, speed=speed, omega=omega, motors=e_motor, soil=e_soil, brakes=e_brake, kinetic=kinetic,
               potential=e_potential, residual=residual, saturated=saturated, median_s=times[len(times) // 2],
               p99_s=times[min(len(times) - 1, int(0.99 * len(times)))])
    echo(f"end: x = {x:.4f} m, V = {speed:.3g} m/s; energy: motors {e_motor:.4f} J = soil {e_soil:.4f} J + brakes "
         f"{e_brake:.4f} J + kinetic {kinetic:.4f} J + potential {e_potential:.4f} J, residual {residual:.3g} J")
    echo(f"wall time per step (4 wheels solved): median {1e6 * out['median_s']:.1f} us, "
         f"p99 {1e6 * out['p99_s']:.1f} us")
    if csv:
        with open(csv, "w", encoding="utf-8") as fh:
            fh.write("t,x,V,beta,omega_f,omega_r,Td_f,Td_r,Qd_f,Qd_r\n")
            fh.writelines(",".join(f"{v:.9g}" for v in row) + "\n" for row in rows)
    return out


def main(argv=None):
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    for name, default in (("duration", 10.0), ("rate", 1000.0), ("slope", 10.0), ("coast", 5.0), ("brake", 6.0),
                          ("ramp", 1.0)):
        p.add_argument(f"--{name}", type=float, default=default)
    p.add_argument("--csv", default=None)
    args = p.parse_args(argv)
    run(args.duration, args.rate, args.slope, args.coast, args.brake, args.ramp, args.csv)


if __name__ == "__main__":
    main()
