//! The FMI 2.0 Co-Simulation state machine (FMI 2.0.4, section 4.2.4), and FMI 3.0's on the same states
//! (FMI 3.0 Co-Simulation without Event Mode: Step Mode is `stepComplete`): which function may be called in
//! which state. Every exported function is checked against [`Call::allowed_in`] before it does anything;
//! a call in the wrong state returns `fmi2Error` with a logged message and leaves the state unchanged.

use serde::{Deserialize, Serialize};

/// States of a Co-Simulation slave. `StepInProgress` and `StepCanceled` are never entered: `fmi2DoStep`
/// runs synchronously. `StepFailed` is never entered either: a failing step returns `fmi2Error`.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
pub enum Mode {
    /// After `fmi2Instantiate` or `fmi2Reset`.
    Instantiated,
    /// Between `fmi2EnterInitializationMode` and `fmi2ExitInitializationMode`.
    InitializationMode,
    /// Ready for `fmi2DoStep`.
    StepComplete,
    /// After `fmi2Terminate`.
    Terminated,
    /// After a call returned `fmi2Error`; `fmi2Reset` or `fmi2SetFMUstate` leave it.
    Error,
    /// After `fmi2Fatal`; only `fmi2FreeInstance` is allowed.
    Fatal,
}

impl Mode {
    /// Its bit in a set of states (a [`Call`]'s).
    #[inline]
    pub const fn bit(self) -> u8 {
        1 << self as u8
    }

    /// Its name in the figure of FMI 3.0 (`fmi3`: Step Mode for stepComplete) or of FMI 2.0.
    pub fn name_in(self, fmi3: bool) -> &'static str {
        match self {
            Mode::StepComplete if fmi3 => "stepMode",
            Mode::Instantiated => "instantiated",
            Mode::InitializationMode => "initializationMode",
            Mode::StepComplete => "stepComplete",
            Mode::Terminated => "terminated",
            Mode::Error => "error",
            Mode::Fatal => "fatal",
        }
    }
}

/// One exported function that takes an instance: its C name (as the standard spells it) and the states in
/// which the standard allows it. Each row of [`crate::export_fmi2!`]'s and [`crate::export_fmi3!`]'s tables
/// makes its own (its name and its states are on the row), so that a function's signature, body and
/// states are written in one place.
///
/// A reference to its [`Function`]: one word, so that every guarded call passes it in a register (the
/// function's name and states by value cost the guard about 20 instructions a call more, measured with
/// callgrind on `controller_step/floor/direct-fmi2GetReal-0`).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Call(&'static Function);

/// What a [`Call`] refers to: an exported function's name and the states in which it is allowed.
#[derive(Debug, PartialEq, Eq)]
pub struct Function {
    name: &'static str,
    allowed: &'static [Mode],
    /// `allowed` as a bit set ([`Mode::bit`]), so that the check every call makes is one AND instead of a
    /// search through a slice.
    mask: u8,
}

impl Function {
    /// The function `name`, allowed in the states `allowed`.
    pub const fn new(name: &'static str, allowed: &'static [Mode]) -> Function {
        let mut mask = 0;
        let mut i = 0;
        while i < allowed.len() {
            mask |= allowed[i].bit();
            i += 1;
        }
        Function { name, allowed, mask }
    }
}

impl Call {
    /// The call of `function` (in the tables: a constant's, which lives as long as the program).
    pub const fn of(function: &'static Function) -> Call {
        Call(function)
    }

    /// The C function's name.
    pub const fn name(self) -> &'static str {
        self.0.name
    }

    /// The states in which the standard allows this call.
    pub const fn allowed_in(self) -> &'static [Mode] {
        self.0.allowed
    }

    /// Whether it is a function of FMI 3.0 (`fmi3*`; the others are FMI 2.0's).
    pub const fn is_fmi3(self) -> bool {
        let name = self.0.name.as_bytes();
        name.len() > 3 && name[3] == b'3'
    }

    /// `fmi2` or `fmi3`, whichever is in the call's standard (its arguments' names, its other functions).
    #[inline]
    pub fn in_standard<T>(self, fmi2: T, fmi3: T) -> T {
        if self.is_fmi3() {
            fmi3
        } else {
            fmi2
        }
    }

    /// Whether the call is allowed in `mode` (every guarded call asks this).
    #[inline]
    pub const fn is_allowed(self, mode: Mode) -> bool {
        self.0.mask & mode.bit() != 0
    }
}

// The sets of states the tables' rows name. FMI 3.0 Co-Simulation without Event Mode
// (`hasEventMode="false"`): Step Mode is stepComplete, the other states are the same. What this FMU does
// not provide (configuration mode: no structural parameters; event mode, clocks, derivatives, Model
// Exchange, Scheduled Execution) is allowed in every state (ANY), so that the call is refused with its
// reason rather than as an illegal sequence (as fmi2GetDirectionalDerivative).
use Mode::*;
/// Everything but `Fatal` (and the never-entered step states).
pub const ANY: &[Mode] = &[Instantiated, InitializationMode, StepComplete, Terminated, Error];
/// Every state: only `fmi2FreeInstance` is allowed in `Fatal`.
pub const ALWAYS: &[Mode] = &[Instantiated, InitializationMode, StepComplete, Terminated, Error, Fatal];
/// The getters.
pub const READ: &[Mode] = &[InitializationMode, StepComplete, Terminated, Error];
/// The setters.
pub const WRITE: &[Mode] = &[Instantiated, InitializationMode, StepComplete];
/// `fmi2SetupExperiment`, entering initialization.
pub const INSTANTIATED: &[Mode] = &[Instantiated];
/// Leaving initialization.
pub const INITIALIZATION: &[Mode] = &[InitializationMode];
/// A step, terminating.
pub const STEP: &[Mode] = &[StepComplete];
/// The FMI 2.0 status functions.
pub const STATUS: &[Mode] = &[StepComplete, Terminated];
/// `fmi2GetRealOutputDerivatives`.
pub const AFTER_STEP: &[Mode] = &[StepComplete, Terminated, Error];
/// Only in stepInProgress, which this FMU never enters (`fmi2CancelStep`).
pub const NEVER: &[Mode] = &[];

#[cfg(test)]
mod tests {
    use super::*;

    const MODES: [Mode; 6] =
        [Mode::Instantiated, Mode::InitializationMode, Mode::StepComplete, Mode::Terminated, Mode::Error, Mode::Fatal];

    /// The bit set says what the list says, for every set of states in every state; the standard is read
    /// from the name.
    #[test]
    fn the_bit_set_is_the_list() {
        for allowed in [ANY, ALWAYS, READ, WRITE, INSTANTIATED, INITIALIZATION, STEP, STATUS, AFTER_STEP, NEVER] {
            let call = Call::of(Box::leak(Box::new(Function::new("fmi2DoStep", allowed))));
            for mode in MODES {
                assert_eq!(call.is_allowed(mode), allowed.contains(&mode), "{allowed:?} in {mode:?}");
            }
        }
        const STEPS: [Call; 2] =
            [Call::of(&Function::new("fmi2DoStep", STEP)), Call::of(&Function::new("fmi3DoStep", STEP))];
        assert!(!STEPS[0].is_fmi3() && STEPS[1].is_fmi3());
    }
}
