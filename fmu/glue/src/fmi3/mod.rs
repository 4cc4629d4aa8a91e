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
/// Every function runs its body in [`crate::ffi::exports`] (the bodies both standards share) or
/// [`crate::fmi3::exports`] (FMI 3.0's own), which check the pointers, the state machine and catch panics.
/// Invoke it once per cdylib.
#[macro_export]
macro_rules! export_fmi3 {
    ($($model:ty),+ $(,)?) => {
        // In a module of their own (re-exported), so that the imports of one standard's table do not meet
        // the other's, and the functions stay callable as Rust functions of the cdylib (the fuzz driver does).
        #[doc(hidden)]
        pub mod __fmu_glue_fmi3 {
            #[allow(unused_imports)]
            use super::*;
            use ::std::ffi::c_char;
            use $crate::ffi::exports as g;
            use $crate::fmi3::exports as g3;
            use $crate::fmi3::types::*;
            use $crate::state_machine::Call;
            const SERVED: &[$crate::component::Served] = &[$($crate::component::Served::of::<$model>()),+];
            // The base types no variable of these FMUs has: the arguments are checked, then any value
            // reference is refused (unknown, or of another type).
            macro_rules! none_of {
                ($name:literal) => {
                    |i: &mut dyn $crate::component::DynInstance, v: &[u32], _| i.refuse_type(v, $name)
                };
            }
            $crate::__export_shims! {
                fmi3GetVersion() -> *const c_char = c"3.0".as_ptr();
                fmi3InstantiateCoSimulation(
                    instance_name: Fmi3String, instantiation_token: Fmi3String, resource_path: Fmi3String,
                    _visible: Fmi3Boolean, logging_on: Fmi3Boolean, event_mode_used: Fmi3Boolean,
                    _early_return_allowed: Fmi3Boolean, _required_intermediate_variables: *const Fmi3ValueReference,
                    n_required_intermediate_variables: usize, instance_environment: Fmi3InstanceEnvironment,
                    log_message: Fmi3LogMessageCallback, _intermediate_update: Fmi3IntermediateUpdateCallback,
                ) -> Fmi3Instance = g3::instantiate_co_simulation(
                    SERVED, (instance_name, instantiation_token, resource_path), (logging_on, event_mode_used),
                    n_required_intermediate_variables, instance_environment, log_message,
                );
                // Co-Simulation only: NULL, with the reason logged.
                fmi3InstantiateModelExchange(
                    instance_name: Fmi3String, _instantiation_token: Fmi3String, _resource_path: Fmi3String,
                    _visible: Fmi3Boolean, _logging_on: Fmi3Boolean, instance_environment: Fmi3InstanceEnvironment,
                    log_message: Fmi3LogMessageCallback,
                ) -> Fmi3Instance
                    = g3::refuse_interface("fmi3InstantiateModelExchange", instance_name, instance_environment, log_message);
                fmi3InstantiateScheduledExecution(
                    instance_name: Fmi3String, _instantiation_token: Fmi3String, _resource_path: Fmi3String,
                    _visible: Fmi3Boolean, _logging_on: Fmi3Boolean, instance_environment: Fmi3InstanceEnvironment,
                    log_message: Fmi3LogMessageCallback, _clock_update: Fmi3ClockUpdateCallback,
                    _lock_preemption: Fmi3PreemptionCallback, _unlock_preemption: Fmi3PreemptionCallback,
                ) -> Fmi3Instance = g3::refuse_interface(
                    "fmi3InstantiateScheduledExecution", instance_name, instance_environment, log_message
                );
                fmi3FreeInstance(c: Fmi3Instance) = g::free_instance(c, Call::Fmi3FreeInstance);
                fmi3SetDebugLogging(c: Fmi3Instance, on: Fmi3Boolean, n: usize, categories: *const Fmi3String) -> Fmi3Status
                    = g::set_debug_logging(c, Call::Fmi3SetDebugLogging, on != FMI3_FALSE, n, categories);
                // FMI 2.0's fmi2SetupExperiment and fmi2EnterInitializationMode in one.
                fmi3EnterInitializationMode(
                    c: Fmi3Instance, tolerance_defined: Fmi3Boolean, tolerance: Fmi3Float64,
                    start_time: Fmi3Float64, stop_time_defined: Fmi3Boolean, stop_time: Fmi3Float64,
                ) -> Fmi3Status = g::setup_experiment(
                    c, Call::Fmi3EnterInitializationMode, (tolerance_defined.into(), tolerance), start_time,
                    (stop_time_defined.into(), stop_time), true,
                );
                // Step Mode follows (no Event Mode).
                fmi3ExitInitializationMode(c: Fmi3Instance) -> Fmi3Status
                    = g::simple(c, Call::Fmi3ExitInitializationMode, |i| i.exit_initialization_mode());
                fmi3Terminate(c: Fmi3Instance) -> Fmi3Status = g::simple(c, Call::Fmi3Terminate, |i| i.terminate());
                fmi3Reset(c: Fmi3Instance) -> Fmi3Status = g::simple(c, Call::Fmi3Reset, |i| i.reset());
                fmi3GetFloat64(c: Fmi3Instance, vr: *const Fmi3ValueReference, nvr: usize, values: *mut Fmi3Float64, n: usize) -> Fmi3Status
                    = g::get(c, Call::Fmi3GetFloat64, (vr, nvr), (values, n), g3::read_float64);
                fmi3GetInt32(c: Fmi3Instance, vr: *const Fmi3ValueReference, nvr: usize, values: *mut Fmi3Int32, n: usize) -> Fmi3Status
                    = g::get(c, Call::Fmi3GetInt32, (vr, nvr), (values, n), |i, v, o| i.get_integer(v, o));
                fmi3GetBoolean(c: Fmi3Instance, vr: *const Fmi3ValueReference, nvr: usize, values: *mut Fmi3Boolean, n: usize) -> Fmi3Status
                    = g::get(c, Call::Fmi3GetBoolean, (vr, nvr), (values, n), g::read_booleans(u8::from));
                fmi3GetString(c: Fmi3Instance, vr: *const Fmi3ValueReference, nvr: usize, values: *mut Fmi3String, n: usize) -> Fmi3Status
                    = g::get(c, Call::Fmi3GetString, (vr, nvr), (values, n), g::read_strings);
                fmi3SetFloat64(c: Fmi3Instance, vr: *const Fmi3ValueReference, nvr: usize, values: *const Fmi3Float64, n: usize) -> Fmi3Status
                    = g::set(c, Call::Fmi3SetFloat64, (vr, nvr), (values, n), g3::write_float64);
                fmi3SetInt32(c: Fmi3Instance, vr: *const Fmi3ValueReference, nvr: usize, values: *const Fmi3Int32, n: usize) -> Fmi3Status
                    = g::set(c, Call::Fmi3SetInt32, (vr, nvr), (values, n), |i, v, x| i.set_integer(v, x));
                fmi3SetBoolean(c: Fmi3Instance, vr: *const Fmi3ValueReference, nvr: usize, values: *const Fmi3Boolean, n: usize) -> Fmi3Status
                    = g::set(c, Call::Fmi3SetBoolean, (vr, nvr), (values, n), g::write_booleans(|b: Fmi3Boolean| b != FMI3_FALSE));
                fmi3SetString(c: Fmi3Instance, vr: *const Fmi3ValueReference, nvr: usize, values: *const Fmi3String, n: usize) -> Fmi3Status
                    = g::set(c, Call::Fmi3SetString, (vr, nvr), (values, n), |i, v, _| i.set_string(v));
                fmi3GetFloat32(c: Fmi3Instance, vr: *const Fmi3ValueReference, nvr: usize, values: *mut f32, n: usize) -> Fmi3Status
                    = g::get(c, Call::Fmi3GetFloat32, (vr, nvr), (values, n), none_of!("Float32"));
                fmi3SetFloat32(c: Fmi3Instance, vr: *const Fmi3ValueReference, nvr: usize, values: *const f32, n: usize) -> Fmi3Status
                    = g::set(c, Call::Fmi3SetFloat32, (vr, nvr), (values, n), none_of!("Float32"));
                fmi3GetInt8(c: Fmi3Instance, vr: *const Fmi3ValueReference, nvr: usize, values: *mut i8, n: usize) -> Fmi3Status
                    = g::get(c, Call::Fmi3GetInt8, (vr, nvr), (values, n), none_of!("Int8"));
                fmi3SetInt8(c: Fmi3Instance, vr: *const Fmi3ValueReference, nvr: usize, values: *const i8, n: usize) -> Fmi3Status
                    = g::set(c, Call::Fmi3SetInt8, (vr, nvr), (values, n), none_of!("Int8"));
                fmi3GetUInt8(c: Fmi3Instance, vr: *const Fmi3ValueReference, nvr: usize, values: *mut u8, n: usize) -> Fmi3Status
                    = g::get(c, Call::Fmi3GetUInt8, (vr, nvr), (values, n), none_of!("UInt8"));
                fmi3SetUInt8(c: Fmi3Instance, vr: *const Fmi3ValueReference, nvr: usize, values: *const u8, n: usize) -> Fmi3Status
                    = g::set(c, Call::Fmi3SetUInt8, (vr, nvr), (values, n), none_of!("UInt8"));
                fmi3GetInt16(c: Fmi3Instance, vr: *const Fmi3ValueReference, nvr: usize, values: *mut i16, n: usize) -> Fmi3Status
                    = g::get(c, Call::Fmi3GetInt16, (vr, nvr), (values, n), none_of!("Int16"));
                fmi3SetInt16(c: Fmi3Instance, vr: *const Fmi3ValueReference, nvr: usize, values: *const i16, n: usize) -> Fmi3Status
                    = g::set(c, Call::Fmi3SetInt16, (vr, nvr), (values, n), none_of!("Int16"));
                fmi3GetUInt16(c: Fmi3Instance, vr: *const Fmi3ValueReference, nvr: usize, values: *mut u16, n: usize) -> Fmi3Status
                    = g::get(c, Call::Fmi3GetUInt16, (vr, nvr), (values, n), none_of!("UInt16"));
                fmi3SetUInt16(c: Fmi3Instance, vr: *const Fmi3ValueReference, nvr: usize, values: *const u16, n: usize) -> Fmi3Status
                    = g::set(c, Call::Fmi3SetUInt16, (vr, nvr), (values, n), none_of!("UInt16"));
                fmi3GetUInt32(c: Fmi3Instance, vr: *const Fmi3ValueReference, nvr: usize, values: *mut u32, n: usize) -> Fmi3Status
                    = g::get(c, Call::Fmi3GetUInt32, (vr, nvr), (values, n), none_of!("UInt32"));
                fmi3SetUInt32(c: Fmi3Instance, vr: *const Fmi3ValueReference, nvr: usize, values: *const u32, n: usize) -> Fmi3Status
                    = g::set(c, Call::Fmi3SetUInt32, (vr, nvr), (values, n), none_of!("UInt32"));
                fmi3GetInt64(c: Fmi3Instance, vr: *const Fmi3ValueReference, nvr: usize, values: *mut i64, n: usize) -> Fmi3Status
                    = g::get(c, Call::Fmi3GetInt64, (vr, nvr), (values, n), none_of!("Int64"));
                fmi3SetInt64(c: Fmi3Instance, vr: *const Fmi3ValueReference, nvr: usize, values: *const i64, n: usize) -> Fmi3Status
                    = g::set(c, Call::Fmi3SetInt64, (vr, nvr), (values, n), none_of!("Int64"));
                fmi3GetUInt64(c: Fmi3Instance, vr: *const Fmi3ValueReference, nvr: usize, values: *mut u64, n: usize) -> Fmi3Status
                    = g::get(c, Call::Fmi3GetUInt64, (vr, nvr), (values, n), none_of!("UInt64"));
                fmi3SetUInt64(c: Fmi3Instance, vr: *const Fmi3ValueReference, nvr: usize, values: *const u64, n: usize) -> Fmi3Status
                    = g::set(c, Call::Fmi3SetUInt64, (vr, nvr), (values, n), none_of!("UInt64"));
                fmi3GetBinary(
                    c: Fmi3Instance, vr: *const Fmi3ValueReference, nvr: usize, _sizes: *mut usize, values: *mut Fmi3Binary,
                    n: usize,
                ) -> Fmi3Status = g::get(c, Call::Fmi3GetBinary, (vr, nvr), (values, n), none_of!("Binary"));
                fmi3SetBinary(
                    c: Fmi3Instance, vr: *const Fmi3ValueReference, nvr: usize, _sizes: *const usize,
                    values: *const Fmi3Binary, n: usize,
                ) -> Fmi3Status = g::set(c, Call::Fmi3SetBinary, (vr, nvr), (values, n), none_of!("Binary"));
                fmi3GetClock(c: Fmi3Instance, vr: *const Fmi3ValueReference, nvr: usize, values: *mut Fmi3Clock) -> Fmi3Status
                    = g::get(c, Call::Fmi3GetClock, (vr, nvr), (values, nvr), none_of!("Clock"));
                fmi3SetClock(c: Fmi3Instance, vr: *const Fmi3ValueReference, nvr: usize, values: *const Fmi3Clock) -> Fmi3Status
                    = g::set(c, Call::Fmi3SetClock, (vr, nvr), (values, nvr), none_of!("Clock"));
                fmi3GetFMUState(c: Fmi3Instance, state: *mut Fmi3FmuState) -> Fmi3Status
                    = g::get_fmu_state(c, Call::Fmi3GetFmuState, state);
                fmi3SetFMUState(c: Fmi3Instance, state: Fmi3FmuState) -> Fmi3Status
                    = g::set_fmu_state(c, Call::Fmi3SetFmuState, state);
                fmi3FreeFMUState(c: Fmi3Instance, state: *mut Fmi3FmuState) -> Fmi3Status
                    = g::free_fmu_state(c, Call::Fmi3FreeFmuState, state);
                fmi3SerializedFMUStateSize(c: Fmi3Instance, state: Fmi3FmuState, size: *mut usize) -> Fmi3Status
                    = g::serialized_fmu_state_size(c, Call::Fmi3SerializedFmuStateSize, state, size);
                fmi3SerializeFMUState(c: Fmi3Instance, state: Fmi3FmuState, bytes: *mut Fmi3Byte, size: usize) -> Fmi3Status
                    = g::serialize_fmu_state(c, Call::Fmi3SerializeFmuState, state, bytes, size);
                fmi3DeserializeFMUState(c: Fmi3Instance, bytes: *const Fmi3Byte, size: usize, state: *mut Fmi3FmuState) -> Fmi3Status
                    = g::deserialize_fmu_state(c, Call::Fmi3DeserializeFmuState, bytes, size, state);
                fmi3DoStep(
                    c: Fmi3Instance, t: Fmi3Float64, h: Fmi3Float64, _no_set_prior: Fmi3Boolean,
                    event_handling_needed: *mut Fmi3Boolean, terminate_simulation: *mut Fmi3Boolean,
                    early_return: *mut Fmi3Boolean, last_successful_time: *mut Fmi3Float64,
                ) -> Fmi3Status = g3::do_step(
                    c, t, h, [event_handling_needed, terminate_simulation, early_return], last_successful_time
                );
                // What this FMU does not provide: each is refused with the reason (the capability flag).
                fmi3EnterEventMode(c: Fmi3Instance) -> Fmi3Status
                    = g::not_provided(c, Call::Fmi3EnterEventMode, "this FMU has no Event Mode (hasEventMode = false)");
                fmi3GetNumberOfVariableDependencies(
                    c: Fmi3Instance, _vr: Fmi3ValueReference, _n: *mut usize,
                ) -> Fmi3Status
                    = g::not_provided(c, Call::Fmi3GetNumberOfVariableDependencies, "providesPerElementDependencies = false (see ModelStructure)");
                fmi3GetVariableDependencies(
                    c: Fmi3Instance, _dependent: Fmi3ValueReference, _element_indices_of_dependent: *mut usize,
                    _independents: *mut Fmi3ValueReference, _element_indices_of_independents: *mut usize,
                    _dependency_kinds: *mut Fmi3DependencyKind, _n_dependencies: usize,
                ) -> Fmi3Status
                    = g::not_provided(c, Call::Fmi3GetVariableDependencies, "providesPerElementDependencies = false (see ModelStructure)");
                fmi3GetDirectionalDerivative(
                    c: Fmi3Instance, _unknowns: *const Fmi3ValueReference, _n_unknowns: usize, _knowns: *const
                    Fmi3ValueReference, _n_knowns: usize, _seed: *const Fmi3Float64, _n_seed: usize, _sensitivity:
                    *mut Fmi3Float64, _n_sensitivity: usize,
                ) -> Fmi3Status
                    = g::not_provided(c, Call::Fmi3GetDirectionalDerivative, "providesDirectionalDerivatives = false");
                fmi3GetAdjointDerivative(
                    c: Fmi3Instance, _unknowns: *const Fmi3ValueReference, _n_unknowns: usize, _knowns: *const
                    Fmi3ValueReference, _n_knowns: usize, _seed: *const Fmi3Float64, _n_seed: usize, _sensitivity:
                    *mut Fmi3Float64, _n_sensitivity: usize,
                ) -> Fmi3Status
                    = g::not_provided(c, Call::Fmi3GetAdjointDerivative, "providesAdjointDerivatives = false");
                fmi3EnterConfigurationMode(c: Fmi3Instance) -> Fmi3Status
                    = g::not_provided(c, Call::Fmi3EnterConfigurationMode, "no structural parameters, so no Configuration Mode (set parameters in Instantiated or Initialization Mode)");
                fmi3ExitConfigurationMode(c: Fmi3Instance) -> Fmi3Status
                    = g::not_provided(c, Call::Fmi3ExitConfigurationMode, "no structural parameters, so no Configuration Mode");
                fmi3GetIntervalDecimal(
                    c: Fmi3Instance, _vr: *const Fmi3ValueReference, _nvr: usize, _intervals: *mut Fmi3Float64,
                    _qualifiers: *mut Fmi3IntervalQualifier,
                ) -> Fmi3Status
                    = g::not_provided(c, Call::Fmi3GetIntervalDecimal, "no clocks");
                fmi3GetIntervalFraction(
                    c: Fmi3Instance, _vr: *const Fmi3ValueReference, _nvr: usize, _counters: *mut u64, _resolutions:
                    *mut u64, _qualifiers: *mut Fmi3IntervalQualifier,
                ) -> Fmi3Status
                    = g::not_provided(c, Call::Fmi3GetIntervalFraction, "no clocks");
                fmi3GetShiftDecimal(
                    c: Fmi3Instance, _vr: *const Fmi3ValueReference, _nvr: usize, _shifts: *mut Fmi3Float64,
                ) -> Fmi3Status
                    = g::not_provided(c, Call::Fmi3GetShiftDecimal, "no clocks");
                fmi3GetShiftFraction(
                    c: Fmi3Instance, _vr: *const Fmi3ValueReference, _nvr: usize, _counters: *mut u64, _resolutions:
                    *mut u64,
                ) -> Fmi3Status
                    = g::not_provided(c, Call::Fmi3GetShiftFraction, "no clocks");
                fmi3SetIntervalDecimal(
                    c: Fmi3Instance, _vr: *const Fmi3ValueReference, _nvr: usize, _intervals: *const Fmi3Float64,
                ) -> Fmi3Status
                    = g::not_provided(c, Call::Fmi3SetIntervalDecimal, "no clocks");
                fmi3SetIntervalFraction(
                    c: Fmi3Instance, _vr: *const Fmi3ValueReference, _nvr: usize, _counters: *const u64,
                    _resolutions: *const u64,
                ) -> Fmi3Status
                    = g::not_provided(c, Call::Fmi3SetIntervalFraction, "no clocks");
                fmi3SetShiftDecimal(
                    c: Fmi3Instance, _vr: *const Fmi3ValueReference, _nvr: usize, _shifts: *const Fmi3Float64,
                ) -> Fmi3Status
                    = g::not_provided(c, Call::Fmi3SetShiftDecimal, "no clocks");
                fmi3SetShiftFraction(
                    c: Fmi3Instance, _vr: *const Fmi3ValueReference, _nvr: usize, _counters: *const u64,
                    _resolutions: *const u64,
                ) -> Fmi3Status
                    = g::not_provided(c, Call::Fmi3SetShiftFraction, "no clocks");
                fmi3EvaluateDiscreteStates(c: Fmi3Instance) -> Fmi3Status
                    = g::not_provided(c, Call::Fmi3EvaluateDiscreteStates, "providesEvaluateDiscreteStates = false");
                fmi3UpdateDiscreteStates(
                    c: Fmi3Instance, _discrete_states_need_update: *mut Fmi3Boolean, _terminate_simulation: *mut
                    Fmi3Boolean, _nominals_of_continuous_states_changed: *mut Fmi3Boolean,
                    _values_of_continuous_states_changed: *mut Fmi3Boolean, _next_event_time_defined: *mut
                    Fmi3Boolean, _next_event_time: *mut Fmi3Float64,
                ) -> Fmi3Status
                    = g::not_provided(c, Call::Fmi3UpdateDiscreteStates, "this FMU has no Event Mode (hasEventMode = false)");
                fmi3EnterStepMode(c: Fmi3Instance) -> Fmi3Status
                    = g::not_provided(c, Call::Fmi3EnterStepMode, "this FMU has no Event Mode: fmi3ExitInitializationMode enters Step Mode");
                fmi3GetOutputDerivatives(
                    c: Fmi3Instance, _vr: *const Fmi3ValueReference, _nvr: usize, _orders: *const Fmi3Int32,
                    _values: *mut Fmi3Float64, _n_values: usize,
                ) -> Fmi3Status
                    = g::not_provided(c, Call::Fmi3GetOutputDerivatives, "maxOutputDerivativeOrder = 0");
                fmi3ActivateModelPartition(
                    c: Fmi3Instance, _clock_reference: Fmi3ValueReference, _activation_time: Fmi3Float64,
                ) -> Fmi3Status
                    = g::not_provided(c, Call::Fmi3ActivateModelPartition, "a Scheduled Execution function (this FMU is Co-Simulation only)");
                fmi3EnterContinuousTimeMode(c: Fmi3Instance) -> Fmi3Status
                    = g::not_provided(c, Call::Fmi3EnterContinuousTimeMode, "a Model Exchange function (this FMU is Co-Simulation only)");
                fmi3CompletedIntegratorStep(
                    c: Fmi3Instance, _no_set_fmu_state_prior: Fmi3Boolean, _enter_event_mode: *mut Fmi3Boolean,
                    _terminate_simulation: *mut Fmi3Boolean,
                ) -> Fmi3Status
                    = g::not_provided(c, Call::Fmi3CompletedIntegratorStep, "a Model Exchange function (this FMU is Co-Simulation only)");
                fmi3SetTime(c: Fmi3Instance, _time: Fmi3Float64) -> Fmi3Status
                    = g::not_provided(c, Call::Fmi3SetTime, "a Model Exchange function (this FMU is Co-Simulation only)");
                fmi3SetContinuousStates(c: Fmi3Instance, _states: *const Fmi3Float64, _n: usize) -> Fmi3Status
                    = g::not_provided(c, Call::Fmi3SetContinuousStates, "a Model Exchange function (this FMU is Co-Simulation only)");
                fmi3GetContinuousStateDerivatives(
                    c: Fmi3Instance, _derivatives: *mut Fmi3Float64, _n: usize,
                ) -> Fmi3Status
                    = g::not_provided(c, Call::Fmi3GetContinuousStateDerivatives, "a Model Exchange function (this FMU is Co-Simulation only)");
                fmi3GetEventIndicators(c: Fmi3Instance, _indicators: *mut Fmi3Float64, _n: usize) -> Fmi3Status
                    = g::not_provided(c, Call::Fmi3GetEventIndicators, "a Model Exchange function (this FMU is Co-Simulation only)");
                fmi3GetContinuousStates(c: Fmi3Instance, _states: *mut Fmi3Float64, _n: usize) -> Fmi3Status
                    = g::not_provided(c, Call::Fmi3GetContinuousStates, "a Model Exchange function (this FMU is Co-Simulation only)");
                fmi3GetNominalsOfContinuousStates(c: Fmi3Instance, _nominals: *mut Fmi3Float64, _n: usize) -> Fmi3Status
                    = g::not_provided(c, Call::Fmi3GetNominalsOfContinuousStates, "a Model Exchange function (this FMU is Co-Simulation only)");
                fmi3GetNumberOfEventIndicators(c: Fmi3Instance, _n: *mut usize) -> Fmi3Status
                    = g::not_provided(c, Call::Fmi3GetNumberOfEventIndicators, "a Model Exchange function (this FMU is Co-Simulation only)");
                fmi3GetNumberOfContinuousStates(c: Fmi3Instance, _n: *mut usize) -> Fmi3Status
                    = g::not_provided(c, Call::Fmi3GetNumberOfContinuousStates, "a Model Exchange function (this FMU is Co-Simulation only)");
            }
        }
        pub use __fmu_glue_fmi3::*;
    };
}
