//! # fosmc — fractional-order iterative sliding-mode control with an RBF network, for a two-link arm
//!
//! A reproduction of *Fractional-Order Iterative Sliding Mode Control Based on the Neural Network for
//! Manipulator* and the five methods it is compared against. Every equation, default and tolerance is
//! fixed by the project's SPEC; the modules follow its sections:
//!
//! - [`plant`]: the reference plant [`plant::TwoLinkArm`] (eq. 1, 35), RK4 with zero-order-hold inputs.
//! - [`fractional`]: online fractional operators [`fractional::FractionalDerivative`].
//! - [`rbf`]: the RBF network [`rbf::RbfNetwork`] and its adaptive law (eq. 14).
//! - [`learning`]: [`learning::IterativeLearning`] across trials.
//! - [`controller`]: the six methods, one sample at a time: one law, [`controller::ArmController`], for an
//!   arm of any number of joints over a [`nominal::NominalModel`]; [`controller::TwoLinkController`] is that law
//!   on the paper's two-link arm (design note in [`controller::arm`]).
//! - [`nominal`]: the controller's inverse dynamics `τ = M̂(q) a + b̂(q, q̇)`; [`mod@reference`]: the
//!   two-joint references and [`reference::ArmReference`] for n joints.
//! - [`experiment`]: trials of a controller against a plant, one loop for the two-link arm and any
//!   [`experiment::ArmPlant`]); [`metrics`]: what the paper reports.
//!
//! The library knows nothing of FMI, Python, files or plotting: the workspace's `fosmc-report` crate
//! (`report/`: the `fosmc` command, tables, CSV, figures) and the `fmu/` crates adapt it.
// The inner loops that need `unsafe` (CPU dispatch) are the fosmc-kernels crate.
#![forbid(unsafe_code)]
// Every public item of the library says what it is (rustc's `missing_docs`; `make lint` denies warnings).
#![warn(missing_docs)]

pub mod controller;
pub mod error;
pub mod experiment;
pub mod fractional;
pub mod learning;
pub mod linalg;
pub mod metrics;
pub mod nominal;
pub mod plant;
pub mod rbf;
pub mod reference;

pub use controller::{
    ArmController, ArmControllerConfig, ArmControllerState, ArmOutput, ComputedTorquePd, ComputedTorquePdConfig,
    JointGains, Method, SizedGains, TwoLinkController, TwoLinkControllerConfig, TwoLinkMeasurement, TwoLinkOutput,
};
pub use error::{Error, Result};
pub use experiment::{Experiment, ExperimentConfig, Trial};
pub use fractional::{FractionalConfig, FractionalDerivative, FractionalMethod};
pub use learning::IterativeLearning;
pub use nominal::{NominalModel, Scaled};
pub use plant::{Disturbance, JointDisturbance, TwoLinkArm, TwoLinkParameters, TwoLinkState};
pub use rbf::RbfNetwork;
pub use reference::{ArmReference, JointReference, JointSetpoint, Reference, ReferenceSample};
