//! The six controllers of the paper (SPEC §3), driven one sample at a time.

pub mod arm;
mod config;
mod method;

pub use arm::{ArmController, ArmControllerConfig, ArmControllerState, ArmOutput, JointOutput};
use arm::JointLoop;
pub use config::{ControllerConfig, MAX_SAMPLES_PER_TRIAL};
pub use method::{Method, ReachingLaw, Surface};

use serde::{Deserialize, Serialize};

use crate::error::{ensure_finite, Error, Result};
use crate::fractional::FractionalDerivative;
use crate::learning::IterativeLearning;
use crate::linalg::Vec2;
use crate::plant::ArmParameters;
use crate::rbf::RbfNetwork;
use crate::reference::{Reference, ReferenceSample};

/// What the controller measures at a sample: joint angles and rates.
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize, Deserialize)]
pub struct Measurement {
    /// q \[rad\].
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
    /// e = qd - q \[rad\].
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
/// The two joints' law is written out for two (each pair of operators pushed together); for any number
/// of joints and nominal model, [`ArmController`] runs the same law (`tests_arm.rs` checks that the two
/// give the same numbers bit for bit over the analytic arm).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(try_from = "SavedController")]
pub struct Controller {
    config: ControllerConfig,
    nominal: ArmParameters,
    joints: [JointLoop; 2],
    learning: IterativeLearning,
    /// Samples per trial; `None` for one endless trial (no learning).
    samples_per_trial: Option<usize>,
    trial: usize,
    sample: usize,
}

/// The serialised form of a [`Controller`], checked by [`Controller::try_from`] before it becomes one.
#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct SavedController {
    config: ControllerConfig,
    nominal: ArmParameters,
    joints: [JointLoop; 2],
    learning: IterativeLearning,
    samples_per_trial: Option<usize>,
    trial: usize,
    sample: usize,
}

impl TryFrom<SavedController> for Controller {
    type Error = Error;

    /// Accept a saved state only if it is what [`Controller::new`] builds from its configuration, up to
    /// the learned values and histories.
    fn try_from(s: SavedController) -> Result<Self> {
        let fresh = Controller::new(s.config.clone())?;
        let mismatch = |what: String| Err(Error::InconsistentState(format!("{what} does not match its configuration")));
        if s.nominal != fresh.nominal {
            return mismatch("the nominal model".into());
        }
        if s.samples_per_trial != fresh.samples_per_trial || !s.learning.same_learning_as(&fresh.learning) {
            return mismatch("the trial length or the learned feed-forward".into());
        }
        if s.trial == 0 || s.samples_per_trial.is_some_and(|n| s.sample >= n) {
            return mismatch(format!("trial {} sample {}", s.trial, s.sample));
        }
        for (j, (a, b)) in s.joints.iter().zip(&fresh.joints).enumerate() {
            if !a.same_structure_as(b) {
                return mismatch(format!("joint {}'s fractional operators or RBF network", j + 1));
            }
        }
        let SavedController { config, nominal, joints, learning, samples_per_trial, trial, sample } = s;
        Ok(Controller { config, nominal, joints, learning, samples_per_trial, trial, sample })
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
        let make_joint =
            || JointLoop::new(config.method, config.beta, config.sample_time, &config.fractional, &config.rbf_centres, config.rbf_width);
        let joints = [make_joint()?, make_joint()?];
        let samples_per_trial = config.samples_per_trial();
        let learning = IterativeLearning::try_new(config.learning_gain, samples_per_trial.unwrap_or(0))?;
        Ok(Controller { config, nominal, joints, learning, samples_per_trial, trial: 1, sample: 0 })
    }

    /// The configuration it runs.
    pub fn config(&self) -> &ControllerConfig {
        &self.config
    }

    /// The trial the next sample belongs to (1-based).
    pub fn trial(&self) -> usize {
        self.trial
    }

    /// Index of the next sample within its trial.
    pub fn sample_index(&self) -> usize {
        self.sample
    }

    /// Samples per trial (`None`: one endless trial).
    pub fn samples_per_trial(&self) -> Option<usize> {
        self.samples_per_trial
    }

    /// Global time of the next sample: `((k - 1) N + n) dt`.
    pub fn next_sample_time(&self) -> f64 {
        let n = self.samples_per_trial.unwrap_or(0) * (self.trial - 1) + self.sample;
        n as f64 * self.config.sample_time
    }

    /// The learned feed-forward a_ff over the current trial.
    pub fn learned_feedforward(&self) -> &[Vec2] {
        self.learning.profile()
    }

    /// RBF weights of joint `joint` (0-based), if the method has a network.
    pub fn rbf_weights(&self, joint: usize) -> Option<&[f64]> {
        self.joints.get(joint)?.rbf.as_ref().map(RbfNetwork::weights)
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
        let n = self.sample;
        let local_t = n as f64 * self.config.sample_time;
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
        let cfg = &self.config;
        let a_ff = self.learning.feedforward(n);
        let e = [r.qd[0] - m.q[0], r.qd[1] - m.q[1]];
        let de = [r.dqd[0] - m.dq[0], r.dqd[1] - m.dq[1]];
        // The two joints' operators of one kind share their order, so each pair is pushed together
        // (`FractionalDerivative::push_pair`: bit for bit two pushes, in one interleaved pass).
        let [j0, j1] = &mut self.joints;
        let integral = match (j0.surface_integral.as_mut(), j1.surface_integral.as_mut()) {
            (Some(a), Some(b)) => Some(FractionalDerivative::push_pair(a, b, de[0], de[1])),
            _ => None,
        };
        let s = [0, 1].map(|i| cfg.c[i] * e[i] + integral.map_or(de[i], |d| d[i]));
        let sw = s.map(|v| switching(v, cfg.boundary_layer));
        let reaching = [0, 1].map(|i| cfg.c[i] * de[i] + cfg.lambda * sw[i] + cfg.k * s[i]);
        let mut derivative = |xa: f64, xb: f64| match (j0.reaching_derivative.as_mut(), j1.reaching_derivative.as_mut()) {
            (Some(a), Some(b)) => FractionalDerivative::push_pair(a, b, xa, xb),
            _ => unreachable!("Controller::new and the checked deserialisation build the operators each method needs"),
        };
        let a = match (cfg.method.surface(), cfg.method.reaching_law()) {
            (Surface::Classic, ReachingLaw::Exponential) => reaching,
            (Surface::Classic, ReachingLaw::Fractional) => {
                let d = derivative(sw[0], sw[1]);
                [0, 1].map(|i| cfg.c[i] * de[i] + cfg.k * d[i])
            }
            (Surface::Fractional, _) => derivative(reaching[0], reaching[1]),
        };
        let mut acc = [0.0; 2];
        let mut f_hat = [0.0; 2];
        let mut robust = [0.0; 2];
        for i in 0..2 {
            acc[i] = r.ddqd[i] + a[i] + a_ff[i];
            if let Some(net) = self.joints[i].rbf.as_mut() {
                f_hat[i] = net.output_then_adapt([e[i], de[i]], s[i], cfg.adaptation_gain, cfg.sample_time);
                robust[i] = cfg.gamma * sw[i];
            }
        }
        let (mass, bias) = self.nominal.mass_and_bias(m.q, m.dq);
        let mut tau = crate::linalg::add(mass.mul_vec(acc), bias);
        let f_known = if cfg.disturbance_feedforward { cfg.disturbance.at(local_t) } else { 0.0 };
        for i in 0..2 {
            tau[i] += f_hat[i] + robust[i] + f_known;
        }
        ensure_finite("tau1", global_t, tau[0])?;
        ensure_finite("tau2", global_t, tau[1])?;
        self.learning.record(n, s);
        let out = ControlOutput { tau, reference: r, e, de, s, f_hat, a_ff, trial: self.trial, sample: n };
        self.sample += 1;
        if Some(self.sample) == self.samples_per_trial {
            self.begin_next_trial();
        }
        Ok(out)
    }

    /// Close the running trial: apply the learning update and restart the operators (and the RBF weights
    /// unless `keep_weights`). [`Controller::sample`] calls it by itself at each trial boundary.
    pub fn begin_next_trial(&mut self) {
        self.learning.end_trial();
        let keep = self.config.keep_weights;
        self.joints.iter_mut().for_each(|j| j.reset(keep));
        self.trial += 1;
        self.sample = 0;
    }
}

#[cfg(test)]
mod tests;
#[cfg(test)]
mod tests_arm;
