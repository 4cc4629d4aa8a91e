use super::{ArmControllerConfig, Method};
use crate::error::{check, Error, Result};
use crate::fractional::FractionalConfig;
use crate::plant::{Disturbance, TwoLinkParameters};
use crate::reference::{ArmReference, Reference};

/// At most this many samples per trial (10⁷: 2 × 160 MB of learning profile): a larger trial, e.g.
/// `sample_time = 1e-9` with the default 5 s, is refused by name instead of aborting on allocation.
pub const MAX_SAMPLES_PER_TRIAL: usize = 10_000_000;

controller_config! {
    /// Every setting of the paper's two-link controller, with the SPEC §3 defaults. Each field is also a
    /// TOML key (section `[controller]`) and, for the scalars, an FMU parameter.
    pub struct TwoLinkControllerConfig {
        /// Surface gains c = diag(c1, c2) (40, 40).
        c: [f64; 2],
        /// Which reference to track.
        reference: Reference,
        after_trial_length {
            /// ρ: the nominal model is ρ·(M, C, G) (0.8; 1 = exact model).
            model_scale: f64,
            /// Torque limit of each joint [N·m] (empty: none, the paper's arm); every method's torque
            /// saturates at it, as on an MJCF arm (a sweep can map the methods against it).
            torque_limit: Vec<f64>,
        }
        before_disturbance {
            /// The arm coefficients the nominal model is scaled from.
            arm: TwoLinkParameters,
        }
    }
}

impl Default for TwoLinkControllerConfig {
    fn default() -> Self {
        TwoLinkControllerConfig {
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
            torque_limit: Vec::new(),
            reference: Reference::Sine,
            fractional: FractionalConfig::default(),
            boundary_layer: 0.0,
            keep_weights: false,
            disturbance_feedforward: false,
            arm: TwoLinkParameters::default(),
            disturbance: Disturbance::default(),
        }
    }
}

impl TwoLinkControllerConfig {
    /// The SPEC defaults for `method`.
    pub fn for_method(method: Method) -> Self {
        TwoLinkControllerConfig { method, ..Self::default() }
    }

    /// Check every field; the error names the field, the value and the allowed range.
    pub fn validate(&self) -> Result<()> {
        // Everything the n-joint configuration has (with the two-link names `c1`, `c2`), then the arm.
        self.arm_config().validate_named(2, &|i, field| format!("{field}{}", i + 1))?;
        check::positive("model_scale", self.model_scale)?;
        let nominal_finite =
            self.arm.scaled(self.model_scale).is_ok_and(|a| [a.nu, a.a, a.b, a.g1, a.g2].iter().all(|v| v.is_finite()));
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
        copy_shared_settings!(
            self,
            ArmControllerConfig {
                c: self.c.to_vec(),
                reference: ArmReference::new(Reference::External, 2),
                torque_limit: self.torque_limit.clone(),
                per_joint: super::JointGains::default(),
            }
        )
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
