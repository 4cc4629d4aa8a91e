//! The value generators of a sweep spec: grid axes (lists, `linspace`, `logspace`) and the `[random]`
//! section (ranges, sampling), parsed from TOML with errors that name the key, the value and what was
//! expected.

use fosmc::error::{Error, Result};
use toml::Value;

use super::random::Sampling;

/// One random axis: a float field drawn from `[lo, hi]`, linearly or logarithmically.
#[derive(Debug, Clone, PartialEq)]
pub struct RandomAxis {
    /// Dotted path of a float field.
    pub path: String,
    /// Lower end of the range.
    pub lo: f64,
    /// Upper end of the range (> lo).
    pub hi: f64,
    /// Draw log-uniformly (`loguniform`; lo > 0) instead of uniformly.
    pub log: bool,
}

impl RandomAxis {
    /// The value at the unit coordinate `u` ∈ [0, 1).
    pub fn at(&self, u: f64) -> f64 {
        if self.log {
            (self.lo.ln() + u * (self.hi.ln() - self.lo.ln())).exp()
        } else {
            self.lo + u * (self.hi - self.lo)
        }
    }
}

/// The `[random]` section: `n` seeded samples of the random axes.
#[derive(Debug, Clone, PartialEq)]
pub struct RandomSpec {
    /// Number of samples (>= 1).
    pub n: usize,
    /// Seed of the generator.
    pub seed: u64,
    /// Uniform or Latin hypercube.
    pub sampling: Sampling,
    /// The axes drawn.
    pub axes: Vec<RandomAxis>,
}

pub(super) fn spec_error(key: &str, value: impl ToString, expected: &str) -> Error {
    Error::invalid(key, value, expected)
}

fn number(key: &str, v: &Value) -> Result<f64> {
    match v {
        Value::Float(f) if f.is_finite() => Ok(*f),
        Value::Integer(i) => Ok(*i as f64),
        other => Err(spec_error(key, other, "a finite number")),
    }
}

fn count(key: &str, v: &Value) -> Result<usize> {
    match v {
        Value::Integer(i) if *i >= 1 => Ok(*i as usize),
        other => Err(spec_error(key, other, "an integer >= 1")),
    }
}

/// `[a, b, n]` of a generator.
fn triple(key: &str, v: &Value) -> Result<(f64, f64, usize)> {
    match v.as_array().map(Vec::as_slice) {
        Some([a, b, n]) => Ok((number(key, a)?, number(key, b)?, count(key, n)?)),
        _ => Err(spec_error(key, v, "[start, stop, count]")),
    }
}

/// n evenly spaced values from a to b, both included (numpy's `linspace`); the last is exactly b.
pub fn linspace(a: f64, b: f64, n: usize) -> Vec<f64> {
    (0..n)
        .map(|i| {
            if n == 1 {
                a
            } else if i == n - 1 {
                b
            } else {
                a + (b - a) * i as f64 / (n - 1) as f64
            }
        })
        .collect()
}

/// The values of a grid axis: a list, `{ linspace = [a, b, n] }` or `{ logspace = [a, b, n] }`
/// (10^a .. 10^b, as numpy's `logspace`).
pub(super) fn axis_values(path: &str, v: &Value) -> Result<Vec<Value>> {
    let key = format!("axes.\"{path}\"");
    let values = match v {
        Value::Array(items) => items.clone(),
        Value::Table(t) if t.len() == 1 && t.contains_key("linspace") => {
            let (a, b, n) = triple(&format!("{key}.linspace"), &t["linspace"])?;
            linspace(a, b, n).into_iter().map(Value::Float).collect()
        }
        Value::Table(t) if t.len() == 1 && t.contains_key("logspace") => {
            let (a, b, n) = triple(&format!("{key}.logspace"), &t["logspace"])?;
            linspace(a, b, n).into_iter().map(|x| Value::Float(10f64.powf(x))).collect()
        }
        other => {
            return Err(spec_error(
                &key,
                other,
                "a list of values, { linspace = [a, b, n] } or { logspace = [a, b, n] }",
            ))
        }
    };
    if values.is_empty() {
        return Err(spec_error(&key, "[]", "at least one value"));
    }
    Ok(values)
}

fn random_axis(path: &str, v: &Value) -> Result<RandomAxis> {
    let key = format!("random.axes.\"{path}\"");
    let (range, log) = match v {
        Value::Array(_) => (v, false),
        Value::Table(t) if t.len() == 1 && t.contains_key("uniform") => (&t["uniform"], false),
        Value::Table(t) if t.len() == 1 && t.contains_key("loguniform") => (&t["loguniform"], true),
        other => return Err(spec_error(&key, other, "[lo, hi], { uniform = [lo, hi] } or { loguniform = [lo, hi] }")),
    };
    let (lo, hi) = match range.as_array().map(Vec::as_slice) {
        Some([lo, hi]) => (number(&key, lo)?, number(&key, hi)?),
        _ => return Err(spec_error(&key, range, "[lo, hi]")),
    };
    if lo >= hi || (log && lo <= 0.0) {
        let need = if log { "[lo, hi] with 0 < lo < hi" } else { "[lo, hi] with lo < hi" };
        return Err(spec_error(&key, range, need));
    }
    Ok(RandomAxis { path: path.to_string(), lo, hi, log })
}

pub(super) fn random_spec(v: &Value) -> Result<RandomSpec> {
    let t = v.as_table().ok_or_else(|| spec_error("random", v, "a table"))?;
    let mut spec = RandomSpec { n: 0, seed: 0, sampling: Sampling::Uniform, axes: Vec::new() };
    for (key, value) in t {
        match key.as_str() {
            "n" => spec.n = count("random.n", value)?,
            "seed" => {
                spec.seed = value
                    .as_integer()
                    .filter(|s| *s >= 0)
                    .ok_or_else(|| spec_error("random.seed", value, "an integer >= 0"))?
                    as u64
            }
            "sampling" => {
                spec.sampling = match value.as_str() {
                    Some("uniform") => Sampling::Uniform,
                    Some("latin_hypercube") => Sampling::LatinHypercube,
                    _ => return Err(spec_error("random.sampling", value, "\"uniform\" or \"latin_hypercube\"")),
                }
            }
            "axes" => {
                let axes =
                    value.as_table().ok_or_else(|| spec_error("random.axes", value, "a table of path = range"))?;
                spec.axes = axes.iter().map(|(p, r)| random_axis(p, r)).collect::<Result<_>>()?;
            }
            other => return Err(spec_error("random", other, "keys n, seed, sampling, axes")),
        }
    }
    if spec.n == 0 {
        return Err(spec_error("random.n", "(missing)", "an integer >= 1"));
    }
    if spec.axes.is_empty() {
        return Err(spec_error("random.axes", "(empty)", "at least one path = [lo, hi]"));
    }
    Ok(spec)
}
