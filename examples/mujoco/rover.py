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
4. applied at the wheel's centre as generalised forces through mjData.qfrc_applied, between mj_step1 and mj_step2,
   implicit in the velocities (Rover.step).

The one terrawheel call is SoilWheel.solve, Solver.try_solve_motion(V, omega, W) with its exact derivatives in V,
omega and W: driving, braking (signed slip), rest (the static state at V = omega = 0) and the low-speed blend below
v_eps = 1 mm/s are the library's (docs/model.md, "The wheel in motion").

Each wheel has a geared DC motor, T = T_stall (u - omega_rel / omega_0) (T_stall = 50 N m, no-load rim speed
6 cm/s). The drive cycle (Cycle): the voltage fraction u ramps from 0 to 1 over 2 s and is held; from --brake-at
the motor becomes a stiff speed servo that ramps each wheel's speed to 0 over 1 s and then holds it (the rover is
braked by the motors' torque, and stands). The ground is flat up to --slope-start, rises at a grade of --slope
degrees and levels off at --slope-end onto a plateau (smooth edges 2 cm wide). --stand-on-slope runs instead the
rover braked to a stop with its front axle on a 10 degree slope that does not level off (STAND_ON_SLOPE).

Standing: the static state carries no force along the surface (the Solver is stateless, docs/model.md "Low speeds"),
so a held wheel is held by a stick state of the soil's shear that the example owns (Hold): once the servo holds the
wheel and it is inside the low-speed band, the rim's slip since it stuck is a Janosi-Hanamoto shear displacement
(eq. 19, j0 = 1/a) and the soil holds the wheel up to the largest braking force it gives a held wheel, then lets it
slip. Held wheels turn with the chassis' pitch; one turning against its travel beyond the band (outside the model)
is sent as locked (docs/embedding.md, "MuJoCo").

Usage: python examples/mujoco/rover.py [--seconds 12] [--slope 15] [--slope-end 0.6] [--brake-at 8] [--plot rover.png]
       [--csv rover.csv] [--stand-on-slope]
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
T_STALL, NO_LOAD_RIM_SPEED = 50.0, 0.06  # [N m], [m/s]
NEWTON_STEPS = 8  # at most, per step (Rover.step)
SERVO = 1e5  # gain of the braking speed servo [N m s]: holds a wheel to |R omega| ~ 1e-2 of v_eps
STAND_ON_SLOPE = dict(slope_deg=10.0, start=0.42, blend=0.02, brake_at=3.0, seconds=7.5)  # held from 4 s


class Cycle:
    """The drive cycle. The DC motor's voltage fraction u ramps from 0 to 1 over `ramp` and is held; from
    `brake_at` the motor becomes a stiff speed servo, T = SERVO (omega_ref - omega_rel), taking over from the DC
    law over `engage` (weight b from 0 to 1), with omega_ref ramped from the wheel's speed then to 0 over `stop`:
    the wheels, and with them the rover, are braked to rest by the motors' torque (negative power) and then held."""

    def __init__(self, brake_at=math.inf, ramp=2.0, engage=0.1, stop=1.0):
        self.brake_at, self.ramp, self.engage, self.stop = brake_at, ramp, engage, stop

    def voltage(self, t):
        return min(t / self.ramp, 1.0)

    def servo(self, t):
        """The servo's weight b and the fraction of the wheel's speed at brake_at it commands."""
        if t < self.brake_at:
            return 0.0, 1.0
        return min((t - self.brake_at) / self.engage, 1.0), max(1.0 - (t - self.brake_at) / self.stop, 0.0)


class Ground:
    """The soil surface z = h(x): flat, a smooth rise to the grade tan(slope) from `start` (a softplus of width
    `blend`), and, if `end` is given, a smooth return to level ground there (a plateau)."""

    def __init__(self, slope_deg=15.0, start=0.5, blend=0.05, end=math.inf):
        self.grade, self.start, self.blend, self.end = math.tan(math.radians(slope_deg)), start, blend, end

    def height(self, x):
        rise = np.logaddexp(0.0, (x - self.start) / self.blend)
        if math.isfinite(self.end):
            rise -= np.logaddexp(0.0, (x - self.end) / self.blend)
        return self.grade * self.blend * rise

    def angle(self, x):
        """The surface's inclination at x [rad]."""
        def step(edge):
            return 0.5 * (1.0 + math.tanh(0.5 * (x - edge) / self.blend)) if math.isfinite(edge) else 0.0
        return math.atan(self.grade * (step(self.start) - step(self.end)))


class Contact:
    """The soil's answer for one wheel in one step (SI): what is applied and what is plotted."""

    def __init__(self, fx=0.0, torque=0.0, support=0.0, load=0.0, slip=0.0, sinkage=0.0, converged=True):
        self.fx, self.torque, self.support, self.load = fx, torque, support, load
        self.slip, self.sinkage, self.converged = slip, sinkage, converged
        # (d/dV, d/d omega) of fx, torque and load at the step's depth (the load follows the speeds there)
        self.dtd = self.dqd = self.dload = (0.0, 0.0)
        self.dsupport = 0.0  # d(support)/d(sink rate) [N s/m]
        self.stuck = False  # held by the soil's shear (Hold), not rolling


class Solved(NamedTuple):
    """One solve: Td [N], Qd [N m], the wheel sinkage s0 + s_s [m] and its derivative in W [m/N], the signed slip
    (below v_eps the regularised (R omega - V) / v_eps of the blend), and the derivatives (d/dV, d/d omega, d/dW)
    of Td [N s/m, N s, -], of Qd [N s, N m s, m] and (d/dV, d/d omega) of the sinkage [s, m s]."""

    td: float
    qd: float
    sinkage: float
    dsinkage: float
    slip: float
    dtd: tuple
    dqd: tuple
    dsink: tuple


def braking_limit(solver, load, samples=64):
    """The largest braking force the soil gives a held wheel (omega = 0), per newton of load: the maximum of |Td|
    over the low-speed band, V in (0, v_eps), up to where the braked branch ends (on the paper's case near
    V = 0.79 v_eps, 0.29 of the load)."""
    best = 0.0
    for v in tw.default_low_speed * np.arange(1, samples) / samples:
        r = solver.try_solve_motion(float(v), 0.0, load)
        if not r.converged:
            break
        best = max(best, -r.td)
    return best / load


class Hold:
    """The soil's hold on a wheel its brake holds: the stick state of the rim's shear, owned by the simulator
    (the Solver stays stateless).

    A wheel at rest has sheared no soil (j = 0 in eq. 4: the static state carries no force along the surface); once
    held, the rim's slip along the surface since it stuck, x = integral of (V - R omega) dt, is a shear displacement
    of the soil under it, and eq. 19 (Janosi-Hanamoto) mobilises the fraction 1 - exp(-|x| / j0), j0 = 1/a, of the
    shear strength. Summed over the contact, the soil's force on the axle is

        Td = -sgn(x) F_max (1 - exp(-|x| / j0)) - c (V - R omega),   Qd = R Td (the shear acts at the rim),

    with F_max = ratio * W the largest braking force the soil gives the held wheel (braking_limit) and c the
    critical damping 2 sqrt(k m) of its initial stiffness k = F_max / j0 with the mass m the wheel carries (as for
    the vertical support). At sticking, x starts where it carries the force of the step before (Td continuous),
    and the soil under the stuck wheel answers further loading by the static state's load-sinkage curve shifted
    through the depth and load at sticking (the load continuous; the depth no longer depends on V and omega). The
    wheel slips again (back to the library's answer) once |x| > SLIP_AT j0: 95 % of the shear strength mobilised,
    the soil under the rim fails. Whether the wheel is held by the soil is decided once per step (begin)."""

    SLIP_AT = 3.0

    def __init__(self, j0, ratio, mass):
        self.j0, self.ratio, self.mass = j0, ratio, mass
        self.displacement = None  # x since the wheel stuck [m]; None: not stuck
        self.offset = 0.0  # depth at sticking less the static state's sinkage at its load [m]
        self.active = False  # held by the soil in this step
        self.trial = None  # x at the step's trial velocity

    def force(self, slip_speed, load, dt):
        """Td [N] at the trial slip speed V - R omega [m/s] (backward Euler in x) and dTd/d(slip speed) [N s/m]."""
        limit = self.ratio * load
        x = self.displacement + dt * slip_speed
        stiffness = limit / self.j0
        damping = 2.0 * math.sqrt(stiffness * self.mass)
        self.trial = x
        td = -math.copysign(limit * -math.expm1(-abs(x) / self.j0), x) - damping * slip_speed
        return td, -(stiffness * math.exp(-abs(x) / self.j0) * dt + damping)

    def commit(self):
        """The step is taken: x at its velocity, or None if the wheel was not held or has slipped."""
        held = self.active and abs(self.trial) <= self.SLIP_AT * self.j0
        self.displacement = self.trial if held else None


class SoilWheel:
    """One wheel on the soil: its terrawheel solver and the load of its last step (Newton's start in the next)."""

    def __init__(self, wheel, terrain, share_mass, load):
        self.solver = tw.Solver(wheel, terrain)
        self.radius = wheel.radius
        self.share_mass = share_mass  # the part of the rover's mass the wheel carries [kg] (damping)
        self.load = load
        self.last = None  # the last converged Contact
        self.reason = ""  # why the last solve failed
        self.applied = Contact()  # the forces of the last step taken
        self.hold = Hold(1.0 / terrain.a, braking_limit(self.solver, load), share_mass)

    def solve(self, travel_speed, angular_velocity, load):
        """The one terrawheel call: Solved at (V, omega, W), or None (the reason in self.reason)."""
        r = self.solver.try_solve_motion(travel_speed, angular_velocity, load,
                                         sensitivities=tw.Sensitivities.OPERATING_POINT)
        if not r.converged:
            self.reason = r.reason
            return None

        def partials(name):
            return tuple(r.derivative(name, x) for x in ("travel_speed", "angular_velocity", "load"))

        sinkage = r.s0 + r.ss  # s0 = R (1 - cos theta_f), eq. 12
        lever = self.radius * math.sin(r.theta_f)  # d s0 / d theta_f
        dsink = tuple(lever * f + s for f, s in zip(partials("theta_f"), partials("ss")))
        return Solved(r.td, r.qd, sinkage, dsink[2], r.slip, partials("td"), partials("qd"), dsink[:2])

    def begin(self, held, travel_speed, angular_velocity):
        """Whether the soil holds the wheel in this step, from the speeds at its start: `held`, the wheel's brake
        holds its joint, and the wheel is stuck already or inside the low-speed band."""
        h = self.hold
        h.active = held and (h.displacement is not None or
                             max(abs(travel_speed), abs(self.radius * angular_velocity)) < tw.default_low_speed)
        if h.active and h.displacement is None and self.applied.load > 0.0:  # sticking now
            before, limit = self.applied.fx, h.ratio * self.applied.load
            h.displacement = math.copysign(h.j0 * -math.log1p(-min(abs(before) / limit, 0.99)), -before)
            h.offset = self.applied.sinkage - self.solve(0.0, 0.0, self.applied.load).sinkage
        h.active = h.active and h.displacement is not None

    def contact(self, travel_speed, angular_velocity, depth, sink_rate, dt=0.0):
        """The forces at this depth below the surface [m] and its rate of increase [m/s]; dt the step [s]."""
        rim = self.radius * angular_velocity
        if self.hold.active:  # the static state's load at the shifted depth, the hold's force along the surface
            c = self.rolling(0.0, 0.0, depth - self.hold.offset, sink_rate)
            force, slope = self.hold.force(travel_speed - rim, c.load, dt)
            c.fx, c.torque, c.slip, c.stuck = force, self.radius * force, 0.0, True
            c.sinkage += self.hold.offset  # the wheel's own depth
            c.dtd = (slope, -self.radius * slope)  # the shear acts at the rim: Qd = R Td
            c.dqd = (self.radius * slope, -self.radius ** 2 * slope)
            c.dload = (0.0, 0.0)
            return c
        locked = (travel_speed * angular_velocity < 0.0 and tw.default_low_speed <= abs(travel_speed)
                  and abs(rim) <= abs(travel_speed))
        if locked:  # beyond the band, the rim turning slowly against the travel (a wheel held on a pitching
            # chassis): outside the model (refused), and nearest to the locked wheel
            c = self.rolling(travel_speed, 0.0, depth, sink_rate)
            c.dtd, c.dqd, c.dload = ((x[0], 0.0) for x in (c.dtd, c.dqd, c.dload))
            return c
        return self.rolling(travel_speed, angular_velocity, depth, sink_rate)

    def commit(self, contact):
        """The step is taken with `contact`: the hold's displacement and the forces the next step starts from."""
        self.hold.commit()
        self.applied = contact

    def rolling(self, travel_speed, angular_velocity, depth, sink_rate):
        """The library's forces at this depth below the surface [m] and its rate of increase [m/s]."""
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
        support = load + damping * sink_rate
        self.last = Contact(solved.td, solved.qd, max(support, 0.0), load, solved.slip, solved.sinkage)
        # at the fixed depth the load follows the speeds, d(s0 + s_s) = 0: dW/dV = -(ds/dV) / (ds/dW), likewise
        # omega; below v_eps the sinkage moves by (s_roll - s_static) / v_eps per m/s, a stiff coupling
        dload = tuple(-x / solved.dsinkage for x in solved.dsink)
        self.last.dload = dload
        self.last.dtd, self.last.dqd = ((d[0] + d[2] * dload[0], d[1] + d[2] * dload[1]) for d in (solved.dtd,
                                                                                                    solved.dqd))
        self.last.dsupport = damping if support > 0.0 else 0.0
        return self.last


class Rover:
    """The MuJoCo model and data, the four soil wheels, the drive cycle and the energy bookkeeping."""

    def __init__(self, ground=None, terrain=None, drawbar=0.0, cycle=None):
        self.model = mujoco.MjModel.from_xml_path(MODEL)
        self.data = mujoco.MjData(self.model)
        self.ground = ground or Ground()
        self.cycle = cycle or Cycle()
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
        # start at rest, each axle sunk to the depth that carries its share of the weight (the static state), the
        # chassis pitched to the ground under its axles
        sinkage = self.wheels[0].solve(0.0, 0.0, share).sinkage
        axle_height = m.body_pos[mujoco.mj_name2id(m, mujoco.mjtObj.mjOBJ_BODY, "chassis")][2]
        front, rear = (float(m.body_pos[self.wheel_bodies[k]][0]) for k in (0, 2))
        zf, zr = (self.ground.height(x) + (RADIUS - sinkage) / math.cos(self.ground.angle(x)) for x in (front, rear))
        self.data.qpos[2] = -math.asin((zf - zr) / (front - rear))  # pitch: positive turns the front down
        self.data.qpos[1] = 0.5 * (zf + zr) - axle_height
        self.time = 0.0
        self.drawbar = drawbar  # a horizontal pull back on the chassis, as in a drawbar test [N]
        # work of the wheel torques (motors and brakes), of the soil's forces and of the drawbar pull [J]
        self.motor_energy = self.soil_energy = self.drawbar_energy = 0.0
        mujoco.mj_forward(self.model, self.data)
        self.start = self.data.qpos.copy()
        self.initial_energy = float(self.data.energy[0] + self.data.energy[1])
        self.contacts = [Contact() for _ in WHEELS]
        self.braked_from = None
        self.held = False
        self.inertia = np.zeros((m.nv, m.nv))
        self.jacp, self.jacr = np.zeros((3, m.nv)), np.zeros((3, m.nv))

    def wheel_state(self, k, velocity=None):
        """Travel speed along the surface, angular velocity, depth below it and its rate for wheel k (at qvel, or
        at the generalised velocity given), with the surface's tangent and normal and the rows of the wheel
        centre's velocity Jacobian that give V, omega and the sink rate from the generalised velocity."""
        m, d = self.model, self.data
        body = self.wheel_bodies[k]
        mujoco.mj_jacBody(m, d, self.jacp, self.jacr, body)
        x, _, z = d.xpos[body]
        beta = self.ground.angle(x)
        tangent, normal = np.array([math.cos(beta), 0.0, math.sin(beta)]), np.array([-math.sin(beta), 0.0,
                                                                                   math.cos(beta)])
        depth = RADIUS - (z - self.ground.height(x)) * math.cos(beta)  # along the normal, the surface plane at x
        rows = tangent @ self.jacp, self.jacr[1].copy(), -(normal @ self.jacp)  # V, omega, sink rate
        v, omega, sink_rate = (float(r @ (d.qvel if velocity is None else velocity)) for r in rows)
        return v, omega, depth, sink_rate, tangent, normal, rows

    def soil(self, velocity):
        """The soil's generalised force at the step's positions and the given generalised velocity, and its
        Jacobian in the velocity from the exact derivatives of try_solve_motion (every wheel's V and omega
        coupled, and the support's damping)."""
        nv = self.model.nv
        force, jac = np.zeros(nv), np.zeros((nv, nv))
        for k, wheel in enumerate(self.wheels):
            speed, omega, depth, sink_rate, tangent, normal, (jv, jw, js) = self.wheel_state(k, velocity)
            c = wheel.contact(speed, omega, depth, sink_rate, self.model.opt.timestep)
            self.contacts[k] = c
            force += jv * c.fx - jw * c.torque - js * c.support  # Td along the surface, -Qd about the axle
            if c.converged:  # held forces (past the end) are not differentiated
                jac += np.outer(jv, c.dtd[0] * jv + c.dtd[1] * jw)
                jac -= np.outer(jw, c.dqd[0] * jv + c.dqd[1] * jw)
                jac -= np.outer(js, c.dsupport * js + c.dload[0] * jv + c.dload[1] * jw)
        return force, jac

    def step(self):
        """One step of MuJoCo's Euler integrator, implicit in the soil's forces and the wheel torques.

        The soil's forces are stiff and strongly nonlinear in the speeds near rest: below v_eps their slopes are
        up to |y_roll - y_static| / v_eps, and at V = omega = 0 the slope in V is 0 (the kink of the reference
        speed), so a step that starts from rest under load would leave the low-speed band. The step is backward
        Euler in the velocities at the step's positions: M (v' - v) = dt (f(v) + F_soil(v') + J_motor (v' - v)),
        with f MuJoCo's own generalised force (gravity, bias, the motors' torques at v), solved by Newton's
        method with the exact Jacobian (one iteration, the linearly implicit step, once every wheel's reference
        speed is above 10 v_eps); the result is applied as a generalised force in mjData.qfrc_applied, so that
        MuJoCo's own Euler step (mj_step2) takes exactly v'."""
        m, d = self.model, self.data
        dt = m.opt.timestep
        mujoco.mj_step1(m, d)
        jac_motor = np.zeros((m.nv, m.nv))
        u, (b, fraction) = self.cycle.voltage(self.time), self.cycle.servo(self.time)
        self.held = b == 1.0 and fraction == 0.0  # the servo holds every wheel's joint at rest
        if b > 0.0 and self.braked_from is None:  # the wheels' speeds the servo ramps down from
            self.braked_from = d.qvel[self.wheel_dofs].copy()
        motor_slope = -((1.0 - b) * T_STALL * RADIUS / NO_LOAD_RIM_SPEED + b * SERVO)  # dT/d omega_rel [N m s]
        for k, dof in enumerate(self.wheel_dofs):
            d.ctrl[k] = (1.0 - b) * T_STALL * (u - d.qvel[dof] * RADIUS / NO_LOAD_RIM_SPEED)
            if b > 0.0:
                d.ctrl[k] += b * SERVO * (fraction * self.braked_from[k] - d.qvel[dof])
            jac_motor[dof, dof] = motor_slope
        drawbar = -self.drawbar * u  # taken up as the motors ramp up
        d.qfrc_applied[:] = 0.0
        d.qfrc_applied[0] = drawbar
        mujoco.mj_fwdActuation(m, d)
        mujoco.mj_fwdAcceleration(m, d)
        mujoco.mj_fullM(m, d, self.inertia)
        explicit, before = d.qfrc_smooth.copy(), d.qvel.copy()
        for k, wheel in enumerate(self.wheels):
            wheel.begin(self.held, *self.wheel_state(k)[:2])
        velocity = before.copy()
        for _ in range(NEWTON_STEPS):
            soil, jac = self.soil(velocity)
            change = velocity - before
            residual = self.inertia @ change - dt * (explicit + soil + jac_motor @ change)
            velocity -= np.linalg.solve(self.inertia - dt * (jac + jac_motor), residual)
            slow = any(max(abs(s), abs(RADIUS * w)) < 10.0 * tw.default_low_speed
                       for s, w, *_ in (self.wheel_state(k, velocity) for k in range(len(WHEELS))))
            if not slow or np.abs(velocity - before - change).max() <= 1e-9:
                break
        change = velocity - before
        d.qfrc_applied[:] += self.inertia @ change / dt - explicit
        for wheel, c in zip(self.wheels, self.contacts):  # the contacts of the last iterate, the step's
            wheel.commit(c)
        mujoco.mj_step2(m, d)
        mean = 0.5 * (before + d.qvel)  # the mean velocity of the step: the work of its constant forces
        motor = d.qfrc_actuator + jac_motor @ change
        self.motor_energy += float(motor @ mean) * dt
        self.soil_energy += float((self.inertia @ change / dt - explicit - jac_motor @ change) @ mean) * dt
        self.drawbar_energy += drawbar * float(mean[0]) * dt
        self.time += dt

    def mechanical_energy(self):
        """Kinetic plus potential energy now, less that at the start [J]."""
        mujoco.mj_forward(self.model, self.data)
        return float(self.data.energy[0] + self.data.energy[1]) - self.initial_energy

    def record(self):
        """speed [m/s], x [m], per wheel slip, sinkage [m], load [N], Td [N], Qd [N m], converged, the work of the
        wheel torques so far [J], and per wheel whether the soil holds it (Hold)."""
        c = self.contacts
        return (self.time, float(self.data.qvel[0]), float(self.data.qpos[0]), [w.slip for w in c],
                [w.sinkage for w in c], [w.load for w in c], [w.fx for w in c], [w.torque for w in c],
                [w.converged for w in c], self.motor_energy, [w.stuck for w in c])


def run(seconds, ground=None, every=10, drawbar=0.0, cycle=None):
    """Runs the rover for `seconds`; returns it and its record every `every` steps."""
    rover = Rover(ground, drawbar=drawbar, cycle=cycle)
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
    parser.add_argument("--seconds", type=float, default=12.0, help="simulated time [s] (default 12)")
    parser.add_argument("--slope", type=float, default=15.0, help="grade of the slope [degrees] (default 15)")
    parser.add_argument("--slope-start", type=float, default=0.5,
                        help="where the slope begins [m]; the front axle starts at 0.4 m (default 0.5)")
    parser.add_argument("--slope-end", type=float, default=0.6,
                        help="where the slope levels off onto a plateau [m] (default 0.6; inf: no plateau)")
    parser.add_argument("--brake-at", type=float, default=8.0,
                        help="when the motors start braking to rest, over 1 s [s] (default 8)")
    parser.add_argument("--stand-on-slope", action="store_true",
                        help="brake to a stop with the front axle on a 10 degree slope and stand (7.5 s; the slope and "
                             "brake options ignored)")
    parser.add_argument("--plot", metavar="FILE", help="speed, slip and sinkage against time (PNG)")
    parser.add_argument("--csv", metavar="FILE", help="the record, every 10 ms")
    args = parser.parse_args(argv)
    if not args.seconds > 0.0:
        parser.error(f"--seconds must be > 0, got {args.seconds}")
    if not args.brake_at >= 0.0:
        parser.error(f"--brake-at must be >= 0, got {args.brake_at}")
    start = time.process_time()
    ground, cycle = Ground(args.slope, args.slope_start, blend=0.02, end=args.slope_end), Cycle(args.brake_at)
    if args.stand_on_slope:
        stand = STAND_ON_SLOPE
        ground, cycle = Ground(stand["slope_deg"], stand["start"], stand["blend"]), Cycle(stand["brake_at"])
        args.seconds = stand["seconds"]
    rover, rows = run(args.seconds, ground, cycle=cycle)
    cost = (time.process_time() - start) / len(range(int(round(args.seconds / rover.model.opt.timestep))))
    t, speed, x, slips = rows[-1][:4]
    print(f"after {t:.2f} s: x = {x:.3f} m, speed {100 * speed:.4f} cm/s, slips "
          + ", ".join(f"{n} {s:.3f}" for n, s in zip(WHEELS, slips)))
    balance = rover.motor_energy + rover.soil_energy - rover.mechanical_energy()
    print(f"CPU per step: {1e6 * cost:.0f} us (MuJoCo, Python and four terrawheel solves)")
    print(f"energy: motors and brakes {rover.motor_energy:.3f} J, soil {rover.soil_energy:.3f} J, balance residual "
          f"{balance:.2e} J")
    if not all(all(r[8]) for r in rows):
        print("past the end of the branch at some steps: " + "; ".join(sorted({w.reason for w in rover.wheels})))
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
