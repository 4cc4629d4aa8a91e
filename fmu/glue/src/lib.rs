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
//! - [`state`]: the FMU state (save, check, restore, serialise: versioned CBOR behind a header);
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
pub use variables::{Access, Causality, EnumType, Initial, Variability, Variable};

/// The `extern "C"` symbols of one standard's table of functions (the tables are [`export_fmi2!`]'s and
/// [`export_fmi3!`]'s): each forwards its arguments unchanged to the function of the same name in the
/// glue module the invoking macro imports as `glue`, which checks them; those marked `@SERVED` also get
/// the models served (for the instantiation functions).
#[doc(hidden)]
#[macro_export]
macro_rules! __export_shims {
    ($($(@$served:ident)? $name:ident($($arg:ident: $ty:ty),* $(,)?) $(-> $ret:ty)?;)+) => {$(
        #[no_mangle]
        #[allow(non_snake_case, unused_unsafe, clippy::too_many_arguments, clippy::missing_safety_doc)]
        pub unsafe extern "C" fn $name($($arg: $ty),*) $(-> $ret)? {
            // SAFETY: the host's arguments are forwarded unchanged to the glue, which checks them.
            unsafe { glue::$name($($served,)? $($arg),*) }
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
/// Every function forwards to [`crate::ffi::exports`], which checks the pointers, the state machine and
/// catches panics. Invoke it once per cdylib.
#[macro_export]
macro_rules! export_fmi2 {
    ($($model:ty),+ $(,)?) => {
        // In a module of their own (re-exported), so that the imports of one standard's table do not meet
        // the other's, and the shims stay callable as Rust functions of the cdylib (the fuzz driver does).
        #[doc(hidden)]
        pub mod __fmu_glue_fmi2 {
            #[allow(unused_imports)]
            use super::*;
            use ::std::ffi::{c_char, c_int};
            use $crate::ffi::exports as glue;
            use $crate::ffi::types::*;
            const SERVED: &[$crate::component::Served] = &[$($crate::component::Served::of::<$model>()),+];
            $crate::__export_shims! {
                fmi2GetTypesPlatform() -> *const c_char;
                fmi2GetVersion() -> *const c_char;
                @SERVED fmi2Instantiate(
                    instance_name: Fmi2String, fmu_type: c_int, fmu_guid: Fmi2String, fmu_resource_location: Fmi2String,
                    functions: *const Fmi2CallbackFunctions, _visible: Fmi2Boolean, logging_on: Fmi2Boolean,
                ) -> Fmi2Component;
                fmi2FreeInstance(c: Fmi2Component);
                fmi2SetDebugLogging(
                    c: Fmi2Component, logging_on: Fmi2Boolean, n_categories: usize, categories: *const Fmi2String,
                ) -> Fmi2Status;
                fmi2SetupExperiment(
                    c: Fmi2Component, tolerance_defined: Fmi2Boolean, tolerance: Fmi2Real, start_time: Fmi2Real,
                    stop_time_defined: Fmi2Boolean, stop_time: Fmi2Real,
                ) -> Fmi2Status;
                fmi2EnterInitializationMode(c: Fmi2Component) -> Fmi2Status;
                fmi2ExitInitializationMode(c: Fmi2Component) -> Fmi2Status;
                fmi2Terminate(c: Fmi2Component) -> Fmi2Status;
                fmi2Reset(c: Fmi2Component) -> Fmi2Status;
                fmi2GetReal(
                    c: Fmi2Component, vr: *const Fmi2ValueReference, nvr: usize, value: *mut Fmi2Real,
                ) -> Fmi2Status;
                fmi2GetInteger(
                    c: Fmi2Component, vr: *const Fmi2ValueReference, nvr: usize, value: *mut Fmi2Integer,
                ) -> Fmi2Status;
                fmi2GetBoolean(
                    c: Fmi2Component, vr: *const Fmi2ValueReference, nvr: usize, value: *mut Fmi2Boolean,
                ) -> Fmi2Status;
                fmi2GetString(
                    c: Fmi2Component, vr: *const Fmi2ValueReference, nvr: usize, value: *mut Fmi2String,
                ) -> Fmi2Status;
                fmi2SetReal(
                    c: Fmi2Component, vr: *const Fmi2ValueReference, nvr: usize, value: *const Fmi2Real,
                ) -> Fmi2Status;
                fmi2SetInteger(
                    c: Fmi2Component, vr: *const Fmi2ValueReference, nvr: usize, value: *const Fmi2Integer,
                ) -> Fmi2Status;
                fmi2SetBoolean(
                    c: Fmi2Component, vr: *const Fmi2ValueReference, nvr: usize, value: *const Fmi2Boolean,
                ) -> Fmi2Status;
                fmi2SetString(
                    c: Fmi2Component, vr: *const Fmi2ValueReference, nvr: usize, value: *const Fmi2String,
                ) -> Fmi2Status;
                fmi2GetFMUstate(c: Fmi2Component, state: *mut Fmi2FmuState) -> Fmi2Status;
                fmi2SetFMUstate(c: Fmi2Component, state: Fmi2FmuState) -> Fmi2Status;
                fmi2FreeFMUstate(c: Fmi2Component, state: *mut Fmi2FmuState) -> Fmi2Status;
                fmi2SerializedFMUstateSize(c: Fmi2Component, state: Fmi2FmuState, size: *mut usize) -> Fmi2Status;
                fmi2SerializeFMUstate(
                    c: Fmi2Component, state: Fmi2FmuState, buffer: *mut Fmi2Byte, size: usize,
                ) -> Fmi2Status;
                fmi2DeSerializeFMUstate(
                    c: Fmi2Component, buffer: *const Fmi2Byte, size: usize, state: *mut Fmi2FmuState,
                ) -> Fmi2Status;
                fmi2GetDirectionalDerivative(
                    c: Fmi2Component, _v_unknown: *const Fmi2ValueReference, _n_unknown: usize,
                    _v_known: *const Fmi2ValueReference, _n_known: usize, _dv_known: *const Fmi2Real,
                    _dv_unknown: *mut Fmi2Real,
                ) -> Fmi2Status;
                fmi2SetRealInputDerivatives(
                    c: Fmi2Component, _vr: *const Fmi2ValueReference, _nvr: usize, _order: *const Fmi2Integer,
                    _value: *const Fmi2Real,
                ) -> Fmi2Status;
                fmi2GetRealOutputDerivatives(
                    c: Fmi2Component, _vr: *const Fmi2ValueReference, _nvr: usize, _order: *const Fmi2Integer,
                    _value: *mut Fmi2Real,
                ) -> Fmi2Status;
                fmi2DoStep(
                    c: Fmi2Component, current_communication_point: Fmi2Real, communication_step_size: Fmi2Real,
                    _no_set_fmu_state_prior_to_current_point: Fmi2Boolean,
                ) -> Fmi2Status;
                fmi2CancelStep(c: Fmi2Component) -> Fmi2Status;
                fmi2GetStatus(c: Fmi2Component, kind: c_int, value: *mut Fmi2Status) -> Fmi2Status;
                fmi2GetRealStatus(c: Fmi2Component, kind: c_int, value: *mut Fmi2Real) -> Fmi2Status;
                fmi2GetIntegerStatus(c: Fmi2Component, kind: c_int, value: *mut Fmi2Integer) -> Fmi2Status;
                fmi2GetBooleanStatus(c: Fmi2Component, kind: c_int, value: *mut Fmi2Boolean) -> Fmi2Status;
                fmi2GetStringStatus(c: Fmi2Component, kind: c_int, value: *mut Fmi2String) -> Fmi2Status;
            }
        }
        pub use __fmu_glue_fmi2::*;
    };
}
