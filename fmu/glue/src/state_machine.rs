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

/// Every function of the FMI 2.0 and FMI 3.0 CS APIs that takes an instance.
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
    // FMI 3.0 Co-Simulation: every function of `fmi3Functions.h` that takes an instance, named by the
    // standard's name without `fmi3` (the Model Exchange, Scheduled Execution, clock and event functions
    // too: they are exported, and refused with the reason).
    Fmi3SetDebugLogging,
    Fmi3EnterInitializationMode,
    Fmi3ExitInitializationMode,
    Fmi3EnterEventMode,
    Fmi3Terminate,
    Fmi3Reset,
    Fmi3GetFloat32,
    Fmi3GetFloat64,
    Fmi3GetInt8,
    Fmi3GetUInt8,
    Fmi3GetInt16,
    Fmi3GetUInt16,
    Fmi3GetInt32,
    Fmi3GetUInt32,
    Fmi3GetInt64,
    Fmi3GetUInt64,
    Fmi3GetBoolean,
    Fmi3GetString,
    Fmi3GetBinary,
    Fmi3GetClock,
    Fmi3SetFloat32,
    Fmi3SetFloat64,
    Fmi3SetInt8,
    Fmi3SetUInt8,
    Fmi3SetInt16,
    Fmi3SetUInt16,
    Fmi3SetInt32,
    Fmi3SetUInt32,
    Fmi3SetInt64,
    Fmi3SetUInt64,
    Fmi3SetBoolean,
    Fmi3SetString,
    Fmi3SetBinary,
    Fmi3SetClock,
    Fmi3GetNumberOfVariableDependencies,
    Fmi3GetVariableDependencies,
    Fmi3GetFmuState,
    Fmi3SetFmuState,
    Fmi3FreeFmuState,
    Fmi3SerializedFmuStateSize,
    Fmi3SerializeFmuState,
    Fmi3DeserializeFmuState,
    Fmi3GetDirectionalDerivative,
    Fmi3GetAdjointDerivative,
    Fmi3EnterConfigurationMode,
    Fmi3ExitConfigurationMode,
    Fmi3GetIntervalDecimal,
    Fmi3GetIntervalFraction,
    Fmi3GetShiftDecimal,
    Fmi3GetShiftFraction,
    Fmi3SetIntervalDecimal,
    Fmi3SetIntervalFraction,
    Fmi3SetShiftDecimal,
    Fmi3SetShiftFraction,
    Fmi3EvaluateDiscreteStates,
    Fmi3UpdateDiscreteStates,
    Fmi3EnterContinuousTimeMode,
    Fmi3CompletedIntegratorStep,
    Fmi3SetTime,
    Fmi3SetContinuousStates,
    Fmi3GetContinuousStateDerivatives,
    Fmi3GetEventIndicators,
    Fmi3GetContinuousStates,
    Fmi3GetNominalsOfContinuousStates,
    Fmi3GetNumberOfEventIndicators,
    Fmi3GetNumberOfContinuousStates,
    Fmi3EnterStepMode,
    Fmi3GetOutputDerivatives,
    Fmi3DoStep,
    Fmi3ActivateModelPartition,
    Fmi3FreeInstance,
}

impl Call {
    /// Every call, in declaration order.
    pub const ALL: [Call; 102] = {
        use Call::*;
        [
            SetDebugLogging, FreeInstance, SetupExperiment, EnterInitializationMode, ExitInitializationMode, Terminate,
            Reset, GetReal, GetInteger, GetBoolean, GetString, SetReal, SetInteger, SetBoolean, SetString, GetFmuState,
            SetFmuState, FreeFmuState, SerializedFmuStateSize, SerializeFmuState, DeSerializeFmuState,
            GetDirectionalDerivative, SetRealInputDerivatives, GetRealOutputDerivatives, DoStep, CancelStep, GetStatus,
            GetRealStatus, GetIntegerStatus, GetBooleanStatus, GetStringStatus,
            Fmi3SetDebugLogging, Fmi3EnterInitializationMode, Fmi3ExitInitializationMode, Fmi3EnterEventMode,
            Fmi3Terminate, Fmi3Reset, Fmi3GetFloat32, Fmi3GetFloat64, Fmi3GetInt8, Fmi3GetUInt8, Fmi3GetInt16,
            Fmi3GetUInt16, Fmi3GetInt32, Fmi3GetUInt32, Fmi3GetInt64, Fmi3GetUInt64, Fmi3GetBoolean, Fmi3GetString,
            Fmi3GetBinary, Fmi3GetClock, Fmi3SetFloat32, Fmi3SetFloat64, Fmi3SetInt8, Fmi3SetUInt8, Fmi3SetInt16,
            Fmi3SetUInt16, Fmi3SetInt32, Fmi3SetUInt32, Fmi3SetInt64, Fmi3SetUInt64, Fmi3SetBoolean, Fmi3SetString,
            Fmi3SetBinary, Fmi3SetClock, Fmi3GetNumberOfVariableDependencies, Fmi3GetVariableDependencies,
            Fmi3GetFmuState, Fmi3SetFmuState, Fmi3FreeFmuState, Fmi3SerializedFmuStateSize, Fmi3SerializeFmuState,
            Fmi3DeserializeFmuState, Fmi3GetDirectionalDerivative, Fmi3GetAdjointDerivative,
            Fmi3EnterConfigurationMode, Fmi3ExitConfigurationMode, Fmi3GetIntervalDecimal, Fmi3GetIntervalFraction,
            Fmi3GetShiftDecimal, Fmi3GetShiftFraction, Fmi3SetIntervalDecimal, Fmi3SetIntervalFraction,
            Fmi3SetShiftDecimal, Fmi3SetShiftFraction, Fmi3EvaluateDiscreteStates, Fmi3UpdateDiscreteStates,
            Fmi3EnterContinuousTimeMode, Fmi3CompletedIntegratorStep, Fmi3SetTime, Fmi3SetContinuousStates,
            Fmi3GetContinuousStateDerivatives, Fmi3GetEventIndicators, Fmi3GetContinuousStates,
            Fmi3GetNominalsOfContinuousStates, Fmi3GetNumberOfEventIndicators, Fmi3GetNumberOfContinuousStates,
            Fmi3EnterStepMode, Fmi3GetOutputDerivatives, Fmi3DoStep, Fmi3ActivateModelPartition, Fmi3FreeInstance,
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
            Call::Fmi3SetDebugLogging => "fmi3SetDebugLogging",
            Call::Fmi3EnterInitializationMode => "fmi3EnterInitializationMode",
            Call::Fmi3ExitInitializationMode => "fmi3ExitInitializationMode",
            Call::Fmi3EnterEventMode => "fmi3EnterEventMode",
            Call::Fmi3Terminate => "fmi3Terminate",
            Call::Fmi3Reset => "fmi3Reset",
            Call::Fmi3GetFloat32 => "fmi3GetFloat32",
            Call::Fmi3GetFloat64 => "fmi3GetFloat64",
            Call::Fmi3GetInt8 => "fmi3GetInt8",
            Call::Fmi3GetUInt8 => "fmi3GetUInt8",
            Call::Fmi3GetInt16 => "fmi3GetInt16",
            Call::Fmi3GetUInt16 => "fmi3GetUInt16",
            Call::Fmi3GetInt32 => "fmi3GetInt32",
            Call::Fmi3GetUInt32 => "fmi3GetUInt32",
            Call::Fmi3GetInt64 => "fmi3GetInt64",
            Call::Fmi3GetUInt64 => "fmi3GetUInt64",
            Call::Fmi3GetBoolean => "fmi3GetBoolean",
            Call::Fmi3GetString => "fmi3GetString",
            Call::Fmi3GetBinary => "fmi3GetBinary",
            Call::Fmi3GetClock => "fmi3GetClock",
            Call::Fmi3SetFloat32 => "fmi3SetFloat32",
            Call::Fmi3SetFloat64 => "fmi3SetFloat64",
            Call::Fmi3SetInt8 => "fmi3SetInt8",
            Call::Fmi3SetUInt8 => "fmi3SetUInt8",
            Call::Fmi3SetInt16 => "fmi3SetInt16",
            Call::Fmi3SetUInt16 => "fmi3SetUInt16",
            Call::Fmi3SetInt32 => "fmi3SetInt32",
            Call::Fmi3SetUInt32 => "fmi3SetUInt32",
            Call::Fmi3SetInt64 => "fmi3SetInt64",
            Call::Fmi3SetUInt64 => "fmi3SetUInt64",
            Call::Fmi3SetBoolean => "fmi3SetBoolean",
            Call::Fmi3SetString => "fmi3SetString",
            Call::Fmi3SetBinary => "fmi3SetBinary",
            Call::Fmi3SetClock => "fmi3SetClock",
            Call::Fmi3GetNumberOfVariableDependencies => "fmi3GetNumberOfVariableDependencies",
            Call::Fmi3GetVariableDependencies => "fmi3GetVariableDependencies",
            Call::Fmi3GetFmuState => "fmi3GetFMUState",
            Call::Fmi3SetFmuState => "fmi3SetFMUState",
            Call::Fmi3FreeFmuState => "fmi3FreeFMUState",
            Call::Fmi3SerializedFmuStateSize => "fmi3SerializedFMUStateSize",
            Call::Fmi3SerializeFmuState => "fmi3SerializeFMUState",
            Call::Fmi3DeserializeFmuState => "fmi3DeserializeFMUState",
            Call::Fmi3GetDirectionalDerivative => "fmi3GetDirectionalDerivative",
            Call::Fmi3GetAdjointDerivative => "fmi3GetAdjointDerivative",
            Call::Fmi3EnterConfigurationMode => "fmi3EnterConfigurationMode",
            Call::Fmi3ExitConfigurationMode => "fmi3ExitConfigurationMode",
            Call::Fmi3GetIntervalDecimal => "fmi3GetIntervalDecimal",
            Call::Fmi3GetIntervalFraction => "fmi3GetIntervalFraction",
            Call::Fmi3GetShiftDecimal => "fmi3GetShiftDecimal",
            Call::Fmi3GetShiftFraction => "fmi3GetShiftFraction",
            Call::Fmi3SetIntervalDecimal => "fmi3SetIntervalDecimal",
            Call::Fmi3SetIntervalFraction => "fmi3SetIntervalFraction",
            Call::Fmi3SetShiftDecimal => "fmi3SetShiftDecimal",
            Call::Fmi3SetShiftFraction => "fmi3SetShiftFraction",
            Call::Fmi3EvaluateDiscreteStates => "fmi3EvaluateDiscreteStates",
            Call::Fmi3UpdateDiscreteStates => "fmi3UpdateDiscreteStates",
            Call::Fmi3EnterContinuousTimeMode => "fmi3EnterContinuousTimeMode",
            Call::Fmi3CompletedIntegratorStep => "fmi3CompletedIntegratorStep",
            Call::Fmi3SetTime => "fmi3SetTime",
            Call::Fmi3SetContinuousStates => "fmi3SetContinuousStates",
            Call::Fmi3GetContinuousStateDerivatives => "fmi3GetContinuousStateDerivatives",
            Call::Fmi3GetEventIndicators => "fmi3GetEventIndicators",
            Call::Fmi3GetContinuousStates => "fmi3GetContinuousStates",
            Call::Fmi3GetNominalsOfContinuousStates => "fmi3GetNominalsOfContinuousStates",
            Call::Fmi3GetNumberOfEventIndicators => "fmi3GetNumberOfEventIndicators",
            Call::Fmi3GetNumberOfContinuousStates => "fmi3GetNumberOfContinuousStates",
            Call::Fmi3EnterStepMode => "fmi3EnterStepMode",
            Call::Fmi3GetOutputDerivatives => "fmi3GetOutputDerivatives",
            Call::Fmi3DoStep => "fmi3DoStep",
            Call::Fmi3ActivateModelPartition => "fmi3ActivateModelPartition",
            Call::Fmi3FreeInstance => "fmi3FreeInstance",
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
            // FMI 3.0 Co-Simulation without Event Mode (`hasEventMode="false"`): Step Mode is stepComplete,
            // the other states are the same.
            Call::Fmi3FreeInstance => &[Instantiated, InitializationMode, StepComplete, Terminated, Error, Fatal],
            Call::Fmi3SetDebugLogging | Call::Fmi3Reset => ANY,
            Call::Fmi3GetFmuState | Call::Fmi3SetFmuState | Call::Fmi3FreeFmuState => ANY,
            Call::Fmi3SerializedFmuStateSize | Call::Fmi3SerializeFmuState | Call::Fmi3DeserializeFmuState => ANY,
            Call::Fmi3EnterInitializationMode => &[Instantiated],
            Call::Fmi3ExitInitializationMode => &[InitializationMode],
            Call::Fmi3Terminate | Call::Fmi3DoStep => &[StepComplete],
            Call::Fmi3GetFloat32 | Call::Fmi3GetFloat64 | Call::Fmi3GetInt8 | Call::Fmi3GetUInt8 | Call::Fmi3GetInt16
            | Call::Fmi3GetUInt16 | Call::Fmi3GetInt32 | Call::Fmi3GetUInt32 | Call::Fmi3GetInt64 | Call::Fmi3GetUInt64
            | Call::Fmi3GetBoolean | Call::Fmi3GetString | Call::Fmi3GetBinary | Call::Fmi3GetClock => READ,
            Call::Fmi3SetFloat32 | Call::Fmi3SetFloat64 | Call::Fmi3SetInt8 | Call::Fmi3SetUInt8 | Call::Fmi3SetInt16
            | Call::Fmi3SetUInt16 | Call::Fmi3SetInt32 | Call::Fmi3SetUInt32 | Call::Fmi3SetInt64 | Call::Fmi3SetUInt64
            | Call::Fmi3SetBoolean | Call::Fmi3SetString | Call::Fmi3SetBinary | Call::Fmi3SetClock => {
                &[Instantiated, InitializationMode, StepComplete]
            }
            // What this FMU does not provide (configuration mode: no structural parameters; event mode, clocks,
            // derivatives, Model Exchange, Scheduled Execution): allowed in every state, so that the call is
            // refused with its reason rather than as an illegal sequence (as fmi2GetDirectionalDerivative).
            Call::Fmi3EnterEventMode | Call::Fmi3GetNumberOfVariableDependencies | Call::Fmi3GetVariableDependencies
            | Call::Fmi3GetDirectionalDerivative | Call::Fmi3GetAdjointDerivative | Call::Fmi3EnterConfigurationMode
            | Call::Fmi3ExitConfigurationMode | Call::Fmi3GetIntervalDecimal | Call::Fmi3GetIntervalFraction
            | Call::Fmi3GetShiftDecimal | Call::Fmi3GetShiftFraction | Call::Fmi3SetIntervalDecimal
            | Call::Fmi3SetIntervalFraction | Call::Fmi3SetShiftDecimal | Call::Fmi3SetShiftFraction
            | Call::Fmi3EvaluateDiscreteStates | Call::Fmi3UpdateDiscreteStates | Call::Fmi3EnterContinuousTimeMode
            | Call::Fmi3CompletedIntegratorStep | Call::Fmi3SetTime | Call::Fmi3SetContinuousStates
            | Call::Fmi3GetContinuousStateDerivatives | Call::Fmi3GetEventIndicators | Call::Fmi3GetContinuousStates
            | Call::Fmi3GetNominalsOfContinuousStates | Call::Fmi3GetNumberOfEventIndicators
            | Call::Fmi3GetNumberOfContinuousStates | Call::Fmi3EnterStepMode | Call::Fmi3GetOutputDerivatives
            | Call::Fmi3ActivateModelPartition => ANY,
        }
    }

    /// Whether it is a function of FMI 3.0 (`fmi3*`; the others are FMI 2.0's).
    pub const fn is_fmi3(self) -> bool {
        self as usize >= Call::Fmi3SetDebugLogging as usize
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
        assert_eq!(Call::Fmi3FreeInstance as usize, Call::ALL.len() - 1);
        assert!(Call::ALL.iter().all(|c| c.is_fmi3() == c.name().starts_with("fmi3")));
        assert!(Call::Fmi3DoStep.is_allowed(Mode::StepComplete) && !Call::Fmi3DoStep.is_allowed(Mode::Instantiated));
        assert!(Call::DoStep.is_allowed(Mode::StepComplete) && !Call::DoStep.is_allowed(Mode::Error));
    }
}
