//! The FMI 3.0 Co-Simulation functions, named as the standard names them; [`crate::export_fmi3!`] makes
//! them a cdylib's unprefixed `extern "C"` symbols beside the `fmi2*` ones. Each converts its C arguments
//! (what differs from FMI 2.0: one-byte Booleans, `nValues`, `fmi3DoStep`'s out-parameters, a resource
//! path instead of a URI, the logger) and calls the same guarded path as its FMI 2.0 twin
//! ([`crate::ffi::guard`], the instance through [`crate::component::DynInstance`]), most through the
//! shared bodies of [`crate::ffi::exports`] with its own [`Call`]. Every function of `fmi3Functions.h` is
//! here: those of interfaces and features this FMU does not have (Model Exchange, Scheduled Execution,
//! Event Mode, clocks, structural parameters, derivatives) check the instance and return `fmi3Error` with
//! the reason logged, as the capability flags announce.
#![allow(clippy::missing_safety_doc)] // every function: arguments as the FMI 3.0 standard specifies them
#![allow(non_snake_case)] // the FMI names
#![allow(clippy::too_many_arguments)] // the FMI signatures

use std::ffi::c_char;
use std::panic::{catch_unwind, AssertUnwindSafe};
use std::path::PathBuf;

use super::description::INDEPENDENT_VR;
use super::types::*;
use crate::component::{instantiate, DynInstance, Served};
use crate::ffi::exports::{self as two, hand_out, ok, resources_to_use, scalars, warn_ignored, ResourceError};
use crate::ffi::guard::{slice_in, slice_out, string_arg, with_instance};
use crate::ffi::types::{Fmi2Status, Fmi2String};
use crate::instance::{CallResult, FmuError};
use crate::logging::{Category, Logger};
use crate::state_machine::Call;

/// A get or set of a base type no variable of this FMU has (`Float32`, `Int8`, ..., `Binary`, `Clock`):
/// the arguments are checked, then none of the value references can be of that type.
unsafe fn no_variable_of_type<T>(
    instance: Fmi3Instance,
    call: Call,
    vr: *const Fmi3ValueReference,
    nvr: usize,
    values: *const T,
    n_values: usize,
    type_name: &'static str,
) -> Fmi3Status {
    unsafe {
        with_instance(
            instance,
            call,
            || format!("nValueReferences={nvr}"),
            |inst| {
                let vrs = slice_in(vr, nvr, "valueReferences[]")?;
                slice_in(values, n_values, "values[]")?;
                scalars(nvr, n_values)?;
                ok(inst.refuse_type(vrs, type_name))
            },
        )
    }
    .into()
}

/// `"3.0"`.
pub fn fmi3GetVersion() -> *const c_char {
    c"3.0".as_ptr()
}

/// The resources folder `resourcePath` names: an absolute path (FMI 3.0 passes a file path with a trailing
/// separator, not FMI 2.0's URI).
pub fn resource_path(path: &str) -> Result<PathBuf, ResourceError> {
    let folder = PathBuf::from(path);
    if folder.is_absolute() {
        Ok(folder)
    } else {
        Err(ResourceError::RelativePath { path: path.to_string() })
    }
}

/// Create a Co-Simulation instance of whichever `served` model has the instantiation token `token` (the
/// GUID of its variable table, as in FMI 2.0). NULL, with the reason logged, for a NULL or empty instance
/// name, a NULL token or one of no model served, `eventModeUsed` (this FMU has no Event Mode), required
/// intermediate variables (no intermediate update), a resource path that is not absolute when a served
/// model needs its resources (for one that needs none it is a logged warning), or a model that cannot be
/// built from its resources. A NULL resource path and a NULL logger are accepted; the FMU never
/// returns early, so `earlyReturnAllowed` changes nothing.
pub unsafe fn fmi3InstantiateCoSimulation(
    served: &[Served],
    instance_name: Fmi3String,
    instantiation_token: Fmi3String,
    resource_path_arg: Fmi3String,
    _visible: Fmi3Boolean,
    logging_on: Fmi3Boolean,
    event_mode_used: Fmi3Boolean,
    _early_return_allowed: Fmi3Boolean,
    required_intermediate_variables: *const Fmi3ValueReference,
    n_required_intermediate_variables: usize,
    instance_environment: Fmi3InstanceEnvironment,
    log_message: Fmi3LogMessageCallback,
    _intermediate_update: Fmi3IntermediateUpdateCallback,
) -> Fmi3Instance {
    let outcome = catch_unwind(AssertUnwindSafe(|| {
        // SAFETY: the host passes NUL-terminated strings or NULL.
        let (name, token, resources) =
            unsafe { (string_arg(instance_name), string_arg(instantiation_token), string_arg(resource_path_arg)) };
        let logger = Logger::new_fmi3(
            log_message,
            instance_environment,
            name.as_deref().unwrap_or("(NULL)"),
            logging_on != FMI3_FALSE,
        );
        let fail = |message: &str| {
            logger.log(Fmi2Status::Error, Category::Error, &format!("fmi3InstantiateCoSimulation: {message}"));
            logger.flush();
            std::ptr::null_mut()
        };
        if name.as_deref().is_none_or(str::is_empty) {
            return fail("instanceName is NULL or empty");
        }
        let Some(token) = token else { return fail("instantiationToken is NULL") };
        if event_mode_used != FMI3_FALSE {
            return fail("eventModeUsed = true: this FMU has no Event Mode (hasEventMode = false)");
        }
        if n_required_intermediate_variables > 0 {
            let _ = required_intermediate_variables;
            return fail(&format!(
                "{n_required_intermediate_variables} requiredIntermediateVariables: this FMU has no intermediate update \
                 (providesIntermediateUpdate = false)"
            ));
        }
        let (folder, ignored) = match resources_to_use(served, resources.as_deref(), resource_path) {
            Ok(found) => found,
            Err(message) => return fail(&message),
        };
        let instance = instantiate(served, &token, folder.as_deref(), &logger);
        warn_ignored(&instance, &logger, "fmi3InstantiateCoSimulation", ignored);
        hand_out(instance, &logger, &mut || {
            format!(
                "fmi3InstantiateCoSimulation(instanceName={}, instantiationToken={token}, resourcePath={})",
                name.clone().unwrap_or_default(),
                resources.as_deref().unwrap_or("NULL")
            )
        })
    }));
    outcome.unwrap_or_else(|payload| {
        eprintln!(
            "fmu-glue: fmi3InstantiateCoSimulation: internal error (panic): {}",
            crate::ffi::guard::panic_message(payload.as_ref())
        );
        std::ptr::null_mut()
    })
}

/// NULL: this FMU is Co-Simulation only; the reason goes to `log_message` (if given).
fn refuse_interface(
    function: &str,
    instance_name: Fmi3String,
    environment: Fmi3InstanceEnvironment,
    log_message: Fmi3LogMessageCallback,
) -> Fmi3Instance {
    let outcome = catch_unwind(AssertUnwindSafe(|| {
        // SAFETY: the host passes a NUL-terminated string or NULL.
        let name = unsafe { string_arg(instance_name) };
        let logger = Logger::new_fmi3(log_message, environment, name.as_deref().unwrap_or("(NULL)"), false);
        logger.log(
            Fmi2Status::Error,
            Category::Error,
            &format!("{function}: this FMU implements Co-Simulation only (fmi3InstantiateCoSimulation)"),
        );
        logger.flush();
    }));
    if outcome.is_err() {
        eprintln!("fmu-glue: {function}: internal error (panic)");
    }
    std::ptr::null_mut()
}

/// Not provided: NULL (Co-Simulation only).
pub unsafe fn fmi3InstantiateModelExchange(
    instance_name: Fmi3String,
    _instantiation_token: Fmi3String,
    _resource_path: Fmi3String,
    _visible: Fmi3Boolean,
    _logging_on: Fmi3Boolean,
    instance_environment: Fmi3InstanceEnvironment,
    log_message: Fmi3LogMessageCallback,
) -> Fmi3Instance {
    refuse_interface("fmi3InstantiateModelExchange", instance_name, instance_environment, log_message)
}

/// Not provided: NULL (Co-Simulation only).
pub unsafe fn fmi3InstantiateScheduledExecution(
    instance_name: Fmi3String,
    _instantiation_token: Fmi3String,
    _resource_path: Fmi3String,
    _visible: Fmi3Boolean,
    _logging_on: Fmi3Boolean,
    instance_environment: Fmi3InstanceEnvironment,
    log_message: Fmi3LogMessageCallback,
    _clock_update: Fmi3ClockUpdateCallback,
    _lock_preemption: Fmi3PreemptionCallback,
    _unlock_preemption: Fmi3PreemptionCallback,
) -> Fmi3Instance {
    refuse_interface("fmi3InstantiateScheduledExecution", instance_name, instance_environment, log_message)
}

/// Free an instance (NULL is ignored).
pub unsafe fn fmi3FreeInstance(instance: Fmi3Instance) {
    unsafe { two::free_instance(instance, Call::Fmi3FreeInstance) }
}

/// Switch debug logging, for all categories (`nCategories = 0`) or the named ones.
pub unsafe fn fmi3SetDebugLogging(
    instance: Fmi3Instance,
    logging_on: Fmi3Boolean,
    n_categories: usize,
    categories: *const Fmi3String,
) -> Fmi3Status {
    unsafe {
        two::set_debug_logging(instance, Call::Fmi3SetDebugLogging, logging_on != FMI3_FALSE, n_categories, categories)
    }
    .into()
}

/// FMI 2.0's `fmi2SetupExperiment` and `fmi2EnterInitializationMode` in one: the start time and, when
/// defined, the stop time (stepping past it is an error); the tolerance is not used by a fixed-step FMU.
pub unsafe fn fmi3EnterInitializationMode(
    instance: Fmi3Instance,
    tolerance_defined: Fmi3Boolean,
    tolerance: Fmi3Float64,
    start_time: Fmi3Float64,
    stop_time_defined: Fmi3Boolean,
    stop_time: Fmi3Float64,
) -> Fmi3Status {
    let stop = (stop_time_defined != FMI3_FALSE).then_some(stop_time);
    unsafe {
        with_instance(
            instance,
            Call::Fmi3EnterInitializationMode,
            || format!("toleranceDefined={tolerance_defined}, tolerance={tolerance}, startTime={start_time}, stopTimeDefined={stop_time_defined}, stopTime={stop_time}"),
            |inst| {
                inst.setup_experiment(start_time, stop)?;
                ok(inst.enter_initialization_mode())
            },
        )
    }
    .into()
}

/// Check every parameter and build the model; Step Mode follows (no Event Mode).
pub unsafe fn fmi3ExitInitializationMode(instance: Fmi3Instance) -> Fmi3Status {
    unsafe {
        with_instance(instance, Call::Fmi3ExitInitializationMode, String::new, |inst| {
            ok(inst.exit_initialization_mode())
        })
    }
    .into()
}

/// Terminate the simulation run.
pub unsafe fn fmi3Terminate(instance: Fmi3Instance) -> Fmi3Status {
    unsafe { with_instance(instance, Call::Fmi3Terminate, String::new, |inst| ok(inst.terminate())) }.into()
}

/// Back to Instantiated with the start values.
pub unsafe fn fmi3Reset(instance: Fmi3Instance) -> Fmi3Status {
    unsafe { with_instance(instance, Call::Fmi3Reset, String::new, |inst| ok(inst.reset())) }.into()
}

/// The arrays of a get as slices: `nValues` must be `nValueReferences` (every variable is a scalar).
unsafe fn get_args<'a, T>(
    vr: *const Fmi3ValueReference,
    nvr: usize,
    values: *mut T,
    n_values: usize,
) -> CallResult<(&'a [u32], &'a mut [T])> {
    // SAFETY: the host's arrays of the lengths it passes (NULL refused unless empty).
    let vrs = unsafe { slice_in(vr, nvr, "valueReferences[]") }?;
    scalars(nvr, n_values)?;
    Ok((vrs, unsafe { slice_out(values, nvr, "values[]") }?))
}

/// The arrays of a set as slices (as [`get_args`]).
unsafe fn set_args<'a, T>(
    vr: *const Fmi3ValueReference,
    nvr: usize,
    values: *const T,
    n_values: usize,
) -> CallResult<(&'a [u32], &'a [T])> {
    // SAFETY: as get_args.
    let vrs = unsafe { slice_in(vr, nvr, "valueReferences[]") }?;
    scalars(nvr, n_values)?;
    Ok((vrs, unsafe { slice_in(values, nvr, "values[]") }?))
}

/// The values of `vrs` with the independent variable `time` among them (out of the usual read: its value is
/// the instance's time, which the variable table does not hold).
#[cold]
fn get_float64_with_time(inst: &mut dyn DynInstance, vrs: &[u32], out: &mut [f64]) -> CallResult {
    for (vr, value) in vrs.iter().zip(out) {
        if *vr == INDEPENDENT_VR {
            *value = inst.time();
        } else {
            inst.get_real(std::slice::from_ref(vr), std::slice::from_mut(value))?;
        }
    }
    Ok(())
}

/// Read Float64 variables (FMI 2.0's Reals), and the independent variable `time`.
#[inline]
pub unsafe fn fmi3GetFloat64(
    instance: Fmi3Instance,
    vr: *const Fmi3ValueReference,
    nvr: usize,
    values: *mut Fmi3Float64,
    n_values: usize,
) -> Fmi3Status {
    unsafe {
        with_instance(
            instance,
            Call::Fmi3GetFloat64,
            || format!("nValueReferences={nvr}"),
            |inst| {
                let (vrs, out) = get_args(vr, nvr, values, n_values)?;
                if vrs.contains(&INDEPENDENT_VR) {
                    return ok(get_float64_with_time(inst, vrs, out));
                }
                ok(inst.get_real(vrs, out))
            },
        )
    }
    .into()
}

/// Read Int32 variables (FMI 2.0's Integers).
#[inline]
pub unsafe fn fmi3GetInt32(
    instance: Fmi3Instance,
    vr: *const Fmi3ValueReference,
    nvr: usize,
    values: *mut Fmi3Int32,
    n_values: usize,
) -> Fmi3Status {
    unsafe {
        with_instance(
            instance,
            Call::Fmi3GetInt32,
            || format!("nValueReferences={nvr}"),
            |inst| {
                let (vrs, out) = get_args(vr, nvr, values, n_values)?;
                ok(inst.get_integer(vrs, out))
            },
        )
    }
    .into()
}

/// Read Boolean variables.
pub unsafe fn fmi3GetBoolean(
    instance: Fmi3Instance,
    vr: *const Fmi3ValueReference,
    nvr: usize,
    values: *mut Fmi3Boolean,
    n_values: usize,
) -> Fmi3Status {
    unsafe { two::get_boolean(instance, Call::Fmi3GetBoolean, vr, nvr, values, n_values, u8::from) }.into()
}

/// Read String variables (valid until the next `fmi3GetString` on this instance).
pub unsafe fn fmi3GetString(
    instance: Fmi3Instance,
    vr: *const Fmi3ValueReference,
    nvr: usize,
    values: *mut Fmi3String,
    n_values: usize,
) -> Fmi3Status {
    unsafe { two::get_string(instance, Call::Fmi3GetString, vr, nvr, values as *mut Fmi2String, n_values) }.into()
}

/// The error of a set of the independent variable `time` (out of the usual set).
#[cold]
fn set_time() -> FmuError {
    FmuError::error(format!("value reference {INDEPENDENT_VR} is the independent variable `time`: it cannot be set"))
}

/// Write Float64 parameters or inputs (all must be finite).
#[inline]
pub unsafe fn fmi3SetFloat64(
    instance: Fmi3Instance,
    vr: *const Fmi3ValueReference,
    nvr: usize,
    values: *const Fmi3Float64,
    n_values: usize,
) -> Fmi3Status {
    unsafe {
        with_instance(
            instance,
            Call::Fmi3SetFloat64,
            || format!("nValueReferences={nvr}"),
            |inst| {
                let (vrs, values) = set_args(vr, nvr, values, n_values)?;
                if vrs.contains(&INDEPENDENT_VR) {
                    return Err(set_time());
                }
                ok(inst.set_real(vrs, values))
            },
        )
    }
    .into()
}

/// Write Int32 parameters.
#[inline]
pub unsafe fn fmi3SetInt32(
    instance: Fmi3Instance,
    vr: *const Fmi3ValueReference,
    nvr: usize,
    values: *const Fmi3Int32,
    n_values: usize,
) -> Fmi3Status {
    unsafe {
        with_instance(
            instance,
            Call::Fmi3SetInt32,
            || format!("nValueReferences={nvr}"),
            |inst| {
                let (vrs, values) = set_args(vr, nvr, values, n_values)?;
                ok(inst.set_integer(vrs, values))
            },
        )
    }
    .into()
}

/// Write Boolean parameters (any byte but 0 is true).
pub unsafe fn fmi3SetBoolean(
    instance: Fmi3Instance,
    vr: *const Fmi3ValueReference,
    nvr: usize,
    values: *const Fmi3Boolean,
    n_values: usize,
) -> Fmi3Status {
    unsafe { two::set_boolean(instance, Call::Fmi3SetBoolean, vr, nvr, values, n_values, |v| v != FMI3_FALSE) }.into()
}

/// Write String variables (none is settable: reports why).
pub unsafe fn fmi3SetString(
    instance: Fmi3Instance,
    vr: *const Fmi3ValueReference,
    nvr: usize,
    values: *const Fmi3String,
    n_values: usize,
) -> Fmi3Status {
    unsafe { two::set_string(instance, Call::Fmi3SetString, vr, nvr, values as *const Fmi2String, n_values) }.into()
}

/// The getters and setters of the base types no variable of these FMUs has: each checks its arguments
/// and refuses any value reference (unknown, or of another type).
macro_rules! no_variables_of {
    ($($get:ident $set:ident $call_get:ident $call_set:ident $ty:ty, $name:literal;)+) => {$(
        #[doc = concat!("No variable is of type ", $name, ": any value reference is refused.")]
        pub unsafe fn $get(instance: Fmi3Instance, vr: *const Fmi3ValueReference, nvr: usize, values: *mut $ty, n_values: usize) -> Fmi3Status {
            unsafe { no_variable_of_type(instance, Call::$call_get, vr, nvr, values as *const $ty, n_values, $name) }
        }

        #[doc = concat!("No variable is of type ", $name, ": any value reference is refused.")]
        pub unsafe fn $set(instance: Fmi3Instance, vr: *const Fmi3ValueReference, nvr: usize, values: *const $ty, n_values: usize) -> Fmi3Status {
            unsafe { no_variable_of_type(instance, Call::$call_set, vr, nvr, values, n_values, $name) }
        }
    )+};
}

no_variables_of! {
    fmi3GetFloat32 fmi3SetFloat32 Fmi3GetFloat32 Fmi3SetFloat32 f32, "Float32";
    fmi3GetInt8 fmi3SetInt8 Fmi3GetInt8 Fmi3SetInt8 i8, "Int8";
    fmi3GetUInt8 fmi3SetUInt8 Fmi3GetUInt8 Fmi3SetUInt8 u8, "UInt8";
    fmi3GetInt16 fmi3SetInt16 Fmi3GetInt16 Fmi3SetInt16 i16, "Int16";
    fmi3GetUInt16 fmi3SetUInt16 Fmi3GetUInt16 Fmi3SetUInt16 u16, "UInt16";
    fmi3GetUInt32 fmi3SetUInt32 Fmi3GetUInt32 Fmi3SetUInt32 u32, "UInt32";
    fmi3GetInt64 fmi3SetInt64 Fmi3GetInt64 Fmi3SetInt64 i64, "Int64";
    fmi3GetUInt64 fmi3SetUInt64 Fmi3GetUInt64 Fmi3SetUInt64 u64, "UInt64";
}

/// No variable is of type Binary: any value reference is refused.
pub unsafe fn fmi3GetBinary(
    instance: Fmi3Instance,
    vr: *const Fmi3ValueReference,
    nvr: usize,
    value_sizes: *mut usize,
    values: *mut Fmi3Binary,
    n_values: usize,
) -> Fmi3Status {
    let _ = value_sizes;
    unsafe {
        no_variable_of_type(instance, Call::Fmi3GetBinary, vr, nvr, values as *const Fmi3Binary, n_values, "Binary")
    }
}

/// No variable is of type Binary: any value reference is refused.
pub unsafe fn fmi3SetBinary(
    instance: Fmi3Instance,
    vr: *const Fmi3ValueReference,
    nvr: usize,
    value_sizes: *const usize,
    values: *const Fmi3Binary,
    n_values: usize,
) -> Fmi3Status {
    let _ = value_sizes;
    unsafe { no_variable_of_type(instance, Call::Fmi3SetBinary, vr, nvr, values, n_values, "Binary") }
}

/// No clocks: any value reference is refused.
pub unsafe fn fmi3GetClock(
    instance: Fmi3Instance,
    vr: *const Fmi3ValueReference,
    nvr: usize,
    values: *mut Fmi3Clock,
) -> Fmi3Status {
    unsafe { no_variable_of_type(instance, Call::Fmi3GetClock, vr, nvr, values as *const Fmi3Clock, nvr, "Clock") }
}

/// No clocks: any value reference is refused.
pub unsafe fn fmi3SetClock(
    instance: Fmi3Instance,
    vr: *const Fmi3ValueReference,
    nvr: usize,
    values: *const Fmi3Clock,
) -> Fmi3Status {
    unsafe { no_variable_of_type(instance, Call::Fmi3SetClock, vr, nvr, values, nvr, "Clock") }
}

/// Save the whole state into `*state` (a new state when `*state` is NULL, else overwrite it).
pub unsafe fn fmi3GetFMUState(instance: Fmi3Instance, state: *mut Fmi3FmuState) -> Fmi3Status {
    unsafe { two::get_fmu_state(instance, Call::Fmi3GetFmuState, state) }.into()
}

/// Restore a state saved by `fmi3GetFMUState` or `fmi3DeserializeFMUState` of the same FMU.
pub unsafe fn fmi3SetFMUState(instance: Fmi3Instance, state: Fmi3FmuState) -> Fmi3Status {
    unsafe { two::set_fmu_state(instance, Call::Fmi3SetFmuState, state) }.into()
}

/// Free a saved state and set `*state` to NULL (a NULL `*state` is a no-op).
pub unsafe fn fmi3FreeFMUState(instance: Fmi3Instance, state: *mut Fmi3FmuState) -> Fmi3Status {
    unsafe { two::free_fmu_state(instance, Call::Fmi3FreeFmuState, state) }.into()
}

/// Size in bytes of the serialised state.
pub unsafe fn fmi3SerializedFMUStateSize(instance: Fmi3Instance, state: Fmi3FmuState, size: *mut usize) -> Fmi3Status {
    unsafe { two::serialized_fmu_state_size(instance, Call::Fmi3SerializedFmuStateSize, state, size) }.into()
}

/// Write the serialised state into `serialized_state` of `size` bytes (at least `fmi3SerializedFMUStateSize`).
pub unsafe fn fmi3SerializeFMUState(
    instance: Fmi3Instance,
    state: Fmi3FmuState,
    serialized_state: *mut Fmi3Byte,
    size: usize,
) -> Fmi3Status {
    unsafe { two::serialize_fmu_state(instance, Call::Fmi3SerializeFmuState, state, serialized_state, size) }.into()
}

/// Read a serialised state of this FMU into `*state` (new when `*state` is NULL, else overwritten). The
/// bytes are the FMI 2.0 FMU's: a state serialised by one is read by the other.
pub unsafe fn fmi3DeserializeFMUState(
    instance: Fmi3Instance,
    serialized_state: *const Fmi3Byte,
    size: usize,
    state: *mut Fmi3FmuState,
) -> Fmi3Status {
    unsafe { two::deserialize_fmu_state(instance, Call::Fmi3DeserializeFmuState, serialized_state, size, state) }.into()
}

// What this FMU does not provide, one row a function: its name, its call, its arguments (unread) and why.
crate::ffi::exports::not_provided_functions! { Fmi3Status;
    fmi3EnterEventMode Fmi3EnterEventMode "this FMU has no Event Mode (hasEventMode = false)" ();
    fmi3GetNumberOfVariableDependencies Fmi3GetNumberOfVariableDependencies "providesPerElementDependencies = false (see ModelStructure)" (
        vr: Fmi3ValueReference, n: *mut usize
    );
    fmi3GetVariableDependencies Fmi3GetVariableDependencies "providesPerElementDependencies = false (see ModelStructure)" (
        dependent: Fmi3ValueReference, element_indices_of_dependent: *mut usize, independents: *mut Fmi3ValueReference,
        element_indices_of_independents: *mut usize, dependency_kinds: *mut Fmi3DependencyKind, n_dependencies: usize
    );
    fmi3GetDirectionalDerivative Fmi3GetDirectionalDerivative "providesDirectionalDerivatives = false" (
        unknowns: *const Fmi3ValueReference, n_unknowns: usize, knowns: *const Fmi3ValueReference, n_knowns: usize,
        seed: *const Fmi3Float64, n_seed: usize, sensitivity: *mut Fmi3Float64, n_sensitivity: usize
    );
    fmi3GetAdjointDerivative Fmi3GetAdjointDerivative "providesAdjointDerivatives = false" (
        unknowns: *const Fmi3ValueReference, n_unknowns: usize, knowns: *const Fmi3ValueReference, n_knowns: usize,
        seed: *const Fmi3Float64, n_seed: usize, sensitivity: *mut Fmi3Float64, n_sensitivity: usize
    );
    fmi3EnterConfigurationMode Fmi3EnterConfigurationMode "no structural parameters, so no Configuration Mode (set parameters in Instantiated or Initialization Mode)" ();
    fmi3ExitConfigurationMode Fmi3ExitConfigurationMode "no structural parameters, so no Configuration Mode" ();
    fmi3GetIntervalDecimal Fmi3GetIntervalDecimal "no clocks" (
        vr: *const Fmi3ValueReference, nvr: usize, intervals: *mut Fmi3Float64, qualifiers: *mut Fmi3IntervalQualifier
    );
    fmi3GetIntervalFraction Fmi3GetIntervalFraction "no clocks" (
        vr: *const Fmi3ValueReference, nvr: usize, counters: *mut u64, resolutions: *mut u64,
        qualifiers: *mut Fmi3IntervalQualifier
    );
    fmi3GetShiftDecimal Fmi3GetShiftDecimal "no clocks" (
        vr: *const Fmi3ValueReference, nvr: usize, shifts: *mut Fmi3Float64
    );
    fmi3GetShiftFraction Fmi3GetShiftFraction "no clocks" (
        vr: *const Fmi3ValueReference, nvr: usize, counters: *mut u64, resolutions: *mut u64
    );
    fmi3SetIntervalDecimal Fmi3SetIntervalDecimal "no clocks" (
        vr: *const Fmi3ValueReference, nvr: usize, intervals: *const Fmi3Float64
    );
    fmi3SetIntervalFraction Fmi3SetIntervalFraction "no clocks" (
        vr: *const Fmi3ValueReference, nvr: usize, counters: *const u64, resolutions: *const u64
    );
    fmi3SetShiftDecimal Fmi3SetShiftDecimal "no clocks" (
        vr: *const Fmi3ValueReference, nvr: usize, shifts: *const Fmi3Float64
    );
    fmi3SetShiftFraction Fmi3SetShiftFraction "no clocks" (
        vr: *const Fmi3ValueReference, nvr: usize, counters: *const u64, resolutions: *const u64
    );
    fmi3EvaluateDiscreteStates Fmi3EvaluateDiscreteStates "providesEvaluateDiscreteStates = false" ();
    fmi3UpdateDiscreteStates Fmi3UpdateDiscreteStates "this FMU has no Event Mode (hasEventMode = false)" (
        discrete_states_need_update: *mut Fmi3Boolean, terminate_simulation: *mut Fmi3Boolean,
        nominals_of_continuous_states_changed: *mut Fmi3Boolean, values_of_continuous_states_changed: *mut Fmi3Boolean,
        next_event_time_defined: *mut Fmi3Boolean, next_event_time: *mut Fmi3Float64
    );
    fmi3EnterStepMode Fmi3EnterStepMode "this FMU has no Event Mode: fmi3ExitInitializationMode enters Step Mode" ();
    fmi3GetOutputDerivatives Fmi3GetOutputDerivatives "maxOutputDerivativeOrder = 0" (
        vr: *const Fmi3ValueReference, nvr: usize, orders: *const Fmi3Int32, values: *mut Fmi3Float64, n_values: usize
    );
    fmi3ActivateModelPartition Fmi3ActivateModelPartition "a Scheduled Execution function (this FMU is Co-Simulation only)" (
        clock_reference: Fmi3ValueReference, activation_time: Fmi3Float64
    );
    fmi3EnterContinuousTimeMode Fmi3EnterContinuousTimeMode "a Model Exchange function (this FMU is Co-Simulation only)" ();
    fmi3CompletedIntegratorStep Fmi3CompletedIntegratorStep "a Model Exchange function (this FMU is Co-Simulation only)" (
        no_set_fmu_state_prior: Fmi3Boolean, enter_event_mode: *mut Fmi3Boolean, terminate_simulation: *mut Fmi3Boolean
    );
    fmi3SetTime Fmi3SetTime "a Model Exchange function (this FMU is Co-Simulation only)" (time: Fmi3Float64);
    fmi3SetContinuousStates Fmi3SetContinuousStates "a Model Exchange function (this FMU is Co-Simulation only)" (
        states: *const Fmi3Float64, n: usize
    );
    fmi3GetContinuousStateDerivatives Fmi3GetContinuousStateDerivatives "a Model Exchange function (this FMU is Co-Simulation only)" (
        derivatives: *mut Fmi3Float64, n: usize
    );
    fmi3GetEventIndicators Fmi3GetEventIndicators "a Model Exchange function (this FMU is Co-Simulation only)" (
        indicators: *mut Fmi3Float64, n: usize
    );
    fmi3GetContinuousStates Fmi3GetContinuousStates "a Model Exchange function (this FMU is Co-Simulation only)" (
        states: *mut Fmi3Float64, n: usize
    );
    fmi3GetNominalsOfContinuousStates Fmi3GetNominalsOfContinuousStates "a Model Exchange function (this FMU is Co-Simulation only)" (
        nominals: *mut Fmi3Float64, n: usize
    );
    fmi3GetNumberOfEventIndicators Fmi3GetNumberOfEventIndicators "a Model Exchange function (this FMU is Co-Simulation only)" (
        n: *mut usize
    );
    fmi3GetNumberOfContinuousStates Fmi3GetNumberOfContinuousStates "a Model Exchange function (this FMU is Co-Simulation only)" (
        n: *mut usize
    );
}

/// The error of an `fmi3DoStep` given a NULL out-parameter (out of the hot path): the first of
/// `eventHandlingNeeded`, `terminateSimulation`, `earlyReturn` that `null` says is NULL, else
/// `lastSuccessfulTime`.
#[cold]
unsafe fn do_step_null_argument(instance: Fmi3Instance, null: [bool; 3]) -> Fmi3Status {
    let names = ["eventHandlingNeeded", "terminateSimulation", "earlyReturn"];
    let which = null.iter().zip(names).find(|(n, _)| **n).map_or("lastSuccessfulTime", |(_, name)| name);
    unsafe {
        with_instance(instance, Call::Fmi3DoStep, String::new, |_| {
            Err(FmuError::refused(format!("argument {which} is NULL")))
        })
    }
    .into()
}

/// One communication step from `t` over `h`, checked as `fmi2DoStep` (the same step, through the same
/// path): no event handling, no termination request and never an early return, so `lastSuccessfulTime` is
/// `t + h`.
#[inline]
pub unsafe fn fmi3DoStep(
    instance: Fmi3Instance,
    current_communication_point: Fmi3Float64,
    communication_step_size: Fmi3Float64,
    _no_set_fmu_state_prior_to_current_point: Fmi3Boolean,
    event_handling_needed: *mut Fmi3Boolean,
    terminate_simulation: *mut Fmi3Boolean,
    early_return: *mut Fmi3Boolean,
    last_successful_time: *mut Fmi3Float64,
) -> Fmi3Status {
    let (t, h) = (current_communication_point, communication_step_size);
    // One test for the four pointers (the hot path); which one is NULL is worked out only then.
    if event_handling_needed.is_null()
        | terminate_simulation.is_null()
        | early_return.is_null()
        | last_successful_time.is_null()
    {
        return unsafe {
            do_step_null_argument(
                instance,
                [event_handling_needed.is_null(), terminate_simulation.is_null(), early_return.is_null()],
            )
        };
    }
    // SAFETY: non-NULL (checked) out-parameters are valid for writes (the standard's contract). The step is
    // taken whole or not at all (never an early return): t + h is the time reached (after a failed step the
    // out-parameters are undefined, as the standard says).
    unsafe {
        (*event_handling_needed, *terminate_simulation, *early_return, *last_successful_time) =
            (FMI3_FALSE, FMI3_FALSE, FMI3_FALSE, t + h)
    };
    unsafe {
        with_instance(
            instance,
            Call::Fmi3DoStep,
            || format!("currentCommunicationPoint={t}, communicationStepSize={h}"),
            |inst| ok(inst.do_step(t, h)),
        )
    }
    .into()
}

#[cfg(test)]
mod tests {
    use std::ffi::CString;
    use std::ptr::{null, null_mut};

    use super::*;
    use crate::description::guid;
    use crate::model::Model;
    use crate::testing::Counter;

    fn served() -> [Served; 1] {
        [Served::of::<Counter>()]
    }

    /// An instance of the glue's test model (gain 1, grid 0.1 s), no logger.
    fn instance() -> Fmi3Instance {
        let token = CString::new(guid(&Counter::instantiate(None).unwrap())).unwrap();
        // SAFETY: NUL-terminated strings, no arrays, NULL callbacks (accepted).
        let c = unsafe {
            fmi3InstantiateCoSimulation(
                &served(),
                c"t".as_ptr(),
                token.as_ptr(),
                null(),
                0,
                0,
                0,
                0,
                null(),
                0,
                null_mut(),
                None,
                None,
            )
        };
        assert!(!c.is_null());
        c
    }

    /// `fmi3DoStep` with valid out-parameters: (status, the four outs).
    fn step(c: Fmi3Instance, t: f64, h: f64) -> (Fmi3Status, [u8; 3], f64) {
        let (mut e, mut s, mut r, mut last) = (9, 9, 9, f64::NAN);
        // SAFETY: out-parameters valid for writes.
        let status = unsafe { fmi3DoStep(c, t, h, 0, &mut e, &mut s, &mut r, &mut last) };
        (status, [e, s, r], last)
    }

    /// Every function that takes an instance refuses NULL and a pointer that is not one of this library's,
    /// reading nothing behind it (the registry is asked, not the memory).
    #[test]
    fn every_function_refuses_a_null_or_foreign_instance() {
        let foreign = Box::into_raw(Box::new([0u64; 8])) as Fmi3Instance;
        let (mut x, mut n, mut b, mut size) = (0.0f64, 0i32, 0u8, 0usize);
        let mut state: Fmi3FmuState = null_mut();
        let vr = 1u32;
        for c in [null_mut(), foreign] {
            // SAFETY: valid (or NULL) out-pointers; the instance is checked before anything is read.
            let statuses = unsafe {
                [
                    fmi3SetDebugLogging(c, 1, 0, null()),
                    fmi3EnterInitializationMode(c, 0, 0.0, 0.0, 0, 0.0),
                    fmi3ExitInitializationMode(c),
                    fmi3EnterEventMode(c),
                    fmi3Terminate(c),
                    fmi3Reset(c),
                    fmi3GetFloat64(c, &vr, 1, &mut x, 1),
                    fmi3SetFloat64(c, &vr, 1, &x, 1),
                    fmi3GetInt32(c, &vr, 1, &mut n, 1),
                    fmi3SetInt32(c, &vr, 1, &n, 1),
                    fmi3GetBoolean(c, &vr, 1, &mut b, 1),
                    fmi3SetBoolean(c, &vr, 1, &b, 1),
                    fmi3GetFloat32(c, &vr, 1, null_mut(), 1),
                    fmi3GetClock(c, &vr, 1, &mut b),
                    fmi3GetFMUState(c, &mut state),
                    fmi3SetFMUState(c, state),
                    fmi3FreeFMUState(c, &mut state),
                    fmi3SerializedFMUStateSize(c, state, &mut size),
                    fmi3DeserializeFMUState(c, null(), 0, &mut state),
                    fmi3EnterConfigurationMode(c),
                    fmi3SetTime(c, 0.0),
                    fmi3EnterStepMode(c),
                    step(c, 0.0, 0.1).0,
                    fmi3ActivateModelPartition(c, 0, 0.0),
                ]
            };
            assert!(statuses.iter().all(|s| *s == Fmi3Status::Error), "{statuses:?}");
            // SAFETY: as above; a foreign pointer is not freed.
            unsafe { fmi3FreeInstance(c) };
        }
        // SAFETY: allocated above, freed once.
        drop(unsafe { Box::from_raw(foreign as *mut [u64; 8]) });
    }

    /// A run through the FMI 3.0 functions: the start and stop times of fmi3EnterInitializationMode, the
    /// same step rules as FMI 2.0, `lastSuccessfulTime`, the independent variable, refused calls that change
    /// nothing, an error that needs a reset, FMU states.
    #[test]
    fn a_run_through_the_fmi3_functions() {
        let c = instance();
        let (gain, u, y, time) = (1u32, 100u32, 200u32, INDEPENDENT_VR);
        // SAFETY: a live instance; arrays of the lengths passed.
        unsafe {
            assert_eq!(fmi3SetFloat64(c, [gain, u].as_ptr(), 2, [2.0, 1.5].as_ptr(), 2), Fmi3Status::Ok);
            assert_eq!(step(c, 0.0, 0.1).0, Fmi3Status::Error, "not in Step Mode yet: refused");
            assert_eq!(fmi3EnterInitializationMode(c, 0, 0.0, 1.0, 1, 1.3), Fmi3Status::Ok);
            assert_eq!(fmi3ExitInitializationMode(c), Fmi3Status::Ok);
            let mut t = 1.0;
            for _ in 0..3 {
                assert_eq!(step(c, t, 0.1), (Fmi3Status::Ok, [0, 0, 0], t + 0.1));
                t += 0.1;
            }
            let mut out = [0.0; 2];
            assert_eq!(fmi3GetFloat64(c, [y, time].as_ptr(), 2, out.as_mut_ptr(), 2), Fmi3Status::Ok);
            assert!((out[0] - 2.0 * 1.5 * 3.0).abs() < 1e-12 && (out[1] - 1.3).abs() < 1e-12, "{out:?}");
            let mut saved: Fmi3FmuState = null_mut();
            assert_eq!(fmi3GetFMUState(c, &mut saved), Fmi3Status::Ok);
            // Refused calls leave the instance in Step Mode.
            assert_eq!(fmi3EnterConfigurationMode(c), Fmi3Status::Error);
            assert_eq!(fmi3GetFloat64(c, [y].as_ptr(), 1, out.as_mut_ptr(), 2), Fmi3Status::Error, "nValues");
            assert_eq!(fmi3DoStep(c, t, 0.1, 0, null_mut(), &mut 0, &mut 0, &mut 0.0), Fmi3Status::Error);
            assert_eq!(fmi3GetFloat64(c, [time].as_ptr(), 1, out.as_mut_ptr(), 1), Fmi3Status::Ok);
            // Errors: the error state, left by a restored state (or a reset).
            assert_eq!(fmi3SetFloat64(c, &time, 1, &0.0, 1), Fmi3Status::Error, "time cannot be set");
            assert_eq!(step(c, t, 0.1).0, Fmi3Status::Error, "illegal in the error state");
            assert_eq!(fmi3SetFMUState(c, saved), Fmi3Status::Ok);
            assert_eq!(fmi3GetInt32(c, &y, 1, &mut 0, 1), Fmi3Status::Error, "y is a Float64");
            assert_eq!(fmi3SetFMUState(c, saved), Fmi3Status::Ok);
            assert_eq!(step(c, t, 0.1).0, Fmi3Status::Error, "past stopTime = 1.3");
            assert_eq!(fmi3SetFMUState(c, saved), Fmi3Status::Ok);
            let mut size = 0;
            assert_eq!(fmi3SerializedFMUStateSize(c, saved, &mut size), Fmi3Status::Ok);
            let mut bytes = vec![0u8; size];
            assert_eq!(fmi3SerializeFMUState(c, saved, bytes.as_mut_ptr(), size), Fmi3Status::Ok);
            let mut again: Fmi3FmuState = null_mut();
            assert_eq!(fmi3DeserializeFMUState(c, bytes.as_ptr(), size, &mut again), Fmi3Status::Ok);
            assert_eq!(fmi3SetFMUState(c, again), Fmi3Status::Ok);
            assert_eq!(fmi3GetFloat64(c, [y, time].as_ptr(), 2, out.as_mut_ptr(), 2), Fmi3Status::Ok);
            assert!((out[0] - 9.0).abs() < 1e-12 && (out[1] - 1.3).abs() < 1e-12, "{out:?}");
            assert_eq!(fmi3Terminate(c), Fmi3Status::Ok);
            assert_eq!(fmi3Reset(c), Fmi3Status::Ok);
            assert_eq!(fmi3FreeFMUState(c, &mut saved), Fmi3Status::Ok);
            assert_eq!(fmi3FreeFMUState(c, &mut again), Fmi3Status::Ok);
            assert!(saved.is_null() && again.is_null());
            fmi3FreeInstance(c);
        }
    }

    /// Instantiation: what the FMU does not have is refused with NULL; so is an unknown token or a relative
    /// resource path; the other interfaces are refused.
    #[test]
    fn instantiation_refuses_what_the_fmu_does_not_have() {
        let token = CString::new(guid(&Counter::instantiate(None).unwrap())).unwrap();
        let s = served();
        let go = |name: Fmi3String, token: Fmi3String, path: Fmi3String, event_mode: u8, n_required: usize| {
            // SAFETY: NUL-terminated strings or NULL; `n_required` values behind a valid pointer.
            unsafe {
                fmi3InstantiateCoSimulation(
                    &s,
                    name,
                    token,
                    path,
                    0,
                    0,
                    event_mode,
                    1,
                    [5u32].as_ptr(),
                    n_required,
                    null_mut(),
                    None,
                    None,
                )
            }
        };
        assert!(go(null(), token.as_ptr(), null(), 0, 0).is_null());
        assert!(go(c"".as_ptr(), token.as_ptr(), null(), 0, 0).is_null());
        assert!(go(c"x".as_ptr(), null(), null(), 0, 0).is_null());
        assert!(go(c"x".as_ptr(), c"{other}".as_ptr(), null(), 0, 0).is_null());
        assert!(go(c"x".as_ptr(), token.as_ptr(), null(), 1, 0).is_null(), "eventModeUsed");
        assert!(go(c"x".as_ptr(), token.as_ptr(), null(), 0, 1).is_null(), "requiredIntermediateVariables");
        assert!(go(c"x".as_ptr(), token.as_ptr(), c"relative/resources/".as_ptr(), 0, 0).is_null());
        let ok = go(c"x".as_ptr(), token.as_ptr(), c"/abs/resources/".as_ptr(), 0, 0);
        assert!(!ok.is_null(), "earlyReturnAllowed and an absolute resource path are fine");
        // SAFETY: a live instance, freed once; NULL-safe refusals.
        unsafe {
            fmi3FreeInstance(ok);
            assert!(
                fmi3InstantiateModelExchange(c"x".as_ptr(), token.as_ptr(), null(), 0, 0, null_mut(), None).is_null()
            );
            let none = None;
            assert!(fmi3InstantiateScheduledExecution(
                c"x".as_ptr(),
                token.as_ptr(),
                null(),
                0,
                0,
                null_mut(),
                None,
                None,
                none,
                none
            )
            .is_null());
        }
        assert_eq!(resource_path("/a/b/").unwrap(), PathBuf::from("/a/b/"));
    }
}
