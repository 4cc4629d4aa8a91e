//! # fosmc-fmu-cdylib — the shared library of the two-link FMUs
//!
//! The standard `fmi2*` and `fmi3*` functions of `fosmc_controller` ([`fosmc_fmu::ControllerModel`]) and
//! `fosmc_plant` ([`fosmc_fmu::PlantModel`]): one library serves both (SPEC §5), and `fmi2Instantiate`
//! picks the model by the GUID the host passes. The packager copies it into each FMU's `binaries/` under
//! the model's identifier. Only this crate exports the symbols, so any other crate (the MuJoCo FMUs, the
//! SSP packager) may link the models.

fmu_glue::export_fmi2!(fosmc_fmu::ControllerModel, fosmc_fmu::PlantModel);
fmu_glue::export_fmi3!(fosmc_fmu::ControllerModel, fosmc_fmu::PlantModel);
