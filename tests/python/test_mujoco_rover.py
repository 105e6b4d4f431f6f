# SPDX-License-Identifier: MIT
"""The MuJoCo rover (examples/mujoco/rover.py): terrawheel as the soil of a real rigid-body simulator, headless."""

import importlib.util
import math
import os

import numpy as np
import pytest

import terrawheel as tw

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
spec = importlib.util.spec_from_file_location("mujoco_rover", os.path.join(ROOT, "examples", "mujoco", "rover.py"))
rover_module = importlib.util.module_from_spec(spec)
spec.loader.exec_module(rover_module)


DRAWBAR = 40.0  # [N], a drawbar test: the rover pulls back on a horizontal rope


@pytest.fixture(scope="module")
def flat_run():
    """10 s at 1 ms steps on flat ground against a drawbar pull: the motors ramp up over 2 s, then the rover runs at
    its steady speed."""
    return rover_module.run(10.0, rover_module.Ground(slope_deg=0.0), every=10, drawbar=DRAWBAR)


def test_ten_seconds_of_millisecond_steps_stay_bounded(flat_run):
    rover, rows = flat_run
    assert rover.model.opt.timestep == 0.001 and rover.time == pytest.approx(10.0)
    speeds = np.array([r[1] for r in rows])
    sinkages = np.array([r[4] for r in rows])
    loads = np.array([r[5] for r in rows])
    assert np.all(np.isfinite(rover.data.qpos)) and np.all(np.isfinite(rover.data.qvel))
    assert np.all(np.array([r[8] for r in rows]))  # every wheel on its branch at every step
    # (the compaction resistance at rest nudges the rover back by a few mm/s while the motors ramp up)
    assert np.all((speeds > -5e-3) & (speeds < rover_module.NO_LOAD_RIM_SPEED))
    assert np.all((sinkages > 0.0) & (sinkages < rover_module.RADIUS))
    assert np.all((loads > 0.0) & (loads < rover.weight))
    assert abs(rover.data.qpos[2]) < 0.05  # pitch [rad]
    # the vertical spring does not ring: over the last 5 s the loads move by less than 0.1 %
    late = loads[len(loads) // 2:]
    assert np.all(np.ptp(late, axis=0) <= 1e-3 * late.mean(axis=0))


def test_steady_state_on_flat_ground_is_the_single_wheel_solve(flat_run):
    rover, _ = flat_run
    m, d = rover.model, rover.data
    total_td = 0.0
    for k, wheel in enumerate(rover.wheels):
        speed, omega, depth = rover.wheel_state(k)[:3]
        c = rover.contacts[k]
        # an independent solve at the wheel's load, rim speed and slip from the simulated speeds
        rim = rover_module.RADIUS * omega
        slip = tw.slip_ratio(speed, rim)
        r = tw.Solver(tw.Wheel(load=c.load, radius=rover_module.RADIUS, width=rover_module.WIDTH,
                               peripheral_speed=rim), tw.presets.muro1993()[1]).try_solve(slip)
        assert r.converged
        assert c.slip == pytest.approx(slip, rel=1e-2)
        assert 0.0 < slip < 0.5
        # the motor's torque balances the soil's at steady state; the depth is the wheel sinkage at that load
        assert d.actuator_force[k] == pytest.approx(r.qd, rel=1e-2)
        assert c.fx == pytest.approx(r.td, rel=1e-2, abs=1e-2 * r.driving_force)
        assert depth == pytest.approx(r.s0 + r.ss, rel=1e-2)
        total_td += r.td
    # the wheels carry the rover and, at a steady speed on flat ground, pull the drawbar
    assert sum(c.load for c in rover.contacts) == pytest.approx(rover.weight, rel=1e-2)
    assert total_td == pytest.approx(DRAWBAR, rel=1e-2)
    assert abs(d.qacc[0]) < 1e-4


def test_motor_energy_is_soil_work_plus_kinetic_and_potential_energy():
    rover, _ = rover_module.run(3.0, rover_module.Ground(slope_deg=15.0, start=0.42), every=100)
    gained = rover.mechanical_energy()
    assert rover.data.qpos[1] - rover.start[1] > 1e-3  # it climbed
    assert rover.motor_energy > 0.0 and rover.soil_energy < 0.0
    # E_motor + W_soil = dE_kinetic + dE_potential
    balance = rover.motor_energy + rover.soil_energy - gained
    print(f"motors {rover.motor_energy:.4f} J, soil {rover.soil_energy:.4f} J, kinetic + potential {gained:.4f} J, "
          f"residual {balance:.2e} J")
    assert abs(balance) <= 1e-2 * rover.motor_energy


@pytest.fixture(scope="module")
def cycle_run():
    """The drive cycle: from rest the front axle climbs a 15 degree ramp (5 cm long, 1.3 cm high) onto a plateau,
    the motors brake from 3.5 s (a speed servo ramping the wheels to rest over 1 s), and the rover stands to 5.5 s.
    Recorded every step."""
    ground = rover_module.Ground(slope_deg=15.0, start=0.42, blend=0.02, end=0.47)
    return rover_module.run(5.5, ground, every=1, cycle=rover_module.Cycle(brake_at=3.5))


def test_the_rover_brakes_to_a_stop_and_stands_still(cycle_run):
    rover, rows = cycle_run
    t = np.array([r[0] for r in rows])
    speed = np.array([r[1] for r in rows])
    fx, torque = np.array([r[6] for r in rows]), np.array([r[7] for r in rows])
    assert np.all(np.array([r[8] for r in rows]))  # every wheel on its branch at every step
    assert speed[t < 3.5].max() > 0.04  # it drove off
    front = rover.data.xpos[rover.wheel_bodies[0]]
    assert front[0] > 0.5 and rover.data.qpos[1] - rover.start[1] > 5e-3  # the front axle climbed the ramp
    standing = t > 4.5
    print(f"standing: |speed| <= {np.abs(speed[standing]).max():.2e} m/s; per step |dTd| <= "
          f"{np.abs(np.diff(fx, axis=0)).max():.3f} N, |dQd| <= {np.abs(np.diff(torque, axis=0)).max():.3f} N m")
    assert np.all(np.abs(speed[standing]) < tw.default_low_speed)  # below v_eps = 1 mm/s: stopped
    # the forces are continuous through the whole cycle (start from rest, ramp, braking, stopping): per 1 ms step
    # no wheel's Td changes by more than 5 % of its share of the weight, nor its Qd by more than 5 % of that times R
    share = rover.weight / 4
    assert np.abs(np.diff(fx, axis=0)).max() < 0.05 * share
    assert np.abs(np.diff(torque, axis=0)).max() < 0.05 * share * rover_module.RADIUS
    # standing: the soil's forces carry the weight, and each wheel's motor torque balances the soil's on it
    total = sum(c.fx * t_ + c.support * n_ for c, (*_, t_, n_, _) in
                zip(rover.contacts, (rover.wheel_state(k) for k in range(4))))
    assert total[2] == pytest.approx(rover.weight, rel=1e-3) and abs(total[0]) < 1e-3 * rover.weight
    for k, c in enumerate(rover.contacts):
        assert rover.data.actuator_force[k] == pytest.approx(c.torque, abs=1e-3)


def assert_ledger_closes(rover, label):
    """The work of the motors' torques (driving, then the braking servo) equals the soil's work plus the kinetic and
    potential energy gained, within 1 %."""
    gained = rover.mechanical_energy()
    balance = rover.motor_energy + rover.soil_energy - gained
    print(f"{label}: motors and brakes {rover.motor_energy:.4f} J, soil {rover.soil_energy:.4f} J, "
          f"kinetic + potential {gained:.4f} J, residual {balance:.2e} J")
    assert gained > 0.0 and rover.soil_energy < 0.0
    assert abs(balance) <= 1e-2 * rover.motor_energy


def test_energy_ledger_closes_over_the_drive_cycle(cycle_run):
    assert_ledger_closes(cycle_run[0], "cycle")


def test_millisecond_steps_are_converged_in_the_step_size():
    """1 s from rest up a 15 degree slope at 1 ms and at 0.5 ms steps: the same motion within 0.3 % (the implicit
    step's Jacobian includes the load's dependence on the speeds at the step's depth; without it the 1 ms run drives
    three times as far and its soil does positive work)."""
    ends = []
    for dt in (1e-3, 5e-4):
        rover = rover_module.Rover(rover_module.Ground(slope_deg=15.0, start=0.42))
        rover.model.opt.timestep = dt
        for _ in range(int(round(1.0 / dt))):
            rover.step()
        assert rover.soil_energy < 0.0
        ends.append((rover.data.qpos[0], rover.motor_energy, rover.soil_energy))
    print("x, motor, soil at 1 ms and 0.5 ms:", ends)
    assert ends[0] == pytest.approx(ends[1], rel=3e-3)


def test_command_line_writes_the_plot(tmp_path):
    out = tmp_path / "rover.png"
    assert rover_module.main(["--seconds", "0.05", "--plot", str(out)]) == 0
    assert out.stat().st_size > 0


@pytest.fixture(scope="module")
def slope_run():
    """--stand-on-slope: from rest the front axle climbs onto a 10 degree slope that does not level off; from 3 s
    the motors brake the wheels to rest over 1 s and hold them, and the soil's shear holds the wheels (Hold) to 7.5 s.
    Recorded every step."""
    stand = rover_module.STAND_ON_SLOPE
    return rover_module.run(stand["seconds"], rover_module.Ground(stand["slope_deg"], stand["start"], stand["blend"]),
                            every=1,
                            cycle=rover_module.Cycle(stand["brake_at"]))


def test_the_rover_brakes_to_a_stop_on_a_slope_and_stands(slope_run):
    rover, rows = slope_run
    t = np.array([r[0] for r in rows])
    speed = np.array([r[1] for r in rows])
    stuck = np.array([r[10] for r in rows])
    assert np.all(np.array([r[8] for r in rows]))  # no solve refused, every wheel on its branch at every step
    assert speed[t < 3.0].max() > 0.04  # it drove off
    front = rover.data.xpos[rover.wheel_bodies[0]][0]
    assert math.degrees(rover.ground.angle(front)) == pytest.approx(10.0, abs=0.1)  # the front axle on the slope
    standing = t >= 4.5  # 3 s, from 0.5 s after the wheels are held
    print(f"standing on the slope: |speed| <= {np.abs(speed[standing]).max():.2e} m/s, x = {rows[-1][2]:.5f} m, "
          f"Td = {[round(c.fx, 3) for c in rover.contacts]} N")
    assert np.all(np.abs(speed[standing]) < 1e-4)
    assert np.all(stuck[standing])  # every wheel held by the soil's shear
    assert np.ptp([r[2] for r in rows if r[0] >= 4.5]) < 1e-4  # it moves by less than 0.1 mm in 3 s
    # the soil's forces carry the weight; along the slope the wheels' Td balance the weight's component
    total = sum(c.fx * t_ + c.support * n_ for c, (*_, t_, n_, _) in
                zip(rover.contacts, (rover.wheel_state(k) for k in range(4))))
    along = rover.weight * math.sin(math.radians(10.0))
    fx = np.array([r[6] for r in rows])
    print(f"soil on the rover: horizontal {total[0]:.2e} N, vertical - weight {total[2] - rover.weight:.2e} N "
          f"(W sin 10 deg = {along:.1f} N); per step |dTd| <= {np.abs(np.diff(fx, axis=0)).max():.3f} N")
    assert total[2] == pytest.approx(rover.weight, rel=1e-3) and abs(total[0]) < 1e-2 * along
    assert np.abs(np.diff(fx, axis=0)).max() < 0.05 * rover.weight / 4  # continuous, sticking included
    assert sum(c.fx for c in rover.contacts) > 0.25 * along  # held up the slope, not by the supports alone
    for k, c in enumerate(rover.contacts):  # each held wheel: its servo's torque balances the soil's on it
        assert rover.data.actuator_force[k] == pytest.approx(c.torque, abs=1e-3)
        assert abs(c.fx) < rover.wheels[k].hold.ratio * c.load  # within what the soil's shear can hold


def test_energy_ledger_closes_standing_on_the_slope(slope_run):
    assert_ledger_closes(slope_run[0], "slope")


def test_hold_force_is_janosi_hanamoto_with_its_exact_slope():
    """The stick state's force: -F_max (1 - exp(-|x|/j0)) sgn x - c s at x = x0 + dt s, and its slope in the slip
    speed s against a central difference; at the displacement of sticking it carries the force of the step
    before."""
    j0, ratio, mass, load, dt = 1.0 / 176.0, 0.29, 25.0, 250.0, 1e-3
    hold = rover_module.Hold(j0, ratio, mass)
    hold.displacement = -0.3 * j0
    td, slope = hold.force(2e-4, load, dt)
    limit, c = ratio * load, 2.0 * math.sqrt(ratio * load / j0 * mass)
    x = -0.3 * j0 + dt * 2e-4
    assert td == pytest.approx(limit * (1.0 - math.exp(x / j0)) - c * 2e-4, rel=1e-12)
    h = 1e-7
    numeric = (hold.force(2e-4 + h, load, dt)[0] - hold.force(2e-4 - h, load, dt)[0]) / (2 * h)
    assert slope == pytest.approx(numeric, rel=1e-6)
    # the displacement beyond SLIP_AT j0 (95 % of the shear strength): the wheel slips at commit
    hold.active = True
    hold.force(0.0, load, dt)
    hold.commit()
    assert hold.displacement == pytest.approx(x - dt * 2e-4)
    hold.displacement = -3.01 * j0
    hold.force(0.0, load, dt)
    hold.commit()
    assert hold.displacement is None
    # a wheel no longer held forgets its displacement
    hold.displacement, hold.active = -0.3 * j0, False
    hold.commit()
    assert hold.displacement is None


def test_a_wheel_turning_against_its_travel_beyond_the_band_is_sent_as_locked():
    """A wheel held on a pitching chassis can turn slowly backward while it travels forward: outside the model beyond
    the low-speed band (the library refuses it, "opposite signs"), so the example sends the locked wheel
    (omega = 0) and its omega-slopes are 0. On the paper's sand the locked wheel is past the braked branch's end
    above 0.79 v_eps: the last forces are held, for the branch's reason."""
    terrain = tw.presets.muro1993()[1]
    share = 245.25
    wheel = tw.Wheel(load=share, radius=rover_module.RADIUS, width=rover_module.WIDTH,
                     peripheral_speed=rover_module.NO_LOAD_RIM_SPEED)
    speed = 2.0 * tw.default_low_speed
    direct = tw.Solver(wheel, terrain).try_solve_motion(speed, -1e-3, share)
    assert not direct.converged and "opposite signs" in direct.reason
    answers = []
    for omega in (-1e-3, 0.0):
        soil = rover_module.SoilWheel(wheel, terrain, 25.0, share)
        c = soil.contact(speed, omega, 5e-3, 0.0)
        answers.append((c.fx, c.torque, c.converged, soil.reason))
    assert answers[0] == answers[1] and "opposite" not in answers[0][3]
    # inside the band the library takes the wheel as it is (regularised slip), and answers
    soil = rover_module.SoilWheel(wheel, terrain, 25.0, share)
    c = soil.contact(0.5 * tw.default_low_speed, -1e-3, 5e-3, 0.0)
    assert c.converged and c.dtd[1] != 0.0
