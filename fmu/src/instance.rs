//! One FMU instance: the shared state machine, the logger, and get/set through the variable table, around
//! a [`Model`]. Everything here is safe Rust; [`crate::ffi`] converts the C arguments and calls it.
//!
//! Error policy: a call refused by the state machine, or a function this FMU does not provide, returns
//! `fmi2Error` with a logged reason and leaves the state unchanged. Any other `fmi2Error` (bad value
//! reference, non-finite value, invalid parameter, wrong step) puts the instance into the `error` state
//! (FMI 2.0 section 2.1.3), from which `fmi2Reset` or `fmi2SetFMUstate` recover. A panic is `fmi2Fatal`.
//! A failing call changes nothing (a multi-value set is checked whole before any value is written),
//! except a failing `fmi2DoStep`, after which the model's state is undefined until a reset or a restore.

use std::ffi::CString;

use serde::{Deserialize, Serialize};

use crate::ffi::types::Fmi2Status;
use crate::logging::{c_string, Category, Logger};
use crate::model::Model;
use crate::state_machine::{Call, Mode};
use crate::variables::{Access, Causality, Variability, Variable};

/// A failed call: the status to return and the message for the host.
#[derive(Debug, Clone, PartialEq)]
pub struct FmuError {
    /// `fmi2Error`, `fmi2Discard` or `fmi2Fatal`.
    pub status: Fmi2Status,
    /// Why (logged under `logStatusError`, or `logStatusWarning` for a discard).
    pub message: String,
    /// Refused before doing anything: the state does not change.
    pub refused: bool,
}

impl FmuError {
    /// `fmi2Error`; the instance enters the error state.
    pub fn error(message: impl Into<String>) -> Self {
        FmuError { status: Fmi2Status::Error, message: message.into(), refused: false }
    }

    /// `fmi2Error` for a call that was refused outright (wrong state, unsupported function).
    pub fn refused(message: impl Into<String>) -> Self {
        FmuError { status: Fmi2Status::Error, message: message.into(), refused: true }
    }

    /// `fmi2Discard`: the information asked for is not available (status queries).
    pub fn discard(message: impl Into<String>) -> Self {
        FmuError { status: Fmi2Status::Discard, message: message.into(), refused: true }
    }
}

/// What every instance method returns.
pub type CallResult<T = ()> = Result<T, FmuError>;

/// Everything `fmi2GetFMUstate` saves: the model (parameters, inputs, outputs, learned state) and the
/// instance's time and mode. It is also what `fmi2SerializeFMUstate` writes, as JSON.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(bound = "M: Model")]
pub struct Snapshot<M> {
    /// The GUID of the FMU it was taken from (checked on restore).
    pub guid: String,
    /// State-machine state at the time.
    pub mode: Mode,
    /// From `fmi2SetupExperiment`.
    pub start_time: f64,
    /// The model itself.
    pub model: M,
}

/// An instance of model `M`.
pub struct Instance<M: Model> {
    guid: String,
    logger: Logger,
    mode: Mode,
    start_time: f64,
    model: M,
    /// Keeps the strings of the last `fmi2GetString` alive, as the standard requires.
    strings: Vec<CString>,
}

/// Time tolerance of a communication point, in units of the model's time quantum: a master that adds
/// `h` up step by step drifts by ~n·ulp(t) (5e-10 s after 50 000 steps), far below this.
pub const TIME_TOLERANCE: f64 = 1e-6;

impl<M: Model> Instance<M> {
    /// A new instance in the `instantiated` state with every variable at its start value.
    pub fn new(guid: &str, logger: Logger) -> Self {
        Instance { guid: guid.to_string(), logger, mode: Mode::Instantiated, start_time: 0.0, model: M::default_model(), strings: Vec::new() }
    }

    /// The state-machine state.
    pub fn mode(&self) -> Mode {
        self.mode
    }

    /// The model (read-only; for tests and tools).
    pub fn model(&self) -> &M {
        &self.model
    }

    /// The logger.
    pub fn logger(&self) -> &Logger {
        &self.logger
    }

    /// Log `message` under `category` with `status`.
    pub fn log(&self, status: Fmi2Status, category: Category, message: &str) {
        self.logger.log(status, category, message);
    }

    /// Log a call (category `logCalls`), formatting only when that category is on.
    pub fn log_call(&self, describe: impl FnOnce() -> String) {
        if self.logger.is_enabled(Category::Calls) {
            self.logger.log(Fmi2Status::Ok, Category::Calls, &describe());
        }
    }

    /// The state machine: is `call` allowed now?
    pub fn check(&self, call: Call) -> CallResult {
        if call.is_allowed(self.mode) {
            Ok(())
        } else {
            let allowed: Vec<_> = call.allowed_in().iter().map(|m| m.name()).collect();
            Err(FmuError::refused(format!(
                "{}: illegal call sequence: not allowed in state {} (allowed in: {})",
                call.name(),
                self.mode.name(),
                if allowed.is_empty() { "none: this FMU never enters stepInProgress".to_string() } else { allowed.join(", ") }
            )))
        }
    }

    /// Turn the outcome of `call` into its status: log the error and move to the error state (or fatal).
    pub fn finish(&mut self, call: Call, result: CallResult<Fmi2Status>) -> Fmi2Status {
        match result {
            Ok(status) => status,
            Err(e) => {
                let message = if e.message.starts_with(call.name()) { e.message } else { format!("{}: {}", call.name(), e.message) };
                let category = if e.status >= Fmi2Status::Error { Category::Error } else { Category::Warning };
                self.logger.log(e.status, category, &message);
                if e.status == Fmi2Status::Fatal {
                    self.mode = Mode::Fatal;
                } else if e.status == Fmi2Status::Error && !e.refused {
                    self.mode = Mode::Error;
                }
                e.status
            }
        }
    }

    /// A panic inside a call: log it and enter the fatal state.
    pub fn fatal(&mut self, call: Call, what: &str) -> Fmi2Status {
        self.mode = Mode::Fatal;
        self.logger.log(Fmi2Status::Fatal, Category::Error, &format!("{}: internal error (panic): {what}", call.name()));
        Fmi2Status::Fatal
    }

    /// `fmi2SetDebugLogging`.
    pub fn set_debug_logging(&mut self, logging_on: bool, categories: &[String]) -> CallResult {
        self.logger.set_debug_logging(logging_on, categories).map_err(FmuError::error)
    }

    /// `fmi2SetupExperiment`: remember the start time (tolerance and stop time are not used).
    pub fn setup_experiment(&mut self, start_time: f64) -> CallResult {
        if !start_time.is_finite() {
            return Err(FmuError::error(format!("startTime = {start_time} is not finite")));
        }
        self.start_time = start_time;
        Ok(())
    }

    /// `fmi2EnterInitializationMode`.
    pub fn enter_initialization_mode(&mut self) -> CallResult {
        self.mode = Mode::InitializationMode;
        Ok(())
    }

    /// `fmi2ExitInitializationMode`: check every parameter and build the library object.
    pub fn exit_initialization_mode(&mut self) -> CallResult {
        self.model.initialize().map_err(|e| FmuError::error(e.0))?;
        self.mode = Mode::StepComplete;
        Ok(())
    }

    /// `fmi2Terminate`.
    pub fn terminate(&mut self) -> CallResult {
        self.mode = Mode::Terminated;
        Ok(())
    }

    /// `fmi2Reset`: back to `instantiated` with every variable at its start value.
    pub fn reset(&mut self) -> CallResult {
        self.model = M::default_model();
        self.start_time = 0.0;
        self.mode = Mode::Instantiated;
        Ok(())
    }

    /// The current time: start time plus the steps taken.
    pub fn time(&self) -> f64 {
        self.start_time + self.model.elapsed()
    }

    /// `fmi2DoStep(t, h)`: check the communication point and the step, then advance the model.
    pub fn do_step(&mut self, t: f64, h: f64) -> CallResult {
        if !(h.is_finite() && h > 0.0) {
            return Err(FmuError::error(format!("communicationStepSize h = {h} s must be a finite number > 0")));
        }
        let now = self.time();
        let tolerance = TIME_TOLERANCE * self.model.time_quantum();
        if !t.is_finite() || (t - now).abs() > tolerance {
            return Err(FmuError::error(format!(
                "currentCommunicationPoint t = {t} s does not match this FMU's time {now} s: steps must follow each other \
                 without gaps or repeats (restore a saved FMU state to go back)"
            )));
        }
        let mut events = Vec::new();
        let result = self.model.do_step(h, &mut events);
        for e in &events {
            self.logger.log(Fmi2Status::Ok, Category::Events, &format!("t = {} s: {e}", self.time()));
        }
        result.map_err(|e| FmuError::error(format!("at t = {t} s: {}", e.0)))
    }

    fn variable(&self, vr: u32) -> CallResult<&'static Variable<M>> {
        M::variables().iter().find(|v| v.vr == vr).ok_or_else(|| {
            FmuError::error(format!("unknown value reference {vr} (not in the modelDescription.xml of {})", M::info().identifier))
        })
    }

    fn wrong_type(v: &Variable<M>, wanted: &str) -> FmuError {
        FmuError::error(format!(
            "value reference {} (`{}`) is of type {}, not {wanted}{}",
            v.vr,
            v.name,
            v.access.type_name(),
            if v.access.type_name() == "Enumeration" { " (use fmi2GetInteger/fmi2SetInteger)" } else { "" }
        ))
    }

    /// Whether `v` may be set now (FMI 2.0 section 4.2.4): parameters until initialization ends, inputs
    /// always, nothing else ever.
    fn check_settable(&self, v: &Variable<M>) -> CallResult {
        match v.causality {
            Causality::Input => Ok(()),
            Causality::Parameter if matches!(self.mode, Mode::Instantiated | Mode::InitializationMode) => Ok(()),
            Causality::Parameter => Err(FmuError::error(format!(
                "`{}` is a fixed parameter: it can only be set before fmi2ExitInitializationMode (state is {})",
                v.name,
                self.mode.name()
            ))),
            other => Err(FmuError::error(format!(
                "`{}` is {} {}{}: it cannot be set",
                v.name,
                if matches!(other, Causality::Output) { "an" } else { "a" },
                other.name(),
                if v.variability == Variability::Constant { " constant" } else { "" }
            ))),
        }
    }

    /// `fmi2GetReal`.
    pub fn get_real(&self, vrs: &[u32], out: &mut [f64]) -> CallResult {
        for (vr, slot) in vrs.iter().zip(out.iter_mut()) {
            let v = self.variable(*vr)?;
            match &v.access {
                Access::Real { get, .. } => *slot = get(&self.model),
                _ => return Err(Self::wrong_type(v, "Real")),
            }
        }
        Ok(())
    }

    /// `fmi2GetInteger` (Integers and Enumerations).
    pub fn get_integer(&self, vrs: &[u32], out: &mut [i32]) -> CallResult {
        for (vr, slot) in vrs.iter().zip(out.iter_mut()) {
            let v = self.variable(*vr)?;
            match &v.access {
                Access::Integer { get, .. } | Access::Enumeration { get, .. } => *slot = get(&self.model),
                _ => return Err(Self::wrong_type(v, "Integer")),
            }
        }
        Ok(())
    }

    /// `fmi2GetBoolean`.
    pub fn get_boolean(&self, vrs: &[u32], out: &mut [bool]) -> CallResult {
        for (vr, slot) in vrs.iter().zip(out.iter_mut()) {
            let v = self.variable(*vr)?;
            match &v.access {
                Access::Boolean { get, .. } => *slot = get(&self.model),
                _ => return Err(Self::wrong_type(v, "Boolean")),
            }
        }
        Ok(())
    }

    /// `fmi2GetString`: the strings stay valid until the next `fmi2GetString` on this instance.
    pub fn get_string(&mut self, vrs: &[u32]) -> CallResult<Vec<*const std::ffi::c_char>> {
        let mut strings = Vec::with_capacity(vrs.len());
        for vr in vrs {
            let v = self.variable(*vr)?;
            match &v.access {
                Access::String { get } => strings.push(c_string(&get(&self.model))),
                _ => return Err(Self::wrong_type(v, "String")),
            }
        }
        self.strings = strings;
        Ok(self.strings.iter().map(|s| s.as_ptr()).collect())
    }

    /// `fmi2SetReal`: every value must be finite; all are checked before any is written.
    pub fn set_real(&mut self, vrs: &[u32], values: &[f64]) -> CallResult {
        let mut setters = Vec::with_capacity(vrs.len());
        for (vr, value) in vrs.iter().zip(values) {
            let v = self.variable(*vr)?;
            let Access::Real { set, .. } = &v.access else { return Err(Self::wrong_type(v, "Real")) };
            self.check_settable(v)?;
            if !value.is_finite() {
                return Err(FmuError::error(format!("`{}` = {value} rejected: values must be finite", v.name)));
            }
            setters.push((set.expect("settable variables have setters (check_table)"), *value));
        }
        setters.into_iter().for_each(|(set, value)| set(&mut self.model, value));
        Ok(())
    }

    /// `fmi2SetInteger` (Integers and Enumerations; ranges are checked at initialization).
    pub fn set_integer(&mut self, vrs: &[u32], values: &[i32]) -> CallResult {
        let mut setters = Vec::with_capacity(vrs.len());
        for (vr, value) in vrs.iter().zip(values) {
            let v = self.variable(*vr)?;
            let (Access::Integer { set, .. } | Access::Enumeration { set, .. }) = &v.access else {
                return Err(Self::wrong_type(v, "Integer"));
            };
            self.check_settable(v)?;
            setters.push((set.expect("settable variables have setters (check_table)"), *value));
        }
        setters.into_iter().for_each(|(set, value)| set(&mut self.model, value));
        Ok(())
    }

    /// `fmi2SetBoolean`.
    pub fn set_boolean(&mut self, vrs: &[u32], values: &[bool]) -> CallResult {
        let mut setters = Vec::with_capacity(vrs.len());
        for (vr, value) in vrs.iter().zip(values) {
            let v = self.variable(*vr)?;
            let Access::Boolean { set, .. } = &v.access else { return Err(Self::wrong_type(v, "Boolean")) };
            self.check_settable(v)?;
            setters.push((set.expect("settable variables have setters (check_table)"), *value));
        }
        setters.into_iter().for_each(|(set, value)| set(&mut self.model, value));
        Ok(())
    }

    /// `fmi2SetString`: no String variable is settable, so this only reports why.
    pub fn set_string(&mut self, vrs: &[u32]) -> CallResult {
        for vr in vrs {
            let v = self.variable(*vr)?;
            if !matches!(v.access, Access::String { .. }) {
                return Err(Self::wrong_type(v, "String"));
            }
            self.check_settable(v)?;
        }
        Ok(())
    }

    /// `fmi2GetFMUstate`: a copy of everything.
    pub fn snapshot(&self) -> Snapshot<M> {
        Snapshot { guid: self.guid.clone(), mode: self.mode, start_time: self.start_time, model: self.model.clone() }
    }

    /// `fmi2SetFMUstate`: back to a snapshot of this FMU (the mode included).
    pub fn restore(&mut self, snapshot: &Snapshot<M>) -> CallResult {
        if snapshot.guid != self.guid {
            return Err(FmuError::error(format!("the FMU state is of GUID {}, this FMU is {}", snapshot.guid, self.guid)));
        }
        if snapshot.mode == Mode::Fatal {
            return Err(FmuError::error("the FMU state was taken in the fatal state"));
        }
        self.mode = snapshot.mode;
        self.start_time = snapshot.start_time;
        self.model = snapshot.model.clone();
        self.log(Fmi2Status::Ok, Category::Events, &format!("FMU state restored: t = {} s, state {}", self.time(), self.mode.name()));
        Ok(())
    }

    /// `fmi2SerializeFMUstate`: the snapshot as JSON (exact: floats round-trip).
    pub fn serialize(snapshot: &Snapshot<M>) -> CallResult<Vec<u8>> {
        serde_json::to_vec(snapshot).map_err(|e| FmuError::error(format!("cannot serialise the FMU state: {e}")))
    }

    /// `fmi2DeSerializeFMUstate`: parse bytes written by [`Instance::serialize`] for this FMU.
    pub fn deserialize(&self, bytes: &[u8]) -> CallResult<Snapshot<M>> {
        let not_ours = |e: serde_json::Error| {
            FmuError::error(format!("the {} bytes are not a serialised state of {}: {e}", bytes.len(), M::info().identifier))
        };
        // The GUID first, so that a state of another FMU is named as such.
        #[derive(Deserialize)]
        struct Header {
            guid: String,
        }
        let header: Header = serde_json::from_slice(bytes).map_err(not_ours)?;
        if header.guid != self.guid {
            return Err(FmuError::error(format!("the serialised state is of GUID {}, this FMU is {}", header.guid, self.guid)));
        }
        serde_json::from_slice(bytes).map_err(not_ours)
    }
}
