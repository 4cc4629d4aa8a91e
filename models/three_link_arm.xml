<!--
  Planar three-link arm of the arm gallery (documented in models/README.md).

  Same conventions as two_link_arm.xml: the arm moves in the vertical x-z plane (gravity -z), every hinge
  axis is -y so a positive angle lifts the arm, q = 0 is horizontal, and each angle is relative to the
  previous link. Each link is a uniform rod of length l_i and mass m_i: centre of mass at l_i / 2 on the
  link's x axis, moment of inertia about the centre of mass around the hinge (second diaginertia entry)
  m_i l_i^2 / 12, a small axial entry (the other two entries never enter planar motion).

      link       l [m]   m [kg]   lc [m]   I_c [kg m^2]     damping [N m s/rad]   range [rad]
      upper_arm  0.8     4.0      0.4      0.21333          0.5                   [-2.5, 2.5]
      forearm    0.6     2.5      0.3      0.075            0.3                   [-2.6, 2.6]
      hand       0.4     1.2      0.2      0.016            0.1                   [-2.4, 2.4]

  Pinned like the two-link arm: explicit <inertial> (inertiafromgeom false, no mass or inertia bounds,
  no rebalancing), radians, RK4 at 1 ms, gravity 9.8, contacts disabled, visual-only geoms, no fluid, no
  armature, friction loss or stiffness. Unlike it, the joints have viscous damping and limits (soft
  limit constraints, MuJoCo's default solref/solimp), and the three direct-drive motors (gear 1) have no
  control limit: the paper's controllers have no saturation (FISM's torque chatters at ~1e3 N m).
-->
<mujoco model="three_link_arm">
  <compiler angle="radian" inertiafromgeom="false" autolimits="false" boundmass="0" boundinertia="0"
            balanceinertia="false" settotalmass="-1"/>

  <option timestep="0.001" integrator="RK4" gravity="0 0 -9.8" wind="0 0 0" density="0" viscosity="0"
          jacobian="dense">
    <flag contact="disable" gravity="enable" actuation="enable" spring="enable" damper="enable" limit="enable"/>
  </option>

  <default>
    <joint type="hinge" axis="0 -1 0" pos="0 0 0" limited="true" armature="0" frictionloss="0"
           stiffness="0" springref="0" actuatorfrclimited="false"/>
    <geom contype="0" conaffinity="0" group="1" mass="0"/>
    <motor gear="1" ctrllimited="false" forcelimited="false"/>
  </default>

  <visual>
    <global azimuth="90" elevation="0"/>
  </visual>

  <asset>
    <material name="upper_arm" rgba="0.20 0.45 0.80 1"/>
    <material name="forearm" rgba="0.85 0.45 0.15 1"/>
    <material name="hand" rgba="0.30 0.65 0.30 1"/>
    <material name="base" rgba="0.4 0.4 0.4 1"/>
  </asset>

  <worldbody>
    <light name="light" pos="0 -6 3" dir="0 1 -0.5"/>
    <geom name="base" type="cylinder" fromto="0 0.1 0 0 -0.1 0" size="0.06" material="base"/>
    <body name="upper_arm" pos="0 0 0">
      <joint name="shoulder" range="-2.5 2.5" damping="0.5"/>
      <inertial pos="0.4 0 0" mass="4.0" diaginertia="0.002 0.21333 0.21333"/>
      <geom name="upper_arm" type="capsule" fromto="0 0 0 0.8 0 0" size="0.04" material="upper_arm"/>
      <body name="forearm" pos="0.8 0 0">
        <joint name="elbow" range="-2.6 2.6" damping="0.3"/>
        <inertial pos="0.3 0 0" mass="2.5" diaginertia="0.001 0.075 0.075"/>
        <geom name="forearm" type="capsule" fromto="0 0 0 0.6 0 0" size="0.03" material="forearm"/>
        <body name="hand" pos="0.6 0 0">
          <joint name="wrist" range="-2.4 2.4" damping="0.1"/>
          <inertial pos="0.2 0 0" mass="1.2" diaginertia="0.0005 0.016 0.016"/>
          <geom name="hand" type="capsule" fromto="0 0 0 0.4 0 0" size="0.025" material="hand"/>
          <site name="tip" pos="0.4 0 0" size="0.02"/>
        </body>
      </body>
    </body>
  </worldbody>

  <actuator>
    <motor name="shoulder_motor" joint="shoulder"/>
    <motor name="elbow_motor" joint="elbow"/>
    <motor name="wrist_motor" joint="wrist"/>
  </actuator>
</mujoco>
