//! An MJCF arm as the n-joint controller sees it ([`ControlledArm`]: its joints, named, with their
//! ranges, or why it cannot be controlled), and the MuJoCo plant as an [`fosmc::experiment::arm::ArmPlant`]
//! for native closed loops ([`MujocoArmPlant`]: reports, tests, benchmarks).
//!
//! **Rules** on top of the MuJoCo FMU's [`crate::layout`] (hinge and slide joints only, names by rule,
//! at least one actuator): the arm has at least one joint, and every joint is driven by an actuator with
//! a joint transmission on it — the controller commands a torque on every joint, and a passive joint
//! cannot follow a reference. The controller's torque `tau_<joint>` goes to the plant FMU's applied-force
//! input `qfrc_<joint>` of the same joint.

use mujoco_rs::mujoco_c::mjtTrn;
use mujoco_rs::prelude::*;

use fosmc::experiment::arm::ArmPlant;
use fosmc::{ArmReference, Disturbance};

use crate::layout::{JointKind, Layout};
use crate::plant::Plant;

/// One controlled joint.
#[derive(Debug, Clone, PartialEq)]
pub struct ArmJoint {
    /// MJCF name (or `joint<id>`): the `<joint>` of the variable names `q_<joint>`, `tau_<joint>`, …
    pub name: String,
    pub kind: JointKind,
    /// Address in `qpos`, and in `qvel` / `qfrc_*`.
    pub qpos: usize,
    pub dof: usize,
    /// `[lo, hi]` of a limited joint.
    pub range: Option<(f64, f64)>,
}

/// The joints of an MJCF arm, in MuJoCo's order.
#[derive(Debug, Clone, PartialEq)]
pub struct ControlledArm {
    /// `<mujoco model="...">`.
    pub model_name: String,
    /// The MJCF's timestep \[s\].
    pub timestep: f64,
    pub joints: Vec<ArmJoint>,
}

impl ControlledArm {
    /// The controlled joints of `model`, or why the controller cannot drive it (naming the element).
    pub fn of(model: &MjModel) -> Result<ControlledArm, String> {
        let layout = Layout::of(model, false)?;
        if layout.joints.is_empty() {
            return Err("the model has no hinge or slide joint: there is nothing for the controller to drive".into());
        }
        let (trn, trnid) = (model.actuator_trntype(), model.actuator_trnid());
        let mut joints = Vec::with_capacity(layout.joints.len());
        for (id, j) in layout.joints.iter().enumerate() {
            let driven = (0..trn.len()).any(|a| trn[a] == mjtTrn::mjTRN_JOINT && trnid[a][0] == id as i32);
            if !driven {
                return Err(format!(
                    "joint `{}` (id {id}) has no actuator: the controller commands a torque on every joint, so every \
                     joint needs a motor (an <actuator> with joint=\"{}\"); add one, or fix the joint in the MJCF",
                    j.element, j.element
                ));
            }
            let range = model.jnt_limited()[id].then(|| (model.jnt_range()[id][0], model.jnt_range()[id][1]));
            joints.push(ArmJoint { name: j.element.clone(), kind: j.kind, qpos: j.qpos, dof: j.dof, range });
        }
        Ok(ControlledArm { model_name: layout.model_name.clone(), timestep: layout.timestep, joints })
    }

    /// Number of joints n.
    pub fn dof(&self) -> usize {
        self.joints.len()
    }

    /// The joint names in order.
    pub fn names(&self) -> Vec<&str> {
        self.joints.iter().map(|j| j.name.as_str()).collect()
    }

    /// `other` (e.g. a separate nominal MJCF) has the same joints: names, kinds and order.
    pub fn check_same_joints(&self, other: &ControlledArm) -> Result<(), String> {
        let describe = |a: &ControlledArm| a.joints.iter().map(|j| format!("{} `{}`", j.kind.name(), j.name)).collect::<Vec<_>>().join(", ");
        let same = self.joints.len() == other.joints.len()
            && self.joints.iter().zip(&other.joints).all(|(a, b)| a.name == b.name && a.kind == b.kind);
        if same {
            Ok(())
        } else {
            Err(format!(
                "the nominal model `{}` has {} joints [{}], the arm `{}` has {} joints [{}]: a nominal model must describe \
                 the same joints in the same order",
                other.model_name,
                other.joints.len(),
                describe(other),
                self.model_name,
                self.joints.len(),
                describe(self)
            ))
        }
    }

    /// Every joint's reference stays within its range (limited joints; sine: offset ± amplitude).
    pub fn check_reference(&self, reference: &ArmReference) -> Result<(), String> {
        for (i, j) in self.joints.iter().enumerate() {
            if let (Some((lo, hi)), Some((min, max))) = (j.range, reference.bounds(i)) {
                if min < lo || max > hi {
                    return Err(format!(
                        "the reference of joint `{}` spans [{min}, {max}], outside its range [{lo}, {hi}]: change its \
                         offset, amplitude or step",
                        j.name
                    ));
                }
            }
        }
        Ok(())
    }
}

/// The MuJoCo FMU's plant (`mj_step` on the MJCF, inputs held) as an n-joint [`ArmPlant`]: the torques go
/// to the joints' applied forces (`qfrc_applied`), the disturbance `F(t)` (trial-local time) is
/// subtracted on every joint as in the plant FMU of the project's arm, and one [`ArmPlant::step`] is one
/// MJCF timestep.
pub struct MujocoArmPlant {
    plant: Plant,
    dt: f64,
    q: Vec<f64>,
    dq: Vec<f64>,
    events: Vec<String>,
}

impl MujocoArmPlant {
    /// The plant of `model` with `disturbance` on every joint.
    pub fn new(model: MjModel, disturbance: Disturbance) -> Result<MujocoArmPlant, String> {
        let mut plant = Plant::new(model, false)?;
        plant.settings.disturbance = disturbance;
        let n = plant.layout().joints.len();
        let dt = plant.layout().timestep;
        Ok(MujocoArmPlant { plant, dt, q: vec![0.0; n], dq: vec![0.0; n], events: Vec::new() })
    }

    fn read_state(&mut self) {
        for j in 0..self.q.len() {
            self.q[j] = self.plant.q(j);
            self.dq[j] = self.plant.dq(j);
        }
    }
}

fn library_error(e: String) -> fosmc::Error {
    fosmc::Error::Config(e)
}

impl ArmPlant for MujocoArmPlant {
    fn dof(&self) -> usize {
        self.q.len()
    }

    fn reset(&mut self, q: &[f64], dq: &[f64]) -> fosmc::Result<()> {
        fosmc::nominal::check_len("q", q, self.q.len())?;
        fosmc::nominal::check_len("dq", dq, self.q.len())?;
        self.plant.settings.q0 = q.to_vec();
        self.plant.settings.dq0 = dq.to_vec();
        self.plant.settings.trial_length = 0.0;
        self.plant.initialize().map_err(library_error)?;
        self.read_state();
        Ok(())
    }

    fn state(&self) -> (&[f64], &[f64]) {
        (&self.q, &self.dq)
    }

    fn step(&mut self, tau: &[f64]) -> fosmc::Result<()> {
        fosmc::nominal::check_len("tau", tau, self.q.len())?;
        self.plant.qfrc.copy_from_slice(tau);
        // One whole timestep, as the MuJoCo FMU takes it on its grid.
        let stepped = self.plant.advance(0.0, self.dt, true, &mut self.events);
        self.plant.end_step();
        stepped.map_err(library_error)?;
        self.events.clear();
        self.read_state();
        Ok(())
    }
}
