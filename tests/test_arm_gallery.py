"""The arm gallery (models/README.md): the planar three-link and the spatial six-joint MJCF arms
load with the documented structure and parameters, have a positive definite mass matrix across their
joint ranges, and move sanely when left alone (they fall, lose energy through their damping, stay
inside their joint limits, and conserve energy to RK4's accuracy once damping and limits are off).

Only the pinned mujoco wheel is needed (no FMU, no cargo).
"""

from __future__ import annotations

from pathlib import Path

import mujoco
import numpy as np
import pytest

MODELS = Path(__file__).resolve().parent.parent / "models"

#: What models/README.md documents for each arm: joint names in order, link masses [kg] in body order,
#: joint ranges [rad], damping [N·m·s/rad], armature [kg·m²].
ARMS = {
    "three_link_arm.xml": dict(
        joints=["shoulder", "elbow", "wrist"],
        masses=[4.0, 2.5, 1.2],
        ranges=[(-2.5, 2.5), (-2.6, 2.6), (-2.4, 2.4)],
        damping=[0.5, 0.3, 0.1],
        armature=[0.0, 0.0, 0.0],
    ),
    "six_joint_arm.xml": dict(
        joints=["base_yaw", "shoulder", "elbow", "wrist_roll", "wrist_pitch", "flange_roll"],
        masses=[5.0, 4.0, 2.5, 0.8, 0.6, 0.5],
        ranges=[(-3.0, 3.0), (-2.2, 2.2), (-2.6, 2.6), (-3.0, 3.0), (-2.0, 2.0), (-3.0, 3.0)],
        damping=[1.0, 1.0, 0.6, 0.2, 0.2, 0.1],
        armature=[0.3, 0.3, 0.15, 0.05, 0.05, 0.03],
    ),
}

N_RANDOM_STATES = 1000
#: Smallest eigenvalue of M(q) allowed [kg·m²]: the lightest link's inertia about its own joint is
#: ≥ 0.016 + 1.2·0.2² = 0.064 (three-link hand) and ≥ armature 0.03 (six-joint flange); 1e-3 is far
#: below either and far above round-off, so a lost inertial or a singular model fails.
MIN_EIGENVALUE = 1e-3
#: How far a soft joint-limit constraint may let a joint pass its limit in the passive fall [rad]
#: (measured: ≈ 8e-3 rad for the six-joint shoulder).
LIMIT_PENETRATION = 0.05


def load(name: str) -> tuple[mujoco.MjModel, mujoco.MjData]:
    model = mujoco.MjModel.from_xml_path(str(MODELS / name))
    return model, mujoco.MjData(model)


def total_energy(model: mujoco.MjModel, data: mujoco.MjData) -> float:
    """Kinetic + potential energy at the current state [J] (MuJoCo's own, enabled for the call)."""
    mujoco.mj_forward(model, data)
    mujoco.mj_energyPos(model, data)
    mujoco.mj_energyVel(model, data)
    return float(data.energy.sum())


@pytest.mark.parametrize("name", sorted(ARMS))
def test_structure_is_as_documented(name):
    doc = ARMS[name]
    model, _ = load(name)
    n = len(doc["joints"])
    assert (model.njnt, model.nq, model.nv, model.nu) == (n, n, n, n)
    assert [model.joint(j).name for j in range(n)] == doc["joints"]
    assert all(t == mujoco.mjtJoint.mjJNT_HINGE for t in model.jnt_type)
    assert model.opt.integrator == mujoco.mjtIntegrator.mjINT_RK4
    assert model.opt.timestep == 1e-3
    assert np.array_equal(model.opt.gravity, [0.0, 0.0, -9.8])
    assert model.opt.disableflags & mujoco.mjtDisableBit.mjDSBL_CONTACT
    # One direct-drive motor per joint, in joint order, gear 1, no dynamics, unlimited.
    for a in range(model.nu):
        assert model.actuator_trntype[a] == mujoco.mjtTrn.mjTRN_JOINT
        assert model.actuator_trnid[a][0] == a
        assert model.actuator_gear[a][0] == 1.0
        assert model.actuator_dyntype[a] == mujoco.mjtDyn.mjDYN_NONE
        assert not model.actuator_ctrllimited[a]
    # The documented masses are the explicit <inertial> ones (body 0 is the world).
    assert np.array_equal(model.body_mass[1:], doc["masses"])
    assert all(model.jnt_limited)
    assert np.array_equal(model.jnt_range, np.array(doc["ranges"]))
    assert np.array_equal(model.dof_damping, doc["damping"])
    assert np.array_equal(model.dof_armature, doc["armature"])


@pytest.mark.parametrize("name", sorted(ARMS))
def test_mass_matrix_is_symmetric_positive_definite(name):
    model, data = load(name)
    rng = np.random.default_rng(9)
    full = np.zeros((model.nv, model.nv))
    smallest = np.inf
    for _ in range(N_RANDOM_STATES):
        data.qpos[:] = rng.uniform(model.jnt_range[:, 0], model.jnt_range[:, 1])
        data.qvel[:] = rng.normal(0.0, 2.0, model.nv)
        mujoco.mj_forward(model, data)
        mujoco.mj_fullM(model, data, full)
        assert np.array_equal(full, full.T)
        smallest = min(smallest, np.linalg.eigvalsh(full).min())
    assert smallest > MIN_EIGENVALUE, f"smallest eigenvalue of M(q) {smallest}"


@pytest.mark.parametrize("name", sorted(ARMS))
def test_passive_fall_loses_energy_and_respects_the_limits(name):
    """From rest at q = 0 (stretched out horizontally) with no torque, 5 s: the arm falls (its energy
    ends well below the start), the energy never rises while no limit constraint acts (the damping
    only dissipates; 1e-9 J per step allows RK4's error, measured ≤ 1e-7 J of decrease error), and
    every joint stays within its range up to the soft limit's penetration."""
    model, data = load(name)
    lo, hi = model.jnt_range[:, 0], model.jnt_range[:, 1]
    e0 = total_energy(model, data)
    energy, constrained = [e0], [data.nefc > 0]
    for _ in range(5000):
        mujoco.mj_step(model, data)
        assert np.all(np.isfinite(data.qpos)) and np.all(np.isfinite(data.qvel))
        assert np.all(data.qpos >= lo - LIMIT_PENETRATION) and np.all(data.qpos <= hi + LIMIT_PENETRATION), data.qpos
        energy.append(total_energy(model, data))
        constrained.append(data.nefc > 0)
    energy = np.array(energy)
    free = ~(np.array(constrained[:-1]) | np.array(constrained[1:]))
    rises = np.diff(energy)[free]
    assert rises.max() <= 1e-9, f"energy rose by {rises.max()} J in one unconstrained step"
    # It fell: more than 5 J are gone (measured after 5 s: 40.5 J three-link, 39.3 J six-joint).
    assert energy[-1] < e0 - 5.0, (e0, energy[-1])
    shoulder = [model.joint(j).name for j in range(model.njnt)].index("shoulder")
    assert data.qpos[shoulder] < -0.5, "the shoulder should hang below horizontal"


@pytest.mark.parametrize("name", sorted(ARMS))
def test_without_damping_and_limits_energy_is_conserved(name):
    """The same model with damping 0 and the limit constraints off is conservative: from a random state
    the total energy drifts by less than 1e-8 relative over 2 s of RK4 at 1 ms (measured: 7e-11 three-link,
    2e-12 six-joint)."""
    model, data = load(name)
    model.dof_damping[:] = 0.0
    model.opt.disableflags |= mujoco.mjtDisableBit.mjDSBL_LIMIT
    rng = np.random.default_rng(3)
    data.qpos[:] = rng.uniform(-1.0, 1.0, model.nq)
    data.qvel[:] = rng.uniform(-1.0, 1.0, model.nv)
    e0 = total_energy(model, data)
    drift = 0.0
    for _ in range(2000):
        mujoco.mj_step(model, data)
        drift = max(drift, abs(total_energy(model, data) - e0))
    assert drift <= 1e-8 * abs(e0), f"energy drift {drift} J of {e0} J"
