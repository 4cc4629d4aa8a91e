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

/// `sign(s)` (`sat(s/φ)` with a boundary layer) and the exponential reaching term `c ė + λ sign(s) + k s`
/// of both joints (eq. 28's bracket).
#[inline]
fn reaching_terms(cfg: &ControllerConfig, de: Vec2, s: Vec2) -> (Vec2, Vec2) {
    let sw = s.map(|v| switching(v, cfg.boundary_layer));
    let reaching = [0, 1].map(|i| cfg.c[i] * de[i] + cfg.lambda * sw[i] + cfg.k * s[i]);
    (sw, reaching)
}

/// What the reaching derivatives D^(1-β) act on, if the method has them: `sign(s)` for FISM (eq. 32),
/// the whole reaching term for FISMSC (eq. 28; one operator on the sum, by linearity).
#[inline]
pub(crate) fn derivative_input<T>(method: Method, sw: T, reaching: T) -> Option<T> {
    match (method.surface(), method.reaching_law()) {
        (Surface::Classic, ReachingLaw::Exponential) => None,
        (Surface::Classic, ReachingLaw::Fractional) => Some(sw),
        (Surface::Fractional, _) => Some(reaching),
    }
}

/// How one sample meets the two joints' operators and networks: [`Take`] advances them (a sample),
/// [`Peek`] reads what they would give (the outputs before the sample is committed).
trait JointOps {
    /// D^(β-1) of both joints' ė (the FISMSC surface, eq. 24), if the method has it.
    fn integral(&mut self, de: Vec2) -> Option<Vec2>;
    /// D^(1-β) of both joints' reaching input.
    fn derivative(&mut self, x: Vec2) -> Vec2;
    /// Joint `i`'s network output f̂ with the weights before this sample's update, if it has a network.
    fn rbf(&mut self, i: usize, x: [f64; 2], s: f64, gain: f64, dt: f64) -> Option<f64>;
}

/// The operators take the sample (each pair pushed together: `FractionalDerivative::push_pair`, bit for
/// bit two pushes, in one interleaved pass), the networks adapt.
struct Take<'a>(&'a mut [JointLoop; 2]);

/// The values the operators and networks would give, nothing changed.
struct Peek<'a>(&'a [JointLoop; 2]);

const BUILT: &str = "Controller::new and the checked deserialisation build the operators each method needs";

impl JointOps for Take<'_> {
    #[inline]
    fn integral(&mut self, de: Vec2) -> Option<Vec2> {
        let [j0, j1] = &mut *self.0;
        Some(FractionalDerivative::push_pair(j0.surface_integral.as_mut()?, j1.surface_integral.as_mut()?, de[0], de[1]))
    }
    #[inline]
    fn derivative(&mut self, x: Vec2) -> Vec2 {
        let [j0, j1] = &mut *self.0;
        match (j0.reaching_derivative.as_mut(), j1.reaching_derivative.as_mut()) {
            (Some(a), Some(b)) => FractionalDerivative::push_pair(a, b, x[0], x[1]),
            _ => unreachable!("{BUILT}"),
        }
    }
    #[inline]
    fn rbf(&mut self, i: usize, x: [f64; 2], s: f64, gain: f64, dt: f64) -> Option<f64> {
        Some(self.0[i].rbf.as_mut()?.output_then_adapt(x, s, gain, dt))
    }
}

impl JointOps for Peek<'_> {
    #[inline]
    fn integral(&mut self, de: Vec2) -> Option<Vec2> {
        let [j0, j1] = self.0;
        Some(FractionalDerivative::peek_pair(j0.surface_integral.as_ref()?, j1.surface_integral.as_ref()?, de[0], de[1]))
    }
    #[inline]
    fn derivative(&mut self, x: Vec2) -> Vec2 {
        let [j0, j1] = self.0;
        match (j0.reaching_derivative.as_ref(), j1.reaching_derivative.as_ref()) {
            (Some(a), Some(b)) => FractionalDerivative::peek_pair(a, b, x[0], x[1]),
            _ => unreachable!("{BUILT}"),
        }
    }
    #[inline]
    fn rbf(&mut self, i: usize, x: [f64; 2], _s: f64, _gain: f64, _dt: f64) -> Option<f64> {
        Some(self.0[i].rbf.as_ref()?.peek(x))
    }
}

/// Everything of a controller one sample's law reads besides the joints' memory.
struct Law<'a> {
    cfg: &'a ControllerConfig,
    nominal: &'a ArmParameters,
    learning: &'a IterativeLearning,
    trial: usize,
    /// The sample's index within its trial.
    n: usize,
    /// Its global time.
    global_t: f64,
}

impl Law<'_> {
    /// One sample's outputs (see [`Controller::sample`]), the operators and networks met through `ops`.
    #[inline]
    fn run(&self, m: &Measurement, external: Option<&ReferenceSample>, ops: &mut impl JointOps) -> Result<ControlOutput> {
        let (n, global_t) = (self.n, self.global_t);
        let local_t = n as f64 * self.cfg.sample_time;
        for (name, v) in [("measured q1", m.q[0]), ("measured q2", m.q[1]), ("measured dq1", m.dq[0]), ("measured dq2", m.dq[1])] {
            ensure_finite(name, global_t, v)?;
        }
        let r = match self.cfg.reference {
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
        let cfg = self.cfg;
        let a_ff = self.learning.feedforward(n);
        let e = [r.qd[0] - m.q[0], r.qd[1] - m.q[1]];
        let de = [r.dqd[0] - m.dq[0], r.dqd[1] - m.dq[1]];
        let integral = ops.integral(de);
        let s = [0, 1].map(|i| cfg.c[i] * e[i] + integral.map_or(de[i], |d| d[i]));
        let (sw, reaching) = reaching_terms(cfg, de, s);
        let a = match derivative_input(cfg.method, sw, reaching) {
            None => reaching,
            Some(x) => {
                let d = ops.derivative(x);
                match cfg.method.surface() {
                    Surface::Classic => [0, 1].map(|i| cfg.c[i] * de[i] + cfg.k * d[i]),
                    Surface::Fractional => d,
                }
            }
        };
        let mut acc = [0.0; 2];
        let mut f_hat = [0.0; 2];
        let mut robust = [0.0; 2];
        for i in 0..2 {
            acc[i] = r.ddqd[i] + a[i] + a_ff[i];
            if let Some(f) = ops.rbf(i, [e[i], de[i]], s[i], cfg.adaptation_gain, cfg.sample_time) {
                f_hat[i] = f;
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
        Ok(ControlOutput { tau, reference: r, e, de, s, f_hat, a_ff, trial: self.trial, sample: n })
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
    ///
    /// The same bits as [`Controller::peek`] followed by [`Controller::commit`] of its output.
    pub fn sample(&mut self, m: &Measurement, external: Option<&ReferenceSample>) -> Result<ControlOutput> {
        let (law, joints) = self.law_and_joints();
        let out = law.run(m, external, &mut Take(joints))?;
        self.learning.record(out.sample, out.s);
        self.advance();
        Ok(out)
    }

    /// What [`Controller::sample`] would return for this measurement, bit for bit, without changing the
    /// controller (its errors too: on an error nothing changed). Direct feedthrough computes the outputs
    /// of a sample from its inputs before the step takes it ([`Controller::commit`]).
    pub fn peek(&self, m: &Measurement, external: Option<&ReferenceSample>) -> Result<ControlOutput> {
        self.law().run(m, external, &mut Peek(&self.joints))
    }

    /// Take the sample whose outputs [`Controller::peek`] returned (`out`, peeked at the controller's current
    /// state): the operators take their inputs, the networks adapt (eq. 14), the surface is recorded for
    /// learning and the controller advances, as [`Controller::sample`] leaves it — without summing the
    /// operators again. The inputs of the operators are functions of `out`'s ė and s. An `out` of
    /// another sample (trial and sample index) is refused before anything changes.
    pub fn commit(&mut self, out: &ControlOutput) -> Result<()> {
        if (out.trial, out.sample) != (self.trial, self.sample) {
            return Err(Error::InconsistentState(format!(
                "the output of trial {} sample {} committed at trial {} sample {}",
                out.trial, out.sample, self.trial, self.sample
            )));
        }
        let cfg = &self.config;
        let (e, de, s) = (out.e, out.de, out.s);
        let [j0, j1] = &mut self.joints;
        if let (Some(a), Some(b)) = (j0.surface_integral.as_mut(), j1.surface_integral.as_mut()) {
            FractionalDerivative::commit_pair(a, b, de[0], de[1]);
        }
        let (sw, reaching) = reaching_terms(cfg, de, s);
        if let Some(x) = derivative_input(cfg.method, sw, reaching) {
            match (j0.reaching_derivative.as_mut(), j1.reaching_derivative.as_mut()) {
                (Some(a), Some(b)) => FractionalDerivative::commit_pair(a, b, x[0], x[1]),
                _ => unreachable!("Controller::new and the checked deserialisation build the operators each method needs"),
            }
        }
        for (i, joint) in self.joints.iter_mut().enumerate() {
            if let Some(net) = joint.rbf.as_mut() {
                net.adapt([e[i], de[i]], s[i], cfg.adaptation_gain, cfg.sample_time);
            }
        }
        self.learning.record(out.sample, s);
        self.advance();
        Ok(())
    }

    /// The law of the next sample, and the joints' memory it meets.
    fn law_and_joints(&mut self) -> (Law<'_>, &mut [JointLoop; 2]) {
        let global_t = self.next_sample_time();
        let law = Law { cfg: &self.config, nominal: &self.nominal, learning: &self.learning, trial: self.trial, n: self.sample, global_t };
        (law, &mut self.joints)
    }

    fn law(&self) -> Law<'_> {
        let global_t = self.next_sample_time();
        Law { cfg: &self.config, nominal: &self.nominal, learning: &self.learning, trial: self.trial, n: self.sample, global_t }
    }

    /// Count the sample taken; at the end of a trial, the learning update and the restart.
    fn advance(&mut self) {
        self.sample += 1;
        if Some(self.sample) == self.samples_per_trial {
            self.begin_next_trial();
        }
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
