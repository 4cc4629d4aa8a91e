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
use crate::plant::ContactCount;
use crate::nominal::MujocoNominal;
use crate::plant::load_model;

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
}

/// The whole comparison.
#[derive(Debug, Clone)]
pub struct ArmComparison {
    /// The configuration that ran: the arm's defaults filled in ([`ControlledArm::defaults`]).
    pub config: ArmExperimentConfig,
    pub arm: ControlledArm,
    pub runs: Vec<MethodRun>,
}

/// `controller.sample_time` of an [`ArmExperimentConfig`] that means "the MJCF's timestep" (the default).
pub const SAMPLE_TIME_OF_THE_MJCF: f64 = 0.0;

impl ArmExperimentConfig {
    /// Read a TOML file; relative MJCF paths are taken relative to the working directory. A file that
    /// leaves out `controller.sample_time` gets the MJCF's timestep (not the library's 1 ms), as the
    /// default configuration does.
    pub fn from_toml_file(path: &Path) -> Result<Self, String> {
        let text = std::fs::read_to_string(path).map_err(|e| format!("cannot read {}: {e}", path.display()))?;
        let mut config: Self = toml::from_str(&text).map_err(|e| format!("{}: {e}", path.display()))?;
        // Parsed again as a table only to see whether the key is there: the struct's own default for a
        // missing key is the library's 1 ms, which would run the controller off the plant's step.
        let table: toml::Table = toml::from_str(&text).map_err(|e| format!("{}: {e}", path.display()))?;
        let given = table.get("controller").and_then(|c| c.as_table()).is_some_and(|c| c.contains_key("sample_time"));
        if !given {
            config.controller.sample_time = SAMPLE_TIME_OF_THE_MJCF;
        }
        Ok(config)
    }
}

/// Run every method of `config`.
pub fn run(config: &ArmExperimentConfig) -> Result<ArmComparison, String> {
    if config.trials == 0 {
        return Err("invalid value for `trials`: 0 (expected at least 1)".into());
    }
    let arm_model = load_model(&config.mjcf)?;
    let arm = ControlledArm::of_joints(&arm_model, Some(&config.joints)).map_err(|e| format!("{}: {e}", config.mjcf.display()))?;
    let n = arm.dof();
    config.disturbance.validate().map_err(|e| e.to_string())?;
    let names = arm.names();
    // The arm's defaults filled in once, so that the comparison records what ran (sample time, reference,
    // torque limits).
    let config = ArmExperimentConfig { controller: arm.defaults(config.controller.clone()), ..config.clone() };
    let mut runs = Vec::new();
    for &method in &config.methods {
        let cfg = ArmControllerConfig { method, ..config.controller.clone() };
        cfg.validate_named(n, &|i, field| format!("controller.{field}[{}] (joint `{}`)", i, names[i])).map_err(|e| e.to_string())?;
        arm.check_reference(&cfg.reference)?;
        let nominal_model = load_model(config.nominal.as_deref().unwrap_or(&config.mjcf))?;
        let nominal = Scaled::new(MujocoNominal::new(nominal_model, &arm)?, config.model_scale).map_err(|e| e.to_string())?;
        let mut controller = ArmController::new_validated(cfg, nominal).map_err(|e| e.to_string())?.with_joint_names(&names).map_err(|e| e.to_string())?;
        let mut plant = MujocoArmPlant::new(load_model(&config.mjcf)?, &arm, config.disturbance)?
            .with_sample_time(controller.config().sample_time)
            .map_err(|e| e.replace("`sample_time`", "`controller.sample_time`"))?;
        let (q0, dq0) = controller.config().reference.initial_state().unwrap_or_else(|| (vec![0.0; n], vec![0.0; n]));
        let mut trials = Vec::with_capacity(config.trials);
        // A divergence is a result of the method, not an error of the run: the trials it finished are kept.
        let outcome = for_each_trial(&mut controller, &mut plant, config.trials, &q0, &dq0, |t| trials.push(t));
        let diverged = match outcome {
            Ok(()) => None,
            Err(fosmc::Error::Config(reason)) if trials.is_empty() && !plant.started() => return Err(format!("{method}: {reason}")),
            Err(fosmc::Error::Config(reason)) => Some(divergence(&plant, &arm, reason)),
            Err(e) => Some(divergence(&plant, &arm, e.to_string())),
        };
        let duration = controller.config().trial_length;
        let metrics = trials.iter().map(|t| (0..n).map(|j| t.metrics(j, duration)).collect()).collect();
        runs.push(MethodRun { method, trials, metrics, contacts: plant.contacts().to_vec(), diverged });
    }
    Ok(ArmComparison { config, arm, runs })
}

/// Where the run of `plant` stopped, and the joint the failure names: `tau_<joint>` or `q_<joint>` /
/// `dq_<joint>` in the text, or the dof of MuJoCo's warning (`… at DOF <n>`).
fn divergence(plant: &MujocoArmPlant, arm: &ControlledArm, reason: String) -> Divergence {
    let (trial, time) = plant.position();
    let named = arm.joints.iter().find(|j| ["tau_", "q_", "dq_"].iter().any(|p| reason.contains(&format!("{p}{} ", j.name)) || reason.contains(&format!("{p}{}`", j.name)) || reason.contains(&format!("{p}{}:", j.name))));
    let dof = reason.split("DOF ").nth(1).and_then(|r| r.split(|c: char| !c.is_ascii_digit()).next()).and_then(|d| d.parse::<usize>().ok());
    let joint = named.map(|j| j.name.clone()).or_else(|| dof.and_then(|d| plant.joint_of_dof(d)).map(|j| arm.joints[j].name.clone()));
    Divergence { trial, time, joint, reason }
}

impl MethodRun {
    /// Per trial: the worst joint's `f`.
    pub fn worst(&self, f: impl Fn(&TrialMetrics) -> f64) -> Vec<f64> {
        // (Per trial finished; a diverged method has fewer.)
        self.metrics.iter().map(|row| row.iter().map(&f).fold(0.0, f64::max)).collect()
    }
}
