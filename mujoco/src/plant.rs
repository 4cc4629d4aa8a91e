//! The simulation behind the FMU: an MJCF model compiled by MuJoCo, stepped by `mj_step` with the inputs
//! held, restarted from its initial state every trial, its whole integration state saved and restored
//! through `mj_getState`/`mj_setState`. Nothing here knows FMI; the MuJoCo FMU (`fosmc_mujoco_fmu::model`) puts a variable table on it.
//!
//! Every MuJoCo call that computes goes through the fatal-error guard of `crate::ffi`: a fatal MuJoCo
//! error (e.g. an arena too small for a step) is an error of the call, and the data stays marked invalid
//! (further steps refused) until a restart ([`Plant::initialize`]) or a restored state ([`Plant::restore`])
//! replaces it.

use std::path::Path;
use std::sync::Arc;

use mujoco_rs::mujoco_c::{mjtState, mjtWarning};
use mujoco_rs::prelude::*;
use serde::{Deserialize, Serialize};

use fosmc::Disturbance;

use crate::error::MujocoError;
use crate::ffi::{Data, FatalError};
use crate::layout::Layout;

/// What `mj_getState` saves: MuJoCo's complete integration state (time, qpos, qvel, act, history,
/// warmstart, ctrl, applied forces, equality flags, mocap, userdata, plugin state).
pub const STATE_SPEC: u32 = mjtState::mjSTATE_INTEGRATION as u32;

/// Warnings after which MuJoCo has changed the simulation by itself: `mj_checkPos`/`Vel`/`Acc` reset
/// the data to the model's default pose, a bad control is zeroed. The FMU makes them errors.
const RESETTING_WARNINGS: [mjtWarning; 4] =
    [mjtWarning::mjWARN_BADQPOS, mjtWarning::mjWARN_BADQVEL, mjtWarning::mjWARN_BADQACC, mjtWarning::mjWARN_BADCTRL];
const N_WARNINGS: usize = mjtWarning::mjNWARNING as usize;

/// The parameters: initial state, trial length, step, and (the project's arm only) the disturbance.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Settings {
    /// Initial position and velocity of each joint (layout order), every trial; by default the arm
    /// controller's default reference at t = 0 ([`Layout::default_reference`]).
    pub q0: Vec<f64>,
    pub dq0: Vec<f64>,
    /// Restart from the initial state every `trial_length` \[s\]; 0 = never.
    pub trial_length: f64,
    /// Must equal the MJCF's timestep \[s\] (the FMU does not change the model).
    pub step_size: f64,
    /// F(t) on every joint as `qfrc_applied -= F(t_n)` (trial-local t_n), held over the step. Disabled
    /// unless the model is the project's arm.
    pub disturbance: Disturbance,
}

/// Step, trial and initialisation counters.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
pub struct Counters {
    pub initialized: bool,
    /// `mj_step` calls since initialisation.
    pub steps: u64,
    /// `mj_step` calls into the running trial.
    pub step_in_trial: u64,
    /// Running trial (1-based).
    pub trial: u64,
}

impl Counters {
    const START: Counters = Counters { initialized: false, steps: 0, step_in_trial: 0, trial: 1 };
}

/// What `fmi2GetFMUstate` saves: MuJoCo's integration state plus everything of the FMU's own.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct PlantState {
    pub settings: Settings,
    pub ctrl: Vec<f64>,
    pub qfrc: Vec<f64>,
    pub counters: Counters,
    /// `mj_getState(STATE_SPEC)`.
    pub physics: Vec<f64>,
}

/// The contacts that involve the counted bodies ([`Plant::count_contacts`]).
#[derive(Debug, Clone, Default, PartialEq)]
pub struct ContactCount {
    /// `mj_step`s with at least one such contact.
    pub steps: u64,
    /// The first one: trial, trial-local time of the step's start \[s\], the two bodies.
    pub first: Option<FirstContact>,
}

/// What the plant refuses or where its simulation stopped, with the values involved (the messages the
/// FMUs log).
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum PlantError {
    /// Initial positions and velocities for another number of joints.
    #[error("the initial state has {q0} + {dq0} values, the model {joints} joints")]
    InitialStateSize { q0: usize, dq0: usize, joints: usize },
    /// A parameter outside its rule.
    #[error("invalid parameter `{name}` = {value}: {rule}")]
    InvalidParameter { name: String, value: f64, rule: String },
    /// The disturbance's parameters (the library's text, with the FMU's names).
    #[error("{0}")]
    Disturbance(String),
    #[error("the MuJoCo plant was not initialized")]
    NotInitialized,
    /// A step on data a fatal MuJoCo error left invalid.
    #[error("the MuJoCo data is invalid since `{since}`: reset the FMU or restore a saved FMU state first")]
    InvalidData { since: String },
    /// A fatal MuJoCo error, where it happened.
    #[error(
        "{error} (at trial {trial} t = {time} s, mj_step {step}); the MuJoCo data is invalid from here: reset the FMU \
         or restore a saved FMU state to go on"
    )]
    Fatal { error: FatalError, trial: u64, time: f64, step: u64 },
    /// A MuJoCo warning after which MuJoCo changed the simulation by itself (the warning, with its time).
    #[error(
        "{warning}; MuJoCo reset the simulation (or zeroed the control) by itself, so the FMU stops here rather than \
         continue from a state the master did not ask for"
    )]
    Unstable { warning: String },
    /// A joint's state not finite after a step.
    #[error("non-finite state after mj_step at trial {trial} t = {time} s: {q_name} = {q}, {dq_name} = {dq}")]
    NonFiniteState { trial: u64, time: f64, q_name: String, q: f64, dq_name: String, dq: f64 },
    /// A saved state that does not fit this model or is not consistent (what is wrong with it).
    #[error("{0}")]
    SavedState(String),
    /// MuJoCo's refusal of a saved state.
    #[error("the saved MuJoCo state is refused: {0}")]
    StateRefused(crate::ffi::SetStateError),
}

impl From<PlantError> for String {
    fn from(e: PlantError) -> String {
        e.to_string()
    }
}

/// Why the last step failed, as the plant knows it (the error's text says the same in words): what a
/// report needs to name the joint without reading the text.
#[derive(Debug, Clone, PartialEq)]
#[non_exhaustive]
pub enum StepFailure {
    /// A MuJoCo warning after which MuJoCo resets the simulation (`Nan, Inf or huge value in QACC`, …):
    /// the warning's name and the dof it names (MuJoCo's `lastinfo` for a bad qpos, qvel or qacc), or
    /// the actuator (a bad ctrl).
    Unstable { warning: &'static str, dof: Option<usize>, actuator: Option<usize> },
    /// A joint's position or velocity is not finite after the step (index into [`Layout::joints`]).
    NonFinite { joint: usize },
    /// A fatal MuJoCo error (an arena too small, …).
    Fatal,
}

/// The first contact counted.
#[derive(Debug, Clone, PartialEq)]
pub struct FirstContact {
    pub trial: u64,
    pub time: f64,
    pub bodies: (String, String),
}

#[derive(Debug, Clone, Default)]
struct ContactLog {
    bodies: Vec<bool>,
    count: ContactCount,
}

/// A compiled model with its data, inputs and parameters.
pub struct Plant {
    layout: Arc<Layout>,
    /// Owns its model ([`Data`]): a step shorter than the timestep sets `opt.timestep` for that step.
    data: Data,
    /// The fatal MuJoCo error after which `data` is invalid (a computation cut off half-way), until
    /// `mj_resetData` replaces it.
    invalid: Option<String>,
    pub settings: Settings,
    /// Inputs, held over each step: `ctrl` per actuator, applied generalised force per joint.
    pub ctrl: Vec<f64>,
    pub qfrc: Vec<f64>,
    /// The disturbance F(t) per joint (layout order: the pulse's shape and each joint's peak, 0 for a
    /// joint it leaves alone, e.g. the scene's); `None`: `settings.disturbance` on every joint.
    pub joint_disturbance: Option<fosmc::JointDisturbance>,
    /// Why the last step failed ([`Plant::last_failure`]).
    failure: Option<StepFailure>,
    /// The ctrl MuJoCo gets: the actuators' inputs plus the joints' routed generalised forces.
    ctrl_applied: Vec<f64>,
    /// Contact counting, when asked for ([`Plant::count_contacts`]).
    contacts: Option<ContactLog>,
    counters: Counters,
    /// round(trial_length / step_size), None = endless (set at initialisation).
    steps_per_trial: Option<u64>,
    /// Warnings MuJoCo raised in the last call (MuJoCo's own text), for the host's log.
    warnings: Vec<String>,
    /// MuJoCo's warning counters when the current communication step began (None between steps).
    warnings_at_start: Option<[i32; N_WARNINGS]>,
}

impl std::fmt::Debug for Plant {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("Plant").field("layout", &self.layout).field("settings", &self.settings).finish_non_exhaustive()
    }
}

/// Load `path` with MuJoCo's own loader, its first keyframe (if it has one) the rest pose `qpos0`
/// ([`crate::keyframe::load_model_at`] with [`crate::keyframe::FIRST_KEYFRAME`]).
pub fn load_model(path: &Path) -> Result<MjModel, MujocoError> {
    crate::keyframe::load_model_at(path, crate::keyframe::FIRST_KEYFRAME)
}

/// Load `path` with MuJoCo's own loader (assets relative to its folder), `qpos0` as compiled. MuJoCo's
/// error text on failure.
pub fn load_model_raw(path: &Path) -> Result<MjModel, MujocoError> {
    if !path.is_file() {
        return Err(MujocoError::NoSuchModel { path: path.to_path_buf() });
    }
    crate::ffi::no_log_file();
    crate::ffi::check_guard_layout()?;
    MjModel::from_xml(path).map_err(|e| MujocoError::Load { path: path.to_path_buf(), message: e.to_string() })
}

impl Plant {
    /// The plant of a compiled model, every parameter at its start value.
    pub fn new(model: MjModel, plant_compat: bool) -> Result<Plant, MujocoError> {
        let layout = Arc::new(Layout::of(&model, plant_compat)?);
        let mut model = model;
        for drive in layout.joints.iter().filter_map(|j| j.drive.as_ref()).filter(|d| d.switched_off_servo.is_some()) {
            crate::ffi::make_motor(&mut model, drive.actuator).ok_or_else(|| {
                MujocoError::Plant(format!("internal error: actuator `{}` could not be switched off", drive.name))
            })?;
        }
        let mut data = MjData::try_new(Box::new(model)).map_err(|e| MujocoError::Allocation(e.to_string()))?;
        let settings = if plant_compat {
            // The plant FMU's start values (SPEC §1, §2): the same defaults from the same library.
            let p = fosmc::experiment::PlantConfig::default();
            Settings {
                q0: p.initial_state.q.to_vec(),
                dq0: p.initial_state.dq.to_vec(),
                trial_length: fosmc::TwoLinkControllerConfig::default().trial_length,
                step_size: layout.timestep,
                disturbance: p.disturbance,
            }
        } else {
            // On the arm controller's default reference at t = 0 (fitted to the joint ranges), so that the
            // plant and controller FMUs of one MJCF run together on their defaults, e(0) = ė(0) = 0.
            let (mut q0, mut dq0) = layout.default_reference().initial_state().ok_or_else(|| {
                MujocoError::Plant("internal error: the default reference (a sine) has no initial state".into())
            })?;
            // The scene's joints (not driven by default) start at the model's rest pose, at rest.
            let controlled = layout.default_controlled();
            for (j, joint) in layout.joints.iter().enumerate().filter(|(j, _)| !controlled.contains(j)) {
                (q0[j], dq0[j]) = (joint.qpos0, 0.0);
            }
            Settings { q0, dq0, trial_length: 0.0, step_size: layout.timestep, disturbance: Disturbance::none() }
        };
        if !layout.sensors.is_empty() {
            crate::ffi::forward(&mut data)?;
        }
        Ok(Plant {
            ctrl: vec![0.0; layout.actuators.len()],
            ctrl_applied: vec![0.0; layout.actuators.len()],
            qfrc: vec![0.0; layout.joints.len()],
            joint_disturbance: None,
            failure: None,
            contacts: None,
            layout,
            data,
            invalid: None,
            settings,
            counters: Counters::START,
            steps_per_trial: None,
            warnings: Vec::new(),
            warnings_at_start: None,
        })
    }

    pub fn layout(&self) -> &Arc<Layout> {
        &self.layout
    }

    pub fn counters(&self) -> Counters {
        self.counters
    }

    /// MuJoCo warnings of the last call, drained.
    pub fn take_warnings(&mut self) -> Vec<String> {
        std::mem::take(&mut self.warnings)
    }

    /// Position of joint `j` (layout order): the simulation's, or the initial state before initialisation.
    pub fn q(&self, j: usize) -> f64 {
        if self.counters.initialized {
            self.data.qpos()[self.layout.joints[j].qpos]
        } else {
            self.settings.q0[j]
        }
    }

    /// Velocity of joint `j`.
    pub fn dq(&self, j: usize) -> f64 {
        if self.counters.initialized {
            self.data.qvel()[self.layout.joints[j].dof]
        } else {
            self.settings.dq0[j]
        }
    }

    /// `qpos[adr]` (free and ball joints: position and quaternion components): the simulation's, or the
    /// model's `qpos0` before initialisation (the state every trial starts from).
    pub fn qpos_at(&self, adr: usize) -> f64 {
        if self.counters.initialized {
            self.data.qpos()[adr]
        } else {
            self.data.model().qpos0()[adr]
        }
    }

    /// `qvel[adr]`: the simulation's, 0 before initialisation.
    pub fn qvel_at(&self, adr: usize) -> f64 {
        if self.counters.initialized {
            self.data.qvel()[adr]
        } else {
            0.0
        }
    }

    /// `sensordata[adr]`, evaluated at the current state.
    pub fn sensor(&self, adr: usize) -> f64 {
        self.data.sensordata()[adr]
    }

    /// round(trial_length / step_size); 0 = endless or not meaningful.
    pub fn steps_per_trial(&self) -> u64 {
        let (t, dt) = (self.settings.trial_length, self.settings.step_size);
        if t > 0.0 && dt > 0.0 && t.is_finite() && dt.is_finite() {
            (t / dt).round() as u64
        } else {
            0
        }
    }

    /// What settings of another model would break: one initial position and velocity per joint.
    fn check_sizes(&self, s: &Settings) -> Result<(), PlantError> {
        let joints = self.layout.joints.len();
        if s.q0.len() != joints || s.dq0.len() != joints {
            return Err(PlantError::InitialStateSize { q0: s.q0.len(), dq0: s.dq0.len(), joints });
        }
        Ok(())
    }

    /// The parameters' rules, checked where they take effect (`fmi2ExitInitializationMode`).
    fn check_settings(&self, s: &Settings) -> Result<(), PlantError> {
        let dt = self.layout.timestep;
        if s.step_size != dt {
            return Err(PlantError::InvalidParameter {
                name: "step_size".into(),
                value: s.step_size,
                rule: format!(
                    "it must equal the MJCF's timestep {dt} s (set the timestep in the MJCF's <option timestep=...> and \
                     package again)"
                ),
            });
        }
        if !(s.trial_length.is_finite() && s.trial_length >= 0.0) {
            return Err(PlantError::InvalidParameter {
                name: "trial_length".into(),
                value: s.trial_length,
                rule: "expected a finite number >= 0".into(),
            });
        }
        if s.trial_length > 0.0 && s.trial_length < dt {
            return Err(PlantError::InvalidParameter {
                name: "trial_length".into(),
                value: s.trial_length,
                rule: format!("expected 0 (no restarts) or at least step_size = {dt}"),
            });
        }
        self.check_sizes(s)?;
        for (j, joint) in self.layout.joints.iter().enumerate() {
            for (name, v) in [(&joint.q0, s.q0[j]), (&joint.dq0, s.dq0[j])] {
                if !v.is_finite() {
                    return Err(PlantError::InvalidParameter {
                        name: name.clone(),
                        value: v,
                        rule: "expected a finite number".into(),
                    });
                }
            }
        }
        if self.layout.plant_compat {
            s.disturbance
                .validate()
                .map_err(|e| PlantError::Disturbance(e.to_string().replace("disturbance.", "disturbance_")))?;
        }
        Ok(())
    }

    /// `fmi2ExitInitializationMode`: check the parameters, start the first trial (which makes data that a
    /// fatal MuJoCo error left invalid valid again).
    pub fn initialize(&mut self) -> Result<(), PlantError> {
        self.check_settings(&self.settings)?;
        self.steps_per_trial = Some(self.steps_per_trial()).filter(|&n| n > 0);
        self.counters = Counters { initialized: true, ..Counters::START };
        self.restart()
    }

    /// Back to the initial state at t = 0 (`mj_resetData`, then the initial qpos/qvel), sensors evaluated.
    fn restart(&mut self) -> Result<(), PlantError> {
        let reset = crate::ffi::reset_data(&mut self.data);
        self.guarded(reset)?;
        self.invalid = None;
        for (j, joint) in self.layout.joints.iter().enumerate() {
            self.data.qpos_mut()[joint.qpos] = self.settings.q0[j];
            self.data.qvel_mut()[joint.dof] = self.settings.dq0[j];
        }
        self.refresh_sensors()
    }

    /// `mj_step` leaves `sensordata` at the state before its integration: evaluate the sensors at the
    /// new state, so that outputs and state belong to the same time (only models with sensors pay).
    fn refresh_sensors(&mut self) -> Result<(), PlantError> {
        if !self.layout.sensors.is_empty() {
            let forward = crate::ffi::forward(&mut self.data);
            self.guarded(forward)?;
        }
        Ok(())
    }

    /// The outcome of a guarded MuJoCo call: a fatal error marks the data invalid and is the error.
    fn guarded(&mut self, outcome: Result<(), FatalError>) -> Result<(), PlantError> {
        outcome.map_err(|e| {
            self.invalid = Some(e.to_string());
            self.failure = Some(StepFailure::Fatal);
            PlantError::Fatal {
                error: e,
                trial: self.counters.trial,
                time: self.counters.step_in_trial as f64 * self.layout.timestep,
                step: self.counters.steps + 1,
            }
        })
    }

    /// One `mj_step` of the communication step: from `from` past the current grid point over `h` (a
    /// whole timestep when `from = 0` and `h` is the timestep; otherwise `opt.timestep` is set to `h` for
    /// this one step and restored), with the inputs held and the disturbance (project's arm) evaluated
    /// at the step's start in trial-local time. When the step `completes` the grid interval, the
    /// counters move on and a trial boundary restarts the simulation (`events` gets it). Fails on any
    /// MuJoCo warning after which MuJoCo would have reset the simulation or zeroed a control. Call
    /// [`Plant::end_step`] after the last one of a communication step.
    pub fn advance(&mut self, from: f64, h: f64, completes: bool, events: &mut Vec<String>) -> Result<(), PlantError> {
        if !self.counters.initialized {
            return Err(PlantError::NotInitialized);
        }
        if let Some(error) = &self.invalid {
            return Err(PlantError::InvalidData { since: error.clone() });
        }
        let dt = self.layout.timestep;
        if self.warnings_at_start.is_none() {
            self.warnings_at_start = Some(self.warning_counts());
        }
        let layout = Arc::clone(&self.layout);
        let t = self.counters.step_in_trial as f64 * dt + from;
        // One pulse for every joint, unless each has its own amplitude (then evaluated per joint below).
        let f = if self.joint_disturbance.is_none() { self.settings.disturbance.at(t) } else { 0.0 };
        self.failure = None;
        self.ctrl_applied.copy_from_slice(&self.ctrl);
        {
            let qfrc = self.data.qfrc_applied_mut();
            for (j, joint) in layout.joints.iter().enumerate() {
                let force = match &self.joint_disturbance {
                    // A joint the pulse leaves alone (amplitude 0) gets exactly its input.
                    Some(d) if d.amplitude[j] == 0.0 => self.qfrc[j],
                    Some(d) => self.qfrc[j] - Disturbance { amplitude: d.amplitude[j], ..d.pulse }.at(t),
                    None => self.qfrc[j] - f,
                };
                match &joint.drive {
                    // Through the actuator, so that MuJoCo clamps it at its ctrlrange and forcerange.
                    Some(drive) => {
                        self.ctrl_applied[drive.actuator] += force / drive.torque_per_ctrl;
                        qfrc[joint.dof] = 0.0;
                    }
                    None => qfrc[joint.dof] = force,
                }
            }
        }
        self.data.ctrl_mut().copy_from_slice(&self.ctrl_applied);
        let before = self.warning_counts();
        let stepped = if from == 0.0 && h == dt {
            crate::ffi::step(&mut self.data)
        } else {
            // Restored before the result is looked at: a fatal error must not leave the model changed.
            self.data.model_opt_mut().timestep = h;
            let stepped = crate::ffi::step(&mut self.data);
            self.data.model_opt_mut().timestep = dt;
            stepped
        };
        self.guarded(stepped)?;
        self.check_warnings(&before)?;
        if self.contacts.is_some() {
            self.log_contacts(from);
        }
        if completes {
            self.counters.steps += 1;
            self.counters.step_in_trial += 1;
            if Some(self.counters.step_in_trial) == self.steps_per_trial {
                self.restart()?;
                self.counters.step_in_trial = 0;
                self.counters.trial += 1;
                events.push(format!("trial {} complete: restarted from the initial state", self.counters.trial - 1));
            }
        }
        Ok(())
    }

    /// The disturbance F(t) per joint (layout order: one amplitude per joint, 0 where it acts on none,
    /// e.g. the scene's joints), instead of `settings.disturbance` on every joint.
    pub fn set_joint_disturbance(&mut self, disturbance: fosmc::JointDisturbance) -> Result<(), MujocoError> {
        let n = self.layout.joints.len();
        if disturbance.amplitude.len() != n {
            return Err(MujocoError::InvalidValue {
                field: "disturbance.amplitude".into(),
                value: format!("{} entries", disturbance.amplitude.len()),
                expected: format!("one per joint of the model: {n}"),
            });
        }
        disturbance.validate(n)?;
        self.joint_disturbance = Some(disturbance);
        Ok(())
    }

    /// Why the last [`Plant::advance`] failed, if it did and the plant knows more than the text.
    pub fn last_failure(&self) -> Option<&StepFailure> {
        self.failure.as_ref()
    }

    /// Count, from now on, the contacts that involve a body marked `true` in `bodies` (one per MuJoCo
    /// body): after every `mj_step`, the contacts of the state it started from (MuJoCo's collision of
    /// that step).
    pub fn count_contacts(&mut self, bodies: Vec<bool>) {
        self.contacts = Some(ContactLog { bodies, ..ContactLog::default() });
    }

    /// The contacts counted since [`Plant::count_contacts`] or the last call, drained.
    pub fn take_contacts(&mut self) -> Option<ContactCount> {
        self.contacts.as_mut().map(|log| std::mem::take(&mut log.count))
    }

    fn log_contacts(&mut self, from: f64) {
        let Some(log) = self.contacts.as_mut() else { return };
        let model = self.data.model();
        let geom_body = model.geom_bodyid();
        let mut touching = false;
        for c in self.data.contact() {
            let (b1, b2) = (geom_body[c.geom1.max(0) as usize] as usize, geom_body[c.geom2.max(0) as usize] as usize);
            // A contact MuJoCo excludes (`exclude` ≠ 0: in the margin's gap, or between bodies it fuses)
            // makes no constraint and no force: geoms that only graze (a Sawyer's first link resting on
            // its base at distance 0) are not a contact of the arm.
            if c.geom1 < 0 || c.geom2 < 0 || c.exclude != 0 || !(log.bodies[b1] || log.bodies[b2]) {
                continue;
            }
            touching = true;
            if log.count.first.is_none() {
                let name = |b: usize| {
                    model
                        .id_to_name(MjtObjBase::mjOBJ_BODY, b)
                        .filter(|n| !n.is_empty())
                        .map_or(format!("body{b}"), str::to_string)
                };
                let t = ((self.counters.step_in_trial as f64 * self.layout.timestep + from) * 1e9).round() / 1e9;
                log.count.first =
                    Some(FirstContact { trial: self.counters.trial, time: t, bodies: (name(b1), name(b2)) });
            }
        }
        if touching {
            log.count.steps += 1;
        }
    }

    /// After the last [`Plant::advance`] of a communication step: the sensors at the new state, and the
    /// warnings MuJoCo raised during the step for the host's log.
    pub fn end_step(&mut self) -> Result<(), PlantError> {
        if let Some(at_start) = self.warnings_at_start.take() {
            self.collect_warnings(&at_start);
            if self.invalid.is_none() {
                self.refresh_sensors()?;
            }
        }
        Ok(())
    }

    fn warning_counts(&self) -> [i32; N_WARNINGS] {
        std::array::from_fn(|i| self.data.warning()[i].number)
    }

    /// After one `mj_step`: a resetting warning raised by it is an error (MuJoCo's text, the trial and time).
    fn check_warnings(&mut self, before: &[i32; N_WARNINGS]) -> Result<(), PlantError> {
        let now = self.warning_counts();
        if now != *before {
            if let Some(w) = RESETTING_WARNINGS.iter().map(|w| *w as usize).find(|&i| now[i] != before[i]) {
                let (warning, names_dof) = match w {
                    x if x == mjtWarning::mjWARN_BADQPOS as usize => ("bad qpos", true),
                    x if x == mjtWarning::mjWARN_BADQVEL as usize => ("bad qvel", true),
                    x if x == mjtWarning::mjWARN_BADQACC as usize => ("bad qacc", true),
                    _ => ("bad ctrl", false),
                };
                let info = self.data.warning()[w].lastinfo;
                let dof = (names_dof && info >= 0).then_some(info as usize);
                let actuator = (!names_dof && info >= 0).then_some(info as usize);
                self.failure = Some(StepFailure::Unstable { warning, dof, actuator });
                return Err(PlantError::Unstable { warning: self.warning_message(w, now[w] - before[w]) });
            }
        }
        self.check_finite()
    }

    /// After a whole `fmi2DoStep`: every other warning MuJoCo raised during it, once per kind with its count.
    fn collect_warnings(&mut self, at_start: &[i32; N_WARNINGS]) {
        let now = self.warning_counts();
        for i in (0..N_WARNINGS).filter(|&i| now[i] != at_start[i]) {
            let message = self.warning_message(i, now[i] - at_start[i]);
            self.warnings.push(message);
        }
    }

    fn warning_message(&self, warning: usize, times: i32) -> String {
        let text = crate::ffi::warning_text(warning, self.data.warning()[warning].lastinfo);
        let t = self.counters.step_in_trial as f64 * self.layout.timestep;
        let times = if times > 1 { format!(" ({times} times)") } else { String::new() };
        format!(
            "MuJoCo warning{times} at trial {} t = {t} s (mj_step {}): {text}",
            self.counters.trial,
            self.counters.steps + 1
        )
    }

    /// MuJoCo resets a bad state itself (and warns); this catches anything else non-finite.
    fn check_finite(&mut self) -> Result<(), PlantError> {
        let t = self.counters.step_in_trial as f64 * self.layout.timestep;
        for (index, joint) in self.layout.joints.iter().enumerate() {
            let (q, dq) = (self.data.qpos()[joint.qpos], self.data.qvel()[joint.dof]);
            if !q.is_finite() || !dq.is_finite() {
                self.failure = Some(StepFailure::NonFinite { joint: index });
                return Err(PlantError::NonFiniteState {
                    trial: self.counters.trial,
                    time: t,
                    q_name: joint.q.clone(),
                    q,
                    dq_name: joint.dq.clone(),
                    dq,
                });
            }
        }
        Ok(())
    }

    /// Everything needed to come back to this moment.
    pub fn save(&self) -> PlantState {
        PlantState {
            settings: self.settings.clone(),
            ctrl: self.ctrl.clone(),
            qfrc: self.qfrc.clone(),
            counters: self.counters,
            physics: self.data.state(STATE_SPEC).into_vec(),
        }
    }

    /// Come back to `state`, checked first against this model (sizes, finiteness, counters); nothing is
    /// changed when it is refused. The parameters' rules hold only in a state taken after initialization:
    /// one taken before it holds the parameters as they were set, checked when it is initialized (as a
    /// fresh set would be). Data a fatal MuJoCo error left invalid is reset before the state is written.
    pub fn restore(&mut self, state: &PlantState) -> Result<(), PlantError> {
        let expected = self.data.model().state_size(STATE_SPEC);
        if state.physics.len() != expected {
            return Err(PlantError::SavedState(format!(
                "the saved MuJoCo state has {} numbers, this model's mj_getState(mjSTATE_INTEGRATION) has {expected}: \
                 it comes from another model",
                state.physics.len()
            )));
        }
        if let Some(i) = state.physics.iter().position(|v| !v.is_finite()) {
            return Err(PlantError::SavedState(format!(
                "the saved MuJoCo state holds a non-finite number ({}) at index {i}",
                state.physics[i]
            )));
        }
        for (what, v, n) in [("ctrl", &state.ctrl, self.ctrl.len()), ("qfrc", &state.qfrc, self.qfrc.len())] {
            if v.len() != n {
                return Err(PlantError::SavedState(format!(
                    "the saved state has {} {what} inputs, the model {n}",
                    v.len()
                )));
            }
            if let Some(x) = v.iter().find(|x| !x.is_finite()) {
                return Err(PlantError::SavedState(format!("the saved state holds a non-finite {what} input ({x})")));
            }
        }
        let c = state.counters;
        if c.initialized {
            self.check_settings(&state.settings)?;
        } else {
            self.check_sizes(&state.settings)?;
        }
        let spt = {
            let (t, dt) = (state.settings.trial_length, state.settings.step_size);
            if c.initialized && t > 0.0 {
                Some((t / dt).round() as u64)
            } else {
                None
            }
        };
        let counters_ok = c.trial >= 1
            && c.step_in_trial <= c.steps
            && spt.is_none_or(|n| c.step_in_trial < n)
            && (c.initialized || (c.steps == 0 && c.step_in_trial == 0 && c.trial == 1));
        if !counters_ok {
            return Err(PlantError::SavedState(format!(
                "the saved counters are inconsistent: {c:?} with {:?} steps per trial",
                spt
            )));
        }
        if self.invalid.is_some() {
            let reset = crate::ffi::reset_data(&mut self.data);
            self.guarded(reset)?;
        }
        crate::ffi::set_state(&mut self.data, &state.physics, STATE_SPEC).map_err(PlantError::StateRefused)?;
        self.invalid = None;
        self.settings = state.settings.clone();
        self.ctrl.clone_from(&state.ctrl);
        self.qfrc.clone_from(&state.qfrc);
        self.counters = c;
        self.steps_per_trial = spt;
        self.refresh_sensors()
    }
}
