//! # fosmc-fmu — the controller and the plant of `fosmc` as FMI 2.0 Co-Simulation FMUs
//!
//! One shared library serves two FMUs (SPEC §5): `fosmc_controller` ([`controller_model`], wrapping
//! [`fosmc::Controller`]) and `fosmc_plant` ([`plant_model`], wrapping [`fosmc::TwoLinkArm`]). The
//! binary is copied into each archive under its model identifier; `fmi2Instantiate` picks the model by
//! the GUID the host passes.
//!
//! Layers, from the C side in:
//! - [`ffi`]: the standard unprefixed `fmi2*` symbols, pointer checks and `catch_unwind` (the crate's
//!   `unsafe` code lives there);
//! - [`state_machine`] and [`instance`]: one shared FMI 2.0 state machine guarding every call, get/set
//!   through the variable table, FMU state save/restore/serialise;
//! - [`model`], [`controller_model`], [`plant_model`]: the adapters to the library and their
//!   [`variables`] tables, which also generate [`description`] (`modelDescription.xml`, GUID) and
//!   [`docs`] (the README section);
//! - [`package`]: the `.fmu` archives (`cargo run --release -p fosmc-fmu --bin package-fmus`).

pub mod component;
pub mod controller_model;
pub mod description;
pub mod docs;
pub mod ffi;
pub mod instance;
pub mod logging;
pub mod model;
pub mod package;
pub mod plant_model;
pub mod state_machine;
pub mod variables;

pub use controller_model::ControllerModel;
pub use model::Model;
pub use plant_model::PlantModel;
