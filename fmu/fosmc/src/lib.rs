//! # fosmc-fmu — the controller and the plant of `fosmc` as FMI 2.0 Co-Simulation FMUs
//!
//! One shared library serves two FMUs (SPEC §5): `fosmc_controller` ([`controller_model`], wrapping
//! [`fosmc::Controller`]) and `fosmc_plant` ([`plant_model`], wrapping [`fosmc::TwoLinkArm`]). The binary
//! is copied into each archive under its model identifier; `fmi2Instantiate` picks the model by the GUID
//! the host passes.
//!
//! This crate holds only the two models' equations and variable tables ([`fmu_glue::Model`]); the FMI
//! state machine, guards, logging, XML, documentation and packaging are the shared `fmu-glue` crate's.
//! [`docs`] writes the README section and the archives' documentation text, [`package`] the archives.

pub mod controller_model;
pub mod docs;
pub mod package;
pub mod plant_model;

pub use controller_model::ControllerModel;
pub use plant_model::PlantModel;

fmu_glue::export_fmi2!(ControllerModel, PlantModel);

pub use fmu_vocabulary::rename_fields;
