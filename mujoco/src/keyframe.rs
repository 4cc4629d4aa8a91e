//! The arm's rest pose and its default reference in its scene.
//!
//! **Rest pose.** An MJCF's `<keyframe>` holds the poses its author meant the model to start from (a
//! Franka Panda's home pose in a kitchen, its fourth joint bent, away from the furniture), while `qpos0`
//! is often all zeros, a pose that may lie outside a joint's range. [`load_model_at`] makes the chosen
//! keyframe's `qpos` the compiled model's `qpos0`, so that everything that starts from `qpos0` starts
//! there: the plant's every trial (`mj_resetData`, the scene's free and passive joints included), the
//! nominal model's scene, and the default reference's centre. The choice ([`KEYFRAME_HELP`]) is the
//! first keyframe by default ([`FIRST_KEYFRAME`]), a keyframe by name or 0-based index, or none
//! ([`NO_KEYFRAME`]: `qpos0` as compiled). The keyframe's velocities, controls and mocap poses are not
//! used: the scene starts at rest and a servo's setpoint means nothing once it is switched off.
//!
//! **The geometry stays the MJCF's.** MuJoCo measures a hinge's angle and a slide's displacement from
//! `qpos0` (`mj_kinematics` turns a hinge by `qpos − qpos0`), so moving `qpos0` alone would move the
//! arm: at `qpos` = the keyframe it would stand where the MJCF draws it at `qpos0`, not at its keyframe
//! pose (the ALOHA's two arms, drawn reaching into each other at zero, would start inside each other).
//! [`apply_keyframe`] therefore also turns (a hinge) or shifts (a slide) the frame of each joint's
//! body by the joint's change of `qpos0` about the joint's own anchor and axis, which keeps every body's
//! pose at every `qpos` what MuJoCo computes for the MJCF as written (tested to 1e-12 against the model
//! as written at the same `qpos`). That is exact for the first joint of a body; a keyframe that moves a later
//! joint of a body with several (the turns would not commute) is refused, naming the joint
//! ([`KeyframeError::LaterJointOfBody`]). Free and ball joints are absolute in MuJoCo: nothing to keep.
//!
//! **Default reference about a keyframe** ([`about_keyframe`]): when the rest pose is one of the model's
//! keyframes, each joint swings about its keyframe value, the default sine's amplitude cut to a quarter
//! of its range and to half the distance to its nearer limit, `A = min(0.5, w/4, d/2)`: a joint the
//! keyframe holds at a limit (a Panda's home pose holds joint 2 there, its fingers closed) barely moves,
//! rather than have its centre moved, which would move the arm off the pose its author chose for it in
//! its scene. Without a keyframe the rule is [`fosmc::JointReference::fitting`].
//!
//! **The swing in the scene** ([`fit_swing_to_scene`]): before any run, a kinematic pass along the
//! default reference (one period of the slowest joint's sine, [`SWING_SAMPLES`] poses, `mj_forward` at
//! each, the scene at its rest pose) looks for contacts of the arm's bodies that the centre pose does not
//! already have; while it finds one, every controlled joint's amplitude is halved, at most
//! [`MAX_HALVINGS`] times. A swing still in contact after that is kept at its smallest and reported
//! ([`ReferenceFit::remaining`], naming the bodies), for the user to give a reference of their own.

use std::path::Path;

use fosmc::{ArmReference, JointReference};
use mujoco_rs::prelude::*;
use mujoco_rs::wrappers::fun::utility::{mju_axis_angle_2_quat, mju_mul_quat, mju_normalize_4, mju_rot_vec_quat};

use crate::error::MujocoError;
use crate::layout::{element_name, Joint};

/// The keyframe choice that takes the MJCF's first keyframe (none if it has none): the default.
pub const FIRST_KEYFRAME: &str = "first";
/// The keyframe choice that keeps `qpos0` as MuJoCo compiled it.
pub const NO_KEYFRAME: &str = "none";
/// What a keyframe choice may be, for command-line help.
pub const KEYFRAME_HELP: &str = "`first` (the default: the MJCF's first keyframe, if it has one), `none` (qpos0 as \
                                 compiled), a keyframe's name, or its 0-based index";

/// Poses of the kinematic pass along one period of the default reference.
pub const SWING_SAMPLES: usize = 64;
/// How often the swing is halved at most while it meets the scene (to 1/64 of its amplitude).
pub const MAX_HALVINGS: u32 = 6;

/// A keyframe choice the model cannot meet.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum KeyframeError {
    /// No keyframe of that name or index.
    #[error("invalid value for `keyframe`: `{given}` (expected {KEYFRAME_HELP}; the MJCF's keyframes: {available})")]
    Unknown {
        /// The choice as given.
        given: String,
        /// The model's keyframes, as they can be named (`#<index>` for an unnamed one), or `none`.
        available: String,
    },
    /// The keyframe moves a hinge or slide joint that is not the first joint of its body: its rest
    /// pose cannot be made `qpos0` without changing the model's geometry (module docs).
    #[error(
        "keyframe `{keyframe}` moves joint `{joint}` ({from} -> {to}), which is not the first joint of body `{body}`: \
         MuJoCo measures a hinge or slide from qpos0, and this keyframe cannot be made the rest pose without \
         changing the model's geometry (expected a keyframe that leaves every later joint of a body at its \
         compiled qpos0; or run with `--keyframe none`)"
    )]
    LaterJointOfBody {
        /// The keyframe, as it can be named.
        keyframe: String,
        /// The joint's name (`joint<id>` if unnamed).
        joint: String,
        /// Its body's name (`body<id>` if unnamed).
        body: String,
        /// The compiled `qpos0` of the joint.
        from: f64,
        /// The keyframe's value.
        to: f64,
    },
}

/// How keyframe `k` named `name` is shown: its name, or `#k` when it has none.
fn shown(k: usize, name: &str) -> String {
    if name.is_empty() {
        format!("#{k}")
    } else {
        name.to_string()
    }
}

/// Make the keyframe `choice` names ([`KEYFRAME_HELP`]) the compiled `model`'s rest pose `qpos0`.
/// Returns the keyframe applied (its name, or `#<index>`), `None` when the choice applies none.
pub fn apply_keyframe(model: &mut MjModel, choice: &str) -> Result<Option<String>, KeyframeError> {
    let keys = crate::ffi::keyframes(model);
    let index = match choice {
        NO_KEYFRAME => return Ok(None),
        FIRST_KEYFRAME | "" if keys.is_empty() => return Ok(None),
        FIRST_KEYFRAME | "" => Some(0),
        name => keys
            .iter()
            .position(|(n, _)| n == name)
            .or_else(|| name.strip_prefix('#').unwrap_or(name).parse::<usize>().ok().filter(|&k| k < keys.len())),
    };
    let Some(k) = index else {
        let available = if keys.is_empty() {
            "none".to_string()
        } else {
            keys.iter().enumerate().map(|(k, (n, _))| shown(k, n)).collect::<Vec<_>>().join(", ")
        };
        return Err(KeyframeError::Unknown { given: choice.to_string(), available });
    };
    keep_geometry(model, &keys[k].1, &shown(k, &keys[k].0))?;
    crate::ffi::set_qpos0(model, &keys[k].1).expect("a keyframe's qpos has nq values");
    Ok(Some(shown(k, &keys[k].0)))
}

/// Before `qpos0` becomes `qpos`: turn or shift each hinge or slide joint's body frame by the joint's
/// change `δ = qpos − qpos0` about its own anchor and axis (module docs), so that a body's pose at any
/// `qpos` stays the one MuJoCo computes for the MJCF as written. In the body's frame MuJoCo moves a
/// hinge's body by `J(θ) = T(p) R(a, θ) T(−p)` (anchor p, axis a, θ = qpos − qpos0) and a slide's by
/// `T(a θ)`; with the frame `B' = B J(δ)` and `θ' = qpos − (qpos0 + δ)`, `B' J(θ') = B J(θ)`. For the
/// first joint of a body that holds whatever follows it; a later joint's `J(δ)` would have to pass the
/// earlier joints' turns, so a keyframe moving one is refused.
fn keep_geometry(model: &mut MjModel, qpos: &[f64], keyframe: &str) -> Result<(), KeyframeError> {
    let moves: Vec<(usize, f64)> = (0..model.jnt_type().len())
        .filter(|&j| matches!(model.jnt_type()[j], MjtJoint::mjJNT_HINGE | MjtJoint::mjJNT_SLIDE))
        .filter_map(|j| {
            let adr = model.jnt_qposadr()[j] as usize;
            let delta = qpos[adr] - model.qpos0()[adr];
            (delta != 0.0).then_some((j, delta))
        })
        .collect();
    for &(j, _) in &moves {
        let body = model.jnt_bodyid()[j] as usize;
        if model.body_jntadr()[body] as usize != j {
            let adr = model.jnt_qposadr()[j] as usize;
            return Err(KeyframeError::LaterJointOfBody {
                keyframe: keyframe.to_string(),
                joint: element_name(model, MjtObjBase::mjOBJ_JOINT, "joint", j),
                body: element_name(model, MjtObjBase::mjOBJ_BODY, "body", body),
                from: model.qpos0()[adr],
                to: qpos[adr],
            });
        }
    }
    for (j, delta) in moves {
        let body = model.jnt_bodyid()[j] as usize;
        let (anchor, axis) = (model.jnt_pos()[j], model.jnt_axis()[j]);
        let (pos, quat) = (model.body_pos()[body], model.body_quat()[body]);
        // MuJoCo's own quaternion arithmetic, the one its kinematics turns the bodies with.
        let (offset, turn) = if model.jnt_type()[j] == MjtJoint::mjJNT_HINGE {
            // p − R(a, δ) p: where the anchor's turn leaves the frame's origin (MuJoCo's axes are unit).
            let (mut turn, mut turned) = ([0.0; 4], [0.0; 3]);
            mju_axis_angle_2_quat(&mut turn, &axis, delta);
            mju_rot_vec_quat(&mut turned, &anchor, &turn);
            ([anchor[0] - turned[0], anchor[1] - turned[1], anchor[2] - turned[2]], turn)
        } else {
            ([axis[0] * delta, axis[1] * delta, axis[2] * delta], [1.0, 0.0, 0.0, 0.0])
        };
        let (mut shift, mut q) = ([0.0; 3], [0.0; 4]);
        mju_rot_vec_quat(&mut shift, &offset, &quat);
        model.body_pos_mut()[body] = [pos[0] + shift[0], pos[1] + shift[1], pos[2] + shift[2]];
        mju_mul_quat(&mut q, &quat, &turn);
        mju_normalize_4(&mut q);
        model.body_quat_mut()[body] = q;
    }
    Ok(())
}

/// Load `path` ([`crate::plant::load_model_raw`]) with the keyframe `choice` applied ([`apply_keyframe`]).
pub fn load_model_at(path: &Path, choice: &str) -> Result<MjModel, MujocoError> {
    let mut model = crate::plant::load_model_raw(path)?;
    apply_keyframe(&mut model, choice).map_err(|error| MujocoError::Keyframe { path: path.to_path_buf(), error })?;
    Ok(model)
}

/// The keyframe the compiled `model`'s rest pose is (its name, or `#<index>`): the first whose `qpos`
/// equals `qpos0` bit for bit; `None` if none does.
pub fn rest_keyframe(model: &MjModel) -> Option<String> {
    let qpos0 = model.qpos0();
    crate::ffi::keyframes(model)
        .iter()
        .enumerate()
        .find(|(_, (_, q))| q.as_slice() == qpos0)
        .map(|(k, (n, _))| shown(k, n))
}

/// The default sine of a joint with the range `range` (`None`: unlimited) about its keyframe value
/// `centre` (module docs): the centre is the keyframe value (clamped into the range), the amplitude
/// `A = min(0.5, w/4, d/2)` with `d` the centre's distance to the nearer limit, the step target
/// `S = min(1, w/4)` from the centre, upwards if it fits, else downwards, ω and φ the defaults.
pub fn about_keyframe(range: Option<(f64, f64)>, centre: f64) -> JointReference {
    let d = JointReference::default();
    let Some((lo, hi)) = range else {
        return JointReference { offset: centre, step: centre + d.step, ..d };
    };
    let offset = centre.clamp(lo, hi.max(lo));
    let (below, above) = (offset - lo, hi - offset);
    let quarter = (hi - lo).max(0.0) / 4.0;
    let amplitude = d.amplitude.min(quarter).min(0.5 * below.min(above));
    let size = d.step.min(quarter);
    // Up when it fits (the library's unit step is upwards), else down: one of the two sides holds at
    // least w/2 ≥ S.
    let step = if size <= above { offset + size } else { offset - size };
    JointReference { amplitude, offset, step, ..d }
}

/// What the kinematic pass along the default reference found ([`fit_swing_to_scene`]).
#[derive(Debug, Clone, PartialEq, Default)]
pub struct ReferenceFit {
    /// The factor every controlled joint's amplitude was multiplied by (1: the swing meets nothing).
    pub scale: f64,
    /// The first new contact of the full swing (the two bodies), if it met the scene.
    pub met: Option<(String, String)>,
    /// The contact still met at the smallest swing tried, if any (the reference then runs the arm into
    /// its scene: a reference of the user's own is needed).
    pub remaining: Option<(String, String)>,
    /// Why the pass could not run (MuJoCo's fatal error, e.g. an arena too small for the scene's
    /// contacts): the swing is then kept as the rule gives it, unchecked.
    pub unchecked: Option<String>,
}

impl ReferenceFit {
    /// One line for a report: what the pass found and did; `None` when the swing meets nothing.
    pub fn describe(&self) -> Option<String> {
        if let Some(why) = &self.unchecked {
            return Some(format!("the default reference's swing was not checked against the scene ({why})"));
        }
        let (a, b) = self.met.as_ref()?;
        Some(match &self.remaining {
            None => format!(
                "the default reference's swing met the scene (`{a}` against `{b}`, kinematic pass): every joint's amplitude \
                 scaled by {} so that it does not",
                self.scale
            ),
            Some((c, d)) => format!(
                "warning: the default reference runs the arm into its scene (`{c}` against `{d}`) even at {} of its swing: \
                 give a reference of your own (controller.reference)",
                self.scale
            ),
        })
    }
}

/// The bodies a joint of `joints` (ids) moves: its body and every body below it.
fn moved_bodies(model: &MjModel, joints: impl Iterator<Item = usize>) -> Vec<bool> {
    let parent = model.body_parentid();
    let mut moved = vec![false; parent.len()];
    for j in joints {
        moved[model.jnt_bodyid()[j] as usize] = true;
    }
    // Bodies come after their parents in MuJoCo's order.
    for b in 1..parent.len() {
        if moved[parent[b] as usize] {
            moved[b] = true;
        }
    }
    moved
}

/// The body pairs (lower id first) of the contacts in `data` that involve a body marked in `arm`.
fn arm_contacts(data: &crate::ffi::Data, arm: &[bool]) -> Vec<(usize, usize)> {
    let geom_body = data.model().geom_bodyid();
    let mut pairs = Vec::new();
    for c in data.contact() {
        // Only contacts that make a constraint (as the plant counts them, `exclude` = 0).
        if c.geom1 < 0 || c.geom2 < 0 || c.exclude != 0 {
            continue;
        }
        let (b1, b2) = (geom_body[c.geom1 as usize] as usize, geom_body[c.geom2 as usize] as usize);
        if arm[b1] || arm[b2] {
            pairs.push((b1.min(b2), b1.max(b2)));
        }
    }
    pairs
}

/// Shrink the swing of `reference` (one entry per joint of `joints`, sines) until the arm's bodies —
/// those the `controlled` joints (indices into `joints`) move — meet nothing along it that they do not
/// meet at its centre (module docs); only the controlled joints move, the others stay at `qpos0`.
pub fn fit_swing_to_scene(
    model: &MjModel,
    joints: &[Joint],
    controlled: &[usize],
    reference: &mut [JointReference],
) -> Result<ReferenceFit, MujocoError> {
    let mut fit = ReferenceFit { scale: 1.0, ..ReferenceFit::default() };
    if controlled.is_empty() {
        return Ok(fit);
    }
    let arm = moved_bodies(model, controlled.iter().map(|&i| joints[i].id));
    let copy = model.clone();
    let mut data = MjData::try_new(Box::new(copy)).map_err(|e| MujocoError::Allocation(e.to_string()))?;
    // The contacts at the pose `q` of the controlled joints (the others at qpos0).
    let mut contacts_at = |q: &[f64]| -> Result<Vec<(usize, usize)>, MujocoError> {
        crate::ffi::reset_data(&mut data)?;
        for (&i, &qi) in controlled.iter().zip(q) {
            data.qpos_mut()[joints[i].qpos] = qi;
        }
        crate::ffi::forward(&mut data)?;
        Ok(arm_contacts(&data, &arm))
    };
    let centre: Vec<f64> = controlled.iter().map(|&i| reference[i].offset).collect();
    let resting = contacts_at(&centre)?;
    let slowest = controlled.iter().map(|&i| reference[i].omega).filter(|w| *w > 0.0).fold(f64::INFINITY, f64::min);
    let period = if slowest.is_finite() { std::f64::consts::TAU / slowest } else { 0.0 };
    let mut first_new = |scale: f64| -> Result<Option<(usize, usize)>, MujocoError> {
        for k in 0..SWING_SAMPLES {
            let t = period * k as f64 / SWING_SAMPLES as f64;
            let q: Vec<f64> = controlled
                .iter()
                .map(|&i| {
                    let r = &reference[i];
                    r.offset + scale * r.amplitude * (r.omega * t + r.phase).sin()
                })
                .collect();
            if let Some(&pair) = contacts_at(&q)?.iter().find(|p| !resting.contains(p)) {
                return Ok(Some(pair));
            }
        }
        Ok(None)
    };
    let Some(met) = first_new(1.0)? else { return Ok(fit) };
    let body_name = |b| element_name(model, MjtObjBase::mjOBJ_BODY, "body", b);
    fit.met = Some((body_name(met.0), body_name(met.1)));
    let mut remaining = Some(met);
    for _ in 0..MAX_HALVINGS {
        fit.scale *= 0.5;
        remaining = first_new(fit.scale)?;
        if remaining.is_none() {
            break;
        }
    }
    fit.remaining = remaining.map(|(a, b)| (body_name(a), body_name(b)));
    for &i in controlled {
        reference[i].amplitude *= fit.scale;
    }
    Ok(fit)
}

/// The default reference of `joints` (every hinge and slide joint of the model, in order): about the
/// keyframe the rest pose is ([`about_keyframe`]) or fitted to each range ([`JointReference::fitting`]),
/// the swing of the `controlled` ones fitted to the scene ([`fit_swing_to_scene`]).
pub fn default_reference(
    model: &MjModel,
    joints: &[Joint],
    controlled: &[usize],
) -> Result<(ArmReference, Option<String>, ReferenceFit), MujocoError> {
    let keyframe = rest_keyframe(model);
    let mut refs: Vec<JointReference> = joints
        .iter()
        .map(|j| {
            if keyframe.is_some() {
                about_keyframe(j.range, j.qpos0)
            } else {
                JointReference::fitting(j.range, j.qpos0)
            }
        })
        .collect();
    // A pass MuJoCo cannot run (a fatal error) leaves the swing as the rule gives it: the run itself
    // reports the error where it matters, at its first step.
    let mut checked = refs.clone();
    let fit = match fit_swing_to_scene(model, joints, controlled, &mut checked) {
        Ok(fit) => {
            refs = checked;
            fit
        }
        Err(why) => ReferenceFit { scale: 1.0, unchecked: Some(why.to_string()), ..ReferenceFit::default() },
    };
    Ok((ArmReference { kind: fosmc::Reference::Sine, joints: refs }, keyframe, fit))
}
