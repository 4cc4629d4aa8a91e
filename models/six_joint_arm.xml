<!--
  Spatial six-joint arm of the arm gallery (documented in models/README.md): an anthropomorphic
  arm (base yaw, shoulder and elbow pitch, a roll-pitch-roll wrist) on a fixed 0.4 m pillar.

  At q = 0 the arm is stretched out horizontally along +x. Pitch axes are -y (a positive angle lifts the
  link, as in two_link_arm.xml), roll axes are the link's own +x, the base yaw axis is +z. Links are
  uniform cylinders (radius r, length l): I_axial = m r^2 / 2, I_transverse = m (3 r^2 + l^2) / 12; the
  tool's centre of mass is off its roll axis (an eccentric gripper), so every joint but the base yaw
  carries a gravity load somewhere in its range.

      joint        axis   body       m [kg]  l [m]  r [m]   centre of mass [m]  diaginertia [kg m^2]
      base_yaw     +z     turret     5.0     0.12   0.08    (0, 0, 0.06)        0.014 0.014 0.016
      shoulder     -y     upper_arm  4.0     0.5    0.05    (0.25, 0, 0)        0.005 0.08583 0.08583
      elbow        -y     forearm    2.5     0.4    0.04    (0.2, 0, 0)         0.002 0.03433 0.03433
      wrist_roll   +x     wrist1     0.8     0.08   0.035   (0.04, 0, 0)        0.00049 0.000672 0.000672
      wrist_pitch  -y     wrist2     0.6     0.08   0.03    (0.04, 0, 0)        0.00027 0.000455 0.000455
      flange_roll  +x     tool       0.5     -      -       (0.06, 0.02, 0)     0.0006 0.0008 0.0008

      joint        range [rad]    damping [N m s/rad]   armature [kg m^2]
      base_yaw     [-3.0, 3.0]    1.0                   0.3
      shoulder     [-2.2, 2.2]    1.0                   0.3
      elbow        [-2.6, 2.6]    0.6                   0.15
      wrist_roll   [-3.0, 3.0]    0.2                   0.05
      wrist_pitch  [-2.0, 2.0]    0.2                   0.05
      flange_roll  [-3.0, 3.0]    0.1                   0.03

  The armature is the reflected rotor inertia of geared joint motors (rotor inertia x gear ratio^2, e.g.
  3e-5 kg m^2 x 100^2 = 0.3 kg m^2); it keeps the wrist's inertia (1e-3 kg m^2 of link alone) in the
  range where the paper's torque-level gains (gamma = 0.5 N m) stay sane.

  Pinned like the two-link arm: explicit <inertial> (inertiafromgeom false, no mass or inertia bounds,
  no rebalancing), radians, RK4 at 1 ms, gravity 9.8, contacts disabled, visual-only geoms, no fluid,
  no friction loss or stiffness; soft joint-limit constraints (MuJoCo's default solref/solimp); six
  direct-drive motors (gear 1) without control limits (the paper's controllers have no saturation).
-->
<mujoco model="six_joint_arm">
  <compiler angle="radian" inertiafromgeom="false" autolimits="false" boundmass="0" boundinertia="0"
            balanceinertia="false" settotalmass="-1"/>

  <option timestep="0.001" integrator="RK4" gravity="0 0 -9.8" wind="0 0 0" density="0" viscosity="0"
          jacobian="dense">
    <flag contact="disable" gravity="enable" actuation="enable" spring="enable" damper="enable" limit="enable"/>
  </option>

  <default>
    <joint type="hinge" pos="0 0 0" limited="true" frictionloss="0" stiffness="0" springref="0"
           actuatorfrclimited="false"/>
    <geom contype="0" conaffinity="0" group="1" mass="0"/>
    <motor gear="1" ctrllimited="false" forcelimited="false"/>
  </default>

  <asset>
    <material name="base" rgba="0.4 0.4 0.4 1"/>
    <material name="link" rgba="0.20 0.45 0.80 1"/>
    <material name="wrist" rgba="0.85 0.45 0.15 1"/>
    <material name="tool" rgba="0.30 0.65 0.30 1"/>
  </asset>

  <worldbody>
    <light name="light" pos="1 -3 3" dir="-0.3 1 -0.8"/>
    <geom name="pillar" type="cylinder" fromto="0 0 0 0 0 0.4" size="0.09" material="base"/>
    <body name="turret" pos="0 0 0.4">
      <joint name="base_yaw" axis="0 0 1" range="-3.0 3.0" damping="1.0" armature="0.3"/>
      <inertial pos="0 0 0.06" mass="5.0" diaginertia="0.014 0.014 0.016"/>
      <geom name="turret" type="cylinder" fromto="0 0 0 0 0 0.12" size="0.08" material="base"/>
      <body name="upper_arm" pos="0 0 0.12">
        <joint name="shoulder" axis="0 -1 0" range="-2.2 2.2" damping="1.0" armature="0.3"/>
        <inertial pos="0.25 0 0" mass="4.0" diaginertia="0.005 0.08583 0.08583"/>
        <geom name="upper_arm" type="capsule" fromto="0 0 0 0.5 0 0" size="0.05" material="link"/>
        <body name="forearm" pos="0.5 0 0">
          <joint name="elbow" axis="0 -1 0" range="-2.6 2.6" damping="0.6" armature="0.15"/>
          <inertial pos="0.2 0 0" mass="2.5" diaginertia="0.002 0.03433 0.03433"/>
          <geom name="forearm" type="capsule" fromto="0 0 0 0.4 0 0" size="0.04" material="link"/>
          <body name="wrist1" pos="0.4 0 0">
            <joint name="wrist_roll" axis="1 0 0" range="-3.0 3.0" damping="0.2" armature="0.05"/>
            <inertial pos="0.04 0 0" mass="0.8" diaginertia="0.00049 0.000672 0.000672"/>
            <geom name="wrist1" type="cylinder" fromto="0 0 0 0.08 0 0" size="0.035" material="wrist"/>
            <body name="wrist2" pos="0.08 0 0">
              <joint name="wrist_pitch" axis="0 -1 0" range="-2.0 2.0" damping="0.2" armature="0.05"/>
              <inertial pos="0.04 0 0" mass="0.6" diaginertia="0.00027 0.000455 0.000455"/>
              <geom name="wrist2" type="cylinder" fromto="0 0 0 0.08 0 0" size="0.03" material="wrist"/>
              <body name="tool" pos="0.08 0 0">
                <joint name="flange_roll" axis="1 0 0" range="-3.0 3.0" damping="0.1" armature="0.03"/>
                <inertial pos="0.06 0.02 0" mass="0.5" diaginertia="0.0006 0.0008 0.0008"/>
                <geom name="tool" type="box" pos="0.06 0.02 0" size="0.04 0.03 0.03" material="tool"/>
                <site name="tcp" pos="0.12 0 0" size="0.015"/>
              </body>
            </body>
          </body>
        </body>
      </body>
    </body>
  </worldbody>

  <actuator>
    <motor name="base_yaw_motor" joint="base_yaw"/>
    <motor name="shoulder_motor" joint="shoulder"/>
    <motor name="elbow_motor" joint="elbow"/>
    <motor name="wrist_roll_motor" joint="wrist_roll"/>
    <motor name="wrist_pitch_motor" joint="wrist_pitch"/>
    <motor name="flange_roll_motor" joint="flange_roll"/>
  </actuator>
</mujoco>
