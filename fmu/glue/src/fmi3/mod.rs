//! FMI 3.0 Co-Simulation beside FMI 2.0, from the same variable tables and the same instance: what differs
//! between the standards, written once more.
//!
//! - [`types`]: FMI 3.0's C types where they differ (one-byte Booleans, the log message callback);
//! - [`exports`]: every `fmi3*` function, on the glue's guarded path (the instance, the state machine of
//!   [`crate::state_machine`], the step rules of [`crate::instance::Instance::do_step`]); exported by
//!   [`crate::export_fmi3!`] from the cdylib that also exports the `fmi2*` functions;
//! - [`description`]: the FMI 3.0 `modelDescription.xml` of a variable table.
//!
//! Messages are worded in the host's standard where they are made (the call's own name, [`crate::state_machine::Mode::name_in`],
//! [`crate::variables::type_word`]).

pub mod description;
pub mod exports;
pub mod types;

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
        // In a module of their own (re-exported), so that the imports of one standard's table do not meet
        // the other's, and the shims stay callable as Rust functions of the cdylib (the fuzz driver does).
        #[doc(hidden)]
        pub mod __fmu_glue_fmi3 {
            #[allow(unused_imports)]
            use super::*;
            use ::std::ffi::c_char;
            use $crate::fmi3::exports as glue;
            use $crate::fmi3::types::*;
            const SERVED: &[$crate::component::Served] = &[$($crate::component::Served::of::<$model>()),+];
            $crate::__export_shims! {
                fmi3GetVersion() -> *const c_char;
                @SERVED fmi3InstantiateCoSimulation(
                    instance_name: Fmi3String, instantiation_token: Fmi3String, resource_path_arg: Fmi3String,
                    _visible: Fmi3Boolean, logging_on: Fmi3Boolean, event_mode_used: Fmi3Boolean,
                    _early_return_allowed: Fmi3Boolean, required_intermediate_variables: *const Fmi3ValueReference,
                    n_required_intermediate_variables: usize, instance_environment: Fmi3InstanceEnvironment,
                    log_message: Fmi3LogMessageCallback, _intermediate_update: Fmi3IntermediateUpdateCallback,
                ) -> Fmi3Instance;
                fmi3InstantiateModelExchange(
                    instance_name: Fmi3String, _instantiation_token: Fmi3String, _resource_path: Fmi3String,
                    _visible: Fmi3Boolean, _logging_on: Fmi3Boolean, instance_environment: Fmi3InstanceEnvironment,
                    log_message: Fmi3LogMessageCallback,
                ) -> Fmi3Instance;
                fmi3InstantiateScheduledExecution(
                    instance_name: Fmi3String, _instantiation_token: Fmi3String, _resource_path: Fmi3String,
                    _visible: Fmi3Boolean, _logging_on: Fmi3Boolean, instance_environment: Fmi3InstanceEnvironment,
                    log_message: Fmi3LogMessageCallback, _clock_update: Fmi3ClockUpdateCallback,
                    _lock_preemption: Fmi3PreemptionCallback, _unlock_preemption: Fmi3PreemptionCallback,
                ) -> Fmi3Instance;
                fmi3FreeInstance(instance: Fmi3Instance);
                fmi3SetDebugLogging(
                    instance: Fmi3Instance, logging_on: Fmi3Boolean, n_categories: usize, categories: *const Fmi3String,
                ) -> Fmi3Status;
                fmi3EnterInitializationMode(
                    instance: Fmi3Instance, tolerance_defined: Fmi3Boolean, tolerance: Fmi3Float64,
                    start_time: Fmi3Float64, stop_time_defined: Fmi3Boolean, stop_time: Fmi3Float64,
                ) -> Fmi3Status;
                fmi3ExitInitializationMode(instance: Fmi3Instance) -> Fmi3Status;
                fmi3EnterEventMode(instance: Fmi3Instance) -> Fmi3Status;
                fmi3Terminate(instance: Fmi3Instance) -> Fmi3Status;
                fmi3Reset(instance: Fmi3Instance) -> Fmi3Status;
                fmi3GetFloat64(
                    instance: Fmi3Instance, vr: *const Fmi3ValueReference, nvr: usize, values: *mut Fmi3Float64,
                    n_values: usize,
                ) -> Fmi3Status;
                fmi3GetInt32(
                    instance: Fmi3Instance, vr: *const Fmi3ValueReference, nvr: usize, values: *mut Fmi3Int32,
                    n_values: usize,
                ) -> Fmi3Status;
                fmi3GetBoolean(
                    instance: Fmi3Instance, vr: *const Fmi3ValueReference, nvr: usize, values: *mut Fmi3Boolean,
                    n_values: usize,
                ) -> Fmi3Status;
                fmi3GetString(
                    instance: Fmi3Instance, vr: *const Fmi3ValueReference, nvr: usize, values: *mut Fmi3String,
                    n_values: usize,
                ) -> Fmi3Status;
                fmi3SetFloat64(
                    instance: Fmi3Instance, vr: *const Fmi3ValueReference, nvr: usize, values: *const Fmi3Float64,
                    n_values: usize,
                ) -> Fmi3Status;
                fmi3SetInt32(
                    instance: Fmi3Instance, vr: *const Fmi3ValueReference, nvr: usize, values: *const Fmi3Int32,
                    n_values: usize,
                ) -> Fmi3Status;
                fmi3SetBoolean(
                    instance: Fmi3Instance, vr: *const Fmi3ValueReference, nvr: usize, values: *const Fmi3Boolean,
                    n_values: usize,
                ) -> Fmi3Status;
                fmi3SetString(
                    instance: Fmi3Instance, vr: *const Fmi3ValueReference, nvr: usize, values: *const Fmi3String,
                    n_values: usize,
                ) -> Fmi3Status;
                fmi3GetBinary(
                    instance: Fmi3Instance, vr: *const Fmi3ValueReference, nvr: usize, value_sizes: *mut usize,
                    values: *mut Fmi3Binary, n_values: usize,
                ) -> Fmi3Status;
                fmi3SetBinary(
                    instance: Fmi3Instance, vr: *const Fmi3ValueReference, nvr: usize, value_sizes: *const usize,
                    values: *const Fmi3Binary, n_values: usize,
                ) -> Fmi3Status;
                fmi3GetClock(
                    instance: Fmi3Instance, vr: *const Fmi3ValueReference, nvr: usize, values: *mut Fmi3Clock,
                ) -> Fmi3Status;
                fmi3SetClock(
                    instance: Fmi3Instance, vr: *const Fmi3ValueReference, nvr: usize, values: *const Fmi3Clock,
                ) -> Fmi3Status;
                fmi3GetNumberOfVariableDependencies(
                    instance: Fmi3Instance, _vr: Fmi3ValueReference, _n: *mut usize,
                ) -> Fmi3Status;
                fmi3GetVariableDependencies(
                    instance: Fmi3Instance, _dependent: Fmi3ValueReference, _element_indices_of_dependent: *mut usize,
                    _independents: *mut Fmi3ValueReference, _element_indices_of_independents: *mut usize,
                    _dependency_kinds: *mut Fmi3DependencyKind, _n_dependencies: usize,
                ) -> Fmi3Status;
                fmi3GetFMUState(instance: Fmi3Instance, state: *mut Fmi3FmuState) -> Fmi3Status;
                fmi3SetFMUState(instance: Fmi3Instance, state: Fmi3FmuState) -> Fmi3Status;
                fmi3FreeFMUState(instance: Fmi3Instance, state: *mut Fmi3FmuState) -> Fmi3Status;
                fmi3SerializedFMUStateSize(instance: Fmi3Instance, state: Fmi3FmuState, size: *mut usize) -> Fmi3Status;
                fmi3SerializeFMUState(
                    instance: Fmi3Instance, state: Fmi3FmuState, serialized_state: *mut Fmi3Byte, size: usize,
                ) -> Fmi3Status;
                fmi3DeserializeFMUState(
                    instance: Fmi3Instance, serialized_state: *const Fmi3Byte, size: usize, state: *mut Fmi3FmuState,
                ) -> Fmi3Status;
                fmi3GetDirectionalDerivative(
                    instance: Fmi3Instance, _unknowns: *const Fmi3ValueReference, _n_unknowns: usize,
                    _knowns: *const Fmi3ValueReference, _n_knowns: usize, _seed: *const Fmi3Float64, _n_seed: usize,
                    _sensitivity: *mut Fmi3Float64, _n_sensitivity: usize,
                ) -> Fmi3Status;
                fmi3GetAdjointDerivative(
                    instance: Fmi3Instance, _unknowns: *const Fmi3ValueReference, _n_unknowns: usize,
                    _knowns: *const Fmi3ValueReference, _n_knowns: usize, _seed: *const Fmi3Float64, _n_seed: usize,
                    _sensitivity: *mut Fmi3Float64, _n_sensitivity: usize,
                ) -> Fmi3Status;
                fmi3EnterConfigurationMode(instance: Fmi3Instance) -> Fmi3Status;
                fmi3ExitConfigurationMode(instance: Fmi3Instance) -> Fmi3Status;
                fmi3GetIntervalDecimal(
                    instance: Fmi3Instance, _vr: *const Fmi3ValueReference, _nvr: usize, _intervals: *mut Fmi3Float64,
                    _qualifiers: *mut Fmi3IntervalQualifier,
                ) -> Fmi3Status;
                fmi3GetIntervalFraction(
                    instance: Fmi3Instance, _vr: *const Fmi3ValueReference, _nvr: usize, _counters: *mut u64,
                    _resolutions: *mut u64, _qualifiers: *mut Fmi3IntervalQualifier,
                ) -> Fmi3Status;
                fmi3GetShiftDecimal(
                    instance: Fmi3Instance, _vr: *const Fmi3ValueReference, _nvr: usize, _shifts: *mut Fmi3Float64,
                ) -> Fmi3Status;
                fmi3GetShiftFraction(
                    instance: Fmi3Instance, _vr: *const Fmi3ValueReference, _nvr: usize, _counters: *mut u64,
                    _resolutions: *mut u64,
                ) -> Fmi3Status;
                fmi3SetIntervalDecimal(
                    instance: Fmi3Instance, _vr: *const Fmi3ValueReference, _nvr: usize, _intervals: *const Fmi3Float64,
                ) -> Fmi3Status;
                fmi3SetIntervalFraction(
                    instance: Fmi3Instance, _vr: *const Fmi3ValueReference, _nvr: usize, _counters: *const u64,
                    _resolutions: *const u64,
                ) -> Fmi3Status;
                fmi3SetShiftDecimal(
                    instance: Fmi3Instance, _vr: *const Fmi3ValueReference, _nvr: usize, _shifts: *const Fmi3Float64,
                ) -> Fmi3Status;
                fmi3SetShiftFraction(
                    instance: Fmi3Instance, _vr: *const Fmi3ValueReference, _nvr: usize, _counters: *const u64,
                    _resolutions: *const u64,
                ) -> Fmi3Status;
                fmi3EvaluateDiscreteStates(instance: Fmi3Instance) -> Fmi3Status;
                fmi3UpdateDiscreteStates(
                    instance: Fmi3Instance, _discrete_states_need_update: *mut Fmi3Boolean,
                    _terminate_simulation: *mut Fmi3Boolean, _nominals_of_continuous_states_changed: *mut Fmi3Boolean,
                    _values_of_continuous_states_changed: *mut Fmi3Boolean, _next_event_time_defined: *mut Fmi3Boolean,
                    _next_event_time: *mut Fmi3Float64,
                ) -> Fmi3Status;
                fmi3EnterStepMode(instance: Fmi3Instance) -> Fmi3Status;
                fmi3GetOutputDerivatives(
                    instance: Fmi3Instance, _vr: *const Fmi3ValueReference, _nvr: usize, _orders: *const Fmi3Int32,
                    _values: *mut Fmi3Float64, _n_values: usize,
                ) -> Fmi3Status;
                fmi3DoStep(
                    instance: Fmi3Instance, current_communication_point: Fmi3Float64,
                    communication_step_size: Fmi3Float64, _no_set_fmu_state_prior_to_current_point: Fmi3Boolean,
                    event_handling_needed: *mut Fmi3Boolean, terminate_simulation: *mut Fmi3Boolean,
                    early_return: *mut Fmi3Boolean, last_successful_time: *mut Fmi3Float64,
                ) -> Fmi3Status;
                fmi3ActivateModelPartition(
                    instance: Fmi3Instance, _clock_reference: Fmi3ValueReference, _activation_time: Fmi3Float64,
                ) -> Fmi3Status;
                fmi3GetFloat32(
                    instance: Fmi3Instance, vr: *const Fmi3ValueReference, nvr: usize, values: *mut f32,
                    n_values: usize,
                ) -> Fmi3Status;
                fmi3SetFloat32(
                    instance: Fmi3Instance, vr: *const Fmi3ValueReference, nvr: usize, values: *const f32,
                    n_values: usize,
                ) -> Fmi3Status;
                fmi3GetInt8(
                    instance: Fmi3Instance, vr: *const Fmi3ValueReference, nvr: usize, values: *mut i8, n_values: usize,
                ) -> Fmi3Status;
                fmi3SetInt8(
                    instance: Fmi3Instance, vr: *const Fmi3ValueReference, nvr: usize, values: *const i8,
                    n_values: usize,
                ) -> Fmi3Status;
                fmi3GetUInt8(
                    instance: Fmi3Instance, vr: *const Fmi3ValueReference, nvr: usize, values: *mut u8, n_values: usize,
                ) -> Fmi3Status;
                fmi3SetUInt8(
                    instance: Fmi3Instance, vr: *const Fmi3ValueReference, nvr: usize, values: *const u8,
                    n_values: usize,
                ) -> Fmi3Status;
                fmi3GetInt16(
                    instance: Fmi3Instance, vr: *const Fmi3ValueReference, nvr: usize, values: *mut i16,
                    n_values: usize,
                ) -> Fmi3Status;
                fmi3SetInt16(
                    instance: Fmi3Instance, vr: *const Fmi3ValueReference, nvr: usize, values: *const i16,
                    n_values: usize,
                ) -> Fmi3Status;
                fmi3GetUInt16(
                    instance: Fmi3Instance, vr: *const Fmi3ValueReference, nvr: usize, values: *mut u16,
                    n_values: usize,
                ) -> Fmi3Status;
                fmi3SetUInt16(
                    instance: Fmi3Instance, vr: *const Fmi3ValueReference, nvr: usize, values: *const u16,
                    n_values: usize,
                ) -> Fmi3Status;
                fmi3GetUInt32(
                    instance: Fmi3Instance, vr: *const Fmi3ValueReference, nvr: usize, values: *mut u32,
                    n_values: usize,
                ) -> Fmi3Status;
                fmi3SetUInt32(
                    instance: Fmi3Instance, vr: *const Fmi3ValueReference, nvr: usize, values: *const u32,
                    n_values: usize,
                ) -> Fmi3Status;
                fmi3GetInt64(
                    instance: Fmi3Instance, vr: *const Fmi3ValueReference, nvr: usize, values: *mut i64,
                    n_values: usize,
                ) -> Fmi3Status;
                fmi3SetInt64(
                    instance: Fmi3Instance, vr: *const Fmi3ValueReference, nvr: usize, values: *const i64,
                    n_values: usize,
                ) -> Fmi3Status;
                fmi3GetUInt64(
                    instance: Fmi3Instance, vr: *const Fmi3ValueReference, nvr: usize, values: *mut u64,
                    n_values: usize,
                ) -> Fmi3Status;
                fmi3SetUInt64(
                    instance: Fmi3Instance, vr: *const Fmi3ValueReference, nvr: usize, values: *const u64,
                    n_values: usize,
                ) -> Fmi3Status;
                fmi3EnterContinuousTimeMode(instance: Fmi3Instance) -> Fmi3Status;
                fmi3CompletedIntegratorStep(
                    instance: Fmi3Instance, no_set_fmu_state_prior: Fmi3Boolean, enter_event_mode: *mut Fmi3Boolean,
                    terminate_simulation: *mut Fmi3Boolean,
                ) -> Fmi3Status;
                fmi3SetTime(instance: Fmi3Instance, time: Fmi3Float64) -> Fmi3Status;
                fmi3SetContinuousStates(instance: Fmi3Instance, states: *const Fmi3Float64, n: usize) -> Fmi3Status;
                fmi3GetContinuousStateDerivatives(
                    instance: Fmi3Instance, derivatives: *mut Fmi3Float64, n: usize,
                ) -> Fmi3Status;
                fmi3GetEventIndicators(instance: Fmi3Instance, indicators: *mut Fmi3Float64, n: usize) -> Fmi3Status;
                fmi3GetContinuousStates(instance: Fmi3Instance, states: *mut Fmi3Float64, n: usize) -> Fmi3Status;
                fmi3GetNominalsOfContinuousStates(
                    instance: Fmi3Instance, nominals: *mut Fmi3Float64, n: usize,
                ) -> Fmi3Status;
                fmi3GetNumberOfEventIndicators(instance: Fmi3Instance, n: *mut usize) -> Fmi3Status;
                fmi3GetNumberOfContinuousStates(instance: Fmi3Instance, n: *mut usize) -> Fmi3Status;
            }
        }
        pub use __fmu_glue_fmi3::*;
    };
}
