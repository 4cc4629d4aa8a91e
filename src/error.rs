//! Error type of the library. Every variant carries the offending value, so that a caller (a CLI, an FMU
//! logger) can print what was wrong without a panic or a silent NaN.

use thiserror::Error;

/// Everything that can go wrong in the control library.
#[derive(Debug, Clone, PartialEq, Error)]
pub enum Error {
    /// A configuration field holds a value outside its allowed range.
    #[error("invalid value for `{field}`: {value} (expected {expected})")]
    InvalidParameter {
        /// Name of the field as the user spells it (TOML key, CLI flag or FMU variable).
        field: String,
        /// The value that was given, printed.
        value: String,
        /// What would have been accepted.
        expected: String,
    },
    /// A state, input or output quantity became NaN or infinite during a run.
    #[error("non-finite {quantity} at t = {time} s: {value}")]
    NonFinite {
        /// Which quantity (e.g. `q1`, `tau2`, `measured dq1`).
        quantity: String,
        /// Simulation time of the sample where it was detected.
        time: f64,
        /// The offending value.
        value: f64,
    },
    /// A sample was requested out of order (the controller is a sampled system).
    #[error("sample out of order: expected t = {expected} s, got t = {got} s")]
    OutOfOrder {
        /// The time of the next sample the controller expected.
        expected: f64,
        /// The time it was given.
        got: f64,
    },
    /// A deserialised object (a saved controller state) contradicts its own configuration.
    #[error("inconsistent saved state: {0}")]
    InconsistentState(String),
    /// A configuration file could not be read or parsed.
    #[error("configuration: {0}")]
    Config(String),
    /// Writing results failed.
    #[error("i/o: {0}")]
    Io(String),
}

impl Error {
    /// Shorthand for [`Error::InvalidParameter`].
    pub fn invalid(field: impl Into<String>, value: impl ToString, expected: impl Into<String>) -> Self {
        Error::InvalidParameter { field: field.into(), value: value.to_string(), expected: expected.into() }
    }
}

impl From<std::io::Error> for Error {
    fn from(e: std::io::Error) -> Self {
        Error::Io(e.to_string())
    }
}

/// Result alias of the library.
pub type Result<T> = std::result::Result<T, Error>;

/// Check that `value` is finite; otherwise a [`Error::NonFinite`] naming `quantity` and `time`.
pub fn ensure_finite(quantity: &str, time: f64, value: f64) -> Result<f64> {
    if value.is_finite() {
        Ok(value)
    } else {
        Err(Error::NonFinite { quantity: quantity.to_string(), time, value })
    }
}

/// Validation helpers shared by every configuration struct: each names the field in its error.
pub mod check {
    use super::{Error, Result};

    /// `value` must be finite and > 0.
    pub fn positive(field: &str, value: f64) -> Result<()> {
        if value.is_finite() && value > 0.0 {
            Ok(())
        } else {
            Err(Error::invalid(field, value, "a finite number > 0"))
        }
    }

    /// `value` must be finite and >= 0.
    pub fn non_negative(field: &str, value: f64) -> Result<()> {
        if value.is_finite() && value >= 0.0 {
            Ok(())
        } else {
            Err(Error::invalid(field, value, "a finite number >= 0"))
        }
    }

    /// Torque limits of an `n`-joint arm: none, or one per joint, each > 0 (`inf`: that joint has none);
    /// entry i named `name(i)`.
    pub fn torque_limits(limits: &[f64], n: usize, name: &dyn Fn(usize) -> String) -> Result<()> {
        if !limits.is_empty() && limits.len() != n {
            return Err(Error::invalid(
                "torque_limit",
                format!("{} entries", limits.len()),
                format!("none (no limit) or one limit per joint of the arm ({n})"),
            ));
        }
        match limits.iter().enumerate().find(|(_, l)| l.is_nan() || **l <= 0.0) {
            Some((i, &l)) => Err(Error::invalid(name(i), l, "a torque limit > 0 (inf: no limit)")),
            None => Ok(()),
        }
    }

    /// `value` must be finite.
    pub fn finite(field: &str, value: f64) -> Result<()> {
        if value.is_finite() {
            Ok(())
        } else {
            Err(Error::invalid(field, value, "a finite number"))
        }
    }

    /// `value` must lie in the open interval (lo, hi).
    pub fn open_interval(field: &str, value: f64, lo: f64, hi: f64) -> Result<()> {
        if value.is_finite() && value > lo && value < hi {
            Ok(())
        } else {
            Err(Error::invalid(field, value, format!("a number in the open interval ({lo}, {hi})")))
        }
    }
}
