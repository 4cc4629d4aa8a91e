use std::path::Path;

use serde::{Deserialize, Serialize};

use fosmc::controller::{Method, TwoLinkControllerConfig};
use fosmc::error::{check, Error, Result};
use fosmc::experiment::{ExperimentConfig, PlantConfig};
use fosmc::plant::TwoLinkState;
use fosmc::reference::Reference;

/// Settings of the unit-step test (Table 3, SPEC §2).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct StepTestConfig {
    /// Length of the single trial \[s\] (2).
    pub duration: f64,
    /// Start state (at rest at q = 0).
    pub initial_state: TwoLinkState,
}

impl Default for StepTestConfig {
    fn default() -> Self {
        StepTestConfig { duration: 2.0, initial_state: TwoLinkState::rest() }
    }
}

/// Everything `reproduce` runs, with the SPEC defaults; read from TOML with `--config FILE`.
///
/// ```toml
/// trials = 10
/// methods = ["ismc", "rfismsc"]
/// [controller]
/// beta = 0.6
/// [controller.fractional]
/// method = "short_memory"
/// memory_length = 500
/// [plant.disturbance]
/// enabled = false
/// [step]
/// duration = 2.0
/// ```
///
/// `controller.method` and `controller.reference` are set per run and ignored here.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct ReproduceConfig {
    /// Trials of the tracking experiment (10).
    pub trials: usize,
    /// Methods to run (all six).
    pub methods: Vec<Method>,
    /// Controller settings shared by every method.
    pub controller: TwoLinkControllerConfig,
    /// The plant of the tracking experiment.
    pub plant: PlantConfig,
    /// The unit-step test.
    pub step: StepTestConfig,
}

impl Default for ReproduceConfig {
    fn default() -> Self {
        let tracking = ExperimentConfig::default();
        ReproduceConfig {
            trials: tracking.trials,
            methods: Method::ALL.to_vec(),
            controller: tracking.controller,
            plant: tracking.plant,
            step: StepTestConfig::default(),
        }
    }
}

/// Read the file at `path` and `parse` its text; read errors and [`Error::Config`] messages are prefixed
/// with the file name (an out-of-range value keeps its own message, which names the field).
pub(crate) fn parse_file<T>(path: &Path, parse: impl FnOnce(&str) -> Result<T>) -> Result<T> {
    let text = std::fs::read_to_string(path).map_err(|e| Error::Config(format!("{}: {e}", path.display())))?;
    parse(&text).map_err(|e| match e {
        Error::Config(m) => Error::Config(format!("{}: {m}", path.display())),
        other => other,
    })
}

impl ReproduceConfig {
    /// Read a TOML file; unknown keys and out-of-range values are errors naming the key.
    pub fn from_toml_file(path: &Path) -> Result<Self> {
        parse_file(path, Self::from_toml_str)
    }

    /// Parse TOML text and validate it.
    pub fn from_toml_str(text: &str) -> Result<Self> {
        let cfg: ReproduceConfig = toml::from_str(text).map_err(|e| Error::Config(e.to_string()))?;
        cfg.validate()?;
        Ok(cfg)
    }

    /// Check every field (each experiment is validated again when it runs).
    pub fn validate(&self) -> Result<()> {
        if self.methods.is_empty() {
            return Err(Error::invalid("methods", "[]", "at least one of ismc, rism, fism, rfism, fismsc, rfismsc"));
        }
        check::positive("step.duration", self.step.duration)?;
        self.step.initial_state.validate("step.initial_state")?;
        for m in &self.methods {
            self.tracking(*m).validate()?;
            self.step_test(*m).validate()?;
        }
        Ok(())
    }

    /// The tracking experiment of `method` (sine reference, `trials` trials).
    pub fn tracking(&self, method: Method) -> ExperimentConfig {
        ExperimentConfig {
            controller: TwoLinkControllerConfig { method, reference: Reference::Sine, ..self.controller.clone() },
            plant: self.plant,
            trials: self.trials,
        }
    }

    /// The unit-step test of `method`: one trial, no learned feed-forward, the network adapting online.
    pub fn step_test(&self, method: Method) -> ExperimentConfig {
        ExperimentConfig {
            controller: TwoLinkControllerConfig {
                method,
                reference: Reference::Step,
                trial_length: self.step.duration,
                ..self.controller.clone()
            },
            plant: PlantConfig { initial_state: self.step.initial_state, ..self.plant },
            trials: 1,
        }
    }
}
