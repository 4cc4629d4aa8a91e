use serde::{Deserialize, Serialize};

use super::{ArmControllerConfig, Method};
use crate::error::{check, Error, Result};
use crate::fractional::FractionalConfig;
use crate::plant::{ArmParameters, Disturbance};
use crate::reference::{ArmReference, Reference};

/// Every setting of a controller, with the SPEC §3 defaults. Each field is also a TOML key
/// (section `[controller]`) and, for the scalars, an FMU parameter.
/// At most this many samples per trial (10⁷: 2 × 160 MB of learning profile): a larger trial, e.g.
/// `sample_time = 1e-9` with the default 5 s, is refused by name instead of aborting on allocation.
pub const MAX_SAMPLES_PER_TRIAL: usize = 10_000_000;

#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct ControllerConfig {
    /// Which of the six methods.
    pub method: Method,
    /// Controller sample time dt \[s\] (1e-3).
    pub sample_time: f64,
    /// Surface gains c = diag(c1, c2) (40, 40).
    pub c: [f64; 2],
    /// λ of the exponential reaching law (0.5).
    pub lambda: f64,
    /// k of the reaching laws (50).
    pub k: f64,
    /// Fractional order β, 0 < β < 1 (0.7).
    pub beta: f64,
    /// γ of the robust term γ sign(s) of the RBF variants [N·m] (0.5).
    pub gamma: f64,
    /// Γ of the adaptive law (eq. 14) (500).
    pub adaptation_gain: f64,
    /// Width b_j of the Gaussians (10).
    pub rbf_width: f64,
    /// Scalar centres c_j, each used for (e, ė) ({-1.5, -1, ..., 1.5}).
    pub rbf_centres: Vec<f64>,
    /// Learning gain L [1/s] (10).
    pub learning_gain: f64,
    /// Trial length T \[s\] (5); 0 = one endless trial, no learning.
    pub trial_length: f64,
    /// ρ: the nominal model is ρ·(M, C, G) (0.8; 1 = exact model).
    pub model_scale: f64,
    /// Which reference to track.
    pub reference: Reference,
    /// How the fractional operators are evaluated.
    pub fractional: FractionalConfig,
    /// Boundary layer φ: sign(s) → sat(s/φ) when φ > 0 (0: pure sign, as in the paper).
    pub boundary_layer: f64,
    /// Keep the RBF weights from one trial to the next (default: restart at 0).
    pub keep_weights: bool,
    /// Add the known disturbance F(t) to u, as the paper's eq. (13) writes (default off: it would cancel
    /// the disturbance exactly and leave the network nothing to learn).
    pub disturbance_feedforward: bool,
    /// The arm coefficients the nominal model is scaled from.
    pub arm: ArmParameters,
    /// The disturbance model, used only with `disturbance_feedforward`.
    pub disturbance: Disturbance,
}

impl Default for ControllerConfig {
    fn default() -> Self {
        ControllerConfig {
            method: Method::Ismc,
            sample_time: 1e-3,
            c: [40.0, 40.0],
            lambda: 0.5,
            k: 50.0,
            beta: 0.7,
            gamma: 0.5,
            adaptation_gain: 500.0,
            rbf_width: 10.0,
            rbf_centres: vec![-1.5, -1.0, -0.5, 0.0, 0.5, 1.0, 1.5],
            learning_gain: 10.0,
            trial_length: 5.0,
            model_scale: 0.8,
            reference: Reference::Sine,
            fractional: FractionalConfig::default(),
            boundary_layer: 0.0,
            keep_weights: false,
            disturbance_feedforward: false,
            arm: ArmParameters::default(),
            disturbance: Disturbance::default(),
        }
    }
}

impl ControllerConfig {
    /// The SPEC defaults for `method`.
    pub fn for_method(method: Method) -> Self {
        ControllerConfig { method, ..Self::default() }
    }

    /// Check every field; the error names the field, the value and the allowed range.
    pub fn validate(&self) -> Result<()> {
        // Everything the n-joint configuration has (with the two-link names `c1`, `c2`), then the arm.
        self.arm_config().validate_named(2, &|i, field| format!("{field}{}", i + 1))?;
        check::positive("model_scale", self.model_scale)?;
        let nominal_finite = self.arm.scaled(self.model_scale).is_ok_and(|a| [a.nu, a.a, a.b, a.g1, a.g2].iter().all(|v| v.is_finite()));
        if !nominal_finite {
            return Err(Error::invalid(
                "model_scale",
                self.model_scale,
                "a positive scale that keeps the nominal model model_scale·(nu, a, b, g1, g2) finite",
            ));
        }
        self.arm.validate()?;
        Ok(())
    }

    /// The n-joint controller's configuration of the same controller (two joints; the reference is
    /// supplied sample by sample, with the paper's formulas).
    pub fn arm_config(&self) -> ArmControllerConfig {
        ArmControllerConfig {
            method: self.method,
            sample_time: self.sample_time,
            c: self.c.to_vec(),
            lambda: self.lambda,
            k: self.k,
            beta: self.beta,
            gamma: self.gamma,
            adaptation_gain: self.adaptation_gain,
            rbf_width: self.rbf_width,
            rbf_centres: self.rbf_centres.clone(),
            learning_gain: self.learning_gain,
            trial_length: self.trial_length,
            reference: ArmReference::new(Reference::External, 2),
            fractional: self.fractional,
            boundary_layer: self.boundary_layer,
            keep_weights: self.keep_weights,
            disturbance_feedforward: self.disturbance_feedforward,
            disturbance: self.disturbance,
        }
    }

    /// N = round(T / dt) samples per trial (half-open [0, T)), or `None` for an endless trial.
    pub fn samples_per_trial(&self) -> Option<usize> {
        if self.trial_length > 0.0 {
            Some((self.trial_length / self.sample_time).round() as usize)
        } else {
            None
        }
    }
}
