//! A textbook computed-torque PD, the reference point beside the six methods on an arm that is not the
//! paper's: what a control engineer would try first on the same nominal model, the same reference and
//! the same torque limits. It is none of the paper's methods and learns nothing.
//!
//! ```text
//! e = q_d - q,  ė = q̇_d - q̇
//! τ = M̂(q) (q̈_d + 2ζω_n ė + ω_n² e) + b̂(q, q̇),   then saturated at ±limit per joint
//! ```
//!
//! With an exact nominal model each joint's error obeys ë + 2ζω_n ė + ω_n² e = 0: critically damped at
//! ζ = 1, with a bandwidth ω_n that must stay well below the sample rate (ω_n · dt ≤ 0.5 is checked). The
//! defaults (ω_n = 50 rad/s, ζ = 1) are the usual first choice for a 1–2 ms loop.

use serde::{Deserialize, Serialize};

use super::arm::{ArmOutput, JointOutput};
use crate::error::{check, ensure_finite, Error, Result};
use crate::experiment::SampledController;
use crate::nominal::{check_len, NominalModel};
use crate::reference::{ArmReference, Reference};

/// Every setting of a [`ComputedTorquePd`].
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct ComputedTorquePdConfig {
    /// Sample time dt \[s\].
    pub sample_time: f64,
    /// Natural frequency ω_n of the error dynamics [rad/s] (50).
    pub natural_frequency: f64,
    /// Damping ratio ζ (1: critically damped).
    pub damping_ratio: f64,
    /// Trial length T \[s\] (5); 0 = one endless trial.
    pub trial_length: f64,
    /// The reference: kind (sine or step) and each joint's parameters.
    pub reference: ArmReference,
    /// Torque limit of each joint [N·m]; empty: none.
    pub torque_limit: Vec<f64>,
}

impl Default for ComputedTorquePdConfig {
    fn default() -> Self {
        ComputedTorquePdConfig {
            sample_time: 1e-3,
            natural_frequency: 50.0,
            damping_ratio: 1.0,
            trial_length: 5.0,
            reference: ArmReference::default(),
            torque_limit: Vec::new(),
        }
    }
}

/// The bandwidth a sampled PD keeps stable margins at: ω_n · dt at most this.
pub const MAX_BANDWIDTH_SAMPLES: f64 = 0.5;

impl ComputedTorquePdConfig {
    /// Check every field for an `n`-joint arm.
    pub fn validate(&self, n: usize) -> Result<()> {
        check::positive("sample_time", self.sample_time)?;
        check::positive("natural_frequency", self.natural_frequency)?;
        if self.natural_frequency * self.sample_time > MAX_BANDWIDTH_SAMPLES {
            return Err(Error::invalid(
                "natural_frequency",
                self.natural_frequency,
                format!(
                    "at most {MAX_BANDWIDTH_SAMPLES} / sample_time = {} rad/s",
                    MAX_BANDWIDTH_SAMPLES / self.sample_time
                ),
            ));
        }
        check::positive("damping_ratio", self.damping_ratio)?;
        check::non_negative("trial_length", self.trial_length)?;
        if self.reference.kind == Reference::External {
            return Err(Error::invalid(
                "reference",
                "external",
                "sine or step (the reference point runs on its own reference)",
            ));
        }
        self.reference.validate(n)?;
        check::torque_limits(&self.torque_limit, n, &|i| format!("torque_limit[{i}]"))
    }
}

/// The computed-torque PD of an n-joint arm over a nominal model `M` (see the module's note).
#[derive(Debug, Clone)]
pub struct ComputedTorquePd<M> {
    config: ComputedTorquePdConfig,
    nominal: M,
    samples_per_trial: Option<usize>,
    trial: usize,
    sample: usize,
    acc: Vec<f64>,
    out: ArmOutput,
}

impl<M: NominalModel> ComputedTorquePd<M> {
    /// A controller at the start of trial 1; the configuration is checked for the model's joints.
    pub fn new(config: ComputedTorquePdConfig, nominal: M) -> Result<Self> {
        let n = nominal.dof();
        config.validate(n)?;
        let samples_per_trial = super::arm::samples_per_trial(config.trial_length, config.sample_time);
        Ok(ComputedTorquePd {
            config,
            nominal,
            samples_per_trial,
            trial: 1,
            sample: 0,
            acc: vec![0.0; n],
            out: ArmOutput::zeros(n),
        })
    }

    /// The configuration it runs.
    pub fn config(&self) -> &ComputedTorquePdConfig {
        &self.config
    }
}

impl<M: NominalModel> SampledController for ComputedTorquePd<M> {
    fn dof(&self) -> usize {
        self.nominal.dof()
    }

    fn sample_time(&self) -> f64 {
        self.config.sample_time
    }

    fn samples_per_trial(&self) -> Option<usize> {
        self.samples_per_trial
    }

    fn torque_limit(&self) -> &[f64] {
        &self.config.torque_limit
    }

    fn sample(&mut self, q: &[f64], dq: &[f64]) -> Result<&ArmOutput> {
        let n = self.nominal.dof();
        check_len("q", q, n)?;
        check_len("dq", dq, n)?;
        let dt = self.config.sample_time;
        let t = self.sample as f64 * dt;
        let global_t = (self.samples_per_trial.unwrap_or(0) * (self.trial - 1) + self.sample) as f64 * dt;
        let (wn, zeta) = (self.config.natural_frequency, self.config.damping_ratio);
        let (kp, kd) = (wn * wn, 2.0 * zeta * wn);
        for i in 0..n {
            // The names are formatted only on the error path: a sample allocates nothing.
            if !q[i].is_finite() {
                ensure_finite(&format!("measured q{}", i + 1), global_t, q[i])?;
            }
            if !dq[i].is_finite() {
                ensure_finite(&format!("measured dq{}", i + 1), global_t, dq[i])?;
            }
            let r = self.config.reference.setpoint(i, t).expect("validated: a sine or step entry per joint");
            let (e, de) = (r.qd - q[i], r.dqd - dq[i]);
            self.acc[i] = r.ddqd + kd * de + kp * e;
            // The PD's "surface", recorded like the methods' s: the error combination it drives to 0.
            self.out.joints[i] = JointOutput { setpoint: r, e, de, s: de + (kp / kd) * e, ..JointOutput::default() };
        }
        self.nominal.inverse_dynamics(q, dq, &self.acc, &mut self.out.tau)?;
        self.out.tau_demanded.copy_from_slice(&self.out.tau);
        for i in 0..n {
            if !self.out.tau_demanded[i].is_finite() {
                ensure_finite(&format!("tau{}", i + 1), global_t, self.out.tau_demanded[i])?;
            }
            if let Some(&lim) = self.config.torque_limit.get(i) {
                self.out.tau[i] = self.out.tau[i].clamp(-lim, lim);
            }
        }
        (self.out.trial, self.out.sample) = (self.trial, self.sample);
        self.sample += 1;
        if Some(self.sample) == self.samples_per_trial {
            self.sample = 0;
            self.trial += 1;
        }
        Ok(&self.out)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::experiment::run_trials;
    use crate::plant::{Disturbance, TwoLinkArm, TwoLinkParameters, TwoLinkState};

    /// On the paper's arm with an exact nominal model the error stays at the discretisation floor; with
    /// the paper's 0.8 model error it stays bounded and small: a PD of this bandwidth leaves a steady
    /// error of about (model error · τ) / (M ω_n²), a few mrad here. Bounds: 1e-3 rad exact, 0.05 rad at
    /// ρ = 0.8 (an order above the measured values, below any divergence).
    #[test]
    fn tracks_the_paper_arm() {
        for (rho, bound) in [(1.0, 1e-3), (0.8, 0.05)] {
            let config = ComputedTorquePdConfig {
                reference: ArmReference::paper_sine(),
                trial_length: 2.0,
                ..ComputedTorquePdConfig::default()
            };
            let nominal = TwoLinkParameters::default().scaled(rho).unwrap();
            let mut pd = ComputedTorquePd::new(config.clone(), nominal).unwrap();
            let (q0, dq0) = config.reference.initial_state().unwrap();
            let start = TwoLinkState { q: [q0[0], q0[1]], dq: [dq0[0], dq0[1]] };
            let mut plant = TwoLinkArm::new(
                TwoLinkParameters::default(),
                Disturbance { enabled: false, ..Disturbance::default() },
                start,
                1e-3,
            )
            .unwrap();
            let trials = run_trials(&mut pd, &mut plant, 1, &q0, &dq0).unwrap();
            let worst = (0..2).map(|j| trials[0].metrics(j, 2.0).max_abs_e).fold(0.0, f64::max);
            assert!(worst < bound, "ρ = {rho}: max|e| = {worst} rad, bound {bound}");
        }
    }

    /// The applied torque never leaves the limit; the demanded one is kept as computed.
    #[test]
    fn saturates_at_the_limit() {
        let config = ComputedTorquePdConfig {
            reference: ArmReference::paper_sine(),
            torque_limit: vec![5.0, 5.0],
            ..ComputedTorquePdConfig::default()
        };
        let mut pd = ComputedTorquePd::new(config, TwoLinkParameters::default().scaled(0.8).unwrap()).unwrap();
        let out = pd.sample(&[0.5, -0.5], &[0.0, 0.0]).unwrap();
        assert!(
            out.tau_demanded.iter().any(|t| t.abs() > 5.0),
            "the test needs a demanded torque beyond the limit: {:?}",
            out.tau_demanded
        );
        for (&u, &d) in out.tau.iter().zip(&out.tau_demanded) {
            assert_eq!(u, d.clamp(-5.0, 5.0));
        }
    }

    #[test]
    fn refuses_bad_settings() {
        let n = |c: ComputedTorquePdConfig| {
            ComputedTorquePd::new(c, TwoLinkParameters::default().scaled(1.0).unwrap()).unwrap_err().to_string()
        };
        let base =
            ComputedTorquePdConfig { reference: ArmReference::paper_sine(), ..ComputedTorquePdConfig::default() };
        assert!(n(ComputedTorquePdConfig { natural_frequency: 1000.0, ..base.clone() }).contains("natural_frequency"));
        assert!(n(ComputedTorquePdConfig { torque_limit: vec![1.0], ..base.clone() }).contains("torque_limit"));
        assert!(n(ComputedTorquePdConfig { torque_limit: vec![1.0, -1.0], ..base.clone() }).contains("torque_limit[1]"));
        assert!(n(ComputedTorquePdConfig { reference: ArmReference::new(Reference::External, 2), ..base })
            .contains("reference"));
    }
}
