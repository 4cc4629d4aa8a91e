//! # fosmc-mujoco-fmu — the MuJoCo FMUs of any MJCF arm, as models on the shared FMI glue
//!
//! `fosmc_mujoco.fmu` carries an MJCF model (`resources/model.xml` and the files it names), MuJoCo itself
//! (`binaries/linux64/libmujoco.so.3.17.0`, found through the run path `$ORIGIN`) and the FMUs' shared
//! library (`cdylib/`, crate fosmc-mujoco-fmu-cdylib), which steps the model with `mj_step` behind the
//! shared FMI glue (`fmu-glue`). MuJoCo itself (loading, the simulation, the MJCF arm, the nominal model)
//! is the `fosmc-mujoco` crate's; this crate puts the FMUs' variable tables on it:
//!
//! - [`model`]: the plant FMU (`fosmc_mujoco`), a [`fmu_glue::Model`] with the variable table built from
//!   the MJCF's [`fosmc_mujoco::layout`];
//! - [`controller_model`]: the controller FMU of an MJCF arm (`fosmc_arm_controller`), served by the same
//!   library (`fmi2Instantiate` picks the model by its GUID);
//! - [`assets`] and [`package`]: the files an MJCF names, and the archives.
//!
//! The semantics for users are in `src/overview.md` (the FMU's `documentation/README.md` and the
//! repository README's MuJoCo FMU section).

pub mod assets;
pub mod controller_model;
pub mod model;
pub mod package;

pub use controller_model::ArmControllerModel;
pub use model::MujocoModel;

pub use fosmc_mujoco::mujoco_version;
