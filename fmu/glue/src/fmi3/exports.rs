//! FMI 3.0's own bodies, for the rows of [`crate::export_fmi3!`]'s table where FMI 3.0 differs from FMI
//! 2.0 (the others run the bodies both share, in [`crate::ffi::exports`]): the instantiation (a resource
//! path instead of a URI, the logger, Event Mode), the other interfaces refused, the independent variable
//! `time` among the Float64 variables, and `fmi3DoStep`'s out-parameters. Every function of
//! `fmi3Functions.h` is in the table: those of interfaces and features this FMU does not have (Model
//! Exchange, Scheduled Execution, Event Mode, clocks, structural parameters, derivatives) check the
//! instance and return `fmi3Error` with the reason logged, as the capability flags announce.
#![allow(clippy::missing_safety_doc)] // every function: arguments as the FMI 3.0 standard specifies them

use super::types::*;
use crate::component::{DynInstance, Served};
use crate::description::INDEPENDENT_VR;
use crate::ffi::exports::{instantiate_in, ok, resource_path, Instantiation};
use crate::ffi::guard::with_instance;
use crate::instance::{CallResult, FmuError};
use crate::logging::Logger;
use crate::state_machine::Call;

/// How FMI 3.0's instantiation functions name their arguments and read the resource path.
const WORDS: Instantiation = Instantiation {
    function: "fmi3InstantiateCoSimulation",
    token: ("instantiationToken", "instantiationToken"),
    location: "resourcePath",
    parse: resource_path,
};

/// `fmi3InstantiateCoSimulation`, as [`instantiate_in`]; refused as well: `eventModeUsed` (this FMU has no
/// Event Mode) and required intermediate variables (no intermediate update). The FMU never returns early,
/// so `earlyReturnAllowed` changes nothing.
pub unsafe fn instantiate_co_simulation(
    served: &[Served],
    strings: (Fmi3String, Fmi3String, Fmi3String),
    (logging_on, event_mode_used): (Fmi3Boolean, Fmi3Boolean),
    n_required_intermediate_variables: usize,
    environment: Fmi3InstanceEnvironment,
    log_message: Fmi3LogMessageCallback,
) -> Fmi3Instance {
    let logger = |name: &str| Logger::new_fmi3(log_message, environment, name, logging_on != FMI3_FALSE);
    let refusal = || {
        if event_mode_used != FMI3_FALSE {
            Some("eventModeUsed = true: this FMU has no Event Mode (hasEventMode = false)".to_string())
        } else {
            (n_required_intermediate_variables > 0).then(|| {
                format!(
                    "{n_required_intermediate_variables} requiredIntermediateVariables: this FMU has no intermediate \
                     update (providesIntermediateUpdate = false)"
                )
            })
        }
    };
    unsafe { instantiate_in(served, &WORDS, strings, logger, refusal) }
}

/// `function`, the instantiation of another interface: NULL, this FMU is Co-Simulation only; the reason
/// goes to `log_message` (if given) as [`instantiate_in`] reports every refusal.
pub unsafe fn refuse_interface(
    function: &'static str,
    instance_name: Fmi3String,
    environment: Fmi3InstanceEnvironment,
    log_message: Fmi3LogMessageCallback,
) -> Fmi3Instance {
    let words = Instantiation { function, ..WORDS };
    let logger = |name: &str| Logger::new_fmi3(log_message, environment, name, false);
    let refusal = || Some("this FMU implements Co-Simulation only (fmi3InstantiateCoSimulation)".to_string());
    let strings = (instance_name, std::ptr::null(), std::ptr::null());
    unsafe { instantiate_in(&[], &words, strings, logger, refusal) }
}

/// The getter of Float64 variables (FMI 2.0's Reals), and of the independent variable `time` (its value is
/// the instance's time, which the variable table does not hold: read out of the usual path).
#[inline]
pub fn read_float64(inst: &mut dyn DynInstance, vrs: &[u32], out: &mut [f64]) -> CallResult {
    if !vrs.contains(&INDEPENDENT_VR) {
        return inst.get_real(vrs, out);
    }
    read_float64_with_time(inst, vrs, out)
}

#[cold]
fn read_float64_with_time(inst: &mut dyn DynInstance, vrs: &[u32], out: &mut [f64]) -> CallResult {
    for (vr, value) in vrs.iter().zip(out) {
        if *vr == INDEPENDENT_VR {
            *value = inst.time();
        } else {
            inst.get_real(std::slice::from_ref(vr), std::slice::from_mut(value))?;
        }
    }
    Ok(())
}

/// The setter of Float64 parameters or inputs (all must be finite); the independent variable cannot be set.
#[inline]
pub fn write_float64(inst: &mut dyn DynInstance, vrs: &[u32], values: &[f64]) -> CallResult {
    if vrs.contains(&INDEPENDENT_VR) {
        return Err(set_time());
    }
    inst.set_real(vrs, values)
}

#[cold]
fn set_time() -> FmuError {
    FmuError::error(format!("value reference {INDEPENDENT_VR} is the independent variable `time`: it cannot be set"))
}

/// One communication step from `t` over `h`, checked as `fmi2DoStep` (the same step, through the same
/// path): no event handling, no termination request and never an early return (`flags`: the out-parameters
/// `eventHandlingNeeded`, `terminateSimulation`, `earlyReturn`), so `lastSuccessfulTime` is `t + h`.
#[inline]
pub unsafe fn do_step(
    instance: Fmi3Instance,
    call: Call,
    t: Fmi3Float64,
    h: Fmi3Float64,
    flags: [*mut Fmi3Boolean; 3],
    last_successful_time: *mut Fmi3Float64,
) -> Fmi3Status {
    // One test for the four pointers (the hot path); which one is NULL is worked out only then.
    if flags[0].is_null() | flags[1].is_null() | flags[2].is_null() | last_successful_time.is_null() {
        return unsafe { do_step_null_argument(instance, call, flags.map(|f| f.is_null())) };
    }
    // SAFETY: non-NULL (checked) out-parameters are valid for writes (the standard's contract). The step is
    // taken whole or not at all (never an early return): t + h is the time reached (after a failed step the
    // out-parameters are undefined, as the standard says).
    unsafe {
        flags.iter().for_each(|f| **f = FMI3_FALSE);
        *last_successful_time = t + h;
    }
    unsafe { crate::ffi::exports::do_step(instance, call, t, h) }.into()
}

/// The error of an `fmi3DoStep` given a NULL out-parameter (out of the hot path): the first of
/// `eventHandlingNeeded`, `terminateSimulation`, `earlyReturn` that `null` says is NULL, else
/// `lastSuccessfulTime`.
#[cold]
unsafe fn do_step_null_argument(instance: Fmi3Instance, call: Call, null: [bool; 3]) -> Fmi3Status {
    let names = ["eventHandlingNeeded", "terminateSimulation", "earlyReturn"];
    let which = null.iter().zip(names).find(|(n, _)| **n).map_or("lastSuccessfulTime", |(_, name)| name);
    let refuse = |_: &mut dyn DynInstance| ok(Err(FmuError::refused(format!("argument {which} is NULL"))));
    unsafe { with_instance(instance, call, String::new, refuse) }.into()
}

#[cfg(test)]
mod tests {
    use std::ffi::CString;
    use std::ptr::{null, null_mut};

    use super::*;
    use crate::description::guid;
    use crate::ffi::exports::resource_path;
    use crate::model::Model;
    use crate::testing::fmi3::*;
    use crate::testing::Counter;

    /// An instance of the glue's test model (gain 1, grid 0.1 s), no logger.
    fn instance() -> Fmi3Instance {
        let token = CString::new(guid(&Counter::instantiate(None).unwrap())).unwrap();
        // SAFETY: NUL-terminated strings, no arrays, NULL callbacks (accepted).
        let c = unsafe {
            fmi3InstantiateCoSimulation(
                c"t".as_ptr(),
                token.as_ptr(),
                null(),
                0,
                0,
                0,
                0,
                null(),
                0,
                null_mut(),
                None,
                None,
            )
        };
        assert!(!c.is_null());
        c
    }

    /// `fmi3DoStep` with valid out-parameters: (status, the four outs).
    fn step(c: Fmi3Instance, t: f64, h: f64) -> (Fmi3Status, [u8; 3], f64) {
        let (mut e, mut s, mut r, mut last) = (9, 9, 9, f64::NAN);
        // SAFETY: out-parameters valid for writes.
        let status = unsafe { fmi3DoStep(c, t, h, 0, &mut e, &mut s, &mut r, &mut last) };
        (status, [e, s, r], last)
    }

    /// Every function that takes an instance refuses NULL and a pointer that is not one of this library's,
    /// reading nothing behind it (the registry is asked, not the memory).
    #[test]
    fn every_function_refuses_a_null_or_foreign_instance() {
        let foreign = Box::into_raw(Box::new([0u64; 8])) as Fmi3Instance;
        let (mut x, mut n, mut b, mut size) = (0.0f64, 0i32, 0u8, 0usize);
        let mut state: Fmi3FmuState = null_mut();
        let vr = 1u32;
        for c in [null_mut(), foreign] {
            // SAFETY: valid (or NULL) out-pointers; the instance is checked before anything is read.
            let statuses = unsafe {
                [
                    fmi3SetDebugLogging(c, 1, 0, null()),
                    fmi3EnterInitializationMode(c, 0, 0.0, 0.0, 0, 0.0),
                    fmi3ExitInitializationMode(c),
                    fmi3EnterEventMode(c),
                    fmi3Terminate(c),
                    fmi3Reset(c),
                    fmi3GetFloat64(c, &vr, 1, &mut x, 1),
                    fmi3SetFloat64(c, &vr, 1, &x, 1),
                    fmi3GetInt32(c, &vr, 1, &mut n, 1),
                    fmi3SetInt32(c, &vr, 1, &n, 1),
                    fmi3GetBoolean(c, &vr, 1, &mut b, 1),
                    fmi3SetBoolean(c, &vr, 1, &b, 1),
                    fmi3GetFloat32(c, &vr, 1, null_mut(), 1),
                    fmi3GetClock(c, &vr, 1, &mut b),
                    fmi3GetFMUState(c, &mut state),
                    fmi3SetFMUState(c, state),
                    fmi3FreeFMUState(c, &mut state),
                    fmi3SerializedFMUStateSize(c, state, &mut size),
                    fmi3DeserializeFMUState(c, null(), 0, &mut state),
                    fmi3EnterConfigurationMode(c),
                    fmi3SetTime(c, 0.0),
                    fmi3EnterStepMode(c),
                    step(c, 0.0, 0.1).0,
                    fmi3ActivateModelPartition(c, 0, 0.0),
                ]
            };
            assert!(statuses.iter().all(|s| *s == Fmi3Status::Error), "{statuses:?}");
            // SAFETY: as above; a foreign pointer is not freed.
            unsafe { fmi3FreeInstance(c) };
        }
        // SAFETY: allocated above, freed once.
        drop(unsafe { Box::from_raw(foreign as *mut [u64; 8]) });
    }

    /// A run through the FMI 3.0 functions: the start and stop times of fmi3EnterInitializationMode, the
    /// same step rules as FMI 2.0, `lastSuccessfulTime`, the independent variable, refused calls that change
    /// nothing, an error that needs a reset, FMU states.
    #[test]
    fn a_run_through_the_fmi3_functions() {
        let c = instance();
        let (gain, u, y, time) = (1u32, 100u32, 200u32, INDEPENDENT_VR);
        // SAFETY: a live instance; arrays of the lengths passed.
        unsafe {
            assert_eq!(fmi3SetFloat64(c, [gain, u].as_ptr(), 2, [2.0, 1.5].as_ptr(), 2), Fmi3Status::Ok);
            assert_eq!(step(c, 0.0, 0.1).0, Fmi3Status::Error, "not in Step Mode yet: refused");
            assert_eq!(fmi3EnterInitializationMode(c, 0, 0.0, 1.0, 1, 1.3), Fmi3Status::Ok);
            assert_eq!(fmi3ExitInitializationMode(c), Fmi3Status::Ok);
            let mut t = 1.0;
            for _ in 0..3 {
                assert_eq!(step(c, t, 0.1), (Fmi3Status::Ok, [0, 0, 0], t + 0.1));
                t += 0.1;
            }
            let mut out = [0.0; 2];
            assert_eq!(fmi3GetFloat64(c, [y, time].as_ptr(), 2, out.as_mut_ptr(), 2), Fmi3Status::Ok);
            assert!((out[0] - 2.0 * 1.5 * 3.0).abs() < 1e-12 && (out[1] - 1.3).abs() < 1e-12, "{out:?}");
            let mut saved: Fmi3FmuState = null_mut();
            assert_eq!(fmi3GetFMUState(c, &mut saved), Fmi3Status::Ok);
            // Refused calls leave the instance in Step Mode.
            assert_eq!(fmi3EnterConfigurationMode(c), Fmi3Status::Error);
            assert_eq!(fmi3GetFloat64(c, [y].as_ptr(), 1, out.as_mut_ptr(), 2), Fmi3Status::Error, "nValues");
            assert_eq!(fmi3DoStep(c, t, 0.1, 0, null_mut(), &mut 0, &mut 0, &mut 0.0), Fmi3Status::Error);
            assert_eq!(fmi3GetFloat64(c, [time].as_ptr(), 1, out.as_mut_ptr(), 1), Fmi3Status::Ok);
            // Errors: the error state, left by a restored state (or a reset).
            assert_eq!(fmi3SetFloat64(c, &time, 1, &0.0, 1), Fmi3Status::Error, "time cannot be set");
            assert_eq!(step(c, t, 0.1).0, Fmi3Status::Error, "illegal in the error state");
            assert_eq!(fmi3SetFMUState(c, saved), Fmi3Status::Ok);
            assert_eq!(fmi3GetInt32(c, &y, 1, &mut 0, 1), Fmi3Status::Error, "y is a Float64");
            assert_eq!(fmi3SetFMUState(c, saved), Fmi3Status::Ok);
            assert_eq!(step(c, t, 0.1).0, Fmi3Status::Error, "past stopTime = 1.3");
            assert_eq!(fmi3SetFMUState(c, saved), Fmi3Status::Ok);
            let mut size = 0;
            assert_eq!(fmi3SerializedFMUStateSize(c, saved, &mut size), Fmi3Status::Ok);
            let mut bytes = vec![0u8; size];
            assert_eq!(fmi3SerializeFMUState(c, saved, bytes.as_mut_ptr(), size), Fmi3Status::Ok);
            let mut again: Fmi3FmuState = null_mut();
            assert_eq!(fmi3DeserializeFMUState(c, bytes.as_ptr(), size, &mut again), Fmi3Status::Ok);
            assert_eq!(fmi3SetFMUState(c, again), Fmi3Status::Ok);
            assert_eq!(fmi3GetFloat64(c, [y, time].as_ptr(), 2, out.as_mut_ptr(), 2), Fmi3Status::Ok);
            assert!((out[0] - 9.0).abs() < 1e-12 && (out[1] - 1.3).abs() < 1e-12, "{out:?}");
            assert_eq!(fmi3Terminate(c), Fmi3Status::Ok);
            assert_eq!(fmi3Reset(c), Fmi3Status::Ok);
            assert_eq!(fmi3FreeFMUState(c, &mut saved), Fmi3Status::Ok);
            assert_eq!(fmi3FreeFMUState(c, &mut again), Fmi3Status::Ok);
            assert!(saved.is_null() && again.is_null());
            fmi3FreeInstance(c);
        }
    }

    /// Instantiation: what the FMU does not have is refused with NULL; so is an unknown token or a relative
    /// resource path; the other interfaces are refused.
    #[test]
    fn instantiation_refuses_what_the_fmu_does_not_have() {
        let token = CString::new(guid(&Counter::instantiate(None).unwrap())).unwrap();
        let go = |name: Fmi3String, token: Fmi3String, path: Fmi3String, event_mode: u8, n_required: usize| {
            // SAFETY: NUL-terminated strings or NULL; `n_required` values behind a valid pointer.
            unsafe {
                fmi3InstantiateCoSimulation(
                    name,
                    token,
                    path,
                    0,
                    0,
                    event_mode,
                    1,
                    [5u32].as_ptr(),
                    n_required,
                    null_mut(),
                    None,
                    None,
                )
            }
        };
        assert!(go(null(), token.as_ptr(), null(), 0, 0).is_null());
        assert!(go(c"".as_ptr(), token.as_ptr(), null(), 0, 0).is_null());
        assert!(go(c"x".as_ptr(), null(), null(), 0, 0).is_null());
        assert!(go(c"x".as_ptr(), c"{other}".as_ptr(), null(), 0, 0).is_null());
        assert!(go(c"x".as_ptr(), token.as_ptr(), null(), 1, 0).is_null(), "eventModeUsed");
        assert!(go(c"x".as_ptr(), token.as_ptr(), null(), 0, 1).is_null(), "requiredIntermediateVariables");
        assert!(go(c"x".as_ptr(), token.as_ptr(), c"relative/resources/".as_ptr(), 0, 0).is_null());
        let ok = go(c"x".as_ptr(), token.as_ptr(), c"/abs/resources/".as_ptr(), 0, 0);
        assert!(!ok.is_null(), "earlyReturnAllowed and an absolute resource path are fine");
        // SAFETY: a live instance, freed once; NULL-safe refusals.
        unsafe {
            fmi3FreeInstance(ok);
            assert!(
                fmi3InstantiateModelExchange(c"x".as_ptr(), token.as_ptr(), null(), 0, 0, null_mut(), None).is_null()
            );
            let none = None;
            assert!(fmi3InstantiateScheduledExecution(
                c"x".as_ptr(),
                token.as_ptr(),
                null(),
                0,
                0,
                null_mut(),
                None,
                None,
                none,
                none
            )
            .is_null());
        }
        assert_eq!(resource_path("/a/b/").unwrap(), std::path::PathBuf::from("/a/b/"));
    }
}
