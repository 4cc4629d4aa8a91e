//! # fosmc-mujoco-fmu-cdylib — the shared library of the MuJoCo FMUs
//!
//! The standard `fmi2*` and `fmi3*` functions of `fosmc_mujoco` ([`fosmc_mujoco_fmu::MujocoModel`]) and
//! `fosmc_arm_controller` ([`fosmc_mujoco_fmu::ArmControllerModel`]): one library serves both, and
//! `fmi2Instantiate` picks the model by its GUID. The packager copies it into each FMU's `binaries/`
//! under the model's identifier. Only this crate exports the symbols, so any other crate may link the
//! models (and the two-link FMUs' models) together.

fmu_glue::export_fmi2!(fosmc_mujoco_fmu::MujocoModel, fosmc_mujoco_fmu::ArmControllerModel);
fmu_glue::export_fmi3!(fosmc_mujoco_fmu::MujocoModel, fosmc_mujoco_fmu::ArmControllerModel);
