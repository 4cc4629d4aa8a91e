//! Messages to the host through its `fmi2CallbackLogger` (FMI 3.0: `fmi3LogMessageCallback`), by log category.
//!
//! Errors and warnings always reach the host (categories `logStatusError`, `logStatusWarning`): an
//! `fmi2Error` is never silent. The debug categories (`logEvents`, `logCalls`) are sent only when the host
//! switched them on (`loggingOn` at instantiation, or `fmi2SetDebugLogging`). A NULL logger is accepted:
//! then errors go to stderr and everything else is dropped.

use std::cell::RefCell;
use std::ffi::CString;

use crate::ffi::types::{Fmi2CallbackLogger, Fmi2ComponentEnvironment, Fmi2Status};
use crate::fmi3::types::Fmi3LogMessageCallback;

/// The log categories of `modelDescription.xml`: `(name, description)`.
pub const LOG_CATEGORIES: [(&str, &str); 4] = [
    ("logStatusError", "Errors: why a call returned fmi2Error or fmi2Fatal (always sent)"),
    ("logStatusWarning", "Warnings (always sent)"),
    ("logEvents", "Trial boundaries, state save and restore"),
    ("logCalls", "Every FMI function call with its arguments"),
];

/// A log category of [`LOG_CATEGORIES`].
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Category {
    /// `logStatusError`.
    Error,
    /// `logStatusWarning`.
    Warning,
    /// `logEvents`.
    Events,
    /// `logCalls`.
    Calls,
}

impl Category {
    fn index(self) -> usize {
        // The variants are declared in LOG_CATEGORIES' order.
        self as usize
    }

    /// Its name in the XML.
    pub fn name(self) -> &'static str {
        LOG_CATEGORIES[self.index()].0
    }

    /// Whether it is sent regardless of the debug-logging switches.
    fn always_on(self) -> bool {
        matches!(self, Category::Error | Category::Warning)
    }
}

/// A C string without interior NULs (they are replaced by `?`).
pub fn c_string(s: &str) -> CString {
    CString::new(s.replace('\0', "?")).expect("NULs were replaced")
}

/// One message waiting for the host: status, category, text.
pub type Message = (Fmi2Status, Category, String);

/// The host's logger: FMI 2.0's `fmi2CallbackLogger` or FMI 3.0's `fmi3LogMessageCallback`, either NULL.
#[derive(Debug, Clone, Copy)]
enum Callback {
    Fmi2(Fmi2CallbackLogger),
    Fmi3(Fmi3LogMessageCallback),
}

/// Where messages go: the host's logger (or stderr for errors when it is NULL).
#[derive(Debug, Clone)]
pub struct Sink {
    callback: Callback,
    environment: Fmi2ComponentEnvironment,
    instance_name: CString,
}

impl Sink {
    /// Whether it is an FMI 3.0 instance's.
    fn is_fmi3(&self) -> bool {
        matches!(self.callback, Callback::Fmi3(_))
    }

    /// Send one message to the host now (worded in the host's standard where it was made).
    pub fn send(&self, status: Fmi2Status, category: Category, message: &str) {
        let c_category = c_string(category.name());
        let c_message = c_string(message);
        match self.callback {
            Callback::Fmi2(Some(callback)) => {
                // SAFETY: the host gave this function for exactly this use; every pointer passed is a
                // valid NUL-terminated string that outlives the call, and "%s" consumes one of them.
                unsafe {
                    callback(
                        self.environment,
                        self.instance_name.as_ptr(),
                        status,
                        c_category.as_ptr(),
                        c"%s".as_ptr(),
                        c_message.as_ptr(),
                    )
                };
            }
            Callback::Fmi3(Some(callback)) => {
                // SAFETY: as above; FMI 3.0's logger takes the message itself (no format string).
                unsafe { callback(self.environment, status.into(), c_category.as_ptr(), c_message.as_ptr()) };
            }
            Callback::Fmi2(None) | Callback::Fmi3(None) if status >= Fmi2Status::Error => {
                let status = if self.is_fmi3() { "fmi3Error or fmi3Fatal" } else { status.name() };
                eprintln!("[{}] {status}: {message}", self.instance_name.to_string_lossy());
            }
            Callback::Fmi2(None) | Callback::Fmi3(None) => {}
        }
    }

    /// Send queued messages to the host, oldest first (out of line: most calls have none).
    #[cold]
    pub fn deliver(&self, messages: Vec<Message>) {
        for (status, category, message) in messages {
            self.send(status, category, &message);
        }
    }
}

/// The host's logger as given to `fmi2Instantiate`, and the debug switches.
///
/// [`Logger::log`] only queues a message; the C ABI delivers the queue ([`Logger::take_messages`] and
/// [`Sink::send`]) after a call is finished and no reference into the instance is held any more, so a
/// host logger that calls back into the FMU never meets an instance borrowed mutably.
#[derive(Debug, Clone)]
pub struct Logger {
    sink: Sink,
    /// Which categories are switched on, in [`LOG_CATEGORIES`] order.
    enabled: [bool; LOG_CATEGORIES.len()],
    queue: RefCell<Vec<Message>>,
}

impl Logger {
    /// A logger sending to `callback` (may be None) with `environment`, for `instance_name`.
    pub fn new(
        callback: Fmi2CallbackLogger,
        environment: Fmi2ComponentEnvironment,
        instance_name: &str,
        logging_on: bool,
    ) -> Self {
        Self::to(Callback::Fmi2(callback), environment, instance_name, logging_on)
    }

    /// A logger of an FMI 3.0 instance, sending to its `logMessage` callback (may be None).
    pub fn new_fmi3(
        callback: Fmi3LogMessageCallback,
        environment: Fmi2ComponentEnvironment,
        instance_name: &str,
        logging_on: bool,
    ) -> Self {
        Self::to(Callback::Fmi3(callback), environment, instance_name, logging_on)
    }

    fn to(callback: Callback, environment: Fmi2ComponentEnvironment, instance_name: &str, logging_on: bool) -> Self {
        Logger {
            sink: Sink { callback, environment, instance_name: c_string(instance_name) },
            enabled: [logging_on; LOG_CATEGORIES.len()],
            queue: RefCell::new(Vec::new()),
        }
    }

    /// Whether it is an FMI 3.0 instance's.
    pub fn is_fmi3(&self) -> bool {
        self.sink.is_fmi3()
    }

    /// Where the messages go.
    pub fn sink(&self) -> Sink {
        self.sink.clone()
    }

    /// The queued messages, oldest first (the queue is emptied).
    pub fn take_messages(&self) -> Vec<Message> {
        std::mem::take(&mut *self.queue.borrow_mut())
    }

    /// Whether messages are queued.
    #[inline]
    pub fn has_messages(&self) -> bool {
        !self.queue.borrow().is_empty()
    }

    /// Deliver the queued messages now (for callers that hold no reference into an instance).
    pub fn flush(&self) {
        self.sink.deliver(self.take_messages());
    }

    /// `fmi2SetDebugLogging`: with no categories, switch all debug categories; otherwise the named ones.
    /// An unknown name is an error naming it (nothing is changed then).
    pub fn set_debug_logging(&mut self, logging_on: bool, categories: &[String]) -> Result<(), UnknownCategory> {
        if categories.is_empty() {
            self.enabled = [logging_on; LOG_CATEGORIES.len()];
            return Ok(());
        }
        let index = |name: &String| {
            LOG_CATEGORIES.iter().position(|(n, _)| n == name).ok_or_else(|| UnknownCategory { name: name.clone() })
        };
        for i in categories.iter().map(index).collect::<Result<Vec<_>, _>>()? {
            self.enabled[i] = logging_on;
        }
        Ok(())
    }

    /// Whether messages of `category` are sent.
    pub fn is_enabled(&self, category: Category) -> bool {
        category.always_on() || self.enabled[category.index()]
    }

    /// Queue `message` with `status` under `category` (if that category is on) for the host.
    pub fn log(&self, status: Fmi2Status, category: Category, message: &str) {
        if self.is_enabled(category) {
            self.queue.borrow_mut().push((status, category, message.to_string()));
        }
    }
}

/// A log category `fmi2SetDebugLogging` was given that the FMU does not have.
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
#[error("unknown log category `{name}` (known: {})", LOG_CATEGORIES.map(|(n, _)| n).join(", "))]
pub struct UnknownCategory {
    /// The name given.
    pub name: String,
}
