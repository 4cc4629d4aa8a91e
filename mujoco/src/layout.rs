//! What the FMU exposes of a compiled MJCF model: its actuators, hinge and slide joints and sensors,
//! named by the rules below, or a refusal that names the element the FMU cannot represent.
//!
//! **Rules** (the MuJoCo FMU's variable table, `fosmc_mujoco_fmu::model` in `fmu/mujoco`, is built from these):
//! - each actuator: an input, its `ctrl`, named after the actuator (a model may have none: many arm
//!   MJCFs, URDF conversions among them, declare no actuator, and are driven through `qfrc_<j>` alone);
//! - each hinge or slide joint `j`: an input `qfrc_<j>`, the generalised force on the joint: through the
//!   joint's actuator where it has one (the first with a joint transmission on it: its `ctrl` gets
//!   `qfrc_<j> / (gear × gain)` added to the actuator's own input, so that MuJoCo's ctrlrange and
//!   forcerange clamp it), else added to `qfrc_applied`; outputs `q_<j>` and `dq_<j>` (`qpos`, `qvel`),
//!   parameters `q_<j>_0` and `dq_<j>_0` (the initial state of every trial; start values: for the
//!   joints a torque controller drives by default, [`Layout::default_controlled`], the default reference
//!   of the arm controller at t = 0, [`Layout::default_reference`], so that a plant and a controller FMU
//!   of the same MJCF start on the reference with their defaults; for the others `qpos0` at rest);
//! - servo actuators (`position`, `velocity`, `general` with a bias) on a joint are **switched off for
//!   torque control**: the plant compiles each into a motor on the same gear (gain 1, no bias, its
//!   ctrlrange, a setpoint range, dropped, its forcerange kept as the torque limit), so a servo never
//!   fights the torque on `qfrc_<j>`; an actuator with activation dynamics is left as it is and its
//!   joint's `qfrc_<j>` goes to `qfrc_applied` ([`Joint::blocked`] says why);
//! - each free or ball joint `j` (an object of the scene): outputs `q_<j>_x`, `_y`, `_z` (free only),
//!   `q_<j>_qw` … `q_<j>_qz` (the quaternion) and `dq_<j>_1` … (one per dof), no input: it starts at
//!   `qpos0` at rest every trial;
//! - each sensor `s`: an output `s` if it has one value, else `s_1` … `s_<dim>`;
//! - an element without a name is called `<kind><id>` with MuJoCo's 0-based id: `actuator0`, `joint1`,
//!   `sensor2`;
//! - with the project's arm (`--plant-compat`) the joints' outputs and initial-state parameters take
//!   the plant FMU's names instead (`q1`, `q2`, `dq1`, `dq2`, `q1_0` … `dq2_0`, joints in MuJoCo's order),
//!   and nothing is routed or switched off (the plant FMU's inputs `tau1`, `tau2` and `qfrc_<j>` as they are).
//!
//! **Refused**: a model with neither an
//! actuator nor a hinge or slide joint (the FMU would have no input), two variables with the same name (e.g. an actuator and a sensor both called `x`, or an element named
//! like another's generated name), and, with `--plant-compat`, a model that is not the project's arm.

use crate::error::MujocoError;
use fosmc::{ArmReference, JointReference, Reference};
use mujoco_rs::mujoco_c::{mjtBias, mjtDyn, mjtGain, mjtIntegrator, mjtJoint, mjtTrn};
use mujoco_rs::prelude::*;

/// Hinge or slide: what the units of its position, velocity and force are.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum JointKind {
    Hinge,
    Slide,
}

impl JointKind {
    /// Units of position, velocity and generalised force.
    pub fn units(self) -> (&'static str, &'static str, &'static str) {
        match self {
            JointKind::Hinge => ("rad", "rad/s", "N.m"),
            JointKind::Slide => ("m", "m/s", "N"),
        }
    }

    pub fn name(self) -> &'static str {
        match self {
            JointKind::Hinge => "hinge",
            JointKind::Slide => "slide",
        }
    }
}

/// One hinge or slide joint and its variable names.
#[derive(Debug, Clone, PartialEq)]
pub struct Joint {
    /// MJCF name (or `joint<id>`).
    pub element: String,
    /// MuJoCo's joint id.
    pub id: usize,
    pub kind: JointKind,
    /// Address in `qpos` and in `qvel` (= `qfrc_applied`).
    pub qpos: usize,
    pub dof: usize,
    /// Variable names: position, velocity, applied force, initial position, initial velocity.
    pub q: String,
    pub dq: String,
    pub qfrc: String,
    pub q0: String,
    pub dq0: String,
    /// `qpos0` of the joint (the model's rest pose).
    pub qpos0: f64,
    /// `[lo, hi]` of a limited joint (`jnt_range`).
    pub range: Option<(f64, f64)>,
    /// How a generalised force `qfrc_<joint>` reaches the joint: through its actuator, or (none)
    /// as MuJoCo's `qfrc_applied`.
    pub drive: Option<Drive>,
    /// The largest |generalised force| the model lets the joint's actuator exert (the tightest of
    /// ctrlrange × gear, forcerange × gear and the joint's actuatorfrcrange that apply); None: no limit.
    pub torque_limit: Option<f64>,
    /// Why no torque can be routed to this joint although an actuator drives it (an actuator with an
    /// activation state: a filter, an integrator, a muscle); None when it can.
    pub blocked: Option<String>,
    /// An actuator with a joint transmission drives it.
    pub actuated: bool,
}

/// The actuator a joint's generalised force goes through: `ctrl = qfrc / torque_per_ctrl` (added to the
/// actuator's own input), so that MuJoCo's clamping of ctrl and force applies to it.
#[derive(Debug, Clone, PartialEq)]
pub struct Drive {
    /// Actuator id (its `ctrl` address).
    pub actuator: usize,
    /// The actuator's name (or `actuator<id>`).
    pub name: String,
    /// Generalised force per unit of ctrl: gear × gain.
    pub torque_per_ctrl: f64,
    /// The servo kind (`position`, `velocity`, `general with a bias`) this actuator was before the plant
    /// switched it off for torque control (a motor on the same gear, its forcerange kept); None: a motor.
    pub switched_off_servo: Option<&'static str>,
}

/// A free or ball joint: several `qpos` per joint (a quaternion), outputs only, never controlled.
#[derive(Debug, Clone, PartialEq)]
pub struct MultiJoint {
    /// MJCF name (or `joint<id>`).
    pub element: String,
    /// `free` or `ball`.
    pub kind: &'static str,
    pub qpos: usize,
    pub dof: usize,
    /// Output names: one per `qpos` (`q_<j>_x`, …, `q_<j>_qw`, …) and one per dof (`dq_<j>_1`, …).
    pub q: Vec<String>,
    pub dq: Vec<String>,
}

/// One actuator: an input, its `ctrl`.
#[derive(Debug, Clone, PartialEq)]
pub struct Actuator {
    /// MJCF name (or `actuator<id>`), the variable name too.
    pub name: String,
    /// Address in `ctrl` (MuJoCo's actuator id).
    pub id: usize,
    /// Unit of `ctrl` when it is a generalised force: a direct motor (no dynamics, gain 1, no bias,
    /// gear 1) on a joint; else none (MuJoCo does not know what ctrl means).
    pub unit: Option<&'static str>,
    /// What it drives, for the description.
    pub target: String,
}

/// One sensor: one output per scalar value.
#[derive(Debug, Clone, PartialEq)]
pub struct Sensor {
    /// MJCF name (or `sensor<id>`).
    pub element: String,
    /// Address of its first value in `sensordata`.
    pub adr: usize,
    /// Output names, one per value.
    pub names: Vec<String>,
}

/// What the FMU exposes of a model.
#[derive(Debug, Clone, PartialEq)]
pub struct Layout {
    /// The MJCF's `<mujoco model="...">`.
    pub model_name: String,
    /// The MJCF's `timestep` \[s\].
    pub timestep: f64,
    pub actuators: Vec<Actuator>,
    pub joints: Vec<Joint>,
    /// Free and ball joints (objects in the arm's scene): simulated, their state an output.
    pub multi_joints: Vec<MultiJoint>,
    pub sensors: Vec<Sensor>,
    /// The project's arm with the plant FMU's names and disturbance (`--plant-compat`).
    pub plant_compat: bool,
    /// The keyframe the rest pose `qpos0` is ([`crate::keyframe::rest_keyframe`]: its name, or
    /// `#<index>`), if it is one.
    pub rest_keyframe: Option<String>,
    /// What the kinematic pass along the default reference found and did
    /// ([`crate::keyframe::fit_swing_to_scene`]).
    pub reference_fit: crate::keyframe::ReferenceFit,
    /// One sine per joint ([`Layout::default_reference`]).
    default_reference: ArmReference,
}

/// Names the FMU itself uses (parameters and constants besides the model's).
pub const OWN_NAMES: &[&str] = &[
    "step_size",
    "trial_length",
    "steps_per_trial",
    "library_version",
    "mujoco_version",
    "mjcf_sha256",
    "disturbance_enabled",
    "disturbance_amplitude",
    "disturbance_centre",
    "disturbance_width",
];

/// The MJCF name of element `id` of `kind`, or `<prefix><id>` when it has none.
pub(crate) fn element_name(model: &MjModel, kind: MjtObjBase, prefix: &str, id: usize) -> String {
    match model.id_to_name(kind, id) {
        Some(name) if !name.is_empty() => name.to_string(),
        _ => format!("{prefix}{id}"),
    }
}

impl Layout {
    /// The layout of `model`, or why the FMU cannot represent it (naming the element).
    pub fn of(model: &MjModel, plant_compat: bool) -> Result<Layout, MujocoError> {
        let mut joints = Vec::new();
        let mut multi_joints = Vec::new();
        for (id, ty) in model.jnt_type().iter().enumerate() {
            let element = element_name(model, MjtObjBase::mjOBJ_JOINT, "joint", id);
            let kind = match ty {
                mjtJoint::mjJNT_HINGE => JointKind::Hinge,
                mjtJoint::mjJNT_SLIDE => JointKind::Slide,
                other => {
                    if plant_compat {
                        return Err(MujocoError::CompatMultiJoint { element, id });
                    }
                    // Position then quaternion (free), or the quaternion alone (ball); one velocity per dof.
                    let (kind, q_parts, nv): (&'static str, &[&str], usize) = if *other == mjtJoint::mjJNT_FREE {
                        ("free", &["x", "y", "z", "qw", "qx", "qy", "qz"], 6)
                    } else {
                        ("ball", &["qw", "qx", "qy", "qz"], 3)
                    };
                    multi_joints.push(MultiJoint {
                        q: q_parts.iter().map(|p| format!("q_{element}_{p}")).collect(),
                        dq: (1..=nv).map(|k| format!("dq_{element}_{k}")).collect(),
                        element,
                        kind,
                        qpos: model.jnt_qposadr()[id] as usize,
                        dof: model.jnt_dofadr()[id] as usize,
                    });
                    continue;
                }
            };
            let qpos = model.jnt_qposadr()[id] as usize;
            let dof = model.jnt_dofadr()[id] as usize;
            let (q, dq) = if plant_compat {
                (format!("q{}", id + 1), format!("dq{}", id + 1))
            } else {
                (format!("q_{element}"), format!("dq_{element}"))
            };
            let (drive, torque_limit, blocked) = drive_of(model, id, plant_compat);
            let actuated = (0..model.actuator_trntype().len()).any(|a| {
                model.actuator_trntype()[a] == mjtTrn::mjTRN_JOINT && model.actuator_trnid()[a][0] == id as i32
            });
            joints.push(Joint {
                id,
                actuated,
                drive,
                torque_limit,
                blocked,
                qfrc: format!("qfrc_{element}"),
                q0: format!("{q}_0"),
                dq0: format!("{dq}_0"),
                q,
                dq,
                element,
                kind,
                qpos,
                dof,
                qpos0: model.qpos0()[qpos],
                range: model.jnt_limited()[id].then(|| (model.jnt_range()[id][0], model.jnt_range()[id][1])),
            });
        }
        let nu = model.actuator_trntype().len();
        if nu == 0 && joints.is_empty() {
            return Err(MujocoError::NoInput);
        }
        let mut actuators = Vec::with_capacity(nu);
        for id in 0..nu {
            let name = element_name(model, MjtObjBase::mjOBJ_ACTUATOR, "actuator", id);
            let (unit, target) = actuator_unit(model, id, &joints);
            actuators.push(Actuator { name, id, unit, target });
        }
        let mut sensors = Vec::new();
        for id in 0..model.sensor_dim().len() {
            let element = element_name(model, MjtObjBase::mjOBJ_SENSOR, "sensor", id);
            let dim = model.sensor_dim()[id] as usize;
            let names =
                if dim == 1 { vec![element.clone()] } else { (1..=dim).map(|k| format!("{element}_{k}")).collect() };
            sensors.push(Sensor { adr: model.sensor_adr()[id] as usize, names, element });
        }
        let mut layout = Layout {
            model_name: model_name(model),
            timestep: model.opt().timestep,
            actuators,
            joints,
            multi_joints,
            sensors,
            plant_compat,
            rest_keyframe: None,
            reference_fit: crate::keyframe::ReferenceFit { scale: 1.0, ..Default::default() },
            default_reference: ArmReference::default(),
        };
        if plant_compat {
            layout.check_plant_compat(model)?;
            // The project's arm runs the paper's reference, not this one: the rule of a model without a
            // keyframe, and no pass through a scene it does not have.
            layout.default_reference = ArmReference {
                kind: Reference::Sine,
                joints: layout.joints.iter().map(|j| JointReference::fitting(j.range, j.qpos0)).collect(),
            };
        } else {
            let controlled = layout.default_controlled();
            let (reference, keyframe, fit) = crate::keyframe::default_reference(model, &layout.joints, &controlled)?;
            (layout.default_reference, layout.rest_keyframe, layout.reference_fit) = (reference, keyframe, fit);
        }
        layout.check_unique_names()?;
        Ok(layout)
    }

    /// The arm controller's default reference for these joints ([`crate::keyframe::default_reference`]:
    /// about the keyframe the rest pose is, or each fitted to its range about its `qpos0`
    /// ([`JointReference::fitting`]), the swing cut where it would meet the scene): the controller FMU's
    /// and `arm-experiment`'s default, and at t = 0 the plant FMU's default initial state. The one place
    /// both take it from.
    pub fn default_reference(&self) -> ArmReference {
        self.default_reference.clone()
    }

    /// The joints (indices into [`Layout::joints`]) a torque controller drives unless told otherwise: the
    /// actuated hinge and slide joints, or, in a model whose actuators drive none of them (no actuator
    /// at all, many arm MJCFs among them), every hinge and slide joint. The others (an object on slide
    /// joints, a door's hinge) are the scene's: simulated, left alone.
    pub fn default_controlled(&self) -> Vec<usize> {
        let actuated: Vec<usize> = (0..self.joints.len()).filter(|&j| self.joints[j].actuated).collect();
        if actuated.is_empty() {
            (0..self.joints.len()).collect()
        } else {
            actuated
        }
    }

    /// Every variable name with the element it comes from, in table order.
    pub fn names(&self) -> Vec<(String, String)> {
        let mut out: Vec<(String, String)> = OWN_NAMES
            .iter()
            .filter(|n| self.plant_compat || !n.starts_with("disturbance_"))
            .map(|n| (n.to_string(), "the FMU itself".to_string()))
            .collect();
        for a in &self.actuators {
            out.push((a.name.clone(), format!("actuator `{}` (id {})", a.name, a.id)));
        }
        for (id, j) in self.joints.iter().enumerate() {
            let by = format!("joint `{}` (id {id})", j.element);
            for n in [&j.q, &j.dq, &j.qfrc, &j.q0, &j.dq0] {
                out.push((n.clone(), by.clone()));
            }
        }
        for j in &self.multi_joints {
            for n in j.q.iter().chain(&j.dq) {
                out.push((n.clone(), format!("{} joint `{}`", j.kind, j.element)));
            }
        }
        for (id, s) in self.sensors.iter().enumerate() {
            for n in &s.names {
                out.push((n.clone(), format!("sensor `{}` (id {id})", s.element)));
            }
        }
        out
    }

    fn check_unique_names(&self) -> Result<(), MujocoError> {
        let mut seen: std::collections::HashMap<String, String> = std::collections::HashMap::new();
        for (name, by) in self.names() {
            if let Some(first) = seen.get(&name) {
                return Err(MujocoError::DuplicateName { name, first: first.clone(), second: by });
            }
            seen.insert(name, by);
        }
        Ok(())
    }

    /// `--plant-compat`: the model must be the project's arm as SPEC §6 pins it, so that the plant FMU's
    /// names mean the same: two hinge joints, actuators `tau1` and `tau2` driving them directly with
    /// gear 1, RK4.
    fn check_plant_compat(&self, model: &MjModel) -> Result<(), MujocoError> {
        let fail = |why: String| Err(MujocoError::NotTheProjectsArm { why });
        if self.joints.len() != 2 || self.joints.iter().any(|j| j.kind != JointKind::Hinge) {
            let kinds: Vec<_> = self.joints.iter().map(|j| format!("{} `{}`", j.kind.name(), j.element)).collect();
            return fail(format!("expected exactly two hinge joints, found [{}]", kinds.join(", ")));
        }
        let names: Vec<_> = self.actuators.iter().map(|a| a.name.as_str()).collect();
        if names != ["tau1", "tau2"] {
            return fail(format!("expected the actuators `tau1`, `tau2` in this order, found {names:?}"));
        }
        for (a, j) in self.actuators.iter().zip(&self.joints) {
            if a.unit != Some("N.m") || a.target != format!("joint `{}`", j.element) {
                return fail(format!(
                    "actuator `{}` must be a direct motor (gear 1, no dynamics, gain 1, no bias) on joint `{}`; it drives {}",
                    a.name, j.element, a.target
                ));
            }
        }
        if model.opt().integrator != mjtIntegrator::mjINT_RK4 as i32 {
            return fail(format!("expected integrator RK4, found integrator {}", model.opt().integrator));
        }
        Ok(())
    }
}

/// `<mujoco model="...">`: the first 0-terminated string of MuJoCo's names.
fn model_name(model: &MjModel) -> String {
    let bytes: Vec<u8> = model.names().iter().take_while(|&&c| c != 0).map(|&c| c as u8).collect();
    String::from_utf8_lossy(&bytes).into_owned()
}

/// (unit of ctrl, what the actuator drives).
fn actuator_unit(model: &MjModel, id: usize, joints: &[Joint]) -> (Option<&'static str>, String) {
    let trn = model.actuator_trntype()[id];
    let target_id = model.actuator_trnid()[id][0];
    if trn != mjtTrn::mjTRN_JOINT || target_id < 0 {
        return (None, format!("a {trn:?} transmission"));
    }
    let Some(joint) = joints.iter().find(|j| j.id == target_id as usize) else {
        return (
            None,
            format!(
                "a {} joint",
                if model.jnt_type()[target_id as usize] == mjtJoint::mjJNT_FREE { "free" } else { "ball" }
            ),
        );
    };
    let target = format!("joint `{}`", joint.element);
    let gear = model.actuator_gear()[id];
    let direct = model.actuator_dyntype()[id] == mjtDyn::mjDYN_NONE
        && model.actuator_gaintype()[id] == mjtGain::mjGAIN_FIXED
        && model.actuator_gainprm()[id][0] == 1.0
        && model.actuator_biastype()[id] == mjtBias::mjBIAS_NONE
        && gear[0] == 1.0;
    (direct.then(|| joint.kind.units().2), target)
}

/// The servo kind of actuator `id` (`position`, `velocity`, `general with a bias`), None for a motor
/// (no bias). A servo's bias pulls the joint to its ctrl setpoint: under torque control it would fight
/// the controller, so the plant switches it off ([`crate::ffi::make_motor`]).
pub fn servo_kind(model: &MjModel, id: usize) -> Option<&'static str> {
    if model.actuator_biastype()[id] == mjtBias::mjBIAS_NONE {
        return None;
    }
    let (gain, bias) = (model.actuator_gainprm()[id], model.actuator_biasprm()[id]);
    let affine = model.actuator_gaintype()[id] == mjtGain::mjGAIN_FIXED
        && model.actuator_biastype()[id] == mjtBias::mjBIAS_AFFINE;
    Some(if affine && bias[0] == 0.0 && bias[1] == -gain[0] && gain[0] != 0.0 {
        "position"
    } else if affine && bias[0] == 0.0 && bias[1] == 0.0 && bias[2] == -gain[0] && gain[0] != 0.0 {
        "velocity"
    } else {
        "general with a bias"
    })
}

/// The symmetric limit of a range `[lo, hi]` scaled by `scale`: the largest |x| both signs reach.
fn symmetric(range: [f64; 2], scale: f64) -> f64 {
    (range[0] * scale).abs().min((range[1] * scale).abs()) * if range[0] < 0.0 && range[1] > 0.0 { 1.0 } else { 0.0 }
}

/// How joint `joint` is driven (the first actuator with a joint transmission on it, MuJoCo's order), its
/// torque limit, and why a torque cannot be routed through its actuator (activation dynamics). The
/// project's arm (`plant_compat`) keeps its own inputs: nothing is routed.
fn drive_of(model: &MjModel, joint: usize, plant_compat: bool) -> (Option<Drive>, Option<f64>, Option<String>) {
    let (trn, trnid) = (model.actuator_trntype(), model.actuator_trnid());
    let mut limit: Option<f64> = None;
    let mut tighten = |l: f64| limit = Some(limit.map_or(l, |x: f64| x.min(l)));
    if model.jnt_actfrclimited()[joint] {
        tighten(symmetric(model.jnt_actfrcrange()[joint], 1.0));
    }
    let Some(a) = (0..trn.len()).find(|&a| trn[a] == mjtTrn::mjTRN_JOINT && trnid[a][0] == joint as i32) else {
        return (None, limit, None);
    };
    let name = element_name(model, MjtObjBase::mjOBJ_ACTUATOR, "actuator", a);
    if plant_compat {
        return (None, limit, None);
    }
    if model.actuator_dyntype()[a] != mjtDyn::mjDYN_NONE || model.actuator_actadr()[a] >= 0 {
        return (None, limit, Some(format!(
            "actuator `{name}` (id {a}) on it has activation dynamics ({:?}): a torque cannot be passed through it sample by \
             sample; replace it in the MJCF by <motor joint=\"{}\" gear=\"...\" ctrlrange=\"...\"/>, or leave the joint out \
             of the controlled joints",
            model.actuator_dyntype()[a],
            element_name(model, MjtObjBase::mjOBJ_JOINT, "joint", joint)
        )));
    }
    let gear = model.actuator_gear()[a][0];
    let servo = servo_kind(model, a);
    // A switched-off servo is a motor of gain 1 on its gear; a motor keeps its gain.
    let gain = if servo.is_some() { 1.0 } else { model.actuator_gainprm()[a][0] };
    let motor_like = servo.is_some() || model.actuator_gaintype()[a] == mjtGain::mjGAIN_FIXED;
    if !motor_like || gear * gain == 0.0 {
        return (None, limit, Some(format!(
            "actuator `{name}` (id {a}) on it is not a motor (gain type {:?}, gear {gear}, gain {gain}): its force is not a \
             fixed multiple of ctrl; replace it by a <motor>, or leave the joint out of the controlled joints",
            model.actuator_gaintype()[a]
        )));
    }
    // ctrlrange bounds a motor's torque (a servo's ctrlrange is a setpoint range: it is dropped with the servo).
    if servo.is_none() && model.actuator_ctrllimited()[a] {
        tighten(symmetric(model.actuator_ctrlrange()[a], gear * gain));
    }
    if model.actuator_forcelimited()[a] {
        tighten(symmetric(model.actuator_forcerange()[a], gear));
    }
    (Some(Drive { actuator: a, name, torque_per_ctrl: gear * gain, switched_off_servo: servo }), limit, None)
}
