//! The six controllers of the paper (SPEC §3), driven one sample at a time.

#[macro_use]
mod settings;
pub mod arm;
pub mod computed_torque;
mod config;
mod method;
pub mod sizing;

pub use arm::{ArmController, ArmControllerConfig, ArmControllerState, ArmOutput, JointGains, JointOutput};
pub use computed_torque::{ComputedTorquePd, ComputedTorquePdConfig};
pub use config::{TwoLinkControllerConfig, MAX_SAMPLES_PER_TRIAL};
pub use method::{Method, ReachingLaw, Surface};
pub use sizing::{JointSizing, SizedGains};

use serde::{Deserialize, Serialize};

use crate::error::{Error, Result};
use crate::linalg::Vec2;
use crate::plant::TwoLinkParameters;
use crate::reference::{JointSetpoint, Reference, ReferenceSample};

/// What the controller measures at a sample: joint angles and rates.
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize, Deserialize)]
pub struct TwoLinkMeasurement {
    /// q \[rad\].
    pub q: Vec2,
    /// q̇ [rad/s].
    pub dq: Vec2,
}

/// Everything the controller computed at one sample.
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize, Deserialize)]
pub struct TwoLinkOutput {
    /// Joint torques u [N·m] applied (saturated at the torque limits), to be held until the next sample.
    pub tau: Vec2,
    /// Joint torques the law demanded before saturation [N·m] (= `tau` without limits); a commit
    /// decides the anti-windup from it.
    #[serde(default)]
    pub tau_demanded: Vec2,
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

/// One of the six controllers on the paper's two-link arm, with its iterative learning across trials.
///
/// Call [`TwoLinkController::sample`] once per sample time with the measurement; it returns the torque to hold
/// until the next sample. With `trial_length = T > 0` the controller counts samples, and after the last
/// sample of a trial it applies the learning update and restarts its operators (and, by default, the
/// RBF weights): the caller only has to restart the plant. The whole struct is serde-serialisable, so a
/// run can be saved and resumed exactly (the FMU's get/set state). Deserialisation is checked: a saved
/// state that contradicts its own configuration (e.g. edited by hand) is an
/// [`Error::InconsistentState`], never a controller that could misbehave.
///
/// The law is the one of [`ArmController`], the controller of any number of joints, here over the
/// paper's analytic arm scaled by ρ ([`TwoLinkParameters::scaled`]) and handed the paper's reference sample
/// by sample: this type adds only the two-link configuration (`c1`, `c2`, the arm, ρ, the paper's
/// references) and typed two-joint inputs and outputs.
#[derive(Debug, Clone, PartialEq)]
pub struct TwoLinkController {
    config: TwoLinkControllerConfig,
    core: ArmController<TwoLinkParameters>,
}

/// The serialised form of a [`TwoLinkController`]: its configuration and the core's learned and remembered
/// state, checked by [`TwoLinkController::try_from`] before it becomes one.
#[derive(Serialize)]
struct SavedRef<'a> {
    config: &'a TwoLinkControllerConfig,
    state: &'a ArmControllerState,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct SavedController {
    config: TwoLinkControllerConfig,
    state: ArmControllerState,
}

impl Serialize for TwoLinkController {
    fn serialize<S: serde::Serializer>(&self, s: S) -> std::result::Result<S::Ok, S::Error> {
        SavedRef { config: &self.config, state: self.core.state() }.serialize(s)
    }
}

impl<'de> Deserialize<'de> for TwoLinkController {
    fn deserialize<D: serde::Deserializer<'de>>(d: D) -> std::result::Result<Self, D::Error> {
        TwoLinkController::try_from(SavedController::deserialize(d)?).map_err(serde::de::Error::custom)
    }
}

impl TryFrom<SavedController> for TwoLinkController {
    type Error = Error;

    /// Accept a saved state only if it is what [`TwoLinkController::new`] builds from its configuration, up to
    /// the learned values and histories ([`ArmController::restore`]'s checks).
    fn try_from(s: SavedController) -> Result<Self> {
        let mut controller = TwoLinkController::new(s.config)?;
        controller.core.restore(s.state)?;
        Ok(controller)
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

impl TwoLinkController {
    /// A controller at the start of trial 1; the configuration is validated first.
    pub fn new(config: TwoLinkControllerConfig) -> Result<Self> {
        config.validate()?;
        let nominal = config.arm.scaled(config.model_scale)?;
        let core = ArmController::new_validated(config.arm_config(), nominal)?;
        Ok(TwoLinkController { config, core })
    }

    /// The configuration it runs.
    pub fn config(&self) -> &TwoLinkControllerConfig {
        &self.config
    }

    /// The n-joint controller it runs (two joints, the reference handed in).
    pub fn core(&self) -> &ArmController<TwoLinkParameters> {
        &self.core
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

    /// The learned feed-forward a_ff over the current trial: two values (joint 1, joint 2) per sample.
    pub fn learned_feedforward(&self) -> &[f64] {
        self.core.learning().profile()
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
    ///
    /// The same bits as [`TwoLinkController::peek`] followed by [`TwoLinkController::commit`] of its output.
    pub fn sample(&mut self, m: &TwoLinkMeasurement, external: Option<&ReferenceSample>) -> Result<TwoLinkOutput> {
        let out = match self.reference(external) {
            Given::Computed(r) => self.core.sample_computed(&m.q, &m.dq, &r)?,
            Given::External(r) => self.core.sample(&m.q, &m.dq, r.as_ref().map(|r| &r[..]))?,
        };
        Ok(two_link_output(out))
    }

    /// [`TwoLinkController::sample`] on slices of two entries each, without an external reference (refused when
    /// the configured reference is external), the output left in the n-joint controller's buffer: what
    /// the trial loop ([`crate::experiment::for_each_trial`]) runs.
    pub fn sample_joints(&mut self, q: &[f64], dq: &[f64]) -> Result<&ArmOutput> {
        match self.reference(None) {
            Given::Computed(r) => self.core.sample_computed(q, dq, &r),
            Given::External(_) => self.core.sample(q, dq, None),
        }
    }

    /// What [`TwoLinkController::sample`] would return for this measurement, bit for bit, without changing the
    /// controller's state (its errors too: on an error nothing changed). Direct feedthrough computes the
    /// outputs of a sample from its inputs before the step takes it ([`TwoLinkController::commit`]).
    pub fn peek(&mut self, m: &TwoLinkMeasurement, external: Option<&ReferenceSample>) -> Result<TwoLinkOutput> {
        let out = match self.reference(external) {
            Given::Computed(r) => self.core.peek_computed(&m.q, &m.dq, &r)?,
            Given::External(r) => self.core.peek(&m.q, &m.dq, r.as_ref().map(|r| &r[..]))?,
        };
        Ok(two_link_output(out))
    }

    /// Take the sample whose outputs [`TwoLinkController::peek`] returned (`out`, peeked at the controller's current
    /// state): the operators take their inputs, the networks adapt (eq. 14), the surface is recorded for
    /// learning and the controller advances, as [`TwoLinkController::sample`] leaves it — without summing the
    /// operators again. The inputs of the operators are functions of `out`'s e, ė and s, the anti-windup of its
    /// s and demanded torque. An `out` of
    /// another sample (trial and sample index) is refused before anything changes.
    pub fn commit(&mut self, out: &TwoLinkOutput) -> Result<()> {
        if (out.trial, out.sample) != (self.trial(), self.sample_index()) {
            return Err(Error::InconsistentState(format!(
                "the output of trial {} sample {} committed at trial {} sample {}",
                out.trial,
                out.sample,
                self.trial(),
                self.sample_index()
            )));
        }
        self.core.commit_surfaces(&out.e, &out.de, &out.s, &out.tau_demanded).map(|_| ())
    }

    /// The reference of the next sample as the core takes it: the paper's formula at the trial-local
    /// time, or the external sample (checked by the core; `None` when it is missing).
    #[inline]
    fn reference(&self, external: Option<&ReferenceSample>) -> Given {
        let setpoints =
            |r: &ReferenceSample| [0, 1].map(|i| JointSetpoint { qd: r.qd[i], dqd: r.dqd[i], ddqd: r.ddqd[i] });
        match self.config.reference {
            Reference::External => Given::External(external.map(setpoints)),
            other => Given::Computed(setpoints(
                &other
                    .at(self.core.sample_index() as f64 * self.config.sample_time)
                    .expect("internal references are defined at every time"),
            )),
        }
    }

    /// Close the running trial: apply the learning update and restart the operators (and the RBF weights
    /// unless `keep_weights`). [`TwoLinkController::sample`] calls it by itself at each trial boundary.
    pub fn begin_next_trial(&mut self) {
        self.core.begin_next_trial();
    }
}

/// The setpoints a sample hands the core.
enum Given {
    /// The paper's reference, computed here.
    Computed([JointSetpoint; 2]),
    /// The caller's external reference, if it gave one (checked by the core).
    External(Option<[JointSetpoint; 2]>),
}

/// The two-joint view of the core's output (always inlined: out of line it costs a tenth of the
/// cheapest method's sample).
#[inline(always)]
fn two_link_output(o: &ArmOutput) -> TwoLinkOutput {
    let j = &o.joints[..2];
    let pair = |f: fn(&JointOutput) -> f64| [f(&j[0]), f(&j[1])];
    TwoLinkOutput {
        tau: [o.tau[0], o.tau[1]],
        tau_demanded: [o.tau_demanded[0], o.tau_demanded[1]],
        reference: ReferenceSample {
            qd: pair(|j| j.setpoint.qd),
            dqd: pair(|j| j.setpoint.dqd),
            ddqd: pair(|j| j.setpoint.ddqd),
        },
        e: pair(|j| j.e),
        de: pair(|j| j.de),
        s: pair(|j| j.s),
        f_hat: pair(|j| j.f_hat),
        a_ff: pair(|j| j.a_ff),
        trial: o.trial,
        sample: o.sample,
    }
}

#[cfg(test)]
mod tests;
#[cfg(test)]
mod tests_arm;
