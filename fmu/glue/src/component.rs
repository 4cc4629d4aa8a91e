//! The instance behind an `fmi2Component`, with its model type erased, and the saved states behind an
//! `fmi2FMUstate`.
//!
//! A shared library may serve several models (the `fosmc-fmu` library serves the controller and the
//! plant; its archives carry the same binary). `fmi2Instantiate` asks each model type it serves for an
//! instance from the FMU's resources and keeps the one whose GUID is the host's, so a
//! `modelDescription.xml` of one FMU can never drive another. The C ABI ([`crate::ffi`]) then talks to
//! it through [`DynInstance`].

use std::path::Path;

use crate::description::guid;
use crate::ffi::types::Fmi2Status;
use crate::instance::{CallResult, Instance};
use crate::logging::Logger;
use crate::model::{Model, ModelError};
use crate::state::SavedState;
use crate::state_machine::{Call, Mode};

/// What the C ABI needs of an instance, whatever its model: [`Instance`]'s methods, object-safe.
#[allow(missing_docs)] // each method is the `Instance` method of the same name
pub trait DynInstance {
    fn identifier(&self) -> String;
    fn mode(&self) -> Mode;
    fn time(&self) -> f64;
    fn logger(&self) -> &Logger;
    fn fatal(&mut self, call: Call, what: &str) -> Fmi2Status;
    fn set_debug_logging(&mut self, logging_on: bool, categories: &[String]) -> CallResult;
    fn setup_experiment(&mut self, start_time: f64, stop_time: Option<f64>) -> CallResult;
    fn enter_initialization_mode(&mut self) -> CallResult;
    fn exit_initialization_mode(&mut self) -> CallResult;
    fn terminate(&mut self) -> CallResult;
    fn reset(&mut self) -> CallResult;
    fn do_step(&mut self, t: f64, h: f64) -> CallResult;
    fn get_real(&mut self, vrs: &[u32], out: &mut [f64]) -> CallResult;
    fn get_integer(&mut self, vrs: &[u32], out: &mut [i32]) -> CallResult;
    fn get_boolean(&mut self, vrs: &[u32], out: &mut [bool]) -> CallResult;
    fn get_string(&mut self, vrs: &[u32]) -> CallResult<Vec<*const std::ffi::c_char>>;
    fn set_real(&mut self, vrs: &[u32], values: &[f64]) -> CallResult;
    fn set_integer(&mut self, vrs: &[u32], values: &[i32]) -> CallResult;
    fn set_boolean(&mut self, vrs: &[u32], values: &[bool]) -> CallResult;
    fn set_string(&mut self, vrs: &[u32]) -> CallResult;
    /// The error of a get or set of `vrs` as a type no variable of this FMU has (FMI 3.0's `Float32`,
    /// `Int8`, ...): Ok for none, else the error naming the first (unknown, or of another type).
    fn refuse_type(&self, vrs: &[u32], type_name: &str) -> CallResult;
    /// `fmi2GetFMUstate` into a new saved state.
    fn save_state(&self) -> SavedState;
    /// `fmi2GetFMUstate` into an existing one.
    fn save_state_into(&self, saved: &mut SavedState);
    /// `fmi2SetFMUstate`.
    fn restore_state(&mut self, saved: &SavedState) -> CallResult;
    /// `fmi2SerializeFMUstate`.
    fn serialize_state(&self, saved: &SavedState) -> CallResult<Vec<u8>>;
    /// `fmi2DeSerializeFMUstate`.
    fn deserialize_state(&self, bytes: &[u8]) -> CallResult<SavedState>;
    /// Log under `logCalls`, formatting only when that category is on.
    fn log_call(&self, describe: &mut dyn FnMut() -> String);
    /// The start of every guarded call: [`DynInstance::log_call`], then the state machine
    /// ([`Instance::check`]).
    /// (One virtual call instead of two: the C ABI's per-call cost is a handful of these.)
    fn begin(&self, call: Call, describe: &mut dyn FnMut() -> String) -> CallResult;
    /// The end of every guarded call: the status of `result`, logged if an error ([`Instance::finish`]),
    /// and whether messages wait for the host ([`Logger::take_messages`]); a call that logged nothing
    /// (the usual one) moves no queue.
    fn end(&mut self, call: Call, result: CallResult<Fmi2Status>) -> (Fmi2Status, bool);
}

impl<M: Model> DynInstance for Instance<M> {
    fn identifier(&self) -> String {
        self.model().info().identifier
    }
    fn mode(&self) -> Mode {
        Instance::mode(self)
    }
    fn time(&self) -> f64 {
        Instance::time(self)
    }
    fn logger(&self) -> &Logger {
        Instance::logger(self)
    }
    fn fatal(&mut self, call: Call, what: &str) -> Fmi2Status {
        Instance::fatal(self, call, what)
    }
    fn set_debug_logging(&mut self, logging_on: bool, categories: &[String]) -> CallResult {
        Instance::set_debug_logging(self, logging_on, categories)
    }
    fn setup_experiment(&mut self, start_time: f64, stop_time: Option<f64>) -> CallResult {
        Instance::setup_experiment(self, start_time, stop_time)
    }
    fn enter_initialization_mode(&mut self) -> CallResult {
        Instance::enter_initialization_mode(self)
    }
    fn exit_initialization_mode(&mut self) -> CallResult {
        Instance::exit_initialization_mode(self)
    }
    fn terminate(&mut self) -> CallResult {
        Instance::terminate(self)
    }
    fn reset(&mut self) -> CallResult {
        Instance::reset(self)
    }
    fn do_step(&mut self, t: f64, h: f64) -> CallResult {
        Instance::do_step(self, t, h)
    }
    fn get_real(&mut self, vrs: &[u32], out: &mut [f64]) -> CallResult {
        Instance::get_real(self, vrs, out)
    }
    fn get_integer(&mut self, vrs: &[u32], out: &mut [i32]) -> CallResult {
        Instance::get_integer(self, vrs, out)
    }
    fn get_boolean(&mut self, vrs: &[u32], out: &mut [bool]) -> CallResult {
        Instance::get_boolean(self, vrs, out)
    }
    fn get_string(&mut self, vrs: &[u32]) -> CallResult<Vec<*const std::ffi::c_char>> {
        Instance::get_string(self, vrs)
    }
    fn set_real(&mut self, vrs: &[u32], values: &[f64]) -> CallResult {
        Instance::set_real(self, vrs, values)
    }
    fn set_integer(&mut self, vrs: &[u32], values: &[i32]) -> CallResult {
        Instance::set_integer(self, vrs, values)
    }
    fn set_boolean(&mut self, vrs: &[u32], values: &[bool]) -> CallResult {
        Instance::set_boolean(self, vrs, values)
    }
    fn set_string(&mut self, vrs: &[u32]) -> CallResult {
        Instance::set_string(self, vrs)
    }
    fn refuse_type(&self, vrs: &[u32], type_name: &str) -> CallResult {
        Instance::refuse_type(self, vrs, type_name)
    }
    fn save_state(&self) -> SavedState {
        SavedState::new::<M>(DynInstance::identifier(self), self.snapshot())
    }
    fn save_state_into(&self, saved: &mut SavedState) {
        saved.replace::<M>(DynInstance::identifier(self), self.snapshot());
    }
    fn restore_state(&mut self, saved: &SavedState) -> CallResult {
        let snapshot = saved.snapshot::<M>(&DynInstance::identifier(self))?.clone();
        self.restore(&snapshot)
    }
    fn serialize_state(&self, saved: &SavedState) -> CallResult<Vec<u8>> {
        Instance::<M>::serialize(saved.snapshot::<M>(&DynInstance::identifier(self))?)
    }
    fn deserialize_state(&self, bytes: &[u8]) -> CallResult<SavedState> {
        Ok(SavedState::new::<M>(DynInstance::identifier(self), self.deserialize(bytes)?))
    }
    fn log_call(&self, describe: &mut dyn FnMut() -> String) {
        Instance::log_call(self, describe)
    }
    fn begin(&self, call: Call, describe: &mut dyn FnMut() -> String) -> CallResult {
        Instance::log_call(self, describe);
        Instance::check(self, call)
    }
    fn end(&mut self, call: Call, result: CallResult<Fmi2Status>) -> (Fmi2Status, bool) {
        let status = Instance::finish(self, call, result);
        (status, Instance::logger(self).has_messages())
    }
}

/// Instantiate a model from its resources for the host's GUID (see [`Served::instantiate`]).
pub type InstantiateFn = fn(&str, Option<&Path>, &Logger) -> Result<Option<Box<dyn DynInstance>>, ModelError>;
/// The GUID and identifier of the model built from its resources.
pub type DescribeFn = fn(Option<&Path>) -> Result<(String, String), ModelError>;

/// One model type a shared library serves: how `fmi2Instantiate` makes an instance of it.
pub struct Served {
    /// Try to instantiate from `resources` for the host's GUID: `Ok(None)` when the model's GUID is not
    /// the one given, `Err` when the model cannot be built at all (e.g. a broken MJCF).
    pub instantiate: InstantiateFn,
    /// The GUID and identifier of the model built from `resources` (for the error listing the GUIDs a
    /// binary serves).
    pub describe: DescribeFn,
    /// [`Model::NEEDS_RESOURCES`].
    pub needs_resources: bool,
}

impl Served {
    /// The entry of model `M`.
    pub const fn of<M: Model>() -> Served {
        Served { instantiate: instantiate_as::<M>, describe: describe_as::<M>, needs_resources: M::NEEDS_RESOURCES }
    }
}

fn instantiate_as<M: Model>(
    guid_given: &str,
    resources: Option<&Path>,
    logger: &Logger,
) -> Result<Option<Box<dyn DynInstance>>, ModelError> {
    let model = M::instantiate(resources)?;
    if guid(&model) != guid_given {
        return Ok(None);
    }
    Ok(Some(Box::new(Instance::new(guid_given, logger.clone(), resources, model))))
}

fn describe_as<M: Model>(resources: Option<&Path>) -> Result<(String, String), ModelError> {
    let model = M::instantiate(resources)?;
    Ok((guid(&model), model.info().identifier))
}

/// The instance of whichever `served` model has the host's GUID. With one model served, its own error
/// (e.g. MuJoCo's text for a broken model) is the message; otherwise the message lists the GUIDs served.
pub fn instantiate(
    served: &[Served],
    guid_given: &str,
    resources: Option<&Path>,
    logger: &Logger,
) -> Result<Box<dyn DynInstance>, String> {
    // The function instantiating, as the host's standard names it.
    let function = if logger.is_fmi3() { "fmi3InstantiateCoSimulation" } else { "fmi2Instantiate" };
    let mut problems = Vec::new();
    for s in served {
        match (s.instantiate)(guid_given, resources, logger) {
            Ok(Some(instance)) => return Ok(instance),
            Ok(None) => {}
            Err(e) => problems.push(e.0),
        }
    }
    if served.len() == 1 && !problems.is_empty() {
        return Err(format!("{function}: {}", problems.join("; ")));
    }
    let known: Vec<String> =
        served.iter().filter_map(|s| (s.describe)(resources).ok()).map(|(g, id)| format!("{g} ({id})")).collect();
    let mut message = format!(
        "{function}: GUID {guid_given} is not one of this binary's: {} (modelDescription.xml and binary do not match)",
        if known.is_empty() { "none could be built".to_string() } else { known.join(", ") }
    );
    if !problems.is_empty() {
        message.push_str(&format!("; {}", problems.join("; ")));
    }
    Err(message)
}

/// Serialise (or reuse the cached serialisation of) a saved state; returns its size.
pub fn serialized(inst: &dyn DynInstance, saved: &mut SavedState) -> CallResult<usize> {
    if saved.serialized.is_none() {
        let bytes = inst.serialize_state(saved)?;
        saved.serialized = Some(bytes);
    }
    Ok(saved.serialized.as_ref().map_or(0, Vec::len))
}
