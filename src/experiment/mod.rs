//! Trials of a controller against a plant (SPEC §2): the plant restarts from its initial state at every
//! trial, the controller carries its learning across them. One loop ([`for_each_trial`]) runs any
//! [`SampledController`] against any [`ArmPlant`]; [`Experiment`] is the paper's setting of it (the
//! two-link controller against the reference plant, from an [`ExperimentConfig`]).

use serde::{Deserialize, Serialize};

use crate::controller::{Method, TwoLinkController, TwoLinkControllerConfig};
use crate::error::{Error, Result};
use crate::plant::{Disturbance, TwoLinkArm, TwoLinkParameters, TwoLinkState};
use crate::reference::Reference;

/// The plant side of an experiment.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct PlantConfig {
    /// True coefficients of the arm.
    pub arm: TwoLinkParameters,
    /// The disturbance pulse (unknown to the controller).
    pub disturbance: Disturbance,
    /// State at the start of every trial.
    pub initial_state: TwoLinkState,
    /// RK4 steps per controller sample (1): `m` steps of `sample_time / m` with the torque held over
    /// the sample, what a co-simulation master stepping at `sample_time / m` gives the plant FMU.
    pub substeps: usize,
}

impl Default for PlantConfig {
    fn default() -> Self {
        PlantConfig {
            arm: TwoLinkParameters::default(),
            disturbance: Disturbance::default(),
            initial_state: TwoLinkState::tracking_start(),
            substeps: 1,
        }
    }
}

/// A whole experiment: controller, plant and number of trials. The plant is stepped by RK4 at the
/// controller's sample time, one step per sample (or `plant.substeps` steps per sample).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct ExperimentConfig {
    /// The controller (its `trial_length` is the trial length, its `sample_time` the plant's step).
    pub controller: TwoLinkControllerConfig,
    /// The plant.
    pub plant: PlantConfig,
    /// Number of trials (10).
    pub trials: usize,
}

impl Default for ExperimentConfig {
    fn default() -> Self {
        ExperimentConfig { controller: TwoLinkControllerConfig::default(), plant: PlantConfig::default(), trials: 10 }
    }
}

impl ExperimentConfig {
    /// The paper's tracking experiment for `method` (SPEC §2 defaults: sine reference, 10 trials of 5 s).
    pub fn paper_tracking(method: Method) -> Self {
        ExperimentConfig { controller: TwoLinkControllerConfig::for_method(method), ..Self::default() }
    }

    /// The paper's unit-step test (Table 3): qd = [1, 1] from rest at q = 0, one trial of 2 s.
    pub fn paper_step(method: Method) -> Self {
        ExperimentConfig {
            controller: TwoLinkControllerConfig {
                reference: Reference::Step,
                trial_length: 2.0,
                ..TwoLinkControllerConfig::for_method(method)
            },
            plant: PlantConfig { initial_state: TwoLinkState::rest(), ..PlantConfig::default() },
            trials: 1,
        }
    }

    /// Check the whole experiment.
    pub fn validate(&self) -> Result<()> {
        self.controller.validate()?;
        if self.controller.trial_length <= 0.0 {
            return Err(Error::invalid(
                "controller.trial_length",
                self.controller.trial_length,
                "a trial length > 0 s for an experiment",
            ));
        }
        if self.controller.reference == Reference::External {
            return Err(Error::invalid("controller.reference", "external", "sine or step for an experiment"));
        }
        if self.trials == 0 {
            return Err(Error::invalid("trials", self.trials, "an integer >= 1"));
        }
        if self.plant.substeps == 0 {
            return Err(Error::invalid(
                "plant.substeps",
                self.plant.substeps,
                "an integer >= 1 (RK4 steps per sample)",
            ));
        }
        self.plant.arm.validate()?;
        self.plant.disturbance.validate()?;
        self.plant.initial_state.validate("plant.initial_state")
    }
}

/// A finished experiment.
#[derive(Debug, Clone, PartialEq)]
pub struct Experiment {
    /// What was run.
    pub config: ExperimentConfig,
    /// One record per trial.
    pub trials: Vec<Trial>,
}

impl Experiment {
    /// Run every trial. Sample order per step: measure → controller → record → RK4 to t_(n+1) (in
    /// `plant.substeps` steps with the torque held).
    pub fn run(config: &ExperimentConfig) -> Result<Experiment> {
        let mut trials = Vec::with_capacity(config.trials);
        Self::for_each_trial(config, |record| trials.push(record))?;
        Ok(Experiment { config: config.clone(), trials })
    }

    /// Run every trial like [`Experiment::run`], handing each finished trial to `on_trial` instead of
    /// keeping them all (a sweep needs only the metrics). On an error (e.g. [`Error::NonFinite`]) the
    /// trials handed over so far are the ones that finished; the failing one is the next.
    pub fn for_each_trial(config: &ExperimentConfig, on_trial: impl FnMut(Trial)) -> Result<()> {
        config.validate()?;
        let mut controller = TwoLinkController::new(config.controller.clone())?;
        let dt = config.controller.sample_time;
        let arm = TwoLinkArm::new(config.plant.arm, config.plant.disturbance, config.plant.initial_state, dt)?;
        let mut plant = SubSteppedArm { arm, substeps: config.plant.substeps };
        let x0 = config.plant.initial_state;
        for_each_trial(&mut controller, &mut plant, config.trials, &x0.q, &x0.dq, on_trial)
    }
}

/// The two-link plant stepped as a co-simulation master stepping at `sample_time / m` steps the plant
/// FMU: m RK4 steps per sample, from `j·(dt/m)` over the rest of the interval's share, the last one
/// ending on the next sample (one whole step of dt for m = 1).
struct SubSteppedArm {
    arm: TwoLinkArm,
    substeps: usize,
}

impl ArmPlant for SubSteppedArm {
    fn dof(&self) -> usize {
        2
    }

    fn reset(&mut self, q: &[f64], dq: &[f64]) -> Result<()> {
        ArmPlant::reset(&mut self.arm, q, dq)
    }

    fn state(&self) -> (&[f64], &[f64]) {
        ArmPlant::state(&self.arm)
    }

    fn step(&mut self, tau: &[f64]) -> Result<()> {
        let (m, tau) = (self.substeps, [tau[0], tau[1]]);
        if m == 1 {
            return self.arm.step(tau).map(|_| ());
        }
        let dt = self.arm.dt();
        let part = dt / m as f64;
        for j in 0..m {
            let from = j as f64 * part;
            let last = j + 1 == m;
            self.arm.step_part(tau, from, if last { dt - from } else { part }, last)?;
        }
        Ok(())
    }
}

mod runner;

pub use runner::{for_each_trial, run_trials, ArmPlant, SampledController, Trial};
