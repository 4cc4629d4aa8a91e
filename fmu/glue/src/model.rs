//! What an FMU model is to the FMI glue: a variable table, its start values, and the actions the FMI
//! state machine triggers (instantiation, initialization, one communication step, saving and restoring
//! its state). Each FMU's own crate implements it for its equations; nothing there is FMI specific beyond
//! the variable names.

use std::path::Path;
use std::sync::Arc;

use serde::de::DeserializeOwned;
use serde::Serialize;

use crate::clock::{Span, Timing};
use crate::variables::{EnumType, Variable};

/// Attributes of the `fmiModelDescription` and `DefaultExperiment` elements.
#[derive(Debug, Clone, PartialEq)]
pub struct ModelInfo {
    /// `modelIdentifier` (and `modelName`): the name of the shared library in the archive.
    pub identifier: String,
    /// One paragraph for the XML and the docs.
    pub description: String,
    /// `DefaultExperiment`: start, stop and step size \[s\].
    pub default_experiment: (f64, f64, f64),
}

/// Why a model's call failed, with the values that made it fail; its text goes to the host's logger.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum ModelError {
    /// A parameter's value the model does not accept.
    #[error("invalid parameter `{name}` = {value}: expected {expected}")]
    InvalidParameter {
        /// The parameter.
        name: String,
        /// Its value, as given.
        value: String,
        /// What it may be.
        expected: String,
    },
    /// A saved state (restored or deserialised) that does not fit the model.
    #[error("inconsistent {model} state: {what}")]
    InconsistentState {
        /// The model (`controller`, `plant`, ...).
        model: &'static str,
        /// What does not fit, with the values.
        what: String,
    },
    /// A call before the model was built (at `fmi2ExitInitializationMode`).
    #[error("the {model} was not initialized")]
    NotInitialized {
        /// The model.
        model: &'static str,
    },
    /// A tick of the other kind of timing (a sampled model integrated, a continuous one sampled): a bug of
    /// the glue, named as such.
    #[error("internal error: the {model} was {tick}")]
    WrongTick {
        /// The model.
        model: &'static str,
        /// `sampled` or `integrated`.
        tick: &'static str,
    },
    /// No resources folder, where the model loads a file from it (the host's standard names the argument:
    /// [`ModelError::worded`]).
    #[error("the resource location is NULL: {loads}")]
    NoResources {
        /// What the model loads from where (`the MuJoCo FMU loads its model from resources/model.xml`).
        loads: String,
    },
    /// Any other failure of the model or of the library it runs, in their words.
    #[error("{0}")]
    Failed(String),
}

impl ModelError {
    /// Any failure, in its own words ([`ModelError::Failed`]).
    pub fn failed(e: impl std::fmt::Display) -> Self {
        ModelError::Failed(e.to_string())
    }

    /// The text in the words of the host's standard (`fmi3`: the resource location is FMI 3.0's
    /// `resourcePath`, FMI 2.0's `fmuResourceLocation`).
    pub fn worded(&self, fmi3: bool) -> String {
        match self {
            ModelError::NoResources { loads } => {
                format!("{} is NULL: {loads}", if fmi3 { "resourcePath" } else { "fmuResourceLocation" })
            }
            other => other.to_string(),
        }
    }
}

/// One tick of a model's clock (see [`Model::step`]).
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Tick {
    /// Take sample `index` (0-based, counted since initialization) on the inputs as they are now: those
    /// set at the communication point, or held from the start of a step that spans several samples.
    Sample {
        /// The sample's index.
        index: u64,
    },
    /// Integrate over one span of a grid interval with the inputs held.
    Span(Span),
}

/// One FMU model.
pub trait Model: Sized + 'static {
    /// What `fmi2GetFMUstate` saves and `fmi2SerializeFMUstate` writes (as JSON, floats exact).
    type State: Clone + Serialize + DeserializeOwned + 'static;

    /// The model with every variable at its start value. `resources` is the FMU's `resources` folder
    /// decoded from `fmuResourceLocation` (None when the host passed NULL). Called by `fmi2Instantiate`
    /// and `fmi2Reset`, and by the packager (with the staged resources) to write the XML.
    fn instantiate(resources: Option<&Path>) -> Result<Self, ModelError>;

    /// Whether the model reads files from the FMU's `resources` folder. One that needs none is
    /// instantiated whatever `fmuResourceLocation` holds: a location that is no local `file:` URI is
    /// logged under `logStatusWarning` and ignored (`resources` is None then). One that needs them is
    /// refused with the location named.
    const NEEDS_RESOURCES: bool = true;

    /// Names and default experiment.
    fn info(&self) -> ModelInfo;

    /// The variable table. A table that does not depend on the instance is built once and shared.
    fn variables(&self) -> Arc<[Variable<Self>]>;

    /// Enumeration types the table refers to (for `TypeDefinitions`).
    fn enum_types(&self) -> Vec<&'static EnumType> {
        Vec::new()
    }

    /// `fmi2ExitInitializationMode`: validate the parameters and build the library object. An error names
    /// the FMU variable, its value and what was expected.
    fn initialize(&mut self) -> Result<(), ModelError>;

    /// How the model's time passes: its grid step Δ and whether it is sampled (outputs held between
    /// samples) or continuous (integrated over whatever step the master asks). Read when initialization
    /// ends and after a restored state; the glue owns the clock ([`crate::clock`]).
    fn timing(&self) -> Timing;

    /// One tick of the model's own clock, as the glue cuts an `fmi2DoStep` up ([`crate::clock`]): a
    /// sample (sampled models), or one integration step within one grid interval (continuous models).
    /// `events` receives messages for the `logEvents` category (e.g. a trial boundary).
    fn step(&mut self, tick: Tick, events: &mut Vec<String>) -> Result<(), ModelError>;

    /// What a saved state says of the model's progress, for the glue to check its clock against: the
    /// timing of the state's parameters and the grid intervals completed (continuous) or samples run
    /// (sampled). Called only for states of an initialized model.
    fn progress(state: &Self::State) -> (Timing, u64);

    /// Called once after the last tick of an `fmi2DoStep` (also a failed one): what a model does once per
    /// communication step (e.g. evaluate its sensors at the new state); an error is the step's. The
    /// default does nothing.
    fn end_step(&mut self) -> Result<(), ModelError> {
        Ok(())
    }

    /// Warnings the last `fmi2DoStep` raised that did not stop it (e.g. a physics engine's), drained: the glue
    /// logs each under `logStatusWarning` (status fmi2Warning). The default has none.
    fn take_warnings(&mut self) -> Vec<String> {
        Vec::new()
    }

    /// Called after `fmi2SetReal`/`fmi2SetInteger`/`fmi2SetBoolean` wrote values, so that outputs with
    /// direct feedthrough can follow their inputs. The default does nothing.
    fn inputs_changed(&mut self) {}

    /// Called before `fmi2GetReal`/`fmi2GetInteger` read an output in `initializationMode` or
    /// `stepComplete` while a sample is due at the current communication point: a model whose outputs
    /// have direct feedthrough computes here what the inputs set since the last step give (once; reading
    /// twice must not advance anything). Between grid points it is not called: the outputs hold. An
    /// error is the get's `fmi2Error` (refused: the instance stays usable, and reads of other variables
    /// work). The default does nothing.
    fn update_outputs(&mut self) -> Result<(), ModelError> {
        Ok(())
    }

    /// A copy of everything `fmi2SetFMUstate` needs to come back to this moment.
    fn save(&self) -> Self::State;

    /// Whether `state` may be restored: it may come from outside (`fmi2DeSerializeFMUstate`, bytes edited
    /// by hand), so check it against its own configuration (valid parameters, the library objects built
    /// from them, counters that fit together) and refuse it with the reason. Called by
    /// `fmi2DeSerializeFMUstate` and before every [`Model::restore`]. The default accepts everything.
    fn check_state(&self, _state: &Self::State) -> Result<(), ModelError> {
        Ok(())
    }

    /// Come back to `state` (already accepted by [`Model::check_state`]).
    fn restore(&mut self, state: &Self::State) -> Result<(), ModelError>;
}

/// The FMU state of a model that is its own state: `type State = Self`, [`Model::save`] a clone and
/// [`Model::restore`] a copy back (the checks of a restored state stay [`Model::check_state`]'s). Invoke
/// it inside `impl Model for ...` in place of those three items.
#[macro_export]
macro_rules! state_is_the_model {
    () => {
        type State = Self;

        fn save(&self) -> Self {
            self.clone()
        }

        fn restore(&mut self, state: &Self) -> Result<(), $crate::ModelError> {
            *self = state.clone();
            Ok(())
        }
    };
}

#[cfg(test)]
mod tests {
    use super::ModelError;

    /// The missing resource folder is named as the host's standard names the argument.
    #[test]
    fn the_resource_message_is_worded_in_the_hosts_standard() {
        let e = ModelError::NoResources { loads: "the FMU loads its model from resources/model.xml".into() };
        assert_eq!(e.worded(false), "fmuResourceLocation is NULL: the FMU loads its model from resources/model.xml");
        assert_eq!(e.worded(true), "resourcePath is NULL: the FMU loads its model from resources/model.xml");
        let other = ModelError::NotInitialized { model: "plant" };
        assert_eq!(
            (other.worded(true), other.to_string()),
            ("the plant was not initialized".into(), other.to_string())
        );
    }
}
