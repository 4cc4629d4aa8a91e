//! An MJCF arm as the n-joint controller sees it ([`ControlledArm`]: its joints, named, with their
//! ranges and torque limits, or why it cannot be controlled), and the MuJoCo plant as an
//! [`fosmc::experiment::ArmPlant`] for native closed loops ([`MujocoArmPlant`]: reports, tests, benchmarks).
//!
//! **The controlled joints** are the actuated hinge and slide joints of the model (or every hinge and
//! slide joint of a model whose actuators drive none, e.g. one without actuators), or the ones the user
//! names ([`ControlledArm::of_joints`]). Everything else — free and ball joints of objects, hinge and
//! slide joints nothing actuates — is the scene: the plant simulates it (from `qpos0` at rest every
//! trial), the controller leaves it alone, the nominal model holds it at `qpos0` at rest
//! ([`crate::nominal`]).
//!
//! **Torques** go through the joint's actuator where it has one (`ctrl = τ / (gear × gain)`, so MuJoCo's
//! clamping and the controller's saturation agree), else to `qfrc_applied` ([`crate::layout`]); a servo
//! actuator is switched off for torque control (a motor on its gear, its forcerange the limit). A joint
//! whose actuator has activation dynamics is refused, naming the actuator. Each joint's **torque limit**
//! is the tightest of its motor's ctrlrange × gear, its actuator's forcerange × gear and its own
//! actuatorfrcrange that apply ([`ArmJoint::torque_limit`]), and it is the controller's default
//! `torque_limit` ([`ControlledArm::defaults`]).
//!
//! **Default reference**: each joint's sine about the model's keyframe (its first by default, which
//! [`crate::plant::load_model`] makes the rest pose `qpos0`), or fitted to its range about `qpos0`
//! ([`fosmc::JointReference::fitting`]) in a model without one, its swing cut where a kinematic pass
//! finds it would run the arm into its scene ([`crate::keyframe`], [`ControlledArm::default_reference`]);
//! the plant FMU starts there by default.

use mujoco_rs::prelude::*;

use fosmc::experiment::ArmPlant;
use fosmc::{ArmControllerConfig, ArmReference, Disturbance};

use crate::error::MujocoError;
use crate::layout::{element_name, JointKind, Layout};
use crate::plant::{ContactCount, Plant};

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
    /// Index in the model's hinge and slide joints ([`crate::layout::Layout::joints`]).
    pub index: usize,
    /// MuJoCo's joint id.
    pub id: usize,
    /// The largest |torque| the MJCF lets the joint's actuator exert (ctrlrange × gear, forcerange × gear,
    /// the joint's actuatorfrcrange: the tightest that applies) \[N·m or N\]; None: no limit.
    pub torque_limit: Option<f64>,
    /// The actuator the torque goes through (None: `qfrc_applied`), and the servo kind it was if the
    /// plant switched it off for torque control.
    pub actuator: Option<(String, Option<&'static str>)>,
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
    /// The keyframe the model's rest pose is, if it is one ([`crate::keyframe`]).
    pub rest_keyframe: Option<String>,
    /// What the kinematic pass along the default reference found and did (its swing in the scene).
    pub reference_fit: crate::keyframe::ReferenceFit,
    /// The equality constraints that tie the arm to a mocap body, which the plant switches off
    /// ([`MocapDriver`]).
    pub mocap_drivers: Vec<MocapDriver>,
}

/// An active weld or connect equality between a body the controlled joints move and a mocap body: the
/// way many published scenes drive an arm (Meta-World's Sawyer: its hand welded to a mocap body the
/// environment moves). It would hold the arm where the mocap body is, against the controller, as a
/// servo would; the plant switches it off for torque control (`eq_active0` false in its own copy of the
/// model), and the run says so.
#[derive(Debug, Clone, PartialEq)]
pub struct MocapDriver {
    /// MuJoCo's equality id.
    pub id: usize,
    /// Its name (`equality<id>` if unnamed).
    pub name: String,
    /// `weld` or `connect`.
    pub kind: &'static str,
    /// The arm's body and the mocap body it is tied to.
    pub arm_body: String,
    pub mocap_body: String,
}

impl std::fmt::Display for MocapDriver {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(
            f,
            "equality `{}` ({} of the arm's `{}` to the mocap body `{}`)",
            self.name, self.kind, self.arm_body, self.mocap_body
        )
    }
}

/// The active weld and connect equalities of `model` between a body marked in `arm` and a mocap body.
fn mocap_drivers(model: &MjModel, arm: &[bool]) -> Vec<MocapDriver> {
    // The body an equality's object is: the body itself, or a site's body.
    let body_of = |objtype: MjtObjBase, id: i32| -> Option<usize> {
        let id = usize::try_from(id).ok()?;
        match objtype {
            MjtObjBase::mjOBJ_BODY => Some(id),
            MjtObjBase::mjOBJ_SITE => model.site_bodyid().get(id).map(|&b| b as usize),
            _ => None,
        }
    };
    let mocap = model.body_mocapid();
    (0..model.eq_type().len())
        .filter(|&e| model.eq_active0()[e])
        .filter_map(|e| {
            let kind = match model.eq_type()[e] {
                MjtEq::mjEQ_WELD => "weld",
                MjtEq::mjEQ_CONNECT => "connect",
                _ => return None,
            };
            let objtype = model.eq_objtype()[e];
            let (b1, b2) = (body_of(objtype, model.eq_obj1id()[e])?, body_of(objtype, model.eq_obj2id()[e])?);
            let (arm_body, mocap_body) = if arm[b1] && mocap[b2] >= 0 {
                (b1, b2)
            } else if arm[b2] && mocap[b1] >= 0 {
                (b2, b1)
            } else {
                return None;
            };
            Some(MocapDriver {
                id: e,
                name: element_name(model, MjtObjBase::mjOBJ_EQUALITY, "equality", e),
                kind,
                arm_body: element_name(model, MjtObjBase::mjOBJ_BODY, "body", arm_body),
                mocap_body: element_name(model, MjtObjBase::mjOBJ_BODY, "body", mocap_body),
            })
        })
        .collect()
}

impl ControlledArm {
    /// The controlled joints of `model` by default (its actuated hinge and slide joints), or why the
    /// controller cannot drive it (naming the element).
    pub fn of(model: &MjModel) -> Result<ControlledArm, MujocoError> {
        Self::of_joints(model, None)
    }

    /// The joints `names` of `model` (MJCF names, in this order), or by default (`None` or empty) its
    /// actuated hinge and slide joints in MuJoCo's order; or why the controller cannot drive them.
    pub fn of_joints(model: &MjModel, names: Option<&[String]>) -> Result<ControlledArm, MujocoError> {
        let layout = Layout::of(model, false)?;
        if layout.joints.is_empty() {
            return Err(MujocoError::NoJoint);
        }
        let chosen: Vec<usize> = match names.filter(|n| !n.is_empty()) {
            None => layout.default_controlled(),
            Some(names) => {
                let mut chosen = Vec::with_capacity(names.len());
                for name in names {
                    let Some(j) = layout.joints.iter().position(|j| &j.element == name) else {
                        let what = match layout.multi_joints.iter().find(|j| &j.element == name) {
                            Some(m) => format!("a {} joint (several qpos, no single torque): only hinge and slide joints can be controlled", m.kind),
                            None => "not a joint of the model".to_string(),
                        };
                        let candidates =
                            layout.joints.iter().map(|j| j.element.as_str()).collect::<Vec<_>>().join(", ");
                        return Err(MujocoError::UnknownJoint { name: name.clone(), what, candidates });
                    };
                    if chosen.contains(&j) {
                        return Err(MujocoError::JointNamedTwice { name: name.clone() });
                    }
                    chosen.push(j);
                }
                chosen
            }
        };
        let mut joints = Vec::with_capacity(chosen.len());
        for &index in &chosen {
            let j = &layout.joints[index];
            if let Some(why) = &j.blocked {
                return Err(MujocoError::NotTorqueControllable { joint: j.element.clone(), why: why.clone() });
            }
            if j.torque_limit == Some(0.0) {
                let by =
                    j.drive.as_ref().map_or("its actuatorfrcrange".to_string(), |d| format!("actuator `{}`", d.name));
                return Err(MujocoError::OneWay { joint: j.element.clone(), by });
            }
            joints.push(ArmJoint {
                name: j.element.clone(),
                kind: j.kind,
                qpos: j.qpos,
                dof: j.dof,
                range: j.range,
                qpos0: j.qpos0,
                index,
                id: j.id,
                torque_limit: j.torque_limit,
                actuator: j.drive.as_ref().map(|d| (d.name.clone(), d.switched_off_servo)),
            });
        }
        let all = layout.default_reference();
        let default_reference =
            ArmReference { kind: all.kind, joints: chosen.iter().map(|&index| all.joints[index]).collect() };
        let mut arm = ControlledArm {
            model_name: layout.model_name.clone(),
            timestep: layout.timestep,
            joints,
            default_reference,
            rest_keyframe: layout.rest_keyframe.clone(),
            reference_fit: layout.reference_fit.clone(),
            mocap_drivers: Vec::new(),
        };
        arm.mocap_drivers = mocap_drivers(model, &arm.bodies(model));
        Ok(arm)
    }

    /// Each joint's torque limit for [`ArmControllerConfig::torque_limit`]: empty when no joint has one
    /// (the library's "no limit", so an arm without limits runs as before), else one per joint, `inf`
    /// for a joint without.
    pub fn torque_limits(&self) -> Vec<f64> {
        if self.joints.iter().all(|j| j.torque_limit.is_none()) {
            return Vec::new();
        }
        self.joints.iter().map(|j| j.torque_limit.unwrap_or(f64::INFINITY)).collect()
    }

    /// Which MuJoCo bodies belong to the arm: the bodies a controlled joint moves (its body and the
    /// bodies below it), one flag per body.
    pub fn bodies(&self, model: &MjModel) -> Vec<bool> {
        let parent = model.body_parentid();
        let mut moved = vec![false; parent.len()];
        for j in &self.joints {
            moved[model.jnt_bodyid()[j.id] as usize] = true;
        }
        // Bodies come after their parents in MuJoCo's order.
        for b in 1..parent.len() {
            if moved[parent[b] as usize] {
                moved[b] = true;
            }
        }
        moved
    }

    /// Each joint's default reference ([`crate::layout::Layout::default_reference`]: about the keyframe,
    /// or fitted to its range about its `qpos0`, the swing kept out of the scene); at t = 0 the plant
    /// FMU's default initial state.
    pub fn default_reference(&self) -> &ArmReference {
        &self.default_reference
    }

    /// The controller's defaults for this arm: `config` with the per-joint lists it leaves empty filled
    /// (the reference with [`ControlledArm::default_reference`], the torque limits with the MJCF's,
    /// [`ControlledArm::torque_limits`], the gains with the library's), and a `sample_time` of 0 replaced
    /// by the MJCF's timestep (the plant's step).
    pub fn defaults(&self, mut config: ArmControllerConfig) -> ArmControllerConfig {
        if config.reference.joints.is_empty() {
            config.reference.joints.clone_from(&self.default_reference.joints);
        }
        if config.torque_limit.is_empty() {
            config.torque_limit = self.torque_limits();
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
    pub fn check_same_joints(&self, other: &ControlledArm) -> Result<(), MujocoError> {
        let describe = |a: &ControlledArm| {
            a.joints.iter().map(|j| format!("{} `{}`", j.kind.name(), j.name)).collect::<Vec<_>>().join(", ")
        };
        let same = self.joints.len() == other.joints.len()
            && self.joints.iter().zip(&other.joints).all(|(a, b)| a.name == b.name && a.kind == b.kind);
        if same {
            Ok(())
        } else {
            Err(MujocoError::OtherJoints {
                nominal: other.model_name.clone(),
                nominal_count: other.joints.len(),
                nominal_joints: describe(other),
                arm: self.model_name.clone(),
                arm_count: self.joints.len(),
                arm_joints: describe(self),
            })
        }
    }

    /// Every joint's reference stays within its range (limited joints; sine: offset ± amplitude).
    pub fn check_reference(&self, reference: &ArmReference) -> Result<(), MujocoError> {
        for (i, j) in self.joints.iter().enumerate() {
            if let (Some((lo, hi)), Some((min, max))) = (j.range, reference.bounds(i)) {
                if min < lo || max > hi {
                    return Err(MujocoError::ReferenceOutOfRange { joint: j.name.clone(), min, max, lo, hi });
                }
            }
        }
        Ok(())
    }
}

/// Relative tolerance on a sample time being a whole number of timesteps: a sample time written in a
/// TOML file as a decimal is a few ulps off the product.
pub const SAMPLE_TIME_TOLERANCE: f64 = 1e-6;

/// The MuJoCo FMU's plant (`mj_step` on the MJCF, inputs held) as an n-joint [`ArmPlant`] of the
/// controlled joints: their torques go through their actuators or to `qfrc_applied` ([`crate::layout`]),
/// the disturbance `F(t)` (trial-local time) is subtracted on every controlled joint as in the plant FMU
/// of the project's arm, the scene's joints start at `qpos0` at rest every trial and get no torque, and
/// one [`ArmPlant::step`] is one MJCF timestep, or the controller's sample time
/// ([`MujocoArmPlant::with_sample_time`]: an integer number of timesteps, the torques held). The contacts
/// the arm's bodies make are counted per trial ([`MujocoArmPlant::contacts`]).
pub struct MujocoArmPlant {
    plant: Plant,
    /// Index of each controlled joint in the plant's joints.
    index: Vec<usize>,
    /// Whole timesteps per [`ArmPlant::step`].
    timesteps: u32,
    q: Vec<f64>,
    dq: Vec<f64>,
    events: Vec<String>,
    /// Samples into the running trial, and trials started.
    sample: u64,
    trials: u64,
    /// Per trial started, the arm's contacts.
    contacts: Vec<ContactCount>,
    /// A step was tried (it may have failed).
    steps_tried: bool,
}

impl MujocoArmPlant {
    /// The plant of `model` for the joints of `arm` (found in `model` by name), with `disturbance` on
    /// each of them.
    pub fn new(
        mut model: MjModel,
        arm: &ControlledArm,
        disturbance: Disturbance,
    ) -> Result<MujocoArmPlant, MujocoError> {
        let bodies = arm.bodies(&model);
        // The equalities that would hold the arm at a mocap body, switched off (every trial's
        // mj_resetData starts from eq_active0). Found again in this model: it may be another copy.
        for driver in mocap_drivers(&model, &bodies) {
            model.eq_active0_mut()[driver.id] = false;
        }
        let mut plant = Plant::new(model, false)?;
        plant.settings.disturbance = disturbance;
        let index: Vec<usize> = arm
            .joints
            .iter()
            .map(|j| {
                plant
                    .layout()
                    .joints
                    .iter()
                    .position(|p| p.element == j.name)
                    .ok_or_else(|| MujocoError::PlantLacksJoint { joint: j.name.clone() })
            })
            .collect::<Result<_, _>>()?;
        let all = plant.layout().joints.len();
        // The pulse on the controlled joints only: the scene's get none.
        let amplitude = (0..all).map(|k| if index.contains(&k) { disturbance.amplitude } else { 0.0 }).collect();
        plant.set_joint_disturbance(fosmc::JointDisturbance { pulse: disturbance, amplitude })?;
        plant.count_contacts(bodies);
        // The scene's joints at rest at qpos0 every trial.
        for (k, joint) in plant.layout().joints.clone().iter().enumerate() {
            (plant.settings.q0[k], plant.settings.dq0[k]) = (joint.qpos0, 0.0);
        }
        let n = index.len();
        Ok(MujocoArmPlant {
            plant,
            index,
            timesteps: 1,
            q: vec![0.0; n],
            dq: vec![0.0; n],
            events: Vec::new(),
            sample: 0,
            trials: 0,
            contacts: Vec::new(),
            steps_tried: false,
        })
    }

    /// The disturbance pulse with its own peak on each joint (`disturbance.amplitude`: one per joint, or
    /// empty for the pulse's amplitude on every joint), e.g. [`fosmc::SizedGains::disturbance`].
    pub fn with_joint_disturbance(
        mut self,
        disturbance: fosmc::JointDisturbance,
    ) -> Result<MujocoArmPlant, MujocoError> {
        disturbance.validate(self.q.len())?;
        self.plant.settings.disturbance = disturbance.pulse;
        // One amplitude per controlled joint, placed at that joint in the model's joints (a scene's joints
        // are not disturbed).
        let mut per_joint = vec![0.0; self.plant.layout().joints.len()];
        for (k, &i) in self.index.iter().enumerate() {
            per_joint[i] = disturbance.amplitude.get(k).copied().unwrap_or(disturbance.pulse.amplitude);
        }
        self.plant.set_joint_disturbance(fosmc::JointDisturbance { pulse: disturbance.pulse, amplitude: per_joint })?;
        Ok(self)
    }

    /// Each [`ArmPlant::step`] advances by `sample_time`, a positive integer multiple of the MJCF's
    /// timestep (relative tolerance [`SAMPLE_TIME_TOLERANCE`]), with the torques held.
    pub fn with_sample_time(mut self, sample_time: f64) -> Result<MujocoArmPlant, MujocoError> {
        let dt = self.plant.layout().timestep;
        let n = (sample_time / dt).round();
        if !(n >= 1.0 && n <= f64::from(u32::MAX) && (sample_time - n * dt).abs() <= SAMPLE_TIME_TOLERANCE * dt) {
            return Err(MujocoError::InvalidValue {
                field: "sample_time".into(),
                value: format!("{sample_time} s"),
                expected: format!(
                    "a positive integer multiple of the MJCF's timestep {dt} s, <option timestep=...>: the plant advances \
                     one sample by whole mj_step calls"
                ),
            });
        }
        self.timesteps = n as u32;
        Ok(self)
    }

    /// Per trial started (1-based order), the contacts the arm's bodies made with each other or the
    /// scene: `mj_step`s with a contact, and the first.
    pub fn contacts(&self) -> &[ContactCount] {
        &self.contacts
    }

    /// Trial (1-based) and trial-local time \[s\] of the sample the plant is at.
    pub fn position(&self) -> (u64, f64) {
        // Rounded to the nanosecond: a product of the sample count and the timestep prints with a tail of
        // rounding digits otherwise (0.17400000000000002 s).
        let t = self.sample as f64 * f64::from(self.timesteps) * self.plant.layout().timestep;
        (self.trials.max(1), (t * 1e9).round() / 1e9)
    }

    /// A trial was started (the plant was reset at least once).
    pub fn started(&self) -> bool {
        self.trials > 0
    }

    /// The controlled joint (index) a MuJoCo dof address belongs to.
    pub fn joint_of_dof(&self, dof: usize) -> Option<usize> {
        self.index.iter().position(|&k| self.plant.layout().joints[k].dof == dof)
    }

    /// The controlled joint (index) the plant's last failed step names, if it names one: the dof of a
    /// MuJoCo instability, or the joint whose state is not finite.
    pub fn failed_joint(&self) -> Option<usize> {
        match self.plant.last_failure()? {
            crate::plant::StepFailure::Unstable { dof: Some(dof), .. } => self.joint_of_dof(*dof),
            crate::plant::StepFailure::Unstable { actuator: Some(a), .. } => self
                .index
                .iter()
                .position(|&k| self.plant.layout().joints[k].drive.as_ref().is_some_and(|d| d.actuator == *a)),
            crate::plant::StepFailure::NonFinite { joint } => self.index.iter().position(|k| k == joint),
            _ => None,
        }
    }

    /// Whether the plant took a step since it was made (a failure before is one of the setup).
    pub fn stepped(&self) -> bool {
        self.trials > 1 || self.sample > 0 || self.steps_tried
    }

    fn read_state(&mut self) {
        for (j, &k) in self.index.iter().enumerate() {
            self.q[j] = self.plant.q(k);
            self.dq[j] = self.plant.dq(k);
        }
    }

    fn drain_contacts(&mut self) {
        if let (Some(c), Some(last)) = (self.plant.take_contacts(), self.contacts.last_mut()) {
            last.steps += c.steps;
            if last.first.is_none() {
                last.first = c.first;
            }
        }
    }
}

fn library_error(e: crate::plant::PlantError) -> fosmc::Error {
    fosmc::Error::Config(e.to_string())
}

impl ArmPlant for MujocoArmPlant {
    fn dof(&self) -> usize {
        self.q.len()
    }

    fn reset(&mut self, q: &[f64], dq: &[f64]) -> fosmc::Result<()> {
        fosmc::nominal::check_len("q", q, self.q.len())?;
        fosmc::nominal::check_len("dq", dq, self.q.len())?;
        for (j, &k) in self.index.iter().enumerate() {
            self.plant.settings.q0[k] = q[j];
            self.plant.settings.dq0[k] = dq[j];
        }
        self.plant.settings.trial_length = 0.0;
        self.plant.initialize().map_err(library_error)?;
        let _ = self.plant.take_contacts();
        self.trials += 1;
        self.sample = 0;
        self.contacts.push(ContactCount::default());
        self.read_state();
        Ok(())
    }

    fn state(&self) -> (&[f64], &[f64]) {
        (&self.q, &self.dq)
    }

    fn step(&mut self, tau: &[f64]) -> fosmc::Result<()> {
        fosmc::nominal::check_len("tau", tau, self.q.len())?;
        self.steps_tried = true;
        for (j, &k) in self.index.iter().enumerate() {
            self.plant.qfrc[k] = tau[j];
        }
        // Whole timesteps, as the MuJoCo FMU takes them on its grid for a master at the sample time.
        let dt = self.plant.layout().timestep;
        let stepped = (0..self.timesteps).try_for_each(|_| self.plant.advance(0.0, dt, true, &mut self.events));
        let ended = self.plant.end_step();
        self.drain_contacts();
        stepped.and(ended).map_err(library_error)?;
        self.events.clear();
        self.sample += 1;
        self.read_state();
        Ok(())
    }
}
