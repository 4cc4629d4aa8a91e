//! Shared by the test binaries of both FMU crates (the MuJoCo FMU's include this file by path): what FMU
//! instances log, captured (the `fmi` crate forwards the FMU's logger callback to the `log` crate with the
//! instance name as target), and checks every FMU must pass the same way.

use std::sync::{Mutex, OnceLock};

use fmi::fmi2::import::Fmi2Import;
use fmi::fmi2::instance::Common;
use fmi::fmi2::Fmi2Error;
use fmi::traits::{FmiImport, FmiInstance, FmiStatus};

/// Messages logged by FMU instances: `(instance name, level, message)`.
static MESSAGES: Mutex<Vec<(String, log::Level, String)>> = Mutex::new(Vec::new());

struct Capture;

impl log::Log for Capture {
    fn enabled(&self, _: &log::Metadata) -> bool {
        true
    }
    fn log(&self, record: &log::Record) {
        MESSAGES.lock().unwrap().push((record.target().to_string(), record.level(), record.args().to_string()));
    }
    fn flush(&self) {}
}

/// Route `log` records into [`MESSAGES`] (once per process).
pub fn install_log_capture() {
    static ONCE: OnceLock<()> = OnceLock::new();
    ONCE.get_or_init(|| {
        log::set_logger(&Capture).expect("no other logger");
        log::set_max_level(log::LevelFilter::Trace);
    });
}

/// Messages logged so far by the instance called `instance` (instance names are unique per test).
pub fn messages_of(instance: &str) -> Vec<(log::Level, String)> {
    MESSAGES.lock().unwrap().iter().filter(|(t, _, _)| t == instance).map(|(_, l, m)| (*l, m.clone())).collect()
}

/// The last error message of `instance`, if any.
pub fn last_error(instance: &str) -> Option<String> {
    messages_of(instance).into_iter().rev().find(|(l, _)| *l == log::Level::Error).map(|(_, m)| m)
}

/// A state an FMU took itself is restorable in the mode it was taken in, whatever the parameters hold:
/// in initialization mode `parameter` is set to `value`, which only fmi2ExitInitializationMode refuses;
/// the state taken then is restored, directly and through its serialised bytes, with the value as set,
/// and fmi2ExitInitializationMode still refuses it, naming the parameter and the value.
pub fn a_state_with_an_unchecked_parameter_restores(import: &Fmi2Import, instance: &str, parameter: &str, value: f64) {
    install_log_capture();
    let vr = import
        .model_description()
        .model_variable_by_name(parameter)
        .unwrap_or_else(|_| panic!("no variable {parameter}"))
        .value_reference;
    let mut c = import.instantiate_cs(instance, false, false).expect("instantiate");
    FmiInstance::enter_initialization_mode(&mut c, None, 0.0, None).expect("setup + enter init");
    c.set_real(&[vr], &[value]).expect("a parameter may hold anything until initialization ends");
    let state = c.get_fmu_state().expect("fmi2GetFMUstate");
    let bytes = c.serialize_fmu_state(&state).expect("fmi2SerializeFMUstate");
    let deserialized = c
        .deserialize_fmu_state(&bytes)
        .unwrap_or_else(|e| panic!("{instance}: fmi2DeSerializeFMUstate: {e:?} {:?}", last_error(instance)));
    for (what, s) in [("fmi2GetFMUstate", &state), ("serialised and deserialised", &deserialized)] {
        assert!(
            c.set_fmu_state(s).ok().is_ok(),
            "{instance}: its own state ({what}) is refused: {:?}",
            last_error(instance)
        );
        let mut v = [0.0];
        c.get_real(&[vr], &mut v).expect("fmi2GetReal in initialization mode");
        assert_eq!(v[0], value, "{instance}: `{parameter}` restored as set ({what})");
    }
    let result = FmiInstance::exit_initialization_mode(&mut c);
    assert!(
        matches!(result, Err(Fmi2Error::Error)),
        "{instance}: `{parameter}` = {value} was accepted at fmi2ExitInitializationMode"
    );
    let message = last_error(instance).expect("the refusal is logged");
    assert!(message.contains(&format!("`{parameter}` = {value}")), "{instance}: {message}");
}

/// A serialised FMU state as a value to edit by hand, and the GUID of its header (the glue's
/// `fmu_glue::state::decode`; its floats must be finite, which JSON can hold).
pub fn state_value(bytes: &[u8]) -> (String, serde_json::Value) {
    fmu_glue::state::decode(bytes).expect("a serialised FMU state")
}

/// The bytes of an edited state, header and checksum written anew, so that what refuses it is the
/// model's own check of its contents.
pub fn state_bytes(guid: &str, v: &serde_json::Value) -> Vec<u8> {
    fmu_glue::state::encode(guid, v).expect("an encodable state")
}
