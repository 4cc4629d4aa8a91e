//! Fractional-order operators D^α, online (one sample in, one sample out), SPEC §3.
//!
//! `α > 0` is a derivative, `α < 0` an integral (the surface of FISMSC uses D^(β-1), an integral of
//! order 1-β). The default is Grünwald–Letnikov with full memory and zero pre-history, which equals
//! Riemann–Liouville:
//!
//! ```text
//! D^α x(t_n) = dt^(-α) Σ_{j=0..n} w_j x_{n-j},   w_0 = 1,   w_j = w_{j-1} (1 - (α + 1)/j)
//! ```
//!
//! The options are a short memory window, the Caputo form (the paper's eq. 23), FOMCON's
//! band-limited Oustaloup approximation discretised by Tustin, and `fast_grunwald_letnikov`: the same
//! full-memory sum at constant cost per sample (a sum of exponentials for the old lags, `fast`).

mod fast;
mod grunwald;
mod oustaloup;
mod quadrature;

use serde::{Deserialize, Serialize};

use crate::error::{check, Error, Result};
use fast::FastConvolution;
use grunwald::Convolution;
pub use grunwald::{grunwald_letnikov_offline, grunwald_letnikov_weights};
use oustaloup::OustaloupFilter;

/// How D^α is evaluated.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum FractionalMethod {
    /// Grünwald–Letnikov, full memory, zero pre-history (= Riemann–Liouville). The default.
    #[default]
    GrunwaldLetnikov,
    /// Grünwald–Letnikov over the last `memory_length` samples only (the short-memory principle).
    ShortMemory,
    /// Caputo: for α > 0 the operator acts on `x - x(0)`, so a constant input gives 0. For α < 0 it is the
    /// Riemann–Liouville integral. With a step reference, `sign(s)` is constant at first, so the fractional
    /// reaching term `D^(1-β) sign(s)` vanishes and the step response of FISM/RFISM dies (see README).
    Caputo,
    /// Oustaloup's band-limited rational approximation of s^α (FOMCON `oustapp`), Tustin-discretised.
    Oustaloup,
    /// The full-memory Grünwald–Letnikov sum at constant cost and memory per sample: the last 64 lags
    /// directly, the older ones through a sum of 178 exponentials (within 1e-10 · Σ_j |w_j x_(n-j)| of the
    /// direct sum). Orders in (-1, 1).
    FastGrunwaldLetnikov,
}

impl FractionalMethod {
    /// Every variant, in the FMU enumeration's order.
    /// New variants are appended, so the FMU enumeration values of the others stay.
    pub const ALL: [FractionalMethod; 5] = [
        FractionalMethod::GrunwaldLetnikov,
        FractionalMethod::ShortMemory,
        FractionalMethod::Caputo,
        FractionalMethod::Oustaloup,
        FractionalMethod::FastGrunwaldLetnikov,
    ];

    /// Name as in configs and the FMU.
    pub fn name(self) -> &'static str {
        match self {
            FractionalMethod::GrunwaldLetnikov => "grunwald_letnikov",
            FractionalMethod::ShortMemory => "short_memory",
            FractionalMethod::Caputo => "caputo",
            FractionalMethod::Oustaloup => "oustaloup",
            FractionalMethod::FastGrunwaldLetnikov => "fast_grunwald_letnikov",
        }
    }

    /// Parse a name as [`FractionalMethod::name`] gives it; the error names `field` and lists the names.
    pub fn from_name(field: &str, name: &str) -> Result<Self> {
        FractionalMethod::ALL.into_iter().find(|m| m.name() == name).ok_or_else(|| {
            let names: Vec<&str> = FractionalMethod::ALL.iter().map(|m| m.name()).collect();
            Error::invalid(field, name, format!("one of {}", names.join(", ")))
        })
    }
}

/// Bytes of one `fast_grunwald_letnikov` operator, whatever its history length: 64 recursion weights,
/// a doubled ring of the last 64 samples and 178 exponential modes of three values each (decay,
/// coefficient, state), plus the struct (`FractionalDerivative` adds its order and the enum tag):
/// 726 · 8 + 168 = 5976 bytes on x86-64.
pub const FAST_GRUNWALD_LETNIKOV_BYTES: usize = FastConvolution::STATE_BYTES;

/// Settings of the fractional operators (SPEC §3). Defaults: full-memory GL; short memory of 1000
/// samples; Oustaloup band [1e-3, 1e3] rad/s, order N = 5.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct FractionalConfig {
    /// Which discretisation.
    pub method: FractionalMethod,
    /// Window length L_m in samples for [`FractionalMethod::ShortMemory`] (the current sample included).
    pub memory_length: usize,
    /// Lower edge ω_b of the Oustaloup band [rad/s].
    pub oustaloup_low: f64,
    /// Upper edge ω_h of the Oustaloup band [rad/s].
    pub oustaloup_high: f64,
    /// Oustaloup order N (2N + 1 zero/pole pairs).
    pub oustaloup_order: usize,
    /// With [`FractionalMethod::FastGrunwaldLetnikov`]: the Caputo form (for α > 0 act on `x - x(0)`),
    /// as [`FractionalMethod::Caputo`] is for the direct sum. Default false (Riemann–Liouville).
    pub fast_caputo: bool,
}

impl Default for FractionalConfig {
    fn default() -> Self {
        FractionalConfig {
            method: FractionalMethod::GrunwaldLetnikov,
            memory_length: 1000,
            oustaloup_low: 1e-3,
            oustaloup_high: 1e3,
            oustaloup_order: 5,
            fast_caputo: false,
        }
    }
}

impl FractionalConfig {
    /// Check the fields that matter for the chosen method (`dt` is the sample time the operators run at).
    pub fn validate(&self, dt: f64) -> Result<()> {
        match self.method {
            FractionalMethod::ShortMemory if self.memory_length == 0 || self.memory_length > MAX_MEMORY_LENGTH => {
                Err(Error::invalid(
                    "fractional.memory_length",
                    self.memory_length,
                    format!("an integer in 1..={MAX_MEMORY_LENGTH}"),
                ))
            }
            FractionalMethod::Oustaloup => {
                check::positive("fractional.oustaloup_low", self.oustaloup_low)?;
                check::positive("fractional.oustaloup_high", self.oustaloup_high)?;
                if self.oustaloup_high <= self.oustaloup_low {
                    return Err(Error::invalid(
                        "fractional.oustaloup_high",
                        self.oustaloup_high,
                        format!("a frequency above oustaloup_low = {}", self.oustaloup_low),
                    ));
                }
                let nyquist = std::f64::consts::PI / dt;
                if self.oustaloup_high >= nyquist {
                    return Err(Error::invalid(
                        "fractional.oustaloup_high",
                        self.oustaloup_high,
                        format!("a frequency below the Nyquist frequency π/dt = {nyquist:.1} rad/s"),
                    ));
                }
                if self.oustaloup_order == 0 || self.oustaloup_order > 50 {
                    return Err(Error::invalid(
                        "fractional.oustaloup_order",
                        self.oustaloup_order,
                        "an integer in 1..=50",
                    ));
                }
                Ok(())
            }
            _ => Ok(()),
        }
    }
}

/// Largest short-memory window (samples): the window's history is kept twice over.
pub const MAX_MEMORY_LENGTH: usize = 10_000_000;

// One kernel per operator: its size does not matter, and boxing the convolution, the common case, would
// put an indirection in every sample's inner loop.
#[allow(clippy::large_enum_variant)]
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
enum Kernel {
    Convolution(Convolution),
    Oustaloup(OustaloupFilter),
    Fast(FastConvolution),
}

/// An online fractional operator D^α: push one sample, get D^α at that sample (the current sample is
/// included, w_0 = 1). Zero pre-history: before the first push the signal is taken as 0.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct FractionalDerivative {
    order: f64,
    kernel: Kernel,
}

impl FractionalDerivative {
    /// D^order at sample time `dt`, evaluated as `config` says.
    pub fn new(order: f64, dt: f64, config: &FractionalConfig) -> Result<Self> {
        check::finite("fractional order", order)?;
        check::positive("sample_time", dt)?;
        config.validate(dt)?;
        let kernel = match config.method {
            FractionalMethod::GrunwaldLetnikov => Kernel::Convolution(Convolution::new(order, dt, None, false)),
            FractionalMethod::ShortMemory => {
                Kernel::Convolution(Convolution::new(order, dt, Some(config.memory_length), false))
            }
            FractionalMethod::Caputo => Kernel::Convolution(Convolution::new(order, dt, None, order > 0.0)),
            FractionalMethod::Oustaloup => {
                if !(order > -1.0 && order < 1.0) {
                    return Err(Error::invalid(
                        "fractional order",
                        order,
                        "an order in (-1, 1) for the Oustaloup approximation",
                    ));
                }
                Kernel::Oustaloup(OustaloupFilter::new(
                    order,
                    dt,
                    config.oustaloup_low,
                    config.oustaloup_high,
                    config.oustaloup_order,
                ))
            }
            FractionalMethod::FastGrunwaldLetnikov => {
                if !(order > -1.0 && order < 1.0) {
                    return Err(Error::invalid(
                        "fractional order",
                        order,
                        "an order in (-1, 1) for fast_grunwald_letnikov",
                    ));
                }
                Kernel::Fast(FastConvolution::new(order, dt, order > 0.0 && config.fast_caputo))
            }
        };
        Ok(FractionalDerivative { order, kernel })
    }

    /// The order α.
    pub fn order(&self) -> f64 {
        self.order
    }

    /// Push sample `x_n` and return D^α x at t_n.
    #[inline]
    pub fn push(&mut self, x: f64) -> f64 {
        match &mut self.kernel {
            Kernel::Convolution(c) => c.push(x),
            Kernel::Oustaloup(f) => f.push(x),
            Kernel::Fast(f) => f.push(x),
        }
    }

    /// `[a.push(xa), b.push(xb)]`, bit for bit. Two full-memory (or equally windowed) Grünwald–Letnikov
    /// operators of one order and history length — the two joints of a controller — are summed in one
    /// interleaved pass, about twice the throughput of two pushes (the `fosmc-kernels` crate).
    #[inline]
    pub fn push_pair(a: &mut FractionalDerivative, b: &mut FractionalDerivative, xa: f64, xb: f64) -> [f64; 2] {
        match (&mut a.kernel, &mut b.kernel) {
            (Kernel::Convolution(p), Kernel::Convolution(q)) => Convolution::push_pair(p, q, xa, xb),
            _ => [a.push(xa), b.push(xb)],
        }
    }

    /// What [`FractionalDerivative::push`]`(x)` would return, bit for bit, without changing the operator:
    /// a controller computes its outputs from the inputs first and takes the sample later (direct
    /// feedthrough in an FMU), with [`FractionalDerivative::commit`].
    #[inline]
    pub fn peek(&self, x: f64) -> f64 {
        match &self.kernel {
            Kernel::Convolution(c) => c.peek(x),
            Kernel::Oustaloup(f) => f.peek(x),
            Kernel::Fast(f) => f.peek(x),
        }
    }

    /// `[a.peek(xa), b.peek(xb)]`, bit for bit, in one interleaved pass where [`FractionalDerivative::push_pair`]
    /// has one; the values `push_pair(a, b, xa, xb)` would return.
    #[inline]
    pub fn peek_pair(a: &FractionalDerivative, b: &FractionalDerivative, xa: f64, xb: f64) -> [f64; 2] {
        match (&a.kernel, &b.kernel) {
            (Kernel::Convolution(p), Kernel::Convolution(q)) => Convolution::peek_pair(p, q, xa, xb),
            _ => [a.peek(xa), b.peek(xb)],
        }
    }

    /// Take sample `x` whose value was peeked: the operator ends as [`FractionalDerivative::push`]`(x)`
    /// leaves it, without the sums the state does not need (the Grünwald–Letnikov sums, the fast
    /// operator's direct sum).
    #[inline]
    pub fn commit(&mut self, x: f64) {
        match &mut self.kernel {
            Kernel::Convolution(c) => c.commit(x),
            Kernel::Oustaloup(f) => {
                f.push(x);
            }
            Kernel::Fast(f) => f.commit(x),
        }
    }

    /// `a.commit(xa)` and `b.commit(xb)`, the far sums of a full-memory pair in one pass.
    #[inline]
    pub fn commit_pair(a: &mut FractionalDerivative, b: &mut FractionalDerivative, xa: f64, xb: f64) {
        match (&mut a.kernel, &mut b.kernel) {
            (Kernel::Convolution(p), Kernel::Convolution(q)) => Convolution::commit_pair(p, q, xa, xb),
            _ => {
                a.commit(xa);
                b.commit(xb);
            }
        }
    }

    /// Forget the history (back to zero pre-history), e.g. at the start of a trial.
    pub fn reset(&mut self) {
        match &mut self.kernel {
            Kernel::Convolution(c) => c.reset(),
            Kernel::Oustaloup(f) => f.reset(),
            Kernel::Fast(f) => f.reset(),
        }
    }

    /// Whether `self` is the operator `reference` describes — the same order and discretisation, its
    /// coefficients included — whatever history it holds. Checks a deserialised operator against one
    /// built from the configuration.
    pub fn same_operator_as(&self, reference: &FractionalDerivative) -> bool {
        self.order.to_bits() == reference.order.to_bits()
            && match (&self.kernel, &reference.kernel) {
                (Kernel::Convolution(a), Kernel::Convolution(b)) => a.same_operator_as(b),
                (Kernel::Oustaloup(a), Kernel::Oustaloup(b)) => a.same_operator_as(b),
                (Kernel::Fast(a), Kernel::Fast(b)) => a.same_operator_as(b),
                _ => false,
            }
    }

    /// Number of samples the operator currently remembers (the filter order for Oustaloup).
    pub fn memory(&self) -> usize {
        match &self.kernel {
            Kernel::Convolution(c) => c.memory(),
            Kernel::Oustaloup(f) => f.sections(),
            Kernel::Fast(f) => f.memory(),
        }
    }
}

#[cfg(test)]
mod tests;
#[cfg(test)]
mod tests_fast;
