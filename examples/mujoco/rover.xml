<!-- SPDX-License-Identifier: MIT -->
<!-- A four-wheel rover of 100 kg on rigid wheels (R = 0.15 m, B = 0.12 m, wheelbase 0.8 m, track 0.5 m), the rover
     of examples/python/rover_on_sand.py. It moves in the vertical x-z plane (slide x, slide z, pitch), the plane
     of terrawheel's longitudinal model; every wheel turns on its own hinge, driven by its own motor. No geom
     collides: the soil is terrawheel's, applied by rover.py through mjData.qfrc_applied. -->
<mujoco model="terrawheel_rover">
  <compiler angle="radian" inertiafromgeom="false"/>
  <option timestep="0.001" integrator="Euler" gravity="0 0 -9.81">
    <flag contact="disable" energy="enable"/>
  </option>
  <default>
    <geom contype="0" conaffinity="0"/>
    <joint damping="0" armature="0"/>
  </default>
  <worldbody>
    <geom name="surface" type="plane" size="5 1 0.01" rgba="0.76 0.65 0.45 1"/>
    <body name="chassis" pos="0 0 0.3">
      <joint name="x" type="slide" axis="1 0 0"/>
      <joint name="z" type="slide" axis="0 0 1"/>
      <joint name="pitch" type="hinge" axis="0 1 0"/>
      <!-- the body without its wheels: 100 kg in all with the four wheels of 2 kg, centre of gravity 0.3 m high -->
      <inertial pos="0 0 0.15" mass="92" diaginertia="2.5 6.0 7.0"/>
      <geom type="box" size="0.45 0.2 0.05" pos="0 0 0.15" rgba="0.8 0.8 0.85 1"/>
      <body name="wheel_fl" pos="0.4 0.25 0">
        <joint name="wheel_fl" type="hinge" axis="0 1 0"/>
        <inertial pos="0 0 0" mass="2" diaginertia="0.25 0.5 0.25"/>
        <geom type="cylinder" size="0.15 0.06" zaxis="0 1 0" rgba="0.2 0.2 0.2 1"/>
      </body>
      <body name="wheel_fr" pos="0.4 -0.25 0">
        <joint name="wheel_fr" type="hinge" axis="0 1 0"/>
        <inertial pos="0 0 0" mass="2" diaginertia="0.25 0.5 0.25"/>
        <geom type="cylinder" size="0.15 0.06" zaxis="0 1 0" rgba="0.2 0.2 0.2 1"/>
      </body>
      <body name="wheel_rl" pos="-0.4 0.25 0">
        <joint name="wheel_rl" type="hinge" axis="0 1 0"/>
        <inertial pos="0 0 0" mass="2" diaginertia="0.25 0.5 0.25"/>
        <geom type="cylinder" size="0.15 0.06" zaxis="0 1 0" rgba="0.2 0.2 0.2 1"/>
      </body>
      <body name="wheel_rr" pos="-0.4 -0.25 0">
        <joint name="wheel_rr" type="hinge" axis="0 1 0"/>
        <inertial pos="0 0 0" mass="2" diaginertia="0.25 0.5 0.25"/>
        <geom type="cylinder" size="0.15 0.06" zaxis="0 1 0" rgba="0.2 0.2 0.2 1"/>
      </body>
    </body>
  </worldbody>
  <actuator>
    <motor name="fl" joint="wheel_fl"/>
    <motor name="fr" joint="wheel_fr"/>
    <motor name="rl" joint="wheel_rl"/>
    <motor name="rr" joint="wheel_rr"/>
  </actuator>
</mujoco>
