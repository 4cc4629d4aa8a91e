use serde::{Deserialize, Serialize};

use fosmc_kernels::{dot_reversed, dot_reversed_pair};

/// Grünwald–Letnikov weights w_0..w_{n-1} by the recursion `w_j = w_{j-1} (1 - (α + 1)/j)` (SPEC §3: the
/// recursion, not Gamma ratios, so no overflow for long histories).
pub fn grunwald_letnikov_weights(alpha: f64, n: usize) -> Vec<f64> {
    let mut w = Vec::with_capacity(n);
    extend_weights(&mut w, alpha, n);
    w
}

fn extend_weights(w: &mut Vec<f64>, alpha: f64, n: usize) {
    if w.is_empty() && n > 0 {
        w.push(1.0);
    }
    while w.len() < n {
        let j = w.len() as f64;
        let prev = w[w.len() - 1];
        w.push(prev * (1.0 - (alpha + 1.0) / j));
    }
}

/// Offline full-memory GL of a whole sampled signal, by the plain double loop (a reference for tests).
pub fn grunwald_letnikov_offline(alpha: f64, dt: f64, x: &[f64]) -> Vec<f64> {
    let w = grunwald_letnikov_weights(alpha, x.len());
    let scale = dt.powf(-alpha);
    (0..x.len()).map(|n| scale * (0..=n).map(|j| w[j] * x[n - j]).sum::<f64>()).collect()
}

/// Online GL convolution with full memory or a window, optionally on `x - x_0` (Caputo, α > 0).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub(super) struct Convolution {
    alpha: f64,
    scale: f64,
    weights: Vec<f64>,
    /// Samples oldest first. With a window it is trimmed to the window in amortised O(1).
    history: Vec<f64>,
    window: Option<usize>,
    caputo: bool,
    initial: Option<f64>,
}

impl Convolution {
    pub(super) fn new(alpha: f64, dt: f64, window: Option<usize>, caputo: bool) -> Self {
        let weights = match window {
            Some(l) => grunwald_letnikov_weights(alpha, l),
            None => Vec::new(),
        };
        Convolution { alpha, scale: dt.powf(-alpha), weights, history: Vec::new(), window, caputo, initial: None }
    }

    /// Take sample x into the history (trimming a window, extending the weights) without summing.
    #[inline]
    fn take(&mut self, x: f64) {
        let x0 = *self.initial.get_or_insert(x);
        let v = if self.caputo { x - x0 } else { x };
        self.history.push(v);
        match self.window {
            Some(l) => {
                if self.history.len() >= 2 * l {
                    // Keep the last l - 1 samples plus room; amortised O(1) per push.
                    let cut = self.history.len() - l;
                    self.history.drain(..cut);
                }
            }
            None => {
                if self.weights.len() < self.history.len() {
                    let target = (2 * self.weights.len()).max(self.history.len()).max(64);
                    extend_weights(&mut self.weights, self.alpha, target);
                }
            }
        }
    }

    /// The samples the sum runs over, oldest first.
    #[inline]
    fn active(&self) -> &[f64] {
        match self.window {
            Some(l) => &self.history[self.history.len().saturating_sub(l)..],
            None => &self.history[..],
        }
    }

    #[inline]
    pub(super) fn push(&mut self, x: f64) -> f64 {
        self.take(x);
        self.scale * dot_reversed(&self.weights, self.active())
    }

    /// `[a.push(xa), b.push(xb)]`, bit for bit, with both sums in one interleaved pass when the two
    /// operators have the same weights and history length (two joints of one controller).
    #[inline]
    pub(super) fn push_pair(a: &mut Convolution, b: &mut Convolution, xa: f64, xb: f64) -> [f64; 2] {
        a.take(xa);
        b.take(xb);
        let (ha, hb) = (a.active(), b.active());
        if a.alpha.to_bits() == b.alpha.to_bits() && a.window == b.window && ha.len() == hb.len() {
            let [sa, sb] = dot_reversed_pair(&a.weights, ha, hb);
            [a.scale * sa, b.scale * sb]
        } else {
            [a.scale * dot_reversed(&a.weights, ha), b.scale * dot_reversed(&b.weights, hb)]
        }
    }

    /// Same α, scale, window and Caputo flag, and weights that are the GL series (all of the window's, or
    /// a prefix for full memory), with a history the window can hold.
    pub(super) fn same_operator_as(&self, reference: &Convolution) -> bool {
        let weights_ok = match self.window {
            Some(l) => self.weights == reference.weights && self.history.len() < 2 * l,
            None => self.weights == grunwald_letnikov_weights(self.alpha, self.weights.len()),
        };
        self.alpha.to_bits() == reference.alpha.to_bits()
            && self.scale.to_bits() == reference.scale.to_bits()
            && self.window == reference.window
            && self.caputo == reference.caputo
            && self.initial.is_some() != self.history.is_empty()
            && weights_ok
    }

    pub(super) fn reset(&mut self) {
        self.history.clear();
        self.initial = None;
    }

    pub(super) fn memory(&self) -> usize {
        match self.window {
            Some(l) => self.history.len().min(l),
            None => self.history.len(),
        }
    }
}
