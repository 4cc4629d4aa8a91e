//! The FMI 2.0 Co-Simulation state machine (FMI 2.0.4, section 4.2.4): which function may be called in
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
    /// Its bit in a set of states ([`Call::allowed_mask`]).
    #[inline]
    pub const fn bit(self) -> u8 {
        1 << self as u8
    }

    /// Its name in the standard's figure.
    pub fn name(self) -> &'static str {
        match self {
            Mode::Instantiated => "instantiated",
            Mode::InitializationMode => "initializationMode",
            Mode::StepComplete => "stepComplete",
            Mode::Terminated => "terminated",
            Mode::Error => "error",
            Mode::Fatal => "fatal",
        }
    }
}

/// Every function of the FMI 2.0 CS API that takes an instance.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
#[allow(missing_docs)]
pub enum Call {
    SetDebugLogging,
    FreeInstance,
    SetupExperiment,
    EnterInitializationMode,
    ExitInitializationMode,
    Terminate,
    Reset,
    GetReal,
    GetInteger,
    GetBoolean,
    GetString,
    SetReal,
    SetInteger,
    SetBoolean,
    SetString,
    GetFmuState,
    SetFmuState,
    FreeFmuState,
    SerializedFmuStateSize,
    SerializeFmuState,
    DeSerializeFmuState,
    GetDirectionalDerivative,
    SetRealInputDerivatives,
    GetRealOutputDerivatives,
    DoStep,
    CancelStep,
    GetStatus,
    GetRealStatus,
    GetIntegerStatus,
    GetBooleanStatus,
    GetStringStatus,
}

impl Call {
    /// Every call, in declaration order.
    pub const ALL: [Call; 31] = {
        use Call::*;
        [
            SetDebugLogging, FreeInstance, SetupExperiment, EnterInitializationMode, ExitInitializationMode, Terminate,
            Reset, GetReal, GetInteger, GetBoolean, GetString, SetReal, SetInteger, SetBoolean, SetString, GetFmuState,
            SetFmuState, FreeFmuState, SerializedFmuStateSize, SerializeFmuState, DeSerializeFmuState,
            GetDirectionalDerivative, SetRealInputDerivatives, GetRealOutputDerivatives, DoStep, CancelStep, GetStatus,
            GetRealStatus, GetIntegerStatus, GetBooleanStatus, GetStringStatus,
        ]
    };

    /// The C function's name.
    pub fn name(self) -> &'static str {
        match self {
            Call::SetDebugLogging => "fmi2SetDebugLogging",
            Call::FreeInstance => "fmi2FreeInstance",
            Call::SetupExperiment => "fmi2SetupExperiment",
            Call::EnterInitializationMode => "fmi2EnterInitializationMode",
            Call::ExitInitializationMode => "fmi2ExitInitializationMode",
            Call::Terminate => "fmi2Terminate",
            Call::Reset => "fmi2Reset",
            Call::GetReal => "fmi2GetReal",
            Call::GetInteger => "fmi2GetInteger",
            Call::GetBoolean => "fmi2GetBoolean",
            Call::GetString => "fmi2GetString",
            Call::SetReal => "fmi2SetReal",
            Call::SetInteger => "fmi2SetInteger",
            Call::SetBoolean => "fmi2SetBoolean",
            Call::SetString => "fmi2SetString",
            Call::GetFmuState => "fmi2GetFMUstate",
            Call::SetFmuState => "fmi2SetFMUstate",
            Call::FreeFmuState => "fmi2FreeFMUstate",
            Call::SerializedFmuStateSize => "fmi2SerializedFMUstateSize",
            Call::SerializeFmuState => "fmi2SerializeFMUstate",
            Call::DeSerializeFmuState => "fmi2DeSerializeFMUstate",
            Call::GetDirectionalDerivative => "fmi2GetDirectionalDerivative",
            Call::SetRealInputDerivatives => "fmi2SetRealInputDerivatives",
            Call::GetRealOutputDerivatives => "fmi2GetRealOutputDerivatives",
            Call::DoStep => "fmi2DoStep",
            Call::CancelStep => "fmi2CancelStep",
            Call::GetStatus => "fmi2GetStatus",
            Call::GetRealStatus => "fmi2GetRealStatus",
            Call::GetIntegerStatus => "fmi2GetIntegerStatus",
            Call::GetBooleanStatus => "fmi2GetBooleanStatus",
            Call::GetStringStatus => "fmi2GetStringStatus",
        }
    }

    /// The states in which the standard allows this call.
    pub const fn allowed_in(self) -> &'static [Mode] {
        use Mode::*;
        // Everything but `Fatal` (and the never-entered step states).
        const ANY: &[Mode] = &[Instantiated, InitializationMode, StepComplete, Terminated, Error];
        const READ: &[Mode] = &[InitializationMode, StepComplete, Terminated, Error];
        match self {
            Call::SetDebugLogging | Call::Reset => ANY,
            Call::FreeInstance => &[Instantiated, InitializationMode, StepComplete, Terminated, Error, Fatal],
            Call::GetFmuState | Call::SetFmuState | Call::FreeFmuState => ANY,
            Call::SerializedFmuStateSize | Call::SerializeFmuState | Call::DeSerializeFmuState => ANY,
            Call::SetupExperiment | Call::EnterInitializationMode => &[Instantiated],
            Call::ExitInitializationMode => &[InitializationMode],
            Call::Terminate => &[StepComplete],
            Call::GetReal | Call::GetInteger | Call::GetBoolean | Call::GetString => READ,
            Call::GetDirectionalDerivative => READ,
            Call::SetReal | Call::SetInteger | Call::SetBoolean | Call::SetString => &[Instantiated, InitializationMode, StepComplete],
            Call::SetRealInputDerivatives => &[Instantiated, InitializationMode, StepComplete],
            Call::GetRealOutputDerivatives => &[StepComplete, Terminated, Error],
            Call::DoStep => &[StepComplete],
            // Only in stepInProgress, which this FMU never enters.
            Call::CancelStep => &[],
            Call::GetStatus | Call::GetRealStatus | Call::GetIntegerStatus | Call::GetBooleanStatus | Call::GetStringStatus => {
                &[StepComplete, Terminated]
            }
        }
    }

    /// The states of [`Call::allowed_in`] as a bit set ([`Mode::bit`]), so that the check every call makes
    /// is one AND instead of a search through a slice.
    pub const fn allowed_mask(self) -> u8 {
        let modes = self.allowed_in();
        let mut mask = 0;
        let mut i = 0;
        while i < modes.len() {
            mask |= modes[i].bit();
            i += 1;
        }
        mask
    }

    /// Whether the call is allowed in `mode`: a bit of a table built at compile time from
    /// [`Call::allowed_in`] (every guarded call asks this).
    #[inline]
    pub fn is_allowed(self, mode: Mode) -> bool {
        const MASKS: [u8; Call::ALL.len()] = {
            let mut masks = [0; Call::ALL.len()];
            let mut i = 0;
            while i < Call::ALL.len() {
                masks[Call::ALL[i] as usize] = Call::ALL[i].allowed_mask();
                i += 1;
            }
            masks
        };
        MASKS[self as usize] & mode.bit() != 0
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    const MODES: [Mode; 6] = [Mode::Instantiated, Mode::InitializationMode, Mode::StepComplete, Mode::Terminated, Mode::Error, Mode::Fatal];

    /// The bit table says what the lists say, for every call in every state (and `ALL` is complete and in
    /// order, so that the table is indexed right).
    #[test]
    fn the_bit_table_is_the_lists() {
        for (i, call) in Call::ALL.iter().enumerate() {
            assert_eq!(*call as usize, i, "{call:?} out of order in Call::ALL");
            for mode in MODES {
                assert_eq!(call.is_allowed(mode), call.allowed_in().contains(&mode), "{call:?} in {mode:?}");
            }
        }
        // The last variant is the last of ALL: nothing was left out.
        assert_eq!(Call::GetStringStatus as usize, Call::ALL.len() - 1);
        assert!(Call::DoStep.is_allowed(Mode::StepComplete) && !Call::DoStep.is_allowed(Mode::Error));
    }
}
