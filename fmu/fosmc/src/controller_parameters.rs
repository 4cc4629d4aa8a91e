//! What the two controller FMUs share.
//!
//! The two-link controller FMU (`fmu/fosmc`, `fosmc_controller`) and the controller FMU of an MJCF arm
//! (`fmu/mujoco`, `fosmc_arm_controller`) have the same scalar parameters with the same names, units and
//! value references: the `method` and
//! `fractional_method` Enumerations, the integer parameters kept as the host set them until
//! `fmi2ExitInitializationMode` decodes them, and the FMU names of the library's fields in error messages.

use serde::{Deserialize, Serialize};

use fmu_glue::{EnumType, ModelError};
use fosmc::{FractionalConfig, FractionalMethod, Method, Reference};

/// The items of `method` (values 1..6 in the paper's order).
pub static METHOD: EnumType = EnumType {
    name: "Method",
    description: "Which of the six controllers (SPEC section 3)",
    items: || Method::ALL.iter().map(|m| (m.name(), m.paper_name())).collect(),
};

/// The items of a `reference` parameter, in `Reference::ALL` order, each described by `describe` (the
/// two-link and the n-joint controller FMU describe their references in their own variables' names).
pub fn reference_items(describe: fn(Reference) -> &'static str) -> Vec<(&'static str, &'static str)> {
    Reference::ALL.iter().map(|&r| (r.name(), describe(r))).collect()
}

/// The items of the `fractional_method` parameter.
pub static FRACTIONAL_METHOD: EnumType = EnumType {
    name: "FractionalMethod",
    description: "How the fractional operators are evaluated",
    items: || {
        FractionalMethod::ALL
            .iter()
            .map(|f| {
                let d = match f {
                    FractionalMethod::GrunwaldLetnikov => "Grunwald-Letnikov, full memory",
                    FractionalMethod::ShortMemory => "Grunwald-Letnikov over memory_length samples",
                    FractionalMethod::Caputo => "Caputo (derivative of x - x(0))",
                    FractionalMethod::Oustaloup => "Oustaloup band-limited filter, Tustin",
                    FractionalMethod::FastGrunwaldLetnikov => {
                        "Grunwald-Letnikov, full memory at constant cost (sum of exponentials); for trial_length = 0"
                    }
                };
                (f.name(), d)
            })
            .collect()
    },
};

/// The integer-valued parameters, kept as the host set them until `fmi2ExitInitializationMode` checks them.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct IntegerParameters {
    pub method: i32,
    pub reference: i32,
    pub fractional_method: i32,
    pub memory_length: i32,
    pub oustaloup_order: i32,
}

impl IntegerParameters {
    /// The start values of a configuration.
    pub fn of(method: Method, reference: Reference, fractional: &FractionalConfig) -> Self {
        IntegerParameters {
            method: enum_value(&Method::ALL, &method),
            reference: enum_value(&Reference::ALL, &reference),
            fractional_method: enum_value(&FractionalMethod::ALL, &fractional.method),
            memory_length: fractional.memory_length.min(i32::MAX as usize) as i32,
            oustaloup_order: fractional.oustaloup_order.min(i32::MAX as usize) as i32,
        }
    }

    /// Decode them (errors name the variable): the method, the reference (its Enumeration `reference`),
    /// and the integer fields of `fractional`.
    pub fn decode(&self, reference: &EnumType, fractional: &mut FractionalConfig) -> Result<(Method, Reference), ModelError> {
        let method = enum_item(&Method::ALL, self.method, "method", &METHOD)?;
        let kind = enum_item(&Reference::ALL, self.reference, "reference", reference)?;
        fractional.method = enum_item(&FractionalMethod::ALL, self.fractional_method, "fractional_method", &FRACTIONAL_METHOD)?;
        fractional.memory_length = count(self.memory_length, "memory_length")?;
        fractional.oustaloup_order = count(self.oustaloup_order, "oustaloup_order")?;
        Ok((method, kind))
    }
}

/// 1-based position of `x` in `all`.
pub fn enum_value<T: PartialEq>(all: &[T], x: &T) -> i32 {
    all.iter().position(|a| a == x).map_or(0, |i| i as i32 + 1)
}

/// The item of `all` with 1-based `value`, or an error naming the variable.
pub fn enum_item<T: Copy>(all: &[T], value: i32, name: &str, ty: &EnumType) -> Result<T, ModelError> {
    usize::try_from(value)
        .ok()
        .and_then(|v| v.checked_sub(1))
        .and_then(|i| all.get(i).copied())
        .ok_or_else(|| ModelError(format!("invalid parameter `{name}` = {value}: expected one of {}", ty.legend())))
}

/// A non-negative integer parameter as usize, or an error naming it.
pub fn count(value: i32, name: &str) -> Result<usize, ModelError> {
    usize::try_from(value).map_err(|_| ModelError(format!("invalid parameter `{name}` = {value}: expected an integer >= 0")))
}

/// Controller configuration field → FMU variable name, where they differ.
pub fn controller_fmu_name(field: &str) -> Option<&'static str> {
    Some(match field {
        "adaptation_gain" => "Gamma",
        "fractional.memory_length" => "memory_length",
        "fractional.oustaloup_low" => "oustaloup_low",
        "fractional.oustaloup_high" => "oustaloup_high",
        "fractional.oustaloup_order" => "oustaloup_order",
        _ => return None,
    })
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

