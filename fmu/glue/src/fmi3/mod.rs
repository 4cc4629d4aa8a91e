//! FMI 3.0 Co-Simulation beside FMI 2.0, from the same variable tables and the same instance: what differs
//! between the standards, written once more.
//!
//! - [`types`]: FMI 3.0's C types where they differ (one-byte Booleans, the log message callback);
//! - [`exports`]: every `fmi3*` function, on the glue's guarded path (the instance, the state machine of
//!   [`crate::state_machine`], the step rules of [`crate::instance::Instance::do_step`]); exported by
//!   [`crate::export_fmi3!`] from the cdylib that also exports the `fmi2*` functions;
//! - [`description`]: the FMI 3.0 `modelDescription.xml` of a variable table;
//! - [`vocabulary`]: messages worded in FMI 2.0's terms, in FMI 3.0's for an FMI 3.0 host.

pub mod description;
pub mod exports;
pub mod types;
pub mod vocabulary;

/// Export the standard unprefixed FMI 3.0 functions (every one of `fmi3Functions.h`) from the cdylib that
/// invokes it, beside [`crate::export_fmi2!`]'s: the same models, picked by the instantiation token at
/// `fmi3InstantiateCoSimulation` (the GUID of FMI 2.0):
///
/// ```ignore
/// fmu_glue::export_fmi3!(ControllerModel, PlantModel);
/// ```
///
/// Every function forwards to [`crate::fmi3::exports`], which checks the pointers, the state machine and
/// catches panics. Invoke it once per cdylib.
#[macro_export]
macro_rules! export_fmi3 {
    ($($model:ty),+ $(,)?) => {
        /// See [`$crate::fmi3::exports::fmi3GetVersion`].
        #[no_mangle]
        pub extern "C" fn fmi3GetVersion() -> *const ::std::ffi::c_char {
            $crate::fmi3::exports::fmi3GetVersion()
        }

        /// See [`$crate::fmi3::exports::fmi3InstantiateCoSimulation`].
        #[no_mangle]
        #[allow(unused_unsafe, clippy::too_many_arguments, clippy::missing_safety_doc)]
        pub unsafe extern "C" fn fmi3InstantiateCoSimulation(instance_name: $crate::fmi3::types::Fmi3String, instantiation_token: $crate::fmi3::types::Fmi3String, resource_path_arg: $crate::fmi3::types::Fmi3String, _visible: $crate::fmi3::types::Fmi3Boolean, logging_on: $crate::fmi3::types::Fmi3Boolean, event_mode_used: $crate::fmi3::types::Fmi3Boolean, _early_return_allowed: $crate::fmi3::types::Fmi3Boolean, required_intermediate_variables: *const $crate::fmi3::types::Fmi3ValueReference, n_required_intermediate_variables: usize, instance_environment: $crate::fmi3::types::Fmi3InstanceEnvironment, log_message: $crate::fmi3::types::Fmi3LogMessageCallback, _intermediate_update: $crate::fmi3::types::Fmi3IntermediateUpdateCallback) -> $crate::fmi3::types::Fmi3Instance {
            // SAFETY: the host's arguments are forwarded unchanged to the glue, which checks them.
            unsafe { $crate::fmi3::exports::fmi3InstantiateCoSimulation(&[$($crate::component::Served::of::<$model>()),+], instance_name, instantiation_token, resource_path_arg, _visible, logging_on, event_mode_used, _early_return_allowed, required_intermediate_variables, n_required_intermediate_variables, instance_environment, log_message, _intermediate_update) }
        }

        /// See [`$crate::fmi3::exports::fmi3InstantiateModelExchange`].
        #[no_mangle]
        #[allow(unused_unsafe, clippy::too_many_arguments, clippy::missing_safety_doc)]
        pub unsafe extern "C" fn fmi3InstantiateModelExchange(instance_name: $crate::fmi3::types::Fmi3String, _instantiation_token: $crate::fmi3::types::Fmi3String, _resource_path: $crate::fmi3::types::Fmi3String, _visible: $crate::fmi3::types::Fmi3Boolean, _logging_on: $crate::fmi3::types::Fmi3Boolean, instance_environment: $crate::fmi3::types::Fmi3InstanceEnvironment, log_message: $crate::fmi3::types::Fmi3LogMessageCallback) -> $crate::fmi3::types::Fmi3Instance {
            // SAFETY: the host's arguments are forwarded unchanged to the glue, which checks them.
            unsafe { $crate::fmi3::exports::fmi3InstantiateModelExchange(instance_name, _instantiation_token, _resource_path, _visible, _logging_on, instance_environment, log_message) }
        }

        /// See [`$crate::fmi3::exports::fmi3InstantiateScheduledExecution`].
        #[no_mangle]
        #[allow(unused_unsafe, clippy::too_many_arguments, clippy::missing_safety_doc)]
        pub unsafe extern "C" fn fmi3InstantiateScheduledExecution(instance_name: $crate::fmi3::types::Fmi3String, _instantiation_token: $crate::fmi3::types::Fmi3String, _resource_path: $crate::fmi3::types::Fmi3String, _visible: $crate::fmi3::types::Fmi3Boolean, _logging_on: $crate::fmi3::types::Fmi3Boolean, instance_environment: $crate::fmi3::types::Fmi3InstanceEnvironment, log_message: $crate::fmi3::types::Fmi3LogMessageCallback, _clock_update: $crate::fmi3::types::Fmi3ClockUpdateCallback, _lock_preemption: $crate::fmi3::types::Fmi3PreemptionCallback, _unlock_preemption: $crate::fmi3::types::Fmi3PreemptionCallback) -> $crate::fmi3::types::Fmi3Instance {
            // SAFETY: the host's arguments are forwarded unchanged to the glue, which checks them.
            unsafe { $crate::fmi3::exports::fmi3InstantiateScheduledExecution(instance_name, _instantiation_token, _resource_path, _visible, _logging_on, instance_environment, log_message, _clock_update, _lock_preemption, _unlock_preemption) }
        }

        /// See [`$crate::fmi3::exports::fmi3FreeInstance`].
        #[no_mangle]
        #[allow(unused_unsafe, clippy::too_many_arguments, clippy::missing_safety_doc)]
        pub unsafe extern "C" fn fmi3FreeInstance(instance: $crate::fmi3::types::Fmi3Instance) {
            // SAFETY: the host's arguments are forwarded unchanged to the glue, which checks them.
            unsafe { $crate::fmi3::exports::fmi3FreeInstance(instance) }
        }

        /// See [`$crate::fmi3::exports::fmi3SetDebugLogging`].
        #[no_mangle]
        #[allow(unused_unsafe, clippy::too_many_arguments, clippy::missing_safety_doc)]
        pub unsafe extern "C" fn fmi3SetDebugLogging(instance: $crate::fmi3::types::Fmi3Instance, logging_on: $crate::fmi3::types::Fmi3Boolean, n_categories: usize, categories: *const $crate::fmi3::types::Fmi3String) -> $crate::fmi3::types::Fmi3Status {
            // SAFETY: the host's arguments are forwarded unchanged to the glue, which checks them.
            unsafe { $crate::fmi3::exports::fmi3SetDebugLogging(instance, logging_on, n_categories, categories) }
        }

        /// See [`$crate::fmi3::exports::fmi3EnterInitializationMode`].
        #[no_mangle]
        #[allow(unused_unsafe, clippy::too_many_arguments, clippy::missing_safety_doc)]
        pub unsafe extern "C" fn fmi3EnterInitializationMode(instance: $crate::fmi3::types::Fmi3Instance, tolerance_defined: $crate::fmi3::types::Fmi3Boolean, tolerance: $crate::fmi3::types::Fmi3Float64, start_time: $crate::fmi3::types::Fmi3Float64, stop_time_defined: $crate::fmi3::types::Fmi3Boolean, stop_time: $crate::fmi3::types::Fmi3Float64) -> $crate::fmi3::types::Fmi3Status {
            // SAFETY: the host's arguments are forwarded unchanged to the glue, which checks them.
            unsafe { $crate::fmi3::exports::fmi3EnterInitializationMode(instance, tolerance_defined, tolerance, start_time, stop_time_defined, stop_time) }
        }

        /// See [`$crate::fmi3::exports::fmi3ExitInitializationMode`].
        #[no_mangle]
        #[allow(unused_unsafe, clippy::too_many_arguments, clippy::missing_safety_doc)]
        pub unsafe extern "C" fn fmi3ExitInitializationMode(instance: $crate::fmi3::types::Fmi3Instance) -> $crate::fmi3::types::Fmi3Status {
            // SAFETY: the host's arguments are forwarded unchanged to the glue, which checks them.
            unsafe { $crate::fmi3::exports::fmi3ExitInitializationMode(instance) }
        }

        /// See [`$crate::fmi3::exports::fmi3EnterEventMode`].
        #[no_mangle]
        #[allow(unused_unsafe, clippy::too_many_arguments, clippy::missing_safety_doc)]
        pub unsafe extern "C" fn fmi3EnterEventMode(instance: $crate::fmi3::types::Fmi3Instance) -> $crate::fmi3::types::Fmi3Status {
            // SAFETY: the host's arguments are forwarded unchanged to the glue, which checks them.
            unsafe { $crate::fmi3::exports::fmi3EnterEventMode(instance) }
        }

        /// See [`$crate::fmi3::exports::fmi3Terminate`].
        #[no_mangle]
        #[allow(unused_unsafe, clippy::too_many_arguments, clippy::missing_safety_doc)]
        pub unsafe extern "C" fn fmi3Terminate(instance: $crate::fmi3::types::Fmi3Instance) -> $crate::fmi3::types::Fmi3Status {
            // SAFETY: the host's arguments are forwarded unchanged to the glue, which checks them.
            unsafe { $crate::fmi3::exports::fmi3Terminate(instance) }
        }

        /// See [`$crate::fmi3::exports::fmi3Reset`].
        #[no_mangle]
        #[allow(unused_unsafe, clippy::too_many_arguments, clippy::missing_safety_doc)]
        pub unsafe extern "C" fn fmi3Reset(instance: $crate::fmi3::types::Fmi3Instance) -> $crate::fmi3::types::Fmi3Status {
            // SAFETY: the host's arguments are forwarded unchanged to the glue, which checks them.
            unsafe { $crate::fmi3::exports::fmi3Reset(instance) }
        }

        /// See [`$crate::fmi3::exports::fmi3GetFloat64`].
        #[no_mangle]
        #[allow(unused_unsafe, clippy::too_many_arguments, clippy::missing_safety_doc)]
        pub unsafe extern "C" fn fmi3GetFloat64(instance: $crate::fmi3::types::Fmi3Instance, vr: *const $crate::fmi3::types::Fmi3ValueReference, nvr: usize, values: *mut $crate::fmi3::types::Fmi3Float64, n_values: usize) -> $crate::fmi3::types::Fmi3Status {
            // SAFETY: the host's arguments are forwarded unchanged to the glue, which checks them.
            unsafe { $crate::fmi3::exports::fmi3GetFloat64(instance, vr, nvr, values, n_values) }
        }

        /// See [`$crate::fmi3::exports::fmi3GetInt32`].
        #[no_mangle]
        #[allow(unused_unsafe, clippy::too_many_arguments, clippy::missing_safety_doc)]
        pub unsafe extern "C" fn fmi3GetInt32(instance: $crate::fmi3::types::Fmi3Instance, vr: *const $crate::fmi3::types::Fmi3ValueReference, nvr: usize, values: *mut $crate::fmi3::types::Fmi3Int32, n_values: usize) -> $crate::fmi3::types::Fmi3Status {
            // SAFETY: the host's arguments are forwarded unchanged to the glue, which checks them.
            unsafe { $crate::fmi3::exports::fmi3GetInt32(instance, vr, nvr, values, n_values) }
        }

        /// See [`$crate::fmi3::exports::fmi3GetBoolean`].
        #[no_mangle]
        #[allow(unused_unsafe, clippy::too_many_arguments, clippy::missing_safety_doc)]
        pub unsafe extern "C" fn fmi3GetBoolean(instance: $crate::fmi3::types::Fmi3Instance, vr: *const $crate::fmi3::types::Fmi3ValueReference, nvr: usize, values: *mut $crate::fmi3::types::Fmi3Boolean, n_values: usize) -> $crate::fmi3::types::Fmi3Status {
            // SAFETY: the host's arguments are forwarded unchanged to the glue, which checks them.
            unsafe { $crate::fmi3::exports::fmi3GetBoolean(instance, vr, nvr, values, n_values) }
        }

        /// See [`$crate::fmi3::exports::fmi3GetString`].
        #[no_mangle]
        #[allow(unused_unsafe, clippy::too_many_arguments, clippy::missing_safety_doc)]
        pub unsafe extern "C" fn fmi3GetString(instance: $crate::fmi3::types::Fmi3Instance, vr: *const $crate::fmi3::types::Fmi3ValueReference, nvr: usize, values: *mut $crate::fmi3::types::Fmi3String, n_values: usize) -> $crate::fmi3::types::Fmi3Status {
            // SAFETY: the host's arguments are forwarded unchanged to the glue, which checks them.
            unsafe { $crate::fmi3::exports::fmi3GetString(instance, vr, nvr, values, n_values) }
        }

        /// See [`$crate::fmi3::exports::fmi3SetFloat64`].
        #[no_mangle]
        #[allow(unused_unsafe, clippy::too_many_arguments, clippy::missing_safety_doc)]
        pub unsafe extern "C" fn fmi3SetFloat64(instance: $crate::fmi3::types::Fmi3Instance, vr: *const $crate::fmi3::types::Fmi3ValueReference, nvr: usize, values: *const $crate::fmi3::types::Fmi3Float64, n_values: usize) -> $crate::fmi3::types::Fmi3Status {
            // SAFETY: the host's arguments are forwarded unchanged to the glue, which checks them.
            unsafe { $crate::fmi3::exports::fmi3SetFloat64(instance, vr, nvr, values, n_values) }
        }

        /// See [`$crate::fmi3::exports::fmi3SetInt32`].
        #[no_mangle]
        #[allow(unused_unsafe, clippy::too_many_arguments, clippy::missing_safety_doc)]
        pub unsafe extern "C" fn fmi3SetInt32(instance: $crate::fmi3::types::Fmi3Instance, vr: *const $crate::fmi3::types::Fmi3ValueReference, nvr: usize, values: *const $crate::fmi3::types::Fmi3Int32, n_values: usize) -> $crate::fmi3::types::Fmi3Status {
            // SAFETY: the host's arguments are forwarded unchanged to the glue, which checks them.
            unsafe { $crate::fmi3::exports::fmi3SetInt32(instance, vr, nvr, values, n_values) }
        }

        /// See [`$crate::fmi3::exports::fmi3SetBoolean`].
        #[no_mangle]
        #[allow(unused_unsafe, clippy::too_many_arguments, clippy::missing_safety_doc)]
        pub unsafe extern "C" fn fmi3SetBoolean(instance: $crate::fmi3::types::Fmi3Instance, vr: *const $crate::fmi3::types::Fmi3ValueReference, nvr: usize, values: *const $crate::fmi3::types::Fmi3Boolean, n_values: usize) -> $crate::fmi3::types::Fmi3Status {
            // SAFETY: the host's arguments are forwarded unchanged to the glue, which checks them.
            unsafe { $crate::fmi3::exports::fmi3SetBoolean(instance, vr, nvr, values, n_values) }
        }

        /// See [`$crate::fmi3::exports::fmi3SetString`].
        #[no_mangle]
        #[allow(unused_unsafe, clippy::too_many_arguments, clippy::missing_safety_doc)]
        pub unsafe extern "C" fn fmi3SetString(instance: $crate::fmi3::types::Fmi3Instance, vr: *const $crate::fmi3::types::Fmi3ValueReference, nvr: usize, values: *const $crate::fmi3::types::Fmi3String, n_values: usize) -> $crate::fmi3::types::Fmi3Status {
            // SAFETY: the host's arguments are forwarded unchanged to the glue, which checks them.
            unsafe { $crate::fmi3::exports::fmi3SetString(instance, vr, nvr, values, n_values) }
        }

        /// See [`$crate::fmi3::exports::fmi3GetBinary`].
        #[no_mangle]
        #[allow(unused_unsafe, clippy::too_many_arguments, clippy::missing_safety_doc)]
        pub unsafe extern "C" fn fmi3GetBinary(instance: $crate::fmi3::types::Fmi3Instance, vr: *const $crate::fmi3::types::Fmi3ValueReference, nvr: usize, value_sizes: *mut usize, values: *mut $crate::fmi3::types::Fmi3Binary, n_values: usize) -> $crate::fmi3::types::Fmi3Status {
            // SAFETY: the host's arguments are forwarded unchanged to the glue, which checks them.
            unsafe { $crate::fmi3::exports::fmi3GetBinary(instance, vr, nvr, value_sizes, values, n_values) }
        }

        /// See [`$crate::fmi3::exports::fmi3SetBinary`].
        #[no_mangle]
        #[allow(unused_unsafe, clippy::too_many_arguments, clippy::missing_safety_doc)]
        pub unsafe extern "C" fn fmi3SetBinary(instance: $crate::fmi3::types::Fmi3Instance, vr: *const $crate::fmi3::types::Fmi3ValueReference, nvr: usize, value_sizes: *const usize, values: *const $crate::fmi3::types::Fmi3Binary, n_values: usize) -> $crate::fmi3::types::Fmi3Status {
            // SAFETY: the host's arguments are forwarded unchanged to the glue, which checks them.
            unsafe { $crate::fmi3::exports::fmi3SetBinary(instance, vr, nvr, value_sizes, values, n_values) }
        }

        /// See [`$crate::fmi3::exports::fmi3GetClock`].
        #[no_mangle]
        #[allow(unused_unsafe, clippy::too_many_arguments, clippy::missing_safety_doc)]
        pub unsafe extern "C" fn fmi3GetClock(instance: $crate::fmi3::types::Fmi3Instance, vr: *const $crate::fmi3::types::Fmi3ValueReference, nvr: usize, values: *mut $crate::fmi3::types::Fmi3Clock) -> $crate::fmi3::types::Fmi3Status {
            // SAFETY: the host's arguments are forwarded unchanged to the glue, which checks them.
            unsafe { $crate::fmi3::exports::fmi3GetClock(instance, vr, nvr, values) }
        }

        /// See [`$crate::fmi3::exports::fmi3SetClock`].
        #[no_mangle]
        #[allow(unused_unsafe, clippy::too_many_arguments, clippy::missing_safety_doc)]
        pub unsafe extern "C" fn fmi3SetClock(instance: $crate::fmi3::types::Fmi3Instance, vr: *const $crate::fmi3::types::Fmi3ValueReference, nvr: usize, values: *const $crate::fmi3::types::Fmi3Clock) -> $crate::fmi3::types::Fmi3Status {
            // SAFETY: the host's arguments are forwarded unchanged to the glue, which checks them.
            unsafe { $crate::fmi3::exports::fmi3SetClock(instance, vr, nvr, values) }
        }

        /// See [`$crate::fmi3::exports::fmi3GetNumberOfVariableDependencies`].
        #[no_mangle]
        #[allow(unused_unsafe, clippy::too_many_arguments, clippy::missing_safety_doc)]
        pub unsafe extern "C" fn fmi3GetNumberOfVariableDependencies(instance: $crate::fmi3::types::Fmi3Instance, _vr: $crate::fmi3::types::Fmi3ValueReference, _n: *mut usize) -> $crate::fmi3::types::Fmi3Status {
            // SAFETY: the host's arguments are forwarded unchanged to the glue, which checks them.
            unsafe { $crate::fmi3::exports::fmi3GetNumberOfVariableDependencies(instance, _vr, _n) }
        }

        /// See [`$crate::fmi3::exports::fmi3GetVariableDependencies`].
        #[no_mangle]
        #[allow(unused_unsafe, clippy::too_many_arguments, clippy::missing_safety_doc)]
        pub unsafe extern "C" fn fmi3GetVariableDependencies(instance: $crate::fmi3::types::Fmi3Instance, _dependent: $crate::fmi3::types::Fmi3ValueReference, _element_indices_of_dependent: *mut usize, _independents: *mut $crate::fmi3::types::Fmi3ValueReference, _element_indices_of_independents: *mut usize, _dependency_kinds: *mut $crate::fmi3::types::Fmi3DependencyKind, _n_dependencies: usize) -> $crate::fmi3::types::Fmi3Status {
            // SAFETY: the host's arguments are forwarded unchanged to the glue, which checks them.
            unsafe { $crate::fmi3::exports::fmi3GetVariableDependencies(instance, _dependent, _element_indices_of_dependent, _independents, _element_indices_of_independents, _dependency_kinds, _n_dependencies) }
        }

        /// See [`$crate::fmi3::exports::fmi3GetFMUState`].
        #[no_mangle]
        #[allow(unused_unsafe, clippy::too_many_arguments, clippy::missing_safety_doc)]
        pub unsafe extern "C" fn fmi3GetFMUState(instance: $crate::fmi3::types::Fmi3Instance, state: *mut $crate::fmi3::types::Fmi3FmuState) -> $crate::fmi3::types::Fmi3Status {
            // SAFETY: the host's arguments are forwarded unchanged to the glue, which checks them.
            unsafe { $crate::fmi3::exports::fmi3GetFMUState(instance, state) }
        }

        /// See [`$crate::fmi3::exports::fmi3SetFMUState`].
        #[no_mangle]
        #[allow(unused_unsafe, clippy::too_many_arguments, clippy::missing_safety_doc)]
        pub unsafe extern "C" fn fmi3SetFMUState(instance: $crate::fmi3::types::Fmi3Instance, state: $crate::fmi3::types::Fmi3FmuState) -> $crate::fmi3::types::Fmi3Status {
            // SAFETY: the host's arguments are forwarded unchanged to the glue, which checks them.
            unsafe { $crate::fmi3::exports::fmi3SetFMUState(instance, state) }
        }

        /// See [`$crate::fmi3::exports::fmi3FreeFMUState`].
        #[no_mangle]
        #[allow(unused_unsafe, clippy::too_many_arguments, clippy::missing_safety_doc)]
        pub unsafe extern "C" fn fmi3FreeFMUState(instance: $crate::fmi3::types::Fmi3Instance, state: *mut $crate::fmi3::types::Fmi3FmuState) -> $crate::fmi3::types::Fmi3Status {
            // SAFETY: the host's arguments are forwarded unchanged to the glue, which checks them.
            unsafe { $crate::fmi3::exports::fmi3FreeFMUState(instance, state) }
        }

        /// See [`$crate::fmi3::exports::fmi3SerializedFMUStateSize`].
        #[no_mangle]
        #[allow(unused_unsafe, clippy::too_many_arguments, clippy::missing_safety_doc)]
        pub unsafe extern "C" fn fmi3SerializedFMUStateSize(instance: $crate::fmi3::types::Fmi3Instance, state: $crate::fmi3::types::Fmi3FmuState, size: *mut usize) -> $crate::fmi3::types::Fmi3Status {
            // SAFETY: the host's arguments are forwarded unchanged to the glue, which checks them.
            unsafe { $crate::fmi3::exports::fmi3SerializedFMUStateSize(instance, state, size) }
        }

        /// See [`$crate::fmi3::exports::fmi3SerializeFMUState`].
        #[no_mangle]
        #[allow(unused_unsafe, clippy::too_many_arguments, clippy::missing_safety_doc)]
        pub unsafe extern "C" fn fmi3SerializeFMUState(instance: $crate::fmi3::types::Fmi3Instance, state: $crate::fmi3::types::Fmi3FmuState, serialized_state: *mut $crate::fmi3::types::Fmi3Byte, size: usize) -> $crate::fmi3::types::Fmi3Status {
            // SAFETY: the host's arguments are forwarded unchanged to the glue, which checks them.
            unsafe { $crate::fmi3::exports::fmi3SerializeFMUState(instance, state, serialized_state, size) }
        }

        /// See [`$crate::fmi3::exports::fmi3DeserializeFMUState`].
        #[no_mangle]
        #[allow(unused_unsafe, clippy::too_many_arguments, clippy::missing_safety_doc)]
        pub unsafe extern "C" fn fmi3DeserializeFMUState(instance: $crate::fmi3::types::Fmi3Instance, serialized_state: *const $crate::fmi3::types::Fmi3Byte, size: usize, state: *mut $crate::fmi3::types::Fmi3FmuState) -> $crate::fmi3::types::Fmi3Status {
            // SAFETY: the host's arguments are forwarded unchanged to the glue, which checks them.
            unsafe { $crate::fmi3::exports::fmi3DeserializeFMUState(instance, serialized_state, size, state) }
        }

        /// See [`$crate::fmi3::exports::fmi3GetDirectionalDerivative`].
        #[no_mangle]
        #[allow(unused_unsafe, clippy::too_many_arguments, clippy::missing_safety_doc)]
        pub unsafe extern "C" fn fmi3GetDirectionalDerivative(instance: $crate::fmi3::types::Fmi3Instance, _unknowns: *const $crate::fmi3::types::Fmi3ValueReference, _n_unknowns: usize, _knowns: *const $crate::fmi3::types::Fmi3ValueReference, _n_knowns: usize, _seed: *const $crate::fmi3::types::Fmi3Float64, _n_seed: usize, _sensitivity: *mut $crate::fmi3::types::Fmi3Float64, _n_sensitivity: usize) -> $crate::fmi3::types::Fmi3Status {
            // SAFETY: the host's arguments are forwarded unchanged to the glue, which checks them.
            unsafe { $crate::fmi3::exports::fmi3GetDirectionalDerivative(instance, _unknowns, _n_unknowns, _knowns, _n_knowns, _seed, _n_seed, _sensitivity, _n_sensitivity) }
        }

        /// See [`$crate::fmi3::exports::fmi3GetAdjointDerivative`].
        #[no_mangle]
        #[allow(unused_unsafe, clippy::too_many_arguments, clippy::missing_safety_doc)]
        pub unsafe extern "C" fn fmi3GetAdjointDerivative(instance: $crate::fmi3::types::Fmi3Instance, _unknowns: *const $crate::fmi3::types::Fmi3ValueReference, _n_unknowns: usize, _knowns: *const $crate::fmi3::types::Fmi3ValueReference, _n_knowns: usize, _seed: *const $crate::fmi3::types::Fmi3Float64, _n_seed: usize, _sensitivity: *mut $crate::fmi3::types::Fmi3Float64, _n_sensitivity: usize) -> $crate::fmi3::types::Fmi3Status {
            // SAFETY: the host's arguments are forwarded unchanged to the glue, which checks them.
            unsafe { $crate::fmi3::exports::fmi3GetAdjointDerivative(instance, _unknowns, _n_unknowns, _knowns, _n_knowns, _seed, _n_seed, _sensitivity, _n_sensitivity) }
        }

        /// See [`$crate::fmi3::exports::fmi3EnterConfigurationMode`].
        #[no_mangle]
        #[allow(unused_unsafe, clippy::too_many_arguments, clippy::missing_safety_doc)]
        pub unsafe extern "C" fn fmi3EnterConfigurationMode(instance: $crate::fmi3::types::Fmi3Instance) -> $crate::fmi3::types::Fmi3Status {
            // SAFETY: the host's arguments are forwarded unchanged to the glue, which checks them.
            unsafe { $crate::fmi3::exports::fmi3EnterConfigurationMode(instance) }
        }

        /// See [`$crate::fmi3::exports::fmi3ExitConfigurationMode`].
        #[no_mangle]
        #[allow(unused_unsafe, clippy::too_many_arguments, clippy::missing_safety_doc)]
        pub unsafe extern "C" fn fmi3ExitConfigurationMode(instance: $crate::fmi3::types::Fmi3Instance) -> $crate::fmi3::types::Fmi3Status {
            // SAFETY: the host's arguments are forwarded unchanged to the glue, which checks them.
            unsafe { $crate::fmi3::exports::fmi3ExitConfigurationMode(instance) }
        }

        /// See [`$crate::fmi3::exports::fmi3GetIntervalDecimal`].
        #[no_mangle]
        #[allow(unused_unsafe, clippy::too_many_arguments, clippy::missing_safety_doc)]
        pub unsafe extern "C" fn fmi3GetIntervalDecimal(instance: $crate::fmi3::types::Fmi3Instance, _vr: *const $crate::fmi3::types::Fmi3ValueReference, _nvr: usize, _intervals: *mut $crate::fmi3::types::Fmi3Float64, _qualifiers: *mut $crate::fmi3::types::Fmi3IntervalQualifier) -> $crate::fmi3::types::Fmi3Status {
            // SAFETY: the host's arguments are forwarded unchanged to the glue, which checks them.
            unsafe { $crate::fmi3::exports::fmi3GetIntervalDecimal(instance, _vr, _nvr, _intervals, _qualifiers) }
        }

        /// See [`$crate::fmi3::exports::fmi3GetIntervalFraction`].
        #[no_mangle]
        #[allow(unused_unsafe, clippy::too_many_arguments, clippy::missing_safety_doc)]
        pub unsafe extern "C" fn fmi3GetIntervalFraction(instance: $crate::fmi3::types::Fmi3Instance, _vr: *const $crate::fmi3::types::Fmi3ValueReference, _nvr: usize, _counters: *mut u64, _resolutions: *mut u64, _qualifiers: *mut $crate::fmi3::types::Fmi3IntervalQualifier) -> $crate::fmi3::types::Fmi3Status {
            // SAFETY: the host's arguments are forwarded unchanged to the glue, which checks them.
            unsafe { $crate::fmi3::exports::fmi3GetIntervalFraction(instance, _vr, _nvr, _counters, _resolutions, _qualifiers) }
        }

        /// See [`$crate::fmi3::exports::fmi3GetShiftDecimal`].
        #[no_mangle]
        #[allow(unused_unsafe, clippy::too_many_arguments, clippy::missing_safety_doc)]
        pub unsafe extern "C" fn fmi3GetShiftDecimal(instance: $crate::fmi3::types::Fmi3Instance, _vr: *const $crate::fmi3::types::Fmi3ValueReference, _nvr: usize, _shifts: *mut $crate::fmi3::types::Fmi3Float64) -> $crate::fmi3::types::Fmi3Status {
            // SAFETY: the host's arguments are forwarded unchanged to the glue, which checks them.
            unsafe { $crate::fmi3::exports::fmi3GetShiftDecimal(instance, _vr, _nvr, _shifts) }
        }

        /// See [`$crate::fmi3::exports::fmi3GetShiftFraction`].
        #[no_mangle]
        #[allow(unused_unsafe, clippy::too_many_arguments, clippy::missing_safety_doc)]
        pub unsafe extern "C" fn fmi3GetShiftFraction(instance: $crate::fmi3::types::Fmi3Instance, _vr: *const $crate::fmi3::types::Fmi3ValueReference, _nvr: usize, _counters: *mut u64, _resolutions: *mut u64) -> $crate::fmi3::types::Fmi3Status {
            // SAFETY: the host's arguments are forwarded unchanged to the glue, which checks them.
            unsafe { $crate::fmi3::exports::fmi3GetShiftFraction(instance, _vr, _nvr, _counters, _resolutions) }
        }

        /// See [`$crate::fmi3::exports::fmi3SetIntervalDecimal`].
        #[no_mangle]
        #[allow(unused_unsafe, clippy::too_many_arguments, clippy::missing_safety_doc)]
        pub unsafe extern "C" fn fmi3SetIntervalDecimal(instance: $crate::fmi3::types::Fmi3Instance, _vr: *const $crate::fmi3::types::Fmi3ValueReference, _nvr: usize, _intervals: *const $crate::fmi3::types::Fmi3Float64) -> $crate::fmi3::types::Fmi3Status {
            // SAFETY: the host's arguments are forwarded unchanged to the glue, which checks them.
            unsafe { $crate::fmi3::exports::fmi3SetIntervalDecimal(instance, _vr, _nvr, _intervals) }
        }

        /// See [`$crate::fmi3::exports::fmi3SetIntervalFraction`].
        #[no_mangle]
        #[allow(unused_unsafe, clippy::too_many_arguments, clippy::missing_safety_doc)]
        pub unsafe extern "C" fn fmi3SetIntervalFraction(instance: $crate::fmi3::types::Fmi3Instance, _vr: *const $crate::fmi3::types::Fmi3ValueReference, _nvr: usize, _counters: *const u64, _resolutions: *const u64) -> $crate::fmi3::types::Fmi3Status {
            // SAFETY: the host's arguments are forwarded unchanged to the glue, which checks them.
            unsafe { $crate::fmi3::exports::fmi3SetIntervalFraction(instance, _vr, _nvr, _counters, _resolutions) }
        }

        /// See [`$crate::fmi3::exports::fmi3SetShiftDecimal`].
        #[no_mangle]
        #[allow(unused_unsafe, clippy::too_many_arguments, clippy::missing_safety_doc)]
        pub unsafe extern "C" fn fmi3SetShiftDecimal(instance: $crate::fmi3::types::Fmi3Instance, _vr: *const $crate::fmi3::types::Fmi3ValueReference, _nvr: usize, _shifts: *const $crate::fmi3::types::Fmi3Float64) -> $crate::fmi3::types::Fmi3Status {
            // SAFETY: the host's arguments are forwarded unchanged to the glue, which checks them.
            unsafe { $crate::fmi3::exports::fmi3SetShiftDecimal(instance, _vr, _nvr, _shifts) }
        }

        /// See [`$crate::fmi3::exports::fmi3SetShiftFraction`].
        #[no_mangle]
        #[allow(unused_unsafe, clippy::too_many_arguments, clippy::missing_safety_doc)]
        pub unsafe extern "C" fn fmi3SetShiftFraction(instance: $crate::fmi3::types::Fmi3Instance, _vr: *const $crate::fmi3::types::Fmi3ValueReference, _nvr: usize, _counters: *const u64, _resolutions: *const u64) -> $crate::fmi3::types::Fmi3Status {
            // SAFETY: the host's arguments are forwarded unchanged to the glue, which checks them.
            unsafe { $crate::fmi3::exports::fmi3SetShiftFraction(instance, _vr, _nvr, _counters, _resolutions) }
        }

        /// See [`$crate::fmi3::exports::fmi3EvaluateDiscreteStates`].
        #[no_mangle]
        #[allow(unused_unsafe, clippy::too_many_arguments, clippy::missing_safety_doc)]
        pub unsafe extern "C" fn fmi3EvaluateDiscreteStates(instance: $crate::fmi3::types::Fmi3Instance) -> $crate::fmi3::types::Fmi3Status {
            // SAFETY: the host's arguments are forwarded unchanged to the glue, which checks them.
            unsafe { $crate::fmi3::exports::fmi3EvaluateDiscreteStates(instance) }
        }

        /// See [`$crate::fmi3::exports::fmi3UpdateDiscreteStates`].
        #[no_mangle]
        #[allow(unused_unsafe, clippy::too_many_arguments, clippy::missing_safety_doc)]
        pub unsafe extern "C" fn fmi3UpdateDiscreteStates(instance: $crate::fmi3::types::Fmi3Instance, _discrete_states_need_update: *mut $crate::fmi3::types::Fmi3Boolean, _terminate_simulation: *mut $crate::fmi3::types::Fmi3Boolean, _nominals_of_continuous_states_changed: *mut $crate::fmi3::types::Fmi3Boolean, _values_of_continuous_states_changed: *mut $crate::fmi3::types::Fmi3Boolean, _next_event_time_defined: *mut $crate::fmi3::types::Fmi3Boolean, _next_event_time: *mut $crate::fmi3::types::Fmi3Float64) -> $crate::fmi3::types::Fmi3Status {
            // SAFETY: the host's arguments are forwarded unchanged to the glue, which checks them.
            unsafe { $crate::fmi3::exports::fmi3UpdateDiscreteStates(instance, _discrete_states_need_update, _terminate_simulation, _nominals_of_continuous_states_changed, _values_of_continuous_states_changed, _next_event_time_defined, _next_event_time) }
        }

        /// See [`$crate::fmi3::exports::fmi3EnterStepMode`].
        #[no_mangle]
        #[allow(unused_unsafe, clippy::too_many_arguments, clippy::missing_safety_doc)]
        pub unsafe extern "C" fn fmi3EnterStepMode(instance: $crate::fmi3::types::Fmi3Instance) -> $crate::fmi3::types::Fmi3Status {
            // SAFETY: the host's arguments are forwarded unchanged to the glue, which checks them.
            unsafe { $crate::fmi3::exports::fmi3EnterStepMode(instance) }
        }

        /// See [`$crate::fmi3::exports::fmi3GetOutputDerivatives`].
        #[no_mangle]
        #[allow(unused_unsafe, clippy::too_many_arguments, clippy::missing_safety_doc)]
        pub unsafe extern "C" fn fmi3GetOutputDerivatives(instance: $crate::fmi3::types::Fmi3Instance, _vr: *const $crate::fmi3::types::Fmi3ValueReference, _nvr: usize, _orders: *const $crate::fmi3::types::Fmi3Int32, _values: *mut $crate::fmi3::types::Fmi3Float64, _n_values: usize) -> $crate::fmi3::types::Fmi3Status {
            // SAFETY: the host's arguments are forwarded unchanged to the glue, which checks them.
            unsafe { $crate::fmi3::exports::fmi3GetOutputDerivatives(instance, _vr, _nvr, _orders, _values, _n_values) }
        }

        /// See [`$crate::fmi3::exports::fmi3DoStep`].
        #[no_mangle]
        #[allow(unused_unsafe, clippy::too_many_arguments, clippy::missing_safety_doc)]
        pub unsafe extern "C" fn fmi3DoStep(instance: $crate::fmi3::types::Fmi3Instance, current_communication_point: $crate::fmi3::types::Fmi3Float64, communication_step_size: $crate::fmi3::types::Fmi3Float64, _no_set_fmu_state_prior_to_current_point: $crate::fmi3::types::Fmi3Boolean, event_handling_needed: *mut $crate::fmi3::types::Fmi3Boolean, terminate_simulation: *mut $crate::fmi3::types::Fmi3Boolean, early_return: *mut $crate::fmi3::types::Fmi3Boolean, last_successful_time: *mut $crate::fmi3::types::Fmi3Float64) -> $crate::fmi3::types::Fmi3Status {
            // SAFETY: the host's arguments are forwarded unchanged to the glue, which checks them.
            unsafe { $crate::fmi3::exports::fmi3DoStep(instance, current_communication_point, communication_step_size, _no_set_fmu_state_prior_to_current_point, event_handling_needed, terminate_simulation, early_return, last_successful_time) }
        }

        /// See [`$crate::fmi3::exports::fmi3ActivateModelPartition`].
        #[no_mangle]
        #[allow(unused_unsafe, clippy::too_many_arguments, clippy::missing_safety_doc)]
        pub unsafe extern "C" fn fmi3ActivateModelPartition(instance: $crate::fmi3::types::Fmi3Instance, _clock_reference: $crate::fmi3::types::Fmi3ValueReference, _activation_time: $crate::fmi3::types::Fmi3Float64) -> $crate::fmi3::types::Fmi3Status {
            // SAFETY: the host's arguments are forwarded unchanged to the glue, which checks them.
            unsafe { $crate::fmi3::exports::fmi3ActivateModelPartition(instance, _clock_reference, _activation_time) }
        }

        /// See [`$crate::fmi3::exports::fmi3GetFloat32`].
        #[no_mangle]
        #[allow(unused_unsafe, clippy::too_many_arguments, clippy::missing_safety_doc)]
        pub unsafe extern "C" fn fmi3GetFloat32(instance: $crate::fmi3::types::Fmi3Instance, vr: *const $crate::fmi3::types::Fmi3ValueReference, nvr: usize, values: *mut f32, n_values: usize) -> $crate::fmi3::types::Fmi3Status {
            // SAFETY: the host's arguments are forwarded unchanged to the glue, which checks them.
            unsafe { $crate::fmi3::exports::fmi3GetFloat32(instance, vr, nvr, values, n_values) }
        }

        /// See [`$crate::fmi3::exports::fmi3SetFloat32`].
        #[no_mangle]
        #[allow(unused_unsafe, clippy::too_many_arguments, clippy::missing_safety_doc)]
        pub unsafe extern "C" fn fmi3SetFloat32(instance: $crate::fmi3::types::Fmi3Instance, vr: *const $crate::fmi3::types::Fmi3ValueReference, nvr: usize, values: *const f32, n_values: usize) -> $crate::fmi3::types::Fmi3Status {
            // SAFETY: the host's arguments are forwarded unchanged to the glue, which checks them.
            unsafe { $crate::fmi3::exports::fmi3SetFloat32(instance, vr, nvr, values, n_values) }
        }

        /// See [`$crate::fmi3::exports::fmi3GetInt8`].
        #[no_mangle]
        #[allow(unused_unsafe, clippy::too_many_arguments, clippy::missing_safety_doc)]
        pub unsafe extern "C" fn fmi3GetInt8(instance: $crate::fmi3::types::Fmi3Instance, vr: *const $crate::fmi3::types::Fmi3ValueReference, nvr: usize, values: *mut i8, n_values: usize) -> $crate::fmi3::types::Fmi3Status {
            // SAFETY: the host's arguments are forwarded unchanged to the glue, which checks them.
            unsafe { $crate::fmi3::exports::fmi3GetInt8(instance, vr, nvr, values, n_values) }
        }

        /// See [`$crate::fmi3::exports::fmi3SetInt8`].
        #[no_mangle]
        #[allow(unused_unsafe, clippy::too_many_arguments, clippy::missing_safety_doc)]
        pub unsafe extern "C" fn fmi3SetInt8(instance: $crate::fmi3::types::Fmi3Instance, vr: *const $crate::fmi3::types::Fmi3ValueReference, nvr: usize, values: *const i8, n_values: usize) -> $crate::fmi3::types::Fmi3Status {
            // SAFETY: the host's arguments are forwarded unchanged to the glue, which checks them.
            unsafe { $crate::fmi3::exports::fmi3SetInt8(instance, vr, nvr, values, n_values) }
        }

        /// See [`$crate::fmi3::exports::fmi3GetUInt8`].
        #[no_mangle]
        #[allow(unused_unsafe, clippy::too_many_arguments, clippy::missing_safety_doc)]
        pub unsafe extern "C" fn fmi3GetUInt8(instance: $crate::fmi3::types::Fmi3Instance, vr: *const $crate::fmi3::types::Fmi3ValueReference, nvr: usize, values: *mut u8, n_values: usize) -> $crate::fmi3::types::Fmi3Status {
            // SAFETY: the host's arguments are forwarded unchanged to the glue, which checks them.
            unsafe { $crate::fmi3::exports::fmi3GetUInt8(instance, vr, nvr, values, n_values) }
        }

        /// See [`$crate::fmi3::exports::fmi3SetUInt8`].
        #[no_mangle]
        #[allow(unused_unsafe, clippy::too_many_arguments, clippy::missing_safety_doc)]
        pub unsafe extern "C" fn fmi3SetUInt8(instance: $crate::fmi3::types::Fmi3Instance, vr: *const $crate::fmi3::types::Fmi3ValueReference, nvr: usize, values: *const u8, n_values: usize) -> $crate::fmi3::types::Fmi3Status {
            // SAFETY: the host's arguments are forwarded unchanged to the glue, which checks them.
            unsafe { $crate::fmi3::exports::fmi3SetUInt8(instance, vr, nvr, values, n_values) }
        }

        /// See [`$crate::fmi3::exports::fmi3GetInt16`].
        #[no_mangle]
        #[allow(unused_unsafe, clippy::too_many_arguments, clippy::missing_safety_doc)]
        pub unsafe extern "C" fn fmi3GetInt16(instance: $crate::fmi3::types::Fmi3Instance, vr: *const $crate::fmi3::types::Fmi3ValueReference, nvr: usize, values: *mut i16, n_values: usize) -> $crate::fmi3::types::Fmi3Status {
            // SAFETY: the host's arguments are forwarded unchanged to the glue, which checks them.
            unsafe { $crate::fmi3::exports::fmi3GetInt16(instance, vr, nvr, values, n_values) }
        }

        /// See [`$crate::fmi3::exports::fmi3SetInt16`].
        #[no_mangle]
        #[allow(unused_unsafe, clippy::too_many_arguments, clippy::missing_safety_doc)]
        pub unsafe extern "C" fn fmi3SetInt16(instance: $crate::fmi3::types::Fmi3Instance, vr: *const $crate::fmi3::types::Fmi3ValueReference, nvr: usize, values: *const i16, n_values: usize) -> $crate::fmi3::types::Fmi3Status {
            // SAFETY: the host's arguments are forwarded unchanged to the glue, which checks them.
            unsafe { $crate::fmi3::exports::fmi3SetInt16(instance, vr, nvr, values, n_values) }
        }

        /// See [`$crate::fmi3::exports::fmi3GetUInt16`].
        #[no_mangle]
        #[allow(unused_unsafe, clippy::too_many_arguments, clippy::missing_safety_doc)]
        pub unsafe extern "C" fn fmi3GetUInt16(instance: $crate::fmi3::types::Fmi3Instance, vr: *const $crate::fmi3::types::Fmi3ValueReference, nvr: usize, values: *mut u16, n_values: usize) -> $crate::fmi3::types::Fmi3Status {
            // SAFETY: the host's arguments are forwarded unchanged to the glue, which checks them.
            unsafe { $crate::fmi3::exports::fmi3GetUInt16(instance, vr, nvr, values, n_values) }
        }

        /// See [`$crate::fmi3::exports::fmi3SetUInt16`].
        #[no_mangle]
        #[allow(unused_unsafe, clippy::too_many_arguments, clippy::missing_safety_doc)]
        pub unsafe extern "C" fn fmi3SetUInt16(instance: $crate::fmi3::types::Fmi3Instance, vr: *const $crate::fmi3::types::Fmi3ValueReference, nvr: usize, values: *const u16, n_values: usize) -> $crate::fmi3::types::Fmi3Status {
            // SAFETY: the host's arguments are forwarded unchanged to the glue, which checks them.
            unsafe { $crate::fmi3::exports::fmi3SetUInt16(instance, vr, nvr, values, n_values) }
        }

        /// See [`$crate::fmi3::exports::fmi3GetUInt32`].
        #[no_mangle]
        #[allow(unused_unsafe, clippy::too_many_arguments, clippy::missing_safety_doc)]
        pub unsafe extern "C" fn fmi3GetUInt32(instance: $crate::fmi3::types::Fmi3Instance, vr: *const $crate::fmi3::types::Fmi3ValueReference, nvr: usize, values: *mut u32, n_values: usize) -> $crate::fmi3::types::Fmi3Status {
            // SAFETY: the host's arguments are forwarded unchanged to the glue, which checks them.
            unsafe { $crate::fmi3::exports::fmi3GetUInt32(instance, vr, nvr, values, n_values) }
        }

        /// See [`$crate::fmi3::exports::fmi3SetUInt32`].
        #[no_mangle]
        #[allow(unused_unsafe, clippy::too_many_arguments, clippy::missing_safety_doc)]
        pub unsafe extern "C" fn fmi3SetUInt32(instance: $crate::fmi3::types::Fmi3Instance, vr: *const $crate::fmi3::types::Fmi3ValueReference, nvr: usize, values: *const u32, n_values: usize) -> $crate::fmi3::types::Fmi3Status {
            // SAFETY: the host's arguments are forwarded unchanged to the glue, which checks them.
            unsafe { $crate::fmi3::exports::fmi3SetUInt32(instance, vr, nvr, values, n_values) }
        }

        /// See [`$crate::fmi3::exports::fmi3GetInt64`].
        #[no_mangle]
        #[allow(unused_unsafe, clippy::too_many_arguments, clippy::missing_safety_doc)]
        pub unsafe extern "C" fn fmi3GetInt64(instance: $crate::fmi3::types::Fmi3Instance, vr: *const $crate::fmi3::types::Fmi3ValueReference, nvr: usize, values: *mut i64, n_values: usize) -> $crate::fmi3::types::Fmi3Status {
            // SAFETY: the host's arguments are forwarded unchanged to the glue, which checks them.
            unsafe { $crate::fmi3::exports::fmi3GetInt64(instance, vr, nvr, values, n_values) }
        }

        /// See [`$crate::fmi3::exports::fmi3SetInt64`].
        #[no_mangle]
        #[allow(unused_unsafe, clippy::too_many_arguments, clippy::missing_safety_doc)]
        pub unsafe extern "C" fn fmi3SetInt64(instance: $crate::fmi3::types::Fmi3Instance, vr: *const $crate::fmi3::types::Fmi3ValueReference, nvr: usize, values: *const i64, n_values: usize) -> $crate::fmi3::types::Fmi3Status {
            // SAFETY: the host's arguments are forwarded unchanged to the glue, which checks them.
            unsafe { $crate::fmi3::exports::fmi3SetInt64(instance, vr, nvr, values, n_values) }
        }

        /// See [`$crate::fmi3::exports::fmi3GetUInt64`].
        #[no_mangle]
        #[allow(unused_unsafe, clippy::too_many_arguments, clippy::missing_safety_doc)]
        pub unsafe extern "C" fn fmi3GetUInt64(instance: $crate::fmi3::types::Fmi3Instance, vr: *const $crate::fmi3::types::Fmi3ValueReference, nvr: usize, values: *mut u64, n_values: usize) -> $crate::fmi3::types::Fmi3Status {
            // SAFETY: the host's arguments are forwarded unchanged to the glue, which checks them.
            unsafe { $crate::fmi3::exports::fmi3GetUInt64(instance, vr, nvr, values, n_values) }
        }

        /// See [`$crate::fmi3::exports::fmi3SetUInt64`].
        #[no_mangle]
        #[allow(unused_unsafe, clippy::too_many_arguments, clippy::missing_safety_doc)]
        pub unsafe extern "C" fn fmi3SetUInt64(instance: $crate::fmi3::types::Fmi3Instance, vr: *const $crate::fmi3::types::Fmi3ValueReference, nvr: usize, values: *const u64, n_values: usize) -> $crate::fmi3::types::Fmi3Status {
            // SAFETY: the host's arguments are forwarded unchanged to the glue, which checks them.
            unsafe { $crate::fmi3::exports::fmi3SetUInt64(instance, vr, nvr, values, n_values) }
        }

        /// See [`$crate::fmi3::exports::fmi3EnterContinuousTimeMode`].
        #[no_mangle]
        #[allow(unused_unsafe, clippy::too_many_arguments, clippy::missing_safety_doc)]
        pub unsafe extern "C" fn fmi3EnterContinuousTimeMode(instance: $crate::fmi3::types::Fmi3Instance) -> $crate::fmi3::types::Fmi3Status {
            // SAFETY: the host's arguments are forwarded unchanged to the glue, which checks them.
            unsafe { $crate::fmi3::exports::fmi3EnterContinuousTimeMode(instance) }
        }

        /// See [`$crate::fmi3::exports::fmi3CompletedIntegratorStep`].
        #[no_mangle]
        #[allow(unused_unsafe, clippy::too_many_arguments, clippy::missing_safety_doc)]
        pub unsafe extern "C" fn fmi3CompletedIntegratorStep(instance: $crate::fmi3::types::Fmi3Instance, no_set_fmu_state_prior: $crate::fmi3::types::Fmi3Boolean, enter_event_mode: *mut $crate::fmi3::types::Fmi3Boolean, terminate_simulation: *mut $crate::fmi3::types::Fmi3Boolean) -> $crate::fmi3::types::Fmi3Status {
            // SAFETY: the host's arguments are forwarded unchanged to the glue, which checks them.
            unsafe { $crate::fmi3::exports::fmi3CompletedIntegratorStep(instance, no_set_fmu_state_prior, enter_event_mode, terminate_simulation) }
        }

        /// See [`$crate::fmi3::exports::fmi3SetTime`].
        #[no_mangle]
        #[allow(unused_unsafe, clippy::too_many_arguments, clippy::missing_safety_doc)]
        pub unsafe extern "C" fn fmi3SetTime(instance: $crate::fmi3::types::Fmi3Instance, time: $crate::fmi3::types::Fmi3Float64) -> $crate::fmi3::types::Fmi3Status {
            // SAFETY: the host's arguments are forwarded unchanged to the glue, which checks them.
            unsafe { $crate::fmi3::exports::fmi3SetTime(instance, time) }
        }

        /// See [`$crate::fmi3::exports::fmi3SetContinuousStates`].
        #[no_mangle]
        #[allow(unused_unsafe, clippy::too_many_arguments, clippy::missing_safety_doc)]
        pub unsafe extern "C" fn fmi3SetContinuousStates(instance: $crate::fmi3::types::Fmi3Instance, states: *const $crate::fmi3::types::Fmi3Float64, n: usize) -> $crate::fmi3::types::Fmi3Status {
            // SAFETY: the host's arguments are forwarded unchanged to the glue, which checks them.
            unsafe { $crate::fmi3::exports::fmi3SetContinuousStates(instance, states, n) }
        }

        /// See [`$crate::fmi3::exports::fmi3GetContinuousStateDerivatives`].
        #[no_mangle]
        #[allow(unused_unsafe, clippy::too_many_arguments, clippy::missing_safety_doc)]
        pub unsafe extern "C" fn fmi3GetContinuousStateDerivatives(instance: $crate::fmi3::types::Fmi3Instance, derivatives: *mut $crate::fmi3::types::Fmi3Float64, n: usize) -> $crate::fmi3::types::Fmi3Status {
            // SAFETY: the host's arguments are forwarded unchanged to the glue, which checks them.
            unsafe { $crate::fmi3::exports::fmi3GetContinuousStateDerivatives(instance, derivatives, n) }
        }

        /// See [`$crate::fmi3::exports::fmi3GetEventIndicators`].
        #[no_mangle]
        #[allow(unused_unsafe, clippy::too_many_arguments, clippy::missing_safety_doc)]
        pub unsafe extern "C" fn fmi3GetEventIndicators(instance: $crate::fmi3::types::Fmi3Instance, indicators: *mut $crate::fmi3::types::Fmi3Float64, n: usize) -> $crate::fmi3::types::Fmi3Status {
            // SAFETY: the host's arguments are forwarded unchanged to the glue, which checks them.
            unsafe { $crate::fmi3::exports::fmi3GetEventIndicators(instance, indicators, n) }
        }

        /// See [`$crate::fmi3::exports::fmi3GetContinuousStates`].
        #[no_mangle]
        #[allow(unused_unsafe, clippy::too_many_arguments, clippy::missing_safety_doc)]
        pub unsafe extern "C" fn fmi3GetContinuousStates(instance: $crate::fmi3::types::Fmi3Instance, states: *mut $crate::fmi3::types::Fmi3Float64, n: usize) -> $crate::fmi3::types::Fmi3Status {
            // SAFETY: the host's arguments are forwarded unchanged to the glue, which checks them.
            unsafe { $crate::fmi3::exports::fmi3GetContinuousStates(instance, states, n) }
        }

        /// See [`$crate::fmi3::exports::fmi3GetNominalsOfContinuousStates`].
        #[no_mangle]
        #[allow(unused_unsafe, clippy::too_many_arguments, clippy::missing_safety_doc)]
        pub unsafe extern "C" fn fmi3GetNominalsOfContinuousStates(instance: $crate::fmi3::types::Fmi3Instance, nominals: *mut $crate::fmi3::types::Fmi3Float64, n: usize) -> $crate::fmi3::types::Fmi3Status {
            // SAFETY: the host's arguments are forwarded unchanged to the glue, which checks them.
            unsafe { $crate::fmi3::exports::fmi3GetNominalsOfContinuousStates(instance, nominals, n) }
        }

        /// See [`$crate::fmi3::exports::fmi3GetNumberOfEventIndicators`].
        #[no_mangle]
        #[allow(unused_unsafe, clippy::too_many_arguments, clippy::missing_safety_doc)]
        pub unsafe extern "C" fn fmi3GetNumberOfEventIndicators(instance: $crate::fmi3::types::Fmi3Instance, n: *mut usize) -> $crate::fmi3::types::Fmi3Status {
            // SAFETY: the host's arguments are forwarded unchanged to the glue, which checks them.
            unsafe { $crate::fmi3::exports::fmi3GetNumberOfEventIndicators(instance, n) }
        }

        /// See [`$crate::fmi3::exports::fmi3GetNumberOfContinuousStates`].
        #[no_mangle]
        #[allow(unused_unsafe, clippy::too_many_arguments, clippy::missing_safety_doc)]
        pub unsafe extern "C" fn fmi3GetNumberOfContinuousStates(instance: $crate::fmi3::types::Fmi3Instance, n: *mut usize) -> $crate::fmi3::types::Fmi3Status {
            // SAFETY: the host's arguments are forwarded unchanged to the glue, which checks them.
            unsafe { $crate::fmi3::exports::fmi3GetNumberOfContinuousStates(instance, n) }
        }
    };
}
