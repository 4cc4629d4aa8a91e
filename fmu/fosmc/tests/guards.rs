//! Every call is guarded: wrong call order, bad value references, wrong types, wrong step or time,
//! non-finite values, invalid parameters, NULL pointers, a wrong GUID, foreign or tampered states
//! (a panic becoming fmi2Fatal is tested on the guard itself, in `src/ffi/guard.rs`). Each
//! returns the documented status with a logged message, and the process (this test) survives.

mod common;

use std::ffi::{c_void, CString};
use std::ptr::{null, null_mut};

use common::*;
use fmi::fmi2::binding;
use fmi::fmi2::instance::{CoSimulation, Common, InstanceCS};
use fmi::fmi2::{CallbackFunctions, Fmi2Error};
use fmi::traits::{FmiImport, FmiInstance};

const DT: f64 = 1e-3;

/// Expect an fmi2Error whose logged message contains every one of `parts`.
fn expect_error<T: std::fmt::Debug>(result: Result<T, Fmi2Error>, instance: &str, parts: &[&str]) -> String {
    assert!(matches!(result, Err(Fmi2Error::Error)), "{instance}: expected fmi2Error, got {result:?}");
    let msg = last_error(instance).unwrap_or_else(|| panic!("{instance}: no error was logged"));
    for p in parts {
        assert!(msg.contains(p), "{instance}: message lacks `{p}`: {msg}");
    }
    msg
}

fn instantiated(import: &fmi::fmi2::import::Fmi2Import, name: &str) -> InstanceCS {
    import.instantiate_cs(name, false, false).expect("instantiate")
}

#[test]
fn wrong_call_order_is_refused_and_changes_nothing() {
    let ci = controller_import();
    let mut c = instantiated(&ci, "order");
    expect_error(c.do_step(0.0, DT, true), "order", &["fmi2DoStep", "illegal call sequence", "instantiated"]);
    expect_error(
        Common::exit_initialization_mode(&mut c),
        "order",
        &["fmi2ExitInitializationMode", "illegal call sequence"],
    );
    expect_error(Common::terminate(&mut c), "order", &["fmi2Terminate", "illegal call sequence"]);
    let mut x = [0.0];
    expect_error(c.get_real(&[vr(&ci, "beta")], &mut x), "order", &["fmi2GetReal", "instantiated"]);
    // Refused calls leave the state alone: the normal sequence still works.
    FmiInstance::enter_initialization_mode(&mut c, None, 0.0, None).expect("enter init");
    expect_error(c.do_step(0.0, DT, true), "order", &["illegal call sequence", "initializationMode"]);
    FmiInstance::exit_initialization_mode(&mut c).expect("exit init");
    c.do_step(0.0, DT, true).expect("a step");
    expect_error(Common::setup_experiment(&mut c, None, 0.0, None), "order", &["fmi2SetupExperiment", "stepComplete"]);
    Common::terminate(&mut c).expect("terminate");
    expect_error(c.do_step(DT, DT, true), "order", &["illegal call sequence", "terminated"]);
    c.get_real(&[vr(&ci, "tau1")], &mut x).expect("outputs readable after terminate");
}

#[test]
fn bad_value_references_and_types_are_errors_and_reset_recovers() {
    let ci = controller_import();
    let mut c = start_controller(&ci, "vr", 1);
    let mut x = [0.0];
    expect_error(c.get_real(&[9999], &mut x), "vr", &["fmi2GetReal", "unknown value reference 9999"]);
    // fmi2Error put the instance into the error state: no more steps until reset.
    expect_error(c.do_step(0.0, DT, true), "vr", &["illegal call sequence", "error"]);
    FmiInstance::reset(&mut c).expect("reset from error");
    FmiInstance::enter_initialization_mode(&mut c, None, 0.0, None).unwrap();
    expect_error(c.set_real(&[vr(&ci, "method")], &[2.0]), "vr", &["`method`", "of type Integer, not Real"]);
    FmiInstance::reset(&mut c).unwrap();
    expect_error(c.set_boolean(&[vr(&ci, "beta")], &[1]), "vr", &["`beta`", "Real", "not Boolean"]);
    FmiInstance::reset(&mut c).unwrap();
    expect_error(c.set_real(&[vr(&ci, "tau1")], &[1.0]), "vr", &["`tau1` is an output"]);
    FmiInstance::reset(&mut c).unwrap();
    expect_error(c.set_integer(&[vr(&ci, "samples_per_trial")], &[3]), "vr", &["calculatedParameter"]);
    FmiInstance::reset(&mut c).unwrap();
    expect_error(c.set_string(&[vr(&ci, "library_version")], &[CString::new("9").unwrap()]), "vr", &["constant"]);
    FmiInstance::reset(&mut c).unwrap();
    // A multi-value set that fails writes nothing (values are readable in the error state).
    let (beta, c1) = (vr(&ci, "beta"), vr(&ci, "c1"));
    FmiInstance::enter_initialization_mode(&mut c, None, 0.0, None).unwrap();
    c.set_real(&[c1, beta], &[41.0, 0.6]).unwrap();
    assert!(c.set_real(&[c1, 9999], &[1.0, 2.0]).is_err());
    let mut v = [0.0; 2];
    c.get_real(&[c1, beta], &mut v).expect("fmi2GetReal is allowed in the error state");
    assert_eq!(v, [41.0, 0.6], "the failed set wrote nothing");
    FmiInstance::reset(&mut c).unwrap();
    FmiInstance::enter_initialization_mode(&mut c, None, 0.0, None).unwrap();
    c.get_real(&[c1, beta], &mut v).unwrap();
    assert_eq!(v, [40.0, 0.7], "fmi2Reset restores the start values");
}

#[test]
fn fixed_parameters_cannot_change_after_initialization() {
    let ci = controller_import();
    let mut c = start_controller(&ci, "fixed", 1);
    expect_error(c.set_real(&[vr(&ci, "beta")], &[0.5]), "fixed", &["`beta` is a fixed parameter", "stepComplete"]);
}

#[test]
fn step_size_and_communication_point_are_checked() {
    let (ci, pi) = (controller_import(), plant_import());
    // Any step h > 0 is taken (the FMU's own grid decides what it does); a NaN, infinite or negative
    // one is refused, as is one of more than 10⁶ grid steps.
    let c = start_controller(&ci, "h", 1);
    let mut t = 0.0;
    for h in [2e-3, 0.3e-3, 1.03e-13, 0.7e-3] {
        c.do_step(t, h, true).unwrap_or_else(|e| panic!("h = {h} at t = {t}: {e:?}"));
        t += h;
    }
    for (name, h) in [("h-nan", f64::NAN), ("h-inf", f64::INFINITY), ("h-neg", -1e-3)] {
        let c = start_controller(&ci, name, 1);
        expect_error(c.do_step(0.0, h, true), name, &["fmi2DoStep", "communicationStepSize", "> 0"]);
    }
    let c = start_controller(&ci, "h-huge", 1);
    expect_error(c.do_step(0.0, 2e3, true), "h-huge", &["fmi2DoStep", "at most"]);
    let c = start_controller(&ci, "t", 1);
    expect_error(c.do_step(0.5, DT, true), "t", &["currentCommunicationPoint t = 0.5", "time 0 s"]);
    let c = start_controller(&ci, "h0", 1);
    expect_error(c.do_step(0.0, 0.0, true), "h0", &["h = 0", "> 0"]);
    // After a good step the next one must start where it ended; a repeat is refused.
    let c = start_controller(&ci, "repeat", 1);
    c.do_step(0.0, DT, true).unwrap();
    expect_error(c.do_step(0.0, DT, true), "repeat", &["does not match this FMU's time 0.001 s"]);
    // The plant integrates a step between its grid points, and then the communication point is where
    // that step ended.
    let p = start_plant(&pi, "plant-h");
    p.do_step(0.0, 1.5e-3, true).unwrap();
    p.do_step(1.5e-3, 0.5e-3, true).unwrap();
    expect_error(p.do_step(1e-3, 1e-3, true), "plant-h", &["does not match this FMU's time 0.002 s"]);
}

/// The one time rule through the C ABI, at start times where a double is coarse (a Unix time, 10¹² s):
/// a master that accumulates `t += h` (drifting 145 µs from the grid within 2,000 steps at 1.7e9 s) and
/// one that steps to `t0 + n·h`, switching between the two, never has a point refused. 3,000 steps (the
/// clock logic alone is tested over 10⁷ steps per case).
#[test]
fn either_master_convention_at_any_start_time() {
    let (ci, pi) = (controller_import(), plant_import());
    for start in [0.0, 1e-9, 1.7e9, 1e12] {
        for (kind, mut instance) in [
            ("controller", ci.instantiate_cs("clock-c", false, false).unwrap()),
            ("plant", pi.instantiate_cs("clock-p", false, false).unwrap()),
        ] {
            if kind == "controller" {
                instance.set_integer(&[vr(&ci, "method")], &[1]).unwrap();
            }
            FmiInstance::enter_initialization_mode(&mut instance, None, start, None).unwrap();
            FmiInstance::exit_initialization_mode(&mut instance).unwrap();
            let mut t = start;
            for n in 0..3_000u32 {
                // Runs of 1,000 accumulated steps, then 1,000 to exact targets, then accumulated again.
                let h = if (n / 1_000) % 2 == 0 {
                    DT
                } else {
                    t = start + f64::from(n) * DT;
                    (start + f64::from(n + 1) * DT) - t
                };
                instance
                    .do_step(t, h, true)
                    .unwrap_or_else(|e| panic!("{kind} from {start} s, step {n} at t = {t} s: {e:?}"));
                t += h;
            }
        }
    }
}

#[test]
fn non_finite_inputs_are_rejected() {
    let (ci, pi) = (controller_import(), plant_import());
    let mut c = start_controller(&ci, "nan", 1);
    expect_error(c.set_real(&[vr(&ci, "q1")], &[f64::NAN]), "nan", &["fmi2SetReal", "`q1` = NaN", "finite"]);
    let mut p = start_plant(&pi, "inf");
    expect_error(p.set_real(&[vr(&pi, "tau2")], &[f64::INFINITY]), "inf", &["`tau2` = inf"]);
}

#[test]
fn invalid_parameters_are_named_at_exit_initialization() {
    let (ci, pi) = (controller_import(), plant_import());
    let cases_real: [(&str, f64, &str); 5] = [
        ("beta", 1.5, "open interval (0, 1)"),
        ("k", -1.0, ">= 0"),
        ("Gamma", -2.0, ">= 0"),
        ("sample_time", 0.0, "> 0"),
        ("trial_length", 1e-4, "at least one sample_time"),
    ];
    for (name, value, expected) in cases_real {
        let inst = format!("param-{name}");
        let mut c = instantiated(&ci, &inst);
        c.set_real(&[vr(&ci, name)], &[value]).unwrap();
        FmiInstance::enter_initialization_mode(&mut c, None, 0.0, None).unwrap();
        expect_error(
            FmiInstance::exit_initialization_mode(&mut c),
            &inst,
            &["fmi2ExitInitializationMode", &format!("`{name}` = {value}"), expected],
        );
    }
    let cases_int: [(&str, i32, &str); 4] = [
        ("method", 9, "one of 1 = ismc, 2 = rism, 3 = fism, 4 = rfism, 5 = fismsc, 6 = rfismsc"),
        ("reference", 0, "1 = sine, 2 = step, 3 = external"),
        ("fractional_method", 6, "5 = fast_grunwald_letnikov"),
        ("memory_length", -3, ">= 0"),
    ];
    for (name, value, expected) in cases_int {
        let inst = format!("param-{name}");
        let mut c = instantiated(&ci, &inst);
        c.set_integer(&[vr(&ci, name)], &[value]).unwrap();
        FmiInstance::enter_initialization_mode(&mut c, None, 0.0, None).unwrap();
        expect_error(FmiInstance::exit_initialization_mode(&mut c), &inst, &[&format!("`{name}` = {value}"), expected]);
    }
    let cases_plant: [(&str, f64, &str); 4] = [
        ("disturbance_width", -0.1, "> 0"),
        ("step_size", 0.0, "> 0"),
        ("a", -1.0, "> 0"),
        ("trial_length", -5.0, ">= 0"),
    ];
    for (name, value, expected) in cases_plant {
        let inst = format!("plant-param-{name}");
        let mut p = instantiated(&pi, &inst);
        p.set_real(&[vr(&pi, name)], &[value]).unwrap();
        FmiInstance::enter_initialization_mode(&mut p, None, 0.0, None).unwrap();
        expect_error(FmiInstance::exit_initialization_mode(&mut p), &inst, &[&format!("`{name}` = {value}"), expected]);
    }
}

#[test]
fn status_queries_and_unprovided_functions() {
    let ci = controller_import();
    let mut c = start_controller(&ci, "status", 1);
    c.do_step(0.0, DT, true).unwrap();
    assert_eq!(c.last_successful_time().expect("fmi2LastSuccessfulTime"), DT);
    assert!(!c.terminated().expect("fmi2Terminated"));
    assert!(matches!(c.do_step_status(), Err(Fmi2Error::Discard)));
    assert!(matches!(c.cancel_step(), Err(Fmi2Error::Error)));
    assert!(last_error("status").unwrap().contains("fmi2CancelStep"));
    c.do_step(DT, DT, true).expect("refused calls do not change the state");
}

#[test]
fn strings_booleans_and_debug_logging() {
    let ci = controller_import();
    let mut c = instantiated(&ci, "types");
    FmiInstance::enter_initialization_mode(&mut c, None, 0.0, None).unwrap();
    let mut s = [CString::default()];
    c.get_string(&[vr(&ci, "library_version")], &mut s).unwrap();
    assert_eq!(s[0].to_str().unwrap(), env!("CARGO_PKG_VERSION"));
    let kw = vr(&ci, "keep_weights");
    let mut b = [7];
    c.get_boolean(&[kw], &mut b).unwrap();
    assert_eq!(b, [0]);
    c.set_boolean(&[kw], &[1]).unwrap();
    c.get_boolean(&[kw], &mut b).unwrap();
    assert_eq!(b, [1]);
    expect_error(
        Common::set_debug_logging(&mut c, true, &["logNothing"]),
        "types",
        &["unknown log category `logNothing`"],
    );

    // logEvents reports the trial boundary of a short trial.
    let mut c = instantiated(&ci, "events");
    c.set_real(&[vr(&ci, "trial_length")], &[0.003]).unwrap();
    Common::set_debug_logging(&mut c, true, &["logEvents"]).unwrap();
    FmiInstance::enter_initialization_mode(&mut c, None, 0.0, None).unwrap();
    FmiInstance::exit_initialization_mode(&mut c).unwrap();
    for n in 0..4 {
        c.do_step(n as f64 * DT, DT, true).unwrap();
    }
    let events: Vec<String> = messages_of("events").into_iter().map(|(_, m)| m).collect();
    assert!(events.iter().any(|m| m.contains("trial 1 complete after 3 samples")), "{events:?}");
    assert!(!events.iter().any(|m| m.starts_with("fmi2DoStep(")), "logCalls stays off: {events:?}");
}

#[test]
fn plant_restarts_at_each_boundary_and_takes_multiple_steps() {
    let pi = plant_import();
    let x_vr = vrs(&pi, &["q1", "q2", "dq1", "dq2"]);
    let mut p = instantiated(&pi, "restart");
    p.set_real(&[vr(&pi, "trial_length")], &[0.01]).unwrap();
    FmiInstance::enter_initialization_mode(&mut p, None, 0.0, None).unwrap();
    let mut x0 = [0.0; 4];
    p.get_real(&x_vr, &mut x0).unwrap();
    assert_eq!(x0, [0.0, 1.0, 3.0, 0.0], "outputs before the first step are the initial state");
    FmiInstance::exit_initialization_mode(&mut p).unwrap();
    p.set_real(&vrs(&pi, &["tau1", "tau2"]), &[100.0, 50.0]).unwrap();
    let mut x = [0.0; 4];
    for n in 0..9 {
        p.do_step(n as f64 * DT, DT, true).unwrap();
    }
    p.get_real(&x_vr, &mut x).unwrap();
    assert_ne!(x, x0);
    p.do_step(9.0 * DT, DT, true).unwrap();
    p.get_real(&x_vr, &mut x).unwrap();
    assert_eq!(x, x0, "after the step that reaches T the outputs are the initial state");

    // One doStep of 5 dt equals five of dt (same RK4 steps, torque held).
    let run = |name: &str, h_steps: usize| {
        let mut p = start_plant(&pi, name);
        p.set_real(&vrs(&pi, &["tau1", "tau2"]), &[100.0, 50.0]).unwrap();
        for k in 0..10 / h_steps {
            p.do_step((k * h_steps) as f64 * DT, h_steps as f64 * DT, true).unwrap();
        }
        let mut x = [0.0; 4];
        p.get_real(&x_vr, &mut x).unwrap();
        x
    };
    assert_eq!(run("h1", 1), run("h5", 5));
}

// ---- Raw C calls: what the `fmi` crate never does (NULLs, a wrong GUID, Model Exchange). ----

fn raw_binding(import: &fmi::fmi2::import::Fmi2Import, id: &str) -> binding::Fmi2Binding {
    unsafe {
        binding::Fmi2Binding::new(import.archive_path().join(format!("binaries/linux64/{id}.so"))).expect("dlopen")
    }
}

fn callbacks() -> Box<CallbackFunctions> {
    install_log_capture();
    Box::<CallbackFunctions>::default()
}

/// The controller FMU's library opened directly, with host callbacks that log into the capture and the
/// GUID of its modelDescription.xml.
struct RawController {
    _import: fmi::fmi2::import::Fmi2Import,
    lib: binding::Fmi2Binding,
    callbacks: Box<CallbackFunctions>,
    guid: CString,
}

impl RawController {
    fn load() -> RawController {
        let import = controller_import();
        let lib = raw_binding(&import, "fosmc_controller");
        let guid = CString::new(import.model_description().guid.clone()).unwrap();
        RawController { _import: import, lib, callbacks: callbacks(), guid }
    }

    fn callbacks(&self) -> *const binding::fmi2CallbackFunctions {
        &*self.callbacks as *const CallbackFunctions as *const binding::fmi2CallbackFunctions
    }
}

#[test]
fn instantiate_checks_guid_type_and_name_and_accepts_nulls() {
    let raw = RawController::load();
    let (lib, cbp, guid) = (&raw.lib, raw.callbacks(), &raw.guid);
    let name = |s: &str| CString::new(s).unwrap();
    unsafe {
        let wrong = name("{00000000-0000-0000-0000-000000000000}");
        let c = lib.fmi2Instantiate(
            name("raw-guid").as_ptr(),
            binding::fmi2Type_fmi2CoSimulation,
            wrong.as_ptr(),
            null(),
            cbp,
            0,
            0,
        );
        assert!(c.is_null());
        let msg = last_error("raw-guid").expect("logged");
        assert!(msg.contains("GUID {00000000-0000-0000-0000-000000000000} is not one of this binary's"), "{msg}");
        let c = lib.fmi2Instantiate(
            name("raw-me").as_ptr(),
            binding::fmi2Type_fmi2ModelExchange,
            guid.as_ptr(),
            null(),
            cbp,
            0,
            0,
        );
        assert!(c.is_null());
        assert!(last_error("raw-me").unwrap().contains("Co-Simulation (1) only"));
        assert!(lib
            .fmi2Instantiate(null(), binding::fmi2Type_fmi2CoSimulation, guid.as_ptr(), null(), cbp, 0, 0)
            .is_null());
        assert!(lib.fmi2Instantiate(name("raw-noguid").as_ptr(), 1, null(), null(), cbp, 0, 0).is_null());
        // NULL callbacks and NULL resource location are accepted; the instance works.
        let c = lib.fmi2Instantiate(name("raw-nulls").as_ptr(), 1, guid.as_ptr(), null(), null(), 0, 0);
        assert!(!c.is_null());
        assert_eq!(lib.fmi2SetupExperiment(c, 0, 0.0, 0.0, 0, 0.0), binding::fmi2Status_fmi2OK);
        assert_eq!(lib.fmi2EnterInitializationMode(c), binding::fmi2Status_fmi2OK);
        assert_eq!(lib.fmi2ExitInitializationMode(c), binding::fmi2Status_fmi2OK);
        assert_eq!(lib.fmi2DoStep(c, 0.0, DT, 1), binding::fmi2Status_fmi2OK);
        // An error with no logger goes to stderr and still returns its status.
        assert_eq!(lib.fmi2DoStep(c, 0.0, DT, 1), binding::fmi2Status_fmi2Error);
        lib.fmi2FreeInstance(c);
    }
}

#[test]
fn null_pointers_are_reported_never_dereferenced() {
    let raw = RawController::load();
    let (lib, cbp, guid) = (&raw.lib, raw.callbacks(), &raw.guid);
    let e = binding::fmi2Status_fmi2Error;
    unsafe {
        // A NULL instance: every function refuses.
        let c: binding::fmi2Component = null_mut();
        assert_eq!(lib.fmi2DoStep(c, 0.0, DT, 1), e);
        assert_eq!(lib.fmi2GetReal(c, [1].as_ptr(), 1, [0.0].as_mut_ptr()), e);
        assert_eq!(lib.fmi2SetupExperiment(c, 0, 0.0, 0.0, 0, 0.0), e);
        lib.fmi2FreeInstance(c);

        let name = CString::new("raw-null-args").unwrap();
        let c = lib.fmi2Instantiate(name.as_ptr(), 1, guid.as_ptr(), null(), cbp, 0, 0);
        assert!(!c.is_null());
        assert_eq!(lib.fmi2EnterInitializationMode(c), binding::fmi2Status_fmi2OK);
        assert_eq!(lib.fmi2GetReal(c, null(), 2, [0.0; 2].as_mut_ptr()), e);
        assert!(last_error("raw-null-args").unwrap().contains("vr[] is NULL with 2 elements"));
        assert_eq!(lib.fmi2Reset(c), binding::fmi2Status_fmi2OK);
        assert_eq!(lib.fmi2EnterInitializationMode(c), binding::fmi2Status_fmi2OK);
        assert_eq!(lib.fmi2GetReal(c, [2].as_ptr(), 1, null_mut()), e);
        assert_eq!(lib.fmi2Reset(c), binding::fmi2Status_fmi2OK);
        // nvr = 0 with NULL arrays is fine.
        assert_eq!(lib.fmi2SetReal(c, null(), 0, null()), binding::fmi2Status_fmi2OK);
        assert_eq!(lib.fmi2GetFMUstate(c, null_mut()), e);
        assert_eq!(lib.fmi2Reset(c), binding::fmi2Status_fmi2OK);
        assert_eq!(lib.fmi2SetFMUstate(c, null_mut()), e);
        assert_eq!(lib.fmi2Reset(c), binding::fmi2Status_fmi2OK);
        let mut not_a_state = [0u64; 8];
        assert_eq!(lib.fmi2SetFMUstate(c, not_a_state.as_mut_ptr() as *mut c_void), e);
        assert!(last_error("raw-null-args").unwrap().contains("not an FMU state of this FMU"));
        assert_eq!(lib.fmi2Reset(c), binding::fmi2Status_fmi2OK);
        let mut size = 0usize;
        assert_eq!(lib.fmi2SerializedFMUstateSize(c, null_mut(), &mut size), e);
        assert_eq!(lib.fmi2Reset(c), binding::fmi2Status_fmi2OK);
        let mut null_state: binding::fmi2FMUstate = null_mut();
        assert_eq!(
            lib.fmi2FreeFMUstate(c, &mut null_state),
            binding::fmi2Status_fmi2OK,
            "freeing a NULL state is a no-op"
        );
        // A state buffer that is too small is refused with the size needed.
        let mut st: binding::fmi2FMUstate = null_mut();
        assert_eq!(lib.fmi2GetFMUstate(c, &mut st), binding::fmi2Status_fmi2OK);
        assert_eq!(lib.fmi2SerializedFMUstateSize(c, st, &mut size), binding::fmi2Status_fmi2OK);
        let mut buf = vec![0 as std::ffi::c_char; size];
        assert_eq!(lib.fmi2SerializeFMUstate(c, st, buf.as_mut_ptr(), size - 1), e);
        assert!(last_error("raw-null-args").unwrap().contains("too small"));
        assert_eq!(lib.fmi2Reset(c), binding::fmi2Status_fmi2OK);
        assert_eq!(lib.fmi2SerializeFMUstate(c, st, buf.as_mut_ptr(), size), binding::fmi2Status_fmi2OK);
        assert_eq!(lib.fmi2FreeFMUstate(c, &mut st), binding::fmi2Status_fmi2OK);
        assert!(st.is_null());
        // Functions this FMU does not provide answer fmi2Error with the reason.
        assert_eq!(lib.fmi2EnterInitializationMode(c), binding::fmi2Status_fmi2OK);
        assert_eq!(lib.fmi2GetDirectionalDerivative(c, null(), 0, null(), 0, null(), null_mut()), e);
        assert!(last_error("raw-null-args").unwrap().contains("providesDirectionalDerivative = false"));
        assert_eq!(lib.fmi2SetRealInputDerivatives(c, null(), 0, null(), null()), e);
        assert!(last_error("raw-null-args").unwrap().contains("canInterpolateInputs = false"));
        assert_eq!(lib.fmi2ExitInitializationMode(c), binding::fmi2Status_fmi2OK, "refused calls keep the state");
        assert_eq!(lib.fmi2GetRealOutputDerivatives(c, null(), 0, null(), null_mut()), e);
        lib.fmi2FreeInstance(c);
    }
}

#[test]
fn a_tampered_state_is_refused_at_deserialization() {
    // A hand-edited state whose controller claims a fractional reaching law (fism) but carries the
    // operators of ismc contradicts its own configuration: fmi2DeSerializeFMUstate refuses it with a
    // logged reason (refused: the instance stays as it was), and the process and other instances run on.
    let ci = controller_import();
    let mut c = start_controller(&ci, "tampered", 1);
    let state = c.get_fmu_state().unwrap();
    let (guid, mut v) = state_value(&c.serialize_fmu_state(&state).unwrap());
    assert_eq!(v["model"]["controller"]["config"]["method"], "ismc");
    v["model"]["controller"]["config"]["method"] = "fism".into();
    expect_error(
        c.deserialize_fmu_state(&state_bytes(&guid, &v)).map(|_| ()),
        "tampered",
        &["fmi2DeSerializeFMUstate", "inconsistent saved state", "joint 1"],
    );
    let fresh = start_controller(&ci, "tampered-fresh", 1);
    fresh.do_step(0.0, DT, true).expect("an untouched instance runs");
}

/// A freed instance is refused even by the thread that called it last (the glue remembers the last
/// instance it found live per thread, and must forget it when any instance is freed); instances used in
/// turn each stay valid.
#[test]
fn a_freed_instance_is_refused_even_right_after_a_call() {
    let raw = RawController::load();
    let (lib, cbp, guid) = (&raw.lib, raw.callbacks(), &raw.guid);
    let (ok, e) = (binding::fmi2Status_fmi2OK, binding::fmi2Status_fmi2Error);
    unsafe {
        let start = |name: &CString| {
            let c = lib.fmi2Instantiate(name.as_ptr(), 1, guid.as_ptr(), null(), cbp, 0, 0);
            assert!(!c.is_null());
            assert_eq!(lib.fmi2EnterInitializationMode(c), ok);
            assert_eq!(lib.fmi2ExitInitializationMode(c), ok);
            c
        };
        let (na, nb) = (CString::new("raw-turn-a").unwrap(), CString::new("raw-turn-b").unwrap());
        let (a, b) = (start(&na), start(&nb));
        for k in 0..3 {
            assert_eq!(lib.fmi2DoStep(a, k as f64 * DT, DT, 1), ok);
            assert_eq!(lib.fmi2DoStep(b, k as f64 * DT, DT, 1), ok);
        }
        assert_eq!(lib.fmi2DoStep(a, 3.0 * DT, DT, 1), ok, "a is the last instance this thread found");
        lib.fmi2FreeInstance(a);
        assert_eq!(lib.fmi2DoStep(a, 4.0 * DT, DT, 1), e, "a freed instance is refused");
        assert_eq!(lib.fmi2GetReal(a, [200].as_ptr(), 1, [0.0].as_mut_ptr()), e);
        assert_eq!(lib.fmi2DoStep(b, 3.0 * DT, DT, 1), ok, "the other instance is untouched");
        lib.fmi2FreeInstance(b);
        assert_eq!(lib.fmi2DoStep(b, 4.0 * DT, DT, 1), e);
    }
}

/// A finite but absurd input (q2 = 1.7e308) makes the sample due at this communication point
/// non-finite: reading an output says so, naming the input, and changes nothing; reads of parameters,
/// calculated parameters and constants (every type) keep working; new inputs recover the outputs; a step
/// on the absurd inputs is the error that ends it.
#[test]
fn a_non_finite_sample_is_reported_where_it_arises_and_other_reads_work() {
    let ci = controller_import();
    let mut c = start_controller(&ci, "absurd", 1);
    let (q, tau) = (vrs(&ci, &["q1", "q2", "dq1", "dq2"]), vrs(&ci, &["tau1", "tau2"]));
    c.set_real(&q, &[0.0, 1.7e308, 0.0, 0.0]).unwrap();
    let mut out = [0.0; 2];
    expect_error(c.get_real(&tau, &mut out), "absurd", &["fmi2GetReal", "tau", "q2 = 1.7e308", "the largest is q2"]);
    let mut n = [0];
    c.get_integer(&[vr(&ci, "samples_per_trial")], &mut n).expect("a calculated parameter reads");
    assert_eq!(n, [5000]);
    let mut b = [7];
    c.get_boolean(&[vr(&ci, "keep_weights")], &mut b).expect("a Boolean parameter reads");
    let mut s = [CString::default()];
    c.get_string(&[vr(&ci, "library_version")], &mut s).expect("a constant reads");
    let mut beta = [0.0];
    c.get_real(&[vr(&ci, "beta")], &mut beta).expect("a Real parameter reads");
    // Finite inputs: the sample is taken from the state before the failed one, as a fresh instance does.
    c.set_real(&q, &[0.0, 1.0, 3.0, 0.0]).unwrap();
    c.get_real(&tau, &mut out).expect("the outputs of finite inputs");
    let fresh = start_controller(&ci, "absurd-fresh", 1);
    let mut expected = [0.0; 2];
    let mut fresh = fresh;
    fresh.set_real(&q, &[0.0, 1.0, 3.0, 0.0]).unwrap();
    fresh.get_real(&tau, &mut expected).unwrap();
    assert_eq!(out.map(f64::to_bits), expected.map(f64::to_bits));
    c.do_step(0.0, DT, true).expect("a step on finite inputs");
    c.set_real(&q, &[0.0, 1.7e308, 0.0, 0.0]).unwrap();
    expect_error(c.do_step(DT, DT, true), "absurd", &["fmi2DoStep", "q2 = 1.7e308"]);
}

/// The controller reads no resources: a location that is no local `file:` URI (another scheme, empty,
/// garbage) is logged as a warning naming it, and the instance works.
#[test]
fn a_resource_location_the_fmu_does_not_need_is_only_a_warning() {
    let raw = RawController::load();
    let (lib, cbp, guid) = (&raw.lib, raw.callbacks(), &raw.guid);
    for (k, location) in
        ["http://example.org/fmus/controller/resources", "", "not a URI at all \u{7f}"].into_iter().enumerate()
    {
        let name = format!("raw-location-{k}");
        let (cname, clocation) = (CString::new(name.as_str()).unwrap(), CString::new(location).unwrap());
        unsafe {
            let c = lib.fmi2Instantiate(cname.as_ptr(), 1, guid.as_ptr(), clocation.as_ptr(), cbp, 0, 0);
            assert!(!c.is_null(), "{location:?}: refused: {:?}", last_error(&name));
            let warnings: Vec<String> =
                messages_of(&name).into_iter().filter(|(l, _)| *l == log::Level::Warn).map(|(_, m)| m).collect();
            assert!(
                warnings.iter().any(|m| m.contains(&format!("fmuResourceLocation `{location}`"))
                    && m.contains("ignored, this FMU needs no resources")),
                "{location:?}: {warnings:?}"
            );
            assert_eq!(lib.fmi2SetupExperiment(c, 0, 0.0, 0.0, 0, 0.0), binding::fmi2Status_fmi2OK);
            assert_eq!(lib.fmi2EnterInitializationMode(c), binding::fmi2Status_fmi2OK);
            assert_eq!(lib.fmi2ExitInitializationMode(c), binding::fmi2Status_fmi2OK);
            assert_eq!(lib.fmi2DoStep(c, 0.0, DT, 1), binding::fmi2Status_fmi2OK);
            assert_eq!(lib.fmi2Reset(c), binding::fmi2Status_fmi2OK, "fmi2Reset re-instantiates without resources");
            lib.fmi2FreeInstance(c);
        }
    }
}
