//! # fmu-glue — the FMI 2.0 (and 3.0) Co-Simulation glue every fosmc FMU shares
//!
//! Reference-FMUs style: each FMU crate holds only its equations and its variable table (a [`Model`]);
//! everything FMI lives here, once:
//!
//! - [`ffi`]: the standard `fmi2*` functions with pointer checks and `catch_unwind` (the crate's `unsafe`
//!   code lives there), exported from a cdylib by [`export_fmi2!`];
//! - [`state_machine`], [`instance`] and [`component`]: one FMI 2.0 state machine guarding every call,
//!   get/set through the variable table, FMU state save/restore/serialise, the choice of the model by GUID;
//! - [`clock`]: the FMU's own time on its model's grid, and how an `fmi2DoStep` of any size is cut into
//!   the model's samples or integration steps;
//! - [`variables`]: the variable table that drives get/set, [`description`] (`modelDescription.xml`,
//!   GUID) and [`docs`] (README and archive documentation);
//! - [`feedthrough`]: direct feedthrough of a sampled controller (the sample read ahead of `fmi2DoStep`,
//!   committed by it), shared by the controller FMUs;
//! - [`logging`]: messages to the host's logger by category;
//! - [`state`]: the FMU state (save, check, restore, serialise), and [`nan_safe`] its JSON;
//! - [`package`]: the `.fmu` archives;
//! - [`fmi3`]: FMI 3.0 Co-Simulation on the same instance, variable table and state machine: its
//!   `fmi3*` functions (exported beside the `fmi2*` ones by [`export_fmi3!`]), its `modelDescription.xml`
//!   and what else differs between the standards.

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
pub mod nan_safe;
pub mod package;
pub mod state;
pub mod state_machine;
#[cfg(test)]
mod testing;
pub mod variables;

pub use component::{DynInstance, Served};
pub use feedthrough::{Feedthrough, Pending, SameBits, Sampler};
pub use instance::{Failure, FmuError, Instance};
pub use clock::{Span, Timing};
pub use model::{Model, ModelError, ModelInfo, Tick};
pub use variables::{Access, Causality, EnumType, Initial, Variability, Variable};

/// Export the standard unprefixed FMI 2.0 Co-Simulation functions from the cdylib that invokes it,
/// serving the listed model types (each picked by its GUID at `fmi2Instantiate`):
///
/// ```ignore
/// fmu_glue::export_fmi2!(ControllerModel, PlantModel);
/// ```
///
/// Every function forwards to [`crate::ffi::exports`], which checks the pointers, the state machine and
/// catches panics. Invoke it once per cdylib.
#[macro_export]
macro_rules! export_fmi2 {
    ($($model:ty),+ $(,)?) => {
        /// See [`$crate::ffi::exports::fmi2GetTypesPlatform`].
        #[no_mangle]
        #[allow(unused_unsafe, clippy::too_many_arguments, clippy::missing_safety_doc)]
        pub unsafe extern "C" fn fmi2GetTypesPlatform() -> *const ::std::ffi::c_char {
            // SAFETY: the host's arguments are forwarded unchanged to the glue, which checks them.
            unsafe { $crate::ffi::exports::fmi2GetTypesPlatform() }
        }

        /// See [`$crate::ffi::exports::fmi2GetVersion`].
        #[no_mangle]
        #[allow(unused_unsafe, clippy::too_many_arguments, clippy::missing_safety_doc)]
        pub unsafe extern "C" fn fmi2GetVersion() -> *const ::std::ffi::c_char {
            // SAFETY: the host's arguments are forwarded unchanged to the glue, which checks them.
            unsafe { $crate::ffi::exports::fmi2GetVersion() }
        }

        /// See [`$crate::ffi::exports::fmi2Instantiate`].
        #[no_mangle]
        #[allow(unused_unsafe, clippy::too_many_arguments, clippy::missing_safety_doc)]
        pub unsafe extern "C" fn fmi2Instantiate(instance_name: $crate::ffi::types::Fmi2String, fmu_type: ::std::ffi::c_int, fmu_guid: $crate::ffi::types::Fmi2String, fmu_resource_location: $crate::ffi::types::Fmi2String, functions: *const $crate::ffi::types::Fmi2CallbackFunctions, _visible: $crate::ffi::types::Fmi2Boolean, logging_on: $crate::ffi::types::Fmi2Boolean) -> $crate::ffi::types::Fmi2Component {
            // SAFETY: the host's arguments are forwarded unchanged to the glue, which checks them.
            unsafe { $crate::ffi::exports::fmi2Instantiate(&[$($crate::component::Served::of::<$model>()),+], instance_name, fmu_type, fmu_guid, fmu_resource_location, functions, _visible, logging_on) }
        }

        /// See [`$crate::ffi::exports::fmi2FreeInstance`].
        #[no_mangle]
        #[allow(unused_unsafe, clippy::too_many_arguments, clippy::missing_safety_doc)]
        pub unsafe extern "C" fn fmi2FreeInstance(c: $crate::ffi::types::Fmi2Component) {
            // SAFETY: the host's arguments are forwarded unchanged to the glue, which checks them.
            unsafe { $crate::ffi::exports::fmi2FreeInstance(c) }
        }

        /// See [`$crate::ffi::exports::fmi2SetDebugLogging`].
        #[no_mangle]
        #[allow(unused_unsafe, clippy::too_many_arguments, clippy::missing_safety_doc)]
        pub unsafe extern "C" fn fmi2SetDebugLogging(c: $crate::ffi::types::Fmi2Component, logging_on: $crate::ffi::types::Fmi2Boolean, n_categories: usize, categories: *const $crate::ffi::types::Fmi2String) -> $crate::ffi::types::Fmi2Status {
            // SAFETY: the host's arguments are forwarded unchanged to the glue, which checks them.
            unsafe { $crate::ffi::exports::fmi2SetDebugLogging(c, logging_on, n_categories, categories) }
        }

        /// See [`$crate::ffi::exports::fmi2SetupExperiment`].
        #[no_mangle]
        #[allow(unused_unsafe, clippy::too_many_arguments, clippy::missing_safety_doc)]
        pub unsafe extern "C" fn fmi2SetupExperiment(c: $crate::ffi::types::Fmi2Component, tolerance_defined: $crate::ffi::types::Fmi2Boolean, tolerance: $crate::ffi::types::Fmi2Real, start_time: $crate::ffi::types::Fmi2Real, stop_time_defined: $crate::ffi::types::Fmi2Boolean, stop_time: $crate::ffi::types::Fmi2Real) -> $crate::ffi::types::Fmi2Status {
            // SAFETY: the host's arguments are forwarded unchanged to the glue, which checks them.
            unsafe { $crate::ffi::exports::fmi2SetupExperiment(c, tolerance_defined, tolerance, start_time, stop_time_defined, stop_time) }
        }

        /// See [`$crate::ffi::exports::fmi2EnterInitializationMode`].
        #[no_mangle]
        #[allow(unused_unsafe, clippy::too_many_arguments, clippy::missing_safety_doc)]
        pub unsafe extern "C" fn fmi2EnterInitializationMode(c: $crate::ffi::types::Fmi2Component) -> $crate::ffi::types::Fmi2Status {
            // SAFETY: the host's arguments are forwarded unchanged to the glue, which checks them.
            unsafe { $crate::ffi::exports::fmi2EnterInitializationMode(c) }
        }

        /// See [`$crate::ffi::exports::fmi2ExitInitializationMode`].
        #[no_mangle]
        #[allow(unused_unsafe, clippy::too_many_arguments, clippy::missing_safety_doc)]
        pub unsafe extern "C" fn fmi2ExitInitializationMode(c: $crate::ffi::types::Fmi2Component) -> $crate::ffi::types::Fmi2Status {
            // SAFETY: the host's arguments are forwarded unchanged to the glue, which checks them.
            unsafe { $crate::ffi::exports::fmi2ExitInitializationMode(c) }
        }

        /// See [`$crate::ffi::exports::fmi2Terminate`].
        #[no_mangle]
        #[allow(unused_unsafe, clippy::too_many_arguments, clippy::missing_safety_doc)]
        pub unsafe extern "C" fn fmi2Terminate(c: $crate::ffi::types::Fmi2Component) -> $crate::ffi::types::Fmi2Status {
            // SAFETY: the host's arguments are forwarded unchanged to the glue, which checks them.
            unsafe { $crate::ffi::exports::fmi2Terminate(c) }
        }

        /// See [`$crate::ffi::exports::fmi2Reset`].
        #[no_mangle]
        #[allow(unused_unsafe, clippy::too_many_arguments, clippy::missing_safety_doc)]
        pub unsafe extern "C" fn fmi2Reset(c: $crate::ffi::types::Fmi2Component) -> $crate::ffi::types::Fmi2Status {
            // SAFETY: the host's arguments are forwarded unchanged to the glue, which checks them.
            unsafe { $crate::ffi::exports::fmi2Reset(c) }
        }

        /// See [`$crate::ffi::exports::fmi2GetReal`].
        #[no_mangle]
        #[allow(unused_unsafe, clippy::too_many_arguments, clippy::missing_safety_doc)]
        pub unsafe extern "C" fn fmi2GetReal(c: $crate::ffi::types::Fmi2Component, vr: *const $crate::ffi::types::Fmi2ValueReference, nvr: usize, value: *mut $crate::ffi::types::Fmi2Real) -> $crate::ffi::types::Fmi2Status {
            // SAFETY: the host's arguments are forwarded unchanged to the glue, which checks them.
            unsafe { $crate::ffi::exports::fmi2GetReal(c, vr, nvr, value) }
        }

        /// See [`$crate::ffi::exports::fmi2GetInteger`].
        #[no_mangle]
        #[allow(unused_unsafe, clippy::too_many_arguments, clippy::missing_safety_doc)]
        pub unsafe extern "C" fn fmi2GetInteger(c: $crate::ffi::types::Fmi2Component, vr: *const $crate::ffi::types::Fmi2ValueReference, nvr: usize, value: *mut $crate::ffi::types::Fmi2Integer) -> $crate::ffi::types::Fmi2Status {
            // SAFETY: the host's arguments are forwarded unchanged to the glue, which checks them.
            unsafe { $crate::ffi::exports::fmi2GetInteger(c, vr, nvr, value) }
        }

        /// See [`$crate::ffi::exports::fmi2GetBoolean`].
        #[no_mangle]
        #[allow(unused_unsafe, clippy::too_many_arguments, clippy::missing_safety_doc)]
        pub unsafe extern "C" fn fmi2GetBoolean(c: $crate::ffi::types::Fmi2Component, vr: *const $crate::ffi::types::Fmi2ValueReference, nvr: usize, value: *mut $crate::ffi::types::Fmi2Boolean) -> $crate::ffi::types::Fmi2Status {
            // SAFETY: the host's arguments are forwarded unchanged to the glue, which checks them.
            unsafe { $crate::ffi::exports::fmi2GetBoolean(c, vr, nvr, value) }
        }

        /// See [`$crate::ffi::exports::fmi2GetString`].
        #[no_mangle]
        #[allow(unused_unsafe, clippy::too_many_arguments, clippy::missing_safety_doc)]
        pub unsafe extern "C" fn fmi2GetString(c: $crate::ffi::types::Fmi2Component, vr: *const $crate::ffi::types::Fmi2ValueReference, nvr: usize, value: *mut $crate::ffi::types::Fmi2String) -> $crate::ffi::types::Fmi2Status {
            // SAFETY: the host's arguments are forwarded unchanged to the glue, which checks them.
            unsafe { $crate::ffi::exports::fmi2GetString(c, vr, nvr, value) }
        }

        /// See [`$crate::ffi::exports::fmi2SetReal`].
        #[no_mangle]
        #[allow(unused_unsafe, clippy::too_many_arguments, clippy::missing_safety_doc)]
        pub unsafe extern "C" fn fmi2SetReal(c: $crate::ffi::types::Fmi2Component, vr: *const $crate::ffi::types::Fmi2ValueReference, nvr: usize, value: *const $crate::ffi::types::Fmi2Real) -> $crate::ffi::types::Fmi2Status {
            // SAFETY: the host's arguments are forwarded unchanged to the glue, which checks them.
            unsafe { $crate::ffi::exports::fmi2SetReal(c, vr, nvr, value) }
        }

        /// See [`$crate::ffi::exports::fmi2SetInteger`].
        #[no_mangle]
        #[allow(unused_unsafe, clippy::too_many_arguments, clippy::missing_safety_doc)]
        pub unsafe extern "C" fn fmi2SetInteger(c: $crate::ffi::types::Fmi2Component, vr: *const $crate::ffi::types::Fmi2ValueReference, nvr: usize, value: *const $crate::ffi::types::Fmi2Integer) -> $crate::ffi::types::Fmi2Status {
            // SAFETY: the host's arguments are forwarded unchanged to the glue, which checks them.
            unsafe { $crate::ffi::exports::fmi2SetInteger(c, vr, nvr, value) }
        }

        /// See [`$crate::ffi::exports::fmi2SetBoolean`].
        #[no_mangle]
        #[allow(unused_unsafe, clippy::too_many_arguments, clippy::missing_safety_doc)]
        pub unsafe extern "C" fn fmi2SetBoolean(c: $crate::ffi::types::Fmi2Component, vr: *const $crate::ffi::types::Fmi2ValueReference, nvr: usize, value: *const $crate::ffi::types::Fmi2Boolean) -> $crate::ffi::types::Fmi2Status {
            // SAFETY: the host's arguments are forwarded unchanged to the glue, which checks them.
            unsafe { $crate::ffi::exports::fmi2SetBoolean(c, vr, nvr, value) }
        }

        /// See [`$crate::ffi::exports::fmi2SetString`].
        #[no_mangle]
        #[allow(unused_unsafe, clippy::too_many_arguments, clippy::missing_safety_doc)]
        pub unsafe extern "C" fn fmi2SetString(c: $crate::ffi::types::Fmi2Component, vr: *const $crate::ffi::types::Fmi2ValueReference, nvr: usize, value: *const $crate::ffi::types::Fmi2String) -> $crate::ffi::types::Fmi2Status {
            // SAFETY: the host's arguments are forwarded unchanged to the glue, which checks them.
            unsafe { $crate::ffi::exports::fmi2SetString(c, vr, nvr, value) }
        }

        /// See [`$crate::ffi::exports::fmi2GetFMUstate`].
        #[no_mangle]
        #[allow(unused_unsafe, clippy::too_many_arguments, clippy::missing_safety_doc)]
        pub unsafe extern "C" fn fmi2GetFMUstate(c: $crate::ffi::types::Fmi2Component, state: *mut $crate::ffi::types::Fmi2FmuState) -> $crate::ffi::types::Fmi2Status {
            // SAFETY: the host's arguments are forwarded unchanged to the glue, which checks them.
            unsafe { $crate::ffi::exports::fmi2GetFMUstate(c, state) }
        }

        /// See [`$crate::ffi::exports::fmi2SetFMUstate`].
        #[no_mangle]
        #[allow(unused_unsafe, clippy::too_many_arguments, clippy::missing_safety_doc)]
        pub unsafe extern "C" fn fmi2SetFMUstate(c: $crate::ffi::types::Fmi2Component, state: $crate::ffi::types::Fmi2FmuState) -> $crate::ffi::types::Fmi2Status {
            // SAFETY: the host's arguments are forwarded unchanged to the glue, which checks them.
            unsafe { $crate::ffi::exports::fmi2SetFMUstate(c, state) }
        }

        /// See [`$crate::ffi::exports::fmi2FreeFMUstate`].
        #[no_mangle]
        #[allow(unused_unsafe, clippy::too_many_arguments, clippy::missing_safety_doc)]
        pub unsafe extern "C" fn fmi2FreeFMUstate(c: $crate::ffi::types::Fmi2Component, state: *mut $crate::ffi::types::Fmi2FmuState) -> $crate::ffi::types::Fmi2Status {
            // SAFETY: the host's arguments are forwarded unchanged to the glue, which checks them.
            unsafe { $crate::ffi::exports::fmi2FreeFMUstate(c, state) }
        }

        /// See [`$crate::ffi::exports::fmi2SerializedFMUstateSize`].
        #[no_mangle]
        #[allow(unused_unsafe, clippy::too_many_arguments, clippy::missing_safety_doc)]
        pub unsafe extern "C" fn fmi2SerializedFMUstateSize(c: $crate::ffi::types::Fmi2Component, state: $crate::ffi::types::Fmi2FmuState, size: *mut usize) -> $crate::ffi::types::Fmi2Status {
            // SAFETY: the host's arguments are forwarded unchanged to the glue, which checks them.
            unsafe { $crate::ffi::exports::fmi2SerializedFMUstateSize(c, state, size) }
        }

        /// See [`$crate::ffi::exports::fmi2SerializeFMUstate`].
        #[no_mangle]
        #[allow(unused_unsafe, clippy::too_many_arguments, clippy::missing_safety_doc)]
        pub unsafe extern "C" fn fmi2SerializeFMUstate(c: $crate::ffi::types::Fmi2Component, state: $crate::ffi::types::Fmi2FmuState, buffer: *mut $crate::ffi::types::Fmi2Byte, size: usize) -> $crate::ffi::types::Fmi2Status {
            // SAFETY: the host's arguments are forwarded unchanged to the glue, which checks them.
            unsafe { $crate::ffi::exports::fmi2SerializeFMUstate(c, state, buffer, size) }
        }

        /// See [`$crate::ffi::exports::fmi2DeSerializeFMUstate`].
        #[no_mangle]
        #[allow(unused_unsafe, clippy::too_many_arguments, clippy::missing_safety_doc)]
        pub unsafe extern "C" fn fmi2DeSerializeFMUstate(c: $crate::ffi::types::Fmi2Component, buffer: *const $crate::ffi::types::Fmi2Byte, size: usize, state: *mut $crate::ffi::types::Fmi2FmuState) -> $crate::ffi::types::Fmi2Status {
            // SAFETY: the host's arguments are forwarded unchanged to the glue, which checks them.
            unsafe { $crate::ffi::exports::fmi2DeSerializeFMUstate(c, buffer, size, state) }
        }

        /// See [`$crate::ffi::exports::fmi2GetDirectionalDerivative`].
        #[no_mangle]
        #[allow(unused_unsafe, clippy::too_many_arguments, clippy::missing_safety_doc)]
        pub unsafe extern "C" fn fmi2GetDirectionalDerivative(c: $crate::ffi::types::Fmi2Component, _v_unknown: *const $crate::ffi::types::Fmi2ValueReference, _n_unknown: usize, _v_known: *const $crate::ffi::types::Fmi2ValueReference, _n_known: usize, _dv_known: *const $crate::ffi::types::Fmi2Real, _dv_unknown: *mut $crate::ffi::types::Fmi2Real) -> $crate::ffi::types::Fmi2Status {
            // SAFETY: the host's arguments are forwarded unchanged to the glue, which checks them.
            unsafe { $crate::ffi::exports::fmi2GetDirectionalDerivative(c, _v_unknown, _n_unknown, _v_known, _n_known, _dv_known, _dv_unknown) }
        }

        /// See [`$crate::ffi::exports::fmi2SetRealInputDerivatives`].
        #[no_mangle]
        #[allow(unused_unsafe, clippy::too_many_arguments, clippy::missing_safety_doc)]
        pub unsafe extern "C" fn fmi2SetRealInputDerivatives(c: $crate::ffi::types::Fmi2Component, _vr: *const $crate::ffi::types::Fmi2ValueReference, _nvr: usize, _order: *const $crate::ffi::types::Fmi2Integer, _value: *const $crate::ffi::types::Fmi2Real) -> $crate::ffi::types::Fmi2Status {
            // SAFETY: the host's arguments are forwarded unchanged to the glue, which checks them.
            unsafe { $crate::ffi::exports::fmi2SetRealInputDerivatives(c, _vr, _nvr, _order, _value) }
        }

        /// See [`$crate::ffi::exports::fmi2GetRealOutputDerivatives`].
        #[no_mangle]
        #[allow(unused_unsafe, clippy::too_many_arguments, clippy::missing_safety_doc)]
        pub unsafe extern "C" fn fmi2GetRealOutputDerivatives(c: $crate::ffi::types::Fmi2Component, _vr: *const $crate::ffi::types::Fmi2ValueReference, _nvr: usize, _order: *const $crate::ffi::types::Fmi2Integer, _value: *mut $crate::ffi::types::Fmi2Real) -> $crate::ffi::types::Fmi2Status {
            // SAFETY: the host's arguments are forwarded unchanged to the glue, which checks them.
            unsafe { $crate::ffi::exports::fmi2GetRealOutputDerivatives(c, _vr, _nvr, _order, _value) }
        }

        /// See [`$crate::ffi::exports::fmi2DoStep`].
        #[no_mangle]
        #[allow(unused_unsafe, clippy::too_many_arguments, clippy::missing_safety_doc)]
        pub unsafe extern "C" fn fmi2DoStep(c: $crate::ffi::types::Fmi2Component, current_communication_point: $crate::ffi::types::Fmi2Real, communication_step_size: $crate::ffi::types::Fmi2Real, _no_set_fmu_state_prior_to_current_point: $crate::ffi::types::Fmi2Boolean) -> $crate::ffi::types::Fmi2Status {
            // SAFETY: the host's arguments are forwarded unchanged to the glue, which checks them.
            unsafe { $crate::ffi::exports::fmi2DoStep(c, current_communication_point, communication_step_size, _no_set_fmu_state_prior_to_current_point) }
        }

        /// See [`$crate::ffi::exports::fmi2CancelStep`].
        #[no_mangle]
        #[allow(unused_unsafe, clippy::too_many_arguments, clippy::missing_safety_doc)]
        pub unsafe extern "C" fn fmi2CancelStep(c: $crate::ffi::types::Fmi2Component) -> $crate::ffi::types::Fmi2Status {
            // SAFETY: the host's arguments are forwarded unchanged to the glue, which checks them.
            unsafe { $crate::ffi::exports::fmi2CancelStep(c) }
        }

        /// See [`$crate::ffi::exports::fmi2GetStatus`].
        #[no_mangle]
        #[allow(unused_unsafe, clippy::too_many_arguments, clippy::missing_safety_doc)]
        pub unsafe extern "C" fn fmi2GetStatus(c: $crate::ffi::types::Fmi2Component, kind: ::std::ffi::c_int, value: *mut $crate::ffi::types::Fmi2Status) -> $crate::ffi::types::Fmi2Status {
            // SAFETY: the host's arguments are forwarded unchanged to the glue, which checks them.
            unsafe { $crate::ffi::exports::fmi2GetStatus(c, kind, value) }
        }

        /// See [`$crate::ffi::exports::fmi2GetRealStatus`].
        #[no_mangle]
        #[allow(unused_unsafe, clippy::too_many_arguments, clippy::missing_safety_doc)]
        pub unsafe extern "C" fn fmi2GetRealStatus(c: $crate::ffi::types::Fmi2Component, kind: ::std::ffi::c_int, value: *mut $crate::ffi::types::Fmi2Real) -> $crate::ffi::types::Fmi2Status {
            // SAFETY: the host's arguments are forwarded unchanged to the glue, which checks them.
            unsafe { $crate::ffi::exports::fmi2GetRealStatus(c, kind, value) }
        }

        /// See [`$crate::ffi::exports::fmi2GetIntegerStatus`].
        #[no_mangle]
        #[allow(unused_unsafe, clippy::too_many_arguments, clippy::missing_safety_doc)]
        pub unsafe extern "C" fn fmi2GetIntegerStatus(c: $crate::ffi::types::Fmi2Component, kind: ::std::ffi::c_int, value: *mut $crate::ffi::types::Fmi2Integer) -> $crate::ffi::types::Fmi2Status {
            // SAFETY: the host's arguments are forwarded unchanged to the glue, which checks them.
            unsafe { $crate::ffi::exports::fmi2GetIntegerStatus(c, kind, value) }
        }

        /// See [`$crate::ffi::exports::fmi2GetBooleanStatus`].
        #[no_mangle]
        #[allow(unused_unsafe, clippy::too_many_arguments, clippy::missing_safety_doc)]
        pub unsafe extern "C" fn fmi2GetBooleanStatus(c: $crate::ffi::types::Fmi2Component, kind: ::std::ffi::c_int, value: *mut $crate::ffi::types::Fmi2Boolean) -> $crate::ffi::types::Fmi2Status {
            // SAFETY: the host's arguments are forwarded unchanged to the glue, which checks them.
            unsafe { $crate::ffi::exports::fmi2GetBooleanStatus(c, kind, value) }
        }

        /// See [`$crate::ffi::exports::fmi2GetStringStatus`].
        #[no_mangle]
        #[allow(unused_unsafe, clippy::too_many_arguments, clippy::missing_safety_doc)]
        pub unsafe extern "C" fn fmi2GetStringStatus(c: $crate::ffi::types::Fmi2Component, kind: ::std::ffi::c_int, value: *mut $crate::ffi::types::Fmi2String) -> $crate::ffi::types::Fmi2Status {
            // SAFETY: the host's arguments are forwarded unchanged to the glue, which checks them.
            unsafe { $crate::ffi::exports::fmi2GetStringStatus(c, kind, value) }
        }
    };
}
