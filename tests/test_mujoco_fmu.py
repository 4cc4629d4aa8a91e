"""The MuJoCo plant FMU (`fosmc_mujoco.fmu`, fmu/mujoco): the archive and its run path, a master with no
MuJoCo on its side, one fmpy container FMU of controller + MuJoCo FMU, a second MJCF (three links, sensors)
packaged by the rules and checked against Python `mujoco` open loop, and the negative cases.

The closed loops of every method (controller FMU + MuJoCo FMU against controller FMU + the Python MuJoCo
harness, and against controller FMU + plant FMU) run in `tests/test_mujoco.py`, sharing its runs.

Tolerances: 1e-12 (rad, rad/s, sensor units) wherever the FMU and Python `mujoco` run the same libmujoco
on the same numbers: the FMU's library calls the same `mj_step` in the same order, so the difference is 0
in practice; the bound leaves room for nothing but round-off.
"""

from __future__ import annotations

import ctypes
import json
import os
import subprocess
import sys
import tempfile
import zipfile
from pathlib import Path

import fmpy
import mujoco
import numpy as np
import pytest
from fmpy import read_model_description
from fmpy.fmi1 import FMICallException
from fmpy.fmi2 import FMU2Slave
from fmpy.validation import validate_fmu

import cosim
import state_bytes
from conftest import DT, capturing_callbacks, fmpy_container, package_mujoco_fmu as package

LIBMUJOCO = "libmujoco.so.3.17.0"
TOL = 1e-12
ERROR = 3


@pytest.fixture(scope="session")
def unzipped_mujoco(mujoco_fmu, tmp_path_factory) -> Path:
    return Path(fmpy.extract(str(mujoco_fmu), unzipdir=str(tmp_path_factory.mktemp("mujoco_fmu"))))


def open_slave(unzipdir: Path, name: str, messages: list | None = None, guid: str | None = None) -> FMU2Slave:
    md = read_model_description(str(unzipdir / "modelDescription.xml"))
    s = FMU2Slave(guid=guid or md.guid, unzipDirectory=str(unzipdir), modelIdentifier="fosmc_mujoco", instanceName=name)
    s.instantiate(callbacks=capturing_callbacks(messages if messages is not None else []))
    s.vrs = {v.name: v.valueReference for v in md.modelVariables}
    return s


def initialised(s: FMU2Slave, parameters: dict | None = None) -> FMU2Slave:
    for k, v in (parameters or {}).items():
        (s.setBoolean if isinstance(v, bool) else s.setReal)([s.vrs[k]], [v])
    s.setupExperiment(startTime=0.0)
    s.enterInitializationMode()
    s.exitInitializationMode()
    return s


# --------------------------------------------------------------------------------------------------
# The archive
# --------------------------------------------------------------------------------------------------


def test_validate_fmu_finds_no_problem(mujoco_fmu):
    assert validate_fmu(str(mujoco_fmu)) == []


def test_archive_is_self_contained(mujoco_fmu, unzipped_mujoco):
    names = set(zipfile.ZipFile(mujoco_fmu).namelist())
    for n in ("modelDescription.xml", "binaries/linux64/fosmc_mujoco.so", f"binaries/linux64/{LIBMUJOCO}",
              "resources/model.xml", "resources/fosmc_mujoco.json", "licenses/MuJoCo-LICENSE.txt",
              "documentation/README.md"):
        assert n in names, n
    assert "Apache License" in (unzipped_mujoco / "licenses" / "MuJoCo-LICENSE.txt").read_text()
    lib = unzipped_mujoco / "binaries" / "linux64" / "fosmc_mujoco.so"
    dynamic = subprocess.run(["readelf", "-d", str(lib)], capture_output=True, text=True, check=True).stdout
    assert "Library runpath: [$ORIGIN]" in dynamic, dynamic
    assert f"Shared library: [{LIBMUJOCO}]" in dynamic, dynamic
    # The file beside it has that SONAME, and the loader resolves it from the FMU's own folder.
    own = subprocess.run(["readelf", "-d", str(lib.parent / LIBMUJOCO)], capture_output=True, text=True, check=True).stdout
    assert f"Library soname: [{LIBMUJOCO}]" in own
    env = {k: v for k, v in os.environ.items() if k != "LD_LIBRARY_PATH"}
    ldd = subprocess.run(["ldd", str(lib)], capture_output=True, text=True, check=True, env=env).stdout
    line = next(x for x in ldd.splitlines() if LIBMUJOCO in x)
    assert f"=> {lib.parent / LIBMUJOCO} " in line, ldd


def test_the_arm_is_a_drop_in_for_the_plant_fmu(mujoco_fmu):
    """--plant-compat: every variable of the plant FMU but its coefficients (which are the MJCF's), with
    the same value reference, causality, unit and start value."""
    mine = {v.name: v for v in read_model_description(str(mujoco_fmu)).modelVariables}
    plant = {v.name: v for v in read_model_description(str(cosim.PLANT_FMU)).modelVariables}
    missing = set(plant) - set(mine)
    assert missing == set(cosim.COEFFICIENTS), missing
    for name in set(plant) - missing:
        a, b = mine[name], plant[name]
        if name == "library_version":
            continue
        assert (a.valueReference, a.causality, a.variability, a.type, a.unit, a.start) == \
               (b.valueReference, b.causality, b.variability, b.type, b.unit, b.start), name


SUBPROCESS_MASTER = r"""
import json, sys
import fmpy
from fmpy.fmi2 import FMU2Slave
fmu, unzipdir = sys.argv[1], sys.argv[2]
fmpy.extract(fmu, unzipdir=unzipdir)
md = fmpy.read_model_description(fmu)
vr = {v.name: v.valueReference for v in md.modelVariables}
s = FMU2Slave(guid=md.guid, unzipDirectory=unzipdir, modelIdentifier="fosmc_mujoco", instanceName="alone")
s.instantiate()
s.setupExperiment(startTime=0.0)
s.enterInitializationMode()
s.exitInitializationMode()
q1 = []
for n in range(50):
    s.setReal([vr["tau1"]], [100.0])
    s.doStep(n * 1e-3, 1e-3)
    q1.append(s.getReal([vr["q1"]])[0])
maps = open("/proc/self/maps").read()
loaded = sorted({line.split()[-1] for line in maps.splitlines() if "libmujoco" in line})
s.terminate()
s.freeInstance()
print(json.dumps({"loaded": loaded, "mujoco_imported": "mujoco" in sys.modules, "q1": q1}))
"""


def test_a_master_without_mujoco_runs_it(mujoco_fmu, tmp_path):
    """An fmpy master in its own process, no LD_LIBRARY_PATH, the `mujoco` package never imported: the FMU
    loads the libmujoco inside the archive (the one fmpy extracted) and simulates."""
    env = {k: v for k, v in os.environ.items() if k not in ("LD_LIBRARY_PATH", "PYTHONPATH")}
    unzipdir = tmp_path / "extracted"
    p = subprocess.run([sys.executable, "-c", SUBPROCESS_MASTER, str(mujoco_fmu), str(unzipdir)], capture_output=True,
                       text=True, env=env, cwd=tmp_path, check=True)
    out = json.loads(p.stdout.strip().splitlines()[-1])
    assert not out["mujoco_imported"]
    assert out["loaded"] == [str(unzipdir / "binaries" / "linux64" / LIBMUJOCO)], out["loaded"]
    assert len(out["q1"]) == 50 and all(np.isfinite(out["q1"])) and out["q1"][-1] != out["q1"][0]


# --------------------------------------------------------------------------------------------------
# One fmpy container FMU: controller + MuJoCo FMU inside, no Python loop
# --------------------------------------------------------------------------------------------------

CONTAINER_TRIALS = 2


def container_schedule(controller: Path, plant: Path, steps: int) -> np.ndarray:
    """The container's schedule with the two FMUs driven from Python: connections once after
    initialisation, then per step both doStep and the connections in their order. Rows: q1, q2 (plant),
    tau1, tau2 (controller) at t_0 .. t_steps."""
    ctrl, arm = cosim.Fmu(controller, "schedule_controller"), cosim.Fmu(plant, "schedule_plant")
    try:
        x, u_out, m_in, u_in = arm.port(cosim.STATE), ctrl.port(cosim.TORQUE), ctrl.port(cosim.STATE), arm.port(cosim.TORQUE)
        rows = np.empty((steps + 1, 4))

        def exchange(n):
            m_in.values[:] = arm.get(x)
            ctrl.put(m_in)
            u_in.values[:] = ctrl.get(u_out)
            arm.put(u_in)
            rows[n] = np.concatenate([x.values[:2], u_in.values])

        exchange(0)
        for n in range(steps):
            arm.do_step(n * DT, DT)
            ctrl.do_step(n * DT, DT)
            exchange(n + 1)
        return rows
    finally:
        ctrl.close()
        arm.close()


def test_controller_and_mujoco_fmu_in_one_container(mujoco_fmu, tmp_path):
    """Two trials of ismc inside fmpy's container FMU under fmpy's master equal the same schedule driven
    from Python sample by sample (q within 1e-12 rad, tau within 1e-9 N·m), and the arm restarts at the
    trial boundary inside the container."""
    steps = CONTAINER_TRIALS * 5000
    container = fmpy_container(tmp_path / "loop.fmu", cosim.CONTROLLER_FMU, mujoco_fmu, stop=1.0)
    r = fmpy.simulate_fmu(str(container), stop_time=steps * DT, output_interval=DT, output=["q1", "q2", "tau1", "tau2"])
    assert len(r) == steps + 1
    ref = container_schedule(cosim.CONTROLLER_FMU, mujoco_fmu, steps)
    for j, name in enumerate(("q1", "q2")):
        assert np.abs(r[name] - ref[:, j]).max() <= TOL, name
    for j, name in enumerate(("tau1", "tau2")):
        assert np.abs(r[name] - ref[:, 2 + j]).max() <= 1e-9, name
    # The arm tracks (the loop is closed inside the container) and restarts at t = 5 s.
    q0 = cosim.PlantSettings.from_fmu(cosim.PLANT_FMU).initial_state
    assert (r["q1"][5000], r["q2"][5000]) == q0[:2]
    assert np.abs(r["q1"][:5000] - np.sin(3 * r["time"][:5000])).max() < 0.2


# --------------------------------------------------------------------------------------------------
# A second MJCF: three links, sensors, unnamed elements, a slide joint
# --------------------------------------------------------------------------------------------------

THREE_LINK = """<mujoco model="three_link">
  <compiler angle="radian" inertiafromgeom="false"/>
  <option timestep="0.002" integrator="RK4" gravity="0 0 -9.81"><flag contact="disable"/></option>
  <default><joint axis="0 -1 0" damping="0.05"/><geom contype="0" conaffinity="0" mass="0"/></default>
  <asset><mesh name="cube" file="meshes/cube.obj"/></asset>
  <worldbody>
    <body name="l1">
      <joint name="j1"/>
      <inertial pos="0.3 0 0" mass="2" diaginertia="0.01 0.06 0.06"/>
      <geom type="capsule" fromto="0 0 0 0.6 0 0" size="0.03"/>
      <body name="l2" pos="0.6 0 0">
        <joint name="j2"/>
        <inertial pos="0.25 0 0" mass="1.5" diaginertia="0.01 0.03 0.03"/>
        <geom type="capsule" fromto="0 0 0 0.5 0 0" size="0.025"/>
        <body name="l3" pos="0.5 0 0">
          <joint/>
          <inertial pos="0.2 0 0" mass="1" diaginertia="0.005 0.015 0.015"/>
          <geom type="mesh" mesh="cube"/>
          <body name="slider" pos="0.4 0 0">
            <joint name="ext" type="slide" axis="1 0 0" stiffness="50"/>
            <inertial pos="0 0 0" mass="0.3" diaginertia="0.001 0.001 0.001"/>
            <site name="tip"/>
          </body>
        </body>
      </body>
    </body>
  </worldbody>
  <actuator>
    <motor name="u1" joint="j1"/>
    <motor name="u2" joint="j2" gear="2"/>
    <motor joint="j2"/>
    <position name="ext_servo" joint="ext" kp="40"/>
  </actuator>
  <sensor>
    <jointpos name="angle2" joint="j2"/>
    <framepos name="tip_pos" objtype="site" objname="tip"/>
    <actuatorfrc actuator="u1"/>
  </sensor>
</mujoco>
"""
CUBE_OBJ = "v 0 0 0\nv 0.1 0 0\nv 0 0.1 0\nv 0 0 0.1\nf 1 3 2\nf 1 2 4\nf 1 4 3\nf 2 3 4\n"


@pytest.fixture(scope="module")
def three_link(mujoco_fmu, tmp_path_factory):
    """(MJCF path, packaged FMU path) of the three-link arm, the mesh in a subfolder."""
    d = tmp_path_factory.mktemp("three_link")
    (d / "meshes").mkdir()
    (d / "meshes" / "cube.obj").write_text(CUBE_OBJ)
    mjcf = d / "three_link.xml"
    mjcf.write_text(THREE_LINK)
    out = d / "three_link.fmu"
    package(mjcf, out)
    return mjcf, out


def test_second_mjcf_follows_the_rules(three_link):
    mjcf, fmu = three_link
    assert validate_fmu(str(fmu)) == []
    assert "resources/meshes/cube.obj" in zipfile.ZipFile(fmu).namelist()
    v = {x.name: x for x in read_model_description(str(fmu)).modelVariables}
    by = lambda causality: [x.name for x in v.values() if x.causality == causality]  # noqa: E731
    assert by("input") == ["u1", "u2", "actuator2", "ext_servo", "qfrc_j1", "qfrc_j2", "qfrc_joint2", "qfrc_ext"]
    assert by("output") == ["q_j1", "q_j2", "q_joint2", "q_ext", "dq_j1", "dq_j2", "dq_joint2", "dq_ext",
                            "angle2", "tip_pos_1", "tip_pos_2", "tip_pos_3", "sensor2"]
    assert by("parameter") == ["step_size", "trial_length", "q_j1_0", "q_j2_0", "q_joint2_0", "q_ext_0",
                               "dq_j1_0", "dq_j2_0", "dq_joint2_0", "dq_ext_0"]
    assert (v["q_ext"].unit, v["dq_ext"].unit, v["qfrc_ext"].unit) == ("m", "m/s", "N")
    assert (v["q_j1"].unit, v["qfrc_j1"].unit, v["u1"].unit) == ("rad", "N.m", "N.m")
    assert v["u2"].unit is None, "gear 2: ctrl is not the joint torque"
    assert v["ext_servo"].unit is None and v["tip_pos_1"].unit is None
    # The plant restarts every trial as arm-experiment's does: after the arm controller's trial length.
    assert float(v["step_size"].start) == 0.002 and float(v["trial_length"].start) == 5.0
    assert v["u1"].valueReference == 10000 and v["q_j1"].valueReference == 20000


def test_second_mjcf_open_loop_equals_python_mujoco(three_link):
    """A torque sequence (two mj_steps per fmi2DoStep, inputs held) into the FMU and into Python mujoco on
    the same file (mj_step, then mj_forward for the sensors at the new state): every output within 1e-12.
    The FMU's rules for torque control are applied to the Python model by hand: the position servo
    switched off (a motor on its gear), a joint's qfrc_<j> added to the ctrl of its actuator."""
    mjcf, fmu = three_link
    unzip = Path(fmpy.extract(str(fmu), unzipdir=tempfile.mkdtemp(dir=mjcf.parent)))
    # Every initial state set (by default the plant starts on the arm controller's default sine, q̇ = 1.5).
    joints = ["j1", "j2", "joint2", "ext"]
    q0, dq0 = [0.0, 0.3, 0.0, 0.0], [0.0, 0.0, 0.0, 0.1]
    s = initialised(open_slave(unzip, "three_link"), {**{f"q_{j}_0": v for j, v in zip(joints, q0)},
                                                      **{f"dq_{j}_0": v for j, v in zip(joints, dq0)}})
    m = mujoco.MjModel.from_xml_path(str(mjcf))
    # The FMU switches the position servo off for torque control: a motor on its gear (gain 1, no bias,
    # its ctrlrange dropped), so ext_servo's input is a force.
    servo = m.actuator("ext_servo").id
    m.actuator_biastype[servo] = mujoco.mjtBias.mjBIAS_NONE
    m.actuator_gainprm[servo, :] = 0.0
    m.actuator_gainprm[servo, 0] = 1.0
    m.actuator_biasprm[servo, :] = 0.0
    m.actuator_ctrllimited[servo] = 0
    d = mujoco.MjData(m)
    d.qpos[:] = q0
    d.qvel[:] = dq0
    mujoco.mj_forward(m, d)
    h, n_sub, n = 0.004, 2, 500
    inputs = ["u1", "u2", "actuator2", "ext_servo", "qfrc_j1"]
    outputs = ["q_j1", "q_j2", "q_joint2", "q_ext", "dq_j1", "dq_j2", "dq_joint2", "dq_ext", "angle2", "tip_pos_1",
               "tip_pos_2", "tip_pos_3", "sensor2"]
    in_vr, out_vr = [s.vrs[k] for k in inputs], [s.vrs[k] for k in outputs]
    worst = 0.0
    for k in range(n):
        t = k * h
        u = [20 * np.sin(3 * t), 5 * np.cos(2 * t), 2.0, 0.05 * np.sin(t), 1.0 if k % 50 < 25 else -1.0]
        fmu_y = np.array(s.getReal(out_vr))
        py_y = np.concatenate([d.qpos, d.qvel, d.sensordata])
        worst = max(worst, float(np.abs(fmu_y - py_y).max()))
        s.setReal(in_vr, u)
        s.doStep(t, h)
        # qfrc_j1 goes through j1's motor u1 (gear 1, gain 1): added to its ctrl.
        d.ctrl[:] = [u[0] + u[4], *u[1:4]]
        for _ in range(n_sub):
            mujoco.mj_step(m, d)
        mujoco.mj_forward(m, d)
    s.terminate()
    s.freeInstance()
    assert worst <= TOL, f"max |FMU - Python mujoco| = {worst:.3e}"
    assert abs(d.qpos[0]) > 0.1, "the arm moved"


SCENE = """<mujoco model="scene">
  <option timestep="0.002"/>
  <worldbody>
    <geom name="floor" type="plane" size="2 2 .1"/>
    <body name="link" pos="0 0 1"><joint name="hinge" axis="0 1 0" damping="0.1"/>
      <geom type="capsule" fromto="0 0 0 0.4 0 0" size="0.03"/>
      <body name="ball_link" pos="0.4 0 0"><joint name="wrist" type="ball" damping="0.05"/>
        <geom type="capsule" fromto="0 0 0 0 0 -0.2" size="0.02"/></body>
    </body>
    <body name="box" pos="0.6 0 0.5"><freejoint name="box"/><geom type="box" size=".05 .05 .05"/></body>
  </worldbody>
  <actuator><motor name="m" joint="hinge" gear="2" ctrlrange="-3 3"/></actuator>
</mujoco>
"""


def test_free_and_ball_joints_are_outputs_and_state(mujoco_fmu, tmp_path):
    """A scene with nq != nv: a hinge arm with a ball-jointed wrist, a box on a free joint that falls onto
    the floor. The FMU outputs every qpos (quaternions included) and qvel component, equal to Python
    mujoco's within TOL over 300 steps (qfrc_hinge through the motor: ctrl = qfrc / gear, clamped at the
    ctrlrange by MuJoCo in both); an FMU state taken half-way and restored gives the same second half."""
    mjcf = tmp_path / "scene.xml"
    mjcf.write_text(SCENE)
    package(mjcf, tmp_path / "scene.fmu")
    unzip = Path(fmpy.extract(str(tmp_path / "scene.fmu"), unzipdir=str(tmp_path / "x")))
    s = initialised(open_slave(unzip, "scene"), {"q_hinge_0": 0.0, "dq_hinge_0": 0.0})
    names = ["q_hinge", "q_wrist_qw", "q_wrist_qx", "q_wrist_qy", "q_wrist_qz",
             "q_box_x", "q_box_y", "q_box_z", "q_box_qw", "q_box_qx", "q_box_qy", "q_box_qz"]
    dnames = ["dq_hinge", "dq_wrist_1", "dq_wrist_2", "dq_wrist_3"] + [f"dq_box_{k}" for k in range(1, 7)]
    out_vr = [s.vrs[n] for n in names + dnames]
    m = mujoco.MjModel.from_xml_path(str(mjcf))
    d = mujoco.MjData(m)
    assert (m.nq, m.nv) == (12, 10)
    torque = lambda k: 8.0 * np.sin(0.05 * k)  # noqa: E731  (beyond the motor's 3 × 2 = 6 N·m at times)
    worst, saved, second_half = 0.0, None, []
    for k in range(300):
        if k == 150:
            saved = s.getFMUstate()
        y = np.array(s.getReal(out_vr))
        if k >= 150:
            second_half.append(y)
        worst = max(worst, float(np.abs(y - np.concatenate([d.qpos, d.qvel])).max()))
        s.setReal([s.vrs["qfrc_hinge"]], [torque(k)])
        s.doStep(k * 0.002, 0.002)
        d.ctrl[0] = torque(k) / 2.0
        mujoco.mj_step(m, d)
    assert worst <= TOL, f"max |FMU - Python mujoco| = {worst:.3e}"
    assert d.qpos[7] < 0.1 and d.ncon > 0, "the box fell onto the floor"
    s.setFMUstate(saved)
    for k in range(150, 300):
        assert np.array_equal(np.array(s.getReal(out_vr)), second_half[k - 150]), k
        s.setReal([s.vrs["qfrc_hinge"]], [torque(k)])
        s.doStep(k * 0.002, 0.002)
    s.terminate()
    s.freeInstance()


# --------------------------------------------------------------------------------------------------
# Negative cases
# --------------------------------------------------------------------------------------------------


@pytest.mark.parametrize("mjcf, expected", [
    ("<mujoco><worldbody><body><joint/></worldbody></mujoco>", "MuJoCo could not load"),
    ("<mujoco><worldbody><body><geom size='.1'/></body></worldbody></mujoco>", "no actuator and no hinge or slide joint"),
    ("<mujoco><asset><mesh file='{outside}'/></asset><worldbody><body><joint name='j'/><geom size='.1'/></body>"
     "</worldbody><actuator><motor joint='j'/></actuator></mujoco>", "is an absolute path"),
    ("<mujoco><asset><mesh name='m' file='missing.obj'/></asset><worldbody><body><joint name='j'/>"
     "<geom type='mesh' mesh='m'/></body></worldbody><actuator><motor joint='j'/></actuator></mujoco>", "missing.obj"),
])
def test_packaging_refuses_what_the_fmu_cannot_represent(mujoco_fmu, tmp_path, mjcf, expected):
    (tmp_path / "model").mkdir()
    # MuJoCo finds it by its absolute path; MuJoCo in the FMU would open that path, not the FMU's copy.
    (tmp_path / "outside.obj").write_text(CUBE_OBJ)
    path = tmp_path / "model" / "bad.xml"
    path.write_text(mjcf.replace("{outside}", str(tmp_path / "outside.obj")))
    p = package(path, tmp_path / "bad.fmu", check=False)
    assert p.returncode == 1 and expected in p.stderr, p.stderr
    assert not (tmp_path / "bad.fmu").exists()


def test_packaging_refuses_plant_compat_for_another_arm(three_link, tmp_path):
    p = package(three_link[0], tmp_path / "x.fmu", "--plant-compat", check=False)
    assert p.returncode == 1 and "--plant-compat: expected exactly two hinge joints" in p.stderr, p.stderr


def test_missing_or_broken_model_at_instantiate(mujoco_fmu, tmp_path):
    """fmi2Instantiate returns NULL with the reason (MuJoCo's own text for an invalid model) logged."""
    for case in ("missing", "broken", "edited"):
        unzip = Path(fmpy.extract(str(mujoco_fmu), unzipdir=str(tmp_path / case)))
        model = unzip / "resources" / "model.xml"
        if case == "missing":
            model.unlink()
        elif case == "broken":
            model.write_text(model.read_text().replace("</worldbody>", ""))
        else:  # valid, but not the model the modelDescription.xml describes (its mjcf_sha256, so its GUID)
            model.write_text(model.read_text().replace('mass="12.5"', 'mass="13"'))
        messages = []
        with pytest.raises(Exception, match="Failed to instantiate"):
            open_slave(unzip, case, messages)
        text = " ".join(m for st, _, m in messages if st >= ERROR)
        expected = {"missing": "does not exist", "broken": "MuJoCo could not load", "edited": "GUID"}[case]
        assert expected in text, messages
        if case == "broken":
            assert "XML" in text, text


def test_resource_location_with_escapes(mujoco_fmu, tmp_path):
    """fmuResourceLocation is a file: URI; a folder with a space, a percent sign and a non-ASCII letter
    reaches MuJoCo's loader decoded (fmpy passes it percent-escaped)."""
    unzip = Path(fmpy.extract(str(mujoco_fmu), unzipdir=str(tmp_path / "a folder 100% grün")))
    s = initialised(open_slave(unzip, "escapes"))
    s.doStep(0.0, DT)
    assert s.getReal([s.vrs["q2"]])[0] != 1.0
    s.freeInstance()


def test_other_mujoco_warnings_reach_the_logger_as_warnings(mujoco_fmu, tmp_path):
    """Contacts dropped for lack of arena memory: no error, the step goes on, and MuJoCo's warning reaches
    the host's logger with status fmi2Warning, once per kind and step."""
    boxes = "".join(f'<body pos="{0.25 * i} 0 0.1"><joint name="j{i}" type="slide" axis="0 0 1"/>'
                    '<geom type="box" size=".1 .1 .1"/></body>' for i in range(20))
    mjcf = tmp_path / "boxes.xml"
    mjcf.write_text(f'<mujoco><size memory="40K"/><worldbody><geom type="plane" size="5 5 .1"/>{boxes}'
                    '</worldbody><actuator><motor joint="j0"/></actuator></mujoco>')
    package(mjcf, tmp_path / "boxes.fmu")
    messages = []
    s = initialised(open_slave(Path(fmpy.extract(str(tmp_path / "boxes.fmu"))), "boxes", messages))
    s.doStep(0.0, 0.01)
    warnings = [m for st, cat, m in messages if st == 1 and cat == "logStatusWarning"]
    assert warnings and all("MuJoCo warning (" in w for w in warnings), messages
    assert len(warnings) <= 2
    s.freeInstance()


def expect_error(s: FMU2Slave, messages: list, call, *parts: str) -> None:
    with pytest.raises(FMICallException) as info:
        call()
    assert info.value.status == ERROR
    text = [m for st, _, m in messages if st >= ERROR][-1]
    for p in parts:
        assert p in text, text


def test_step_size_and_inputs_are_checked(unzipped_mujoco, tmp_path, monkeypatch):
    monkeypatch.chdir(tmp_path)
    messages = []
    s = initialised(open_slave(unzipped_mujoco, "checks", messages))
    # A step between grid points is integrated (one mj_step of 0.5 ms after a whole one); a step from
    # another time than the FMU's is refused.
    s.doStep(0.0, 1.5e-3)
    expect_error(s, messages, lambda: s.doStep(1e-3, DT), "does not match this FMU's time 0.0015 s")
    s.reset()
    initialised(s)
    expect_error(s, messages, lambda: s.setReal([s.vrs["tau1"]], [float("nan")]), "tau1")
    s.reset()
    initialised(s)
    # MuJoCo would zero this control and carry on; the FMU stops with MuJoCo's warning.
    s.setReal([s.vrs["tau1"]], [1e12])
    expect_error(s, messages, lambda: s.doStep(0.0, DT), "MuJoCo warning", "CTRL")
    assert not (tmp_path / "MUJOCO_LOG.TXT").exists(), "MuJoCo's log file in the host's working directory"
    # A trial length that is not a whole number of steps away from 0 and a changed timestep are refused.
    s.reset()
    s.setupExperiment(startTime=0.0)
    s.enterInitializationMode()
    s.setReal([s.vrs["step_size"]], [2e-3])
    expect_error(s, messages, lambda: s.exitInitializationMode(), "`step_size` = 0.002", "MJCF's timestep 0.001")
    s.freeInstance()


def test_fmu_state_round_trip_and_tampering(unzipped_mujoco):
    """Serialised state (MuJoCo's integration state + counters) restores the exact continuation; a state of
    the wrong size is refused at fmi2DeSerializeFMUstate."""
    messages = []
    s = initialised(open_slave(unzipped_mujoco, "state", messages))
    x_vr = [s.vrs[n] for n in cosim.STATE]
    for n in range(200):
        s.setReal([s.vrs["tau1"], s.vrs["tau2"]], [100.0, 40.0])
        s.doStep(n * DT, DT)
    blob = s.serializeFMUstate(s.getFMUstate())

    def run():
        out = []
        for n in range(200, 300):
            s.doStep(n * DT, DT)
            out.append(s.getReal(x_vr))
        return np.array(out)

    first = run()
    s.setFMUstate(s.deSerializeFMUstate(blob))
    np.testing.assert_array_equal(run(), first)
    guid, doc = state_bytes.decode(blob)
    text = json.dumps(doc)
    assert "physics" in text
    # Remove one number of MuJoCo's state wherever the glue put it, then try to restore it.
    def drop_one(node):
        if isinstance(node, dict):
            if "physics" in node:
                node["physics"] = node["physics"][:-1]
                return True
            return any(drop_one(v) for v in node.values())
        if isinstance(node, list):
            return any(drop_one(v) for v in node)
        return False

    assert drop_one(doc)
    tampered = state_bytes.encode(guid, doc)
    expect_error(s, messages, lambda: s.setFMUstate(s.deSerializeFMUstate(tampered)), "another model")
    s.freeInstance()


BOXES_SMALL_ARENA = Path(__file__).resolve().parent.parent / "mujoco" / "tests" / "data" / "boxes_small_arena.xml"

FATAL_ERROR_MASTER = r"""
import json, sys
import fmpy
fmu = sys.argv[1]
messages = []

def logger(_env, _name, status, category, message):
    messages.append((status, category.decode(), message.decode()))

out = {}
try:
    fmpy.simulate_fmu(fmu, stop_time=0.01, output_interval=1e-3, logger=logger)
    out["resting"] = "no error"
except Exception as e:
    out["resting"] = f"{type(e).__name__}: {e}"
    out["resting_status"] = getattr(e, "status", None)
lifted = fmpy.simulate_fmu(fmu, stop_time=0.2, output_interval=1e-3, start_values={"q_za_0": 0.5, "q_zb_0": 0.5, "dq_za_0": 0.0, "dq_zb_0": 0.0},
                           logger=logger)
out["lifted"] = [float(lifted["q_za"][0]), float(lifted["q_za"][-1]), len(lifted)]
out["messages"] = messages
print(json.dumps(out))
"""


def test_a_fatal_mujoco_error_is_an_error_and_the_process_lives(mujoco_fmu, tmp_path):
    """Two boxes resting on a plane with `<size memory="4K"/>`: the first mj_step overflows MuJoCo's arena,
    which MuJoCo treats as fatal (mju_error ends the process with its default handler: fmpy's
    simulate_fmu exited with status 1). The FMU's step returns fmi2Error with MuJoCo's text logged, and
    a second instance in the same process (the boxes lifted by 0.5 m, falling freely for 0.2 s, which fits
    into the arena) simulates. In a subprocess, so that a regression ending the process fails this test
    instead of ending pytest."""
    fmu = tmp_path / "boxes.fmu"
    package(BOXES_SMALL_ARENA, fmu)
    p = subprocess.run([sys.executable, "-c", FATAL_ERROR_MASTER, str(fmu)], capture_output=True, text=True, cwd=tmp_path)
    assert p.returncode == 0, f"the master process ended with status {p.returncode}:\n{p.stdout}\n{p.stderr}"
    out = json.loads(p.stdout.strip().splitlines()[-1])
    assert out["resting"].startswith("FMICallException") and "fmi2DoStep" in out["resting"], out["resting"]
    assert out["resting_status"] == ERROR
    errors = [m for st, cat, m in out["messages"] if st >= ERROR and cat == "logStatusError"]
    assert any("MuJoCo raised a fatal error in mj_step" in m and "mj_stackAlloc: out of memory" in m for m in errors), errors
    q0, q_end, samples = out["lifted"]
    # Free fall from 0.5 m: 0.5 g t² = 0.196 m after 0.2 s (the integrator's error is far below 1 mm).
    assert q0 == 0.5 and samples == 201 and abs(q_end - (0.5 - 0.5 * 9.81 * 0.2 ** 2)) < 1e-3, out["lifted"]
