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
use std::path::{Path, PathBuf};
use std::sync::Arc;

use serde::{Deserialize, Serialize};

use crate::ffi::types::Fmi2Status;
use crate::logging::{c_string, Category, Logger};
use crate::model::Model;
use crate::state_machine::{Call, Mode};
use crate::variables::{Access, Causality, Setter, Variability, Variable};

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

/// Finds the setter of type `T` in an [`Access`], if it is of that type.
type SetterOf<M, T> = for<'a> fn(&'a Access<M>) -> Option<&'a Option<Setter<M, T>>>;

/// What every instance method returns.
pub type CallResult<T = ()> = Result<T, FmuError>;

/// Everything `fmi2GetFMUstate` saves: the model's state (parameters, inputs, outputs, learned state)
/// and the instance's time and mode. It is also what `fmi2SerializeFMUstate` writes, as JSON.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Snapshot<S> {
    /// The GUID of the FMU it was taken from (checked on restore).
    pub guid: String,
    /// State-machine state at the time.
    pub mode: Mode,
    /// From `fmi2SetupExperiment`.
    pub start_time: f64,
    /// The model's own state ([`Model::save`]).
    pub model: S,
}

/// An instance of model `M`.
pub struct Instance<M: Model> {
    guid: String,
    logger: Logger,
    mode: Mode,
    start_time: f64,
    model: M,
    /// The model's variable table (fixed for the instance's life).
    table: Arc<[Variable<M>]>,
    /// Where the model was instantiated from (for `fmi2Reset`).
    resources: Option<PathBuf>,
    /// Keeps the strings of the last `fmi2GetString` alive, as the standard requires.
    strings: Vec<CString>,
}

/// Time tolerance of a communication point, in units of the model's time quantum: a master that adds
/// `h` up step by step drifts by ~n·ulp(t) (5e-10 s after 50 000 steps), far below this.
pub const TIME_TOLERANCE: f64 = 1e-6;

impl<M: Model> Instance<M> {
    /// A new instance of `model` (as [`Model::instantiate`] built it from `resources`) in the
    /// `instantiated` state.
    pub fn new(guid: &str, logger: Logger, resources: Option<&Path>, model: M) -> Self {
        let table = model.variables();
        Instance {
            guid: guid.to_string(),
            logger,
            mode: Mode::Instantiated,
            start_time: 0.0,
            model,
            table,
            resources: resources.map(Path::to_path_buf),
            strings: Vec::new(),
        }
    }

    /// The GUID it was instantiated with.
    pub fn guid(&self) -> &str {
        &self.guid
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
        self.model = M::instantiate(self.resources.as_deref()).map_err(|e| FmuError::error(e.0))?;
        self.table = self.model.variables();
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
        for w in self.model.take_warnings() {
            self.logger.log(Fmi2Status::Warning, Category::Warning, &format!("t = {} s: {w}", self.time()));
        }
        result.map_err(|e| FmuError::error(format!("at t = {t} s: {}", e.0)))
    }

    fn variable(&self, vr: u32) -> CallResult<&Variable<M>> {
        self.table.iter().find(|v| v.vr == vr).ok_or_else(|| {
            FmuError::error(format!("unknown value reference {vr} (not in the modelDescription.xml of {})", self.model.info().identifier))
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

    /// Write `values` to `vrs` with the setter `pick` finds in each variable: every variable is checked
    /// (type, settable now, `check` on the value) before any is written, then the model hears of it.
    fn set_values<T: Copy>(
        &mut self,
        vrs: &[u32],
        values: &[T],
        type_name: &str,
        pick: SetterOf<M, T>,
        check: impl Fn(&Variable<M>, T) -> CallResult,
    ) -> CallResult {
        let table = Arc::clone(&self.table);
        let mut setters = Vec::with_capacity(vrs.len());
        for (vr, value) in vrs.iter().zip(values) {
            let v = self.variable(*vr)?;
            let Some(set) = pick(&v.access) else { return Err(Self::wrong_type(v, type_name)) };
            self.check_settable(v)?;
            check(v, *value)?;
            debug_assert!(set.is_some(), "check_table: settable variables have setters");
            let index = table.iter().position(|w| w.vr == *vr).expect("found above");
            setters.push((index, *value));
        }
        for (index, value) in setters {
            if let Some(set) = pick(&table[index].access).and_then(Option::as_ref) {
                set(&mut self.model, value);
            }
        }
        if !vrs.is_empty() {
            self.model.inputs_changed();
        }
        Ok(())
    }

    /// `fmi2SetReal`: every value must be finite; all are checked before any is written.
    pub fn set_real(&mut self, vrs: &[u32], values: &[f64]) -> CallResult {
        fn pick<M>(a: &Access<M>) -> Option<&Option<Setter<M, f64>>> {
            match a {
                Access::Real { set, .. } => Some(set),
                _ => None,
            }
        }
        self.set_values(vrs, values, "Real", pick::<M>, |v, value: f64| {
            if value.is_finite() {
                Ok(())
            } else {
                Err(FmuError::error(format!("`{}` = {value} rejected: values must be finite", v.name)))
            }
        })
    }

    /// `fmi2SetInteger` (Integers and Enumerations; ranges are checked at initialization).
    pub fn set_integer(&mut self, vrs: &[u32], values: &[i32]) -> CallResult {
        fn pick<M>(a: &Access<M>) -> Option<&Option<Setter<M, i32>>> {
            match a {
                Access::Integer { set, .. } | Access::Enumeration { set, .. } => Some(set),
                _ => None,
            }
        }
        self.set_values(vrs, values, "Integer", pick::<M>, |_, _| Ok(()))
    }

    /// `fmi2SetBoolean`.
    pub fn set_boolean(&mut self, vrs: &[u32], values: &[bool]) -> CallResult {
        fn pick<M>(a: &Access<M>) -> Option<&Option<Setter<M, bool>>> {
            match a {
                Access::Boolean { set, .. } => Some(set),
                _ => None,
            }
        }
        self.set_values(vrs, values, "Boolean", pick::<M>, |_, _| Ok(()))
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
    pub fn snapshot(&self) -> Snapshot<M::State> {
        Snapshot { guid: self.guid.clone(), mode: self.mode, start_time: self.start_time, model: self.model.save() }
    }

    /// `fmi2SetFMUstate`: back to a snapshot of this FMU (the mode included). The model checks its part
    /// before anything changes.
    pub fn restore(&mut self, snapshot: &Snapshot<M::State>) -> CallResult {
        if snapshot.guid != self.guid {
            return Err(FmuError::error(format!("the FMU state is of GUID {}, this FMU is {}", snapshot.guid, self.guid)));
        }
        if snapshot.mode == Mode::Fatal {
            return Err(FmuError::error("the FMU state was taken in the fatal state"));
        }
        if !snapshot.start_time.is_finite() {
            return Err(FmuError::error(format!("the FMU state has start time {}", snapshot.start_time)));
        }
        self.model.restore(&snapshot.model).map_err(|e| FmuError::error(format!("the FMU state is refused: {}", e.0)))?;
        self.mode = snapshot.mode;
        self.start_time = snapshot.start_time;
        self.log(Fmi2Status::Ok, Category::Events, &format!("FMU state restored: t = {} s, state {}", self.time(), self.mode.name()));
        Ok(())
    }

    /// `fmi2SerializeFMUstate`: the snapshot as JSON (exact: floats round-trip).
    pub fn serialize(snapshot: &Snapshot<M::State>) -> CallResult<Vec<u8>> {
        serde_json::to_vec(snapshot).map_err(|e| FmuError::error(format!("cannot serialise the FMU state: {e}")))
    }

    /// `fmi2DeSerializeFMUstate`: parse bytes written by [`Instance::serialize`] for this FMU.
    pub fn deserialize(&self, bytes: &[u8]) -> CallResult<Snapshot<M::State>> {
        let id = self.model.info().identifier;
        let not_ours =
            |e: serde_json::Error| FmuError::error(format!("the {} bytes are not a serialised state of {id}: {e}", bytes.len()));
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
