//! Full-memory Grünwald–Letnikov at constant cost per sample: `fast_grunwald_letnikov`.
//!
//! The operator computes the same sum as [`super::grunwald`]'s full-memory convolution,
//!
//! ```text
//! D^α x(t_n) = dt^(-α) Σ_{j=0..n} w_j x_{n-j},   w_0 = 1,   w_j = w_{j-1} (1 - (α + 1)/j)        (1)
//! ```
//!
//! split into a recent part `j < J` (J = [`DIRECT`] = 64), summed directly with the exact recursion weights
//! of (1), and a tail `j ≥ J`, where the weights are replaced by a sum of exponentials.
//!
//! **The tail.** For j ≥ 1 and α > -1, `w_j = Γ(j - α) / (Γ(-α) Γ(j + 1)) = B(j - α, 1 + α) / (Γ(-α) Γ(1 + α))`,
//! and with `Γ(-α) Γ(1 + α) = -π / sin πα` and `t = e^{-u}` in the Beta integral,
//!
//! ```text
//! w_j = -(sin πα / π) ∫_0^∞ e^{-(j - α) u} (1 - e^{-u})^α du                                      (2)
//! ```
//!
//! — the Laplace transform of a measure of one sign (negative for 0 < α < 1, positive for -1 < α < 0,
//! zero at α = 0, where w_j = 0 for j ≥ 1). A quadrature `Σ_k ω_k f(u_k)` of (2) gives
//! `w_j ≈ Σ_k A_k e^{-j u_k}` with all `A_k` of that one sign, so the tail becomes
//!
//! ```text
//! Σ_{j ≥ J} w_j x_{n-j} ≈ Σ_k C_k y_k(n),   C_k = A_k e^{-J u_k},   y_k(n) = e^{-u_k} y_k(n-1) + x_{n-J}   (3)
//! ```
//!
//! O(K) work per sample and O(K + J) memory, whatever the history length. Because every `A_k` has the sign
//! of the measure, a relative error ε of every tail weight gives an error of at most
//! `ε Σ_{j ≥ J} |w_j x_{n-j}|` — no cancellation between exponentials can amplify it.
//!
//! **The quadrature of (2)** (the route of Lubich & Schädle 2002, *Fast convolution for nonreflecting
//! boundary conditions*, SIAM J. Sci. Comput. 24; and Jiang, Zhang, Zhang & Zhang 2017, *Fast evaluation
//! of the Caputo fractional derivative and its applications to fractional diffusion equations*, Commun.
//! Comput. Phys. 21, who build the sum of exponentials from Gauss–Jacobi and Gauss–Legendre rules on
//! dyadic/logarithmic panels):
//! - on `[0, u_0]`, `u_0` = [`U0`] = 1e-12, the factor `u^α` is singular (α < 0) or has a singular
//!   derivative (α > 0); with `v = u^(1+α)` the integrand becomes
//!   `e^{-(j-α) u} ((1 - e^{-u}) / u)^α / (1 + α) dv`, smooth for `j u_0 ≪ 1`, and an
//!   [`SINGULAR_POINTS`]-point Gauss–Legendre rule in v is used;
//! - on `[u_0, u_max]` the integrand in `s = ln u` is `e^{-(j-α) e^s} (1 - e^{-e^s})^α e^s ds`, analytic
//!   and bounded in the strip `|Im s| < π/2` (where `Re e^s > 0`). Gauss–Legendre panels of width
//!   [`PANEL_WIDTH`] = 2 in s with [`PANEL_POINTS`] points each converge like `ρ^(-2m)`, `ρ = π/2 + √(π²/4 + 1)
//!   ≈ 3.43` (Bernstein ellipse of the strip): ≈ 1e-13 for m = 12 (times the size of the integrand);
//! - above `u_max` (`s = ln u_0 + 14 · 2 ≈ 0.37`, u ≈ 1.45) the rest of (2) is below `e^{-(J - α) u_max} < 1e-39`
//!   of w_J: nothing.
//!
//! K = 10 + 12 · 14 = 178 exponentials. A trapezoid rule in s (the other classic choice) would converge
//! only to first order here, because the cut at u_0 is not a smooth end. The weights of the quadrature
//! are checked against the recursion weights (1) for every lag j in [J, 2e7] (log-spaced above 1e4):
//! measured relative error ≤ 9.3e-12 for α ∈ [-0.95, 0.99] (largest for α → 1, where the integrand of (2)
//! is largest near u ~ 1/j), and the operator against the direct sum at 1e3..1e6 samples of history
//! within `1e-10 · Σ_j |w_j x_{n-j}|` (the issue's bound; see `tests_fast.rs`). Near α = -1 the mass of
//! (2) concentrates at u = 0 and the rule in v, exact only to first order in `j u_0`, degrades like
//! `j · 1e-15`: at α = -0.99 the weight error is 7e-12 at j = 1e4 and 7.6e-10 at j = 1e6.
//!
//! **Rounding.** `e^{-u_k}` for tiny `u_k` is `1 - u_k` to within 1e-16 absolute, i.e. `u_k` would only be
//! known to a relative 1e-16/u_k (1e-4 at u_k = 1e-12!), which would shift the weights of lags
//! `j ~ 1/u_k` by a relative `j · 1e-16`. So each mode stores `d_k = 1 - e^{-u_k} = -expm1(-u_k)` (full
//! relative precision) and updates `y ← (y - d_k y) + x`: the recursion (3) with the exact node. The
//! remaining rounding is ≈ ε per update and mode; the tests bound the total: ≤ 6.4e-13 · Σ_j |w_j x_{n-j}|
//! after 1e6 samples.
//!
//! **Range.** α ∈ (-1, 1) (the representation (2) needs α > -1; the controllers use α = ±(1 - β)).
//! The rule on [0, u_0] resolves `e^{-j u}` for lags up to ~1e-2/u_0 = 1e10 samples (116 days at 1 ms);
//! beyond that the weights of those lags are approximated less well (they are below `j^(-1-α)/Γ(1-α)`
//! ≈ 1e-10 of |w_1| there for α ≥ 0). Tested up to 2e7 lags (weights) and 1e6 samples (operator).
//!
//! **Caputo** (α > 0): the operator acts on `x - x(0)` exactly like the direct convolution.
//!
//! **Memory**: [`FastConvolution::STATE_BYTES`]: K modes + a doubled ring of J samples + the constant
//! coefficients (J weights and 2K node values), independent of the history length.

use serde::{Deserialize, Serialize};

use super::grunwald::grunwald_letnikov_weights;
use super::quadrature::gauss_legendre;
use fosmc_kernels::{dot_reversed, dot_reversed_pushed, update_modes};

/// Lags summed directly with the recursion weights (the current sample included).
pub(super) const DIRECT: usize = 64;
/// Split point u_0 of the integral (2) between the singular rule and the log panels.
const U0: f64 = 1e-12;
/// Gauss–Legendre points of the rule in v = u^(1+α) on [0, u_0].
const SINGULAR_POINTS: usize = 10;
/// Width of each Gauss–Legendre panel in s = ln u.
const PANEL_WIDTH: f64 = 2.0;
/// Points per panel.
const PANEL_POINTS: usize = 12;
/// Panels above u_0: from ln 1e-12 ≈ -27.6 to ≈ 0.37.
const PANELS: usize = 14;
/// Number of exponentials K.
pub(super) const MODES: usize = SINGULAR_POINTS + PANEL_POINTS * PANELS;

/// The sum-of-exponentials approximation of the GL weights: `w_j ≈ Σ_k amplitude_k e^{-j u_k}` for
/// j ≥ [`DIRECT`]. Returns `(u_k, A_k)`; empty for α = 0 (no tail: w_j = 0 for j ≥ 1).
pub(super) fn exponential_sum(alpha: f64) -> Vec<(f64, f64)> {
    let sign = -(std::f64::consts::PI * alpha).sin() / std::f64::consts::PI;
    if alpha == 0.0 {
        return Vec::new();
    }
    let mut terms = Vec::with_capacity(MODES);
    // [0, u_0]: v = u^(1+α), dv = (1+α) u^α du.
    let (x, w) = gauss_legendre(SINGULAR_POINTS);
    let v0 = U0.powf(1.0 + alpha);
    for (xi, wi) in x.iter().zip(&w) {
        let v = 0.5 * v0 * (1.0 + xi);
        let u = v.powf(1.0 / (1.0 + alpha));
        let g = (-(-u).exp_m1() / u).powf(alpha);
        terms.push((u, sign * 0.5 * v0 * wi * (alpha * u).exp() * g / (1.0 + alpha)));
    }
    // [u_0, u_max]: s = ln u, du = u ds.
    let (x, w) = gauss_legendre(PANEL_POINTS);
    let s0 = U0.ln();
    for p in 0..PANELS {
        let a = s0 + p as f64 * PANEL_WIDTH;
        for (xi, wi) in x.iter().zip(&w) {
            let u = (a + 0.5 * PANEL_WIDTH * (1.0 + xi)).exp();
            let f = (-(-u).exp_m1()).powf(alpha) * u * (alpha * u).exp();
            terms.push((u, sign * 0.5 * PANEL_WIDTH * wi * f));
        }
    }
    terms
}

/// Online full-memory GL at O(1) cost: the direct sum over the last [`DIRECT`] lags plus the
/// exponential modes (3) for the rest (module documentation).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub(super) struct FastConvolution {
    alpha: f64,
    scale: f64,
    caputo: bool,
    /// x(0), once the first sample is in (Caputo subtracts it).
    initial: Option<f64>,
    /// w_0 .. w_(J-1) by the recursion (1).
    weights: Vec<f64>,
    /// d_k = 1 - e^{-u_k}.
    decay: Vec<f64>,
    /// C_k = A_k e^{-J u_k}.
    coefficients: Vec<f64>,
    /// y_k(n) of (3).
    modes: Vec<f64>,
    /// The last J samples, each stored at `i` and `i + J` (i = n mod J), so that the window is one slice.
    recent: Vec<f64>,
    /// Samples pushed since the start (or the last reset).
    count: u64,
}

impl FastConvolution {
    /// Bytes of the whole operator (its heap vectors and the struct), independent of the history length:
    /// J weights + 2J ring + 3K mode values (d, C, y), plus the struct itself.
    pub(super) const STATE_BYTES: usize =
        (DIRECT + 2 * DIRECT + 3 * MODES) * std::mem::size_of::<f64>() + std::mem::size_of::<FastConvolution>();

    /// `alpha` must lie in (-1, 1) (checked by the caller).
    pub(super) fn new(alpha: f64, dt: f64, caputo: bool) -> Self {
        let terms = exponential_sum(alpha);
        let decay = terms.iter().map(|&(u, _)| -(-u).exp_m1()).collect();
        let coefficients = terms.iter().map(|&(u, a)| a * (-(DIRECT as f64) * u).exp()).collect();
        FastConvolution {
            alpha,
            scale: dt.powf(-alpha),
            caputo,
            initial: None,
            weights: grunwald_letnikov_weights(alpha, DIRECT),
            decay,
            coefficients,
            modes: vec![0.0; terms.len()],
            recent: vec![0.0; 2 * DIRECT],
            count: 0,
        }
    }

    #[inline]
    pub(super) fn push(&mut self, x: f64) -> f64 {
        let (i, tail) = self.take(x);
        let direct = dot_reversed(&self.weights, &self.recent[i + 1..i + 1 + DIRECT]);
        self.scale * (direct + tail)
    }

    /// Sample `x` into the ring and the modes, as [`FastConvolution::push`] takes it, without the direct
    /// sum (its value was peeked).
    #[inline]
    pub(super) fn commit(&mut self, x: f64) {
        self.take(x);
    }

    /// Write `x` into the ring and update the modes with the sample that leaves it; returns the ring
    /// position written and the modes' sum.
    #[inline]
    fn take(&mut self, x: f64) -> (usize, f64) {
        let x0 = *self.initial.get_or_insert(x);
        let v = if self.caputo { x - x0 } else { x };
        let i = (self.count % DIRECT as u64) as usize;
        // x_(n-J) leaves the direct window (0 during the first J samples: zero pre-history keeps y = 0).
        let leaving = self.recent[i];
        self.recent[i] = v;
        self.recent[i + DIRECT] = v;
        self.count += 1;
        (i, self.update_tail(leaving))
    }

    /// What [`FastConvolution::push`]`(x)` would return, bit for bit, without changing anything: the
    /// direct sum as if `x` had entered the ring, the modes updated in a copy on the stack.
    #[inline]
    pub(super) fn peek(&self, x: f64) -> f64 {
        let x0 = self.initial.unwrap_or(x);
        let v = if self.caputo { x - x0 } else { x };
        let i = (self.count % DIRECT as u64) as usize;
        let direct = dot_reversed_pushed(&self.weights, &self.recent[i + 1..i + DIRECT], v);
        let mut modes = [0.0; MODES];
        let modes = &mut modes[..self.modes.len()];
        modes.copy_from_slice(&self.modes);
        self.scale * (direct + update_modes(&self.decay, &self.coefficients, modes, self.recent[i]))
    }

    /// y_k ← (y_k - d_k y_k) + x_(n-J) for every mode, then Σ_k C_k y_k (fixed order: `fosmc-kernels`).
    #[inline]
    fn update_tail(&mut self, leaving: f64) -> f64 {
        update_modes(&self.decay, &self.coefficients, &mut self.modes, leaving)
    }

    /// Same α, scale, Caputo flag and coefficients (bit for bit, so tampered coefficients are refused),
    /// and a state of the right shape: K modes, a ring whose two copies agree, and x(0) known iff samples
    /// were pushed.
    pub(super) fn same_operator_as(&self, reference: &FastConvolution) -> bool {
        let ring_ok = self.recent.len() == 2 * DIRECT && self.recent[..DIRECT] == self.recent[DIRECT..];
        self.alpha.to_bits() == reference.alpha.to_bits()
            && self.scale.to_bits() == reference.scale.to_bits()
            && self.caputo == reference.caputo
            && bits_equal(&self.weights, &reference.weights)
            && bits_equal(&self.decay, &reference.decay)
            && bits_equal(&self.coefficients, &reference.coefficients)
            && self.modes.len() == reference.modes.len()
            && ring_ok
            && self.initial.is_some() == (self.count > 0)
    }

    pub(super) fn reset(&mut self) {
        self.modes.iter_mut().for_each(|y| *y = 0.0);
        self.recent.iter_mut().for_each(|x| *x = 0.0);
        self.count = 0;
        self.initial = None;
    }

    /// Samples of history it stands for (the operator itself holds J samples and K modes).
    pub(super) fn memory(&self) -> usize {
        usize::try_from(self.count).unwrap_or(usize::MAX)
    }
}

fn bits_equal(a: &[f64], b: &[f64]) -> bool {
    a.len() == b.len() && a.iter().zip(b).all(|(x, y)| x.to_bits() == y.to_bits())
}
