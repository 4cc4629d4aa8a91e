//! The few MuJoCo C functions mujoco-rs 7 wraps nowhere (the only `unsafe` of this crate besides the
//! FMI exports of `fmu_glue`).

use std::ffi::CStr;

/// MuJoCo's own text of warning `warning` (an `mjtWarning`) with its `lastinfo` (`mju_warningText`).
pub fn warning_text(warning: usize, info: i32) -> String {
    if warning >= mujoco_rs::mujoco_c::mjtWarning::mjNWARNING as usize {
        return format!("unknown MuJoCo warning {warning} (info {info})");
    }
    // SAFETY: `warning` is a valid mjtWarning (checked above); mju_warningText returns a pointer to a
    // static, NUL-terminated buffer of MuJoCo's, valid until the next call on this thread, copied here.
    let text = unsafe { CStr::from_ptr(mujoco_rs::mujoco_c::mju_warningText(warning as i32, info.max(0) as usize)) };
    text.to_string_lossy().into_owned()
}

/// The version of the MuJoCo library loaded (`mj_versionString`), e.g. `3.17.0`.
pub fn mujoco_version() -> String {
    // SAFETY: mj_versionString takes no arguments and returns a pointer to a static NUL-terminated string.
    let text = unsafe { CStr::from_ptr(mujoco_rs::mujoco_c::mj_versionString()) };
    text.to_string_lossy().into_owned()
}
