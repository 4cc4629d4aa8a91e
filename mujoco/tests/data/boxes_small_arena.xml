<!--
  Two boxes on a plane with an arena (<size memory="4K"/>) too small for the collision of a step once they
  touch the plane: MuJoCo raises the fatal error "mj_stackAlloc: out of memory" (mju_error, which ends the
  process with MuJoCo's default handler). Resting (the start values) the first step overflows; lifted by
  0.5 m (q_za_0 = q_zb_0 = 0.5) they fall freely, which fits, and the step after they land (t = 0.307 s)
  overflows. The tests of the MuJoCo FMU's fatal-error guard use it (fmu/mujoco/tests, tests/test_mujoco_fmu.py).
-->
<mujoco model="boxes_small_arena">
  <size memory="4K"/>
  <option timestep="0.001"/>
  <worldbody>
    <geom name="floor" type="plane" size="1 1 0.1"/>
    <body name="a" pos="0 0 0.05">
      <joint name="za" type="slide" axis="0 0 1"/>
      <geom type="box" size="0.05 0.05 0.05" mass="1"/>
    </body>
    <body name="b" pos="0.2 0 0.05">
      <joint name="zb" type="slide" axis="0 0 1"/>
      <geom type="box" size="0.05 0.05 0.05" mass="1"/>
    </body>
  </worldbody>
  <actuator>
    <motor name="lift" joint="za"/>
  </actuator>
</mujoco>
