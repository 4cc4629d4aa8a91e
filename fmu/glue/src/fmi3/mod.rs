//! FMI 3.0 Co-Simulation beside FMI 2.0, from the same variable tables and the same instance: what differs
//! between the standards, written once more.
//!
//! - [`types`]: FMI 3.0's C types where they differ (one-byte Booleans, the log message callback);
//! - [`exports`]: the bodies of the `fmi3*` functions where FMI 3.0 differs (the others are FMI 2.0's, in
//!   [`crate::ffi::exports`]), on the glue's guarded path (the instance, the state machine of
//!   [`crate::state_machine`], the step rules of [`crate::instance::Instance::do_step`]); [`crate::export_fmi3!`]'s
//!   table exports every `fmi3*` function from the cdylib that also exports the `fmi2*` ones;
//! - the FMI 3.0 `modelDescription.xml` of a variable table is written by [`crate::description`], with
//!   FMI 2.0's.
//!
//! Messages are worded in the host's standard where they are made (the call's own name,
//! [`crate::state_machine::Mode::name_in`], [`crate::variables::type_word`]).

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
                ) -> Fmi3Instance = g3::refuse_interface(
                    "fmi3InstantiateModelExchange", instance_name, instance_environment, log_message
                );
                fmi3InstantiateScheduledExecution(
                    instance_name: Fmi3String, _instantiation_token: Fmi3String, _resource_path: Fmi3String,
                    _visible: Fmi3Boolean, _logging_on: Fmi3Boolean, instance_environment: Fmi3InstanceEnvironment,
                    log_message: Fmi3LogMessageCallback, _clock_update: Fmi3ClockUpdateCallback,
                    _lock_preemption: Fmi3PreemptionCallback, _unlock_preemption: Fmi3PreemptionCallback,
                ) -> Fmi3Instance = g3::refuse_interface(
                    "fmi3InstantiateScheduledExecution", instance_name, instance_environment, log_message
                );
                fmi3FreeInstance[ALWAYS](c: Fmi3Instance) = g::free_instance(c, CALL);
                fmi3SetDebugLogging[ANY](c: Fmi3Instance, on: Fmi3Boolean, n: usize, names: *const Fmi3String)
                    -> Fmi3Status = g::set_debug_logging(c, CALL, on != FMI3_FALSE, n, names);
                // FMI 2.0's fmi2SetupExperiment and fmi2EnterInitializationMode in one.
                fmi3EnterInitializationMode[INSTANTIATED](
                    c: Fmi3Instance, tolerance_defined: Fmi3Boolean, tolerance: Fmi3Float64,
                    start_time: Fmi3Float64, stop_time_defined: Fmi3Boolean, stop_time: Fmi3Float64,
                ) -> Fmi3Status = g::setup_experiment(
                    c, CALL, (tolerance_defined.into(), tolerance), start_time,
                    (stop_time_defined.into(), stop_time), true,
                );
                // Step Mode follows (no Event Mode).
                fmi3ExitInitializationMode[INITIALIZATION](c: Fmi3Instance) -> Fmi3Status
                    = g::simple(c, CALL, |i| i.exit_initialization_mode());
                fmi3Terminate[STEP](c: Fmi3Instance) -> Fmi3Status = g::simple(c, CALL, |i| i.terminate());
                fmi3Reset[ANY](c: Fmi3Instance) -> Fmi3Status = g::simple(c, CALL, |i| i.reset());
                fmi3GetBinary[READ](
                    c: Fmi3Instance, vr: *const Fmi3ValueReference, nvr: usize, _sizes: *mut usize,
                    values: *mut Fmi3Binary, n: usize,
                ) -> Fmi3Status = g::get(c, CALL, (vr, nvr), (values, n), none_of!("Binary"));
                fmi3SetBinary[WRITE](
                    c: Fmi3Instance, vr: *const Fmi3ValueReference, nvr: usize, _sizes: *const usize,
                    values: *const Fmi3Binary, n: usize,
                ) -> Fmi3Status = g::set(c, CALL, (vr, nvr), (values, n), none_of!("Binary"));
                fmi3GetClock[READ](c: Fmi3Instance, vr: *const Fmi3ValueReference, nvr: usize, values: *mut Fmi3Clock)
                    -> Fmi3Status = g::get(c, CALL, (vr, nvr), (values, nvr), none_of!("Clock"));
                fmi3SetClock[WRITE](
                    c: Fmi3Instance, vr: *const Fmi3ValueReference, nvr: usize, values: *const Fmi3Clock,
                ) -> Fmi3Status = g::set(c, CALL, (vr, nvr), (values, nvr), none_of!("Clock"));
                fmi3GetFMUState[ANY](c: Fmi3Instance, state: *mut Fmi3FmuState) -> Fmi3Status
                    = g::get_fmu_state(c, CALL, state);
                fmi3SetFMUState[ANY](c: Fmi3Instance, state: Fmi3FmuState) -> Fmi3Status
                    = g::set_fmu_state(c, CALL, state);
                fmi3FreeFMUState[ANY](c: Fmi3Instance, state: *mut Fmi3FmuState) -> Fmi3Status
                    = g::free_fmu_state(c, CALL, state);
                fmi3SerializedFMUStateSize[ANY](c: Fmi3Instance, state: Fmi3FmuState, size: *mut usize) -> Fmi3Status
                    = g::serialized_fmu_state_size(c, CALL, state, size);
                fmi3SerializeFMUState[ANY](c: Fmi3Instance, state: Fmi3FmuState, bytes: *mut Fmi3Byte, size: usize)
                    -> Fmi3Status = g::serialize_fmu_state(c, CALL, state, bytes, size);
                fmi3DeserializeFMUState[ANY](
                    c: Fmi3Instance, bytes: *const Fmi3Byte, size: usize, state: *mut Fmi3FmuState,
                ) -> Fmi3Status = g::deserialize_fmu_state(c, CALL, bytes, size, state);
                fmi3DoStep[STEP](
                    c: Fmi3Instance, t: Fmi3Float64, h: Fmi3Float64, _no_set_prior: Fmi3Boolean,
                    event_handling_needed: *mut Fmi3Boolean, terminate_simulation: *mut Fmi3Boolean,
                    early_return: *mut Fmi3Boolean, last_successful_time: *mut Fmi3Float64,
                ) -> Fmi3Status = g3::do_step(
                    c, CALL, t, h, [event_handling_needed, terminate_simulation, early_return], last_successful_time
                );
            }
            $crate::__get_set! { fmi3;
                Fmi3Float64: fmi3GetFloat64 g3::read_float64, fmi3SetFloat64 g3::write_float64;
                Fmi3Int32: fmi3GetInt32 |i, v, o| i.get_integer(v, o), fmi3SetInt32 |i, v, x| i.set_integer(v, x);
                Fmi3Boolean: fmi3GetBoolean g::read_booleans(u8::from),
                    fmi3SetBoolean g::write_booleans(|b: Fmi3Boolean| b != FMI3_FALSE);
                // No String variable is settable: the call says why.
                Fmi3String: fmi3GetString g::read_strings, fmi3SetString |i, v, _| i.set_string(v);
                // The base types no variable of these FMUs has.
                f32: fmi3GetFloat32 none_of!("Float32"), fmi3SetFloat32 none_of!("Float32");
                i8: fmi3GetInt8 none_of!("Int8"), fmi3SetInt8 none_of!("Int8");
                u8: fmi3GetUInt8 none_of!("UInt8"), fmi3SetUInt8 none_of!("UInt8");
                i16: fmi3GetInt16 none_of!("Int16"), fmi3SetInt16 none_of!("Int16");
                u16: fmi3GetUInt16 none_of!("UInt16"), fmi3SetUInt16 none_of!("UInt16");
                u32: fmi3GetUInt32 none_of!("UInt32"), fmi3SetUInt32 none_of!("UInt32");
                i64: fmi3GetInt64 none_of!("Int64"), fmi3SetInt64 none_of!("Int64");
                u64: fmi3GetUInt64 none_of!("UInt64"), fmi3SetUInt64 none_of!("UInt64");
            }
            // What this FMU does not provide: each is refused with the reason (the capability flag).
            $crate::__not_provided! { Fmi3Status;
                "this FMU has no Event Mode (hasEventMode = false)" in ANY {
                    fmi3EnterEventMode();
                    fmi3UpdateDiscreteStates(
                        *mut Fmi3Boolean, *mut Fmi3Boolean, *mut Fmi3Boolean, *mut Fmi3Boolean, *mut Fmi3Boolean,
                        *mut Fmi3Float64,
                    );
                }
                "providesPerElementDependencies = false (see ModelStructure)" in ANY {
                    fmi3GetNumberOfVariableDependencies(
                        Fmi3ValueReference, *mut usize,
                    );
                    fmi3GetVariableDependencies(
                        Fmi3ValueReference, *mut usize, *mut Fmi3ValueReference, *mut usize, *mut Fmi3DependencyKind,
                        usize,
                    );
                }
                "providesDirectionalDerivatives = false" in ANY {
                    fmi3GetDirectionalDerivative(
                        *const Fmi3ValueReference, usize, *const Fmi3ValueReference, usize, *const Fmi3Float64, usize,
                        *mut Fmi3Float64, usize,
                    );
                }
                "providesAdjointDerivatives = false" in ANY {
                    fmi3GetAdjointDerivative(
                        *const Fmi3ValueReference, usize, *const Fmi3ValueReference, usize, *const Fmi3Float64, usize,
                        *mut Fmi3Float64, usize,
                    );
                }
                "no structural parameters, so no Configuration Mode (set parameters in Instantiated or Initialization \
                 Mode)" in ANY {
                    fmi3EnterConfigurationMode();
                }
                "no structural parameters, so no Configuration Mode" in ANY {
                    fmi3ExitConfigurationMode();
                }
                "no clocks" in ANY {
                    fmi3GetIntervalDecimal(
                        *const Fmi3ValueReference, usize, *mut Fmi3Float64, *mut Fmi3IntervalQualifier,
                    );
                    fmi3GetIntervalFraction(
                        *const Fmi3ValueReference, usize, *mut u64, *mut u64, *mut Fmi3IntervalQualifier,
                    );
                    fmi3GetShiftDecimal(*const Fmi3ValueReference, usize, *mut Fmi3Float64);
                    fmi3GetShiftFraction(*const Fmi3ValueReference, usize, *mut u64, *mut u64);
                    fmi3SetIntervalDecimal(*const Fmi3ValueReference, usize, *const Fmi3Float64);
                    fmi3SetIntervalFraction(
                        *const Fmi3ValueReference, usize, *const u64, *const u64,
                    );
                    fmi3SetShiftDecimal(*const Fmi3ValueReference, usize, *const Fmi3Float64);
                    fmi3SetShiftFraction(*const Fmi3ValueReference, usize, *const u64, *const u64);
                }
                "providesEvaluateDiscreteStates = false" in ANY {
                    fmi3EvaluateDiscreteStates();
                }
                "this FMU has no Event Mode: fmi3ExitInitializationMode enters Step Mode" in ANY {
                    fmi3EnterStepMode();
                }
                "maxOutputDerivativeOrder = 0" in ANY {
                    fmi3GetOutputDerivatives(
                        *const Fmi3ValueReference, usize, *const Fmi3Int32, *mut Fmi3Float64, usize,
                    );
                }
                "a Scheduled Execution function (this FMU is Co-Simulation only)" in ANY {
                    fmi3ActivateModelPartition(Fmi3ValueReference, Fmi3Float64);
                }
                "a Model Exchange function (this FMU is Co-Simulation only)" in ANY {
                    fmi3EnterContinuousTimeMode();
                    fmi3CompletedIntegratorStep(
                        Fmi3Boolean, *mut Fmi3Boolean, *mut Fmi3Boolean,
                    );
                    fmi3SetTime(Fmi3Float64);
                    fmi3SetContinuousStates(*const Fmi3Float64, usize);
                    fmi3GetContinuousStateDerivatives(*mut Fmi3Float64, usize);
                    fmi3GetEventIndicators(*mut Fmi3Float64, usize);
                    fmi3GetContinuousStates(*mut Fmi3Float64, usize);
                    fmi3GetNominalsOfContinuousStates(*mut Fmi3Float64, usize);
                    fmi3GetNumberOfEventIndicators(*mut usize);
                    fmi3GetNumberOfContinuousStates(*mut usize);
                }
            }
        }
        pub use __fmu_glue_fmi3::*;
    };
}
