//! The command-line flags `arm-experiment` and `tune` share: which arm, which methods, and what of its
//! configuration to override, so that a run `tune` searched is the run `arm-experiment` repeats.

use std::path::PathBuf;

use fosmc::Method;
use fosmc_mujoco::experiment::ArmExperimentConfig;
use fosmc_mujoco::MujocoError;

/// The arm and the configuration's overrides (flattened into each command's own flags).
#[derive(clap::Args, Debug, Default)]
pub struct ArmFlags {
    /// TOML file with any field of `ArmExperimentConfig` (`models/*.toml`, `configs/<method>.toml`); the flags
    /// below override it.
    #[arg(long, value_name = "FILE")]
    pub config: Option<PathBuf>,
    /// The arm's MJCF (the true model the plant simulates).
    #[arg(long, value_name = "FILE")]
    pub mjcf: Option<PathBuf>,
    /// A separate nominal MJCF for the controller (default: the arm's own, scaled by the model scale).
    #[arg(long, value_name = "FILE")]
    pub nominal: Option<PathBuf>,
    /// Methods, comma-separated (ismc, rism, fism, rfism, fismsc, rfismsc; default: all six).
    #[arg(long, value_name = "LIST", value_delimiter = ',')]
    pub method: Vec<Method>,
    /// ρ: the nominal model is ρ · mj_inverse.
    #[arg(long, value_name = "RHO", allow_negative_numbers = true)]
    pub model_scale: Option<f64>,
    /// The disturbance pulse's amplitude on every joint [N·m].
    #[arg(long, value_name = "F", allow_negative_numbers = true)]
    pub disturbance_amplitude: Option<f64>,
    /// The joints to control, comma-separated MJCF names (default: the actuated hinge and slide joints).
    #[arg(long, value_name = "LIST", value_delimiter = ',')]
    pub joints: Vec<String>,
    /// The MJCF keyframe the arm and its scene start from and the default reference swings about:
    /// `first` (default: the first keyframe, if any), `none` (qpos0 as compiled), a name or a 0-based index.
    #[arg(long, value_name = "NAME|none")]
    pub keyframe: Option<String>,
    /// Run the gains, the pulse and the default reference as configured instead of sized to the arm
    /// (`size_gains = false`): what the controller FMU packaged `--no-sizing` runs.
    #[arg(long)]
    pub no_sizing: bool,
}

impl ArmFlags {
    /// The configuration: the TOML file's (or the defaults), with the flags given applied over it.
    pub fn config(&self) -> Result<ArmExperimentConfig, MujocoError> {
        let mut config = match &self.config {
            Some(path) => ArmExperimentConfig::from_toml_file(path)?,
            None => ArmExperimentConfig::default(),
        };
        if let Some(m) = &self.mjcf {
            config.mjcf = m.clone();
        }
        if let Some(m) = &self.nominal {
            config.nominal = Some(m.clone());
        }
        if !self.method.is_empty() {
            config.methods = self.method.clone();
        }
        if let Some(rho) = self.model_scale {
            config.model_scale = rho;
        }
        if self.no_sizing {
            config.size_gains = false;
        }
        if let Some(f) = self.disturbance_amplitude {
            config.disturbance.amplitude = f;
        }
        if !self.joints.is_empty() {
            config.joints = self.joints.clone();
        }
        if let Some(k) = &self.keyframe {
            config.keyframe = k.clone();
        }
        Ok(config)
    }
}
