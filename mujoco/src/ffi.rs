//! The few MuJoCo C calls mujoco-rs 7 leaves unsafe or unwrapped, and every call that steps or resets a
//! model, through the fatal-error guard of `src/guard.c`: the only `unsafe` of this crate (the FMI exports
//! are `fmu_glue`'s).
//!
//! **Fatal errors.** MuJoCo's `mju_error` (an arena that overflows in a step, an invalid state signature,
//! ...) ends the process with MuJoCo's default handler, and with it the host that loaded the FMU. The guarded
//! calls below ([`step`], [`forward`], [`inverse_skip`], [`reset_data`], [`set_state`]) return a
//! [`FatalError`] with MuJoCo's text instead. After one the `mjData` is half-way through a computation
//! (its arena stack still marked): the caller must treat it as invalid until [`reset_data`] succeeds.
//! Not guarded, because they cannot reach `mju_error`: `mj_loadXML` (MuJoCo's compiler installs its own
//! handler and returns the error text), `mj_makeData` (only on a failed allocation of an arena the compiler
//! allocated already for the same model), `mj_getState`/`mj_stateSize` (only for an unknown signature; the
//! FMU's is a constant), `mju_warningText` and `mj_versionString`.

use std::ffi::{c_char, c_int, CStr};

use mujoco_rs::mujoco_c::{mjData, mjModel, mjtState};
use mujoco_rs::prelude::{MjData, MjModel, MjtStage};

/// The data of one compiled model, as the FMU's plant and nominal model hold it: owning its model, so
/// that the plant can set `opt.timestep` for a step shorter than the timestep.
pub type Data = MjData<Box<MjModel>>;

/// Room for MuJoCo's message (its subject is at most 1024 bytes, plus a body).
const MESSAGE_LEN: usize = 2048;

/// The functions of `src/guard.c`: each returns 0 when the MuJoCo call returned and 1 when MuJoCo raised a
/// fatal error, whose text it wrote NUL-terminated into `message` (at most `length` bytes).
mod guard {
    use super::*;

    unsafe extern "C" {
        pub fn fosmc_mj_step(m: *const mjModel, d: *mut mjData, message: *mut c_char, length: usize) -> c_int;
        pub fn fosmc_mj_forward(m: *const mjModel, d: *mut mjData, message: *mut c_char, length: usize) -> c_int;
        pub fn fosmc_mj_inverseSkip(
            m: *const mjModel,
            d: *mut mjData,
            skipstage: c_int,
            skipsensor: c_int,
            message: *mut c_char,
            length: usize,
        ) -> c_int;
        pub fn fosmc_mj_resetData(m: *const mjModel, d: *mut mjData, message: *mut c_char, length: usize) -> c_int;
        pub fn fosmc_mj_setState(
            m: *const mjModel,
            d: *mut mjData,
            state: *const f64,
            sig: c_int,
            message: *mut c_char,
            length: usize,
        ) -> c_int;
        pub fn fosmc_mj_log_message_layout(out: *mut usize);
    }
}

/// A fatal MuJoCo error caught by the guard: the MuJoCo function called and MuJoCo's text.
#[derive(Debug, Clone, PartialEq)]
pub struct FatalError {
    pub function: &'static str,
    pub message: String,
}

impl std::fmt::Display for FatalError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "MuJoCo raised a fatal error in {}: {}", self.function, self.message)
    }
}

impl std::error::Error for FatalError {}

/// A state [`set_state`] refuses, or MuJoCo's fatal error setting it.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum SetStateError {
    /// Not `mj_stateSize(spec)` numbers.
    #[error("the state has {given} numbers, mj_stateSize of this model and signature {spec:#x} is {expected}")]
    Size { given: usize, spec: u32, expected: usize },
    /// A history buffer's cursor that is not an index into it.
    #[error("the history buffer of {kind} {id} has the cursor {cursor}: expected an integer in 0..={last}")]
    Cursor { kind: &'static str, id: usize, cursor: f64, last: i32 },
    #[error(transparent)]
    Fatal(#[from] FatalError),
}

/// `src/guard.c` built for another MuJoCo ([`check_guard_layout`]): `mjLogMessage`'s size and the offsets
/// of its subject, func and timestamp as the guard and as mujoco-rs's bindings see them.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[error(
    "the fatal-error guard was built for another MuJoCo: mjLogMessage (size, subject, func, timestamp) is {guard:?} in \
     src/guard.c, {bindings:?} in mujoco-rs's bindings"
)]
pub struct GuardLayoutError {
    pub guard: [usize; 4],
    pub bindings: [usize; 4],
}

/// Run one guarded call of `src/guard.c` with a message buffer; `call` gets the buffer and its length.
fn guarded(function: &'static str, call: impl FnOnce(*mut c_char, usize) -> c_int) -> Result<(), FatalError> {
    let mut message = [0 as c_char; MESSAGE_LEN];
    if call(message.as_mut_ptr(), message.len()) == 0 {
        return Ok(());
    }
    // The guard writes a NUL-terminated text (snprintf); the last byte is NUL whatever it wrote.
    message[MESSAGE_LEN - 1] = 0;
    // SAFETY: `message` is NUL-terminated (above) and lives until the copy is made.
    let text = unsafe { CStr::from_ptr(message.as_ptr()) }.to_string_lossy().trim_end().to_string();
    Err(FatalError { function, message: if text.is_empty() { "(no message)".to_string() } else { text } })
}

/// The model and data pointers of `data` for a guarded call.
fn pointers(data: &mut Data) -> (*const mjModel, *mut mjData) {
    let m: *const mjModel = data.model().ffi();
    // SAFETY: the pointer is only handed to MuJoCo's own functions, which keep mjData's invariants (the
    // ones mujoco-rs relies on: its sizes and buffers are the model's and are not reallocated).
    let d: *mut mjData = unsafe { data.ffi_mut() };
    (m, d)
}

/// `mj_step`, guarded.
pub fn step(data: &mut Data) -> Result<(), FatalError> {
    let (m, d) = pointers(data);
    // SAFETY: `m` and `d` are a valid model and its own data, exclusively borrowed for the call; the
    // buffer is valid for `length` bytes.
    guarded("mj_step", |message, length| unsafe { guard::fosmc_mj_step(m, d, message, length) })
}

/// `mj_forward`, guarded.
pub fn forward(data: &mut Data) -> Result<(), FatalError> {
    let (m, d) = pointers(data);
    // SAFETY: as in `step`.
    guarded("mj_forward", |message, length| unsafe { guard::fosmc_mj_forward(m, d, message, length) })
}

/// `mj_inverseSkip(skip_stage, skip_sensor)`, guarded.
pub fn inverse_skip(data: &mut Data, skip_stage: MjtStage, skip_sensor: bool) -> Result<(), FatalError> {
    let (m, d) = pointers(data);
    // SAFETY: as in `step`; the stage is a valid mjtStage.
    guarded("mj_inverse", |message, length| unsafe {
        guard::fosmc_mj_inverseSkip(m, d, skip_stage as c_int, skip_sensor as c_int, message, length)
    })
}

/// `mj_resetData`, guarded: also what makes a data valid again after a [`FatalError`] (it empties the
/// arena stack a fatal error left marked).
pub fn reset_data(data: &mut Data) -> Result<(), FatalError> {
    let (m, d) = pointers(data);
    // SAFETY: as in `step`.
    guarded("mj_resetData", |message, length| unsafe { guard::fosmc_mj_resetData(m, d, message, length) })
}

/// `mj_setState(state, spec)`, guarded, after the checks that keep it memory-safe: `state` has exactly
/// `mj_stateSize(spec)` numbers (MuJoCo reads that many), and every history buffer's cursor in it is an
/// index into its buffer (MuJoCo indexes the buffer with it in the next step). A refusal changes nothing.
pub fn set_state(data: &mut Data, state: &[f64], spec: u32) -> Result<(), SetStateError> {
    let model = data.model();
    let expected = model.state_size(spec);
    if state.len() != expected {
        return Err(SetStateError::Size { given: state.len(), spec, expected });
    }
    if spec & mjtState::mjSTATE_HISTORY as u32 != 0 {
        // The state's parts are in the order of their bits: the history follows those of the lower bits.
        let start = model.state_size(spec & (mjtState::mjSTATE_HISTORY as u32 - 1));
        let history = &state[start..start + model.ffi().nhistory as usize];
        let buffers = [
            ("actuator", model.actuator_history(), model.actuator_historyadr()),
            ("sensor", model.sensor_history(), model.sensor_historyadr()),
        ];
        for (kind, samples, addresses) in buffers {
            for (id, (sample, &address)) in samples.iter().zip(addresses).enumerate() {
                let n = sample[0];
                if n <= 0 || address < 0 {
                    continue;
                }
                let cursor = history.get(address as usize + 1).copied().unwrap_or(f64::NAN);
                if !(cursor.fract() == 0.0 && cursor >= 0.0 && cursor <= f64::from(n - 1)) {
                    return Err(SetStateError::Cursor { kind, id, cursor, last: n - 1 });
                }
            }
        }
    }
    let (m, d) = pointers(data);
    // SAFETY: as in `step`; `state` holds mj_stateSize(spec) numbers (checked above) and `spec` is a
    // signature mj_stateSize accepted (mujoco-rs asserts it has no unknown bit).
    guarded("mj_setState", |message, length| unsafe {
        guard::fosmc_mj_setState(m, d, state.as_ptr(), spec as c_int, message, length)
    })
    .map_err(SetStateError::from)
}

/// Whether `src/guard.c` declares `mjLogMessage` as the MuJoCo that mujoco-rs binds does: the guard reads
/// the message MuJoCo hands it, so a different layout (another MuJoCo version) must stop the FMU before
/// any guarded call. Checked once per process, at the first model load.
pub fn check_guard_layout() -> Result<(), GuardLayoutError> {
    static LAYOUT: std::sync::OnceLock<[usize; 4]> = std::sync::OnceLock::new();
    let c = *LAYOUT.get_or_init(|| {
        let mut out = [0usize; 4];
        // SAFETY: the function writes exactly four size_t into the array.
        unsafe { guard::fosmc_mj_log_message_layout(out.as_mut_ptr()) };
        out
    });
    let pointer = std::mem::size_of::<*const c_char>();
    // level, topic (ints), subject[1024], then body, func, file (pointers), line (int), timestamp (bool).
    let rust =
        [std::mem::size_of::<mujoco_rs::mujoco_c::mjLogMessage>(), 8, 8 + 1024 + pointer, 8 + 1024 + 3 * pointer + 4];
    if c == rust {
        Ok(())
    } else {
        Err(GuardLayoutError { guard: c, bindings: rust })
    }
}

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

/// Switch servo actuator `id` of a compiled `model` off for torque control: a motor on the same gear
/// (fixed gain 1, no bias, its ctrlrange, a setpoint range, no longer applied), its forcerange kept. Only
/// for a stateless actuator (no activation dynamics): `None` is returned, and nothing changed, otherwise
/// or for an id out of range.
pub fn make_motor(model: &mut MjModel, id: usize) -> Option<()> {
    if id >= model.actuator_biastype().len()
        || model.actuator_actadr()[id] >= 0
        || model.actuator_dyntype()[id] != mujoco_rs::mujoco_c::mjtDyn::mjDYN_NONE
    {
        return None;
    }
    // SAFETY: `id` < nu (checked above), so every write below is inside the model's own arrays of nu
    // entries (mjNGAIN and mjNBIAS per actuator for the parameters); the values written are valid enum
    // values and plain numbers, and a stateless actuator with a fixed gain and no bias is one MuJoCo's
    // compiler makes for <motor> itself.
    unsafe {
        let m = model.ffi_mut();
        *m.actuator_gaintype.add(id) = mujoco_rs::mujoco_c::mjtGain::mjGAIN_FIXED as i32;
        *m.actuator_biastype.add(id) = mujoco_rs::mujoco_c::mjtBias::mjBIAS_NONE as i32;
        let gain = m.actuator_gainprm.add(id * mujoco_rs::mujoco_c::mjNGAIN as usize);
        let bias = m.actuator_biasprm.add(id * mujoco_rs::mujoco_c::mjNBIAS as usize);
        for k in 0..mujoco_rs::mujoco_c::mjNGAIN as usize {
            *gain.add(k) = if k == 0 { 1.0 } else { 0.0 };
        }
        for k in 0..mujoco_rs::mujoco_c::mjNBIAS as usize {
            *bias.add(k) = 0.0;
        }
        *m.actuator_ctrllimited.add(id) = false;
    }
    Some(())
}

/// The names and `qpos` of the compiled `model`'s keyframes (`<keyframe><key .../>`), in MuJoCo's order.
pub fn keyframes(model: &MjModel) -> Vec<(String, Vec<f64>)> {
    let m = model.ffi();
    let (nkey, nq) = (m.nkey.max(0) as usize, m.nq.max(0) as usize);
    (0..nkey)
        .map(|k| {
            let name = model.id_to_name(mujoco_rs::prelude::MjtObjBase::mjOBJ_KEY, k).unwrap_or("").to_string();
            // SAFETY: `key_qpos` holds nkey × nq numbers (mjModel's layout) and k < nkey, so the nq values
            // read from k·nq are inside it; the model is borrowed for the whole read.
            let qpos = unsafe { std::slice::from_raw_parts(m.key_qpos.add(k * nq), nq) }.to_vec();
            (name, qpos)
        })
        .collect()
}

/// Make `qpos` the compiled `model`'s default pose `qpos0` (what `mj_resetData` starts from); `None`, and
/// nothing changed, when `qpos` does not have nq values.
pub fn set_qpos0(model: &mut MjModel, qpos: &[f64]) -> Option<()> {
    if qpos.len() != model.ffi().nq.max(0) as usize {
        return None;
    }
    // SAFETY: `qpos0` holds nq numbers (checked above: qpos.len() == nq) and the model is borrowed
    // mutably, so nothing reads it while it is written; plain numbers, no invariant of MuJoCo's to keep
    // beyond their count (the compiler's constants computed at qpos0 are left as compiled).
    unsafe {
        let m = model.ffi_mut();
        std::ptr::copy_nonoverlapping(qpos.as_ptr(), m.qpos0, qpos.len());
    }
    Some(())
}
