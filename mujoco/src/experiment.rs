//! The paper's comparison for an MJCF arm: the six methods, trials of the n-joint controller
//! (nominal model `ρ · mj_inverse` of the MJCF, or of a separate nominal MJCF) against MuJoCo's `mj_step`
//! of the MJCF (the true model) with the disturbance pulse on every joint, natively in one process. The
//! same per-trial, per-joint metrics as the paper's arm (SPEC §4). Their report (`metrics.csv`,
//! `tables.md`, the figures) is written by the `arm-experiment` command of `report/arm` (crate
//! fosmc-arm), so that this crate, whose code is packaged into FMUs, links no plotting. The controller
//! FMU + MuJoCo plant FMU loop gives the same numbers (tests/test_arm_controller_fmu.py).

use std::path::{Path, PathBuf};

use serde::{Deserialize, Serialize};

use fosmc::experiment::{for_each_trial, Trial};
use fosmc::metrics::TrialMetrics;
use fosmc::nominal::Scaled;
use fosmc::{ArmController, ArmControllerConfig, Disturbance, Method};

use crate::arm::{ControlledArm, MujocoArmPlant};
use crate::error::MujocoError;
use crate::nominal::MujocoNominal;
use crate::plant::ContactCount;

/// Everything an MJCF-arm experiment needs; each field is a TOML key (`arm-experiment --config`).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct ArmExperimentConfig {
    /// The arm's MJCF (the true model the plant simulates).
    pub mjcf: PathBuf,
    /// A separate nominal MJCF for the controller (default: the arm's own).
    pub nominal: Option<PathBuf>,
    /// ρ: the nominal model is ρ · mj_inverse (0.8).
    pub model_scale: f64,
    /// Trials per method (10).
    pub trials: usize,
    /// Which methods (all six).
    pub methods: Vec<Method>,
    /// The controller. Left out, the per-joint lists take the defaults for the arm (the reference each
    /// joint's sine fitted to its range, [`ControlledArm::default_reference`]) and `sample_time` the MJCF's
    /// timestep (so does `sample_time = 0`); a sample time given must be an integer multiple of it.
    pub controller: ArmControllerConfig,
    /// The pulse on every controlled joint's torque, trial-local time (the paper's shape at 5 N·m).
    pub disturbance: Disturbance,
    /// The joints to control, by MJCF name (empty: the model's actuated hinge and slide joints, or all
    /// of them in a model without actuators on them); the others are the scene's, simulated and left alone.
    pub joints: Vec<String>,
    /// Size every gain and the disturbance pulse to the arm before each method runs
    /// ([`ArmControllerConfig::sized`]: the configured gains are the paper's values the rules start
    /// from; the paper's values on the paper's arm). On by default; a file that holds gains already
    /// sized (what [`MethodRun::rerun_config`] writes) says `false`, since sizing them again would
    /// scale them twice.
    pub size_gains: bool,
    /// The pulse's peak on each controlled joint [N·m] (empty: `disturbance.amplitude` on every one); used
    /// without `size_gains` (sizing computes its own), e.g. in the files a sized run writes back.
    pub disturbance_per_joint: Vec<f64>,
    /// The MJCF's keyframe the arm and its scene start from and the default reference swings about
    /// ([`crate::keyframe`]: `first`, the default, `none`, a name or a 0-based index).
    pub keyframe: String,
}

impl Default for ArmExperimentConfig {
    fn default() -> Self {
        ArmExperimentConfig {
            mjcf: PathBuf::from("models/six_joint_arm.xml"),
            nominal: None,
            model_scale: fosmc::TwoLinkControllerConfig::default().model_scale,
            trials: 10,
            methods: Method::ALL.to_vec(),
            controller: ArmControllerConfig { sample_time: SAMPLE_TIME_OF_THE_MJCF, ..ArmControllerConfig::default() },
            disturbance: Disturbance { amplitude: 5.0, ..Disturbance::default() },
            joints: Vec::new(),
            size_gains: true,
            disturbance_per_joint: Vec::new(),
            keyframe: crate::keyframe::FIRST_KEYFRAME.to_string(),
        }
    }
}

/// One method's trials and metrics (`metrics[trial][joint]`): the trials it finished, and if it
/// diverged, where.
#[derive(Debug, Clone)]
pub struct MethodRun {
    pub method: Method,
    pub trials: Vec<Trial>,
    pub metrics: Vec<Vec<TrialMetrics>>,
    /// Per trial started, the contacts the arm made with itself or its scene.
    pub contacts: Vec<ContactCount>,
    pub diverged: Option<Divergence>,
    /// The gains and pulse this method ran with, as sized to the arm (`None` with `size_gains = false`).
    pub sized: Option<fosmc::SizedGains>,
}

/// Where and why a method's run stopped: a non-finite torque or state, or a MuJoCo instability (a
/// warning after which MuJoCo would reset the simulation, e.g. `Nan, Inf or huge value in QACC`).
#[derive(Debug, Clone, PartialEq)]
pub struct Divergence {
    /// Trial (1-based) and trial-local time \[s\] of the sample that failed.
    pub trial: u64,
    pub time: f64,
    /// The joint named by the failure (the torque, the state or MuJoCo's dof), if one is.
    pub joint: Option<String>,
    /// The library's or MuJoCo's text.
    pub reason: String,
    /// It failed before the plant took its first step (setting up the first trial: its initial state,
    /// the controller's first sample), not in a trial.
    pub before_first_step: bool,
}

/// The whole comparison.
#[derive(Debug, Clone)]
pub struct ArmComparison {
    /// The configuration that ran: the arm's defaults filled in ([`ControlledArm::defaults`]).
    pub config: ArmExperimentConfig,
    pub arm: ControlledArm,
    pub runs: Vec<MethodRun>,
    /// The computed-torque PD on the same arm, reference, limits and pulse ([`reference_point`]).
    pub reference_point: Option<ReferencePointRun>,
}

/// The reference point's trials: a textbook computed-torque PD ([`fosmc::ComputedTorquePd`], ω_n = 50
/// rad/s, or 0.25 / dt at a slower sample rate, ζ = 1) over the same nominal model, reference and torque
/// limits, against the same plant and pulse as the methods. What it reaches tells whether the reference
/// can be tracked within the arm's limits at all: when the PD fails too, the reference (a pose the arm
/// cannot hold, a swing into the scene) is the problem, not the methods.
#[derive(Debug, Clone)]
pub struct ReferencePointRun {
    /// ω_n it ran with [rad/s].
    pub natural_frequency: f64,
    pub trials: Vec<Trial>,
    pub metrics: Vec<Vec<TrialMetrics>>,
    pub contacts: Vec<ContactCount>,
    pub diverged: Option<Divergence>,
}

impl ReferencePointRun {
    /// Per trial: the worst joint's `f`.
    pub fn worst(&self, f: impl Fn(&TrialMetrics) -> f64) -> Vec<f64> {
        worst_joint(&self.metrics, f)
    }
}

/// The reference point of `config` (its arm's defaults filled in) on `arm`, with the pulse `pulse` per
/// joint (the methods' sized pulse, or the configured one on every joint).
pub fn reference_point(
    config: &ArmExperimentConfig,
    arm: &ControlledArm,
    pulse: fosmc::JointDisturbance,
) -> Result<ReferencePointRun, MujocoError> {
    let n = arm.dof();
    let c = &config.controller;
    // The textbook 50 rad/s, or less at a slow sample rate: ω_n·dt at most half what the PD accepts.
    let natural_frequency =
        REFERENCE_POINT_BANDWIDTH.min(0.5 * fosmc::controller::computed_torque::MAX_BANDWIDTH_SAMPLES / c.sample_time);
    let pd_config = fosmc::ComputedTorquePdConfig {
        sample_time: c.sample_time,
        natural_frequency,
        damping_ratio: 1.0,
        trial_length: c.trial_length,
        reference: c.reference.clone(),
        torque_limit: c.torque_limit.clone(),
    };
    let nominal_model = config.load_nominal()?;
    let nominal = Scaled::new(MujocoNominal::new(nominal_model, arm)?, config.model_scale)?;
    let mut pd = fosmc::ComputedTorquePd::new(pd_config, nominal).map_err(MujocoError::ReferencePoint)?;
    let mut plant = MujocoArmPlant::new(config.load_arm()?, arm, config.disturbance)?
        .with_sample_time(c.sample_time)
        .map_err(|e| e.renamed("sample_time", "controller.sample_time"))?
        .with_joint_disturbance(pulse)?;
    let (q0, dq0) = c.reference.initial_state().unwrap_or_else(|| (vec![0.0; n], vec![0.0; n]));
    let mut trials = Vec::with_capacity(config.trials);
    let diverged = for_each_trial(&mut pd, &mut plant, config.trials, &q0, &dq0, |t| trials.push(t))
        .err()
        .map(|e| divergence(&plant, arm, &e));
    let metrics = trials.iter().map(|t| (0..n).map(|j| t.metrics(j, c.trial_length)).collect()).collect();
    Ok(ReferencePointRun { natural_frequency, trials, metrics, contacts: plant.contacts().to_vec(), diverged })
}

/// The reference point's natural frequency ω_n [rad/s], a textbook choice for a 1–2 ms loop.
pub const REFERENCE_POINT_BANDWIDTH: f64 = 50.0;

/// `controller.sample_time` of an [`ArmExperimentConfig`] that means "the MJCF's timestep" (the default).
pub const SAMPLE_TIME_OF_THE_MJCF: f64 = 0.0;

impl ArmExperimentConfig {
    /// The arm's MJCF, compiled, its `keyframe` the rest pose.
    pub fn load_arm(&self) -> Result<mujoco_rs::prelude::MjModel, MujocoError> {
        crate::keyframe::load_model_at(&self.mjcf, &self.keyframe)
    }

    /// The nominal MJCF (the arm's own by default), compiled, its `keyframe` the rest pose (a separate
    /// nominal MJCF without keyframes is taken as compiled when the choice is `first`).
    pub fn load_nominal(&self) -> Result<mujoco_rs::prelude::MjModel, MujocoError> {
        crate::keyframe::load_model_at(self.nominal.as_deref().unwrap_or(&self.mjcf), &self.keyframe)
    }

    /// Read a TOML file; relative MJCF paths are taken relative to the working directory. A file that
    /// leaves out `controller.sample_time` gets the MJCF's timestep (not the library's 1 ms), as the
    /// default configuration does.
    pub fn from_toml_file(path: &Path) -> Result<Self, MujocoError> {
        let file = |message: String| MujocoError::ConfigFile { path: path.to_path_buf(), message };
        let text = std::fs::read_to_string(path)
            .map_err(|e| MujocoError::ReadFile { path: path.to_path_buf(), message: e.to_string() })?;
        let mut config: Self = toml::from_str(&text).map_err(|e| file(e.to_string()))?;
        // Parsed again as a table only to see whether the key is there: the struct's own default for a
        // missing key is the library's 1 ms, which would run the controller off the plant's step.
        let table: toml::Table = toml::from_str(&text).map_err(|e| file(e.to_string()))?;
        let given = table.get("controller").and_then(|c| c.as_table()).is_some_and(|c| c.contains_key("sample_time"));
        if !given {
            config.controller.sample_time = SAMPLE_TIME_OF_THE_MJCF;
        }
        Ok(config)
    }
}

/// Run every method of `config`.
pub fn run(config: &ArmExperimentConfig) -> Result<ArmComparison, MujocoError> {
    let mut cmp = run_methods(config)?;
    // The pulse the methods met (sized per joint, or the configured one on every joint).
    let pulse = cmp
        .runs
        .iter()
        .find_map(|r| r.sized.as_ref().map(|s| s.disturbance.clone()))
        .unwrap_or_else(|| configured_pulse(&cmp.config));
    if cmp.config.controller.reference.kind != fosmc::Reference::External {
        cmp.reference_point = Some(reference_point(&cmp.config, &cmp.arm, pulse)?);
    }
    Ok(cmp)
}

/// [`run`] without the reference point: the methods alone, what a search over their gains needs (the
/// reference point does not depend on them).
pub fn run_methods(config: &ArmExperimentConfig) -> Result<ArmComparison, MujocoError> {
    let (config, arm) = prepare(config)?;
    let n = arm.dof();
    let names = arm.names();
    let mut runs = Vec::new();
    for &method in &config.methods {
        let (cfg, sized) = method_config(&config, &arm, method)?;
        let nominal_model = config.load_nominal()?;
        let nominal = Scaled::new(MujocoNominal::new(nominal_model, &arm)?, config.model_scale)?;
        let mut controller = ArmController::new_validated(cfg, nominal)?.with_joint_names(&names)?;
        let mut plant = MujocoArmPlant::new(config.load_arm()?, &arm, config.disturbance)?
            .with_sample_time(controller.config().sample_time)
            .map_err(|e| e.renamed("sample_time", "controller.sample_time"))?;
        plant = plant.with_joint_disturbance(match &sized {
            Some(sized) => sized.disturbance.clone(),
            None => configured_pulse(&config),
        })?;
        let (q0, dq0) = controller.config().reference.initial_state().unwrap_or_else(|| (vec![0.0; n], vec![0.0; n]));
        let mut trials = Vec::with_capacity(config.trials);
        // A divergence is a result of the method, not an error of the run: the trials it finished are kept.
        let outcome = for_each_trial(&mut controller, &mut plant, config.trials, &q0, &dq0, |t| trials.push(t));
        let diverged = match outcome {
            Ok(()) => None,
            // The plant refused its first trial's initial state: a configuration error, not a result.
            Err(fosmc::Error::Config(reason)) if trials.is_empty() && !plant.started() => {
                return Err(MujocoError::Method { method, error: Box::new(MujocoError::Plant(reason)) })
            }
            Err(e) => Some(divergence(&plant, &arm, &e)),
        };
        let duration = controller.config().trial_length;
        let metrics = trials.iter().map(|t| (0..n).map(|j| t.metrics(j, duration)).collect()).collect();
        runs.push(MethodRun { method, trials, metrics, contacts: plant.contacts().to_vec(), diverged, sized });
    }
    Ok(ArmComparison { config, arm, runs, reference_point: None })
}

/// `config` checked, with the arm's defaults filled in (sample time, reference, torque limits: what
/// the comparison records as run) and, with `size_gains` and the default reference, that reference's
/// swing cut to what half the torque limits follow; and the arm it controls.
pub fn prepare(config: &ArmExperimentConfig) -> Result<(ArmExperimentConfig, ControlledArm), MujocoError> {
    if config.trials == 0 {
        return Err(MujocoError::InvalidValue {
            field: "trials".into(),
            value: "0".into(),
            expected: "at least 1".into(),
        });
    }
    let arm_model = config.load_arm()?;
    let arm = ControlledArm::of_joints(&arm_model, Some(&config.joints)).map_err(|e| e.in_model(&config.mjcf))?;
    let n = arm.dof();
    config.disturbance.validate()?;
    let per_joint = &config.disturbance_per_joint;
    if !per_joint.is_empty() && per_joint.len() != n {
        return Err(MujocoError::InvalidValue {
            field: "disturbance_per_joint".into(),
            value: format!("{} entries", per_joint.len()),
            expected: format!("none, or one per controlled joint: {n}"),
        });
    }
    if let Some((i, a)) = per_joint.iter().enumerate().find(|(_, a)| !(a.is_finite() && **a >= 0.0)) {
        return Err(MujocoError::InvalidValue {
            field: format!("disturbance_per_joint[{i}]"),
            value: a.to_string(),
            expected: "a finite amplitude >= 0 N·m".into(),
        });
    }
    let defaulted_reference = config.controller.reference.joints.is_empty();
    let mut config = ArmExperimentConfig { controller: arm.defaults(config.controller.clone()), ..config.clone() };
    // The default reference sized to the arm too: each joint's swing cut to what half its torque limit
    // follows ([`fosmc::controller::sizing::fit_reference_to_limits`]); a reference given is kept.
    if config.size_gains && defaulted_reference {
        let nominal_model = config.load_nominal()?;
        let mut nominal = Scaled::new(MujocoNominal::new(nominal_model, &arm)?, config.model_scale)?;
        let c = &config.controller;
        config.controller.reference = fosmc::controller::sizing::fit_reference_to_limits(
            &c.reference,
            &mut nominal,
            config.model_scale,
            &c.torque_limit,
            c.trial_length,
        )
        .map_err(MujocoError::FitReference)?;
    }
    Ok((config, arm))
}

/// The controller configuration method `method` runs with under `config` (as [`prepare`] gives it):
/// checked against the arm, and sized to it with `size_gains` (then with the sizing: gains, pulse).
pub fn method_config(
    config: &ArmExperimentConfig,
    arm: &ControlledArm,
    method: Method,
) -> Result<(ArmControllerConfig, Option<fosmc::SizedGains>), MujocoError> {
    let names = arm.names();
    let cfg = ArmControllerConfig { method, ..config.controller.clone() };
    cfg.validate_named(arm.dof(), &|i, field| format!("controller.{field}[{}] (joint `{}`)", i, names[i]))?;
    arm.check_reference(&cfg.reference)?;
    if !config.size_gains {
        return Ok((cfg, None));
    }
    let nominal_model = config.load_nominal()?;
    let mut nominal = Scaled::new(MujocoNominal::new(nominal_model, arm)?, config.model_scale)?;
    let sized = cfg
        .sized(&mut nominal, config.model_scale, config.disturbance)
        .map_err(|error| MujocoError::Sizing { method, error })?;
    Ok((sized.config.clone(), Some(sized)))
}

/// Per trial (finished: a diverged run has fewer), the worst joint's `f` of `metrics[trial][joint]`.
fn worst_joint(metrics: &[Vec<TrialMetrics>], f: impl Fn(&TrialMetrics) -> f64) -> Vec<f64> {
    metrics.iter().map(|row| row.iter().map(&f).fold(0.0, f64::max)).collect()
}

/// The pulse as configured: `disturbance_per_joint` where given, else the amplitude on every joint.
fn configured_pulse(config: &ArmExperimentConfig) -> fosmc::JointDisturbance {
    fosmc::JointDisturbance { pulse: config.disturbance, amplitude: config.disturbance_per_joint.clone() }
}

impl MethodRun {
    /// The configuration that runs this method again, bit for bit, with every value it ran with written
    /// out (the sized gains, the fitted reference, the pulse per joint) and `size_gains = false`: the file
    /// a user edits and passes back (`arm-experiment --config`, `tune --config`).
    pub fn rerun_config(&self, config: &ArmExperimentConfig) -> ArmExperimentConfig {
        let (controller, per_joint) = match &self.sized {
            Some(s) => (s.config.clone(), s.disturbance.amplitude.clone()),
            None => (
                ArmControllerConfig { method: self.method, ..config.controller.clone() },
                config.disturbance_per_joint.clone(),
            ),
        };
        ArmExperimentConfig {
            methods: vec![self.method],
            controller,
            size_gains: false,
            disturbance_per_joint: per_joint,
            ..config.clone()
        }
    }
}

/// Where the run of `plant` stopped on `error`, and the joint the failure names: the library's
/// [`fosmc::Error::NonFinite`] quantity (`tau_<joint>`, `measured q_<joint>`, …: the variable's name
/// after its prefix), or what the plant knows of its failed step ([`MujocoArmPlant::failed_joint`]:
/// MuJoCo's dof, a non-finite state).
pub fn divergence(plant: &MujocoArmPlant, arm: &ControlledArm, error: &fosmc::Error) -> Divergence {
    let (trial, time) = plant.position();
    let named = match error {
        fosmc::Error::NonFinite { quantity, .. } => {
            let variable = quantity.rsplit(' ').next().unwrap_or(quantity);
            arm.joints.iter().position(|j| {
                ["tau_", "q_", "dq_", "qd_", "dqd_", "ddqd_"]
                    .iter()
                    .any(|p| variable.strip_prefix(p).is_some_and(|rest| rest == j.name))
            })
        }
        _ => None,
    };
    let joint = named.or_else(|| plant.failed_joint()).map(|j| arm.joints[j].name.clone());
    let reason = match error {
        fosmc::Error::Config(reason) | fosmc::Error::Io(reason) => reason.clone(),
        e => e.to_string(),
    };
    Divergence { trial, time, joint, reason, before_first_step: !plant.stepped() }
}

impl MethodRun {
    /// Per trial: the worst joint's `f`.
    pub fn worst(&self, f: impl Fn(&TrialMetrics) -> f64) -> Vec<f64> {
        worst_joint(&self.metrics, f)
    }
}
