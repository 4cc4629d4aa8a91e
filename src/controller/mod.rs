//! The six controllers of the paper (SPEC §3), driven one sample at a time.

pub mod arm;
mod config;
mod method;

pub use arm::{ArmController, ArmControllerConfig, ArmControllerState, ArmOutput, JointOutput};
pub use config::ControllerConfig;
pub use method::{Method, ReachingLaw, Surface};

use serde::{Deserialize, Serialize};

use crate::error::{ensure_finite, Error, Result};
use crate::linalg::Vec2;
use crate::plant::ArmParameters;
use crate::reference::{JointSetpoint, Reference, ReferenceSample};

/// What the controller measures at a sample: joint angles and rates.
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize, Deserialize)]
pub struct Measurement {
    /// q [rad].
    pub q: Vec2,
    /// q̇ [rad/s].
    pub dq: Vec2,
}

/// Everything the controller computed at one sample.
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize, Deserialize)]
pub struct ControlOutput {
    /// Joint torques u [N·m], to be held until the next sample.
    pub tau: Vec2,
    /// The reference used at this sample.
    pub reference: ReferenceSample,
    /// e = qd - q [rad].
    pub e: Vec2,
    /// ė = q̇d - q̇ [rad/s].
    pub de: Vec2,
    /// Sliding surface s (the method's own).
    pub s: Vec2,
    /// RBF estimate f̂ [N·m] (0 for methods without the network).
    pub f_hat: Vec2,
    /// Learned feed-forward acceleration a_ff,k(t_n) [rad/s²].
    pub a_ff: Vec2,
    /// Trial this sample belongs to (1-based).
    pub trial: usize,
    /// Sample index within the trial (0-based).
    pub sample: usize,
}

/// One of the six controllers, with its iterative learning across trials.
///
/// Call [`Controller::sample`] once per sample time with the measurement; it returns the torque to hold
/// until the next sample. With `trial_length = T > 0` the controller counts samples, and after the last
/// sample of a trial it applies the learning update and restarts its operators (and, by default, the
/// RBF weights): the caller only has to restart the plant. The whole struct is serde-serialisable, so a
/// run can be saved and resumed exactly (the FMU's get/set state). Deserialisation is checked: a saved
/// state that contradicts its own configuration (e.g. edited by hand) is an
/// [`Error::InconsistentState`], never a controller that could misbehave.
///
/// It is the n-joint [`ArmController`] over the analytic two-link arm (see [`arm`]'s design note), with
/// the paper's reference formulas and the two-link names (`c1`, `measured q2`, `tau1`).
#[derive(Debug, Clone, PartialEq, Deserialize)]
#[serde(try_from = "OwnedSaved")]
pub struct Controller {
    config: ControllerConfig,
    core: ArmController<ArmParameters>,
}

/// The serialised form of a [`Controller`], checked by [`Controller::try_from`] before it becomes one.
#[derive(Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
struct SavedController<C, N, J, L> {
    config: C,
    nominal: N,
    joints: J,
    learning: L,
    samples_per_trial: Option<usize>,
    trial: usize,
    sample: usize,
}

type OwnedSaved = SavedController<ControllerConfig, ArmParameters, Vec<arm::JointLoop>, crate::learning::IterativeLearning>;

impl Serialize for Controller {
    fn serialize<S: serde::Serializer>(&self, s: S) -> std::result::Result<S::Ok, S::Error> {
        let st = self.core.state();
        SavedController {
            config: &self.config,
            nominal: self.core.nominal(),
            joints: &st.joints,
            learning: &st.learning,
            samples_per_trial: st.samples_per_trial,
            trial: st.trial,
            sample: st.sample,
        }
        .serialize(s)
    }
}

impl TryFrom<OwnedSaved> for Controller {
    type Error = Error;

    /// Accept a saved state only if it is what [`Controller::new`] builds from its configuration, up to
    /// the learned values and histories.
    fn try_from(s: OwnedSaved) -> Result<Self> {
        let mut fresh = Controller::new(s.config)?;
        if s.nominal != *fresh.core.nominal() {
            return Err(Error::InconsistentState("the nominal model does not match its configuration".into()));
        }
        let SavedController { joints, learning, samples_per_trial, trial, sample, .. } = s;
        fresh.core.restore(ArmControllerState { joints, learning, samples_per_trial, trial, sample })?;
        Ok(fresh)
    }
}

/// `sign(x)` with sign(0) = 0 (not `f64::signum`, which gives 1 at +0), or `sat(x/φ)` when φ > 0.
#[inline]
pub fn switching(x: f64, boundary_layer: f64) -> f64 {
    if boundary_layer > 0.0 {
        (x / boundary_layer).clamp(-1.0, 1.0)
    } else if x > 0.0 {
        1.0
    } else if x < 0.0 {
        -1.0
    } else {
        0.0
    }
}

impl Controller {
    /// A controller at the start of trial 1; the configuration is validated first.
    pub fn new(config: ControllerConfig) -> Result<Self> {
        config.validate()?;
        let nominal = config.arm.scaled(config.model_scale)?;
        let core = ArmController::new_validated(config.arm_config(), nominal)?;
        Ok(Controller { config, core })
    }

    /// The configuration it runs.
    pub fn config(&self) -> &ControllerConfig {
        &self.config
    }

    /// The trial the next sample belongs to (1-based).
    pub fn trial(&self) -> usize {
        self.core.trial()
    }

    /// Index of the next sample within its trial.
    pub fn sample_index(&self) -> usize {
        self.core.sample_index()
    }

    /// Samples per trial (`None`: one endless trial).
    pub fn samples_per_trial(&self) -> Option<usize> {
        self.core.samples_per_trial()
    }

    /// Global time of the next sample: `((k - 1) N + n) dt`.
    pub fn next_sample_time(&self) -> f64 {
        self.core.next_sample_time()
    }

    /// The learned feed-forward a_ff over the current trial.
    pub fn learned_feedforward(&self) -> &[Vec2] {
        self.core.learning().profile2()
    }

    /// RBF weights of joint `joint` (0-based), if the method has a network.
    pub fn rbf_weights(&self, joint: usize) -> Option<&[f64]> {
        self.core.rbf_weights(joint)
    }

    /// Compute the torque for the next sample from the measurement, following SPEC §3's per-sample order:
    /// e, ė → fractional surface integral → s → sign → fractional derivatives → a → u (nominal model at the
    /// measured state) → NN output with the current W, then the W update → record s for learning.
    ///
    /// `external` is the reference sample when `reference = external` (it is ignored otherwise).
    ///
    /// A non-finite measurement or external reference is rejected before anything changes. A non-finite
    /// torque (an overflow) is detected after the operators and weights took the sample: the controller
    /// is then not advanced, and should be rebuilt rather than fed the same sample again.
    pub fn sample(&mut self, m: &Measurement, external: Option<&ReferenceSample>) -> Result<ControlOutput> {
        let local_t = self.core.sample_index() as f64 * self.config.sample_time;
        let global_t = self.next_sample_time();
        for (name, v) in [("measured q1", m.q[0]), ("measured q2", m.q[1]), ("measured dq1", m.dq[0]), ("measured dq2", m.dq[1])] {
            ensure_finite(name, global_t, v)?;
        }
        let r = match self.config.reference {
            Reference::External => {
                let r = external.ok_or_else(|| Error::invalid("reference", "external", "an external reference sample"))?;
                let entries = [
                    ("reference qd1", r.qd[0]),
                    ("reference qd2", r.qd[1]),
                    ("reference dqd1", r.dqd[0]),
                    ("reference dqd2", r.dqd[1]),
                    ("reference ddqd1", r.ddqd[0]),
                    ("reference ddqd2", r.ddqd[1]),
                ];
                for (name, v) in entries {
                    ensure_finite(name, global_t, v)?;
                }
                *r
            }
            other => other.at(local_t).expect("internal references are defined at every time"),
        };
        let setpoints = [0, 1].map(|i| JointSetpoint { qd: r.qd[i], dqd: r.dqd[i], ddqd: r.ddqd[i] });
        let out = self.core.sample_checked(&m.q, &m.dq, &setpoints)?;
        let [j0, j1] = out.joints.first_chunk::<2>().expect("the two-link core has two joints");
        Ok(ControlOutput {
            tau: *out.tau.first_chunk::<2>().expect("the two-link core has two joints"),
            reference: r,
            e: [j0.e, j1.e],
            de: [j0.de, j1.de],
            s: [j0.s, j1.s],
            f_hat: [j0.f_hat, j1.f_hat],
            a_ff: [j0.a_ff, j1.a_ff],
            trial: out.trial,
            sample: out.sample,
        })
    }

    /// Close the running trial: apply the learning update and restart the operators (and the RBF weights
    /// unless `keep_weights`). [`Controller::sample`] calls it by itself at each trial boundary.
    pub fn begin_next_trial(&mut self) {
        self.core.begin_next_trial();
    }
}

#[cfg(test)]
mod tests;
#[cfg(test)]
mod tests_arm;
