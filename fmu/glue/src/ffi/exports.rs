//! The bodies of the FMI 2.0 and FMI 3.0 Co-Simulation functions, each written once for both standards.
//! [`crate::export_fmi2!`] and [`crate::export_fmi3!`] hold one table per standard: each function's C
//! signature and the body it runs here with its own [`Call`]; the tables make the rows a cdylib's
//! unprefixed `extern "C"` symbols and convert the status to the standard's type. Every body goes through
//! [`with_instance`] (the instance, the state machine, panics, the messages). What differs between the
//! standards is read from the call ([`Call::is_fmi3`]: the arguments' names) or passed in by the table
//! (Booleans); the functions this FMU does not provide go through [`not_provided`], with the reason the
//! capability flags give.
#![allow(clippy::missing_safety_doc)] // every function: arguments as the FMI standards specify them

use std::ffi::c_int;
use std::panic::{catch_unwind, AssertUnwindSafe};
use std::path::PathBuf;

use super::guard::{
    into_state, out_param, release_state, saved_state, slice_in, slice_out, string_arg, with_instance, Handle,
};
use super::types::*;
use crate::component::{instantiate, serialized, DynInstance, Served};
use crate::instance::{CallResult, FmuError};
use crate::logging::{Category, Logger};
use crate::state::SavedState;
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
    // Each `%` is followed by two hexadecimal digits, the byte they stand for; `at` is where it stands in
    // the path.
    let mut parts = path.split('%');
    let mut decoded = parts.next().unwrap_or_default().as_bytes().to_vec();
    let mut at = decoded.len();
    for part in parts {
        let byte = part.get(..2).and_then(|h| u8::from_str_radix(h, 16).ok());
        decoded.push(byte.ok_or_else(|| ResourceError::Escape { uri: uri_owned(), at })?);
        decoded.extend_from_slice(&part.as_bytes()[2..]);
        at += 1 + part.len();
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

/// The resources folder FMI 3.0's `resourcePath` names: an absolute path (a file path with a trailing
/// separator, not FMI 2.0's URI).
pub fn resource_path(path: &str) -> Result<PathBuf, ResourceError> {
    let folder = PathBuf::from(path);
    folder.is_absolute().then_some(folder).ok_or_else(|| ResourceError::RelativePath { path: path.to_string() })
}

/// How an instantiation function's standard names it and its arguments, and reads the resource location.
pub struct Instantiation {
    /// The function (`fmi2Instantiate`, `fmi3InstantiateCoSimulation`).
    pub function: &'static str,
    /// The token argument (`fmuGUID`, `instantiationToken`), and its label in the logged call.
    pub token: (&'static str, &'static str),
    /// The resource location argument (`fmuResourceLocation`, `resourcePath`).
    pub location: &'static str,
    /// The folder the location names ([`resource_folder`], [`resource_path`]).
    pub parse: fn(&str) -> Result<PathBuf, ResourceError>,
}

/// Create an instance of whichever `served` model has the token (the GUID of its variable table), with the
/// logger `logger` makes for the instance name. NULL, with the reason logged, for a NULL or empty instance
/// name, what the standard's own `refusal` says (FMI 2.0's Model Exchange, FMI 3.0's Event Mode), a NULL
/// token or one of no model served, a resource location that names no local folder when a served model needs
/// its resources ([`crate::Model::NEEDS_RESOURCES`]; hosts pass all sorts of locations, so for models that
/// need none it is a logged warning), or a model that cannot be built from its resources. A NULL location
/// and a NULL logger are accepted.
pub unsafe fn instantiate_in(
    served: &[Served],
    words: &Instantiation,
    (instance_name, token, location): (Fmi2String, Fmi2String, Fmi2String),
    logger: impl FnOnce(&str) -> Logger,
    refusal: impl FnOnce() -> Option<String>,
) -> Fmi2Component {
    let outcome = catch_unwind(AssertUnwindSafe(|| {
        // SAFETY: the host passes NUL-terminated strings or NULL.
        let (name, token, resources) = unsafe { (string_arg(instance_name), string_arg(token), string_arg(location)) };
        let logger = logger(name.as_deref().unwrap_or("(NULL)"));
        // The reason no instance is made, to the host: the message as it is (`refuse`) or after the
        // function's name (`fail`).
        let refuse = |message: &str| {
            logger.log(Fmi2Status::Error, Category::Error, message);
            logger.flush();
            std::ptr::null_mut()
        };
        let fail = |message: &str| refuse(&format!("{}: {message}", words.function));
        if name.as_deref().is_none_or(str::is_empty) {
            return fail("instanceName is NULL or empty");
        }
        if let Some(message) = refusal() {
            return fail(&message);
        }
        let Some(token) = token else { return fail(&format!("{} is NULL", words.token.0)) };
        let needs_resources = served.iter().any(|s| s.needs_resources);
        let (folder, ignored) = match resources.as_deref().map(words.parse).transpose() {
            Ok(folder) => (folder, None),
            Err(e) if needs_resources => return fail(&e.to_string()),
            Err(e) => (None, Some(e)),
        };
        let instance = match instantiate(served, &token, folder.as_deref(), &logger) {
            Ok(instance) => instance,
            Err(e) => return refuse(&e.to_string()),
        };
        if let Some(e) = ignored {
            let message = format!("{}: {e}: ignored, this FMU needs no resources", words.function);
            logger.log(Fmi2Status::Warning, Category::Warning, &message);
        }
        let describe = || {
            let (name, resources) = (name.clone().unwrap_or_default(), resources.as_deref().unwrap_or("NULL"));
            let (function, label, location) = (words.function, words.token.1, words.location);
            format!("{function}(instanceName={name}, {label}={token}, {location}={resources})")
        };
        instance.log_call(&mut || format!("{} -> {}", describe(), instance.identifier()));
        logger.flush();
        let (sink, messages) = (instance.logger().sink(), instance.logger().take_messages());
        let c = Handle::into_component(instance);
        sink.deliver(messages);
        c
    }));
    outcome.unwrap_or_else(|payload| {
        let what = super::guard::panic_message(payload.as_ref());
        eprintln!("fmu-glue: {}: internal error (panic): {what}", words.function);
        std::ptr::null_mut()
    })
}

/// `fmi2Instantiate`: Co-Simulation only (`fmuType` 1); the logger is the callbacks' (both may be NULL).
pub unsafe fn fmi2_instantiate(
    served: &[Served],
    strings: (Fmi2String, Fmi2String, Fmi2String),
    fmu_type: c_int,
    functions: *const Fmi2CallbackFunctions,
    logging_on: Fmi2Boolean,
) -> Fmi2Component {
    const WORDS: Instantiation = Instantiation {
        function: "fmi2Instantiate",
        token: ("fmuGUID", "GUID"),
        location: "fmuResourceLocation",
        parse: resource_folder,
    };
    let logger = |name: &str| {
        // SAFETY: the host passes a valid callbacks struct or NULL.
        let callbacks = unsafe { functions.as_ref() }.copied();
        let (logger, environment) =
            callbacks.map_or((None, std::ptr::null_mut()), |f| (f.logger, f.component_environment));
        Logger::new(logger, environment, name, logging_on != FMI2_FALSE)
    };
    let refusal = || {
        (fmu_type != FMI2_CO_SIMULATION)
            .then(|| format!("fmuType = {fmu_type}: this FMU implements Co-Simulation (1) only"))
    };
    unsafe { instantiate_in(served, &WORDS, strings, logger, refusal) }
}

/// `fmi2FreeInstance` and `fmi3FreeInstance` (`call`): NULL is ignored; a pointer that is not an instance
/// is reported on stderr.
pub unsafe fn free_instance(c: Fmi2Component, call: Call) {
    if c.is_null() {
        return;
    }
    let status = unsafe { with_instance(c, call, String::new, |_| Ok(Fmi2Status::Ok)) };
    if status == Fmi2Status::Ok && catch_unwind(AssertUnwindSafe(|| Handle::release(c))).is_err() {
        eprintln!("fmu-glue: {}: internal error (panic) while freeing the instance", call.name());
    }
}

/// Switch debug logging, for all categories (`n_categories = 0`) or the named ones.
pub unsafe fn set_debug_logging(
    c: Fmi2Component,
    call: Call,
    logging_on: bool,
    n_categories: usize,
    categories: *const Fmi2String,
) -> Fmi2Status {
    let describe = || format!("loggingOn={logging_on}, nCategories={n_categories}");
    unsafe {
        with_instance(c, call, describe, |inst| {
            let names = slice_in(categories, n_categories, "categories[]")?
                .iter()
                .map(|s| string_arg(*s).ok_or_else(|| FmuError::refused("a category name is NULL")))
                .collect::<Result<Vec<_>, _>>()?;
            ok(inst.set_debug_logging(logging_on, &names))
        })
    }
}

/// FMI 2.0's `fmi2SetupExperiment` (`enter` false) and FMI 3.0's `fmi3EnterInitializationMode` (`enter`
/// true: the same and `fmi2EnterInitializationMode`): the start time and, when defined, the stop time
/// (stepping past it is an error); the tolerance is not used by a fixed-step FMU.
pub unsafe fn setup_experiment(
    c: Fmi2Component,
    call: Call,
    (tolerance_defined, tolerance): (i32, f64),
    start_time: f64,
    (stop_time_defined, stop_time): (i32, f64),
    enter: bool,
) -> Fmi2Status {
    let describe = || {
        format!("toleranceDefined={tolerance_defined}, tolerance={tolerance}, startTime={start_time}, stopTimeDefined={stop_time_defined}, stopTime={stop_time}")
    };
    unsafe {
        with_instance(c, call, describe, |inst| {
            inst.setup_experiment(start_time, (stop_time_defined != 0).then_some(stop_time))?;
            ok(if enter { inst.enter_initialization_mode() } else { Ok(()) })
        })
    }
}

/// A call with no arguments but the instance, running `body` on it (initialization, termination, reset).
#[inline]
pub unsafe fn simple(c: Fmi2Component, call: Call, body: fn(&mut dyn DynInstance) -> CallResult) -> Fmi2Status {
    unsafe { with_instance(c, call, String::new, |inst| ok(body(inst))) }
}

/// What a get and a set share: the value references checked, and `nValues` (FMI 2.0 passes `nvr` for
/// both), then `body` with them and the name of the values' array in `call`'s standard.
#[inline(always)]
unsafe fn get_or_set(
    c: Fmi2Component,
    call: Call,
    (vr, nvr): (*const u32, usize),
    n_values: usize,
    body: impl FnOnce(&mut dyn DynInstance, &[u32], &str) -> CallResult,
) -> Fmi2Status {
    let describe = || format!("{}={nvr}", call.in_standard("nvr", "nValueReferences"));
    unsafe {
        with_instance(c, call, describe, |inst| {
            let vrs = slice_in(vr, nvr, call.in_standard("vr[]", "valueReferences[]"))?;
            // Every variable of these FMUs is a scalar: one value per value reference.
            if n_values != nvr {
                let message = format!(
                    "nValues = {n_values} for {nvr} value references: every variable is a scalar (one value each)"
                );
                return Err(FmuError::refused(message));
            }
            ok(body(inst, vrs, call.in_standard("value[]", "values[]")))
        })
    }
}

/// A get of every base type of both standards (the value references and `nValues` checked as for a set):
/// `read` (the instance's getter of that type) fills `values`.
#[inline(always)]
pub unsafe fn get<T>(
    c: Fmi2Component,
    call: Call,
    vrs: (*const u32, usize),
    (values, n_values): (*mut T, usize),
    read: impl FnOnce(&mut dyn DynInstance, &[u32], &mut [T]) -> CallResult,
) -> Fmi2Status {
    // SAFETY: `values` has as many elements as there are value references (the caller's contract).
    unsafe {
        get_or_set(c, call, vrs, n_values, |inst, vrs, name| read(inst, vrs, slice_out(values, vrs.len(), name)?))
    }
}

/// A set of every base type of both standards, as [`get`]: `write` is the instance's setter of that type.
#[inline(always)]
pub unsafe fn set<T>(
    c: Fmi2Component,
    call: Call,
    vrs: (*const u32, usize),
    (values, n_values): (*const T, usize),
    write: impl FnOnce(&mut dyn DynInstance, &[u32], &[T]) -> CallResult,
) -> Fmi2Status {
    // SAFETY: as in `get`.
    unsafe {
        get_or_set(c, call, vrs, n_values, |inst, vrs, name| write(inst, vrs, slice_in(values, vrs.len(), name)?))
    }
}

/// The getter of Booleans, written as the standard's Boolean by `as_c`.
pub fn read_booleans<T>(as_c: fn(bool) -> T) -> impl FnOnce(&mut dyn DynInstance, &[u32], &mut [T]) -> CallResult {
    move |inst, vrs, out| {
        let mut values = vec![false; vrs.len()];
        inst.get_boolean(vrs, &mut values)?;
        out.iter_mut().zip(values).for_each(|(o, v)| *o = as_c(v));
        Ok(())
    }
}

/// The setter of Booleans, read from the standard's Boolean by `from_c`.
pub fn write_booleans<T: Copy>(from_c: fn(T) -> bool) -> impl FnOnce(&mut dyn DynInstance, &[u32], &[T]) -> CallResult {
    move |inst, vrs, values| inst.set_boolean(vrs, &values.iter().map(|v| from_c(*v)).collect::<Vec<_>>())
}

/// The getter of Strings (valid until the next get of strings on this instance).
pub fn read_strings(inst: &mut dyn DynInstance, vrs: &[u32], out: &mut [Fmi2String]) -> CallResult {
    out.copy_from_slice(&inst.get_string(vrs)?);
    Ok(())
}

/// The names of the FMU state argument and of what it points to, in `call`'s standard (FMI 3.0 spells it
/// `FMUState`).
fn state_names(call: Call) -> (&'static str, &'static str) {
    call.in_standard(("FMUstate", "*FMUstate"), ("FMUState", "*FMUState"))
}

/// Put `fresh` into `*slot`: a new FMU state when it is NULL, else in place of the one it points to
/// (`target`: its name in the messages), checked to be one of this FMU's.
unsafe fn store(slot: &mut Fmi2FmuState, target: &str, fresh: SavedState) -> CallResult {
    if slot.is_null() {
        *slot = into_state(fresh);
    } else {
        // SAFETY: `saved_state` asks the registry of live states before it reads the pointer.
        *unsafe { saved_state(*slot, target) }? = fresh;
    }
    Ok(())
}

/// Save the whole state into `*state` (a new state when `*state` is NULL, else overwrite it).
pub unsafe fn get_fmu_state(c: Fmi2Component, call: Call, state: *mut Fmi2FmuState) -> Fmi2Status {
    let (name, target) = state_names(call);
    unsafe {
        with_instance(c, call, String::new, |inst| {
            store(out_param(state, name)?, target, inst.save_state())?;
            inst.logger().log(Fmi2Status::Ok, Category::Events, &format!("FMU state saved at t = {} s", inst.time()));
            Ok(Fmi2Status::Ok)
        })
    }
}

/// Restore a state saved by a get or a deserialisation of FMU state of the same FMU.
pub unsafe fn set_fmu_state(c: Fmi2Component, call: Call, state: Fmi2FmuState) -> Fmi2Status {
    unsafe {
        with_instance(c, call, String::new, |inst| ok(inst.restore_state(saved_state(state, state_names(call).0)?)))
    }
}

/// Free a saved state and set `*state` to NULL (a NULL `*state` is a no-op).
pub unsafe fn free_fmu_state(c: Fmi2Component, call: Call, state: *mut Fmi2FmuState) -> Fmi2Status {
    let (name, target) = state_names(call);
    unsafe {
        with_instance(c, call, String::new, |_| {
            let slot = out_param(state, name)?;
            if !slot.is_null() {
                saved_state(*slot, target)?;
                release_state(*slot);
                *slot = std::ptr::null_mut();
            }
            Ok(Fmi2Status::Ok)
        })
    }
}

/// Size in bytes of the serialised state.
pub unsafe fn serialized_fmu_state_size(
    c: Fmi2Component,
    call: Call,
    state: Fmi2FmuState,
    size: *mut usize,
) -> Fmi2Status {
    unsafe {
        with_instance(c, call, String::new, |inst| {
            let saved = saved_state(state, state_names(call).0)?;
            *out_param(size, "size")? = serialized(inst, saved)?;
            Ok(Fmi2Status::Ok)
        })
    }
}

/// Write the serialised state into `buffer` of `size` bytes (at least the serialised size).
pub unsafe fn serialize_fmu_state(
    c: Fmi2Component,
    call: Call,
    state: Fmi2FmuState,
    buffer: *mut u8,
    size: usize,
) -> Fmi2Status {
    let describe = || format!("size={size}");
    unsafe {
        with_instance(c, call, describe, |inst| {
            let saved = saved_state(state, state_names(call).0)?;
            let needed = serialized(inst, saved)?;
            if size < needed {
                let size_call = call.in_standard("fmi2SerializedFMUstateSize", "fmi3SerializedFMUStateSize");
                let message = format!("buffer of {size} bytes is too small: the state needs {needed} ({size_call})");
                return Err(FmuError::refused(message));
            }
            let out = slice_out(buffer, needed, "serializedState[]")?;
            out.copy_from_slice(saved.serialized.as_deref().unwrap_or_default());
            Ok(Fmi2Status::Ok)
        })
    }
}

/// Read a serialised state of this FMU into `*state` (new when `*state` is NULL, else overwritten). The
/// bytes are the same in both standards: a state serialised by one is read by the other.
pub unsafe fn deserialize_fmu_state(
    c: Fmi2Component,
    call: Call,
    buffer: *const u8,
    size: usize,
    state: *mut Fmi2FmuState,
) -> Fmi2Status {
    let (name, target) = state_names(call);
    let describe = || format!("size={size}");
    unsafe {
        with_instance(c, call, describe, |inst| {
            let bytes = slice_in(buffer, size, "serializedState[]")?;
            let slot = out_param(state, name)?;
            store(slot, target, inst.deserialize_state(bytes)?)?;
            Ok(Fmi2Status::Ok)
        })
    }
}

/// The one path of every function this FMU does not provide: the instance and the state machine are
/// checked, then the call is refused with `reason` (the capability flag or the interface that says so).
pub unsafe fn not_provided(c: Fmi2Component, call: Call, reason: &'static str) -> Fmi2Status {
    let refuse = |_: &mut dyn DynInstance| Err(FmuError::refused(format!("not provided by this FMU: {reason}")));
    unsafe { with_instance(c, call, String::new, refuse) }
}

/// One communication step from `t` over `h` (checked against the FMU's time and step rules).
#[inline]
pub unsafe fn do_step(c: Fmi2Component, call: Call, t: f64, h: f64) -> Fmi2Status {
    let describe = || format!("currentCommunicationPoint={t}, communicationStepSize={h}");
    unsafe { with_instance(c, call, describe, |inst| ok(inst.do_step(t, h))) }
}

/// The FMI 2.0 status functions (`fmi2Get*Status`): `answer` gives the value of the status `kind`, if it
/// has one (`fmi2LastSuccessfulTime`, `fmi2Terminated`); any other kind is fmi2Discard: `fmi2DoStep` runs
/// synchronously and is never pending.
pub unsafe fn status<T>(
    c: Fmi2Component,
    call: Call,
    kind: c_int,
    value: *mut T,
    answer: impl FnOnce(&mut dyn DynInstance, c_int) -> Option<T>,
) -> Fmi2Status {
    let describe = || format!("kind={kind}");
    unsafe {
        with_instance(c, call, describe, |inst| {
            let out = out_param(value, "value")?;
            *out = answer(inst, kind).ok_or_else(|| {
                FmuError::discard(format!(
                    "status kind {kind} is not available: fmi2DoStep runs synchronously and never returns fmi2Pending"
                ))
            })?;
            Ok(Fmi2Status::Ok)
        })
    }
}
