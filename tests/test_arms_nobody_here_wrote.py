"""Arms nobody here wrote, as they are published (tests/requirements-nodeps.txt, installed without their
dependencies): gymnasium 1.4.0's Pusher (`pusher_v5.xml`: a 7-joint arm with motors limited to ±2 N·m, a
table, an object and a goal on slide joints nothing actuates, Euler at 10 ms, no gravity), the Franka Panda
of gymnasium-robotics 1.4.2 in its kitchen (`kitchen_franka/kitchen_assets/kitchen_env_model.xml`: 7 arm
joints and 2 finger slides driven by `position` servos with `forcerange`, STL meshes, a kettle on a free
joint, doors, knobs and a microwave on passive joints), and dm-control's Kinova Jaco (no actuator, no limit).

`arm-experiment --trials 3` on each, on its defaults: the controlled joints are the arm's (its actuated
hinge and slide joints), the torque limits are the MJCF's (computed here with Python mujoco from the
published fields), every method runs its 3 trials (or is reported as diverged, with the exit status 2),
no sample's applied torque lies beyond its limit (from the trajectories), the contacts the arm makes are
reported. The arm starts at its MJCF's first keyframe (the Franka's home pose), the default reference
swings about it, and its swing is halved before the run while a kinematic pass finds it running the arm
into its scene (the Pusher's wrist into the table). The defaults are sized to each arm (gains, pulse, and
the default reference's swing cut to half the torque limits); the worst joint's last-trial max|e| per arm and method is printed (`-s`) beside the
computed-torque PD reference point, and asserted below GOAL for every method.
The controller and MuJoCo plant FMUs of each arm in fmpy equal `arm-experiment` to 1e-12 rad, every method:
the controller FMU packaged on its sized start values (`--method`, and `--config configs/<method>.toml`) and
the plant FMU on its defaults (which start where `arm-experiment` starts each trial) the sized run; on the
Pusher, both packaged with `--no-sizing`, the `--no-sizing` run.
"""

from __future__ import annotations

import csv
import importlib.util
import math
import re
import subprocess
from pathlib import Path

import mujoco
import numpy as np
import pytest

from conftest import package_mujoco_fmu
from test_arm_controller_fmu import METHODS, master_loop, packaged_pair

TRIALS = 3
#: The issue's goal for the worst joint's last-trial max|e| on the defaults [rad].
GOAL = 0.05
#: FMU loop vs `arm-experiment`: the same controller and the same mj_step sequence through the same
#: actuators (measured: 0).
NATIVE_TOLERANCE = 1e-12
#: Every method's last trial is below GOAL on each arm's sized defaults (measured: Pusher 3.6e-4 –
#: 6.6e-4 rad, Jaco 8.6e-5 – 8.6e-3 rad, Franka 2.4e-3 – 4.8e-3 rad). The Franka starts at its keyframe and its
#: swing meets nothing; its joints' damping (10 N·m·s/rad on wrists of 2e-3 kg·m², 100 on the others) dominates
#: their inertia within its 2 ms step, which the nominal model's discrete-time inverse dynamics accounts for
#: (M + h D, as MuJoCo's Euler step solves it), and the sizing raises k c by each joint's uncovered model error
#: against the paper's (to π/(10 dt), c to the sample rate's gain), which brings every method below GOAL. The
#: reference point (a PD, not sized by the rule) 0.024.


def package_file(package: str, *parts: str) -> Path:
    spec = importlib.util.find_spec(package)  # locates the package without importing it (nor its deps)
    if spec is None or not spec.submodule_search_locations:
        pytest.fail(f"{package} is not installed in the test venv: `make venv` installs tests/requirements-nodeps.txt")
    path = Path(list(spec.submodule_search_locations)[0]).joinpath(*parts)
    assert path.is_file(), path
    return path


ARMS = {
    "pusher": ("gymnasium", "envs", "mujoco", "assets", "pusher_v5.xml"),
    "franka_kitchen": ("gymnasium_robotics", "envs", "assets", "kitchen_franka", "kitchen_assets", "kitchen_env_model.xml"),
    "jaco": ("dm_control", "third_party", "kinova", "jaco_arm.xml"),
}
#: The arm's joints, as the MJCFs name them (MuJoCo's order).
ARM_JOINTS = {
    "pusher": ["r_shoulder_pan_joint", "r_shoulder_lift_joint", "r_upper_arm_roll_joint", "r_elbow_flex_joint",
               "r_forearm_roll_joint", "r_wrist_flex_joint", "r_wrist_roll_joint"],
    "franka_kitchen": [f"robot:panda0_joint{i}" for i in range(1, 8)] + ["robot:panda0_finger_joint1", "robot:panda0_finger_joint2"],
    "jaco": [f"joint_{i}" for i in range(1, 7)],
}


def mjcf_limits(path: Path, joints: list[str]) -> dict[str, float | None]:
    """Each joint's torque limit from the published fields, independently of the Rust code: the first
    actuator on the joint, ctrlrange × gear (motors only: a servo's ctrlrange is a setpoint range),
    forcerange × gear, the joint's actuatorfrcrange; the tightest symmetric bound that applies."""
    m = mujoco.MjModel.from_xml_path(str(path))
    out = {}
    for name in joints:
        j = m.joint(name).id
        bounds = []
        if m.jnt_actfrclimited[j]:
            lo, hi = m.jnt_actfrcrange[j]
            bounds.append(min(-lo, hi))
        acts = [a for a in range(m.nu) if m.actuator_trntype[a] == mujoco.mjtTrn.mjTRN_JOINT and m.actuator_trnid[a][0] == j]
        if acts:
            a = acts[0]
            gear = abs(m.actuator_gear[a][0])
            servo = m.actuator_biastype[a] != mujoco.mjtBias.mjBIAS_NONE
            if m.actuator_ctrllimited[a] and not servo:
                lo, hi = m.actuator_ctrlrange[a] * gear * m.actuator_gainprm[a][0]
                bounds.append(min(-lo, hi))
            if m.actuator_forcelimited[a]:
                lo, hi = m.actuator_forcerange[a] * gear
                bounds.append(min(-lo, hi))
        out[name] = min(bounds) if bounds else None
    return out


def run_on_defaults(arm_experiment, tmp_path_factory, arms: dict[str, tuple[Path, list[str]]]) -> dict[str, dict]:
    """`arm-experiment --mjcf <arm> --trials 3` on its defaults, per arm (its MJCF and controlled joints):
    exit status, stdout, tables.md, max|e| [method][trial, joint] from metrics.csv, and the trajectories'
    applied torque per method."""
    results = {}
    for arm, (mjcf, joints) in arms.items():
        out = tmp_path_factory.mktemp(arm)
        p = subprocess.run([str(arm_experiment), "--mjcf", str(mjcf), "--trials", str(TRIALS), "--no-figures",
                            "--out", str(out)], capture_output=True, text=True)
        assert p.returncode in (0, 2), p.stderr
        max_e = {m: np.full((TRIALS, len(joints)), np.nan) for m in METHODS}
        with open(out / "metrics.csv", newline="") as f:
            for r in csv.DictReader(f):
                max_e[r["method"]][int(r["trial"]) - 1, joints.index(r["joint"])] = float(r["max_abs_e"])
        u = {}
        for m in METHODS:
            path = out / "trajectories" / f"{m}.csv"
            if path.exists():
                with open(path, newline="") as f:
                    u[m] = np.array([[float(r[f"u_{j}"]) for j in joints] for r in csv.DictReader(f)])
        point = re.search(r"reference point \(computed-torque PD.*?\): worst joint's max\|e\| in the last trial finished (\S+) rad", p.stdout)
        results[arm] = dict(mjcf=mjcf, out=out, joints=joints, status=p.returncode, stdout=p.stdout, stderr=p.stderr,
                            tables=(out / "tables.md").read_text(), max_e=max_e, u=u,
                            reference_point=float(point.group(1)) if point else float("nan"))
    return results


@pytest.fixture(scope="module")
def experiments(arm_experiment, tmp_path_factory) -> dict[str, dict]:
    """The three arms on their defaults (`run_on_defaults`)."""
    return run_on_defaults(arm_experiment, tmp_path_factory,
                           {arm: (package_file(*parts), ARM_JOINTS[arm]) for arm, parts in ARMS.items()})


@pytest.fixture(scope="module")
def unsized_pusher(arm_experiment, tmp_path_factory) -> dict[str, np.ndarray]:
    """`arm-experiment --no-sizing` on the Pusher: per method, max|e| [trial, joint], what the FMU pair on its
    defaults must equal."""
    out = tmp_path_factory.mktemp("pusher-unsized")
    p = subprocess.run([str(arm_experiment), "--mjcf", str(package_file(*ARMS["pusher"])), "--no-sizing", "--trials", str(TRIALS),
                        "--no-figures", "--no-trajectories", "--out", str(out)], capture_output=True, text=True)
    assert p.returncode in (0, 2), p.stderr
    joints = ARM_JOINTS["pusher"]
    max_e = {m: np.full((TRIALS, len(joints)), np.nan) for m in METHODS}
    with open(out / "metrics.csv", newline="") as f:
        for r in csv.DictReader(f):
            max_e[r["method"]][int(r["trial"]) - 1, joints.index(r["joint"])] = float(r["max_abs_e"])
    return max_e


def diverged(tables: str) -> list[str]:
    section = tables.split("## Divergence", 1)[1].split("\n## ", 1)[0]
    return re.findall(r"^- \*\*(\w+)\*\*: diverged in trial", section, flags=re.M)


@pytest.mark.parametrize("arm", ARMS)
def test_the_controlled_joints_are_the_arms(experiments, arm):
    """The controlled joints are the arm's actuated joints; the scene's (the Pusher's object and goal
    slides, the kitchen's doors, knobs and kettle) are not."""
    r = experiments[arm]
    assert f"Joints: {', '.join(ARM_JOINTS[arm])}." in r["tables"], r["tables"][:2000]
    assert f"({len(ARM_JOINTS[arm])} joints: {', '.join(ARM_JOINTS[arm])})" in r["stdout"], r["stdout"]


def assert_limits_tabled(tables: str, expected: dict[str, float | None]) -> dict[str, list[str]]:
    """tables.md's joint table gives each joint the `expected` limit ("none" where there is none); its rows
    by joint name."""
    rows = {row[0]: row for row in ([c.strip() for c in line.strip().strip("|").split("|")]
                                    for line in tables.splitlines() if line.startswith("| ") and line.count("|") == 5)}
    for j, limit in expected.items():
        cell = rows[j][3]
        if limit is None:
            assert cell == "none", (j, cell)
        else:
            assert float(cell.split()[0]) == limit, (j, cell, limit)
    return rows


@pytest.mark.parametrize("arm", ARMS)
def test_the_torque_limits_are_the_mjcfs(experiments, arm):
    """tables.md's joint table gives, per joint, the limit computed here from the MJCF ("none" for the Jaco)."""
    r = experiments[arm]
    expected = mjcf_limits(r["mjcf"], ARM_JOINTS[arm])
    rows = assert_limits_tabled(r["tables"], expected)
    if arm == "franka_kitchen":
        assert "a position servo switched off for torque control" in rows[ARM_JOINTS[arm][0]][2]
    print(f"{arm}: limits {expected}")


@pytest.mark.parametrize("arm", ARMS)
def test_every_method_runs_within_the_limits(experiments, arm):
    """Every method finishes its 3 trials or is reported as diverged (and then the exit status is 2); no
    sample's applied torque (the trajectories' u_<j>) lies beyond its joint's limit (the saturation is a
    clamp: exactly at the limit at most, no tolerance)."""
    r = experiments[arm]
    gone = diverged(r["tables"])
    assert (r["status"] == 2) == bool(gone), (r["status"], gone, r["stderr"])
    limits = mjcf_limits(r["mjcf"], ARM_JOINTS[arm])
    bound = np.array([np.inf if v is None else v for v in limits.values()])
    for m in METHODS:
        if m in gone:
            continue
        assert m in r["u"], m
        assert r["u"][m].shape[0] == TRIALS * round(5.0 / mujoco.MjModel.from_xml_path(str(r["mjcf"])).opt.timestep), m
        peak = np.abs(r["u"][m]).max(axis=0)
        assert np.all(peak <= bound), (m, peak, bound)
        assert np.all(np.isfinite(r["max_e"][m])), m


@pytest.mark.parametrize("arm", ARMS)
def test_contacts_are_reported(experiments, arm):
    """tables.md has the contacts section. The default reference is kept out of the scene before the run
    (a kinematic pass along it): the Pusher's full swing takes its wrist into the table, so its swing is
    halved and said so on the terminal; the Franka starts at its keyframe, away from the kitchen, and its
    swing meets nothing; the Jaco meets nothing. So the reference point, which follows the reference
    closest, touches nothing on any of them."""
    r = experiments[arm]
    section = r["tables"].split("## Contacts of the arm with itself or its scene", 1)[1].split("\n## ", 1)[0]
    print(f"{arm}: contacts\n{section.strip()}")
    swing = "the default reference's swing met the scene (`world` against `r_wrist_roll_link`, kinematic pass): every joint's amplitude scaled by 0.5"
    assert (swing in r["stdout"]) == (arm == "pusher"), r["stdout"][:3000]
    assert "warning: the default reference runs the arm into its scene" not in r["stdout"]
    if arm == "jaco":
        assert "None in any trial." in section
    point = section.split("reference point", 1)[1] if "reference point" in section else ""
    assert "mj_steps in contact" not in point, section


def test_the_franka_starts_at_its_keyframe(experiments):
    """The kitchen's MJCF has one (unnamed) keyframe, the Panda's home pose: the run says it starts there
    (`#0`), and the reference's centre (tables.md's configs) is the keyframe's joint values, within
    each joint's range."""
    r = experiments["franka_kitchen"]
    assert "rest pose: the MJCF's keyframe `#0`" in r["stdout"], r["stdout"][:2000]
    m = mujoco.MjModel.from_xml_path(str(r["mjcf"]))
    key = m.key_qpos[0]
    import tomllib
    config = tomllib.loads((r["out"] / "configs" / "ismc.toml").read_text())
    for i, name in enumerate(ARM_JOINTS["franka_kitchen"]):
        j = m.joint(name).id
        lo, hi = m.jnt_range[j]
        joint = config["controller"]["reference"]["joints"][i]
        assert joint["offset"] == key[m.jnt_qposadr[j]], (name, joint, key[m.jnt_qposadr[j]])
        assert lo <= joint["offset"] - joint["amplitude"] and joint["offset"] + joint["amplitude"] <= hi, (name, joint)


def test_the_table_of_errors(experiments):
    """The worst joint's last-trial max|e| [rad] and peak |u| / limit per arm and method, printed for the
    report beside the reference point; every method's below GOAL (a method without a finished trial
    misses it)."""
    lines = [f"{'arm':16} {'method':8} {'last max|e|':>12} {'peak |u|/limit':>15} status"]
    misses = []
    for arm, r in experiments.items():
        gone = diverged(r["tables"])
        limits = mjcf_limits(r["mjcf"], ARM_JOINTS[arm])
        bound = np.array([np.inf if v is None else v for v in limits.values()])
        for m in METHODS:
            finished = r["max_e"][m][~np.isnan(r["max_e"][m]).any(axis=1)]
            last = finished[-1].max() if len(finished) else float("nan")
            ratio = (np.abs(r["u"][m]).max(axis=0) / bound).max() if m in r["u"] and np.isfinite(bound).any() else None
            cell = "no limit" if ratio is None else f"{ratio:.3f}"
            lines.append(f"{arm:16} {m:8} {last:12.3e} {cell:>15} {'diverged' if m in gone else 'ok'}")
            if not last < GOAL:
                misses.append((arm, m, last))
        lines.append(f"{arm:16} {'ct-pd':8} {r['reference_point']:12.3e} {'':>15} reference point")
    print("\n" + "\n".join(lines))
    assert not misses, misses


def assert_learning_no_worse(experiments, arm: str) -> None:
    """ismc, rism, fismsc and rfismsc: the last trial's worst max|e| no worse than the first's (strict, no
    tolerance: the error the learning acts on repeats from trial to trial, so it must not grow), printed."""
    for m in ["ismc", "rism", "fismsc", "rfismsc"]:
        worst = experiments[arm]["max_e"][m].max(axis=1)
        print(f"{arm} {m}: worst max|e| per trial {worst}")
        assert worst[-1] <= worst[0], (arm, m, worst)


@pytest.mark.parametrize("arm", ["pusher", "franka_kitchen", "jaco"])
def test_learning_does_not_make_it_worse(experiments, arm):
    """The learning makes no arm worse (`assert_learning_no_worse`)."""
    assert_learning_no_worse(experiments, arm)


@pytest.fixture(scope="module")
def pusher_pair(mujoco_fmu, tmp_path_factory) -> dict[str, Path]:
    """The Pusher's controller FMU on the library's defaults and its plant FMU on the unsized reference
    (both `--no-sizing`)."""
    return packaged_pair(package_file(*ARMS["pusher"]), tmp_path_factory.mktemp("pusher"), "--no-sizing")


#: Per arm, the methods whose controller and plant FMUs are also packaged `--config configs/<method>.toml`
#: (besides the controller's `--method` with the default plant, which every method is) for the sized pair
#: test. Measured on this 2-core machine at load 3-4: a Franka pair takes 2.7 s to package (its 14 MB of
#: meshes, the sizing) and 1.1 s to run, about 7 s per method with both legs, 43 s for all six (31 s as
#: chosen here); the Jaco's 1.0 s and the Pusher's 1.0 s per method with both legs. So the Franka's
#: `--config` leg, the same TOML reading the other two arms test for every method, runs for two methods
#: only: fism, whose switching is sized by rules of its own, and rfismsc, which has every term.
CONFIG_LEG = {"pusher": METHODS, "jaco": METHODS, "franka_kitchen": ("fism", "rfismsc")}


@pytest.fixture(scope="module")
def sized_plants(mujoco_fmu, tmp_path_factory) -> dict[str, dict[str, Path]]:
    """Per arm, the MuJoCo plant FMU packaged on its defaults (it starts where `arm-experiment` starts on
    its defaults), extracted: one for every method (the sized default reference is the same for all)."""
    import fmpy

    plants = {}
    for arm, parts in ARMS.items():
        d = tmp_path_factory.mktemp(f"{arm}-plant")
        path = d / "plant.fmu"
        package_mujoco_fmu(package_file(*parts), path)
        plants[arm] = {"plant": path, "plant_dir": Path(fmpy.extract(str(path), unzipdir=str(d / "p")))}
    return plants


def sized_loop(pair: dict[str, Path], arm: str, config: dict, dt: float, n: int) -> np.ndarray:
    """The controller FMU `pair` on its start values (sized, or from a configs/<method>.toml) against the
    plant FMU on its start values in fmpy, the master applying only the sized pulse per joint (`config`'s
    `disturbance_per_joint`). The two FMUs' start values are checked first: the controller's reference is
    `config`'s, and the plant starts where `arm-experiment` starts each trial (on the reference at t = 0,
    the scene at its keyframe at rest, restarting after the trial length). max|e| [trial, joint]."""
    import fmpy

    ctrl = {v.name: v for v in fmpy.read_model_description(str(pair["controller"])).modelVariables}
    plant = {v.name: v for v in fmpy.read_model_description(str(pair["plant"])).modelVariables}
    joints = ARM_JOINTS[arm]
    reference = config["controller"]["reference"]["joints"]
    for j, r in zip(joints, reference):
        assert float(ctrl[f"amplitude_{j}"].start) == r["amplitude"] and float(ctrl[f"offset_{j}"].start) == r["offset"], j
        # The same floats as the library's reference at t = 0 (its offset + A sin φ, A ω cos φ).
        q0, dq0 = r["offset"] + r["amplitude"] * math.sin(r["phase"]), r["amplitude"] * r["omega"] * math.cos(r["phase"])
        assert (float(plant[f"q_{j}_0"].start), float(plant[f"dq_{j}_0"].start)) == (q0, dq0), j
    m = mujoco.MjModel.from_xml_path(str(package_file(*ARMS[arm])))
    for k in range(m.njnt):
        name = m.joint(k).name
        if name not in joints and m.jnt_type[k] in (mujoco.mjtJoint.mjJNT_HINGE, mujoco.mjtJoint.mjJNT_SLIDE):
            rest = float(m.key_qpos[0][m.jnt_qposadr[k]]) if m.nkey else float(m.qpos0[m.jnt_qposadr[k]])
            assert (float(plant[f"q_{name}_0"].start), float(plant[f"dq_{name}_0"].start)) == (rest, 0.0), name
    assert float(plant["trial_length"].start) == config["controller"]["trial_length"] == n * dt
    e = master_loop(pair, None, joints, dt, n, TRIALS, {}, amplitudes=config["disturbance_per_joint"])
    return np.abs(e).max(axis=1)


@pytest.mark.parametrize("arm, method", [(arm, m) for arm in ARMS for m in METHODS])
def test_sized_fmu_pair_equals_arm_experiment(experiments, sized_plants, tmp_path, arm, method):
    """On each arm, every method: the controller FMU packaged on its defaults (start values sized to the arm
    for `--method`, as `arm-experiment` sizes them) with the arm's plant FMU on its defaults and, for the
    methods of CONFIG_LEG, both FMUs packaged from the `configs/<method>.toml` the sized run wrote
    (`--config`): per trial and joint the same max|e| as the sized `arm-experiment` run, to NATIVE_TOLERANCE
    (measured: 0)."""
    import tomllib

    import fmpy

    from test_arm_controller_fmu import package_controller

    r = experiments[arm]
    toml = r["out"] / "configs" / f"{method}.toml"
    config = tomllib.loads(toml.read_text())
    dt = mujoco.MjModel.from_xml_path(str(r["mjcf"])).opt.timestep
    n = round(config["controller"]["trial_length"] / dt)
    legs = [("--method", method)] + ([("--config", str(toml))] if method in CONFIG_LEG[arm] else [])
    for options in legs:
        d = tmp_path / options[0].strip("-")
        if options[0] == "--config":
            # Both FMUs from the file: the plant packager's `--config` starts it on the file's reference.
            pair = packaged_pair(r["mjcf"], d, *options)
        else:
            package_controller(r["mjcf"], d / "controller.fmu", *options)
            pair = {"controller": d / "controller.fmu", **sized_plants[arm],
                    "controller_dir": Path(fmpy.extract(str(d / "controller.fmu"), unzipdir=str(d / "c")))}
        fmu = sized_loop(pair, arm, config, dt, n)
        difference = float(np.max(np.abs(fmu - r["max_e"][method])))
        print(f"{arm} {method} {options[0]}: sized FMU loop vs arm-experiment, max |Δ max|e|| = {difference:.3e} rad")
        np.testing.assert_allclose(fmu, r["max_e"][method], rtol=0, atol=NATIVE_TOLERANCE, err_msg=f"{arm} {method} {options}")


@pytest.mark.parametrize("arm", ARMS)
def test_the_pair_on_its_defaults_is_arm_experiment_but_for_the_pulse(experiments, arm_experiment, tmp_path, arm):
    """Packaged on their defaults and run in fmpy's container FMU (conftest's builder: only the connections,
    q, q̇ → controller, tau_<j> → qfrc_<j>) by `simulate_fmu` with nothing set but the stop time, the two FMUs
    are `arm-experiment`'s sized run of the method with its pulse left out: per trial and joint the same
    max|e| as `arm-experiment --config configs/rfismsc.toml` with `disturbance_per_joint` zeroed, to
    NATIVE_TOLERANCE (measured: 0). The plant starts and restarts where that run does; the pulse, which the
    sizing takes into account (the Franka's gains differ with and without it) but neither FMU applies, is the
    master's to add (see `test_sized_fmu_pair_equals_arm_experiment`)."""
    import fmpy

    from conftest import fmpy_container

    method = "rfismsc"
    r = experiments[arm]
    joints = ARM_JOINTS[arm]
    text = (r["out"] / "configs" / f"{method}.toml").read_text()
    no_pulse = re.sub(r"^disturbance_per_joint = \[.*\]$", f"disturbance_per_joint = {[0.0] * len(joints)}", text, flags=re.M)
    assert no_pulse != text
    (tmp_path / "no_pulse.toml").write_text(no_pulse)
    p = subprocess.run([str(arm_experiment), "--config", str(tmp_path / "no_pulse.toml"), "--trials", str(TRIALS),
                        "--no-figures", "--no-trajectories", "--out", str(tmp_path / "native")], capture_output=True, text=True)
    assert p.returncode == 0, p.stderr
    native = np.full((TRIALS, len(joints)), np.nan)
    with open(tmp_path / "native" / "metrics.csv", newline="") as f:
        for row in csv.DictReader(f):
            native[int(row["trial"]) - 1, joints.index(row["joint"])] = float(row["max_abs_e"])
    pair = packaged_pair(r["mjcf"], tmp_path, "--method", method)
    dt = mujoco.MjModel.from_xml_path(str(r["mjcf"])).opt.timestep
    n = round(5.0 / dt)
    loop = fmpy_container(tmp_path / "loop.fmu", pair["controller"], pair["plant"], TRIALS * n * dt,
                          measured=[(f"{k}_{j}", f"{k}_{j}") for k in ("q", "dq") for j in joints],
                          torques=[(f"tau_{j}", f"qfrc_{j}") for j in joints],
                          outputs=[("controller", f"e_{j}") for j in joints], step=dt)
    out = fmpy.simulate_fmu(str(loop), stop_time=TRIALS * n * dt, output_interval=dt, output=[f"e_{j}" for j in joints])
    e = np.array([out[f"e_{j}"] for j in joints]).T[: TRIALS * n].reshape(TRIALS, n, len(joints))
    fmu = np.abs(e).max(axis=1)
    print(f"{arm} {method}: the pair on its defaults in a container vs arm-experiment without the pulse, "
          f"max |Δ max|e|| = {float(np.max(np.abs(fmu - native))):.3e} rad")
    np.testing.assert_allclose(fmu, native, rtol=0, atol=NATIVE_TOLERANCE)


def test_pusher_fmu_pair_equals_arm_experiment(pusher_pair, unsized_pusher):
    """The Pusher's controller and plant FMUs on their defaults in fmpy (the plant's motors fed through
    qfrc_<j>, the object and goal left alone, the controller's tau_max_<j> = 2 N·m from the MJCF): per
    method, trial and joint the same max|e| as `arm-experiment --no-sizing`, to NATIVE_TOLERANCE."""
    import fmpy

    ctrl = {v.name: v for v in fmpy.read_model_description(str(pusher_pair["controller"])).modelVariables}
    plant = {v.name: v for v in fmpy.read_model_description(str(pusher_pair["plant"])).modelVariables}
    joints = ARM_JOINTS["pusher"]
    assert all(float(ctrl[f"tau_max_{j}"].start) == 2.0 for j in joints)
    assert "through actuator" in plant[f"qfrc_{joints[0]}"].description
    assert float(plant["q_obj_slidex_0"].start) == 0.0 and float(plant["dq_obj_slidex_0"].start) == 0.0
    dt = 0.01
    n = round(5.0 / dt)
    assert float(plant["trial_length"].start) == n * dt, "the plant restarts every trial as arm-experiment's"
    for m in METHODS:
        e = master_loop(pusher_pair, m, joints, dt, n, TRIALS, {})
        fmu = np.abs(e).max(axis=1)
        difference = float(np.max(np.abs(fmu - unsized_pusher[m])))
        print(f"pusher {m}: FMU loop vs arm-experiment, max |Δ max|e|| = {difference:.3e} rad")
        np.testing.assert_allclose(fmu, unsized_pusher[m], rtol=0, atol=NATIVE_TOLERANCE, err_msg=m)


def test_the_controller_fmu_controls_the_joints_named(mujoco_fmu, tmp_path):
    """`package-mujoco-fmu --controller --joints a,b`: the controller FMU drives those joints (in that order)
    and no other; a name that is not a hinge or slide joint of the MJCF is refused, naming it."""
    from fmpy import read_model_description

    from test_arm_controller_fmu import package_controller

    pusher = package_file(*ARMS["pusher"])
    named = ["r_elbow_flex_joint", "r_shoulder_pan_joint"]
    package_controller(pusher, tmp_path / "two.fmu", "--joints", ",".join(named))
    v = {x.name: x for x in read_model_description(str(tmp_path / "two.fmu")).modelVariables}
    assert [n for n, x in v.items() if x.causality == "input" and n.startswith("q_")] == [f"q_{j}" for j in named]
    assert [float(v[f"tau_max_{j}"].start) for j in named] == [2.0, 2.0]
    r = package_controller(pusher, tmp_path / "bad.fmu", "--joints", "obj_slidex,goal", check=False)
    assert r.returncode != 0 and "`goal` is not a joint of the model" in r.stderr, r.stderr


def test_the_franka_with_its_model_exact(arm_experiment, tmp_path):
    """With the nominal model exact (`--model-scale 1`) on the Franka, every method and the reference point
    track to 5.5e-5 – 3.3e-4 rad (measured), on the same keyframe, reference and limits: what is left at the
    0.8 model is the model error, not the arm, its scene or the sample rate. (With continuous-time inverse
    dynamics as the nominal model, M a + b, which delivers 1/(1 + h D/M) of the commanded acceleration on
    these damped joints: 2.1e-3 – 4.9e-3 rad.)"""
    mjcf = package_file(*ARMS["franka_kitchen"])
    p = subprocess.run([str(arm_experiment), "--mjcf", str(mjcf), "--trials", "3", "--model-scale", "1",
                        "--no-figures", "--no-trajectories", "--out", str(tmp_path)],
                       capture_output=True, text=True)
    assert p.returncode == 0, p.stderr
    last = dict(re.findall(r"^  (\w+): worst joint's max\|e\| in the last trial finished (\S+) rad", p.stdout, flags=re.M))
    point = re.search(r"reference point \(computed-torque PD.*?\): worst joint's max\|e\| in the last trial finished (\S+) rad", p.stdout)
    print(f"franka, model scale 1: {last}, reference point {point.group(1) if point else None}")
    assert set(last) == set(METHODS), p.stdout
    assert all(float(v) < GOAL for v in last.values()), last
    assert point and float(point.group(1)) < GOAL, p.stdout
