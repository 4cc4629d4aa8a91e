//! An MJCF arm as the n-joint controller sees it ([`ControlledArm`]: its joints, named, with their
//! ranges, or why it cannot be controlled), and the MuJoCo plant as an [`fosmc::experiment::ArmPlant`]
//! for native closed loops ([`MujocoArmPlant`]: reports, tests, benchmarks).
//!
//! **Rules** on top of the MuJoCo FMU's [`crate::layout`] (hinge and slide joints only, names by rule):
//! the arm has at least one joint. The controller's torque `tau_<joint>` goes to the plant FMU's
//! applied-force input `qfrc_<joint>` of the same joint (MuJoCo's `qfrc_applied`), never through an
//! actuator, so an MJCF without any actuator (many arms, URDF conversions among them) is driven as it is.
//! A model that declares actuators but leaves a joint without one (an actuator with a joint transmission
//! on it) marks that joint passive, and a passive joint is refused: the controller would push it with a
//! torque the model says it does not have.
//!
//! **Default reference**: each joint's sine fitted to its range about its `qpos0`
//! ([`ControlledArm::default_reference`], the rule of [`fosmc::JointReference::fitting`]), so an arm
//! whose joints are limited away from 0 runs on the defaults; the plant FMU starts there by default.

use mujoco_rs::mujoco_c::mjtTrn;
use mujoco_rs::prelude::*;

use fosmc::experiment::ArmPlant;
use fosmc::{ArmControllerConfig, ArmReference, Disturbance};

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
    /// `qpos0`: the model's rest pose.
    pub qpos0: f64,
}

/// The joints of an MJCF arm, in MuJoCo's order.
#[derive(Debug, Clone, PartialEq)]
pub struct ControlledArm {
    /// `<mujoco model="...">`.
    pub model_name: String,
    /// The MJCF's timestep \[s\].
    pub timestep: f64,
    pub joints: Vec<ArmJoint>,
    /// Each joint's default sine, fitted to its range ([`crate::layout::Layout::default_reference`]).
    default_reference: ArmReference,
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
            if !trn.is_empty() && !driven {
                return Err(format!(
                    "joint `{}` (id {id}) has no actuator while the model has {} (a passive joint): the controller commands \
                     a torque on every joint, so in a model with actuators every joint needs one (an <actuator> with \
                     joint=\"{}\"); add one, fix the joint in the MJCF, or remove every actuator (the controller drives the \
                     joints through qfrc_<joint> alone)",
                    j.element,
                    trn.len(),
                    j.element
                ));
            }
            joints.push(ArmJoint { name: j.element.clone(), kind: j.kind, qpos: j.qpos, dof: j.dof, range: j.range, qpos0: j.qpos0 });
        }
        let default_reference = layout.default_reference();
        Ok(ControlledArm { model_name: layout.model_name.clone(), timestep: layout.timestep, joints, default_reference })
    }

    /// Each joint's default reference: the sine fitted to its range about its `qpos0`
    /// ([`fosmc::JointReference::fitting`]); at t = 0 the plant FMU's default initial state.
    pub fn default_reference(&self) -> &ArmReference {
        &self.default_reference
    }

    /// The controller's defaults for this arm: `config` with the per-joint lists it leaves empty filled
    /// (the reference with [`ControlledArm::default_reference`], the gains with the library's), and a
    /// `sample_time` of 0 replaced by the MJCF's timestep (the plant's step).
    pub fn defaults(&self, mut config: ArmControllerConfig) -> ArmControllerConfig {
        if config.reference.joints.is_empty() {
            config.reference.joints.clone_from(&self.default_reference.joints);
        }
        if config.sample_time == 0.0 {
            config.sample_time = self.timestep;
        }
        config.resized(self.dof())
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

/// Relative tolerance on a sample time being a whole number of timesteps: a sample time written in a
/// TOML file as a decimal is a few ulps off the product.
pub const SAMPLE_TIME_TOLERANCE: f64 = 1e-6;

/// The MuJoCo FMU's plant (`mj_step` on the MJCF, inputs held) as an n-joint [`ArmPlant`]: the torques go
/// to the joints' applied forces (`qfrc_applied`), the disturbance `F(t)` (trial-local time) is
/// subtracted on every joint as in the plant FMU of the project's arm, and one [`ArmPlant::step`] is one
/// MJCF timestep, or the controller's sample time ([`MujocoArmPlant::with_sample_time`]: an integer
/// number of timesteps, the torques held).
pub struct MujocoArmPlant {
    plant: Plant,
    /// Whole timesteps per [`ArmPlant::step`].
    timesteps: u32,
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
        Ok(MujocoArmPlant { plant, timesteps: 1, q: vec![0.0; n], dq: vec![0.0; n], events: Vec::new() })
    }

    /// The disturbance pulse with its own peak on each joint (`disturbance.amplitude`: one per joint, or
    /// empty for the pulse's amplitude on every joint), e.g. [`fosmc::SizedGains::disturbance`].
    pub fn with_joint_disturbance(mut self, disturbance: fosmc::JointDisturbance) -> Result<MujocoArmPlant, String> {
        disturbance.validate(self.q.len()).map_err(|e| e.to_string())?;
        self.plant.settings.disturbance = disturbance.pulse;
        self.plant.disturbance_amplitude = disturbance.amplitude;
        Ok(self)
    }

    /// Each [`ArmPlant::step`] advances by `sample_time`, a positive integer multiple of the MJCF's
    /// timestep (relative tolerance [`SAMPLE_TIME_TOLERANCE`]), with the torques held.
    pub fn with_sample_time(mut self, sample_time: f64) -> Result<MujocoArmPlant, String> {
        let dt = self.plant.layout().timestep;
        let n = (sample_time / dt).round();
        if !(n >= 1.0 && n <= f64::from(u32::MAX) && (sample_time - n * dt).abs() <= SAMPLE_TIME_TOLERANCE * dt) {
            return Err(format!(
                "invalid value for `sample_time`: {sample_time} s (expected a positive integer multiple of the MJCF's timestep \
                 {dt} s, <option timestep=...>: the plant advances one sample by whole mj_step calls)"
            ));
        }
        self.timesteps = n as u32;
        Ok(self)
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
        // Whole timesteps, as the MuJoCo FMU takes them on its grid for a master at the sample time.
        let dt = self.plant.layout().timestep;
        let stepped = (0..self.timesteps).try_for_each(|_| self.plant.advance(0.0, dt, true, &mut self.events));
        let ended = self.plant.end_step();
        stepped.and(ended).map_err(library_error)?;
        self.events.clear();
        self.read_state();
        Ok(())
    }
}
