//! What FMU instances log, captured: the `fmi` crate forwards the FMU's logger callback to the `log`
//! crate with the instance name as target. Shared by the test binaries of both FMU crates (the MuJoCo
//! FMU's include this file by path).

use std::sync::{Mutex, OnceLock};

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
