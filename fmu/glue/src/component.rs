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

/// Declares [`DynInstance`]: the methods of the two lists (`&mut self` ones, then `&self` ones), each
/// implemented for every [`Instance`] as the `Instance` method of the same name, and the methods written
/// out (`own`, with their implementations in `implemented`).
macro_rules! dyn_instance {
    (
        mut { $($m:ident($($ma:ident: $mt:ty),*) $(-> $mr:ty)?;)* }
        ref { $($r:ident($($ra:ident: $rt:ty),*) $(-> $rr:ty)?;)* }
        own { $($own:tt)* }
        implemented { $($implemented:tt)* }
    ) => {
        /// What the C ABI needs of an instance, whatever its model: [`Instance`]'s methods, object-safe.
        #[allow(missing_docs)] // each listed method is the `Instance` method of the same name
        pub trait DynInstance {
            $(fn $m(&mut self, $($ma: $mt),*) $(-> $mr)?;)*
            $(fn $r(&self, $($ra: $rt),*) $(-> $rr)?;)*
            $($own)*
        }

        impl<M: Model> DynInstance for Instance<M> {
            $(fn $m(&mut self, $($ma: $mt),*) $(-> $mr)? { Instance::$m(self, $($ma),*) })*
            $(fn $r(&self, $($ra: $rt),*) $(-> $rr)? { Instance::$r(self, $($ra),*) })*
            $($implemented)*
        }
    };
}

dyn_instance! {
    mut {
        fatal(call: Call, what: &str) -> Fmi2Status;
        set_debug_logging(logging_on: bool, categories: &[String]) -> CallResult;
        setup_experiment(start_time: f64, stop_time: Option<f64>) -> CallResult;
        enter_initialization_mode() -> CallResult;
        exit_initialization_mode() -> CallResult;
        terminate() -> CallResult;
        reset() -> CallResult;
        do_step(t: f64, h: f64) -> CallResult;
        get_real(vrs: &[u32], out: &mut [f64]) -> CallResult;
        get_integer(vrs: &[u32], out: &mut [i32]) -> CallResult;
        get_boolean(vrs: &[u32], out: &mut [bool]) -> CallResult;
        get_string(vrs: &[u32]) -> CallResult<Vec<*const std::ffi::c_char>>;
        set_real(vrs: &[u32], values: &[f64]) -> CallResult;
        set_integer(vrs: &[u32], values: &[i32]) -> CallResult;
        set_boolean(vrs: &[u32], values: &[bool]) -> CallResult;
        set_string(vrs: &[u32]) -> CallResult;
    }
    ref {
        mode() -> Mode;
        time() -> f64;
        logger() -> &Logger;
        // The error of a get or set of `vrs` as a type no variable of this FMU has (FMI 3.0's `Float32`,
        // `Int8`, ...): Ok for none, else the error naming the first (unknown, or of another type).
        refuse_type(vrs: &[u32], type_name: &str) -> CallResult;
        // Log under `logCalls`, formatting only when that category is on.
        log_call(describe: &mut dyn FnMut() -> String);
    }
    own {
        /// The model's identifier.
        fn identifier(&self) -> String;
        /// `fmi2GetFMUstate`: a saved state of everything.
        fn save_state(&self) -> SavedState;
        /// `fmi2SetFMUstate`.
        fn restore_state(&mut self, saved: &SavedState) -> CallResult;
        /// `fmi2SerializeFMUstate`.
        fn serialize_state(&self, saved: &SavedState) -> CallResult<Vec<u8>>;
        /// `fmi2DeSerializeFMUstate`.
        fn deserialize_state(&self, bytes: &[u8]) -> CallResult<SavedState>;
        /// The start of every guarded call: [`DynInstance::log_call`], then the state machine
        /// ([`Instance::check`]).
        /// (One virtual call instead of two: the C ABI's per-call cost is a handful of these.)
        fn begin(&self, call: Call, describe: &mut dyn FnMut() -> String) -> CallResult;
        /// The end of every guarded call: the status of `result`, logged if an error ([`Instance::finish`]),
        /// and whether messages wait for the host ([`Logger::take_messages`]); a call that logged nothing
        /// (the usual one) moves no queue.
        fn end(&mut self, call: Call, result: CallResult<Fmi2Status>) -> (Fmi2Status, bool);
    }
    implemented {
        fn identifier(&self) -> String {
            self.model().info().identifier
        }
        fn save_state(&self) -> SavedState {
            SavedState::new::<M>(DynInstance::identifier(self), self.snapshot())
        }
        fn restore_state(&mut self, saved: &SavedState) -> CallResult {
            self.restore(saved.snapshot::<M>(&DynInstance::identifier(self))?)
        }
        fn serialize_state(&self, saved: &SavedState) -> CallResult<Vec<u8>> {
            Instance::<M>::serialize(saved.snapshot::<M>(&DynInstance::identifier(self))?)
        }
        fn deserialize_state(&self, bytes: &[u8]) -> CallResult<SavedState> {
            Ok(SavedState::new::<M>(DynInstance::identifier(self), self.deserialize(bytes)?))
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
    let ours = guid(&model) == guid_given;
    Ok(ours.then(|| Box::new(Instance::new(guid_given, logger.clone(), resources, model)) as Box<dyn DynInstance>))
}

fn describe_as<M: Model>(resources: Option<&Path>) -> Result<(String, String), ModelError> {
    let model = M::instantiate(resources)?;
    Ok((guid(&model), model.info().identifier))
}

/// Why no instance was made: the models' own errors (`problems`, worded in the host's standard), and the
/// GUIDs the binary serves when none is the host's.
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
#[non_exhaustive]
pub enum InstantiateError {
    /// The one model served could not be built.
    #[error("{function}: {}", problems.join("; "))]
    Model {
        /// The instantiation function, as the host's standard names it.
        function: &'static str,
        /// What its model said.
        problems: Vec<String>,
    },
    /// No model served has the GUID given.
    #[error(
        "{function}: GUID {given} is not one of this binary's: {} (modelDescription.xml and binary do not match){}",
        if served.is_empty() { "none could be built".to_string() } else { served.join(", ") },
        problems.iter().map(|p| format!("; {p}")).collect::<String>()
    )]
    UnknownGuid {
        /// The instantiation function.
        function: &'static str,
        /// The GUID the host gave.
        given: String,
        /// `GUID (identifier)` of every model that could be built.
        served: Vec<String>,
        /// What the models that could not be built said.
        problems: Vec<String>,
    },
}

/// The instance of whichever `served` model has the host's GUID. With one model served, its own error
/// (e.g. MuJoCo's text for a broken model) is the message; otherwise the message lists the GUIDs served.
pub fn instantiate(
    served: &[Served],
    guid_given: &str,
    resources: Option<&Path>,
    logger: &Logger,
) -> Result<Box<dyn DynInstance>, InstantiateError> {
    // The function instantiating, as the host's standard names it.
    let function = if logger.is_fmi3() { "fmi3InstantiateCoSimulation" } else { "fmi2Instantiate" };
    let mut problems = Vec::new();
    for s in served {
        match (s.instantiate)(guid_given, resources, logger) {
            Ok(Some(instance)) => return Ok(instance),
            Ok(None) => {}
            Err(e) => problems.push(e.worded(logger.is_fmi3())),
        }
    }
    if served.len() == 1 && !problems.is_empty() {
        return Err(InstantiateError::Model { function, problems });
    }
    let known =
        served.iter().filter_map(|s| (s.describe)(resources).ok()).map(|(g, id)| format!("{g} ({id})")).collect();
    Err(InstantiateError::UnknownGuid { function, given: guid_given.to_string(), served: known, problems })
}

/// Serialise (or reuse the cached serialisation of) a saved state; returns its size.
pub fn serialized(inst: &dyn DynInstance, saved: &mut SavedState) -> CallResult<usize> {
    if saved.serialized.is_none() {
        let bytes = inst.serialize_state(saved)?;
        saved.serialized = Some(bytes);
    }
    Ok(saved.serialized.as_ref().map_or(0, Vec::len))
}
