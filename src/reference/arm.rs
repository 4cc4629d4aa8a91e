//! References for an n-joint arm: a sine per joint, a step per joint, or an external one.
//!
//! Joint i of a sine reference tracks
//!
//! ```text
//! q_d,i(t) = offset_i + A_i sin(ω_i t + φ_i),   q̇_d,i = A_i ω_i cos(ω_i t + φ_i),   q̈_d,i = -A_i ω_i² sin(ω_i t + φ_i)
//! ```
//!
//! in trial-local time t. **Defaults** (every joint): A = 0.5 rad, ω = 3 rad/s (the paper's frequency),
//! φ = 0, offset 0, i.e. ±29° about the joint's zero at ≤ 1.5 rad/s and ≤ 4.5 rad/s². That keeps every
//! joint of the gallery arms (`models/`, ranges ≥ ±2 rad) well inside its limits, whatever the pose at
//! q = 0 is; a configuration that moves the centre (`offset`) or the swing can be checked against an
//! arm's ranges with [`ArmReference::bounds`]. The step holds `q_d,i = step_i` (default 1 rad, the
//! paper's unit step) with zero rates. Since the sine starts at `(offset, A ω)`, an experiment starts the
//! arm on the reference with [`ArmReference::initial_state`] (e(0) = ė(0) = 0, as in the paper).
//!
//! **Fitted to a joint's range** ([`JointReference::fitting`]): for an arm whose joints are limited
//! somewhere else than about 0 (an MJCF's ranges and `qpos0`), the same sine moved and shrunk so that it
//! stays inside the range with a margin; a joint where the defaults already fit gets them unchanged.

use serde::{Deserialize, Serialize};

use super::Reference;
use crate::error::{check, Error, Result};

/// One joint's reference parameters (used by [`Reference::Sine`] and [`Reference::Step`]).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct JointReference {
    /// Sine amplitude A ≥ 0 \[rad\] (0.5).
    pub amplitude: f64,
    /// Sine angular frequency ω ≥ 0 [rad/s] (3, the paper's `sin 3t`).
    pub omega: f64,
    /// Sine phase φ \[rad\] (0).
    pub phase: f64,
    /// Centre of the sine \[rad\] (0).
    pub offset: f64,
    /// Target of the step \[rad\] (1, the paper's unit step).
    pub step: f64,
}

impl Default for JointReference {
    fn default() -> Self {
        JointReference { amplitude: 0.5, omega: 3.0, phase: 0.0, offset: 0.0, step: 1.0 }
    }
}

impl JointReference {
    /// The default reference of a joint with the position range `range` (`None`: unlimited) whose rest
    /// pose is `rest` (an MJCF's `qpos0`): [`JointReference::default`] moved and shrunk to fit the range.
    /// With `w = hi - lo`:
    ///
    /// - amplitude `A = min(0.5, w/4)` and step size `S = min(1, w/4)`;
    /// - offset `rest` when the sine's swing `rest ± A` and the step target `rest + S` keep a margin of
    ///   at least A from either limit (`rest - 2A ≥ lo` and `rest + S + A ≤ hi`), else the middle
    ///   `(lo + hi)/2` (which always keeps it, since `A, S ≤ w/4`);
    /// - step target `offset + S` (the unit step, from the sine's centre);
    /// - ω and φ the defaults (3 rad/s, 0).
    ///
    /// An unlimited joint gets offset `rest`, A = 0.5 and step `rest + 1`. So a joint at rest at 0 whose
    /// range is at least 4 wide and holds [-1, 1.5] (every gallery arm's joint) gets exactly the defaults.
    pub fn fitting(range: Option<(f64, f64)>, rest: f64) -> JointReference {
        let d = JointReference::default();
        let Some((lo, hi)) = range else {
            return JointReference { offset: rest, step: rest + d.step, ..d };
        };
        let quarter = (hi - lo).max(0.0) / 4.0;
        let (amplitude, step) = (d.amplitude.min(quarter), d.step.min(quarter));
        let offset = if rest - 2.0 * amplitude >= lo && rest + step + amplitude <= hi { rest } else { 0.5 * (lo + hi) };
        JointReference { amplitude, offset, step: offset + step, ..d }
    }
}

/// Desired position, velocity and acceleration of one joint at one sample.
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize, Deserialize)]
pub struct JointSetpoint {
    /// q_d \[rad\].
    pub qd: f64,
    /// q̇_d [rad/s].
    pub dqd: f64,
    /// q̈_d [rad/s²].
    pub ddqd: f64,
}

/// The reference of an n-joint arm: which kind, and each joint's parameters.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct ArmReference {
    /// Sine, step or external (sample by sample from the caller, e.g. FMU inputs).
    pub kind: Reference,
    /// One entry per joint, in the arm's joint order (ignored by [`Reference::External`], but still one
    /// per joint, so that switching the kind needs no other change).
    pub joints: Vec<JointReference>,
}

impl Default for ArmReference {
    /// A sine with no joints yet: [`ArmReference::resized`] gives it the defaults of an n-joint arm.
    fn default() -> Self {
        ArmReference { kind: Reference::Sine, joints: Vec::new() }
    }
}

impl ArmReference {
    /// The paper's tracking reference `q1d = sin 3t`, `q2d = cos 3t` written as two sines (cos 3t as
    /// sin(3t + π/2): equal to the paper's formulas to the rounding of the phase, ≈ 1e-16).
    pub fn paper_sine() -> Self {
        let joint = JointReference { amplitude: 1.0, omega: 3.0, ..JointReference::default() };
        ArmReference {
            kind: Reference::Sine,
            joints: vec![joint, JointReference { phase: std::f64::consts::FRAC_PI_2, ..joint }],
        }
    }

    /// `kind` with the default parameters for each of `n` joints.
    pub fn new(kind: Reference, n: usize) -> Self {
        ArmReference { kind, joints: vec![JointReference::default(); n] }
    }

    /// The same reference with exactly `n` joints: an empty joint list (a configuration that left it out)
    /// becomes `n` defaults; any other length is kept, for [`ArmReference::validate`] to refuse.
    pub fn resized(mut self, n: usize) -> Self {
        if self.joints.is_empty() {
            self.joints = vec![JointReference::default(); n];
        }
        self
    }

    /// Number of joints it describes.
    pub fn len(&self) -> usize {
        self.joints.len()
    }

    /// Whether it describes no joint.
    pub fn is_empty(&self) -> bool {
        self.joints.is_empty()
    }

    /// Check the reference for an `n`-joint arm; errors name the field as `reference.joints[i].amplitude`.
    pub fn validate(&self, n: usize) -> Result<()> {
        self.validate_named(n, &|i, field| format!("reference.joints[{i}].{field}"))
    }

    /// [`ArmReference::validate`] with the caller's names: `name(i, field)` is how the user spells `field`
    /// of joint `i` (e.g. an FMU's `amplitude_shoulder`).
    pub fn validate_named(&self, n: usize, name: &dyn Fn(usize, &str) -> String) -> Result<()> {
        if self.joints.len() != n {
            return Err(Error::invalid(
                "reference.joints",
                format!("{} entries", self.joints.len()),
                format!("one entry per joint of the arm ({n})"),
            ));
        }
        for (i, j) in self.joints.iter().enumerate() {
            check::non_negative(&name(i, "amplitude"), j.amplitude)?;
            check::non_negative(&name(i, "omega"), j.omega)?;
            check::finite(&name(i, "phase"), j.phase)?;
            check::finite(&name(i, "offset"), j.offset)?;
            check::finite(&name(i, "step"), j.step)?;
        }
        Ok(())
    }

    /// Joint `joint`'s setpoint at trial-local time `t`; `None` for [`Reference::External`] or a joint
    /// it does not have. No allocation (the controller calls it once per joint and sample).
    #[inline]
    pub fn setpoint(&self, joint: usize, t: f64) -> Option<JointSetpoint> {
        let j = self.joints.get(joint)?;
        match self.kind {
            Reference::Sine => {
                let (s, c) = (j.omega * t + j.phase).sin_cos();
                let aw = j.amplitude * j.omega;
                Some(JointSetpoint { qd: j.offset + j.amplitude * s, dqd: aw * c, ddqd: -aw * j.omega * s })
            }
            Reference::Step => Some(JointSetpoint { qd: j.step, dqd: 0.0, ddqd: 0.0 }),
            Reference::External => None,
        }
    }

    /// Every joint's setpoint at `t` (`None` for an external reference).
    pub fn at(&self, t: f64) -> Option<Vec<JointSetpoint>> {
        (0..self.joints.len()).map(|i| self.setpoint(i, t)).collect()
    }

    /// The state that starts the arm on the reference, `(q_d(0), q̇_d(0))`, so that e(0) = ė(0) = 0;
    /// `None` for an external reference.
    pub fn initial_state(&self) -> Option<(Vec<f64>, Vec<f64>)> {
        let at0 = self.at(0.0)?;
        Some((at0.iter().map(|p| p.qd).collect(), at0.iter().map(|p| p.dqd).collect()))
    }

    /// The range `[min, max]` of joint `joint`'s desired position over all time (offset ± A for a sine,
    /// the target for a step), to be checked against the joint's limits; `None` for an external
    /// reference or a joint it does not have.
    pub fn bounds(&self, joint: usize) -> Option<(f64, f64)> {
        let j = self.joints.get(joint)?;
        match self.kind {
            Reference::Sine => Some((j.offset - j.amplitude, j.offset + j.amplitude)),
            Reference::Step => Some((j.step, j.step)),
            Reference::External => None,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn three_joints() -> ArmReference {
        ArmReference {
            kind: Reference::Sine,
            joints: vec![
                JointReference::default(),
                JointReference { amplitude: 0.3, omega: 2.0, phase: 0.7, offset: -0.4, step: 0.5 },
                JointReference { amplitude: 0.0, omega: 5.0, phase: 0.0, offset: 1.2, step: -1.0 },
            ],
        }
    }

    /// Values by hand at t = 0.5 s: joint 0 is 0.5 sin 1.5 (derivatives 1.5 cos 1.5 and -4.5 sin 1.5);
    /// joint 2 has A = 0 and stays at its offset with zero rates. Exact: the same one or two operations.
    #[test]
    fn sine_by_hand() {
        let r = three_joints();
        let p = r.setpoint(0, 0.5).unwrap();
        let (s, c) = 1.5f64.sin_cos();
        assert_eq!(p, JointSetpoint { qd: 0.5 * s, dqd: 1.5 * c, ddqd: -1.5 * 3.0 * s });
        assert_eq!(r.setpoint(2, 0.5).unwrap(), JointSetpoint { qd: 1.2, dqd: 0.0, ddqd: -0.0 });
        assert!(r.setpoint(3, 0.5).is_none(), "no joint 3");
    }

    /// q̇_d and q̈_d are the derivatives of q_d and q̇_d: central differences with h = 1e-5 agree to 1e-8
    /// (truncation A ω³ h²/6 ≈ 4e-10, round-off ≈ 1e-16/h ≈ 1e-11) at 50 times over two periods.
    #[test]
    fn derivatives_are_consistent() {
        let r = three_joints();
        let h = 1e-5;
        for joint in 0..3 {
            for k in 0..50 {
                let t = 0.09 * k as f64;
                let (m, p, c) = (
                    r.setpoint(joint, t - h).unwrap(),
                    r.setpoint(joint, t + h).unwrap(),
                    r.setpoint(joint, t).unwrap(),
                );
                assert!(((p.qd - m.qd) / (2.0 * h) - c.dqd).abs() <= 1e-8, "joint {joint} t {t}: dqd");
                assert!(((p.dqd - m.dqd) / (2.0 * h) - c.ddqd).abs() <= 1e-8, "joint {joint} t {t}: ddqd");
            }
        }
    }

    #[test]
    fn step_external_bounds_and_initial_state() {
        let mut r = three_joints();
        let (q0, dq0) = r.initial_state().unwrap();
        assert_eq!(q0, [0.0, -0.4 + 0.3 * 0.7f64.sin(), 1.2]);
        assert_eq!(dq0, [1.5, 0.3 * 2.0 * 0.7f64.cos(), 0.0]);
        assert_eq!(r.bounds(1), Some((-0.4 - 0.3, -0.4 + 0.3)));
        r.kind = Reference::Step;
        assert_eq!(r.at(3.0).unwrap().iter().map(|p| p.qd).collect::<Vec<_>>(), [1.0, 0.5, -1.0]);
        assert!(r.at(3.0).unwrap().iter().all(|p| p.dqd == 0.0 && p.ddqd == 0.0));
        assert_eq!(r.bounds(2), Some((-1.0, -1.0)));
        r.kind = Reference::External;
        assert!(
            r.setpoint(0, 0.0).is_none() && r.at(0.0).is_none() && r.initial_state().is_none() && r.bounds(0).is_none()
        );
    }

    /// The documented defaults keep every joint within ±0.5 rad at ≤ 1.5 rad/s and ≤ 4.5 rad/s².
    #[test]
    fn defaults_stay_in_a_small_range() {
        let r = ArmReference::default().resized(6);
        assert_eq!(r, ArmReference::new(Reference::Sine, 6));
        for joint in 0..6 {
            assert_eq!(r.bounds(joint), Some((-0.5, 0.5)));
            for k in 0..1000 {
                let p = r.setpoint(joint, 0.005 * k as f64).unwrap();
                assert!(p.qd.abs() <= 0.5 && p.dqd.abs() <= 1.5 && p.ddqd.abs() <= 4.5 + 1e-12, "{p:?}");
            }
        }
        // A given joint list is kept as it is, even of the wrong length (validate refuses it).
        assert_eq!(three_joints().resized(6).len(), 3);
    }

    #[test]
    fn invalid_references_name_the_field() {
        let field = |r: Result<()>| match r {
            Err(Error::InvalidParameter { field, .. }) => field,
            other => panic!("expected InvalidParameter, got {other:?}"),
        };
        assert!(three_joints().validate(3).is_ok());
        assert_eq!(field(three_joints().validate(2)), "reference.joints");
        let mut r = three_joints();
        r.joints[1].amplitude = -0.1;
        assert_eq!(field(r.validate(3)), "reference.joints[1].amplitude");
        r.joints[1].amplitude = 0.1;
        r.joints[2].omega = f64::NAN;
        assert_eq!(field(r.validate(3)), "reference.joints[2].omega");
        r.joints[2].omega = 1.0;
        r.joints[0].step = f64::INFINITY;
        let names = ["shoulder", "elbow", "wrist"];
        assert_eq!(field(r.validate_named(3, &|i, f| format!("{f}_{}", names[i]))), "step_shoulder");
    }

    /// The fitted defaults: unchanged where the defaults fit, moved to the middle of a range that has no
    /// room about the rest pose, shrunk to a quarter of a narrow range; the sine (offset ± A) and the step
    /// always inside the range with a margin of at least A from either limit.
    #[test]
    fn fitting_a_joint_range() {
        let d = JointReference::default();
        assert_eq!(JointReference::fitting(None, 0.0), d);
        assert_eq!(JointReference::fitting(Some((-2.5, 1.5)), 0.0), d, "a smallest range that holds the defaults");
        assert_eq!(JointReference::fitting(Some((-1.0, 3.0)), 0.0), d, "another");
        assert_eq!(JointReference::fitting(Some((-3.0, 3.0)), 0.0), d);
        assert_eq!(JointReference::fitting(None, 0.25), JointReference { offset: 0.25, step: 1.25, ..d });
        // qpos0 inside with the margin: kept as the centre; the step shrinks to a quarter of the range.
        let r = JointReference::fitting(Some((-1.0, 1.2)), 0.0);
        assert!(r == JointReference { step: r.step, ..d } && (r.step - 0.55).abs() < 1e-15, "{r:?}");
        // Room for the sine but not for the step's margin: the middle.
        assert_eq!(JointReference::fitting(Some((-3.0, 3.0)), 2.0), JointReference { offset: 0.0, ..d });
        // The Kinova Jaco's joint_2: qpos0 = 0 lies below the range, so the sine swings about its middle.
        let (lo, hi) = (0.820305, 5.462881);
        assert_eq!(
            JointReference::fitting(Some((lo, hi)), 0.0),
            JointReference { offset: 0.5 * (lo + hi), step: 0.5 * (lo + hi) + 1.0, ..d }
        );
        // rest inside the range but too close to a limit for the swing's margin: the middle.
        assert_eq!(JointReference::fitting(Some((-0.8, 3.0)), 0.0).offset, 1.1);
        // A narrow range: A = w/4 about the middle.
        let r = JointReference::fitting(Some((0.1, 0.5)), 0.0);
        assert!(
            (r.amplitude - 0.1).abs() < 1e-15 && (r.offset - 0.3).abs() < 1e-15 && (r.step - 0.4).abs() < 1e-15,
            "{r:?}"
        );
        // Every case: the reference stays inside with a margin of A.
        for (lo, hi) in [(-3.0, 3.0), (0.82, 5.46), (0.1, 0.5), (-0.8, 3.0), (2.0, 2.0), (-10.0, -9.0)] {
            for rest in [-20.0, -9.5, -1.0, 0.0, 0.3, 2.0, 5.0] {
                let r = JointReference::fitting(Some((lo, hi)), rest);
                let a = r.amplitude;
                assert!(
                    r.offset - 2.0 * a >= lo - 1e-12 && r.offset + 2.0 * a <= hi + 1e-12,
                    "{lo} {hi} {rest}: {r:?}"
                );
                assert!(r.step >= lo && r.step <= hi - a + 1e-12, "{lo} {hi} {rest}: {r:?}");
            }
        }
    }

    /// TOML: omitted fields take the defaults, unknown keys are refused.
    #[test]
    fn toml_with_defaults() {
        let r: ArmReference = toml::from_str("kind = \"step\"\njoints = [{ step = 0.25 }, {}]").unwrap();
        assert_eq!(r.kind, Reference::Step);
        assert_eq!(r.joints, [JointReference { step: 0.25, ..JointReference::default() }, JointReference::default()]);
        assert!(toml::from_str::<ArmReference>("kind = \"sine\"\njoints = [{ frequency = 1.0 }]").is_err());
    }
}
