//! What the two controller FMUs share.
//!
//! The two-link controller FMU (`fmu/fosmc`, `fosmc_controller`) and the controller FMU of an MJCF arm
//! (`fmu/mujoco`, `fosmc_arm_controller`) have the same scalar parameters with the same names, units and
//! value references: the one table of them ([`controller_parameters`]), the `method` and
//! `fractional_method` Enumerations, the integer parameters kept as the host set them until
//! `fmi2ExitInitializationMode` decodes them, and the FMU names of the library's fields in error messages.

use serde::{Deserialize, Serialize};

use fmu_glue::{Access, EnumType, ModelError, Variable, VrBlock};
use fosmc::{ArmControllerConfig, FractionalConfig, FractionalMethod, Method, Reference, TwoLinkControllerConfig};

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
    pub fn decode(
        &self,
        reference: &EnumType,
        fractional: &mut FractionalConfig,
    ) -> Result<(Method, Reference), ModelError> {
        let method = enum_item(&Method::ALL, self.method, "method", &METHOD)?;
        let kind = enum_item(&Reference::ALL, self.reference, "reference", reference)?;
        fractional.method =
            enum_item(&FractionalMethod::ALL, self.fractional_method, "fractional_method", &FRACTIONAL_METHOD)?;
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
    usize::try_from(value).ok().and_then(|v| v.checked_sub(1)).and_then(|i| all.get(i).copied()).ok_or_else(|| {
        ModelError::InvalidParameter {
            name: name.to_string(),
            value: value.to_string(),
            expected: format!("one of {}", ty.legend()),
        }
    })
}

/// A non-negative integer parameter as usize, or an error naming it.
pub fn count(value: i32, name: &str) -> Result<usize, ModelError> {
    usize::try_from(value).map_err(|_| ModelError::InvalidParameter {
        name: name.to_string(),
        value: value.to_string(),
        expected: "an integer >= 0".to_string(),
    })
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
            ModelError::InvalidParameter { name, value: value.to_string(), expected: expected.to_string() }
        }
        other => ModelError::failed(other),
    }
}

/// A Real field both controller configurations have under the same name.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum RealField {
    SampleTime,
    Lambda,
    K,
    Beta,
    Gamma,
    AdaptationGain,
    RbfWidth,
    LearningGain,
    TrialLength,
    OustaloupLow,
    OustaloupHigh,
    BoundaryLayer,
}

/// A Boolean field both controller configurations have under the same name.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum FlagField {
    KeepWeights,
    DisturbanceFeedforward,
}

/// The fields of a controller configuration the shared parameters read and write: the two-link
/// [`TwoLinkControllerConfig`] and the n-joint [`ArmControllerConfig`] have each of them under the same name.
/// They are two library types (two gains and ρ in the one, per-joint lists in the other), so the one
/// table reaches their common fields through this trait rather than by a path into either.
pub trait SharedFields: 'static {
    fn real(&self, field: RealField) -> f64;
    fn real_mut(&mut self, field: RealField) -> &mut f64;
    fn flag(&self, field: FlagField) -> bool;
    fn flag_mut(&mut self, field: FlagField) -> &mut bool;
}

/// The place of `field` in the configuration `c`, behind `$($by)*`: `&mut` for a reference to it, nothing
/// for its value (one list of the fields for both).
macro_rules! real_place {
    ($c:ident, $field:expr, $($by:tt)*) => {
        match $field {
            RealField::SampleTime => $($by)* $c.sample_time,
            RealField::Lambda => $($by)* $c.lambda,
            RealField::K => $($by)* $c.k,
            RealField::Beta => $($by)* $c.beta,
            RealField::Gamma => $($by)* $c.gamma,
            RealField::AdaptationGain => $($by)* $c.adaptation_gain,
            RealField::RbfWidth => $($by)* $c.rbf_width,
            RealField::LearningGain => $($by)* $c.learning_gain,
            RealField::TrialLength => $($by)* $c.trial_length,
            RealField::OustaloupLow => $($by)* $c.fractional.oustaloup_low,
            RealField::OustaloupHigh => $($by)* $c.fractional.oustaloup_high,
            RealField::BoundaryLayer => $($by)* $c.boundary_layer,
        }
    };
}

/// The same for a Boolean field.
macro_rules! flag_place {
    ($c:ident, $field:expr, $($by:tt)*) => {
        match $field {
            FlagField::KeepWeights => $($by)* $c.keep_weights,
            FlagField::DisturbanceFeedforward => $($by)* $c.disturbance_feedforward,
        }
    };
}

/// [`SharedFields`] of a configuration type whose fields have the shared names.
macro_rules! shared_fields {
    ($($config:ty),+) => {$(
        impl SharedFields for $config {
            fn real(&self, field: RealField) -> f64 {
                real_place!(self, field,)
            }
            fn real_mut(&mut self, field: RealField) -> &mut f64 {
                real_place!(self, field, &mut)
            }
            fn flag(&self, field: FlagField) -> bool {
                flag_place!(self, field,)
            }
            fn flag_mut(&mut self, field: FlagField) -> &mut bool {
                flag_place!(self, field, &mut)
            }
        }
    )+};
}

shared_fields!(TwoLinkControllerConfig, ArmControllerConfig);

/// Where a controller FMU `M` keeps what the shared parameters set: its configuration `C`, its
/// [`IntegerParameters`] and the model scale ρ (a field of the two-link configuration; kept beside the
/// configuration of the MJCF arm, whose nominal model is scaled outside it).
pub struct Places<M, C> {
    pub config: fn(&M) -> &C,
    pub config_mut: fn(&mut M) -> &mut C,
    pub ints: fn(&M) -> &IntegerParameters,
    pub ints_mut: fn(&mut M) -> &mut IntegerParameters,
    pub model_scale: fn(&M) -> f64,
    pub set_model_scale: fn(&mut M, f64),
}

/// The descriptions the two controller FMUs word for their own model: what the sample time defaults to,
/// what the nominal model is that `model_scale` scales, the references the `reference` items name (with
/// the FMU's own Enumeration's legend), and where the known disturbance is added.
pub struct Descriptions {
    pub sample_time: &'static str,
    pub model_scale: &'static str,
    pub reference: String,
    pub disturbance_feedforward: &'static str,
}

/// The scalar parameters of both controller FMUs, in their order in the variable table: `method` (1),
/// `sample_time` (2), then the FMU's `own` parameters from 3 (the two-link FMU's `c1`, `c2`; the MJCF
/// arm's per-joint gains have value references of their own), then `lambda` … `disturbance_feedforward`
/// numbered on after them.
pub fn controller_parameters<M: 'static, C: SharedFields>(
    places: Places<M, C>,
    descriptions: Descriptions,
    own: Vec<Variable<M>>,
) -> Vec<Variable<M>> {
    use Variable as V;
    use {FlagField as F, RealField as R};
    let Places { config, config_mut, ints, ints_mut, model_scale, set_model_scale } = places;
    let s = Some("s");
    let per_s = Some("1/s");
    let rad_s = Some("rad/s");
    let rad_s2 = Some("rad/s2");
    let nm = Some("N.m");
    let real = |unit: Option<&'static str>, field: RealField| {
        Access::real(unit, move |m: &M| config(m).real(field), move |m: &mut M, v| *config_mut(m).real_mut(field) = v)
    };
    let flag = |field: FlagField| {
        Access::boolean(move |m: &M| config(m).flag(field), move |m: &mut M, v| *config_mut(m).flag_mut(field) = v)
    };
    type IntegerField = fn(&mut IntegerParameters) -> &mut i32;
    // (IntegerParameters is Copy: a field is read from a copy.)
    let integer = |field: IntegerField| {
        Access::integer(move |m: &M| *field(&mut { *ints(m) }), move |m: &mut M, v| *field(ints_mut(m)) = v)
    };
    let (method, reference): (IntegerField, IntegerField) = (|i| &mut i.method, |i| &mut i.reference);
    let (fractional_method, memory_length, oustaloup_order): (IntegerField, IntegerField, IntegerField) =
        (|i| &mut i.fractional_method, |i| &mut i.memory_length, |i| &mut i.oustaloup_order);
    // Numbered on in the table's order: 1, 2, then (after the FMU's own, from 3) the shared ones.
    let mut vrs = VrBlock::from(1);
    let mut t = vec![
        V::parameter(
            vrs.next_vr(),
            "method",
            format!("Controller (Integer, not Enumeration: every master can set it): {}", METHOD.legend()),
            integer(method),
        ),
        V::parameter(vrs.next_vr(), "sample_time", descriptions.sample_time, real(s, R::SampleTime)),
    ];
    let mut vrs = VrBlock::from(vrs.next_vr() + own.len() as u32);
    t.extend(own);
    let fractional = format!("Fractional operator discretisation: {}", FRACTIONAL_METHOD.legend());
    let shared: [(&str, &str, Access<M>); 18] = [
        ("lambda", "lambda of the exponential reaching law", real(rad_s2, R::Lambda)),
        ("k", "k of the reaching laws", real(per_s, R::K)),
        ("beta", "Fractional order beta, 0 < beta < 1", real(None, R::Beta)),
        ("gamma", "gamma of the robust term gamma sign(s) (RBF variants)", real(nm, R::Gamma)),
        ("Gamma", "Adaptation gain of the RBF weights (eq. 14)", real(None, R::AdaptationGain)),
        ("rbf_width", "Width b of the Gaussians", real(None, R::RbfWidth)),
        ("learning_gain", "Iterative learning gain L", real(per_s, R::LearningGain)),
        ("trial_length", "Trial length T; 0 = one endless trial, no learning", real(s, R::TrialLength)),
        ("model_scale", descriptions.model_scale, Access::real(None, model_scale, set_model_scale)),
        ("reference", &descriptions.reference, integer(reference)),
        ("fractional_method", &fractional, integer(fractional_method)),
        ("memory_length", "Window in samples for short_memory", integer(memory_length)),
        ("oustaloup_low", "Lower band edge of the Oustaloup filter", real(rad_s, R::OustaloupLow)),
        ("oustaloup_high", "Upper band edge of the Oustaloup filter", real(rad_s, R::OustaloupHigh)),
        ("oustaloup_order", "Oustaloup order N (2N+1 sections)", integer(oustaloup_order)),
        ("boundary_layer", "phi > 0 replaces sign(s) by sat(s/phi); 0 = pure sign", real(None, R::BoundaryLayer)),
        ("keep_weights", "Keep the RBF weights from one trial to the next", flag(F::KeepWeights)),
        ("disturbance_feedforward", descriptions.disturbance_feedforward, flag(F::DisturbanceFeedforward)),
    ];
    t.extend(
        shared.into_iter().map(|(name, description, access)| V::parameter(vrs.next_vr(), name, description, access)),
    );
    t
}
