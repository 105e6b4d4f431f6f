# SPDX-License-Identifier: MIT
"""A four-wheel planetary-rover test bed climbs a slope of the sand of Muro (1993), Table 1.

The Python twin of examples/cpp/rover_on_sand.cpp: the same rover, drive, dynamics, integrator and policies, step
for step, so that both write the same numbers to round-off. That file's header comment gives the reasons.

Why a rover: the soil's rate law (1 + lambda Vp^kappa, eq. 17) was fitted on plate loading speeds of cm/s, and
planetary rovers run on rigid wheels at rim speeds of a few cm/s. The rover (defaults, an Earth test bed):
m = 100 kg, g = 9.81 m/s^2 (--gravity 3.71 for Mars), four rigid wheels R = 0.15 m, B = 0.12 m, wheelbase 0.8 m,
centre of gravity midway and 0.3 m high, I = 0.5 kg m^2 per wheel; it starts from rest on a 15 degree slope and
drives straight uphill. Every wheel has a geared DC motor at a voltage fraction u(t) ramped from 0 to 1 over 2 s,
T = T_stall (u - omega / omega_0) at the wheel (T_stall = 50 N m, no-load rim speed R omega_0 = 6 cm/s).

    rover    m dV/dt = sum_k Td_k - m g sin(beta)
    wheel k  I domega_k/dt = T_k - Qd_k

Every step each wheel is solved once, at its own slip, load and rim speed, with the derivatives the integrator needs:

    r = solver.try_solve(slip, load, rim_speed, sensitivities=tw.Sensitivities.OPERATING_POINT)
    r.derivative("qd", "slip"), r.derivative("td", "peripheral_speed"), ...

and the linearly implicit Euler step solves (1 - dt J) dx = dt f for x = (omega_1..4, V) with J from those
derivatives. omega >= 0 and V >= 0 are constraints; Td fades in with the wheel's rotation and out when the rover
runs ahead of a wheel. Past the end of a wheel's equilibrium branch (the contact vanishes, at a slip of 0.68 front,
0.76 rear; the rover climbs up to about 23 degrees) the wheel takes the forces of the branch end at its current load
and rim speed.

With --tabulated (or --table FILE, which loads a saved table, or builds and saves it if FILE is missing) the four
wheels share one tw.TabulatedWheel of the rover's wheel, built as the C++ example builds it, and each step evaluates
it for the four wheels in one vectorised call instead of solving: the same forces to about 1e-5 of their scales
(checked against the solver every 100th step, printed).

Usage: python examples/python/rover_on_sand.py [--slope 15] [--duration 10] [--csv out.csv] [--plot out.png]
(--help lists every option; the defaults are those of the C++ example)
"""

from __future__ import annotations

import argparse
import math
import os
import time

import numpy as np

import terrawheel as tw

WHEEL_RADIUS, WHEEL_WIDTH = 0.15, 0.12  # [m]
NAMES = ("fl", "fr", "rl", "rr")
ON_BRANCH, BRANCH_END, HELD = 0, 1, 2  # what a wheel's forces were taken from (the CSV's state column)
MAX_SLIP = 1.0 - 1e-9  # the largest slip this program applies, that of a wheel spinning on a stopped rover


def driving_slip(speed, r_omega, v_eps):
    """This program's slip of a driven wheel, as the C++ twin's driving_slip: eq. 2 where the wheel turns faster
    than the rover moves, the slip velocity over v_eps below R omega = v_eps, 0 where the rover runs ahead."""
    if not r_omega > speed:
        return 0.0
    slip = tw.slip_ratio(speed, r_omega) if r_omega >= v_eps else (r_omega - speed) / v_eps  # eq. 2
    return min(slip, MAX_SLIP)


class Corner:
    """One wheel: its solver, its spin, and the forces applied in the current step with their slopes."""

    def __init__(self, wheel, terrain):
        self.solver = tw.Solver(wheel, terrain)
        self.omega = self.load = self.slip = self.rim = 0.0  # rad/s, N, -, rim speed max(R omega, v_eps) m/s
        self.forces = None
        self.state = ON_BRANCH
        # slopes of the applied forces for the integrator: d/di [N m, N] and d/d(R omega) [N m s/m, N s/m]
        self.dqd_di = self.dtd_di = self.dqd_dv = self.dtd_dv = 0.0
        self.end = self.end_load = self.end_rim = math.nan  # the end of the branch (less a margin), where found
        self.last_probe = -1000000  # step of the last look for an end that moved up
        self.end_steps = self.held_steps = self.solves = self.no_equilibrium_reports = 0
        self.checks, self.td_error, self.qd_error = 0, 0.0, 0.0  # the table against the solver (tabulated run)

    def solve(self, slip):
        self.solves += 1
        r = self.solver.try_solve(slip, self.load, self.rim, sensitivities=tw.Sensitivities.OPERATING_POINT)
        self.no_equilibrium_reports += tw.no_equilibrium(r.status)
        return r

    def solve_learning(self, target):
        """Solves at `target`, and while that reports no equilibrium, learns the end of the branch from the report
        and solves there instead (the slip actually solved at is in the result)."""
        r = self.solve(target)
        for _ in range(3):
            if r.converged or not tw.no_equilibrium(r.status) or not r.last_solved_slip < target:
                break
            self.end = max(r.last_solved_slip - 2e-4, 0.0)
            self.end_load, self.end_rim = self.load, self.rim
            target = self.end
            r = self.solve(target)
        return r

    def solve_step(self, step):
        """The forces at this step's slip, load and rim speed, with the policy past the end of the branch."""
        clamped = math.isfinite(self.end) and self.slip > self.end
        moved = (abs(self.load - self.end_load) > 0.05 * self.end_load
                 or abs(self.rim - self.end_rim) > 0.05 * self.end_rim)
        if clamped and moved and step - self.last_probe >= 100:  # the end may have moved up
            clamped = False
            self.last_probe = step
        self.apply(self.solve_learning(self.end if clamped else self.slip))

    def apply(self, r):
        """Takes the forces of `r` (a solver's Result, or TableForces; None: none) for this step, with their slopes."""
        if r is None or not r.converged:  # keep the last converged forces
            self.state = HELD
            self.held_steps += 1
            self.dqd_di = self.dtd_di = self.dqd_dv = self.dtd_dv = 0.0
            return
        self.forces = r
        self.state = BRANCH_END if r.slip < self.slip else ON_BRANCH
        if self.state == ON_BRANCH and math.isfinite(self.end) and self.slip > self.end:
            self.end = math.nan  # it moved up past the slip
        self.dqd_dv = r.derivative("qd", "peripheral_speed")
        self.dtd_dv = r.derivative("td", "peripheral_speed")
        if self.state == BRANCH_END:
            self.end_steps += 1
            self.dqd_di = self.dtd_di = 0.0  # past the end the applied forces no longer depend on the slip
        else:
            self.dqd_di = r.derivative("qd", "slip")
            self.dtd_di = r.derivative("td", "slip")


class TableForces:
    """A wheel's forces from a TabulatedWheel, read as this program reads the solver's Result."""

    COLUMNS = {"slip": 0, "load": 1, "peripheral_speed": 2}

    def __init__(self, values, k, slip):
        self.converged = True
        self.slip = slip
        self.td, self.qd, self.s = float(values.td[k]), float(values.qd[k]), float(values.s[k])
        self.max_loading_speed = math.nan  # not tabulated
        self._rows = {"td": values.dtd[k], "qd": values.dqd[k], "s": values.ds[k]}

    def derivative(self, output, wrt):
        return float(self._rows[output][self.COLUMNS[wrt]])


def tabulated_step(table, wheels):
    """Every wheel's forces from the table in one vectorised call, at the slip, load and rim speed of the step; a
    wheel past the end of its branch takes the forces of the end less 2e-4 in slip, as Corner.solve_step does."""
    slips = np.array([c.slip for c in wheels])
    loads, rims = np.array([c.load for c in wheels]), np.array([c.rim for c in wheels])
    # past slip_max the table answers for slip_max, which is past the branch's end in this rover's box
    values = table.evaluate(np.minimum(slips, table.box.slip_max), loads, rims)
    past = np.array([tw.no_equilibrium(tw.Status(int(s))) for s in values.status])
    at = np.where(past, np.maximum(values.last_solved_slip - 2e-4, 0.0), slips)
    if past.any():
        values = table.evaluate(np.minimum(at, table.box.slip_max), loads, rims)
    for k, c in enumerate(wheels):
        c.solves += 1 + int(past[k])
        c.no_equilibrium_reports += int(past[k])
        converged = values.status[k] == int(tw.Status.CONVERGED)
        c.apply(TableForces(values, k, float(at[k])) if converged else None)


def describe_branch(name, wheel, terrain, load, rim, slope):
    """Prints the torque a wheel starts to turn at, the slip at which Td/W = tan(slope), and the end of its branch."""
    solver = tw.Solver(wheel, terrain)
    rest = solver.try_solve(0.0, load, rim)
    past = solver.try_solve(MAX_SLIP, load, rim)
    top = past.last_solved_slip if math.isfinite(past.last_solved_slip) else MAX_SLIP
    need = math.tan(slope)
    climb, last = None, rest
    for k in range(1, 201):
        if not rest.converged:
            break
        r = solver.try_solve(top * k / 200, load, rim)
        if not r.converged:
            break
        if climb is None and last.td < need * load <= r.td:
            climb = r
        last = r
    text = (f"{name} wheel at {load:.1f} N, rim speed {rim:.3f} m/s: turns once T > Qd(i = 0) = {rest.qd:.2f} N m "
            f"(Td {rest.td:.2f} N); ")
    if climb is not None:
        text += f"Td/W = tan(slope) at i = {climb.slip:.3f} (Qd {climb.qd:.2f} N m); "
    print(text + f"the branch ends ({tw.status_text(past.status)}) at i = {last.slip:.4f} with "
          f"Td/W = {last.td / load:.3f} (Qd {last.qd:.2f} N m)")


def make_table(cfg, wheel, terrain, static_front, static_rear):
    """The rover's table (module docstring): built, or loaded from cfg.table, or built and saved there."""
    box = tw.TableBox(slip_max=0.95, load_min=0.75 * 0.5 * static_front, load_max=1.25 * 0.5 * static_rear,
                      speed_min=cfg.v_eps, speed_max=1.2 * cfg.rim_speed)
    start = time.perf_counter()
    if cfg.table and os.path.exists(cfg.table):
        table, origin = tw.TabulatedWheel.load(cfg.table), f"loaded from {cfg.table}"
        b = table.box
        if not (b.load_min <= box.load_min and b.load_max >= box.load_max and b.speed_min <= box.speed_min
                and b.speed_max >= box.speed_max and table.wheel.radius == wheel.radius
                and table.wheel.width == wheel.width):
            raise SystemExit(f"rover_on_sand: the table in {cfg.table} is not of this rover's wheel and loads")
    else:
        # rim speeds over a factor of 70: two speed panels
        resolution = tw.TableResolution(slip_intervals=96, speed_panels=2)
        table, origin = tw.TabulatedWheel.build(tw.Solver(wheel, terrain), box, resolution), "built"
        if cfg.table:
            table.save(cfg.table)
            origin = f"built and saved to {cfg.table}"
    b, (loads, speeds, slips) = table.box, table.shape
    print(f"table: {loads} loads x {speeds} rim speeds x {slips} slips, slip <= {b.slip_max:.2f} (end: "
          f"{tw.status_text(table.end)}), W {b.load_min:.1f}-{b.load_max:.1f} N, R omega {b.speed_min:.4f}-"
          f"{b.speed_max:.4f} m/s; {origin} in {time.perf_counter() - start:.2f} s")
    return table


def simulate(cfg, csv):
    """Integrates the rover, writes one CSV row per step to the open file `csv`; returns time series and counters."""
    terrain = tw.presets.muro1993_terrain()
    radius, m, inertia, wheelbase, h, v_eps = (WHEEL_RADIUS, cfg.mass, cfg.inertia, cfg.wheelbase, cfg.cg_height,
                                               cfg.v_eps)
    beta = cfg.slope * math.pi / 180.0
    normal = m * cfg.gravity * math.cos(beta)
    downhill = m * cfg.gravity * math.sin(beta)  # weight along the slope [N]
    omega_0 = cfg.rim_speed / radius
    motor_slope = cfg.stall_torque / omega_0  # -dT/domega [N m s]

    def front_axle(accel):
        return (normal * (wheelbase - cfg.cg_to_front) - (downhill + m * accel) * h) / wheelbase

    static_front = front_axle(0.0)
    static_rear = normal - static_front
    wheel = tw.Wheel(load=0.5 * static_front, radius=radius, width=WHEEL_WIDTH, peripheral_speed=cfg.rim_speed)
    table = make_table(cfg, wheel, terrain, static_front, static_rear) if cfg.tabulated else None
    wheels = [Corner(wheel, terrain) for _ in NAMES]
    for k, c in enumerate(wheels):  # the state at rest: the forces a wheel holds until it turns
        c.load = 0.5 * (static_front if k < 2 else static_rear)
        c.rim = v_eps
        if table is None:
            c.solve_learning(MAX_SLIP)  # where the branch ends at the static load
        c.slip = 0.0
        if table is None:
            c.solve_step(0)
    if table is not None:
        tabulated_step(table, wheels)
    for c in wheels:
        c.solves = c.no_equilibrium_reports = 0
        if c.forces is None or not c.forces.converged:
            raise SystemExit(f"rover_on_sand: no equilibrium at zero slip for a wheel load of {c.load:.1f} N")

    print(f"rover_on_sand: m = {m:.0f} kg, g = {cfg.gravity:.2f} m/s^2, slope {cfg.slope:.1f} deg (static wheel "
          f"loads {0.5 * static_front:.1f} N front, {0.5 * static_rear:.1f} N rear), motors {cfg.stall_torque:.0f} "
          f"N m stall, {cfg.rim_speed:.3f} m/s no-load rim speed, ramped over {cfg.ramp:.1f} s; {cfg.duration:.1f} s "
          f"at {cfg.rate:.0f} Hz")
    describe_branch("front", wheel, terrain, wheels[0].load, cfg.rim_speed, beta)
    describe_branch("rear", wheel, terrain, wheels[2].load, cfg.rim_speed, beta)
    print(f"{'t [s]':>7} {'V [m/s]':>8} {'u':>6} {'i front':>8} {'i rear':>8} {'Td front':>8} {'Td rear':>8} "
          f"{'T front':>8} {'T rear':>8} state (fl fr rl rr)")
    csv.write("t,V,a,u" + "".join(f",omega_{n},slip_{n},W_{n},T_{n},Td_{n},Qd_{n},s_{n},state_{n}" for n in NAMES)
              + "\n")

    dt = 1.0 / cfg.rate
    steps = round(cfg.duration * cfg.rate)
    walls = []
    speed, accel, distance, cpu_seconds, max_loading_speed = 0.0, 0.0, 0.0, 0.0, 0.0
    branch_end_steps = 0  # steps in which at least one wheel was past the end of its branch
    out = {"time": np.zeros(steps), "speed": np.zeros(steps), "slip": np.zeros((steps, 4))}
    n_wheels = len(NAMES)
    for n in range(steps):
        t = n * dt
        u = min(1.0, t / cfg.ramp) if cfg.ramp > 0.0 else 1.0
        tick, cpu_tick = time.perf_counter(), time.process_time()

        front = front_axle(accel)  # loads from the acceleration of the previous step
        torque, f, a, b, cc = ([0.0] * n_wheels for _ in range(5))
        drive, d = 0.0, 0.0
        any_end = False
        for k, c in enumerate(wheels):
            c.load = max(0.5 * (front if k < 2 else normal - front), 0.01 * 0.25 * normal)
            c.slip = driving_slip(speed, radius * c.omega, v_eps)
            c.rim = max(radius * c.omega, v_eps)
            if table is None:
                c.solve_step(n)
        if table is not None:
            tabulated_step(table, wheels)
        for k, c in enumerate(wheels):
            r_omega = radius * c.omega
            any_end |= c.state == BRANCH_END
            max_loading_speed = max(max_loading_speed, c.forces.max_loading_speed)

            # Td fades in as the wheel starts to turn, and out as the rover runs ahead of the wheel
            roll = min(1.0, r_omega / v_eps) * min(max(1.0 - (speed - r_omega) / v_eps, 0.0), 1.0)
            torque[k] = cfg.stall_torque * (u - c.omega / omega_0)
            f[k] = (torque[k] - c.forces.qd) / inertia
            drive += roll * c.forces.td
            # slip's partial derivatives (central differences of the regularised definition, kinks included)
            hw, hv = 1e-6 * max(1.0, c.omega), 1e-6 * max(1.0, speed)
            s_w = (driving_slip(speed, radius * (c.omega + hw), v_eps)
                   - driving_slip(speed, radius * (c.omega - hw), v_eps)) / (2.0 * hw)
            s_v = (driving_slip(speed + hv, r_omega, v_eps) - driving_slip(speed - hv, r_omega, v_eps)) / (2.0 * hv)
            rim_w = radius if r_omega > v_eps else 0.0  # d(rim speed)/domega
            qi, ti = max(c.dqd_di, 0.0), max(c.dtd_di, 0.0)  # stabilising part only
            a[k] = -(motor_slope + qi * s_w + c.dqd_dv * rim_w) / inertia
            b[k] = -qi * s_v / inertia
            cc[k] = roll * (ti * s_w + c.dtd_dv * rim_w) / m
            d += roll * ti * s_v / m
        branch_end_steps += any_end
        g = (drive - downhill) / m

        # (1 - dt J) dx = dt f with J = [[diag(a), b], [cc^T, d]], in closed form; omega >= 0 and V >= 0 are
        # constraints (a wheel that would turn backwards is held at 0, a rover that would roll back is held at 0)
        held = [False] * n_wheels

        def solve_dv():
            num, den = dt * g, 1.0 - dt * d
            for k in range(n_wheels):
                if held[k]:
                    num -= dt * cc[k] * wheels[k].omega
                else:
                    diag = 1.0 - dt * a[k]
                    num += dt * cc[k] * dt * f[k] / diag
                    den -= dt * cc[k] * dt * b[k] / diag
            return num / den

        def solve_dw(k):
            return (dt * f[k] + dt * b[k] * dv) / (1.0 - dt * a[k])

        dv = solve_dv()
        held = [wheels[k].omega + solve_dw(k) < 0.0 for k in range(n_wheels)]
        if any(held):
            dv = solve_dv()
        if speed + dv < 0.0:
            dv = -speed
            held = [False] * n_wheels
        dw = [-wheels[k].omega if held[k] else solve_dw(k) for k in range(n_wheels)]
        speed_old = speed
        omega_old = [c.omega for c in wheels]
        for k, c in enumerate(wheels):
            c.omega = max(omega_old[k] + dw[k], 0.0)
        speed = max(speed_old + dv, 0.0)
        accel = (speed - speed_old) / dt
        distance += 0.5 * (speed_old + speed) * dt
        walls.append(time.perf_counter() - tick)
        cpu_seconds += time.process_time() - cpu_tick
        if table is not None and n % 100 == 0:  # the table against the solver at the forces just applied
            for c in wheels:
                r = c.solver.try_solve(c.forces.slip, c.load, c.rim)
                if c.state != HELD and r.converged:
                    c.checks += 1
                    c.td_error = max(c.td_error, abs(r.td - c.forces.td) / c.load)
                    c.qd_error = max(c.qd_error, abs(r.qd - c.forces.qd) / (c.load * radius))

        # output: the state at t, the forces that act over the step and the acceleration they give
        row = "%.4f,%.9g,%.9g,%.6g" % (t, speed_old, accel, u)
        for k, c in enumerate(wheels):
            row += ",%.9g,%.9g,%.7g,%.7g,%.7g,%.7g,%.7g,%d" % (omega_old[k], c.slip, c.load, torque[k], c.forces.td,
                                                             c.forces.qd, c.forces.s, c.state)
        csv.write(row + "\n")
        out["time"][n], out["speed"][n] = t, speed_old
        out["slip"][n] = [c.slip for c in wheels]
        if not (math.isfinite(speed) and all(math.isfinite(c.omega) for c in wheels)):
            raise SystemExit("rover_on_sand: the state became non-finite")
        if n % max(1, round(cfg.rate)) == 0:
            fl, rl = wheels[0], wheels[2]
            print("%7.3f %8.5f %6.3f %8.4f %8.4f %8.2f %8.2f %8.3f %8.3f %d %d %d %d" % (
                t, speed_old, u, fl.slip, rl.slip, fl.forces.td, rl.forces.td, torque[0], torque[2],
                *(c.state for c in wheels)))

    print(f"\nat t = {steps * dt:.3f} s: V = {speed:.5f} m/s, distance {distance:.4f} m; wheels (forces of the last "
          "step):")
    for name, c in zip(NAMES, wheels):
        slip = driving_slip(speed, radius * c.omega, v_eps)
        print(f"  {name}: rim speed {radius * c.omega:.5f} m/s, slip {slip:.5f}, W {c.load:6.1f} N, "
              f"Td {c.forces.td:7.2f} N, Qd {c.forces.qd:6.3f} N m, rut depth {1e3 * c.forces.s:5.2f} mm, "
              f"steps past the branch end {c.end_steps}")
    print(f"steps with a wheel past the end of its equilibrium branch (no equilibrium at its slip): "
          f"{branch_end_steps} of {steps}")
    print(f"solves that reported no equilibrium: {sum(c.no_equilibrium_reports for c in wheels)}; wheel steps with "
          f"forces held after a failure: {sum(c.held_steps for c in wheels)}")
    if table is None:
        print(f"largest loading speed Vp of the rate law: {max_loading_speed:.4f} m/s")
    else:
        print(f"table against the solver at {sum(c.checks for c in wheels)} wheel steps: largest |dTd|/W "
              f"{max(c.td_error for c in wheels):.2e}, |dQd|/(W R) {max(c.qd_error for c in wheels):.2e}")
    walls_us = 1e6 * np.array(walls)
    print(f"wall time per step (4 wheels{', tabulated' if table is not None else ''}): median "
          f"{np.median(walls_us):.1f} us, mean {walls_us.mean():.1f} us, max {walls_us.max():.1f} us; "
          f"{sum(c.solves for c in wheels) / steps:.2f} {'evaluations' if table is not None else 'solves'} per step")
    print(f"CPU time in the steps: {cpu_seconds:.3f} s")
    return out


def parse(argv=None):
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    options = [  # flag, default, help
        ("--slope", 15.0, "slope climbed [deg] (25 is too steep for the wheels)"),
        ("--mass", 100.0, "rover mass [kg]"),
        ("--gravity", 9.81, "gravity [m/s^2] (3.71 for Mars)"),
        ("--inertia", 0.5, "wheel, gearbox and motor inertia per wheel, at the wheel [kg m^2]"),
        ("--stall-torque", 50.0, "motor stall torque at the wheel, full voltage [N m]"),
        ("--rim-speed", 0.06, "no-load rim speed at full voltage [m/s]"),
        ("--ramp", 2.0, "time to ramp the motor voltage up from 0 [s]"),
        ("--cg-height", 0.3, "height of the centre of gravity [m]"),
        ("--wheelbase", 0.8, "[m]"),
        ("--cg-to-front", None, "centre of gravity to the front axle [m] (default: wheelbase / 2)"),
        ("--duration", 10.0, "simulated time [s]"),
        ("--rate", 1000.0, "steps per second"),
        ("--v-eps", 1e-3, "regularisation speed of the slip [m/s]"),
    ]
    for flag, default, text in options:
        parser.add_argument(flag, type=float, default=default,
                            help=text + ("" if default is None else f" (default {default:g})"))
    parser.add_argument("--csv", default="rover_on_sand_py.csv", help="output CSV (the C++ example's columns)")
    parser.add_argument("--plot", default="rover_on_sand.png", help="speed and slip plot (PNG; needs matplotlib)")
    parser.add_argument("--tabulated", action="store_true", help="the forces from a TabulatedWheel")
    parser.add_argument("--table", default="", help="as --tabulated, the table loaded from (or saved to) this file")
    cfg = parser.parse_args(argv)
    if cfg.cg_to_front is None:
        cfg.cg_to_front = 0.5 * cfg.wheelbase
    cfg.tabulated = cfg.tabulated or bool(cfg.table)
    checks = [
        ("--slope", cfg.slope, 0.0 <= cfg.slope < 60.0, "in [0, 60) degrees"),
        ("--mass", cfg.mass, cfg.mass > 0.0, "> 0"),
        ("--gravity", cfg.gravity, cfg.gravity > 0.0, "> 0"),
        ("--inertia", cfg.inertia, cfg.inertia > 0.0, "> 0"),
        ("--stall-torque", cfg.stall_torque, cfg.stall_torque > 0.0, "> 0"),
        ("--rim-speed", cfg.rim_speed, cfg.rim_speed > 0.0, "> 0"),
        ("--ramp", cfg.ramp, cfg.ramp >= 0.0, ">= 0"),
        ("--cg-height", cfg.cg_height, cfg.cg_height >= 0.0, ">= 0"),
        ("--wheelbase", cfg.wheelbase, cfg.wheelbase > 0.0, "> 0"),
        ("--cg-to-front", cfg.cg_to_front, 0.0 <= cfg.cg_to_front <= cfg.wheelbase, "in [0, wheelbase]"),
        ("--duration", cfg.duration, cfg.duration > 0.0, "> 0"),
        ("--rate", cfg.rate, cfg.rate > 0.0, "> 0"),
        ("--v-eps", cfg.v_eps, cfg.v_eps > 0.0, "> 0"),
    ]
    for flag, value, ok, valid in checks:
        if not (ok and math.isfinite(value)):
            parser.error(f"{flag} = {value:g} is out of range: must be {valid}")
    return cfg


def main(argv=None):
    cfg = parse(argv)
    with open(cfg.csv, "w") as csv:
        res = simulate(cfg, csv)
    print(f"CSV: {cfg.csv}")
    try:
        import matplotlib

        matplotlib.use("Agg")
        import matplotlib.pyplot as plt
    except ImportError:
        print("matplotlib is not installed: no plot (pip install 'terrawheel[plot]')")
        return 0
    fig, (ax1, ax2) = plt.subplots(2, 1, sharex=True, figsize=(7, 6))
    ax1.plot(res["time"], res["speed"] * 100)
    ax1.set_ylabel("speed V [cm/s]")
    ax1.set_title(f"four-wheel rover climbing {cfg.slope:g} degrees of the sand of Muro (1993)")
    ax2.plot(res["time"], res["slip"][:, 0] * 100, label="front")
    ax2.plot(res["time"], res["slip"][:, 2] * 100, label="rear")
    ax2.set_ylabel("slip i_d [%]")
    ax2.set_xlabel("time [s]")
    ax2.legend()
    fig.tight_layout()
    fig.savefig(cfg.plot, dpi=120)
    print(f"wrote {cfg.plot}")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
