//! The FMI 2.0 Co-Simulation functions, named as the standard names them; [`crate::export_fmi2!`] makes
//! them a cdylib's unprefixed `extern "C"` symbols. Each one converts its C arguments and calls the safe
//! [`crate::instance::Instance`] method (through [`crate::component::DynInstance`]) in [`with_instance`]; the
//! functions this FMU does not provide (directional derivatives, input/output derivatives, asynchronous
//! steps) are present and return `fmi2Error` with a logged reason, as the capability flags announce.
#![allow(clippy::missing_safety_doc)] // every function: arguments as the FMI 2.0 standard specifies them
#![allow(non_snake_case)] // the FMI names, so that each is found under the name the standard gives it

use std::ffi::{c_char, c_int};
use std::panic::{catch_unwind, AssertUnwindSafe};

use super::guard::{
    into_state, out_param, release_state, saved_state, slice_in, slice_out, string_arg, with_instance, Handle,
};
use super::types::*;
use crate::component::{instantiate, serialized, DynInstance, Served};
use crate::instance::FmuError;
use crate::logging::{Category, Logger};
use crate::state_machine::Call;

/// Shorthand: an instance call that returns `fmi2OK` when it succeeds.
pub(crate) fn ok(r: Result<(), FmuError>) -> Result<Fmi2Status, FmuError> {
    r.map(|()| Fmi2Status::Ok)
}

/// Why the host's resource location names no local folder.
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
#[non_exhaustive]
pub enum ResourceError {
    /// Another URI scheme.
    #[error("fmuResourceLocation `{uri}` is not a file: URI")]
    NotFile {
        /// The location given.
        uri: String,
    },
    /// A file on another host.
    #[error("fmuResourceLocation `{uri}` names the host `{host}`: only local files can be read")]
    Host {
        /// The location given.
        uri: String,
        /// The host it names.
        host: String,
    },
    /// A relative path.
    #[error("fmuResourceLocation `{uri}` is not an absolute path")]
    Relative {
        /// The location given.
        uri: String,
    },
    /// A `%` not followed by two hexadecimal digits.
    #[error("fmuResourceLocation `{uri}` has a bad percent-escape at byte {at}")]
    Escape {
        /// The location given.
        uri: String,
        /// Where the escape starts.
        at: usize,
    },
    /// A path that is not UTF-8 where paths must be.
    #[error("fmuResourceLocation `{uri}` is not UTF-8 once decoded")]
    NotUtf8 {
        /// The location given.
        uri: String,
    },
    /// FMI 3.0's resource path, relative.
    #[error("resourcePath `{path}` is not an absolute path (FMI 3.0 passes the resources folder as a file path)")]
    RelativePath {
        /// The path given.
        path: String,
    },
}

/// The local folder a `file:` URI names (`file:///a/b%20c`, `file:/a/b`, `file://localhost/a/b`), with
/// its percent-escapes decoded. Anything else (another scheme, another host, a bad escape) is an error
/// naming the URI.
pub fn resource_folder(uri: &str) -> Result<std::path::PathBuf, ResourceError> {
    let uri_owned = || uri.to_string();
    let rest = uri.strip_prefix("file:").ok_or_else(|| ResourceError::NotFile { uri: uri_owned() })?;
    let path = match rest.strip_prefix("//") {
        Some(authority_and_path) => {
            let slash = authority_and_path.find('/').unwrap_or(authority_and_path.len());
            let (host, path) = authority_and_path.split_at(slash);
            if !(host.is_empty() || host.eq_ignore_ascii_case("localhost")) {
                return Err(ResourceError::Host { uri: uri_owned(), host: host.to_string() });
            }
            path
        }
        None => rest,
    };
    if !path.starts_with('/') {
        return Err(ResourceError::Relative { uri: uri_owned() });
    }
    let bytes = path.as_bytes();
    let mut decoded = Vec::with_capacity(bytes.len());
    let mut i = 0;
    while i < bytes.len() {
        if bytes[i] == b'%' {
            let hex = bytes
                .get(i + 1..i + 3)
                .and_then(|h| std::str::from_utf8(h).ok())
                .and_then(|h| u8::from_str_radix(h, 16).ok());
            decoded.push(hex.ok_or_else(|| ResourceError::Escape { uri: uri_owned(), at: i })?);
            i += 3;
        } else {
            decoded.push(bytes[i]);
            i += 1;
        }
    }
    #[cfg(unix)]
    let path = {
        use std::os::unix::ffi::OsStringExt;
        std::path::PathBuf::from(std::ffi::OsString::from_vec(decoded))
    };
    #[cfg(not(unix))]
    let path = {
        let text = String::from_utf8(decoded).map_err(|_| ResourceError::NotUtf8 { uri: uri_owned() })?;
        // A Windows path in a URI keeps the slash before its drive (`file:///C:/a/b` names `C:/a/b`); as
        // a path, `/C:/a/b` would be relative to the current drive's root.
        let is_drive = |b: &[u8]| b.len() >= 3 && b[0] == b'/' && b[1].is_ascii_alphabetic() && b[2] == b':';
        let text = if is_drive(text.as_bytes()) { text[1..].to_string() } else { text };
        std::path::PathBuf::from(text)
    };
    Ok(path)
}

/// `"default"`: the standard types platform.
pub fn fmi2GetTypesPlatform() -> *const c_char {
    c"default".as_ptr()
}

/// `"2.0"`.
pub fn fmi2GetVersion() -> *const c_char {
    c"2.0".as_ptr()
}

/// Create an instance of whichever `served` model has the GUID `fmu_guid` (Co-Simulation only). Returns
/// NULL, with a logged reason, for a NULL or empty instance name, Model Exchange, an unknown GUID, a
/// resource location that is not a local `file:` URI when a served model needs its resources
/// ([`crate::Model::NEEDS_RESOURCES`]; for models that need none it is a logged warning), or a model that
/// cannot be built from its resources. A NULL `fmu_resource_location` and NULL callbacks or logger are
/// accepted.
#[allow(clippy::too_many_arguments)]
pub unsafe fn fmi2Instantiate(
    served: &[Served],
    instance_name: Fmi2String,
    fmu_type: c_int,
    fmu_guid: Fmi2String,
    fmu_resource_location: Fmi2String,
    functions: *const Fmi2CallbackFunctions,
    _visible: Fmi2Boolean,
    logging_on: Fmi2Boolean,
) -> Fmi2Component {
    let outcome = catch_unwind(AssertUnwindSafe(|| {
        // SAFETY: the host passes NUL-terminated strings or NULL, and a valid callbacks struct or NULL.
        let (name, guid, resources) =
            unsafe { (string_arg(instance_name), string_arg(fmu_guid), string_arg(fmu_resource_location)) };
        let callbacks = unsafe { functions.as_ref() }.copied();
        let (logger_fn, environment) =
            callbacks.map_or((None, std::ptr::null_mut()), |f| (f.logger, f.component_environment));
        let logger = Logger::new(logger_fn, environment, name.as_deref().unwrap_or("(NULL)"), logging_on != FMI2_FALSE);
        let fail = |logger: &Logger, message: &str| {
            logger.log(Fmi2Status::Error, Category::Error, &format!("fmi2Instantiate: {message}"));
            logger.flush();
            std::ptr::null_mut()
        };
        if name.as_deref().is_none_or(str::is_empty) {
            return fail(&logger, "instanceName is NULL or empty");
        }
        if fmu_type != FMI2_CO_SIMULATION {
            return fail(&logger, &format!("fmuType = {fmu_type}: this FMU implements Co-Simulation (1) only"));
        }
        let Some(guid) = guid else { return fail(&logger, "fmuGUID is NULL") };
        let (folder, ignored) = match resources_to_use(served, resources.as_deref(), resource_folder) {
            Ok(found) => found,
            Err(message) => return fail(&logger, &message),
        };
        let instance = instantiate(served, &guid, folder.as_deref(), &logger);
        warn_ignored(&instance, &logger, "fmi2Instantiate", ignored);
        hand_out(instance, &logger, &mut || {
            format!(
                "fmi2Instantiate(instanceName={}, GUID={guid}, fmuResourceLocation={})",
                name.clone().unwrap_or_default(),
                resources.as_deref().unwrap_or("NULL")
            )
        })
    }));
    outcome.unwrap_or_else(|payload| {
        eprintln!(
            "fmu-glue: fmi2Instantiate: internal error (panic): {}",
            super::guard::panic_message(payload.as_ref())
        );
        std::ptr::null_mut()
    })
}

/// The resources folder a host's `location` names (`parse`: FMI 2.0's URI or FMI 3.0's path), and the
/// reason it was ignored. Hosts pass all sorts of locations (an http: URI, an empty string); only a model
/// that reads its resources is hurt by one it cannot read: for such a model it is the error.
pub(crate) fn resources_to_use(
    served: &[Served],
    location: Option<&str>,
    parse: fn(&str) -> Result<std::path::PathBuf, ResourceError>,
) -> Result<(Option<std::path::PathBuf>, Option<String>), String> {
    match location.map(parse).transpose() {
        Ok(folder) => Ok((folder, None)),
        Err(e) if served.iter().any(|s| s.needs_resources) => Err(e.to_string()),
        Err(e) => Ok((None, Some(e.to_string()))),
    }
}

/// Log that the resource location was `ignored` (a model that needs no resources was instantiated).
pub(crate) fn warn_ignored(
    instance: &Result<Box<dyn DynInstance>, String>,
    logger: &Logger,
    function: &str,
    ignored: Option<String>,
) {
    if let (Ok(_), Some(message)) = (instance, ignored) {
        logger.log(
            Fmi2Status::Warning,
            Category::Warning,
            &format!("{function}: {message}: ignored, this FMU needs no resources"),
        );
    }
}

/// The handle of a new instance (`fmi2Instantiate`, `fmi3InstantiateCoSimulation`), its messages and the
/// call (`describe`, under `logCalls`) delivered; or NULL with the error logged.
pub(crate) fn hand_out(
    instance: Result<Box<dyn DynInstance>, String>,
    logger: &Logger,
    describe: &mut dyn FnMut() -> String,
) -> Fmi2Component {
    match instance {
        Ok(instance) => {
            instance.log_call(&mut || format!("{} -> {}", describe(), instance.identifier()));
            logger.flush();
            let (sink, messages) = (instance.logger().sink(), instance.logger().take_messages());
            let c = Handle::into_component(instance);
            for (status, category, message) in messages {
                sink.send(status, category, &message);
            }
            c
        }
        Err(message) => {
            logger.log(Fmi2Status::Error, Category::Error, &message);
            logger.flush();
            std::ptr::null_mut()
        }
    }
}

/// Free an instance (NULL is ignored; a pointer that is not an instance is reported on stderr).
pub unsafe fn fmi2FreeInstance(c: Fmi2Component) {
    unsafe { free_instance(c, Call::FreeInstance) }
}

/// `fmi2FreeInstance` and `fmi3FreeInstance` (`call`).
pub(crate) unsafe fn free_instance(c: Fmi2Component, call: Call) {
    if c.is_null() {
        return;
    }
    let status = unsafe { with_instance(c, call, String::new, |_| Ok(Fmi2Status::Ok)) };
    if status == Fmi2Status::Ok {
        let released = catch_unwind(AssertUnwindSafe(|| Handle::release(c)));
        if released.is_err() {
            eprintln!("fmu-glue: {}: internal error (panic) while freeing the instance", call.name());
        }
    }
}

/// Switch debug logging, for all categories (`n_categories = 0`) or the named ones.
pub unsafe fn fmi2SetDebugLogging(
    c: Fmi2Component,
    logging_on: Fmi2Boolean,
    n_categories: usize,
    categories: *const Fmi2String,
) -> Fmi2Status {
    unsafe { set_debug_logging(c, Call::SetDebugLogging, logging_on != FMI2_FALSE, n_categories, categories) }
}

/// `fmi2SetDebugLogging` and `fmi3SetDebugLogging` (`call`).
pub(crate) unsafe fn set_debug_logging(
    c: Fmi2Component,
    call: Call,
    logging_on: bool,
    n_categories: usize,
    categories: *const Fmi2String,
) -> Fmi2Status {
    unsafe {
        with_instance(
            c,
            call,
            || format!("loggingOn={logging_on}, nCategories={n_categories}"),
            |inst| {
                let raw = slice_in(categories, n_categories, "categories[]")?;
                let names = raw
                    .iter()
                    .map(|s| string_arg(*s).ok_or_else(|| FmuError::refused("a category name is NULL")))
                    .collect::<Result<Vec<_>, _>>()?;
                ok(inst.set_debug_logging(logging_on, &names))
            },
        )
    }
}

/// Remember the start time and the stop time (when defined); the tolerance is not used by a fixed-step FMU.
pub unsafe fn fmi2SetupExperiment(
    c: Fmi2Component,
    tolerance_defined: Fmi2Boolean,
    tolerance: Fmi2Real,
    start_time: Fmi2Real,
    stop_time_defined: Fmi2Boolean,
    stop_time: Fmi2Real,
) -> Fmi2Status {
    unsafe {
        with_instance(
            c,
            Call::SetupExperiment,
            || {
                format!("toleranceDefined={tolerance_defined}, tolerance={tolerance}, startTime={start_time}, stopTimeDefined={stop_time_defined}, stopTime={stop_time}")
            },
            |inst| ok(inst.setup_experiment(start_time, (stop_time_defined != FMI2_FALSE).then_some(stop_time))),
        )
    }
}

/// Enter initialization mode.
pub unsafe fn fmi2EnterInitializationMode(c: Fmi2Component) -> Fmi2Status {
    unsafe { with_instance(c, Call::EnterInitializationMode, String::new, |inst| ok(inst.enter_initialization_mode())) }
}

/// Check every parameter and build the model; an invalid parameter is named with its value.
pub unsafe fn fmi2ExitInitializationMode(c: Fmi2Component) -> Fmi2Status {
    unsafe { with_instance(c, Call::ExitInitializationMode, String::new, |inst| ok(inst.exit_initialization_mode())) }
}

/// Terminate the simulation run.
pub unsafe fn fmi2Terminate(c: Fmi2Component) -> Fmi2Status {
    unsafe { with_instance(c, Call::Terminate, String::new, |inst| ok(inst.terminate())) }
}

/// Back to `instantiated` with the start values.
pub unsafe fn fmi2Reset(c: Fmi2Component) -> Fmi2Status {
    unsafe { with_instance(c, Call::Reset, String::new, |inst| ok(inst.reset())) }
}

/// Read Real variables.
#[inline]
pub unsafe fn fmi2GetReal(
    c: Fmi2Component,
    vr: *const Fmi2ValueReference,
    nvr: usize,
    value: *mut Fmi2Real,
) -> Fmi2Status {
    unsafe {
        with_instance(
            c,
            Call::GetReal,
            || format!("nvr={nvr}"),
            |inst| {
                let (vrs, out) = (slice_in(vr, nvr, "vr[]")?, slice_out(value, nvr, "value[]")?);
                ok(inst.get_real(vrs, out))
            },
        )
    }
}

/// Read Integer and Enumeration variables.
#[inline]
pub unsafe fn fmi2GetInteger(
    c: Fmi2Component,
    vr: *const Fmi2ValueReference,
    nvr: usize,
    value: *mut Fmi2Integer,
) -> Fmi2Status {
    unsafe {
        with_instance(
            c,
            Call::GetInteger,
            || format!("nvr={nvr}"),
            |inst| {
                let (vrs, out) = (slice_in(vr, nvr, "vr[]")?, slice_out(value, nvr, "value[]")?);
                ok(inst.get_integer(vrs, out))
            },
        )
    }
}

/// Read Boolean variables.
pub unsafe fn fmi2GetBoolean(
    c: Fmi2Component,
    vr: *const Fmi2ValueReference,
    nvr: usize,
    value: *mut Fmi2Boolean,
) -> Fmi2Status {
    unsafe { get_boolean(c, Call::GetBoolean, vr, nvr, value, nvr, |v| if v { FMI2_TRUE } else { FMI2_FALSE }) }
}

/// `fmi2GetBoolean` and `fmi3GetBoolean` (`call`): `n_values` must be `nvr` (every variable is a
/// scalar); `as_c` writes a value as the standard's Boolean.
pub(crate) unsafe fn get_boolean<T>(
    c: Fmi2Component,
    call: Call,
    vr: *const Fmi2ValueReference,
    nvr: usize,
    value: *mut T,
    n_values: usize,
    as_c: fn(bool) -> T,
) -> Fmi2Status {
    unsafe {
        with_instance(
            c,
            call,
            || format!("nvr={nvr}"),
            |inst| {
                let (vrs, out) = (slice_in(vr, nvr, "vr[]")?, slice_out(value, n_values, "values[]")?);
                scalars(nvr, n_values)?;
                let mut values = vec![false; nvr];
                inst.get_boolean(vrs, &mut values)?;
                out.iter_mut().zip(values).for_each(|(o, v)| *o = as_c(v));
                Ok(Fmi2Status::Ok)
            },
        )
    }
}

/// `n_values` values for `nvr` value references: every variable of these FMUs is a scalar, so the two
/// must be equal (FMI 2.0 passes one count for both).
pub(crate) fn scalars(nvr: usize, n_values: usize) -> Result<(), FmuError> {
    if n_values == nvr {
        Ok(())
    } else {
        Err(FmuError::refused(format!(
            "nValues = {n_values} for {nvr} value references: every variable is a scalar (one value each)"
        )))
    }
}

/// Read String variables (valid until the next `fmi2GetString` on this instance).
pub unsafe fn fmi2GetString(
    c: Fmi2Component,
    vr: *const Fmi2ValueReference,
    nvr: usize,
    value: *mut Fmi2String,
) -> Fmi2Status {
    unsafe { get_string(c, Call::GetString, vr, nvr, value, nvr) }
}

/// `fmi2GetString` and `fmi3GetString` (`call`).
pub(crate) unsafe fn get_string(
    c: Fmi2Component,
    call: Call,
    vr: *const Fmi2ValueReference,
    nvr: usize,
    value: *mut Fmi2String,
    n_values: usize,
) -> Fmi2Status {
    unsafe {
        with_instance(
            c,
            call,
            || format!("nvr={nvr}"),
            |inst| {
                let (vrs, out) = (slice_in(vr, nvr, "vr[]")?, slice_out(value, n_values, "values[]")?);
                scalars(nvr, n_values)?;
                let pointers = inst.get_string(vrs)?;
                out.copy_from_slice(&pointers);
                Ok(Fmi2Status::Ok)
            },
        )
    }
}

/// Write Real parameters or inputs (all must be finite).
#[inline]
pub unsafe fn fmi2SetReal(
    c: Fmi2Component,
    vr: *const Fmi2ValueReference,
    nvr: usize,
    value: *const Fmi2Real,
) -> Fmi2Status {
    unsafe {
        with_instance(
            c,
            Call::SetReal,
            || format!("nvr={nvr}"),
            |inst| {
                let (vrs, values) = (slice_in(vr, nvr, "vr[]")?, slice_in(value, nvr, "value[]")?);
                ok(inst.set_real(vrs, values))
            },
        )
    }
}

/// Write Integer or Enumeration parameters.
#[inline]
pub unsafe fn fmi2SetInteger(
    c: Fmi2Component,
    vr: *const Fmi2ValueReference,
    nvr: usize,
    value: *const Fmi2Integer,
) -> Fmi2Status {
    unsafe {
        with_instance(
            c,
            Call::SetInteger,
            || format!("nvr={nvr}"),
            |inst| {
                let (vrs, values) = (slice_in(vr, nvr, "vr[]")?, slice_in(value, nvr, "value[]")?);
                ok(inst.set_integer(vrs, values))
            },
        )
    }
}

/// Write Boolean parameters.
pub unsafe fn fmi2SetBoolean(
    c: Fmi2Component,
    vr: *const Fmi2ValueReference,
    nvr: usize,
    value: *const Fmi2Boolean,
) -> Fmi2Status {
    unsafe { set_boolean(c, Call::SetBoolean, vr, nvr, value, nvr, |v| v != FMI2_FALSE) }
}

/// `fmi2SetBoolean` and `fmi3SetBoolean` (`call`); `from_c` reads the standard's Boolean.
pub(crate) unsafe fn set_boolean<T: Copy>(
    c: Fmi2Component,
    call: Call,
    vr: *const Fmi2ValueReference,
    nvr: usize,
    value: *const T,
    n_values: usize,
    from_c: fn(T) -> bool,
) -> Fmi2Status {
    unsafe {
        with_instance(
            c,
            call,
            || format!("nvr={nvr}"),
            |inst| {
                let (vrs, values) = (slice_in(vr, nvr, "vr[]")?, slice_in(value, n_values, "values[]")?);
                scalars(nvr, n_values)?;
                let values: Vec<bool> = values.iter().map(|v| from_c(*v)).collect();
                ok(inst.set_boolean(vrs, &values))
            },
        )
    }
}

/// Write String variables (none is settable: reports why).
pub unsafe fn fmi2SetString(
    c: Fmi2Component,
    vr: *const Fmi2ValueReference,
    nvr: usize,
    value: *const Fmi2String,
) -> Fmi2Status {
    unsafe { set_string(c, Call::SetString, vr, nvr, value, nvr) }
}

/// `fmi2SetString` and `fmi3SetString` (`call`).
pub(crate) unsafe fn set_string(
    c: Fmi2Component,
    call: Call,
    vr: *const Fmi2ValueReference,
    nvr: usize,
    value: *const Fmi2String,
    n_values: usize,
) -> Fmi2Status {
    unsafe {
        with_instance(
            c,
            call,
            || format!("nvr={nvr}"),
            |inst| {
                let (vrs, _values) = (slice_in(vr, nvr, "vr[]")?, slice_in(value, n_values, "values[]")?);
                scalars(nvr, n_values)?;
                ok(inst.set_string(vrs))
            },
        )
    }
}

/// The FMU state argument as `call`'s standard names it (FMI 3.0 spells it `FMUState`).
fn state_name(call: Call) -> &'static str {
    if call.is_fmi3() {
        "FMUState"
    } else {
        "FMUstate"
    }
}

/// What the FMU state argument points to, named as [`state_name`].
fn state_target(call: Call) -> &'static str {
    if call.is_fmi3() {
        "*FMUState"
    } else {
        "*FMUstate"
    }
}

/// Save the whole state into `*state` (a new state when `*state` is NULL, else overwrite it).
pub unsafe fn fmi2GetFMUstate(c: Fmi2Component, state: *mut Fmi2FmuState) -> Fmi2Status {
    unsafe { get_fmu_state(c, Call::GetFmuState, state) }
}

/// `fmi2GetFMUstate` and `fmi3GetFMUState` (`call`).
pub(crate) unsafe fn get_fmu_state(c: Fmi2Component, call: Call, state: *mut Fmi2FmuState) -> Fmi2Status {
    unsafe {
        with_instance(c, call, String::new, |inst| {
            let slot = out_param(state, state_name(call))?;
            if slot.is_null() {
                *slot = into_state(inst.save_state());
            } else {
                let saved = saved_state(*slot, state_target(call))?;
                inst.save_state_into(saved);
            }
            inst.logger().log(Fmi2Status::Ok, Category::Events, &format!("FMU state saved at t = {} s", inst.time()));
            Ok(Fmi2Status::Ok)
        })
    }
}

/// Restore a state saved by `fmi2GetFMUstate` or `fmi2DeSerializeFMUstate` of the same FMU.
pub unsafe fn fmi2SetFMUstate(c: Fmi2Component, state: Fmi2FmuState) -> Fmi2Status {
    unsafe { set_fmu_state(c, Call::SetFmuState, state) }
}

/// `fmi2SetFMUstate` and `fmi3SetFMUState` (`call`).
pub(crate) unsafe fn set_fmu_state(c: Fmi2Component, call: Call, state: Fmi2FmuState) -> Fmi2Status {
    unsafe {
        with_instance(c, call, String::new, |inst| {
            let saved = saved_state(state, state_name(call))?;
            ok(inst.restore_state(saved))
        })
    }
}

/// Free a saved state and set `*state` to NULL (a NULL `*state` is a no-op).
pub unsafe fn fmi2FreeFMUstate(c: Fmi2Component, state: *mut Fmi2FmuState) -> Fmi2Status {
    unsafe { free_fmu_state(c, Call::FreeFmuState, state) }
}

/// `fmi2FreeFMUstate` and `fmi3FreeFMUState` (`call`).
pub(crate) unsafe fn free_fmu_state(c: Fmi2Component, call: Call, state: *mut Fmi2FmuState) -> Fmi2Status {
    unsafe {
        with_instance(c, call, String::new, |_inst| {
            let slot = out_param(state, state_name(call))?;
            if !slot.is_null() {
                saved_state(*slot, state_target(call))?;
                release_state(*slot);
                *slot = std::ptr::null_mut();
            }
            Ok(Fmi2Status::Ok)
        })
    }
}

/// Size in bytes of the serialised state.
pub unsafe fn fmi2SerializedFMUstateSize(c: Fmi2Component, state: Fmi2FmuState, size: *mut usize) -> Fmi2Status {
    unsafe { serialized_fmu_state_size(c, Call::SerializedFmuStateSize, state, size) }
}

/// `fmi2SerializedFMUstateSize` and `fmi3SerializedFMUStateSize` (`call`).
pub(crate) unsafe fn serialized_fmu_state_size(
    c: Fmi2Component,
    call: Call,
    state: Fmi2FmuState,
    size: *mut usize,
) -> Fmi2Status {
    unsafe {
        with_instance(c, call, String::new, |inst| {
            let saved = saved_state(state, state_name(call))?;
            let out = out_param(size, "size")?;
            *out = serialized(inst, saved)?;
            Ok(Fmi2Status::Ok)
        })
    }
}

/// Write the serialised state into `buffer` of `size` bytes (at least `fmi2SerializedFMUstateSize`).
pub unsafe fn fmi2SerializeFMUstate(
    c: Fmi2Component,
    state: Fmi2FmuState,
    buffer: *mut Fmi2Byte,
    size: usize,
) -> Fmi2Status {
    unsafe { serialize_fmu_state(c, Call::SerializeFmuState, state, buffer as *mut u8, size) }
}

/// `fmi2SerializeFMUstate` and `fmi3SerializeFMUState` (`call`).
pub(crate) unsafe fn serialize_fmu_state(
    c: Fmi2Component,
    call: Call,
    state: Fmi2FmuState,
    buffer: *mut u8,
    size: usize,
) -> Fmi2Status {
    unsafe {
        with_instance(
            c,
            call,
            || format!("size={size}"),
            |inst| {
                let saved = saved_state(state, state_name(call))?;
                let needed = serialized(inst, saved)?;
                if size < needed {
                    return Err(FmuError::refused(format!(
                        "buffer of {size} bytes is too small: the state needs {needed} ({})",
                        if call.is_fmi3() { "fmi3SerializedFMUStateSize" } else { "fmi2SerializedFMUstateSize" }
                    )));
                }
                let out = slice_out(buffer, needed, "serializedState[]")?;
                out.copy_from_slice(saved.serialized.as_deref().unwrap_or_default());
                Ok(Fmi2Status::Ok)
            },
        )
    }
}

/// Read a serialised state of this FMU into `*state` (new when `*state` is NULL, else overwritten).
pub unsafe fn fmi2DeSerializeFMUstate(
    c: Fmi2Component,
    buffer: *const Fmi2Byte,
    size: usize,
    state: *mut Fmi2FmuState,
) -> Fmi2Status {
    unsafe { deserialize_fmu_state(c, Call::DeSerializeFmuState, buffer as *const u8, size, state) }
}

/// `fmi2DeSerializeFMUstate` and `fmi3DeserializeFMUState` (`call`).
pub(crate) unsafe fn deserialize_fmu_state(
    c: Fmi2Component,
    call: Call,
    buffer: *const u8,
    size: usize,
    state: *mut Fmi2FmuState,
) -> Fmi2Status {
    unsafe {
        with_instance(
            c,
            call,
            || format!("size={size}"),
            |inst| {
                let bytes = slice_in(buffer, size, "serializedState[]")?;
                let slot = out_param(state, state_name(call))?;
                let fresh = inst.deserialize_state(bytes)?;
                if slot.is_null() {
                    *slot = into_state(fresh);
                } else {
                    let saved = saved_state(*slot, state_target(call))?;
                    *saved = fresh;
                }
                Ok(Fmi2Status::Ok)
            },
        )
    }
}

/// The one path of every function this FMU does not provide: the instance and the state machine are
/// checked, then the call is refused with `reason` (the capability flag or the interface that says so).
pub(crate) unsafe fn not_provided(c: Fmi2Component, call: Call, reason: &'static str) -> Fmi2Status {
    let refuse = |_: &mut dyn DynInstance| Err(FmuError::refused(format!("not provided by this FMU: {reason}")));
    unsafe { with_instance(c, call, String::new, refuse) }
}

/// The functions this FMU does not provide, from one table per standard (`name Call "reason" (arguments);`,
/// the arguments unread): each goes through [`not_provided`] and returns the standard's status type.
macro_rules! not_provided_functions {
    ($status:ty; $($name:ident $call:ident $reason:literal ($($arg:ident: $ty:ty),* $(,)?);)+) => {$(
        #[doc = concat!("Not provided: ", $reason, ".")]
        pub unsafe fn $name(c: $crate::ffi::types::Fmi2Component, $($arg: $ty),*) -> $status {
            $(let _ = $arg;)*
            <$status>::from(unsafe { $crate::ffi::exports::not_provided(c, $crate::state_machine::Call::$call, $reason) })
        }
    )+};
}
pub(crate) use not_provided_functions;

not_provided_functions! { Fmi2Status;
    fmi2GetDirectionalDerivative GetDirectionalDerivative "providesDirectionalDerivative = false" (
        v_unknown: *const Fmi2ValueReference, n_unknown: usize, v_known: *const Fmi2ValueReference, n_known: usize,
        dv_known: *const Fmi2Real, dv_unknown: *mut Fmi2Real,
    );
    fmi2SetRealInputDerivatives SetRealInputDerivatives "canInterpolateInputs = false: inputs are held over a step" (
        vr: *const Fmi2ValueReference, nvr: usize, order: *const Fmi2Integer, value: *const Fmi2Real,
    );
    fmi2GetRealOutputDerivatives GetRealOutputDerivatives "maxOutputDerivativeOrder = 0" (
        vr: *const Fmi2ValueReference, nvr: usize, order: *const Fmi2Integer, value: *mut Fmi2Real,
    );
}

/// One communication step from `t` over `h` (checked against the FMU's time and step rules).
#[inline]
pub unsafe fn fmi2DoStep(
    c: Fmi2Component,
    current_communication_point: Fmi2Real,
    communication_step_size: Fmi2Real,
    _no_set_fmu_state_prior_to_current_point: Fmi2Boolean,
) -> Fmi2Status {
    let (t, h) = (current_communication_point, communication_step_size);
    unsafe {
        with_instance(
            c,
            Call::DoStep,
            || format!("currentCommunicationPoint={t}, communicationStepSize={h}"),
            |inst| ok(inst.do_step(t, h)),
        )
    }
}

/// Only allowed in `stepInProgress`, which this FMU never enters: always an illegal call.
pub unsafe fn fmi2CancelStep(c: Fmi2Component) -> Fmi2Status {
    unsafe { with_instance(c, Call::CancelStep, String::new, |_| Ok(Fmi2Status::Ok)) }
}

fn no_async_status(kind: c_int) -> FmuError {
    FmuError::discard(format!(
        "status kind {kind} is not available: fmi2DoStep runs synchronously and never returns fmi2Pending"
    ))
}

/// `fmi2DoStepStatus`: never pending, so fmi2Discard.
pub unsafe fn fmi2GetStatus(c: Fmi2Component, kind: c_int, value: *mut Fmi2Status) -> Fmi2Status {
    unsafe {
        with_instance(
            c,
            Call::GetStatus,
            || format!("kind={kind}"),
            |_| {
                out_param(value, "value")?;
                Err(no_async_status(kind))
            },
        )
    }
}

/// `fmi2LastSuccessfulTime`: the FMU's current time.
pub unsafe fn fmi2GetRealStatus(c: Fmi2Component, kind: c_int, value: *mut Fmi2Real) -> Fmi2Status {
    unsafe {
        with_instance(
            c,
            Call::GetRealStatus,
            || format!("kind={kind}"),
            |inst| {
                let out = out_param(value, "value")?;
                if kind != FMI2_LAST_SUCCESSFUL_TIME {
                    return Err(no_async_status(kind));
                }
                *out = inst.time();
                Ok(Fmi2Status::Ok)
            },
        )
    }
}

/// No Integer status kinds exist: fmi2Discard.
pub unsafe fn fmi2GetIntegerStatus(c: Fmi2Component, kind: c_int, value: *mut Fmi2Integer) -> Fmi2Status {
    unsafe {
        with_instance(
            c,
            Call::GetIntegerStatus,
            || format!("kind={kind}"),
            |_| {
                out_param(value, "value")?;
                Err(no_async_status(kind))
            },
        )
    }
}

/// `fmi2Terminated`: false (the FMU never asks to stop).
pub unsafe fn fmi2GetBooleanStatus(c: Fmi2Component, kind: c_int, value: *mut Fmi2Boolean) -> Fmi2Status {
    unsafe {
        with_instance(
            c,
            Call::GetBooleanStatus,
            || format!("kind={kind}"),
            |_| {
                let out = out_param(value, "value")?;
                if kind != FMI2_TERMINATED {
                    return Err(no_async_status(kind));
                }
                *out = FMI2_FALSE;
                Ok(Fmi2Status::Ok)
            },
        )
    }
}

/// `fmi2PendingStatus`: never pending, so fmi2Discard.
pub unsafe fn fmi2GetStringStatus(c: Fmi2Component, kind: c_int, value: *mut Fmi2String) -> Fmi2Status {
    unsafe {
        with_instance(
            c,
            Call::GetStringStatus,
            || format!("kind={kind}"),
            |_| {
                out_param(value, "value")?;
                Err(no_async_status(kind))
            },
        )
    }
}
