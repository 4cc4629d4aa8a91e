<!--
  Two-link planar arm of SPEC section 6: its MuJoCo dynamics equal the paper's eq. (1) and (35),

      M(q) q'' + C(q, q') q' + G(q) = tau - F(t) [1, 1]^T,

  with qpos = the paper's q (q = 0 horizontal, positive angles lift the arm, q2 relative to link 1).

  Geometry: the arm moves in the vertical x-z plane (gravity -z). Both hinge axes are -y, so a positive
  angle turns +x towards +z (lifts the arm). Link 1 hangs off the world at the origin, link 2's hinge is
  at distance l1 along link 1's x axis, and each link's centre of mass lies on its own x axis at lc_i.
  I_i is the moment of inertia of link i about its centre of mass around the hinge direction (the body
  frame's y axis, i.e. the second diaginertia entry; the other two entries never enter planar motion and
  only have to satisfy MuJoCo's triangle inequality).

  Link parameters from the five equations of SPEC section 6 (derivation in models/README.md):

      b  = m2 l1 lc2        = 8.75      m2 lc2 = 8.75   =>  l1 = 1
      a  = m2 lc2^2 + I2    = 8.98      lc2 = 1         =>  m2 = 8.75, I2 = 8.98 - 8.75 = 0.23
      g1 = m1 lc1 + m2 l1   = 15        lc1 = 0.5       =>  m1 = (15 - 8.75) / 0.5 = 12.5
      nu = m1 lc1^2 + I1 + m2 l1^2 = 13.33              =>  I1 = 13.33 - 3.125 - 8.75 = 1.455

  tests/mjcf_parameters.rs parses this file, derives nu, a, b, g1, g2, g and compares them with
  fosmc::TwoLinkParameters::default(); tests/test_mujoco.py compares mj_fullM and qfrc_bias with M(q) and
  C q' + G built from the plant FMU's coefficients.

  Every default that changes the dynamics is pinned: explicit <inertial> (inertiafromgeom false, no mass
  or inertia bounds or rebalancing), radians, RK4 at 1 ms, gravity 9.8, contacts disabled and every geom
  non-colliding, no fluid (density, viscosity, wind 0), no damping, armature, friction loss, stiffness
  or joint limits, two direct-drive motors with gear 1 and no control or force limits.
-->
<mujoco model="two_link_arm">
  <compiler angle="radian" inertiafromgeom="false" autolimits="false" boundmass="0" boundinertia="0"
            balanceinertia="false" settotalmass="-1"/>

  <option timestep="0.001" integrator="RK4" gravity="0 0 -9.8" wind="0 0 0" density="0" viscosity="0"
          jacobian="dense">
    <flag contact="disable" gravity="enable" actuation="enable" spring="enable" damper="enable"/>
  </option>

  <default>
    <joint type="hinge" axis="0 -1 0" pos="0 0 0" limited="false" damping="0" armature="0" frictionloss="0"
           stiffness="0" springref="0" actuatorfrclimited="false"/>
    <geom contype="0" conaffinity="0" group="1" mass="0"/>
    <motor gear="1" ctrllimited="false" forcelimited="false"/>
  </default>

  <visual>
    <global azimuth="90" elevation="0"/>
  </visual>

  <asset>
    <material name="link1" rgba="0.20 0.45 0.80 1"/>
    <material name="link2" rgba="0.85 0.45 0.15 1"/>
    <material name="base" rgba="0.4 0.4 0.4 1"/>
  </asset>

  <worldbody>
    <light name="light" pos="0 -6 3" dir="0 1 -0.5"/>
    <geom name="base" type="cylinder" fromto="0 0.1 0 0 -0.1 0" size="0.06" material="base"/>
    <body name="link1" pos="0 0 0">
      <joint name="shoulder"/>
      <inertial pos="0.5 0 0" mass="12.5" diaginertia="0.01 1.455 1.455"/>
      <geom name="link1" type="capsule" fromto="0 0 0 1 0 0" size="0.04" material="link1"/>
      <body name="link2" pos="1 0 0">
        <joint name="elbow"/>
        <inertial pos="1 0 0" mass="8.75" diaginertia="0.01 0.23 0.23"/>
        <geom name="link2" type="capsule" fromto="0 0 0 1 0 0" size="0.03" material="link2"/>
        <site name="tip" pos="1 0 0" size="0.02"/>
      </body>
    </body>
  </worldbody>

  <actuator>
    <motor name="tau1" joint="shoulder"/>
    <motor name="tau2" joint="elbow"/>
  </actuator>
</mujoco>
