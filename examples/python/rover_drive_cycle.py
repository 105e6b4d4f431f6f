# SPDX-License-Identifier: MIT
"""The four-wheel rover on the sand of Muro (1993) through a whole drive cycle: it drives off from rest, climbs a
10 degree hill, coasts, brakes to a stop and stands still. The brakes are dry friction with a stick state: a locked
wheel is held by the reaction up to the brake's capacity and never driven backward, and a step that would carry the
rover through 0 on wheels skidding past the end of their branch ends at rest (the C++ twin's header says why).

The Python twin of examples/cpp/rover_drive_cycle.cpp (same rover, motors, brakes, hill, integrator and ledger;
that file's header comment gives the details). Each step every wheel is solved from what a simulator has:

    r = solver.try_solve_motion(V, omega, load, sensitivities=tw.Sensitivities.OPERATING_POINT)
    r.derivative("td", "travel_speed"), r.derivative("qd", "angular_velocity"), ...

the signed slip, the static state at rest and the low-speed treatment being the Solver's; past the end of a
wheel's branch the wheel saturates at the end's forces (r.end_state[2], r.end_qd).

Usage: python examples/python/rover_drive_cycle.py [--duration 10] [--rate 1000] [--slope 10] [--coast 5]
[--brake 5.1] [--ramp 1] [--csv out.csv]
"""

from __future__ import annotations

import argparse
import math
import time

import terrawheel as tw

M, G, INERTIA, RADIUS, WIDTH, WHEELBASE, CG_HEIGHT = 100.0, 9.81, 0.5, 0.15, 0.12, 0.8, 0.3
STALL, OMEGA_0, BRAKE_TORQUE = 50.0, 0.06 / 0.15, 60.0


def run(duration=10.0, rate=1000.0, slope=10.0, coast=5.0, brake=5.1, ramp=1.0, csv=None, echo=print):
    """Runs the cycle; returns a dict of the final state, the energy ledger (J) and the step times (s)."""
    terrain = tw.presets.muro1993()[1]
    wheel = tw.Wheel(load=0.25 * M * G, radius=RADIUS, width=WIDTH, peripheral_speed=0.06)
    solvers = [tw.Solver(wheel, terrain) for _ in range(4)]
    op = tw.Sensitivities.OPERATING_POINT
    dt, steps = 1.0 / rate, round(duration * rate)
    speed = x = accel = 0.0
    omega = [0.0] * 4
    e_motor = e_brake = e_soil = e_potential = 0.0
    saturated, stops, times, rows, phase, seen = 0, 0, [], [], "", set()
    for n in range(steps):
        t = n * dt
        beta = math.radians(slope) if 0.05 <= x < 0.20 else 0.0
        now = ("drive off" if x < 0.05 else "climb" if beta > 0 else "drive") if t < coast else \
            "coast" if t < brake else "brake" if abs(speed) > 1e-6 else "stand"
        if now != phase and now not in seen:  # each phase's first entry
            echo(f"t = {t:6.3f} s: {now:<9} x = {x:.4f} m, V = {speed:.5f} m/s")
            seen.add(now)
        phase = now
        start = time.perf_counter()
        normal, downhill = M * G * math.cos(beta), M * G * math.sin(beta)
        front = max(0.5 * (normal * 0.5 * WHEELBASE - (downhill + M * accel) * CG_HEIGHT) / (0.5 * WHEELBASE),
                    0.05 * normal)
        u = min(1.0, t / ramp) if ramp > 0 else 1.0
        braking = t >= brake
        torque, slope_t, td, qd, td_v, td_w, qd_v, qd_w = ([0.0] * 4 for _ in range(8))
        skids = [False] * 4  # saturated at the end of the branch
        for k in range(4):
            load = 0.5 * front if k < 2 else 0.5 * (normal - front)
            r = solvers[k].try_solve_motion(speed, omega[k], load, sensitivities=op)
            if r.converged:
                td[k], qd[k] = r.td, r.qd
                td_v[k], td_w[k] = r.derivative("td", "travel_speed"), r.derivative("td", "angular_velocity")
                qd_v[k], qd_w[k] = r.derivative("qd", "travel_speed"), r.derivative("qd", "angular_velocity")
            elif tw.no_equilibrium(r.status) and math.isfinite(r.end_qd):
                td[k], qd[k] = r.end_state[2], r.end_qd  # saturated at the end of the branch
                skids[k] = True
                saturated += 1
            else:
                raise RuntimeError(f"t = {t:.3f} s, wheel {k} (V {speed:.6g} m/s, omega {omega[k]:.6g} rad/s, "
                                   f"W {load:.1f} N): {r.status.name} ({r.reason})")
            if t < coast:
                torque[k], slope_t[k] = STALL * (u - omega[k] / OMEGA_0), -STALL / OMEGA_0
            # the soil's slopes only where they damp (the C++ twin's comment)
            qd_w[k], td_v[k] = max(qd_w[k], 0.0), min(td_v[k], 0.0)
        # the linearly implicit step by elimination, the brakes' stick states and the stopping step: the C++ twin's
        # comments
        locked = [braking and w == 0.0 for w in omega]
        turn = [1.0 if w > 0.0 else -1.0 for w in omega]
        p, q, dw = [0.0] * 4, [0.0] * 4, [0.0] * 4
        stop = tried_stop = False
        dv, skid = 0.0, 1.0

        def step():
            nonlocal dv, skid
            for k in range(4):
                if locked[k]:
                    p[k], q[k] = -omega[k], 0.0
                else:
                    diag = 1.0 - dt * (slope_t[k] - qd_w[k]) / INERTIA
                    p[k], q[k] = dt * (torque[k] - qd[k]) / INERTIA / diag, -dt * qd_v[k] / INERTIA / diag
            if stop:
                dv = -speed
                need, have = M * dv / dt + downhill, 0.0
                for k in range(4):
                    dw[k] = p[k] + q[k] * dv
                    if skids[k]:
                        have += td[k]
                    else:
                        need -= td[k] + td_w[k] * dw[k] + td_v[k] * dv
                skid = need / have
                return
            num, den = -downhill, 1.0
            for k in range(4):
                num += td[k] + td_w[k] * p[k]
                den -= dt * (td_v[k] + td_w[k] * q[k]) / M
            dv, skid = num * dt / M / den, 1.0
            for k in range(4):
                dw[k] = p[k] + q[k] * dv

        def reaction(k):
            return qd[k] + qd_w[k] * dw[k] + qd_v[k] * dv + INERTIA * dw[k] / dt

        for _ in range(4 + 3):
            for k in range(4):
                if braking and not locked[k]:
                    torque[k] = -BRAKE_TORQUE * turn[k]
            step()
            changed = False
            for k in range(4 if braking else 0):
                if not locked[k] and not turn[k] * (omega[k] + dw[k]) > 0.0:
                    locked[k] = changed = True
                elif locked[k] and omega[k] == 0.0 and abs(reaction(k)) > BRAKE_TORQUE:
                    locked[k], changed = False, True
                    turn[k] = -1.0 if reaction(k) > 0.0 else 1.0
            if not stop and not tried_stop and any(skids) and speed * (speed + dv) < 0.0:
                stop = tried_stop = changed = True
            elif stop and not 0.0 <= skid <= 1.0:
                stop, changed = False, True
            if not changed:
                break
        stops += stop
        old = speed
        speed = 0.0 if stop else speed + dv
        mean_v = 0.5 * (old + speed)
        for k in range(4):
            if locked[k]:
                torque[k] = reaction(k)
            mean = omega[k] + 0.5 * dw[k]
            # the torques and forces the step applied (values plus their linear change; reactions as they are)
            applied = torque[k] if locked[k] else torque[k] + slope_t[k] * dw[k]
            td_applied = skid * td[k] if skids[k] else td[k] + td_w[k] * dw[k] + td_v[k] * dv
            if braking:
                e_brake -= applied * mean * dt
            else:
                e_motor += applied * mean * dt
            e_soil += ((qd[k] + qd_w[k] * dw[k] + qd_v[k] * dv) * mean - td_applied * mean_v) * dt
            omega[k] = 0.0 if locked[k] else omega[k] + dw[k]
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
               potential=e_potential, residual=residual, saturated=saturated, stops=stops, phases=seen, median_s=times[len(times) // 2],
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
    for name, default in (("duration", 10.0), ("rate", 1000.0), ("slope", 10.0), ("coast", 5.0), ("brake", 5.1),
                          ("ramp", 1.0)):
        p.add_argument(f"--{name}", type=float, default=default)
    p.add_argument("--csv", default=None)
    args = p.parse_args(argv)
    run(args.duration, args.rate, args.slope, args.coast, args.brake, args.ramp, args.csv)


if __name__ == "__main__":
    main()
