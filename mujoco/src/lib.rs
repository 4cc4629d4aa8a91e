//! # fosmc-mujoco — MuJoCo for the fosmc controllers, from any MJCF arm
//!
//! What the FMUs (`fmu/mujoco`) and the native experiment (`report/arm`) share of MuJoCo; nothing here
//! knows FMI, files of a report or plotting:
//!
//! - [`ffi`]: the few MuJoCo C calls mujoco-rs leaves unsafe, and every call that steps or resets a model,
//!   through the fatal-error guard of `src/guard.c` (the crate's only `unsafe`);
//! - [`plant::load_model`]: an MJCF compiled by MuJoCo's own loader;
//! - [`keyframe`]: the arm's rest pose from the MJCF's keyframe, and the default reference about it,
//!   its swing kept out of the scene;
//! - [`layout`]: what a compiled model exposes (actuators, hinge and slide joints, sensors, named by
//!   rule) or why it is refused;
//! - [`plant`]: the simulation (inputs held, trial restarts, warnings, `mj_getState`/`mj_setState`);
//! - [`arm`] and [`nominal`]: an MJCF arm for the n-joint controller — its joints or why it cannot be
//!   controlled, MuJoCo's inverse dynamics as the controller's nominal model, the plant as an `ArmPlant`;
//! - [`experiment`]: the six methods on an MJCF arm natively, and their metrics (the `arm-experiment`
//!   command of `report/arm` writes their report).

pub mod arm;
pub mod error;
pub mod experiment;
pub mod ffi;
pub mod keyframe;
pub mod layout;
pub mod nominal;
pub mod plant;

pub use error::MujocoError;
pub use ffi::mujoco_version;
