//! The reference plant: the two-link arm of the paper's eqs. (1) and (35), its disturbance, and the
//! fixed-step RK4 integrator with zero-order-hold inputs (SPEC §1).

mod arm;
mod disturbance;
mod integrator;
mod parameters;

pub use arm::{TwoLinkArm, TwoLinkState};
pub use disturbance::{Disturbance, JointDisturbance};
pub use integrator::{rk4_step, ContinuousSystem};
pub use parameters::TwoLinkParameters;
