//! The C types of the FMI 3.0 API (`fmi3PlatformTypes.h`, `fmi3FunctionTypes.h`), spelled in Rust: only
//! where they differ from FMI 2.0's ([`crate::ffi::types`]).

use std::ffi::{c_char, c_void};

use crate::ffi::types::Fmi2Status;

/// `fmi3Instance`: the instance handle this FMU hands out (the same handle as an `fmi2Component`).
pub type Fmi3Instance = *mut c_void;
/// `fmi3InstanceEnvironment`: the importer's pointer, passed back to its logger.
pub type Fmi3InstanceEnvironment = *mut c_void;
/// `fmi3FMUState`.
pub type Fmi3FmuState = *mut c_void;
/// `fmi3ValueReference`.
pub type Fmi3ValueReference = u32;
/// `fmi3Float32`.
pub type Fmi3Float32 = f32;
/// `fmi3Float64`.
pub type Fmi3Float64 = f64;
/// `fmi3Int32`.
pub type Fmi3Int32 = i32;
/// `fmi3Boolean`, C's `bool`: one byte. Read as a byte, not as Rust's `bool`, so that a host's byte other
/// than 0 or 1 is "true" rather than undefined behaviour (0 = false, anything else = true).
pub type Fmi3Boolean = u8;
/// `fmi3String`.
pub type Fmi3String = *const c_char;
/// `fmi3Byte`.
pub type Fmi3Byte = u8;
/// `fmi3Binary`.
pub type Fmi3Binary = *const Fmi3Byte;
/// `fmi3Clock` (C's `bool`, read as a byte as [`Fmi3Boolean`]).
pub type Fmi3Clock = u8;

/// `fmi3True`.
pub const FMI3_TRUE: Fmi3Boolean = 1;
/// `fmi3False`.
pub const FMI3_FALSE: Fmi3Boolean = 0;

/// `fmi3Status`: FMI 2.0's first five values, in the same order (`fmi3OK` = 0 … `fmi3Fatal` = 4).
#[repr(C)]
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord)]
pub enum Fmi3Status {
    /// `fmi3OK`.
    Ok = 0,
    /// `fmi3Warning`.
    Warning = 1,
    /// `fmi3Discard`.
    Discard = 2,
    /// `fmi3Error`.
    Error = 3,
    /// `fmi3Fatal`.
    Fatal = 4,
}

impl From<Fmi2Status> for Fmi3Status {
    /// The same number; `fmi2Pending` (never returned by this FMU, and absent from FMI 3.0) is an error.
    #[inline]
    fn from(s: Fmi2Status) -> Self {
        match s {
            Fmi2Status::Ok => Fmi3Status::Ok,
            Fmi2Status::Warning => Fmi3Status::Warning,
            Fmi2Status::Discard => Fmi3Status::Discard,
            Fmi2Status::Error | Fmi2Status::Pending => Fmi3Status::Error,
            Fmi2Status::Fatal => Fmi3Status::Fatal,
        }
    }
}

/// `fmi3DependencyKind` (the functions that would return it are not provided).
pub type Fmi3DependencyKind = std::ffi::c_int;
/// `fmi3IntervalQualifier` (no clocks).
pub type Fmi3IntervalQualifier = std::ffi::c_int;

/// `fmi3LogMessageCallback`: `void logMessage(instanceEnvironment, status, category, message)`, not
/// variadic (unlike FMI 2.0's logger), without the instance name.
pub type Fmi3LogMessageCallback =
    Option<unsafe extern "C" fn(Fmi3InstanceEnvironment, Fmi3Status, Fmi3String, Fmi3String)>;

/// `fmi3IntermediateUpdateCallback` (never called: `providesIntermediateUpdate="false"`).
pub type Fmi3IntermediateUpdateCallback = Option<
    unsafe extern "C" fn(
        Fmi3InstanceEnvironment,
        Fmi3Float64,
        Fmi3Boolean,
        Fmi3Boolean,
        Fmi3Boolean,
        Fmi3Boolean,
        *mut Fmi3Boolean,
        *mut Fmi3Float64,
    ),
>;
/// `fmi3ClockUpdateCallback` (Scheduled Execution, not provided).
pub type Fmi3ClockUpdateCallback = Option<unsafe extern "C" fn(Fmi3InstanceEnvironment)>;
/// `fmi3LockPreemptionCallback` and `fmi3UnlockPreemptionCallback` (Scheduled Execution, not provided).
pub type Fmi3PreemptionCallback = Option<unsafe extern "C" fn()>;
