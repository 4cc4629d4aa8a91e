//! `fosmc_mujoco.fmu`: an FMI 2.0 Co-Simulation FMU whose physics is MuJoCo's `mj_step` on an MJCF model
//! carried inside the FMU (`resources/model.xml`).
mod ffi;
pub mod layout;
pub mod plant;
