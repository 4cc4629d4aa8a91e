//! Reference trajectories (SPEC §2): the paper's sine tracking task, the unit step, or one supplied
//! from outside (an FMU input).
//!
//! [`Reference`] and [`ReferenceSample`] are the paper's two-joint references; [`ArmReference`] is the
//! same three kinds for an n-joint arm, with a sine per joint ([`JointReference`]) and one
//! [`JointSetpoint`] per joint and sample.

use serde::{Deserialize, Serialize};

use crate::linalg::Vec2;

/// Desired position, velocity and acceleration at one sample.
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize, Deserialize)]
pub struct ReferenceSample {
    /// q_d \[rad\].
    pub qd: Vec2,
    /// q̇_d [rad/s].
    pub dqd: Vec2,
    /// q̈_d [rad/s²].
    pub ddqd: Vec2,
}

/// Which reference the controller tracks.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum Reference {
    /// q1d = sin 3t, q2d = cos 3t, with analytic derivatives (the paper's task).
    #[default]
    Sine,
    /// qd = [1, 1], q̇d = q̈d = 0 (the paper's Table 3 test).
    Step,
    /// Supplied sample by sample by the caller.
    External,
}

impl Reference {
    /// Every variant, in the FMU enumeration's order.
    pub const ALL: [Reference; 3] = [Reference::Sine, Reference::Step, Reference::External];

    /// Lower-case name as in configs and the FMU.
    pub fn name(self) -> &'static str {
        match self {
            Reference::Sine => "sine",
            Reference::Step => "step",
            Reference::External => "external",
        }
    }

    /// The sample at trial-local time `t`; `None` for [`Reference::External`].
    pub fn at(self, t: f64) -> Option<ReferenceSample> {
        match self {
            Reference::Sine => {
                let (s, c) = (3.0 * t).sin_cos();
                Some(ReferenceSample { qd: [s, c], dqd: [3.0 * c, -3.0 * s], ddqd: [-9.0 * s, -9.0 * c] })
            }
            Reference::Step => Some(ReferenceSample { qd: [1.0, 1.0], dqd: [0.0; 2], ddqd: [0.0; 2] }),
            Reference::External => None,
        }
    }
}

mod arm;

pub use arm::{ArmReference, JointReference, JointSetpoint};
