"""MuJoCo cross-validation (SPEC §6, §7): the MJCF arm against the SPEC's equations, against the plant FMU
open loop, and controller FMU + MuJoCo against controller FMU + plant FMU and the native `reproduce`
numbers, closed loop, for every method; in the same runs, controller FMU + the MuJoCo FMU
(`fosmc_mujoco.fmu`) against both (tests/test_mujoco_fmu.py tests the MuJoCo FMU itself).

The plant coefficients (ν, a, b, g1, g2, g) come from the plant FMU's modelDescription.xml start values,
never typed in here; tests/mjcf_parameters.rs ties the MJCF to `TwoLinkParameters::default()` on the Rust
side. Needs the FMUs (`make fmus`) and builds the native binary with cargo if needed.
"""

from __future__ import annotations

import csv
import subprocess
import time
from pathlib import Path

import mujoco
import numpy as np
import pytest

import cosim

N_RANDOM_STATES = 2000
TRIALS = 10

#: SPEC §7: per-trial max|e| of the two closed loops agree to 1e-6 rad where the loop is smooth enough
#: that a round-off difference between the plants (≈ 1e-13 rad, see the open-loop test) stays a
#: round-off difference. fism and rfism apply the discrete D^(1-β) to sign(s): a sign flip one sample
#: earlier or later changes the torque by ~k·2^(1-β)·dt^-(1-β)·M̂ ≈ 10^3 N·m, so the two loops drift apart
#: to the size of the chattering itself — comparable, but only to an order of magnitude (factor 2 here).
ABS_TOL_E = 1e-6
RATIO_TOL_E = 2.0
SMOOTH = ("ismc", "rism", "fismsc", "rfismsc")
CHATTERING = ("fism", "rfism")


def require(path: Path) -> Path:
    if not path.is_file():
        pytest.fail(f"{path} is missing: build the FMUs with `make fmus`")
    return path


@pytest.fixture(scope="session")
def plant_fmu() -> Path:
    return require(cosim.PLANT_FMU)


@pytest.fixture(scope="session")
def controller_fmu() -> Path:
    return require(cosim.CONTROLLER_FMU)


@pytest.fixture(scope="session")
def coefficients(plant_fmu) -> dict:
    c = cosim.plant_coefficients(plant_fmu)
    assert set(c) == set(cosim.COEFFICIENTS)
    return c


@pytest.fixture(scope="module")
def model() -> mujoco.MjModel:
    return mujoco.MjModel.from_xml_path(str(cosim.MJCF))


# ---------------------------------------------------------------------------------------------------
# The model itself
# ---------------------------------------------------------------------------------------------------


def test_model_pins_what_matters(model, coefficients):
    """Every default SPEC §6 lists, read back from the compiled model (not from the XML text)."""
    m = model
    assert (m.nq, m.nv, m.nu, m.nbody) == (2, 2, 2, 3)
    assert m.opt.timestep == 1e-3
    assert m.opt.integrator == mujoco.mjtIntegrator.mjINT_RK4
    np.testing.assert_array_equal(m.opt.gravity, [0.0, 0.0, -coefficients["g"]])
    assert m.opt.disableflags & mujoco.mjtDisableBit.mjDSBL_CONTACT
    assert not m.opt.disableflags & mujoco.mjtDisableBit.mjDSBL_GRAVITY
    assert not m.opt.disableflags & mujoco.mjtDisableBit.mjDSBL_ACTUATION
    assert (m.opt.density, m.opt.viscosity) == (0.0, 0.0)
    np.testing.assert_array_equal(m.opt.wind, 0.0)
    assert list(m.jnt_type) == [mujoco.mjtJoint.mjJNT_HINGE] * 2
    np.testing.assert_array_equal(m.jnt_axis, [[0, -1, 0], [0, -1, 0]])
    assert list(m.jnt_bodyid) == [1, 2] and list(m.body_parentid) == [0, 0, 1]
    for name in ("dof_damping", "dof_armature", "dof_frictionloss", "jnt_stiffness"):
        np.testing.assert_array_equal(getattr(m, name), 0.0, err_msg=name)
    assert not m.jnt_limited.any()
    np.testing.assert_array_equal(m.geom_contype, 0)
    np.testing.assert_array_equal(m.geom_conaffinity, 0)
    assert m.neq == 0 and m.ntendon == 0
    # Two direct-drive motors: force = ctrl on joint i, no limits.
    assert list(m.actuator_trntype) == [mujoco.mjtTrn.mjTRN_JOINT] * 2
    assert list(m.actuator_trnid[:, 0]) == [0, 1]
    np.testing.assert_array_equal(m.actuator_gear, [[1, 0, 0, 0, 0, 0]] * 2)
    assert not m.actuator_ctrllimited.any() and not m.actuator_forcelimited.any()
    np.testing.assert_array_equal(m.actuator_gainprm[:, 0], 1.0)
    np.testing.assert_array_equal(m.actuator_biasprm, 0.0)


def test_angles_are_the_papers_q(model):
    """q = 0 is horizontal, positive angles lift the arm, q2 is relative to link 1 (tip positions)."""
    d = mujoco.MjData(model)
    tip = model.site("tip").id

    def tip_at(q):
        d.qpos[:] = q
        mujoco.mj_kinematics(model, d)
        return d.site_xpos[tip].copy()

    np.testing.assert_allclose(tip_at([0.0, 0.0]), [2.0, 0.0, 0.0], atol=1e-15)
    for q1, q2 in [(0.3, 0.0), (0.0, 0.3), (0.4, -1.1), (-2.0, 0.7)]:
        # l1 = 1 and the link-2 site at 1 m: tip = (cos q1 + cos(q1+q2), 0, sin q1 + sin(q1+q2)).
        expected = [np.cos(q1) + np.cos(q1 + q2), 0.0, np.sin(q1) + np.sin(q1 + q2)]
        np.testing.assert_allclose(tip_at([q1, q2]), expected, atol=1e-14)
    assert tip_at([0.1, 0.0])[2] > 0 and tip_at([0.0, 0.1])[2] > 0


def test_mass_matrix_and_bias_equal_the_spec(model, coefficients):
    """mj_fullM and qfrc_bias against M(q) and C(q, q̇) q̇ + G(q) of SPEC §1 at random states.

    Tolerance 1e-9 (SPEC §7), absolute, in kg·m² and N·m: |M| ≤ 40 and |C q̇ + G| ≤ ~4e3 over
    q ∈ [-2π, 2π]², q̇ ∈ [-10, 10]² rad/s, so the round-off of either side is ≲ 1e-12; a one-digit change
    of any link parameter moves them by ≥ 1e-3."""
    d = mujoco.MjData(model)
    rng = np.random.default_rng(20240613)
    q = rng.uniform(-2 * np.pi, 2 * np.pi, (N_RANDOM_STATES, 2))
    dq = rng.uniform(-10.0, 10.0, (N_RANDOM_STATES, 2))
    M_mj = np.empty((N_RANDOM_STATES, 2, 2))
    bias_mj = np.empty((N_RANDOM_STATES, 2))
    full = np.zeros((2, 2))
    for i in range(N_RANDOM_STATES):
        d.qpos[:] = q[i]
        d.qvel[:] = dq[i]
        mujoco.mj_forward(model, d)
        mujoco.mj_fullM(model, d, full)
        M_mj[i] = full
        bias_mj[i] = d.qfrc_bias
    M_spec = cosim.mass_matrix(coefficients, q[:, 1])
    bias_spec = cosim.bias_force(coefficients, q, dq)
    err_M = np.abs(M_mj - M_spec).max()
    err_b = np.abs(bias_mj - bias_spec).max()
    print(f"max |ΔM| = {err_M:.2e} kg·m², max |Δ(Cq̇+G)| = {err_b:.2e} N·m over {N_RANDOM_STATES} states")
    assert err_M <= 1e-9
    assert err_b <= 1e-9
    # Gravity alone (q̇ = 0) and the velocity part alone are each right, not just their sum.
    d.qpos[:] = q[0]
    d.qvel[:] = 0.0
    mujoco.mj_forward(model, d)
    np.testing.assert_allclose(d.qfrc_bias, cosim.bias_force(coefficients, q[0], np.zeros(2)), rtol=0, atol=1e-9)


# ---------------------------------------------------------------------------------------------------
# Open loop: same torque sequence into MuJoCo and the plant FMU
# ---------------------------------------------------------------------------------------------------


def test_same_torque_sequence_same_trajectory(plant_fmu, coefficients):
    """SPEC §7: the inverse-dynamics torque of the sine reference (held over each step), with the plant
    FMU's disturbance pulse, into both plants for one 5 s trial: max |Δq| ≤ 1e-8 rad.

    Both integrate the same ODE with the same RK4 and zero-order hold, so they differ by round-off
    (ordering of the 2×2 solve, trig) amplified by the dynamics: measured ≈ 1e-13 rad. The pulse knocks
    the arm far off the reference, so the comparison covers large excursions and the disturbance path
    (qfrc_applied) too. The plant's trial length is doubled so that it does not reset at 5 s and the
    state after the last step is compared as well."""
    plant = cosim.PlantSettings.from_fmu(plant_fmu)
    T, h = plant.trial_length, plant.step_size
    assert plant.disturbance.enabled, "the default plant has the disturbance on (SPEC §1)"
    tau = cosim.inverse_dynamics_torque(coefficients, T, h)
    t0 = time.perf_counter()
    x = cosim.open_loop(tau, plant_fmu, plant_parameters={"trial_length": 2 * T})
    wall = time.perf_counter() - t0
    dq = np.abs(x["mujoco"][:, :2] - x["fmu"][:, :2]).max()
    ddq = np.abs(x["mujoco"][:, 2:] - x["fmu"][:, 2:]).max()
    t = np.arange(len(tau) + 1) * h
    off_reference = np.abs(x["fmu"][:, 0] - np.sin(3 * t)).max()
    print(f"open loop {len(tau)} steps: max |Δq| = {dq:.2e} rad, max |Δq̇| = {ddq:.2e} rad/s, "
          f"max |q1 - q1d| = {off_reference:.2f} rad, {wall:.2f} s")
    assert off_reference > 1.0, "the disturbance pulse should knock the open-loop arm off the reference"
    assert dq <= 1e-8
    assert ddq <= 1e-6  # the same for q̇ (rates are ~10× larger than angles here)


# ---------------------------------------------------------------------------------------------------
# Closed loop, 10 trials, every method
# ---------------------------------------------------------------------------------------------------


@pytest.fixture(scope="session")
def native_metrics(tmp_path_factory) -> dict:
    """Per-trial max|e| of `fosmc reproduce` (the native library against the native plant):
    {method: array (trials, 2)}."""
    subprocess.run(["cargo", "build", "--release", "--quiet", "-p", "fosmc-report", "--bin", "fosmc"],
                   cwd=cosim.REPO, check=True)
    out = tmp_path_factory.mktemp("native")
    subprocess.run([str(cosim.REPO / "target" / "release" / "fosmc"), "reproduce", "--out", str(out),
                    "--trials", str(TRIALS), "--no-figures", "--no-trajectories"],
                   cwd=cosim.REPO, check=True, stdout=subprocess.DEVNULL)
    e = {}
    with open(out / "metrics.csv") as f:
        for row in csv.DictReader(f):
            e.setdefault(row["method"], {})[(int(row["trial"]), int(row["joint"]))] = float(row["max_abs_e"])
    return {m: np.array([[v[(k, j)] for j in (1, 2)] for k in range(1, TRIALS + 1)]) for m, v in e.items()}


_COSIM: dict = {}


@pytest.fixture(scope="module")
def closed_loop(controller_fmu, plant_fmu, mujoco_fmu):
    """Run (once per method) the three closed loops for TRIALS trials: controller FMU + Python MuJoCo,
    + plant FMU, + MuJoCo FMU (`fosmc_mujoco.fmu`, tests/test_mujoco_fmu.py packages it)."""

    def get(method: str) -> cosim.CosimResult:
        if method not in _COSIM:
            _COSIM[method] = cosim.cosimulate(method, TRIALS, cosim.ALL_LOOPS, controller_fmu=controller_fmu,
                                              plant_fmu=plant_fmu, mujoco_fmu=mujoco_fmu)
            r = _COSIM[method]
            print(f"{method}: {TRIALS} trials × {len(cosim.ALL_LOOPS)} loops in {r.wall_time:.2f} s")
        return _COSIM[method]

    return get


def assert_agree(method: str, a: np.ndarray, b: np.ndarray, what: str) -> None:
    assert a.shape == b.shape == (TRIALS, 2)
    assert np.all(np.isfinite(a)) and np.all(np.isfinite(b))
    diff = np.abs(a - b)
    ratio = np.maximum(a, b) / np.minimum(a, b)
    print(f"{method} {what}: max |Δ max|e|| = {diff.max():.2e} rad, max ratio = {ratio.max():.4f}")
    if method in SMOOTH:
        assert diff.max() <= ABS_TOL_E, f"{method}: {what} per-trial max|e| differ by {diff.max():.3e} rad\n{a}\n{b}"
    else:
        assert ratio.max() <= RATIO_TOL_E, f"{method}: {what} per-trial max|e| ratio {ratio.max():.3f}\n{a}\n{b}"


@pytest.mark.parametrize("method", cosim.METHODS)
def test_closed_loop_mujoco_against_plant_fmu(method, closed_loop):
    r = closed_loop(method)
    mj, fm = r.loops["mujoco"], r.loops["fmu"]
    expected_trial = np.arange(TRIALS * mj.samples_per_trial) // mj.samples_per_trial + 1
    np.testing.assert_array_equal(mj.trial, expected_trial, err_msg="controller `trial` output (MuJoCo loop)")
    np.testing.assert_array_equal(fm.trial, expected_trial, err_msg="controller `trial` output (plant FMU loop)")
    # Every trial starts from the initial state in both loops (the resets happened).
    starts = np.arange(TRIALS) * mj.samples_per_trial
    for tr in (mj, fm):
        np.testing.assert_array_equal(tr.x[starts], np.tile(r.plant.initial_state, (TRIALS, 1)))
    assert_agree(method, mj.max_abs_e(), fm.max_abs_e(), "MuJoCo vs plant FMU")


@pytest.mark.parametrize("method", cosim.METHODS)
def test_closed_loop_mujoco_against_native(method, closed_loop, native_metrics):
    assert method in native_metrics, f"metrics.csv of `fosmc reproduce` has no rows for {method}"
    assert_agree(method, closed_loop(method).max_abs_e("mujoco"), native_metrics[method], "MuJoCo vs native")


@pytest.mark.parametrize("method", cosim.METHODS)
def test_closed_loop_mujoco_fmu_equals_python_mujoco(method, closed_loop):
    """Controller FMU + MuJoCo FMU against controller FMU + the Python harness (same libmujoco, same
    operations: ctrl and qfrc_applied = -F(t_n) held over one RK4 mj_step, resets at the boundaries):
    per sample, q and q̇ within 1e-12 and the controller's outputs equal."""
    r = closed_loop(method)
    mj, fmu = r.loops["mujoco"], r.loops["mujoco_fmu"]
    dq = np.abs(mj.x - fmu.x).max()
    print(f"{method}: MuJoCo FMU vs Python MuJoCo, max |Δx| over {len(mj.t)} samples = {dq:.1e}")
    assert dq <= 1e-12
    assert np.abs(mj.out - fmu.out).max() <= 1e-9
    np.testing.assert_array_equal(mj.trial, fmu.trial)


@pytest.mark.parametrize("method", cosim.METHODS)
def test_closed_loop_mujoco_fmu_against_plant_fmu(method, closed_loop):
    r = closed_loop(method)
    assert_agree(method, r.max_abs_e("mujoco_fmu"), r.max_abs_e("fmu"), "MuJoCo FMU vs plant FMU")


def test_smooth_methods_agree_closely_not_vacuously(closed_loop):
    """The 1e-6 agreement above is meaningful: the errors themselves are 1e-3–1e-1 rad, they change
    over the trials (learning), and the two loops are not bit-identical copies of one run (MuJoCo's
    arithmetic differs at round-off level)."""
    r = closed_loop("ismc")
    e = r.max_abs_e("mujoco")
    assert e.min() > 1e-3 and np.all(e[-1] < e[0])
    assert np.any(r.loops["mujoco"].x != r.loops["fmu"].x)


# ---------------------------------------------------------------------------------------------------
# The user-facing command
# ---------------------------------------------------------------------------------------------------


def test_command_line_writes_csv_and_png(tmp_path, controller_fmu, plant_fmu):
    from PIL import Image

    assert cosim.main(["--method", "rfismsc", "--trials", "2", "--out", str(tmp_path)]) == 0
    traj = tmp_path / "rfismsc_trajectories.csv"
    trials = tmp_path / "rfismsc_trials.csv"
    png = tmp_path / "rfismsc.png"
    data = np.genfromtxt(traj, delimiter=",", names=True)
    assert len(data) == 2 * cosim.PlantSettings.from_fmu(plant_fmu).samples_per_trial
    for col in ("q1_mujoco", "q2_fmu", "tau1_mujoco", "e2_fmu"):
        assert col in data.dtype.names
    rows = list(csv.DictReader(open(trials)))
    assert [(r["trial"], r["joint"]) for r in rows] == [("1", "1"), ("1", "2"), ("2", "1"), ("2", "2")]
    # The per-trial numbers are the maxima of the trajectory columns.
    for r in rows:
        k, j = int(r["trial"]), int(r["joint"])
        sel = data["trial"] == k
        for loop in ("mujoco", "fmu"):
            assert float(r[f"max_abs_e_{loop}"]) == np.abs(data[f"e{j}_{loop}"][sel]).max()
    with Image.open(png) as im:
        assert im.format == "PNG" and im.size == (1400, 1000)
