//! # fmu-glue — the FMI 2.0 (and 3.0) Co-Simulation glue every fosmc FMU shares
//!
//! Reference-FMUs style: each FMU crate holds only its equations and its variable table (a [`Model`]);
//! everything FMI lives here, once:
//!
//! - [`ffi`]: the bodies of the standard functions, each written once for FMI 2.0 and 3.0, with pointer
//!   checks and `catch_unwind` (the crate's `unsafe` code lives there); [`export_fmi2!`] and
//!   [`export_fmi3!`] hold one table per standard (each function's C signature and its body) and export
//!   the rows from a cdylib;
//! - [`state_machine`], [`instance`] and [`component`]: one FMI 2.0 state machine guarding every call,
//!   get/set through the variable table, FMU state save/restore/serialise, the choice of the model by GUID;
//! - [`clock`]: the FMU's own time on its model's grid, and how an `fmi2DoStep` of any size is cut into
//!   the model's samples or integration steps;
//! - [`variables`]: the variable table that drives get/set, [`description`] (`modelDescription.xml`,
//!   GUID) and [`docs`] (README and archive documentation);
//! - [`feedthrough`]: direct feedthrough of a sampled controller (the sample read ahead of `fmi2DoStep`,
//!   committed by it), shared by the controller FMUs;
//! - [`logging`]: messages to the host's logger by category;
//! - [`state`]: the FMU state (save, check, restore, serialise: versioned CBOR behind a header);
//! - [`package`]: the `.fmu` archives;
//! - [`fmi3`]: FMI 3.0 Co-Simulation on the same instance, variable table and state machine: its table
//!   of `fmi3*` functions (exported beside the `fmi2*` ones by [`export_fmi3!`]), its own bodies and
//!   what else differs between the standards (its `modelDescription.xml` is [`description`]'s).

pub mod clock;
pub mod component;
pub mod description;
pub mod docs;
pub mod feedthrough;
pub mod ffi;
pub mod fmi3;
pub mod instance;
pub mod logging;
mod lookup;
pub mod model;
pub mod package;
pub mod state;
pub mod state_machine;
#[cfg(test)]
mod testing;
pub mod variables;

pub use clock::{Span, Timing};
pub use component::{DynInstance, Served};
pub use feedthrough::{Feedthrough, Pending, SameBits, Sampler};
pub use instance::{Failure, FmuError, Instance};
pub use model::{Model, ModelError, ModelInfo, Tick};
pub use variables::{Access, Causality, EnumType, Initial, Variability, Variable, VrBlock};

/// The `extern "C"` symbols of one standard's table of functions (the tables are [`export_fmi2!`]'s and
/// [`export_fmi3!`]'s): each row is a function's C signature and its body, a call of the glue that
/// checks the arguments (its status converted to the standard's type). A row of a function that takes an
/// instance names, after the function, the states in which the standard allows it (`fmi2DoStep[STEP]`, a
/// set of [`state_machine`]); its body then sees `CALL`, the [`state_machine::Call`] of that name and states.
#[doc(hidden)]
#[macro_export]
macro_rules! __export_shims {
    ($($name:ident $([$allowed:ident])? ($($arg:ident: $ty:ty),* $(,)?) $(-> $ret:ty)? = $body:expr;)+) => {$(
        #[no_mangle]
        #[allow(non_snake_case, unused_unsafe, clippy::too_many_arguments, clippy::missing_safety_doc)]
        #[allow(clippy::useless_conversion, clippy::unit_arg)]
        pub unsafe extern "C" fn $name($($arg: $ty),*) $(-> $ret)? {
            $(
                const CALL: $crate::state_machine::Call = $crate::state_machine::Call::of(
                    &$crate::state_machine::Function::new(stringify!($name), $crate::state_machine::$allowed),
                );
            )?
            // SAFETY: the host's arguments go unchanged to the glue, which checks them.
            unsafe { $body }.into()
        }
    )+};
}

/// The functions a standard's table lists as not provided, grouped by the reason they are refused with
/// and the states the standard allows them in: each takes the instance (its arguments after it unread)
/// and goes through [`crate::ffi::exports::not_provided`], the one path of such refusals.
#[doc(hidden)]
#[macro_export]
macro_rules! __not_provided {
    ($status:ty; $($reason:literal in $allowed:ident { $($name:ident($($ty:ty),* $(,)?);)+ })+) => {$($(
        #[no_mangle]
        #[allow(non_snake_case, clippy::missing_safety_doc, clippy::useless_conversion)]
        pub unsafe extern "C" fn $name(c: *mut ::std::ffi::c_void, $(_: $ty),*) -> $status {
            const CALL: $crate::state_machine::Call = $crate::state_machine::Call::of(
                &$crate::state_machine::Function::new(stringify!($name), $crate::state_machine::$allowed),
            );
            // SAFETY: the instance is checked (the registry of live instances) before anything else.
            unsafe { $crate::ffi::exports::not_provided(c, CALL, $reason) }.into()
        }
    )+)+};
}

/// The getters and setters of one base type each row (`Type: get read, set write;`), of FMI 2.0 (`fmi2;`:
/// one count for value references and values) or FMI 3.0 (`fmi3;`: `nValues` too):
/// [`crate::ffi::exports::get`] and [`crate::ffi::exports::set`] with the instance's reader and writer,
/// allowed where the standard allows getters ([`state_machine::READ`]) and setters ([`state_machine::WRITE`]).
#[doc(hidden)]
#[macro_export]
macro_rules! __get_set {
    (fmi2; $($ty:ty: $get:ident $read:expr, $set:ident $write:expr;)+) => {$(
        $crate::__export_shims! {
            $get[READ](c: Fmi2Component, vr: *const Fmi2ValueReference, nvr: usize, values: *mut $ty) -> Fmi2Status
                = $crate::ffi::exports::get(c, CALL, (vr, nvr), (values, nvr), $read);
            $set[WRITE](c: Fmi2Component, vr: *const Fmi2ValueReference, nvr: usize, values: *const $ty) -> Fmi2Status
                = $crate::ffi::exports::set(c, CALL, (vr, nvr), (values, nvr), $write);
        }
    )+};
    (fmi3; $($ty:ty: $get:ident $read:expr, $set:ident $write:expr;)+) => {$(
        $crate::__export_shims! {
            $get[READ](c: Fmi3Instance, vr: *const Fmi3ValueReference, nvr: usize, values: *mut $ty, n: usize)
                -> Fmi3Status = $crate::ffi::exports::get(c, CALL, (vr, nvr), (values, n), $read);
            $set[WRITE](c: Fmi3Instance, vr: *const Fmi3ValueReference, nvr: usize, values: *const $ty, n: usize)
                -> Fmi3Status = $crate::ffi::exports::set(c, CALL, (vr, nvr), (values, n), $write);
        }
    )+};
}

/// Export the standard unprefixed FMI 2.0 Co-Simulation functions from the cdylib that invokes it,
/// serving the listed model types (each picked by its GUID at `fmi2Instantiate`):
///
/// ```ignore
/// fmu_glue::export_fmi2!(ControllerModel, PlantModel);
/// ```
///
/// Every function runs its body in [`crate::ffi::exports`], which checks the pointers, the state machine
/// and catches panics. Invoke it once per cdylib.
#[macro_export]
macro_rules! export_fmi2 {
    ($($model:ty),+ $(,)?) => {
        // In a module of their own (re-exported), so that the imports of one standard's table do not meet
        // the other's, and the functions stay callable as Rust functions of the cdylib (the fuzz driver does).
        #[doc(hidden)]
        pub mod __fmu_glue_fmi2 {
            #[allow(unused_imports)]
            use super::*;
            use ::std::ffi::{c_char, c_int};
            use $crate::ffi::exports as g;
            use $crate::ffi::types::*;
            const SERVED: &[$crate::component::Served] = &[$($crate::component::Served::of::<$model>()),+];
            $crate::__export_shims! {
                fmi2GetTypesPlatform() -> *const c_char = c"default".as_ptr();
                fmi2GetVersion() -> *const c_char = c"2.0".as_ptr();
                fmi2Instantiate(
                    instance_name: Fmi2String, fmu_type: c_int, fmu_guid: Fmi2String, fmu_resource_location: Fmi2String,
                    functions: *const Fmi2CallbackFunctions, _visible: Fmi2Boolean, logging_on: Fmi2Boolean,
                ) -> Fmi2Component = g::fmi2_instantiate(
                    SERVED, (instance_name, fmu_guid, fmu_resource_location), fmu_type, functions, logging_on
                );
                fmi2FreeInstance[ALWAYS](c: Fmi2Component) = g::free_instance(c, CALL);
                fmi2SetDebugLogging[ANY](c: Fmi2Component, on: Fmi2Boolean, n: usize, names: *const Fmi2String)
                    -> Fmi2Status = g::set_debug_logging(c, CALL, on != FMI2_FALSE, n, names);
                fmi2SetupExperiment[INSTANTIATED](
                    c: Fmi2Component, tolerance_defined: Fmi2Boolean, tolerance: Fmi2Real, start_time: Fmi2Real,
                    stop_time_defined: Fmi2Boolean, stop_time: Fmi2Real,
                ) -> Fmi2Status = g::setup_experiment(
                    c, CALL, (tolerance_defined, tolerance), start_time,
                    (stop_time_defined, stop_time), false
                );
                fmi2EnterInitializationMode[INSTANTIATED](c: Fmi2Component) -> Fmi2Status
                    = g::simple(c, CALL, |i| i.enter_initialization_mode());
                fmi2ExitInitializationMode[INITIALIZATION](c: Fmi2Component) -> Fmi2Status
                    = g::simple(c, CALL, |i| i.exit_initialization_mode());
                fmi2Terminate[STEP](c: Fmi2Component) -> Fmi2Status = g::simple(c, CALL, |i| i.terminate());
                fmi2Reset[ANY](c: Fmi2Component) -> Fmi2Status = g::simple(c, CALL, |i| i.reset());
                fmi2GetFMUstate[ANY](c: Fmi2Component, state: *mut Fmi2FmuState) -> Fmi2Status
                    = g::get_fmu_state(c, CALL, state);
                fmi2SetFMUstate[ANY](c: Fmi2Component, state: Fmi2FmuState) -> Fmi2Status
                    = g::set_fmu_state(c, CALL, state);
                fmi2FreeFMUstate[ANY](c: Fmi2Component, state: *mut Fmi2FmuState) -> Fmi2Status
                    = g::free_fmu_state(c, CALL, state);
                fmi2SerializedFMUstateSize[ANY](c: Fmi2Component, state: Fmi2FmuState, size: *mut usize) -> Fmi2Status
                    = g::serialized_fmu_state_size(c, CALL, state, size);
                fmi2SerializeFMUstate[ANY](
                    c: Fmi2Component, state: Fmi2FmuState, buffer: *mut Fmi2Byte, size: usize,
                ) -> Fmi2Status
                    = g::serialize_fmu_state(c, CALL, state, buffer as *mut u8, size);
                fmi2DeSerializeFMUstate[ANY](
                    c: Fmi2Component, buffer: *const Fmi2Byte, size: usize, state: *mut Fmi2FmuState,
                ) -> Fmi2Status
                    = g::deserialize_fmu_state(c, CALL, buffer as *const u8, size, state);
                fmi2DoStep[STEP](c: Fmi2Component, t: Fmi2Real, h: Fmi2Real, _no_set_prior: Fmi2Boolean) -> Fmi2Status
                    = g::do_step(c, CALL, t, h);
                // Only allowed in stepInProgress, which this FMU never enters: always an illegal call.
                fmi2CancelStep[NEVER](c: Fmi2Component) -> Fmi2Status = g::simple(c, CALL, |_| Ok(()));
                // fmi2LastSuccessfulTime is the FMU's time, fmi2Terminated false (the FMU never asks to stop);
                // the other kinds are fmi2Discard (never pending).
                fmi2GetStatus[STATUS](c: Fmi2Component, kind: c_int, value: *mut Fmi2Status) -> Fmi2Status
                    = g::status(c, CALL, kind, value, |_, _| None);
                fmi2GetRealStatus[STATUS](c: Fmi2Component, kind: c_int, value: *mut Fmi2Real) -> Fmi2Status
                    = g::status(c, CALL, kind, value, |i, k| (k == FMI2_LAST_SUCCESSFUL_TIME).then(|| i.time()));
                fmi2GetIntegerStatus[STATUS](c: Fmi2Component, kind: c_int, value: *mut Fmi2Integer) -> Fmi2Status
                    = g::status(c, CALL, kind, value, |_, _| None);
                fmi2GetBooleanStatus[STATUS](c: Fmi2Component, kind: c_int, value: *mut Fmi2Boolean) -> Fmi2Status
                    = g::status(c, CALL, kind, value, |_, k| (k == FMI2_TERMINATED).then_some(FMI2_FALSE));
                fmi2GetStringStatus[STATUS](c: Fmi2Component, kind: c_int, value: *mut Fmi2String) -> Fmi2Status
                    = g::status(c, CALL, kind, value, |_, _| None);
            }
            $crate::__get_set! { fmi2;
                Fmi2Real: fmi2GetReal |i, v, o| i.get_real(v, o), fmi2SetReal |i, v, x| i.set_real(v, x);
                Fmi2Integer: fmi2GetInteger |i, v, o| i.get_integer(v, o), fmi2SetInteger |i, v, x| i.set_integer(v, x);
                Fmi2Boolean: fmi2GetBoolean g::read_booleans(Fmi2Boolean::from),
                    fmi2SetBoolean g::write_booleans(|b: Fmi2Boolean| b != FMI2_FALSE);
                // No String variable is settable: the call says why.
                Fmi2String: fmi2GetString g::read_strings, fmi2SetString |i, v, _| i.set_string(v);
            }
            // What this FMU does not provide: each is refused with the reason (the capability flag).
            $crate::__not_provided! { Fmi2Status;
                "providesDirectionalDerivative = false" in READ {
                    fmi2GetDirectionalDerivative(
                        *const Fmi2ValueReference, usize, *const Fmi2ValueReference, usize, *const Fmi2Real,
                        *mut Fmi2Real,
                    );
                }
                "canInterpolateInputs = false: inputs are held over a step" in WRITE {
                    fmi2SetRealInputDerivatives(
                        *const Fmi2ValueReference, usize, *const Fmi2Integer, *const Fmi2Real,
                    );
                }
                "maxOutputDerivativeOrder = 0" in AFTER_STEP {
                    fmi2GetRealOutputDerivatives(
                        *const Fmi2ValueReference, usize, *const Fmi2Integer, *mut Fmi2Real,
                    );
                }
            }
        }
        pub use __fmu_glue_fmi2::*;
    };
}
