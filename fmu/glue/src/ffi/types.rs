//! The C types of the FMI 2.0 API (`fmi2TypesPlatform.h`, `fmi2FunctionTypes.h`), spelled in Rust.
//!
//! Only what the exported functions need; the layouts follow the standard headers (default types
//! platform: `fmi2Real = double`, `fmi2Integer = fmi2Boolean = int`, `fmi2ValueReference = unsigned int`).

use std::ffi::{c_char, c_int, c_uint, c_void};

/// `fmi2Component`: the instance handle this FMU hands out.
pub type Fmi2Component = *mut c_void;
/// `fmi2ComponentEnvironment`: the importer's pointer, passed back to its logger.
pub type Fmi2ComponentEnvironment = *mut c_void;
/// `fmi2FMUstate`: a saved state handle.
pub type Fmi2FmuState = *mut c_void;
/// `fmi2ValueReference`.
pub type Fmi2ValueReference = c_uint;
/// `fmi2Real`.
pub type Fmi2Real = f64;
/// `fmi2Integer`.
pub type Fmi2Integer = c_int;
/// `fmi2Boolean` (0 = false, anything else = true).
pub type Fmi2Boolean = c_int;
/// `fmi2String`.
pub type Fmi2String = *const c_char;
/// `fmi2Byte`.
pub type Fmi2Byte = c_char;

/// `fmi2True`.
pub const FMI2_TRUE: Fmi2Boolean = 1;
/// `fmi2False`.
pub const FMI2_FALSE: Fmi2Boolean = 0;

/// `fmi2Type`: the interface asked for at instantiation.
pub const FMI2_MODEL_EXCHANGE: c_int = 0;
/// `fmi2CoSimulation`.
pub const FMI2_CO_SIMULATION: c_int = 1;

/// `fmi2StatusKind` values.
pub const FMI2_DO_STEP_STATUS: c_int = 0;
/// `fmi2PendingStatus`.
pub const FMI2_PENDING_STATUS: c_int = 1;
/// `fmi2LastSuccessfulTime`.
pub const FMI2_LAST_SUCCESSFUL_TIME: c_int = 2;
/// `fmi2Terminated`.
pub const FMI2_TERMINATED: c_int = 3;

/// `fmi2Status`, returned by almost every function.
#[repr(C)]
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord)]
pub enum Fmi2Status {
    /// `fmi2OK`.
    Ok = 0,
    /// `fmi2Warning`.
    Warning = 1,
    /// `fmi2Discard`.
    Discard = 2,
    /// `fmi2Error`.
    Error = 3,
    /// `fmi2Fatal`.
    Fatal = 4,
    /// `fmi2Pending` (never returned: this FMU steps synchronously).
    Pending = 5,
}

impl Fmi2Status {
    /// The name the standard gives it (`fmi2OK`, ...).
    pub fn name(self) -> &'static str {
        match self {
            Fmi2Status::Ok => "fmi2OK",
            Fmi2Status::Warning => "fmi2Warning",
            Fmi2Status::Discard => "fmi2Discard",
            Fmi2Status::Error => "fmi2Error",
            Fmi2Status::Fatal => "fmi2Fatal",
            Fmi2Status::Pending => "fmi2Pending",
        }
    }
}

/// `fmi2CallbackLogger`: `void logger(env, instanceName, status, category, message, ...)`, a printf-style
/// variadic function. This FMU always passes `"%s"` as the format and the text as its one argument, so a
/// `%` in a message cannot be misread.
pub type Fmi2CallbackLogger =
    Option<unsafe extern "C" fn(Fmi2ComponentEnvironment, Fmi2String, Fmi2Status, Fmi2String, Fmi2String, ...)>;
/// `fmi2CallbackAllocateMemory` (never called: `canNotUseMemoryManagementFunctions="true"`).
pub type Fmi2CallbackAllocateMemory = Option<unsafe extern "C" fn(usize, usize) -> *mut c_void>;
/// `fmi2CallbackFreeMemory` (never called).
pub type Fmi2CallbackFreeMemory = Option<unsafe extern "C" fn(*mut c_void)>;
/// `fmi2StepFinished` (never called: no asynchronous steps).
pub type Fmi2StepFinished = Option<unsafe extern "C" fn(Fmi2ComponentEnvironment, Fmi2Status)>;

/// `fmi2CallbackFunctions`: what the importer passes to `fmi2Instantiate`.
#[repr(C)]
#[derive(Debug, Clone, Copy)]
pub struct Fmi2CallbackFunctions {
    /// Message sink; may be NULL (then messages are dropped, errors go to stderr).
    pub logger: Fmi2CallbackLogger,
    /// Unused.
    pub allocate_memory: Fmi2CallbackAllocateMemory,
    /// Unused.
    pub free_memory: Fmi2CallbackFreeMemory,
    /// Unused.
    pub step_finished: Fmi2StepFinished,
    /// Passed back to `logger`.
    pub component_environment: Fmi2ComponentEnvironment,
}
