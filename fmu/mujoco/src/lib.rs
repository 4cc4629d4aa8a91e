//! # fosmc-mujoco-fmu — MuJoCo as an FMI 2.0 Co-Simulation FMU, from any MJCF arm
//!
//! `fosmc_mujoco.fmu` carries an MJCF model (`resources/model.xml` and the files it names), MuJoCo itself
//! (`binaries/linux64/libmujoco.so.3.17.0`, found through the run path `$ORIGIN`) and this crate's
//! library, which steps the model with `mj_step` behind the shared FMI glue (`fmu-glue`).
//!
//! - [`layout`]: what the FMU exposes of a compiled model (names by rule) or why it refuses it;
//! - [`plant`]: the simulation (inputs held, trial restarts, warnings, `mj_getState`/`mj_setState`);
//! - [`model`]: the [`fmu_glue::Model`] with the variable table built from the layout;
//! - [`assets`] and [`package`]: the files an MJCF names, and the archive;
//! - [`arm`] and [`nominal`]: an MJCF arm for the n-joint controller — its joints or why it cannot be
//!   controlled, MuJoCo's inverse dynamics as the controller's nominal model, the plant as an `ArmPlant`;
//! - [`experiment`]: the six methods on an MJCF arm natively, and their metrics.csv and tables.md (the
//!   `arm-experiment` command of `arm/` writes them, with the figures);
//! - [`controller_model`]: the controller FMU of an MJCF arm (`fosmc_arm_controller`), served by the same
//!   library (`fmi2Instantiate` picks the model by its GUID).
//!
//! The semantics for users are in `src/overview.md` (the FMU's `documentation/README.md` and the
//! repository README's MuJoCo FMU section).

pub mod arm;
pub mod assets;
pub mod controller_model;
pub mod experiment;
mod ffi;
pub mod layout;
pub mod model;
pub mod nominal;
pub mod package;
pub mod plant;

pub use controller_model::ArmControllerModel;
pub use model::MujocoModel;

pub use ffi::mujoco_version;

fmu_glue::export_fmi2!(MujocoModel, ArmControllerModel);
fmu_glue::export_fmi3!(MujocoModel, ArmControllerModel);
