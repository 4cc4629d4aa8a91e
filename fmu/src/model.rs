//! What an FMU model is to the FMI glue: a variable table, its default values, and the two actions that
//! the FMI state machine triggers (initialization and one communication step). The controller and plant
//! adapters ([`crate::controller_model`], [`crate::plant_model`]) implement it; nothing in them is FMI
//! specific beyond the variable names.

use serde::de::DeserializeOwned;
use serde::Serialize;

use crate::variables::{EnumType, Variable};

/// Attributes of the `fmiModelDescription` and `DefaultExperiment` elements.
#[derive(Debug, Clone, Copy)]
pub struct ModelInfo {
    /// `modelIdentifier` (and `modelName`): the name of the shared library in the archive.
    pub identifier: &'static str,
    /// One paragraph for the XML and the docs.
    pub description: &'static str,
    /// `DefaultExperiment`: start, stop and step size [s].
    pub default_experiment: (f64, f64, f64),
}

/// Why a step or an initialization failed: a message for the host's logger.
#[derive(Debug, Clone, PartialEq)]
pub struct ModelError(pub String);

impl From<fosmc::Error> for ModelError {
    fn from(e: fosmc::Error) -> Self {
        ModelError(e.to_string())
    }
}

impl std::fmt::Display for ModelError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(&self.0)
    }
}

/// One FMU model. It is cloned and serialised whole for `fmi2GetFMUstate` / `fmi2SerializeFMUstate`.
pub trait Model: Clone + Serialize + DeserializeOwned + 'static {
    /// Names and default experiment.
    fn info() -> ModelInfo;

    /// The variable table (built once).
    fn variables() -> &'static [Variable<Self>];

    /// Enumeration types the table refers to (for `TypeDefinitions`).
    fn enum_types() -> &'static [&'static EnumType];

    /// The model with every parameter at the library's default and nothing computed yet.
    fn default_model() -> Self;

    /// `fmi2ExitInitializationMode`: validate the parameters and build the library object. An error names
    /// the FMU variable, its value and what was expected.
    fn initialize(&mut self) -> Result<(), ModelError>;

    /// Smallest time unit of a step [s]: the time of a communication point must match the FMU's own
    /// time to a small fraction of it.
    fn time_quantum(&self) -> f64;

    /// Time advanced since `fmi2ExitInitializationMode` [s], counted in steps so that it does not drift.
    fn elapsed(&self) -> f64;

    /// `fmi2DoStep` from the current time over `h`, the time already checked. `events` receives messages
    /// for the `logEvents` category (e.g. a trial boundary).
    fn do_step(&mut self, h: f64, events: &mut Vec<String>) -> Result<(), ModelError>;
}

/// Rewrite the library's field names in an error to the FMU's variable names (e.g.
/// `adaptation_gain` → `Gamma`), using `rename` for the fields whose names differ.
pub fn rename_fields(err: fosmc::Error, rename: fn(&str) -> Option<&'static str>) -> ModelError {
    match err {
        fosmc::Error::InvalidParameter { field, value, expected } => {
            let name = rename(&field).map(str::to_string).unwrap_or(field);
            ModelError(format!("invalid parameter `{name}` = {value}: expected {expected}"))
        }
        other => ModelError(other.to_string()),
    }
}
