//! One FMU instance: the shared state machine, the logger, and get/set through the variable table, around
//! a [`Model`] (its FMU state, saved, restored and serialised, is [`crate::state`]'s). Everything here is safe Rust; [`crate::ffi`] converts the C arguments and calls it.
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

use crate::clock::{same_time, Clock, Target, Timing, MAX_GRID_STEPS};
use crate::ffi::types::Fmi2Status;
use crate::logging::{c_string, Category, Logger};
use crate::lookup::{BaseType, Lookup};
use crate::model::{Model, Tick};
use crate::state_machine::{Call, Mode};
use crate::variables::{Access, Causality, Variability, Variable};

/// A failed call: the status to return and the message for the host ([`Failure`], boxed). One pointer, so
/// that a [`CallResult`] comes back in registers: a result of the unboxed 40 bytes was written to memory by
/// every callee and read back by its caller at each of the hot calls' steps (state machine, get/set,
/// step). Measured side by side (`cargo bench -p fosmc-fmu --bench controller_step`, boxed, unboxed, boxed
/// again): a controller sample through the glue (`direct/ismc`) 114.7-116.3 ns boxed against 142.7-161.7 ns
/// unboxed, the guard alone (`floor/direct-fmi2GetReal-0`) 6.3-7.2 ns against 7.4-10.5 ns.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[error("{}: {}", .0.status.name(), .0.message)]
pub struct FmuError(Box<Failure>);

/// What an [`FmuError`] says (its fields are read through it).
#[derive(Debug, Clone, PartialEq)]
pub struct Failure {
    /// `fmi2Error`, `fmi2Discard` or `fmi2Fatal`.
    pub status: Fmi2Status,
    /// Why (logged under `logStatusError`, or `logStatusWarning` for a discard).
    pub message: String,
    /// Refused before doing anything: the state does not change.
    pub refused: bool,
}

impl std::ops::Deref for FmuError {
    type Target = Failure;
    fn deref(&self) -> &Failure {
        &self.0
    }
}

impl FmuError {
    #[cold]
    fn new(status: Fmi2Status, message: String, refused: bool) -> Self {
        FmuError(Box::new(Failure { status, message, refused }))
    }

    /// `fmi2Error`; the instance enters the error state.
    pub fn error(message: impl Into<String>) -> Self {
        Self::new(Fmi2Status::Error, message.into(), false)
    }

    /// `fmi2Error` for a call that was refused outright (wrong state, unsupported function).
    pub fn refused(message: impl Into<String>) -> Self {
        Self::new(Fmi2Status::Error, message.into(), true)
    }

    /// `fmi2Discard`: the information asked for is not available (status queries).
    pub fn discard(message: impl Into<String>) -> Self {
        Self::new(Fmi2Status::Discard, message.into(), true)
    }
}

/// Notes on how the master steps, each logged once per instance.
#[derive(Debug, Clone, Copy, Default)]
struct Notes {
    /// A sample was taken after its grid point (a master step that is no divisor of the sample time).
    late: bool,
    /// A step spanned several samples (a master step longer than the sample time).
    undersampled: bool,
}

/// What every instance method returns.
pub type CallResult<T = ()> = Result<T, FmuError>;

/// An instance of model `M`.
pub struct Instance<M: Model> {
    pub(crate) guid: String,
    pub(crate) logger: Logger,
    pub(crate) mode: Mode,
    pub(crate) start_time: f64,
    /// `stopTime` when the host defined it: stepping past it is an error (FMI 2.0, `fmi2SetupExperiment`).
    pub(crate) stop_time: Option<f64>,
    /// The FMU's own time on the model's grid (from `t_start`; see [`crate::clock`]).
    pub(crate) clock: Clock,
    /// The model's timing, read when initialization ended (None before).
    pub(crate) timing: Option<Timing>,
    /// Which notes on the master's steps were logged (each once per instance).
    notes: Notes,
    pub(crate) model: M,
    /// The model's variable table (fixed for the instance's life).
    table: Arc<[Variable<M>]>,
    /// Position, type and settability of every value reference, for the check every get and set makes.
    lookup: Lookup<M>,
    /// Where the model was instantiated from (for `fmi2Reset`).
    resources: Option<PathBuf>,
    /// Keeps the strings of the last `fmi2GetString` alive, as the standard requires.
    strings: Vec<CString>,
}

/// The error of a non-finite value set into `v` (the only values [`BaseType::IS_VALID`] refuses).
#[cold]
fn not_finite<M>(v: &Variable<M>, value: impl std::fmt::Display) -> FmuError {
    FmuError::error(format!("`{}` = {value} rejected: values must be finite", v.name))
}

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
            stop_time: None,
            clock: Clock::at(0.0),
            timing: None,
            notes: Notes::default(),
            model,
            lookup: Lookup::new(&table),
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

    /// Log a call (category `logCalls`), formatting only when that category is on.
    pub fn log_call(&self, describe: impl FnOnce() -> String) {
        if self.logger.is_enabled(Category::Calls) {
            self.logger.log(Fmi2Status::Ok, Category::Calls, &describe());
        }
    }

    /// The state machine: is `call` allowed now?
    #[inline]
    pub fn check(&self, call: Call) -> CallResult {
        if call.is_allowed(self.mode) {
            Ok(())
        } else {
            Err(self.illegal(call))
        }
    }

    /// The error of a call the state machine refuses.
    #[cold]
    fn illegal(&self, call: Call) -> FmuError {
        let fmi3 = call.is_fmi3();
        let allowed: Vec<_> = call.allowed_in().iter().map(|m| m.name_in(fmi3)).collect();
        FmuError::refused(format!(
            "{}: illegal call sequence: not allowed in state {} (allowed in: {})",
            call.name(),
            self.mode.name_in(fmi3),
            if allowed.is_empty() {
                "none: this FMU never enters stepInProgress".to_string()
            } else {
                allowed.join(", ")
            }
        ))
    }

    /// Turn the outcome of `call` into its status: log the error and move to the error state (or fatal).
    #[inline]
    pub fn finish(&mut self, call: Call, result: CallResult<Fmi2Status>) -> Fmi2Status {
        match result {
            Ok(status) => status,
            Err(e) => self.fail(call, e),
        }
    }

    /// [`Instance::finish`] of an error (out of line).
    #[cold]
    fn fail(&mut self, call: Call, e: FmuError) -> Fmi2Status {
        let e = *e.0;
        let message =
            if e.message.starts_with(call.name()) { e.message } else { format!("{}: {}", call.name(), e.message) };
        let category = if e.status >= Fmi2Status::Error { Category::Error } else { Category::Warning };
        self.logger.log(e.status, category, &message);
        if e.status == Fmi2Status::Fatal {
            self.mode = Mode::Fatal;
        } else if e.status == Fmi2Status::Error && !e.refused {
            self.mode = Mode::Error;
        }
        e.status
    }

    /// A panic inside a call: log it and enter the fatal state.
    pub fn fatal(&mut self, call: Call, what: &str) -> Fmi2Status {
        self.mode = Mode::Fatal;
        let message = format!("{}: internal error (panic): {what}", call.name());
        self.logger.log(Fmi2Status::Fatal, Category::Error, &message);
        Fmi2Status::Fatal
    }

    /// `fmi2SetDebugLogging`.
    pub fn set_debug_logging(&mut self, logging_on: bool, categories: &[String]) -> CallResult {
        self.logger.set_debug_logging(logging_on, categories).map_err(|e| FmuError::error(e.to_string()))
    }

    /// `fmi2SetupExperiment`: remember the start time and, when defined, the stop time (the tolerance is
    /// not used by a fixed-step FMU).
    pub fn setup_experiment(&mut self, start_time: f64, stop_time: Option<f64>) -> CallResult {
        if !start_time.is_finite() {
            return Err(FmuError::error(format!("startTime = {start_time} is not finite")));
        }
        if let Some(stop) = stop_time {
            if !(stop.is_finite() && stop >= start_time) {
                return Err(FmuError::error(format!(
                    "stopTime = {stop} must be a finite time >= startTime = {start_time}"
                )));
            }
        }
        self.start_time = start_time;
        self.stop_time = stop_time;
        self.clock = Clock::at(start_time);
        Ok(())
    }

    /// `fmi2EnterInitializationMode`.
    pub fn enter_initialization_mode(&mut self) -> CallResult {
        self.mode = Mode::InitializationMode;
        Ok(())
    }

    /// `fmi2ExitInitializationMode`: check every parameter and build the library object.
    pub fn exit_initialization_mode(&mut self) -> CallResult {
        self.model.initialize().map_err(|e| FmuError::error(e.to_string()))?;
        let timing = self.model.timing();
        let dt = timing.grid_step();
        if !(dt.is_finite() && dt > 0.0) {
            return Err(FmuError::error(format!("the model's grid step is {dt} s: expected a finite step > 0")));
        }
        self.timing = Some(timing);
        self.clock = Clock::at(self.start_time);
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
        let model =
            M::instantiate(self.resources.as_deref()).map_err(|e| FmuError::error(e.worded(self.logger.is_fmi3())))?;
        let fresh = Instance::new(&self.guid, self.logger.clone(), self.resources.as_deref(), model);
        // The host's logger (its debug switches, its queue) and the strings last handed out stay.
        let old = std::mem::replace(self, fresh);
        (self.logger, self.strings) = (old.logger, old.strings);
        Ok(())
    }

    /// The current time: on the model's grid, counted from the start time (the start time before
    /// initialization).
    pub fn time(&self) -> f64 {
        match self.timing {
            Some(timing) => self.clock.now(timing.grid_step()),
            None => self.start_time,
        }
    }

    /// Whether a sample of a sampled model is due at the current communication point (its outputs then
    /// follow the inputs set here); always so in initialization mode, never for a continuous model.
    #[inline]
    fn sample_due(&self) -> bool {
        match self.timing {
            Some(Timing::Sampled { .. }) => self.clock.samples <= self.clock.k,
            Some(Timing::Continuous { .. }) => false,
            None => true,
        }
    }

    /// `fmi2DoStep(t, h)`: check the communication point and the step, then advance the model over
    /// `[t, t + h]` on its own grid ([`crate::clock`]).
    #[inline(always)]
    pub fn do_step(&mut self, t: f64, h: f64) -> CallResult {
        if !(h.is_finite() && h > 0.0) {
            return Err(FmuError::error(format!("communicationStepSize h = {h} s must be a finite number > 0")));
        }
        let Some(timing) = self.timing else {
            return Err(FmuError::error("the model was not initialized"));
        };
        let dt = timing.grid_step();
        let grid_steps = h / dt;
        if grid_steps > MAX_GRID_STEPS {
            return Err(FmuError::error(format!(
                "communicationStepSize h = {h} s spans {grid_steps:e} steps of {dt} s: at most {MAX_GRID_STEPS:e} per {}",
                if self.logger.is_fmi3() { "fmi3DoStep" } else { "fmi2DoStep" }
            )));
        }
        let to = self.clock.plan(t, h, dt).map_err(|e| FmuError::error(e.to_string()))?;
        if let Some(stop) = self.stop_time {
            let end = self.clock.time_at(to, dt);
            if end > stop && !same_time(end, stop, dt) {
                return Err(FmuError::error(format!(
                    "a step of h = {h} s from t = {t} s goes past stopTime = {stop} s ({})",
                    if self.logger.is_fmi3() { "fmi3EnterInitializationMode" } else { "fmi2SetupExperiment" }
                )));
            }
        }
        self.clock.master_end = t + h;
        let mut events = Vec::new();
        let result = match timing {
            Timing::Continuous { .. } => self.integrate(to, dt, &mut events),
            Timing::Sampled { .. } => self.sample_until(to, h, dt, &mut events),
        };
        let result = result.and(self.model.end_step());
        for e in &events {
            self.logger.log(Fmi2Status::Ok, Category::Events, e);
        }
        for w in self.model.take_warnings() {
            self.logger.log(Fmi2Status::Warning, Category::Warning, &format!("t = {} s: {w}", self.time()));
        }
        result.map_err(|e| FmuError::error(format!("at t = {t} s: {e}")))
    }

    /// A continuous model over the spans to `to`, then the clock at `to` (after a failed span the instance
    /// is in the error state, whose way out, a reset or a restore, sets the clock anew).
    #[inline(always)]
    fn integrate(&mut self, to: Target, dt: f64, events: &mut Vec<String>) -> Result<(), crate::ModelError> {
        for span in self.clock.spans(to, dt) {
            let start = events.len();
            self.model.step(Tick::Span(span), events)?;
            Self::stamp(events, start, self.clock.grid_time(span.k, dt) + span.from + span.h);
        }
        self.clock.advance(to, 0);
        Ok(())
    }

    /// A sampled model: the samples a step to `to` runs, then the clock at `to`.
    #[inline(always)]
    fn sample_until(&mut self, to: Target, h: f64, dt: f64, events: &mut Vec<String>) -> Result<(), crate::ModelError> {
        let samples = self.clock.samples(to);
        if samples.due && self.clock.offset != 0.0 && !self.notes.late {
            self.notes.late = true;
            let grid = self.clock.grid_time(samples.first, dt);
            events.push(format!(
                "sample {} (grid point {grid} s) is taken at the communication point {} s: the master's step h = {h} s \
                 is no divisor of sample_time = {dt} s, so each sample is taken at the first communication point at or \
                 after its grid point",
                samples.first,
                self.clock.now(dt)
            ));
        }
        if samples.end > samples.first + u64::from(samples.due) && !self.notes.undersampled {
            self.notes.undersampled = true;
            let message = format!(
                "t = {} s: the master's step h = {h} s is longer than sample_time = {dt} s: the samples within a step \
                 run on the inputs held from its start (the loop is undersampled)",
                self.clock.now(dt)
            );
            self.logger.log(Fmi2Status::Warning, Category::Warning, &message);
        }
        for index in samples.first..samples.end {
            let start = events.len();
            self.model.step(Tick::Sample { index }, events)?;
            // Counted as each runs: a state taken after a failed sample says how many did.
            self.clock.samples = index + 1;
            Self::stamp(events, start, self.clock.grid_time(index, dt));
        }
        self.clock.advance(to, samples.end);
        Ok(())
    }

    /// Prefix the events from `start` on (those of one tick) with the time they belong to; a tick
    /// rarely has any, so the formatting stays out of line.
    #[inline(always)]
    fn stamp(events: &mut [String], start: usize, t: f64) {
        #[cold]
        fn prefix(events: &mut [String], t: f64) {
            for e in events {
                *e = format!("t = {t} s: {e}");
            }
        }
        if events.len() > start {
            prefix(&mut events[start..], t);
        }
    }

    /// The variable of value reference `vr`, or the error naming it (the slow path: messages).
    fn variable(&self, vr: u32) -> CallResult<&Variable<M>> {
        match self.lookup.get(vr) {
            Some(slot) => Ok(&self.table[slot.position as usize]),
            None => Err(FmuError::error(format!(
                "unknown value reference {vr} (not in the modelDescription.xml of {})",
                self.model.info().identifier
            ))),
        }
    }

    /// `wanted` is the FMI 2.0 name of the type asked for (or FMI 3.0's, for its types FMI 2.0 has not);
    /// both types are named in the host's standard.
    #[cold]
    fn wrong_type(&self, v: &Variable<M>, wanted: &str) -> FmuError {
        let fmi3 = self.logger.is_fmi3();
        let integer_calls = if fmi3 { "fmi3GetInt32/fmi3SetInt32" } else { "fmi2GetInteger/fmi2SetInteger" };
        FmuError::error(format!(
            "value reference {} (`{}`) is of type {}, not {}{}",
            v.vr,
            v.name,
            v.access.type_name_in(fmi3),
            crate::variables::type_word(wanted, fmi3),
            if v.access.type_name() == "Enumeration" { format!(" (use {integer_calls})") } else { String::new() }
        ))
    }

    /// Why `vr` cannot be read as a `type_name`: unknown, or of another type.
    #[cold]
    fn refuse_get(&self, vr: u32, type_name: &str) -> FmuError {
        self.variable(vr).map_or_else(|unknown| unknown, |v| self.wrong_type(v, type_name))
    }

    /// Why `v` may not be set now (FMI 2.0 section 4.2.4): parameters until initialization ends, inputs
    /// always, nothing else ever. `Ok` if it may (the slot's `settable_in` says the same, in one bit).
    #[cold]
    fn check_settable(&self, v: &Variable<M>) -> CallResult {
        match v.causality {
            Causality::Input => Ok(()),
            Causality::Parameter if matches!(self.mode, Mode::Instantiated | Mode::InitializationMode) => Ok(()),
            Causality::Parameter => {
                let fmi3 = self.logger.is_fmi3();
                Err(FmuError::error(format!(
                    "`{}` is a fixed parameter: it can only be set before {} (state is {})",
                    v.name,
                    if fmi3 { "fmi3ExitInitializationMode" } else { "fmi2ExitInitializationMode" },
                    self.mode.name_in(fmi3)
                )))
            }
            other => Err(FmuError::error(format!(
                "`{}` is {} {}{}: it cannot be set",
                v.name,
                if matches!(other, Causality::Output) { "an" } else { "a" },
                other.name(),
                if v.variability == Variability::Constant { " constant" } else { "" }
            ))),
        }
    }

    /// Why `vr` may not be set as a `T` now: unknown, of another type, or not settable in this state (the
    /// error of the first check that fails, as each set reports it).
    #[cold]
    fn refuse_set<T: BaseType>(&self, vr: u32) -> FmuError {
        let v = match self.variable(vr) {
            Ok(v) => v,
            Err(e) => return e,
        };
        if self.lookup.get(vr).is_some_and(|s| T::accessors(&s.access).is_none()) {
            return self.wrong_type(v, T::NAME);
        }
        // The slot's bits are check_settable's rules, so this is its error.
        self.check_settable(v).err().unwrap_or_else(|| FmuError::error(format!("`{}` cannot be set now", v.name)))
    }

    /// Let the model bring feedthrough outputs up to date before a read ([`Model::update_outputs`]): in
    /// initialization mode or at a communication point where a sample is due, and only for a read that
    /// asks for an output (parameters, calculated parameters and constants do not depend on the sample).
    /// A failure is refused, not an error state: the outputs of those inputs cannot be computed, every
    /// other read still works, and the step on those inputs is what fails.
    #[inline(always)]
    fn prepare_read(&mut self, vrs: &[u32]) -> CallResult {
        if matches!(self.mode, Mode::InitializationMode | Mode::StepComplete) && self.sample_due() {
            if let Err(e) = self.model.update_outputs() {
                // Looked at only on failure: the usual read pays nothing for it.
                if vrs.iter().any(|vr| self.lookup.get(*vr).is_some_and(|s| s.is_output)) {
                    return Err(FmuError::refused(e.to_string()));
                }
            }
        }
        Ok(())
    }

    /// Read `vrs` into `out` with the getter of type `T` in each variable's slot.
    #[inline(always)]
    fn get_values<T: BaseType>(&mut self, vrs: &[u32], out: &mut [T]) -> CallResult {
        self.prepare_read(vrs)?;
        for (vr, slot) in vrs.iter().zip(out.iter_mut()) {
            match self.lookup.get(*vr).and_then(|s| T::accessors(&s.access)) {
                Some((get, _)) => *slot = get(&self.model),
                None => return Err(self.refuse_get(*vr, T::NAME)),
            }
        }
        Ok(())
    }

    /// `fmi2GetReal`.
    #[inline(always)]
    pub fn get_real(&mut self, vrs: &[u32], out: &mut [f64]) -> CallResult {
        self.get_values(vrs, out)
    }

    /// `fmi2GetInteger` (Integers and Enumerations).
    #[inline]
    pub fn get_integer(&mut self, vrs: &[u32], out: &mut [i32]) -> CallResult {
        self.get_values(vrs, out)
    }

    /// `fmi2GetBoolean`.
    pub fn get_boolean(&mut self, vrs: &[u32], out: &mut [bool]) -> CallResult {
        self.get_values(vrs, out)
    }

    /// `fmi2GetString`: the strings stay valid until the next `fmi2GetString` on this instance.
    pub fn get_string(&mut self, vrs: &[u32]) -> CallResult<Vec<*const std::ffi::c_char>> {
        self.prepare_read(vrs)?;
        let mut strings = Vec::with_capacity(vrs.len());
        for vr in vrs {
            let v = self.variable(*vr)?;
            match &v.access {
                Access::String { get } => strings.push(c_string(&get(&self.model))),
                _ => return Err(self.wrong_type(v, "String")),
            }
        }
        self.strings = strings;
        Ok(self.strings.iter().map(|s| s.as_ptr()).collect())
    }

    /// Write `values` to `vrs` with the setter of type `T` in each variable's slot: every variable is
    /// checked (known, of the type, settable now, a valid value) before any is written, then the model
    /// hears of it.
    #[inline(always)]
    fn set_values<T: BaseType>(&mut self, vrs: &[u32], values: &[T]) -> CallResult {
        // Check every value first (no allocation: the second pass looks the slots up again).
        for (vr, value) in vrs.iter().zip(values) {
            match self.lookup.get(*vr) {
                Some(slot) if slot.settable_in(self.mode) && T::accessors(&slot.access).is_some() => {
                    if !(T::IS_VALID)(*value) {
                        return Err(not_finite(&self.table[slot.position as usize], *value));
                    }
                }
                _ => return Err(self.refuse_set::<T>(*vr)),
            }
        }
        // The slots and the model are separate fields, so both can be borrowed at once.
        for (vr, value) in vrs.iter().zip(values) {
            if let Some((_, Some(set))) = self.lookup.get(*vr).and_then(|s| T::accessors(&s.access)) {
                set(&mut self.model, *value);
            }
        }
        if !vrs.is_empty() {
            self.model.inputs_changed();
        }
        Ok(())
    }

    /// `fmi2SetReal`: every value must be finite; all are checked before any is written.
    #[inline(always)]
    pub fn set_real(&mut self, vrs: &[u32], values: &[f64]) -> CallResult {
        self.set_values(vrs, values)
    }

    /// `fmi2SetInteger` (Integers and Enumerations; ranges are checked at initialization).
    #[inline]
    pub fn set_integer(&mut self, vrs: &[u32], values: &[i32]) -> CallResult {
        self.set_values(vrs, values)
    }

    /// `fmi2SetBoolean`.
    pub fn set_boolean(&mut self, vrs: &[u32], values: &[bool]) -> CallResult {
        self.set_values(vrs, values)
    }

    /// The error of a get or set of `vrs` as `type_name`, a base type no variable of the table has (FMI 3.0's
    /// `Float32`, `Int8`, ...): none is Ok; else the error of the first, unknown or of another type.
    pub fn refuse_type(&self, vrs: &[u32], type_name: &str) -> CallResult {
        vrs.first().map_or(Ok(()), |vr| Err(self.refuse_get(*vr, type_name)))
    }

    /// `fmi2SetString`: no String variable is settable, so this only reports why.
    pub fn set_string(&mut self, vrs: &[u32]) -> CallResult {
        for vr in vrs {
            let v = self.variable(*vr)?;
            if !matches!(v.access, Access::String { .. }) {
                return Err(self.wrong_type(v, "String"));
            }
            self.check_settable(v)?;
        }
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::testing::{Counter, Sampler};

    fn running<M: Model>(model: M, stop_time: Option<f64>) -> Instance<M> {
        let logger = Logger::new(None, std::ptr::null_mut(), "time", false);
        let mut i = Instance::new("guid", logger, None, model);
        i.setup_experiment(0.0, stop_time).unwrap();
        i.enter_initialization_mode().unwrap();
        i.exit_initialization_mode().unwrap();
        i
    }

    fn counter(dt: f64) -> Counter {
        Counter { gain: 1.0, dt, ..Counter::default() }
    }

    /// A master that accumulates `t += 0.001` is accepted for 10⁷ steps (an absolute tolerance of
    /// 1e-6 h refused it at step 334,586), and each step is exactly one grid step; a skipped or repeated
    /// step is still refused.
    #[test]
    fn a_master_accumulating_its_time_is_accepted_for_ten_million_steps() {
        let h = 1e-3;
        let mut i = running(counter(h), None);
        let mut t = 0.0_f64;
        let mut worst = 0.0_f64;
        for n in 0..10_000_000u64 {
            if let Err(e) = i.do_step(t, h) {
                panic!("step {n} at t = {t} refused: {}", e.message);
            }
            t += h;
            worst = worst.max((t - (n + 1) as f64 * h).abs());
        }
        assert_eq!((i.model().steps, i.model().partial), (10_000_000, 0));
        assert!(worst > 1e-6 * h, "the master drifted by only {worst:e} s: the test would not test the tolerance");
        assert!(i.do_step(t + h, h).is_err(), "a skipped step must be refused");
        assert!(i.do_step(t - h, h).is_err(), "a repeated step must be refused");
        assert!(i.do_step(t, h).is_ok());
    }

    /// FMI 2.0 (`fmi2SetupExperiment`): with stopTime defined, a step past it is fmi2Error; up to it (within
    /// the time tolerance) is fine.
    #[test]
    fn stepping_past_a_defined_stop_time_is_an_error() {
        let mut i = running(counter(0.1), Some(0.3));
        let mut t = 0.0;
        for _ in 0..3 {
            i.do_step(t, 0.1).unwrap();
            t += 0.1;
        }
        let e = i.do_step(t, 0.1).unwrap_err();
        assert_eq!(e.status, Fmi2Status::Error);
        assert!(e.message.contains("stopTime = 0.3"), "{}", e.message);
        let logger = Logger::new(None, std::ptr::null_mut(), "stop", false);
        let mut j = Instance::new("guid", logger, None, Counter::default());
        assert!(j.setup_experiment(1.0, Some(0.5)).is_err(), "stopTime before startTime");
    }

    /// A step that would span more than MAX_GRID_STEPS grid steps is refused at once (a state whose step
    /// size was edited to 1e-300 made fmi2DoStep loop for ever); a zero grid step ends initialization
    /// with an error.
    #[test]
    fn a_step_of_too_many_grid_steps_is_refused() {
        let mut i = running(counter(1e-3), None);
        let e = i.do_step(0.0, 1e4).unwrap_err();
        assert!(e.message.contains("at most"), "{}", e.message);
        let mut tiny = running(counter(1e-300), None);
        assert!(tiny.do_step(0.0, 1e-3).is_err());
        let logger = Logger::new(None, std::ptr::null_mut(), "zero", false);
        let mut zero = Instance::new("guid", logger, None, counter(0.0));
        zero.enter_initialization_mode().unwrap();
        assert!(zero.exit_initialization_mode().unwrap_err().message.contains("grid step"));
        assert!(i.do_step(0.0, 1e3).is_ok(), "10^6 grid steps are allowed");
    }

    /// Any step size: a continuous model integrates exactly the time asked (its whole steps and the
    /// parts of them), a remainder step of 1e-13 s adds nothing, and the clock stays on the grid.
    #[test]
    fn a_continuous_model_integrates_whatever_step_the_master_takes() {
        let mut i = running(counter(1e-3), None);
        let mut t = 0.0;
        for h in [0.5e-3, 0.5e-3, 0.3e-3, 0.3e-3, 0.4e-3, 2e-3, 1.03e-13] {
            i.do_step(t, h).unwrap();
            t += h;
        }
        let m = i.model();
        assert!((m.integrated - 4e-3).abs() < 1e-15, "{}", m.integrated);
        assert_eq!((m.steps, i.clock.k, i.clock.offset), (4, 4, 0.0));
    }

    /// A sampled model: a sample at each grid point whatever the master's step, outputs held in
    /// between, the feedthrough asked for only where a sample is due.
    #[test]
    fn a_sampled_model_samples_at_its_grid_points_only() {
        let mut i = running(Sampler { dt: 1e-3, ..Sampler::default() }, None);
        let mut t = 0.0;
        let mut reads = Vec::new();
        for _ in 0..8 {
            i.set_real(&[100], &[t]).unwrap();
            let mut y = [0.0];
            i.get_real(&[200], &mut y).unwrap();
            reads.push(y[0]);
            i.do_step(t, 0.25e-3).unwrap();
            t += 0.25e-3;
        }
        // Samples at 0 and 1 ms, each on the input set there; read ahead only at those two points.
        assert_eq!(i.model().taken, vec![(0, 0.0), (1, 1e-3)]);
        assert_eq!(i.model().peeks, 2);
        assert_eq!(reads, vec![0.0, 0.0, 0.0, 0.0, 1e-3, 1e-3, 1e-3, 1e-3]);
        // Coarser: the samples a step spans run on the input held from its start.
        let mut j = running(Sampler { dt: 1e-3, ..Sampler::default() }, None);
        j.set_real(&[100], &[5.0]).unwrap();
        j.do_step(0.0, 3e-3).unwrap();
        assert_eq!(j.model().taken, vec![(0, 5.0), (1, 5.0), (2, 5.0)]);
        assert_eq!(j.clock.samples, 3);
    }
}
