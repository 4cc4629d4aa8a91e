//! The few MuJoCo C calls mujoco-rs 7 leaves unsafe or unwrapped: the only `unsafe` of this crate (the
//! FMI exports are `fmu_glue`'s).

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

/// Stop MuJoCo's default handler from appending warnings to `MUJOCO_LOG.TXT` in the host's working
/// directory (the FMU reports them to the host's logger instead). Console output is left as it is, since
/// the process may use MuJoCo for itself too. Once per process, at the first model load.
pub fn no_log_file() {
    static ONCE: std::sync::Once = std::sync::Once::new();
    ONCE.call_once(|| {
        let config = mujoco_rs::prelude::log_config().with_logto_file(false);
        // SAFETY: mju_setLogConfig writes MuJoCo's global configuration; it runs once, before this FMU
        // calls into MuJoCo, from the thread that loads the first model.
        unsafe { mujoco_rs::prelude::set_log_config(config) };
    });
}
