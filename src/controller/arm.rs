//! The six controllers for an arm of any number of joints: [`ArmController`] over any [`NominalModel`].
//!
//! # Design
//!
//! Everything in the paper's control laws is per joint except the nominal model. Joint i has its own
//! surface gain `c_i`, its own fractional operators (`D^(β-1) ė_i` in the FISMSC surface, `D^(1-β)` of
//! the reaching term), its own 2-m-1 RBF network on `(e_i, ė_i)` and its own learning array
//! `a_ff,i(t_n)`; the scalars λ, k, γ, Γ, L, the RBF centres and width and the boundary layer are
//! shared, as in the paper, unless `per_joint` gives joint i its own ([`JointGains`]; β stays shared).
//! One sample, for every joint i in order (SPEC §3's per-sample order):
//!
//! ```text
//! e_i = q_d,i - q_i,  ė_i = q̇_d,i - q̇_i
//! s_i = c_i e_i + ė_i                       (classic)      s_i = c_i e_i + D^(β-1) ė_i   (fractional)
//! a_i = q̈_d,i + law_i(e_i, ė_i, s_i) + a_ff,i(t_n)          (the SPEC §3 table, per joint)
//! f̂_i = W_iᵀ h(e_i, ė_i), then W_i ← W_i + dt Γ h s_i      (RBF variants)
//! τ   = M̂(q) a + b̂(q, q̇)                                  (the nominal model: the one coupled step)
//! τ_i += f̂_i + γ sign(s_i) + F(t)                          (robust term for the RBF variants; F only
//!                                                            with `disturbance_feedforward`)
//! ```
//!
//! and `s_i(t_n)` is recorded for the learning update `a_ff,i ← a_ff,i + L s_i` after the trial.
//!
//! **One law for every arm.** [`ArmController`] owns the per-joint loops, the learning arrays
//! ([`crate::learning::IterativeLearning`]: one contiguous row of n values per sample), the trial bookkeeping
//! and an output buffer ([`ArmOutput`]) that every sample overwrites, so a sample allocates nothing. It
//! is generic over the nominal model (static dispatch; `Box<dyn NominalModel>` works too). The paper's
//! two-link [`crate::TwoLinkController`] is this controller over the analytic arm, handed the paper's reference
//! sample by sample; it adds only its configuration and typed two-joint inputs and outputs. The loop
//! takes the joints two at a time (joints 1–2, 3–4, …; an odd last one alone) and pushes each pair of
//! fractional operators together (`FractionalDerivative::push_pair`, one interleaved pass, about twice
//! the throughput of two pushes, bit for bit the same); for exactly two joints it runs a copy with the
//! count a constant, so the paper's arm keeps the speed of a law written out for two.
//!
//! **Torque limits and anti-windup.** With `torque_limit` set, every method's torque τ_i (the sum above,
//! kept as `tau_demanded`) is clamped at ±limit_i before it is applied (`tau`). The anti-windup is
//! *conditional integration* (clamping): at a sample where joint i's demanded torque is past its limit
//! and s_i drives it further out (τ_i > limit_i with s_i > 0, or τ_i < -limit_i with s_i < 0), the
//! joint's two memories that integrate s — the RBF weights (eq. 14: W_i ← W_i + dt Γ h s_i) and the
//! learning record (a_ff,i ← a_ff,i + L s_i after the trial; 0 is recorded) — skip the sample
//! (`JointOutput::adaptation_held`). A positive s raises the joint's torque through every adapted term
//! (f̂ grows by dt Γ s |h|², a_ff by L s and reaches τ through M̂_ii > 0), so what is skipped is exactly
//! the growth against a limit the torque cannot push through; a saturated sample whose s points back
//! inside still adapts, so the memories can unwind. Clamping was chosen over back-calculation because
//! neither memory has a single gain to feed the excess back through (the network's update is spread
//! over its Gaussians, the learning acts a trial later), and it needs no tuning constant.
//!
//! The fractional operators are not held. D^(β-1) ė (the FISMSC surface, eq. 24) is a filter of the
//! *measured* error: it is part of the definition of s, and freezing it would make s another surface
//! than the one the law drives to 0; its value reflects the real error, saturated or not. D^(1-β) of the
//! reaching term (eqs. 28, 32) is a derivative of positive order 1-β: its response to a held input
//! decays (its weights sum to 0), so it has no state that grows while the torque is pinned. Neither
//! integrates the controller's own output, which is what winds up.
//!
//! The hold is decided after the nominal model (it needs τ): with limits, `sample` therefore keeps
//! each network's hidden layer and adapts after the clamp (the same bits as adapting as it outputs);
//! without limits nothing is ever held and the network adapts in the same pass as before. An arm
//! with limits runs the general copy of the sample (gains read per joint, the limits tested); the
//! copies for the same gains on every joint have no limit, so the paper's arm pays nothing for them
//! (`docs/performance.md`).
//!
//! **The nominal model is a constructor argument**, not configuration: the analytic arm is
//! `arm.scaled(ρ)`; an MJCF arm evaluated by MuJoCo is built outside this crate (`ρ · mj_inverse`,
//! [`crate::nominal::Scaled`]) and passed in. Its number of joints must equal the configuration's.
//!
//! **State.** The learned and remembered state ([`ArmControllerState`]: operators' histories, RBF weights,
//! learning arrays, trial and sample) is serde-serialisable and restored only after it is checked
//! against the controller's own structure, as for the two-link controller.
//!
//! **Names.** Errors about a run-time quantity name it with the joint's label: `measured q2`, `tau3` by
//! default (1-based), or `measured q_elbow`, `tau_elbow` after [`ArmController::with_joint_names`], the
//! names of an FMU's variables.

use serde::{Deserialize, Serialize};

use super::{switching, Method, ReachingLaw, Surface};
use crate::error::{check, ensure_finite, Error, Result};
use crate::fractional::{FractionalConfig, FractionalDerivative};
use crate::learning::IterativeLearning;
use crate::nominal::{check_len, NominalModel};

use crate::rbf::RbfNetwork;
use crate::reference::{ArmReference, JointSetpoint, Reference};

/// A per-joint list of the configuration: its name, its entries, and the check its scalar gets.
type PerJointCheck<'a> = (&'a str, &'a [f64], fn(&str, f64) -> Result<()>);

controller_config! {
    /// Every setting of an n-joint controller, with the SPEC §3 defaults. The per-joint lists (`c`, the
    /// reference's joints) may be left empty in a file: [`ArmControllerConfig::resized`] fills them with
    /// the defaults for the arm's number of joints.
    pub struct ArmControllerConfig {
        /// Surface gain c_i of each joint (40 each).
        c: Vec<f64>,
        /// The reference: kind and each joint's parameters.
        reference: ArmReference,
        after_trial_length {
            /// Torque limit of each joint [N·m] (a motor's `ctrlrange` × `gear`, a `forcerange`, …): every
            /// method's torque saturates at ±limit. Empty: no limit (the paper's arm); else one per joint,
            /// each > 0 (`inf` for a joint without a limit).
            torque_limit: Vec<f64>,
            /// Per-joint values of the scalar gains (`[controller.per_joint]`): a list left empty gives
            /// every joint the scalar ([`ArmControllerConfig::sized`] fills them for an arm).
            per_joint: JointGains,
        }
        before_disturbance {}
    }
}

impl Default for ArmControllerConfig {
    /// The two-link defaults (SPEC §3), the per-joint lists empty until [`ArmControllerConfig::resized`].
    fn default() -> Self {
        copy_shared_settings!(
            &super::TwoLinkControllerConfig::default(),
            ArmControllerConfig {
                c: Vec::new(),
                reference: ArmReference::default(),
                torque_limit: Vec::new(),
                per_joint: JointGains::default(),
            }
        )
    }
}

/// Per-joint values of the gains the paper shares between its joints, each list empty (the scalar of
/// [`ArmControllerConfig`] on every joint) or one entry per joint. The fractional order β stays shared:
/// every joint's operators have the same order (and the pairs of joints push together).
#[derive(Debug, Clone, PartialEq, Default, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct JointGains {
    /// λ_i of the exponential reaching law [rad/s²].
    pub lambda: Vec<f64>,
    /// k_i of the reaching laws [1/s].
    pub k: Vec<f64>,
    /// γ_i of the robust term of the RBF variants [N·m].
    pub gamma: Vec<f64>,
    /// Γ_i of the adaptive law (eq. 14).
    pub adaptation_gain: Vec<f64>,
    /// Width b of joint i's Gaussians.
    pub rbf_width: Vec<f64>,
    /// Joint i's scalar centres, as many as `rbf_centres` has.
    pub rbf_centres: Vec<Vec<f64>>,
    /// Learning gain L_i [1/s].
    pub learning_gain: Vec<f64>,
    /// Boundary layer φ_i (0: pure sign).
    pub boundary_layer: Vec<f64>,
}

/// The gains one joint's law reads at every sample, resolved from the scalars and the per-joint lists.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct JointGain {
    pub(crate) lambda: f64,
    pub(crate) k: f64,
    pub(crate) gamma: f64,
    pub(crate) adaptation_gain: f64,
    pub(crate) boundary_layer: f64,
}

impl JointGain {
    /// The same five values, bit for bit.
    fn same_bits(&self, other: &JointGain) -> bool {
        let bits = |g: &JointGain| [g.lambda, g.k, g.gamma, g.adaptation_gain, g.boundary_layer].map(f64::to_bits);
        bits(self) == bits(other)
    }
}

impl ArmControllerConfig {
    /// Joint `i`'s value of a gain: its entry of the per-joint list, or the scalar if the list is empty.
    fn joint_value(list: &[f64], scalar: f64, i: usize) -> f64 {
        list.get(i).copied().unwrap_or(scalar)
    }

    /// λ, k, γ, Γ and φ of each of the `n` joints.
    pub(crate) fn joint_gains(&self, n: usize) -> Vec<JointGain> {
        let p = &self.per_joint;
        (0..n)
            .map(|i| JointGain {
                lambda: Self::joint_value(&p.lambda, self.lambda, i),
                k: Self::joint_value(&p.k, self.k, i),
                gamma: Self::joint_value(&p.gamma, self.gamma, i),
                adaptation_gain: Self::joint_value(&p.adaptation_gain, self.adaptation_gain, i),
                boundary_layer: Self::joint_value(&p.boundary_layer, self.boundary_layer, i),
            })
            .collect()
    }

    /// Joint `i`'s RBF centres and width.
    pub(crate) fn joint_rbf(&self, i: usize) -> (&[f64], f64) {
        let centres = self.per_joint.rbf_centres.get(i).map_or(&self.rbf_centres[..], |c| &c[..]);
        (centres, Self::joint_value(&self.per_joint.rbf_width, self.rbf_width, i))
    }

    /// Joint `i`'s learning gain.
    pub(crate) fn joint_learning_gain(&self, i: usize) -> f64 {
        Self::joint_value(&self.per_joint.learning_gain, self.learning_gain, i)
    }
}

/// The default surface gain c_i (SPEC §3: c = diag(40, 40)).
const DEFAULT_C: f64 = 40.0;

impl ArmControllerConfig {
    /// The SPEC defaults for `method` on an `n`-joint arm.
    pub fn for_joints(method: Method, n: usize) -> Self {
        ArmControllerConfig { method, ..Self::default() }.resized(n)
    }

    /// The same configuration with the per-joint lists that were left empty filled with the defaults
    /// for `n` joints (lists of another length are kept, for [`ArmControllerConfig::validate`] to refuse).
    pub fn resized(mut self, n: usize) -> Self {
        if self.c.is_empty() {
            self.c = vec![DEFAULT_C; n];
        }
        self.reference = self.reference.resized(n);
        self
    }

    /// Number of joints it is configured for (the length of `c`).
    pub fn joints(&self) -> usize {
        self.c.len()
    }

    /// Check every field for an `n`-joint arm; per-joint fields are named `c[i]` and
    /// `reference.joints[i].amplitude` etc.
    pub fn validate(&self, n: usize) -> Result<()> {
        self.validate_named(n, &|i, field| match field {
            "c" | "torque_limit" => format!("{field}[{i}]"),
            _ => format!("reference.joints[{i}].{field}"),
        })
    }

    /// [`ArmControllerConfig::validate`] with the caller's names for the per-joint fields:
    /// `name(i, field)` spells `field` (`c`, `amplitude`, `omega`, `phase`, `offset`, `step`) of joint `i`.
    /// The scalar fields are named as in the struct.
    pub fn validate_named(&self, n: usize, name: &dyn Fn(usize, &str) -> String) -> Result<()> {
        if n == 0 {
            return Err(Error::invalid("joints", 0, "an arm with at least one joint"));
        }
        check::positive("sample_time", self.sample_time)?;
        if self.c.len() != n {
            return Err(Error::invalid(
                "c",
                format!("{} entries", self.c.len()),
                format!("one gain per joint of the arm ({n})"),
            ));
        }
        for (i, &c) in self.c.iter().enumerate() {
            check::positive(&name(i, "c"), c)?;
        }
        check::torque_limits(&self.torque_limit, n, &|i| name(i, "torque_limit"))?;
        check::non_negative("lambda", self.lambda)?;
        check::non_negative("k", self.k)?;
        check::open_interval("beta", self.beta, 0.0, 1.0)?;
        check::non_negative("gamma", self.gamma)?;
        check::non_negative("adaptation_gain", self.adaptation_gain)?;
        check::positive("rbf_width", self.rbf_width)?;
        if self.rbf_centres.is_empty() {
            return Err(Error::invalid("rbf_centres", "[]", "at least one centre"));
        }
        for (j, c) in self.rbf_centres.iter().enumerate() {
            check::finite(&format!("rbf_centres[{j}]"), *c)?;
        }
        check::non_negative("learning_gain", self.learning_gain)?;
        check::non_negative("trial_length", self.trial_length)?;
        if self.trial_length > 0.0 && self.trial_length < self.sample_time {
            return Err(Error::invalid(
                "trial_length",
                self.trial_length,
                format!("0 (endless) or at least one sample_time = {}", self.sample_time),
            ));
        }
        if let Some(samples) = self.samples_per_trial().filter(|&s| s > super::MAX_SAMPLES_PER_TRIAL) {
            return Err(Error::invalid(
                "trial_length",
                self.trial_length,
                format!(
                    "at most {} samples of sample_time = {} s per trial (it gives {samples}; the learning stores every sample of a \
                     trial)",
                    super::MAX_SAMPLES_PER_TRIAL,
                    self.sample_time
                ),
            ));
        }
        self.reference.validate_named(n, name)?;
        check::non_negative("boundary_layer", self.boundary_layer)?;
        self.validate_per_joint(n)?;
        self.fractional.validate(self.sample_time)?;
        self.disturbance.validate()?;
        Ok(())
    }

    /// N = round(T / dt) samples per trial (half-open [0, T)), or `None` for an endless trial.
    pub fn samples_per_trial(&self) -> Option<usize> {
        samples_per_trial(self.trial_length, self.sample_time)
    }

    /// The per-joint lists: each empty or one entry per joint, every entry in its scalar's range; named
    /// `per_joint.gamma[3]` etc.
    fn validate_per_joint(&self, n: usize) -> Result<()> {
        let p = &self.per_joint;
        let lists: [PerJointCheck<'_>; 7] = [
            ("lambda", &p.lambda, check::non_negative),
            ("k", &p.k, check::non_negative),
            ("gamma", &p.gamma, check::non_negative),
            ("adaptation_gain", &p.adaptation_gain, check::non_negative),
            ("rbf_width", &p.rbf_width, check::positive),
            ("learning_gain", &p.learning_gain, check::non_negative),
            ("boundary_layer", &p.boundary_layer, check::non_negative),
        ];
        let length = |field: &str, len: usize| {
            if len == 0 || len == n {
                Ok(())
            } else {
                Err(Error::invalid(
                    format!("per_joint.{field}"),
                    format!("{len} entries"),
                    format!("none (the scalar `{field}` on every joint) or one per joint of the arm ({n})"),
                ))
            }
        };
        for (field, list, check) in lists {
            length(field, list.len())?;
            for (i, &v) in list.iter().enumerate() {
                check(&format!("per_joint.{field}[{i}]"), v)?;
            }
        }
        length("rbf_centres", p.rbf_centres.len())?;
        let width = self.rbf_centres.len();
        for (i, centres) in p.rbf_centres.iter().enumerate() {
            if centres.len() != width {
                return Err(Error::invalid(
                    format!("per_joint.rbf_centres[{i}]"),
                    format!("{} centres", centres.len()),
                    format!("as many centres as `rbf_centres` ({width})"),
                ));
            }
            for (j, &c) in centres.iter().enumerate() {
                check::finite(&format!("per_joint.rbf_centres[{i}][{j}]"), c)?;
            }
        }
        Ok(())
    }
}

/// N = round(T / dt), or `None` for T = 0 (one endless trial).
pub(crate) fn samples_per_trial(trial_length: f64, sample_time: f64) -> Option<usize> {
    (trial_length > 0.0).then(|| (trial_length / sample_time).round() as usize)
}

/// `[f(0), f(1)]`: the two entries of a pair of joints, written out so that the sample's code does not
/// depend on where the compiler places `array::map`'s copies (a closure left out of line in another
/// codegen unit costs a call per entry, which the cheapest methods feel).
#[inline(always)]
fn per_pair<T>(mut f: impl FnMut(usize) -> T) -> [T; 2] {
    [f(0), f(1)]
}

/// Push `x[0]` into `a` and `x[1]` into `b` (both operators of one kind, or `b` absent for an odd last
/// joint, whose entry 1 is then a copy of entry 0); `None` when the method has no such operator.
#[inline(always)]
fn push_joints(
    a: &mut Option<FractionalDerivative>,
    b: Option<&mut Option<FractionalDerivative>>,
    x: [f64; 2],
) -> Option<[f64; 2]> {
    let a = a.as_mut()?;
    Some(match b {
        Some(Some(b)) => FractionalDerivative::push_pair(a, b, x[0], x[1]),
        Some(None) => unreachable!("the constructor and the checked restore give every joint the same operators"),
        None => {
            let v = a.push(x[0]);
            [v, v]
        }
    })
}

/// [`push_joints`]'s values without changing the operators.
#[inline(always)]
fn peek_joints(
    a: &Option<FractionalDerivative>,
    b: Option<&Option<FractionalDerivative>>,
    x: [f64; 2],
) -> Option<[f64; 2]> {
    let a = a.as_ref()?;
    Some(match b {
        Some(Some(b)) => FractionalDerivative::peek_pair(a, b, x[0], x[1]),
        Some(None) => unreachable!("the constructor and the checked restore give every joint the same operators"),
        None => {
            let v = a.peek(x[0]);
            [v, v]
        }
    })
}

/// The operators left as [`push_joints`] leaves them, their values having been peeked.
#[inline(always)]
fn commit_joints(a: &mut Option<FractionalDerivative>, b: Option<&mut Option<FractionalDerivative>>, x: [f64; 2]) {
    let Some(a) = a.as_mut() else { return };
    match b {
        Some(Some(b)) => FractionalDerivative::commit_pair(a, b, x[0], x[1]),
        Some(None) => unreachable!("the constructor and the checked restore give every joint the same operators"),
        None => a.commit(x[0]),
    }
}

/// How one sample meets the joints' operators and networks, a pair (`first`, `first + 1`) or an odd last
/// joint at a time: [`TakeJoints`] advances them, [`PeekJoints`] reads what they would give.
trait JointsOps {
    /// D^(β-1) of the joints' ė (FISMSC surface), if the method has it.
    fn integral(&mut self, first: usize, pair: bool, de: [f64; 2]) -> Option<[f64; 2]>;
    /// D^(1-β) of the joints' reaching inputs, if the method has it.
    fn derivative(&mut self, first: usize, pair: bool, x: [f64; 2]) -> Option<[f64; 2]>;
    /// Joint `i`'s network output with the weights before this sample's update, if it has a network.
    fn rbf(&mut self, i: usize, x: [f64; 2], s: f64, gain: f64, dt: f64) -> Option<f64>;
    /// Once the torques are known: the deferred eq. (14) update of every joint whose adaptation is not
    /// held by the anti-windup (nothing when the updates were not deferred, or are only peeked).
    fn adapt_deferred(&mut self, joints: &[JointOutput], gains: &[JointGain], dt: f64);
}

/// The joints' memory advanced by the sample. With torque limits (`defer`), the networks' updates wait
/// for the saturation of the torques they feed (the hidden layers kept in `hidden`, `width` per joint);
/// without, each network adapts as it outputs, in one pass over its Gaussians.
struct TakeJoints<'a, const NEVER_DEFERS: bool> {
    joints: &'a mut [JointLoop],
    /// Defer (looked at only by a copy of the law that can have limits, not `NEVER_DEFERS`).
    defer: bool,
    hidden: &'a mut [f64],
    width: usize,
}

/// The joints' memory read, and the hidden layers of their networks kept (`hidden`, `width` values per
/// joint) for the commit.
struct PeekJoints<'a> {
    joints: &'a [JointLoop],
    hidden: &'a mut [f64],
    width: usize,
}

impl<const NEVER_DEFERS: bool> TakeJoints<'_, NEVER_DEFERS> {
    #[inline]
    fn pair(&mut self, first: usize, pair: bool) -> (&mut JointLoop, Option<&mut JointLoop>) {
        let (head, rest) = self.joints.split_at_mut(first + 1);
        (&mut head[first], if pair { rest.first_mut() } else { None })
    }
}

impl<const NEVER_DEFERS: bool> JointsOps for TakeJoints<'_, NEVER_DEFERS> {
    #[inline]
    fn integral(&mut self, first: usize, pair: bool, de: [f64; 2]) -> Option<[f64; 2]> {
        let (j0, j1) = self.pair(first, pair);
        push_joints(&mut j0.surface_integral, j1.map(|j| &mut j.surface_integral), de)
    }
    #[inline]
    fn derivative(&mut self, first: usize, pair: bool, x: [f64; 2]) -> Option<[f64; 2]> {
        let (j0, j1) = self.pair(first, pair);
        push_joints(&mut j0.reaching_derivative, j1.map(|j| &mut j.reaching_derivative), x)
    }
    // Always inlined: a method without a network must see the `None` and drop the call (it did not once
    // this grew the deferred branch).
    #[inline(always)]
    fn rbf(&mut self, i: usize, x: [f64; 2], s: f64, gain: f64, dt: f64) -> Option<f64> {
        let net = self.joints[i].rbf.as_mut()?;
        Some(if !NEVER_DEFERS && self.defer {
            net.peek_hidden(x, &mut self.hidden[i * self.width..(i + 1) * self.width])
        } else {
            net.output_then_adapt(x, s, gain, dt)
        })
    }
    #[inline]
    fn adapt_deferred(&mut self, joints: &[JointOutput], gains: &[JointGain], dt: f64) {
        // Only a limited controller defers its adaptation, and only it saturates.
        debug_assert!(self.defer, "adapt_deferred without a deferred adaptation");
        for (i, ((joint, out), g)) in self.joints.iter_mut().zip(joints).zip(gains).enumerate() {
            if let Some(net) = joint.rbf.as_mut().filter(|_| !out.adaptation_held) {
                net.adapt_hidden(&self.hidden[i * self.width..(i + 1) * self.width], out.s, g.adaptation_gain, dt);
            }
        }
    }
}

impl JointsOps for PeekJoints<'_> {
    #[inline]
    fn integral(&mut self, first: usize, pair: bool, de: [f64; 2]) -> Option<[f64; 2]> {
        peek_joints(&self.joints[first].surface_integral, pair.then(|| &self.joints[first + 1].surface_integral), de)
    }
    #[inline]
    fn derivative(&mut self, first: usize, pair: bool, x: [f64; 2]) -> Option<[f64; 2]> {
        peek_joints(
            &self.joints[first].reaching_derivative,
            pair.then(|| &self.joints[first + 1].reaching_derivative),
            x,
        )
    }
    #[inline(always)]
    fn rbf(&mut self, i: usize, x: [f64; 2], _s: f64, _gain: f64, _dt: f64) -> Option<f64> {
        let net = self.joints[i].rbf.as_ref()?;
        Some(net.peek_hidden(x, &mut self.hidden[i * self.width..(i + 1) * self.width]))
    }
    #[inline]
    fn adapt_deferred(&mut self, _joints: &[JointOutput], _gains: &[JointGain], _dt: f64) {}
}

/// What one sample's law of an [`ArmController`] reads besides the joints' memory and the nominal model.
struct ArmLaw<'a> {
    cfg: &'a ArmControllerConfig,
    /// Each joint's gains.
    gains: &'a [JointGain],
    /// a_ff of every joint at this sample (`None` beyond the trial's length: 0).
    a_ff: Option<&'a [f64]>,
    labels: &'a [String],
    trial: usize,
    sample: usize,
    global_t: f64,
}

impl ArmLaw<'_> {
    /// One sample of the law for the `n` joints (the controller's own number; a constant when the caller
    /// knows it) into `out`, with the setpoints given (n of them) or, for `None`, from the configured
    /// reference; the operators and networks met through `ops`.
    #[allow(clippy::too_many_arguments)]
    #[inline(always)]
    fn run<M: NominalModel, const UNIFORM: bool>(
        &self,
        n: usize,
        q: &[f64],
        dq: &[f64],
        given: Option<&[JointSetpoint]>,
        nominal: &mut M,
        out: &mut ArmOutput,
        ops: &mut impl JointsOps,
    ) -> Result<()> {
        let n_sample = self.sample;
        let local_t = n_sample as f64 * self.cfg.sample_time;
        let cfg = self.cfg;
        // Every slice cut to n up front, so the loop below indexes without bounds checks.
        let (q, dq, c, given, gains) = (&q[..n], &dq[..n], &cfg.c[..n], given.map(|g| &g[..n]), &self.gains[..n]);
        let a_ff = self.a_ff.map(|r| &r[..n]);
        let uniform = gains[0];
        let (joints_out, acc) = (&mut out.joints[..n], &mut out.acc[..n]);
        // Joints two at a time: the operators of one kind share their order, so each pair is pushed in one
        // interleaved pass (`FractionalDerivative::push_pair`, bit for bit two pushes); an odd last joint
        // alone. Each joint's own operations and their order are those of the one-joint loop.
        let mut first = 0;
        while first < n {
            let pair = first + 1 < n;
            let idx = [first, if pair { first + 1 } else { first }];
            let setpoint = |i: usize| match given {
                Some(g) => g[i],
                None => cfg.reference.setpoint(i, local_t).expect("validated: one reference entry per joint"),
            };
            // (An odd last joint's entry 1 is a copy: its reference is not evaluated twice.)
            let r0 = setpoint(first);
            let r = [r0, if pair { setpoint(first + 1) } else { r0 }];
            let e = per_pair(|k| r[k].qd - q[idx[k]]);
            let de = per_pair(|k| r[k].dqd - dq[idx[k]]);
            let c = per_pair(|k| c[idx[k]]);
            // With the same gains on every joint (the paper's arm) they are read as loop invariants, which
            // the cheapest methods' speed needs.
            let g = if UNIFORM { [uniform; 2] } else { per_pair(|k| gains[idx[k]]) };
            let integral = ops.integral(first, pair, de);
            let s = per_pair(|k| c[k] * e[k] + integral.map_or(de[k], |d| d[k]));
            let sw = per_pair(|k| switching(s[k], g[k].boundary_layer));
            let reaching = per_pair(|k| c[k] * de[k] + g[k].lambda * sw[k] + g[k].k * s[k]);
            let a = match super::derivative_input(cfg.method, sw, reaching) {
                None => reaching,
                Some(x) => {
                    let d = ops
                        .derivative(first, pair, x)
                        .expect("the constructor and the checked restore build the operators each method needs");
                    match cfg.method.surface() {
                        Surface::Classic => per_pair(|k| c[k] * de[k] + g[k].k * d[k]),
                        Surface::Fractional => d,
                    }
                }
            };
            for k in 0..1 + pair as usize {
                let i = idx[k];
                let ff = a_ff.map_or(0.0, |row| row[i]);
                acc[i] = r[k].ddqd + a[k] + ff;
                let (f_hat, robust) = match ops.rbf(i, [e[k], de[k]], s[k], g[k].adaptation_gain, cfg.sample_time) {
                    Some(f_hat) => (f_hat, g[k].gamma * sw[k]),
                    None => (0.0, 0.0),
                };
                joints_out[i] = JointOutput {
                    setpoint: r[k],
                    e: e[k],
                    de: de[k],
                    s: s[k],
                    f_hat,
                    a_ff: ff,
                    robust,
                    adaptation_held: false,
                };
            }
            first += 2;
        }
        let tau = &mut out.tau[..n];
        nominal.inverse_dynamics(q, dq, acc, tau)?;
        let f_known = if cfg.disturbance_feedforward { cfg.disturbance.at(local_t) } else { 0.0 };
        for i in 0..n {
            tau[i] += joints_out[i].f_hat + joints_out[i].robust + f_known;
        }
        // The demanded torque is kept; the applied one saturates at the joint's limit, and the joint's
        // adaptation is held where it would push the torque further past the limit (the module's
        // anti-windup note).
        let demanded = &mut out.tau_demanded[..n];
        demanded.copy_from_slice(tau);
        if !UNIFORM && !cfg.torque_limit.is_empty() {
            saturate(&cfg.torque_limit[..n], tau, demanded, joints_out, gains, cfg.sample_time, ops);
        }
        if !demanded.iter().all(|t| t.is_finite()) {
            for (i, &t) in demanded.iter().enumerate() {
                ensure_finite(&format!("tau{}", self.labels[i]), self.global_t, t)?;
            }
        }
        (out.trial, out.sample) = (self.trial, n_sample);
        Ok(())
    }
}

/// The torques `tau` (the `demanded` ones) clamped at the `limits`, each joint's anti-windup hold
/// decided, and the deferred network updates of the joints not held. Out of line: an arm without
/// limits (the paper's) keeps the sample's code as small as it was without them.
#[inline(never)]
fn saturate(
    limits: &[f64],
    tau: &mut [f64],
    demanded: &[f64],
    joints: &mut [JointOutput],
    gains: &[JointGain],
    dt: f64,
    ops: &mut impl JointsOps,
) {
    for i in 0..limits.len() {
        tau[i] = tau[i].clamp(-limits[i], limits[i]);
        joints[i].adaptation_held = winds_up(demanded[i], limits[i], joints[i].s);
    }
    ops.adapt_deferred(joints, gains, dt);
}

/// The clamping condition of the anti-windup: the demanded torque is past the limit and the surface `s`
/// drives it further out (a positive s raises the joint's torque through every adapted term: λ sign(s) + k s
/// and a_ff ← a_ff + L s through M̂_ii > 0, f̂ by dt Γ s |h|², γ sign(s)). False for a NaN torque.
#[inline(always)]
fn winds_up(demanded: f64, limit: f64, s: f64) -> bool {
    (demanded > limit && s > 0.0) || (demanded < -limit && s < 0.0)
}

/// Per-joint memory of a controller: the fractional operators and the RBF network.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub(crate) struct JointLoop {
    /// D^(β-1) ė in the FISMSC surface `s = c e + D^(β-1) ė` (eq. 24).
    pub(crate) surface_integral: Option<FractionalDerivative>,
    /// D^(1-β) of the reaching term: of `sign(s)` for FISM (eq. 32), of `c ė + λ sign(s) + k s` for FISMSC
    /// (eq. 28; one operator on the sum, which equals three by linearity and costs a third).
    pub(crate) reaching_derivative: Option<FractionalDerivative>,
    pub(crate) rbf: Option<RbfNetwork>,
}

impl JointLoop {
    /// The operators and network `method` needs.
    pub(crate) fn new(
        method: Method,
        beta: f64,
        dt: f64,
        fractional: &FractionalConfig,
        centres: &[f64],
        width: f64,
    ) -> Result<Self> {
        let surface_integral = match method.surface() {
            Surface::Fractional => Some(FractionalDerivative::new(beta - 1.0, dt, fractional)?),
            Surface::Classic => None,
        };
        let reaching_derivative = match method.reaching_law() {
            ReachingLaw::Exponential if method.surface() == Surface::Classic => None,
            _ => Some(FractionalDerivative::new(1.0 - beta, dt, fractional)?),
        };
        let rbf = if method.uses_rbf() { Some(RbfNetwork::new(centres, width)?) } else { None };
        Ok(JointLoop { surface_integral, reaching_derivative, rbf })
    }

    /// Joint `joint`'s operators and network under `config`.
    fn of(config: &ArmControllerConfig, joint: usize) -> Result<Self> {
        let (centres, width) = config.joint_rbf(joint);
        Self::new(config.method, config.beta, config.sample_time, &config.fractional, centres, width)
    }

    pub(crate) fn reset(&mut self, keep_weights: bool) {
        self.surface_integral.iter_mut().for_each(FractionalDerivative::reset);
        self.reaching_derivative.iter_mut().for_each(FractionalDerivative::reset);
        if !keep_weights {
            self.rbf.iter_mut().for_each(RbfNetwork::reset);
        }
    }

    /// Same operators and network as `fresh` (histories and weights may differ).
    pub(crate) fn same_structure_as(&self, fresh: &JointLoop) -> bool {
        fn same<T>(a: &Option<T>, b: &Option<T>, eq: impl Fn(&T, &T) -> bool) -> bool {
            match (a, b) {
                (Some(a), Some(b)) => eq(a, b),
                (None, None) => true,
                _ => false,
            }
        }
        same(&self.surface_integral, &fresh.surface_integral, FractionalDerivative::same_operator_as)
            && same(&self.reaching_derivative, &fresh.reaching_derivative, FractionalDerivative::same_operator_as)
            && same(&self.rbf, &fresh.rbf, RbfNetwork::same_network_as)
    }
}

/// What the controller computed for one joint at one sample.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct JointOutput {
    /// The reference used.
    pub setpoint: JointSetpoint,
    /// e = q_d - q \[rad\].
    pub e: f64,
    /// ė = q̇_d - q̇ [rad/s].
    pub de: f64,
    /// Sliding surface s (the method's own).
    pub s: f64,
    /// RBF estimate f̂ [N·m] (0 for methods without the network).
    pub f_hat: f64,
    /// Learned feed-forward acceleration a_ff,k(t_n) [rad/s²].
    pub a_ff: f64,
    /// Robust term γ sign(s) [N·m] (0 for methods without the network).
    pub robust: f64,
    /// Anti-windup: the demanded torque is past the joint's limit and s drives it further out, so this
    /// sample neither adapts the joint's RBF weights nor records its s for learning (0 is recorded).
    /// Always false without torque limits.
    pub adaptation_held: bool,
}

/// Everything an n-joint controller computed at one sample. Overwritten by every sample (no
/// allocation).
#[derive(Debug, Clone, PartialEq)]
pub struct ArmOutput {
    /// Joint torques τ [N·m] applied, to be held until the next sample: the demanded ones saturated at
    /// the configured torque limits.
    pub tau: Vec<f64>,
    /// Joint torques the law demanded before saturation [N·m] (= `tau` without a limit).
    pub tau_demanded: Vec<f64>,
    /// Per joint: reference, e, ė, s, f̂, a_ff.
    pub joints: Vec<JointOutput>,
    /// Trial this sample belongs to (1-based).
    pub trial: usize,
    /// Sample index within the trial (0-based).
    pub sample: usize,
    /// Commanded accelerations q̈_d + a + a_ff handed to the nominal model (scratch).
    acc: Vec<f64>,
}

impl ArmOutput {
    pub(crate) fn zeros(n: usize) -> Self {
        ArmOutput {
            tau: vec![0.0; n],
            tau_demanded: vec![0.0; n],
            joints: vec![JointOutput::default(); n],
            trial: 1,
            sample: 0,
            acc: vec![0.0; n],
        }
    }
}

/// The learned and remembered state of an [`ArmController`]: what `fmi2GetFMUstate` saves.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ArmControllerState {
    pub(crate) joints: Vec<JointLoop>,
    pub(crate) learning: IterativeLearning,
    /// Samples per trial; `None` for one endless trial (no learning).
    pub(crate) samples_per_trial: Option<usize>,
    pub(crate) trial: usize,
    pub(crate) sample: usize,
}

impl ArmControllerState {
    /// Global time of the next sample, `((k - 1) N + n) dt`.
    fn global_time(&self, dt: f64) -> f64 {
        let n = self.samples_per_trial.unwrap_or(0) * (self.trial - 1) + self.sample;
        n as f64 * dt
    }

    /// The trial of the next sample (1-based).
    pub fn trial(&self) -> usize {
        self.trial
    }

    /// Index of the next sample within its trial.
    pub fn sample(&self) -> usize {
        self.sample
    }
}

/// One of the six controllers for an n-joint arm with nominal model `M` (see the module's design note).
#[derive(Debug, Clone)]
pub struct ArmController<M> {
    config: ArmControllerConfig,
    nominal: M,
    state: ArmControllerState,
    /// Joint labels in error messages: `1`, `2`, … or `_<name>`.
    labels: Vec<String>,
    out: ArmOutput,
    /// The output buffer holds a sample peeked at the current state, not yet committed.
    peeked: bool,
    /// The hidden layers of the networks at the peeked sample (one row of RBF centres per joint),
    /// which its commit adapts the weights with instead of evaluating the Gaussians again; valid only
    /// while the buffer's e and ė are the peeked ones.
    hidden: Vec<f64>,
    hidden_valid: bool,
    /// Each joint's gains, resolved from the configuration once.
    gains: Vec<JointGain>,
    /// Every joint has the same λ, k, γ, Γ and φ, bit for bit (`gains[0]`'s): the law reads them as loop
    /// invariants.
    uniform_gains: bool,
}

impl<M: PartialEq> PartialEq for ArmController<M> {
    /// Equal configuration, nominal model, labels and state (the output buffer is not compared).
    fn eq(&self, other: &Self) -> bool {
        self.config == other.config
            && self.nominal == other.nominal
            && self.state == other.state
            && self.labels == other.labels
    }
}

impl<M: NominalModel> ArmController<M> {
    /// A controller at the start of trial 1. The configuration is validated for the nominal model's
    /// number of joints: a configuration for another number of joints is refused (field `c`).
    pub fn new(config: ArmControllerConfig, nominal: M) -> Result<Self> {
        let n = nominal.dof();
        config.validate(n)?;
        Self::new_validated(config, nominal)
    }

    /// [`ArmController::new`] for a configuration validated by the caller under its own names.
    pub fn new_validated(config: ArmControllerConfig, nominal: M) -> Result<Self> {
        let n = nominal.dof();
        if config.joints() != n {
            return Err(Error::invalid(
                "c",
                format!("{} entries", config.joints()),
                format!("one gain per joint of the nominal model ({n})"),
            ));
        }
        let state = Self::fresh_state(&config, n)?;
        let hidden = vec![0.0; n * config.rbf_centres.len()];
        let labels = (1..=n).map(|i| i.to_string()).collect();
        let gains = config.joint_gains(n);
        // Decided by the values, not by which lists are set: a sized configuration fills every list, and
        // on an arm whose joints all get the same gains (the paper's) it runs the uniform copy too.
        let uniform_gains = gains.iter().all(|g| g.same_bits(&gains[0]));
        Ok(ArmController {
            config,
            nominal,
            state,
            labels,
            out: ArmOutput::zeros(n),
            peeked: false,
            hidden,
            hidden_valid: false,
            gains,
            uniform_gains,
        })
    }

    /// Name the joints in error messages (`measured q_<name>`, `tau_<name>`), e.g. after an MJCF's joints.
    pub fn with_joint_names(mut self, names: &[impl AsRef<str>]) -> Result<Self> {
        check_len_names(names.len(), self.dof())?;
        self.labels = names.iter().map(|n| format!("_{}", n.as_ref())).collect();
        Ok(self)
    }

    /// Number of joints.
    pub fn dof(&self) -> usize {
        self.state.joints.len()
    }

    /// Every joint has the same λ, k, γ, Γ and φ: the sample runs the copy that reads them as loop
    /// invariants.
    #[cfg(test)]
    pub(crate) fn has_uniform_gains(&self) -> bool {
        self.uniform_gains
    }

    /// The configuration it runs.
    pub fn config(&self) -> &ArmControllerConfig {
        &self.config
    }

    /// The nominal model.
    pub fn nominal(&self) -> &M {
        &self.nominal
    }

    /// The nominal model, mutably (e.g. to evaluate it between samples).
    pub fn nominal_mut(&mut self) -> &mut M {
        &mut self.nominal
    }

    /// The trial the next sample belongs to (1-based).
    pub fn trial(&self) -> usize {
        self.state.trial
    }

    /// Index of the next sample within its trial.
    pub fn sample_index(&self) -> usize {
        self.state.sample
    }

    /// Samples per trial (`None`: one endless trial).
    pub fn samples_per_trial(&self) -> Option<usize> {
        self.state.samples_per_trial
    }

    /// Global time of the next sample: `((k - 1) N + n) dt`.
    pub fn next_sample_time(&self) -> f64 {
        self.state.global_time(self.config.sample_time)
    }

    /// The learning arrays: a_ff of every joint, one row of n values per sample of the trial.
    pub fn learning(&self) -> &IterativeLearning {
        &self.state.learning
    }

    /// RBF weights of joint `joint` (0-based), if the method has a network.
    pub fn rbf_weights(&self, joint: usize) -> Option<&[f64]> {
        self.state.joints.get(joint)?.rbf.as_ref().map(RbfNetwork::weights)
    }

    /// The last sample's output (zeros before the first).
    pub fn output(&self) -> &ArmOutput {
        &self.out
    }

    /// The learned and remembered state, for saving.
    pub fn state(&self) -> &ArmControllerState {
        &self.state
    }

    /// Continue from a saved state, after checking it against this controller's structure (operators,
    /// networks, learning length, trial and sample counters); refused with
    /// [`Error::InconsistentState`] naming what does not match.
    pub fn restore(&mut self, state: ArmControllerState) -> Result<()> {
        self.check_state(&state)?;
        self.state = state;
        self.peeked = false;
        self.hidden_valid = false;
        Ok(())
    }

    /// Why `s` cannot be this controller's state, if it cannot.
    pub(crate) fn check_state(&self, s: &ArmControllerState) -> Result<()> {
        let fresh = Self::fresh_state(&self.config, self.dof())?;
        let mismatch = |what: String| Err(Error::InconsistentState(format!("{what} does not match its configuration")));
        if s.samples_per_trial != fresh.samples_per_trial || !s.learning.same_learning_as(&fresh.learning) {
            return mismatch("the trial length or the learned feed-forward".into());
        }
        if s.trial == 0 || s.samples_per_trial.is_some_and(|n| s.sample >= n) {
            return mismatch(format!("trial {} sample {}", s.trial, s.sample));
        }
        if s.joints.len() != fresh.joints.len() {
            return mismatch(format!("the number of joints ({})", s.joints.len()));
        }
        for (j, (a, b)) in s.joints.iter().zip(&fresh.joints).enumerate() {
            if !a.same_structure_as(b) {
                return mismatch(format!("joint {}'s fractional operators or RBF network", j + 1));
            }
        }
        Ok(())
    }

    fn fresh_state(config: &ArmControllerConfig, n: usize) -> Result<ArmControllerState> {
        let joints = (0..n).map(|i| JointLoop::of(config, i)).collect::<Result<Vec<_>>>()?;
        let samples_per_trial = config.samples_per_trial();
        let mut learning = IterativeLearning::try_new(config.learning_gain, n, samples_per_trial.unwrap_or(0))?;
        if !config.per_joint.learning_gain.is_empty() {
            learning = learning.with_joint_gains((0..n).map(|i| config.joint_learning_gain(i)).collect());
        }
        Ok(ArmControllerState { joints, learning, samples_per_trial, trial: 1, sample: 0 })
    }

    /// Compute the torques for the next sample from the measured `q`, `q̇` (n entries each), following
    /// SPEC §3's per-sample order (see the module's design note). `external` is the reference (one
    /// setpoint per joint) when the configured reference is external; it is ignored otherwise.
    ///
    /// A non-finite measurement or external setpoint, or a slice of the wrong length, is rejected before
    /// anything changes. A non-finite torque is detected after the operators and weights took the
    /// sample: the controller is then not advanced, and should be rebuilt. No allocation.
    ///
    /// The same bits as [`ArmController::peek`] followed by [`ArmController::commit`].
    pub fn sample(&mut self, q: &[f64], dq: &[f64], external: Option<&[JointSetpoint]>) -> Result<&ArmOutput> {
        self.peeked = false;
        self.evaluate::<true>(q, dq, external)?;
        self.record();
        self.advance();
        Ok(&self.out)
    }

    /// What [`ArmController::sample`] would return, bit for bit, without changing the controller's state
    /// ([`ArmController::state`]; on an error nothing changed): only the output buffer and the nominal
    /// model's scratch are written. [`ArmController::commit`] then takes this sample.
    pub fn peek(&mut self, q: &[f64], dq: &[f64], external: Option<&[JointSetpoint]>) -> Result<&ArmOutput> {
        self.peeked = false;
        self.evaluate::<false>(q, dq, external)?;
        self.peeked = true;
        Ok(&self.out)
    }

    /// Take the sample the last [`ArmController::peek`] computed (its output is [`ArmController::output`]):
    /// the operators take their inputs (functions of each joint's ė and s), the networks adapt (eq. 14),
    /// the surfaces are recorded for learning and the controller advances, as [`ArmController::sample`]
    /// leaves it, without summing the operators again. Refused when no sample was peeked since the last
    /// sample, commit or restore.
    pub fn commit(&mut self) -> Result<&ArmOutput> {
        if !std::mem::take(&mut self.peeked) {
            return Err(Error::InconsistentState("a commit without a sample peeked at the controller's state".into()));
        }
        // The copy the sample ran: the uniform one only without torque limits (`evaluate_with`).
        if self.uniform_gains && self.config.torque_limit.is_empty() {
            self.take_buffered::<true>();
        } else {
            self.take_buffered::<false>();
        }
        self.record();
        self.advance();
        Ok(&self.out)
    }

    /// Take the sample of the current state whose errors, surfaces and demanded torques are `e`, `de`,
    /// `s` and `demanded` (n each), as [`ArmController::commit`] takes a peeked one: what the operators
    /// and networks take is a function of e, ė and s, and whether a joint's adaptation is held (the
    /// anti-windup) of its s and demanded torque. For a caller that kept a peeked sample's outputs and
    /// not the buffer (the two-link controller's `commit` of a saved output).
    pub(crate) fn commit_surfaces(&mut self, e: &[f64], de: &[f64], s: &[f64], demanded: &[f64]) -> Result<&ArmOutput> {
        let n = self.dof();
        for (name, v) in [("e", e), ("de", de), ("s", s), ("tau_demanded", demanded)] {
            check_len(name, v, n)?;
        }
        let limits = &self.config.torque_limit;
        let limited = !limits.is_empty();
        for (i, j) in self.out.joints.iter_mut().enumerate() {
            // The kept hidden layers are those of the buffer's (e, ė): of other values, they go.
            if (j.e.to_bits(), j.de.to_bits()) != (e[i].to_bits(), de[i].to_bits()) {
                self.hidden_valid = false;
            }
            let held = limited && winds_up(demanded[i], limits[i], s[i]);
            (j.e, j.de, j.s, j.adaptation_held) = (e[i], de[i], s[i], held);
        }
        self.peeked = true;
        self.commit()
    }

    /// The operators take the inputs of the sample in the output buffer, the networks adapt.
    /// (`UNIFORM`: every joint has the same gains, read as loop invariants, and there is no torque limit,
    /// so nothing is held.)
    #[inline(always)]
    fn take_buffered<const UNIFORM: bool>(&mut self) {
        let cfg = &self.config;
        let uniform = self.gains[0];
        let (hidden, width) =
            (std::mem::take(&mut self.hidden_valid).then_some(&self.hidden[..]), cfg.rbf_centres.len());
        let out = &self.out.joints;
        let joints = &mut self.state.joints[..];
        let n = joints.len();
        let mut first = 0;
        while first < n {
            let pair = first + 1 < n;
            let idx = [first, if pair { first + 1 } else { first }];
            let (e, de, s) = (per_pair(|k| out[idx[k]].e), per_pair(|k| out[idx[k]].de), per_pair(|k| out[idx[k]].s));
            let g = if UNIFORM { [uniform; 2] } else { per_pair(|k| self.gains[idx[k]]) };
            let sw = per_pair(|k| switching(s[k], g[k].boundary_layer));
            let reaching = per_pair(|k| cfg.c[idx[k]] * de[k] + g[k].lambda * sw[k] + g[k].k * s[k]);
            let (head, rest) = joints.split_at_mut(first + 1);
            let (j0, mut j1) = (&mut head[first], if pair { rest.first_mut() } else { None });
            commit_joints(&mut j0.surface_integral, j1.as_deref_mut().map(|j| &mut j.surface_integral), de);
            if let Some(x) = super::derivative_input(cfg.method, sw, reaching) {
                commit_joints(&mut j0.reaching_derivative, j1.as_deref_mut().map(|j| &mut j.reaching_derivative), x);
            }
            for (k, joint) in [Some(j0), j1].into_iter().flatten().enumerate() {
                if let Some(net) = joint.rbf.as_mut().filter(|_| UNIFORM || !out[idx[k]].adaptation_held) {
                    match hidden {
                        Some(h) => net.adapt_hidden(
                            &h[idx[k] * width..(idx[k] + 1) * width],
                            s[k],
                            g[k].adaptation_gain,
                            cfg.sample_time,
                        ),
                        None => net.adapt([e[k], de[k]], s[k], g[k].adaptation_gain, cfg.sample_time),
                    }
                }
            }
            first += 2;
        }
    }

    /// Record the surfaces of the sample in the output buffer for the learning update.
    fn record(&mut self) {
        if let (_, Some(row)) = self.state.learning.rows(self.state.sample) {
            let joints = &self.out.joints[..row.len()];
            for i in 0..row.len() {
                row[i] = if joints[i].adaptation_held { 0.0 } else { joints[i].s };
            }
        }
    }

    /// Count the sample taken; at the end of a trial, the learning update and the restart.
    fn advance(&mut self) {
        self.state.sample += 1;
        if Some(self.state.sample) == self.state.samples_per_trial {
            self.begin_next_trial();
        }
    }

    /// Check the inputs and run the law into the output buffer: taking the sample (`TAKE`: the operators
    /// and networks advance) or peeking it (nothing of the state changes).
    #[inline(always)]
    fn evaluate<const TAKE: bool>(&mut self, q: &[f64], dq: &[f64], external: Option<&[JointSetpoint]>) -> Result<()> {
        self.evaluate_with::<TAKE, true>(q, dq, external)
    }

    /// [`ArmController::sample`] with the setpoints of an internal reference computed by the caller (the
    /// two-link controller's paper reference, finite by construction: not checked again). The
    /// configured reference must be external.
    #[inline(always)]
    pub(crate) fn sample_computed(&mut self, q: &[f64], dq: &[f64], setpoints: &[JointSetpoint]) -> Result<&ArmOutput> {
        self.peeked = false;
        self.evaluate_two_link::<true>(q, dq, setpoints)?;
        self.record();
        self.advance();
        Ok(&self.out)
    }

    /// [`ArmController::peek`] with setpoints as for [`ArmController::sample_computed`].
    #[inline(always)]
    pub(crate) fn peek_computed(&mut self, q: &[f64], dq: &[f64], setpoints: &[JointSetpoint]) -> Result<&ArmOutput> {
        self.peeked = false;
        self.evaluate_two_link::<false>(q, dq, setpoints)?;
        self.peeked = true;
        Ok(&self.out)
    }

    /// [`ArmController::evaluate`], the external setpoints checked only with `CHECK_REFERENCE`.
    #[inline(always)]
    fn evaluate_with<const TAKE: bool, const CHECK_REFERENCE: bool>(
        &mut self,
        q: &[f64],
        dq: &[f64],
        external: Option<&[JointSetpoint]>,
    ) -> Result<()> {
        // Two joints (the paper's arm) get a copy of the sample with the count a constant: its loops
        // unroll and its bounds checks go, which the two-link controller's cheapest methods need to keep
        // their speed.
        // Gains that are the same on every joint get copies of their own, reading them as loop
        // invariants (per-joint gains cost a branch or a load per joint otherwise).
        // Those copies have no torque limit (the paper's arm): they leave out the saturation, the
        // anti-windup hold and the deferred adaptation, which the cheapest methods would feel. Per-joint
        // gains or limits run the general copy, its gains read per joint (the same bits where they are
        // uniform) and its limits tested at run time: three copies, as many as before the limits.
        let limited = !self.config.torque_limit.is_empty();
        match (self.dof(), self.uniform_gains && !limited) {
            (2, true) => self.evaluate_sized::<TAKE, CHECK_REFERENCE, true>(2, q, dq, external),
            (n, true) => self.evaluate_sized::<TAKE, CHECK_REFERENCE, true>(n, q, dq, external),
            (n, false) => self.evaluate_sized::<TAKE, CHECK_REFERENCE, false>(n, q, dq, external),
        }
    }

    /// The two-link controller's sample ([`ArmController::sample_computed`]): two joints with the scalar
    /// gains, which is all its configuration can give, and no torque limit (the paper's) inlined alone;
    /// anything else (a limited two-link run) out of line, so that the copies it does not need do not
    /// weigh on its code.
    #[inline(always)]
    fn evaluate_two_link<const TAKE: bool>(
        &mut self,
        q: &[f64],
        dq: &[f64],
        setpoints: &[JointSetpoint],
    ) -> Result<()> {
        if self.dof() == 2 && self.uniform_gains && self.config.torque_limit.is_empty() {
            self.evaluate_sized::<TAKE, false, true>(2, q, dq, Some(setpoints))
        } else {
            self.evaluate_general::<TAKE>(q, dq, setpoints)
        }
    }

    #[inline(never)]
    fn evaluate_general<const TAKE: bool>(&mut self, q: &[f64], dq: &[f64], setpoints: &[JointSetpoint]) -> Result<()> {
        self.evaluate_with::<TAKE, false>(q, dq, Some(setpoints))
    }

    /// [`ArmController::evaluate_with`] for the controller's `n` joints (`UNIFORM`: the same gains on
    /// every joint and no torque limit; else the general copy, gains per joint and limits tested).
    #[inline(always)]
    fn evaluate_sized<const TAKE: bool, const CHECK_REFERENCE: bool, const UNIFORM: bool>(
        &mut self,
        n: usize,
        q: &[f64],
        dq: &[f64],
        external: Option<&[JointSetpoint]>,
    ) -> Result<()> {
        check_len("q", q, n)?;
        check_len("dq", dq, n)?;
        let global_t = self.next_sample_time();
        for i in 0..n {
            if !q[i].is_finite() {
                ensure_finite(&format!("measured q{}", self.labels[i]), global_t, q[i])?;
            }
            if !dq[i].is_finite() {
                ensure_finite(&format!("measured dq{}", self.labels[i]), global_t, dq[i])?;
            }
        }
        let given = if self.config.reference.kind == Reference::External {
            let ext =
                external.ok_or_else(|| Error::invalid("reference", "external", "an external reference sample"))?;
            if ext.len() != n {
                return Err(Error::invalid(
                    "external reference",
                    format!("{} setpoints", ext.len()),
                    format!("{n}, one per joint"),
                ));
            }
            for (i, p) in ext.iter().enumerate().filter(|_| CHECK_REFERENCE) {
                for (what, v) in [("qd", p.qd), ("dqd", p.dqd), ("ddqd", p.ddqd)] {
                    if !v.is_finite() {
                        ensure_finite(&format!("reference {what}{}", self.labels[i]), global_t, v)?;
                    }
                }
            }
            Some(ext)
        } else {
            None
        };
        let ArmController { config, nominal, state, labels, out, hidden, hidden_valid, gains, .. } = self;
        let width = config.rbf_centres.len();
        *hidden_valid = false;
        let law = ArmLaw {
            cfg: config,
            gains,
            a_ff: state.learning.feedforward_row(state.sample),
            labels,
            trial: state.trial,
            sample: state.sample,
            global_t,
        };
        if TAKE {
            // Only the general copy may defer its adaptation (when it has limits).
            let defer = !UNIFORM && !config.torque_limit.is_empty();
            law.run::<M, UNIFORM>(
                n,
                q,
                dq,
                given,
                nominal,
                out,
                &mut TakeJoints::<UNIFORM> { joints: &mut state.joints, defer, hidden, width },
            )
        } else {
            law.run::<M, UNIFORM>(
                n,
                q,
                dq,
                given,
                nominal,
                out,
                &mut PeekJoints { joints: &state.joints, hidden, width },
            )?;
            *hidden_valid = true;
            Ok(())
        }
    }

    /// Close the running trial: apply the learning update and restart the operators (and the RBF weights
    /// unless `keep_weights`). [`ArmController::sample`] calls it by itself at each trial boundary.
    pub fn begin_next_trial(&mut self) {
        self.peeked = false;
        self.hidden_valid = false;
        self.state.learning.end_trial();
        let keep = self.config.keep_weights;
        self.state.joints.iter_mut().for_each(|j| j.reset(keep));
        self.state.trial += 1;
        self.state.sample = 0;
    }
}

fn check_len_names(got: usize, n: usize) -> Result<()> {
    if got == n {
        Ok(())
    } else {
        Err(Error::invalid("joint names", format!("{got} names"), format!("{n}, one per joint")))
    }
}
