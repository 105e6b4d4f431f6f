# SPDX-License-Identifier: MIT
"""A four-wheel rover in MuJoCo on the sand of Muro (1993), Table 1, with terrawheel as its soil.

The rover (rover.xml beside this file: 100 kg, four rigid wheels R = 0.15 m, B = 0.12 m, wheelbase 0.8 m, the
rover of examples/python/rover_on_sand.py) moves in the vertical x-z plane. MuJoCo integrates its rigid-body
dynamics with its own contacts disabled; every step terrawheel gives each wheel the forces of the soil:

1. from the geometry, the wheel's travel speed V along the surface, its angular velocity omega and its depth
   d below the surface, measured along the surface normal at the wheel;
2. the load W whose wheel sinkage s0 + s_s (the depth of the rim's lowest point, not the rut depth s) equals d,
   by Newton's method in W with the exact d(s0 + s_s)/dW of the solve (the wheel sinks until it carries W);
3. the longitudinal force Td along the surface, the torque Qd against the rotation, and the vertical support
   W + c dd/dt along the normal, with c = 2 sqrt(k m/4) and k = dW/dd: the sinkage law as a critically damped
   spring, so the support does not ring;
4. applied at the wheel's centre through mjData.xfrc_applied, between mj_step1 and mj_step2 (the forces at the
   state MuJoCo integrates from).

Each wheel has a geared DC motor, T = T_stall (u - omega_rel / omega_0) (T_stall = 50 N m, no-load rim speed
6 cm/s), its voltage fraction u ramped from 0 to 1 over 2 s. The ground is flat up to --slope-start and then rises
smoothly to a grade of --slope degrees over about 0.2 m.

The one terrawheel call is SoilWheel.solve (the slip ratio, load and rim speed of today's Solver.try_solve).

Usage: python examples/mujoco/rover.py [--seconds 10] [--slope 15] [--plot rover.png] [--csv rover.csv]
"""

from __future__ import annotations

import argparse
import math
import os
import sys
import time
from typing import NamedTuple

import mujoco
import numpy as np

import terrawheel as tw

MODEL = os.path.join(os.path.dirname(os.path.abspath(__file__)), "rover.xml")
WHEELS = ("fl", "fr", "rl", "rr")
RADIUS, WIDTH = 0.15, 0.12  # [m], as in rover.xml
T_STALL, NO_LOAD_RIM_SPEED, RAMP = 50.0, 0.06, 2.0  # [N m], [m/s], [s]
SLIP_SPEED = 0.01  # v_eps of the driven wheel's slip ratio near rest [m/s]
MAX_SLIP = 1.0 - 1e-9  # the largest slip ratio of a driven wheel


def slip_ratio(travel_speed, rim):
    """The driven wheel's slip ratio: eq. 2, 0 where R omega <= V, (R omega - V)/v_eps below v_eps, at most MAX_SLIP."""
    if not rim > travel_speed:
        return 0.0
    return min((rim - travel_speed) / max(rim, SLIP_SPEED), MAX_SLIP)


class Ground:
    """The soil surface z = h(x): flat, then a smooth rise to the grade tan(slope) (a softplus of width `blend`)."""

    def __init__(self, slope_deg=15.0, start=0.5, blend=0.05):
        self.grade, self.start, self.blend = math.tan(math.radians(slope_deg)), start, blend

    def height(self, x):
        return self.grade * self.blend * np.logaddexp(0.0, (x - self.start) / self.blend)

    def angle(self, x):
        """The surface's inclination at x [rad]."""
        return math.atan(self.grade / (1.0 + math.exp(-(x - self.start) / self.blend)))


class Contact:
    """The soil's answer for one wheel in one step (SI): what is applied and what is plotted."""

    def __init__(self, fx=0.0, torque=0.0, support=0.0, load=0.0, slip=0.0, sinkage=0.0, converged=True):
        self.fx, self.torque, self.support, self.load = fx, torque, support, load
        self.slip, self.sinkage, self.converged = slip, sinkage, converged
        self.dtd = self.dqd = (0.0, 0.0)  # (d/dV, d/d omega) of fx and torque


def slip_partials(travel_speed, rim, radius):
    """d(slip)/dV and d(slip)/d(omega) of slip_ratio(V, R omega) [s/m], [s]."""
    if not rim > travel_speed:
        return 0.0, 0.0
    if rim >= SLIP_SPEED:
        if 1.0 - travel_speed / rim >= MAX_SLIP:
            return 0.0, 0.0
        return -1.0 / rim, radius * travel_speed / rim**2
    return -1.0 / SLIP_SPEED, radius / SLIP_SPEED


class Solved(NamedTuple):
    """One solve: Td [N], Qd [N m], the wheel sinkage s0 + s_s [m] and its derivative in W [m/N], the slip, and the
    derivatives (d/dV, d/d omega) of Td [N s/m, N s] and of Qd [N s, N m s]."""

    td: float
    qd: float
    sinkage: float
    dsinkage: float
    slip: float
    dtd: tuple
    dqd: tuple


class SoilWheel:
    """One wheel on the soil: its terrawheel solver and the load of its last step (Newton's start in the next)."""

    def __init__(self, wheel, terrain, share_mass, load):
        self.solver = tw.Solver(wheel, terrain)
        self.radius = wheel.radius
        self.share_mass = share_mass  # the part of the rover's mass the wheel carries [kg] (damping)
        self.load = load
        self.last = None  # the last converged Contact

    def solve(self, travel_speed, angular_velocity, load):
        """The one terrawheel call: Solved at (V, omega, W), or None past the end of the branch."""
        rim = self.radius * angular_velocity
        slip = slip_ratio(travel_speed, rim)
        speed = max(rim, SLIP_SPEED)  # today's Solver takes a positive peripheral speed
        r = self.solver.try_solve(slip, load, speed, sensitivities=tw.Sensitivities.OPERATING_POINT)
        if not r.converged:
            return None
        di_dv, di_dw = slip_partials(travel_speed, rim, self.radius)
        dspeed_dw = self.radius if rim > SLIP_SPEED else 0.0

        def partials(name):
            d_slip, d_speed = r.derivative(name, "slip"), r.derivative(name, "peripheral_speed")
            return d_slip * di_dv, d_slip * di_dw + d_speed * dspeed_dw

        sinkage = r.s0 + r.ss  # s0 = R (1 - cos theta_f), eq. 12
        dsinkage = self.radius * math.sin(r.theta_f) * r.derivative("theta_f", "load") + r.derivative("ss", "load")
        return Solved(r.td, r.qd, sinkage, dsinkage, slip, partials("td"), partials("qd"))

    def contact(self, travel_speed, angular_velocity, depth, sink_rate):
        """The forces at this depth below the surface [m] and its rate of increase [m/s]."""
        if depth <= 0.0:  # above the surface: no soil forces
            return Contact()
        guess = self.load
        for _ in range(12):  # Newton in W on s0 + s_s (W) = depth
            load, solved = guess, self.solve(travel_speed, angular_velocity, guess)
            if solved is None:
                break
            error = depth - solved.sinkage
            if abs(error) <= 1e-12 + 1e-10 * depth:
                break
            guess = min(max(load + error / solved.dsinkage, 0.5 * load), 2.0 * load)
        if solved is None:  # past the end of the branch: the last forces held (the status says so)
            held = self.last or Contact()
            return Contact(held.fx, held.torque, held.support, held.load, held.slip, held.sinkage, converged=False)
        self.load = load
        stiffness = 1.0 / solved.dsinkage  # dW/dd [N/m]
        damping = 2.0 * math.sqrt(stiffness * self.share_mass)
        support = max(load + damping * sink_rate, 0.0)
        self.last = Contact(solved.td, solved.qd, support, load, solved.slip, solved.sinkage)
        self.last.dtd, self.last.dqd = solved.dtd, solved.dqd
        return self.last


class Rover:
    """The MuJoCo model and data, the four soil wheels, and the energy bookkeeping."""

    def __init__(self, ground=None, terrain=None, drawbar=0.0):
        self.model = mujoco.MjModel.from_xml_path(MODEL)
        self.data = mujoco.MjData(self.model)
        self.ground = ground or Ground()
        m = self.model
        self.mass = float(sum(m.body_mass))
        self.weight = self.mass * -m.opt.gravity[2]
        self.wheel_bodies = [mujoco.mj_name2id(m, mujoco.mjtObj.mjOBJ_BODY, f"wheel_{n}") for n in WHEELS]
        self.wheel_dofs = [m.jnt_dofadr[mujoco.mj_name2id(m, mujoco.mjtObj.mjOBJ_JOINT, f"wheel_{n}")]
                           for n in WHEELS]
        terrain = terrain or tw.presets.muro1993()[1]
        share = self.weight / len(WHEELS)
        wheel = tw.Wheel(load=share, radius=RADIUS, width=WIDTH, peripheral_speed=NO_LOAD_RIM_SPEED)
        self.wheels = [SoilWheel(wheel, terrain, self.mass / len(WHEELS), share) for _ in WHEELS]
        # start at rest, each axle sunk to the depth that carries its share of the weight, the chassis pitched to
        # the ground under its axles
        sinkage = self.wheels[0].solve(0.0, 0.0, share).sinkage
        axle_height = m.body_pos[mujoco.mj_name2id(m, mujoco.mjtObj.mjOBJ_BODY, "chassis")][2]
        front, rear = (float(m.body_pos[self.wheel_bodies[k]][0]) for k in (0, 2))
        zf, zr = (self.ground.height(x) + RADIUS - sinkage for x in (front, rear))
        self.data.qpos[2] = -math.asin((zf - zr) / (front - rear))  # pitch: positive turns the front down
        self.data.qpos[1] = 0.5 * (zf + zr) - axle_height
        self.time = 0.0
        self.drawbar = drawbar  # a horizontal pull back on the chassis, as in a drawbar test [N]
        # work of the motors, of the soil's forces and of the drawbar pull [J]
        self.motor_energy = self.soil_energy = self.drawbar_energy = 0.0
        mujoco.mj_forward(self.model, self.data)
        self.start = self.data.qpos.copy()
        self.initial_energy = float(self.data.energy[0] + self.data.energy[1])
        self.contacts = [Contact() for _ in WHEELS]
        self.voltage = lambda t: min(t / RAMP, 1.0)

    def wheel_state(self, k):
        """Travel speed along the surface, angular velocity, depth below it and its rate for wheel k."""
        m, d = self.model, self.data
        body = self.wheel_bodies[k]
        velocity = np.zeros(6)
        mujoco.mj_objectVelocity(m, d, mujoco.mjtObj.mjOBJ_BODY, body, velocity, 0)  # [angular; linear], world
        x, _, z = d.xpos[body]
        beta = self.ground.angle(x)
        tangent, normal = np.array([math.cos(beta), 0.0, math.sin(beta)]), np.array([-math.sin(beta), 0.0,
                                                                                   math.cos(beta)])
        depth = RADIUS - (z - self.ground.height(x)) * math.cos(beta)  # along the normal, the surface plane at x
        sink_rate = float(-(velocity[3:] @ normal))
        return float(velocity[3:] @ tangent), float(velocity[1]), depth, sink_rate, tangent, normal

    def step(self):
        """One step of MuJoCo's Euler integrator with the soil's forces of its start state. Their slopes in the
        chassis speed and in each wheel's spin, which make the coupling stiff at low rim speeds, go in as joint
        damping, which MuJoCo's Euler integrates implicitly: the applied force is F(v_n) + dF/dv (v_{n+1} - v_n), a
        linearly implicit step (unconditionally stable for forces that depend on the slip alone)."""
        m, d = self.model, self.data
        mujoco.mj_step1(m, d)
        soil = np.zeros(m.nv)
        d.xfrc_applied[:] = 0.0
        damping = np.zeros(m.nv)
        for k, wheel in enumerate(self.wheels):
            speed, omega, depth, sink_rate, tangent, normal = self.wheel_state(k)
            c = wheel.contact(speed, omega, depth, sink_rate)
            self.contacts[k] = c
            force = c.fx * tangent + c.support * normal
            torque = np.array([0.0, -c.torque, 0.0])  # the soil's torque against the wheel's rotation
            d.xfrc_applied[self.wheel_bodies[k], :3] = force
            d.xfrc_applied[self.wheel_bodies[k], 3:] = torque
            mujoco.mj_applyFT(m, d, force, torque, d.xipos[self.wheel_bodies[k]], self.wheel_bodies[k], soil)
            damping[0] -= tangent[0] ** 2 * c.dtd[0]  # -dTd/dV along x
            damping[self.wheel_dofs[k]] = max(c.dqd[1], 0.0)  # dQd/d omega
            relative = d.qvel[self.wheel_dofs[k]]
            d.ctrl[k] = T_STALL * (self.voltage(self.time) - relative * RADIUS / NO_LOAD_RIM_SPEED)
        damping[0] = max(damping[0], 0.0)
        d.qfrc_applied[0] = -self.drawbar * self.voltage(self.time)  # taken up as the motors ramp up
        m.dof_damping[:] = damping
        d.qfrc_passive[:] = 0.0  # the damping acts only on the step's change of velocity
        before = d.qvel.copy()
        mujoco.mj_step2(m, d)
        mean = 0.5 * (before + d.qvel)  # the mean velocity of the step: the work of its constant forces
        dt = m.opt.timestep
        soil -= damping * (d.qvel - before)  # the linearly implicit part of the soil's forces
        self.motor_energy += float(d.qfrc_actuator @ mean) * dt
        self.soil_energy += float(soil @ mean) * dt
        self.drawbar_energy += float(d.qfrc_applied[0] * mean[0]) * dt
        self.time += dt

    def mechanical_energy(self):
        """Kinetic plus potential energy now, less that at the start [J]."""
        mujoco.mj_forward(self.model, self.data)
        return float(self.data.energy[0] + self.data.energy[1]) - self.initial_energy

    def record(self):
        """speed [m/s], x [m], and per wheel slip, sinkage [m], load [N], Td [N], Qd [N m], converged."""
        c = self.contacts
        return (self.time, float(self.data.qvel[0]), float(self.data.qpos[0]), [w.slip for w in c],
                [w.sinkage for w in c], [w.load for w in c], [w.fx for w in c], [w.torque for w in c],
                [w.converged for w in c])


def run(seconds, ground=None, every=10, drawbar=0.0):
    """Runs the rover for `seconds`; returns it and its record every `every` steps."""
    rover = Rover(ground, drawbar=drawbar)
    rows = []
    steps = int(round(seconds / rover.model.opt.timestep))
    for n in range(steps):
        rover.step()
        if n % every == 0 or n == steps - 1:
            rows.append(rover.record())
    return rover, rows


def plot(rows, path):
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    t = np.array([r[0] for r in rows])
    fig, axes = plt.subplots(3, 1, sharex=True, figsize=(7, 7))
    axes[0].plot(t, [100.0 * r[1] for r in rows])
    axes[0].set_ylabel("speed [cm/s]")
    for k, name in enumerate(WHEELS):
        axes[1].plot(t, [r[3][k] for r in rows], label=name)
        axes[2].plot(t, [100.0 * r[4][k] for r in rows], label=name)
    axes[1].set_ylabel("slip [-]")
    axes[2].set_ylabel("sinkage s0 + s_s [cm]")
    axes[2].set_xlabel("time [s]")
    axes[1].legend(ncol=4)
    fig.tight_layout()
    fig.savefig(path)


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--seconds", type=float, default=20.0, help="simulated time [s] (default 20)")
    parser.add_argument("--slope", type=float, default=15.0, help="grade of the slope [degrees] (default 15)")
    parser.add_argument("--slope-start", type=float, default=0.5,
                        help="where the slope begins [m]; the front axle starts at 0.4 m (default 0.5)")
    parser.add_argument("--plot", metavar="FILE", help="speed, slip and sinkage against time (PNG)")
    parser.add_argument("--csv", metavar="FILE", help="the record, every 10 ms")
    args = parser.parse_args(argv)
    if not args.seconds > 0.0:
        parser.error(f"--seconds must be > 0, got {args.seconds}")
    start = time.process_time()
    rover, rows = run(args.seconds, Ground(args.slope, args.slope_start))
    cost = (time.process_time() - start) / len(range(int(round(args.seconds / rover.model.opt.timestep))))
    t, speed, x, slips, sinkages, loads, fx, torque, converged = rows[-1]
    print(f"after {t:.2f} s: x = {x:.3f} m, speed {100 * speed:.2f} cm/s, slips "
          + ", ".join(f"{n} {s:.3f}" for n, s in zip(WHEELS, slips)))
    balance = rover.motor_energy + rover.soil_energy - rover.mechanical_energy()
    print(f"CPU per step: {1e6 * cost:.0f} us (MuJoCo, Python and four terrawheel solves)")
    print(f"energy: motors {rover.motor_energy:.3f} J, soil {rover.soil_energy:.3f} J, balance residual "
          f"{balance:.2e} J")
    if args.csv:
        with open(args.csv, "w") as out:
            out.write("t,speed,x," + ",".join(f"{q}_{n}" for q in ("slip", "sinkage", "load", "fx", "torque")
                                             for n in WHEELS) + "\n")
            for r in rows:
                out.write(",".join(f"{v:.9g}" for v in (r[0], r[1], r[2], *r[3], *r[4], *r[5], *r[6], *r[7])) + "\n")
    if args.plot:
        plot(rows, args.plot)
    return 0


if __name__ == "__main__":
    sys.exit(main())
