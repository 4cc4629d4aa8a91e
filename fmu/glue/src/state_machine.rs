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

    /// Its name in the figure of FMI 3.0 (`fmi3`: Step Mode for stepComplete) or of FMI 2.0.
    pub fn name_in(self, fmi3: bool) -> &'static str {
        if fmi3 && self == Mode::StepComplete {
            "stepMode"
        } else {
            self.name()
        }
    }

    /// Its name in the FMI 2.0 standard's figure.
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

/// Generates, from one table of `Variant c_name allowed_states;` rows, the [`Call`] enum, [`Call::ALL`],
/// [`Call::name`] (the C function's name, as the standard spells it) and [`Call::allowed_in`].
macro_rules! calls {
    ($($variant:ident $name:ident $allowed:ident;)+) => {
        /// Every function of the FMI 2.0 and FMI 3.0 CS APIs that takes an instance (FMI 3.0's named by the
        /// standard's name with `Fmi3` for `fmi3`; its Model Exchange, Scheduled Execution, clock and event
        /// functions too: they are exported, and refused with the reason).
        #[derive(Debug, Clone, Copy, PartialEq, Eq)]
        #[allow(missing_docs)]
        pub enum Call {
            $($variant,)+
        }

        impl Call {
            /// Every call, in declaration order.
            pub const ALL: &'static [Call] = &[$(Call::$variant),+];

            /// The C function's name.
            pub fn name(self) -> &'static str {
                match self {
                    $(Call::$variant => stringify!($name),)+
                }
            }

            /// The states in which the standard allows this call.
            pub const fn allowed_in(self) -> &'static [Mode] {
                match self {
                    $(Call::$variant => $allowed,)+
                }
            }
        }
    };
}

use Mode::*;
/// Everything but `Fatal` (and the never-entered step states).
const ANY: &[Mode] = &[Instantiated, InitializationMode, StepComplete, Terminated, Error];
/// Every state: only `fmi2FreeInstance` is allowed in `Fatal`.
const ALWAYS: &[Mode] = &[Instantiated, InitializationMode, StepComplete, Terminated, Error, Fatal];
const READ: &[Mode] = &[InitializationMode, StepComplete, Terminated, Error];
const WRITE: &[Mode] = &[Instantiated, InitializationMode, StepComplete];
const INSTANTIATED: &[Mode] = &[Instantiated];
const INITIALIZATION: &[Mode] = &[InitializationMode];
const STEP: &[Mode] = &[StepComplete];
const STATUS: &[Mode] = &[StepComplete, Terminated];
const AFTER_STEP: &[Mode] = &[StepComplete, Terminated, Error];
/// Only in stepInProgress, which this FMU never enters (`fmi2CancelStep`).
const NEVER: &[Mode] = &[];

// FMI 3.0 Co-Simulation without Event Mode (`hasEventMode="false"`): Step Mode is stepComplete, the other
// states are the same. What this FMU does not provide (configuration mode: no structural parameters; event
// mode, clocks, derivatives, Model Exchange, Scheduled Execution) is allowed in every state (ANY), so that
// the call is refused with its reason rather than as an illegal sequence (as fmi2GetDirectionalDerivative).
calls! {
    SetDebugLogging fmi2SetDebugLogging ANY;
    FreeInstance fmi2FreeInstance ALWAYS;
    SetupExperiment fmi2SetupExperiment INSTANTIATED;
    EnterInitializationMode fmi2EnterInitializationMode INSTANTIATED;
    ExitInitializationMode fmi2ExitInitializationMode INITIALIZATION;
    Terminate fmi2Terminate STEP;
    Reset fmi2Reset ANY;
    GetReal fmi2GetReal READ;
    GetInteger fmi2GetInteger READ;
    GetBoolean fmi2GetBoolean READ;
    GetString fmi2GetString READ;
    SetReal fmi2SetReal WRITE;
    SetInteger fmi2SetInteger WRITE;
    SetBoolean fmi2SetBoolean WRITE;
    SetString fmi2SetString WRITE;
    GetFmuState fmi2GetFMUstate ANY;
    SetFmuState fmi2SetFMUstate ANY;
    FreeFmuState fmi2FreeFMUstate ANY;
    SerializedFmuStateSize fmi2SerializedFMUstateSize ANY;
    SerializeFmuState fmi2SerializeFMUstate ANY;
    DeSerializeFmuState fmi2DeSerializeFMUstate ANY;
    GetDirectionalDerivative fmi2GetDirectionalDerivative READ;
    SetRealInputDerivatives fmi2SetRealInputDerivatives WRITE;
    GetRealOutputDerivatives fmi2GetRealOutputDerivatives AFTER_STEP;
    DoStep fmi2DoStep STEP;
    CancelStep fmi2CancelStep NEVER;
    GetStatus fmi2GetStatus STATUS;
    GetRealStatus fmi2GetRealStatus STATUS;
    GetIntegerStatus fmi2GetIntegerStatus STATUS;
    GetBooleanStatus fmi2GetBooleanStatus STATUS;
    GetStringStatus fmi2GetStringStatus STATUS;
    Fmi3SetDebugLogging fmi3SetDebugLogging ANY;
    Fmi3EnterInitializationMode fmi3EnterInitializationMode INSTANTIATED;
    Fmi3ExitInitializationMode fmi3ExitInitializationMode INITIALIZATION;
    Fmi3EnterEventMode fmi3EnterEventMode ANY;
    Fmi3Terminate fmi3Terminate STEP;
    Fmi3Reset fmi3Reset ANY;
    Fmi3GetFloat32 fmi3GetFloat32 READ;
    Fmi3GetFloat64 fmi3GetFloat64 READ;
    Fmi3GetInt8 fmi3GetInt8 READ;
    Fmi3GetUInt8 fmi3GetUInt8 READ;
    Fmi3GetInt16 fmi3GetInt16 READ;
    Fmi3GetUInt16 fmi3GetUInt16 READ;
    Fmi3GetInt32 fmi3GetInt32 READ;
    Fmi3GetUInt32 fmi3GetUInt32 READ;
    Fmi3GetInt64 fmi3GetInt64 READ;
    Fmi3GetUInt64 fmi3GetUInt64 READ;
    Fmi3GetBoolean fmi3GetBoolean READ;
    Fmi3GetString fmi3GetString READ;
    Fmi3GetBinary fmi3GetBinary READ;
    Fmi3GetClock fmi3GetClock READ;
    Fmi3SetFloat32 fmi3SetFloat32 WRITE;
    Fmi3SetFloat64 fmi3SetFloat64 WRITE;
    Fmi3SetInt8 fmi3SetInt8 WRITE;
    Fmi3SetUInt8 fmi3SetUInt8 WRITE;
    Fmi3SetInt16 fmi3SetInt16 WRITE;
    Fmi3SetUInt16 fmi3SetUInt16 WRITE;
    Fmi3SetInt32 fmi3SetInt32 WRITE;
    Fmi3SetUInt32 fmi3SetUInt32 WRITE;
    Fmi3SetInt64 fmi3SetInt64 WRITE;
    Fmi3SetUInt64 fmi3SetUInt64 WRITE;
    Fmi3SetBoolean fmi3SetBoolean WRITE;
    Fmi3SetString fmi3SetString WRITE;
    Fmi3SetBinary fmi3SetBinary WRITE;
    Fmi3SetClock fmi3SetClock WRITE;
    Fmi3GetNumberOfVariableDependencies fmi3GetNumberOfVariableDependencies ANY;
    Fmi3GetVariableDependencies fmi3GetVariableDependencies ANY;
    Fmi3GetFmuState fmi3GetFMUState ANY;
    Fmi3SetFmuState fmi3SetFMUState ANY;
    Fmi3FreeFmuState fmi3FreeFMUState ANY;
    Fmi3SerializedFmuStateSize fmi3SerializedFMUStateSize ANY;
    Fmi3SerializeFmuState fmi3SerializeFMUState ANY;
    Fmi3DeserializeFmuState fmi3DeserializeFMUState ANY;
    Fmi3GetDirectionalDerivative fmi3GetDirectionalDerivative ANY;
    Fmi3GetAdjointDerivative fmi3GetAdjointDerivative ANY;
    Fmi3EnterConfigurationMode fmi3EnterConfigurationMode ANY;
    Fmi3ExitConfigurationMode fmi3ExitConfigurationMode ANY;
    Fmi3GetIntervalDecimal fmi3GetIntervalDecimal ANY;
    Fmi3GetIntervalFraction fmi3GetIntervalFraction ANY;
    Fmi3GetShiftDecimal fmi3GetShiftDecimal ANY;
    Fmi3GetShiftFraction fmi3GetShiftFraction ANY;
    Fmi3SetIntervalDecimal fmi3SetIntervalDecimal ANY;
    Fmi3SetIntervalFraction fmi3SetIntervalFraction ANY;
    Fmi3SetShiftDecimal fmi3SetShiftDecimal ANY;
    Fmi3SetShiftFraction fmi3SetShiftFraction ANY;
    Fmi3EvaluateDiscreteStates fmi3EvaluateDiscreteStates ANY;
    Fmi3UpdateDiscreteStates fmi3UpdateDiscreteStates ANY;
    Fmi3EnterContinuousTimeMode fmi3EnterContinuousTimeMode ANY;
    Fmi3CompletedIntegratorStep fmi3CompletedIntegratorStep ANY;
    Fmi3SetTime fmi3SetTime ANY;
    Fmi3SetContinuousStates fmi3SetContinuousStates ANY;
    Fmi3GetContinuousStateDerivatives fmi3GetContinuousStateDerivatives ANY;
    Fmi3GetEventIndicators fmi3GetEventIndicators ANY;
    Fmi3GetContinuousStates fmi3GetContinuousStates ANY;
    Fmi3GetNominalsOfContinuousStates fmi3GetNominalsOfContinuousStates ANY;
    Fmi3GetNumberOfEventIndicators fmi3GetNumberOfEventIndicators ANY;
    Fmi3GetNumberOfContinuousStates fmi3GetNumberOfContinuousStates ANY;
    Fmi3EnterStepMode fmi3EnterStepMode ANY;
    Fmi3GetOutputDerivatives fmi3GetOutputDerivatives ANY;
    Fmi3DoStep fmi3DoStep STEP;
    Fmi3ActivateModelPartition fmi3ActivateModelPartition ANY;
    Fmi3FreeInstance fmi3FreeInstance ALWAYS;
}

impl Call {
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

    const MODES: [Mode; 6] =
        [Mode::Instantiated, Mode::InitializationMode, Mode::StepComplete, Mode::Terminated, Mode::Error, Mode::Fatal];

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
