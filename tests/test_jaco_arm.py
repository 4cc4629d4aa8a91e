"""DeepMind's Kinova Jaco MJCF (dm_control/third_party/kinova/jaco_arm.xml of the pinned dm-control wheel,
tests/requirements-nodeps.txt) as it is published: STL meshes, an <include>, default classes, armature,
frictionloss, two joints limited away from 0 (qpos0 = 0 lies outside joint_2's [0.82, 5.46] and joint_3's
[0.33, 5.95]), MuJoCo's default 2 ms timestep, and no actuator. Both FMUs package it, and on their defaults
(each joint's sine fitted to its range, the plant starting on it, the controller sampling at the timestep)
the pair runs it in fmpy: 3 trials of every method, the master setting nothing (the plant restarts after its
start value of trial_length, the reference's) and applying the disturbance pulse of `arm-experiment`'s default configuration (5 N·m at 3 s on every joint).
The errors are small and shrink where the paper's claim (c) says they do, and `arm-experiment` on the
same file gives the same per-trial, per-joint max|e|.

Full 5 s trials (2500 samples each: the pulse at 3 s is inside, and `arm-experiment` has no trial-length
flag); 6 methods × 3 trials take about 5 s in fmpy on this machine.
"""

from __future__ import annotations

import csv
import importlib.util
import subprocess
from pathlib import Path

import fmpy
import numpy as np
import pytest

from test_arm_controller_fmu import METHODS, master_loop, packaged_pair

JOINTS = [f"joint_{i}" for i in range(1, 7)]
LIMITED = {"joint_2": (0.820305, 5.462881), "joint_3": (0.331613, 5.951573)}
DT = 0.002
N = 2500
TRIALS = 3
TRIAL = N * DT
#: The methods whose error falls at every trial (claim (c)); fism and rfism sit at their chattering floor
#: (SPEC §4: their D^(1-β) sign(s) flips every sample), measured 8.5e-3 → 8.6e-3 and 7.3e-3 → 7.1e-3 rad.
LEARNING = ("ismc", "rism", "fismsc", "rfismsc")
#: Largest per-trial max|e| of the worst joint [rad]: measured ≤ 7.9e-4 (ismc, trial 1) for the four, ≤ 8.6e-3
#: (fism) for the chattering pair; twice that, so a lost margin of the defaults (a joint pushed into its
#: limit, a reference off the plant's start) fails.
BOUND = {"ismc": 1.6e-3, "rism": 1.6e-3, "fismsc": 1.6e-3, "rfismsc": 1.6e-3, "fism": 1.7e-2, "rfism": 1.7e-2}
#: FMU loop vs `arm-experiment`: the same controller and the same mj_step sequence (measured: 0).
NATIVE_TOLERANCE = 1e-12


@pytest.fixture(scope="module")
def jaco_mjcf() -> Path:
    spec = importlib.util.find_spec("dm_control")  # locates the package without importing it (nor its deps)
    if spec is None or not spec.submodule_search_locations:
        pytest.fail("dm-control is not installed in the test venv: `make venv` installs tests/requirements-nodeps.txt")
    path = Path(list(spec.submodule_search_locations)[0]) / "third_party" / "kinova" / "jaco_arm.xml"
    assert path.is_file(), path
    return path


@pytest.fixture(scope="module")
def jaco(mujoco_fmu, jaco_mjcf, tmp_path_factory) -> dict[str, Path]:
    """The Jaco's controller and MuJoCo plant FMUs, packaged from the wheel's file as it is, extracted; the
    controller on the library's gains (`--no-sizing`), which every method shares, as `arm-experiment
    --no-sizing` runs them below (a sized controller FMU is sized for one method: the sized pairs are
    compared per method in test_arms_nobody_here_wrote.py)."""
    return packaged_pair(jaco_mjcf, tmp_path_factory.mktemp("jaco"), "--no-sizing")


@pytest.fixture(scope="module")
def runs(jaco) -> dict[str, np.ndarray]:
    """Per method, the FMU loop's max|e| per trial and joint, [trial, joint]: the FMUs on their defaults (the
    plant restarting after its start value of trial_length, the reference's), the master only applying the
    pulse."""
    plant = {v.name: v for v in fmpy.read_model_description(str(jaco["plant"])).modelVariables}
    assert float(plant["trial_length"].start) == TRIAL
    return {m: np.abs(master_loop(jaco, m, JOINTS, DT, N, TRIALS, {})).max(axis=1) for m in METHODS}


@pytest.fixture(scope="module")
def native(arm_experiment, jaco_mjcf, tmp_path_factory) -> dict[str, np.ndarray]:
    """`arm-experiment --mjcf <jaco> --trials 3` on its defaults: per method, max|e| [trial, joint] from
    metrics.csv (shortest round-trip floats, so `float` gives the exact f64)."""
    out = tmp_path_factory.mktemp("jaco_native")
    subprocess.run([str(arm_experiment), "--mjcf", str(jaco_mjcf), "--no-sizing", "--trials", str(TRIALS), "--no-figures",
                    "--no-trajectories", "--out", str(out)], check=True, capture_output=True, text=True)
    table = {m: np.full((TRIALS, len(JOINTS)), np.nan) for m in METHODS}
    with open(out / "metrics.csv", newline="") as f:
        for r in csv.DictReader(f):
            table[r["method"]][int(r["trial"]) - 1, JOINTS.index(r["joint"])] = float(r["max_abs_e"])
    assert "at dt = 0.002 s" in (out / "tables.md").read_text()
    return table


def test_both_fmus_package_it_with_defaults_that_fit(jaco):
    """No actuator: the plant's inputs are the joints' qfrc only. The controller samples at the MJCF's 2 ms;
    each limited joint's reference swings about the middle of its range (qpos0 = 0 lies outside), the
    unlimited ones about qpos0 = 0; the plant starts on the reference."""
    plant = {v.name: v for v in fmpy.read_model_description(str(jaco["plant"])).modelVariables}
    ctrl = {v.name: v for v in fmpy.read_model_description(str(jaco["controller"])).modelVariables}
    assert [n for n, v in plant.items() if v.causality == "input"] == [f"qfrc_{j}" for j in JOINTS]
    assert float(ctrl["sample_time"].start) == DT and float(plant["step_size"].start) == DT
    for md in (jaco["plant"], jaco["controller"]):
        assert float(fmpy.read_model_description(str(md)).defaultExperiment.stepSize) == DT
    for j in JOINTS:
        lo, hi = LIMITED.get(j, (-np.inf, np.inf))
        a, w, offset = (float(ctrl[f"{p}_{j}"].start) for p in ("amplitude", "omega", "offset"))
        assert offset == (0.5 * (lo + hi) if j in LIMITED else 0.0), (j, offset)
        assert lo < offset - a and offset + a < hi, (j, offset, a)
        assert (float(plant[f"q_{j}_0"].start), float(plant[f"dq_{j}_0"].start)) == (offset, a * w), j


@pytest.mark.parametrize("method", LEARNING)
def test_errors_are_small_and_shrink_over_the_trials(runs, method):
    """The worst joint's max|e| falls at every trial (measured, rad: ismc 7.9e-4 → 5.4e-4, rism 3.1e-4 →
    2.8e-4, fismsc 2.7e-4 → 2.5e-4, rfismsc 2.8e-4 → 2.4e-4), and so does joint_2's, the joint whose
    range the old default reference left (ismc 4.7e-4 → 2.7e-4 rad)."""
    worst = runs[method].max(axis=1)
    joint_2 = runs[method][:, JOINTS.index("joint_2")]
    print(f"{method}: worst joint max|e| {' → '.join(f'{x:.3g}' for x in worst)} rad; "
          f"joint_2 {' → '.join(f'{x:.3g}' for x in joint_2)} rad")
    assert np.all(np.diff(worst) < 0), worst
    assert np.all(np.diff(joint_2) < 0), joint_2
    assert worst.max() < BOUND[method], worst


@pytest.mark.parametrize("method", ("fism", "rfism"))
def test_the_chattering_pair_tracks_within_its_floor(runs, method):
    worst = runs[method].max(axis=1)
    print(f"{method}: worst joint max|e| {' → '.join(f'{x:.3g}' for x in worst)} rad")
    assert np.all(np.isfinite(worst)) and worst.max() < BOUND[method], worst


def test_arm_experiment_gives_the_fmu_loop(runs, native):
    """`arm-experiment` on the same MJCF and its defaults (its pulse is the one `disturbance` applies): the
    same per-trial, per-joint max|e| for every method, to NATIVE_TOLERANCE."""
    for m in METHODS:
        difference = float(np.max(np.abs(runs[m] - native[m])))
        print(f"{m}: FMU loop vs arm-experiment, max |Δ max|e|| = {difference:.3e} rad")
        np.testing.assert_allclose(runs[m], native[m], rtol=0, atol=NATIVE_TOLERANCE, err_msg=m)
