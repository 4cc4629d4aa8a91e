use serde::{Deserialize, Serialize};

use std::borrow::Cow;

use fosmc_kernels::{
    dot_reversed, dot_reversed_pair, dot_reversed_pair_pushed, dot_reversed_pushed, far_sums, far_sums_pair, BLOCK,
};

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
///
/// **Full memory is summed in blocks** of [`BLOCK`] samples. For sample `k` of the block that starts at
/// sample `m`, `Σ_{j=0..k} w_j x_{k-j}` is the direct sum over the block's samples `m..=k` (at most
/// [`BLOCK`] lags) plus the block's far sum `Σ_{i<m} w_{k-i} x_i`, which is computed for all the block's
/// samples at once at its first sample (`fosmc_kernels::far_sums`). The far sums are the per-sample
/// direct sum's products (as fused multiply-adds), but one pass over the history serves 64 samples, so the
/// history and the weights are read once per block instead of once per sample: one operator sample costs
/// 0.13–0.2× what it did at 1e3–1e5 samples of history (criterion, side by side), where the per-sample
/// sums were bound by the L2 bandwidth. The order of the additions differs from a single dot product
/// (within rounding: ~1e-16 · Σ|w x|); the first block (`k < 64`) is summed exactly as before. The far sums derive from the history, so they are not
/// serialised: a restored operator recomputes them, bit for bit, at its next sample.
///
/// **Peek.** [`Convolution::peek`] gives the value the next push would return without changing anything.
/// The far sums of a block use only the history before its first sample, so they are computed at the end
/// of the push (or commit) that completes the previous block — before the block's first sample exists —
/// and a peek at any sample of the block reads them. The near sum is summed as if the sample had been
/// pushed (`fosmc_kernels::dot_reversed_pushed`, the same operations in the same order).
///
/// A window (short memory) keeps the per-sample direct sum: its far part slides with every sample.
#[derive(Debug, Clone, Serialize, Deserialize)]
pub(super) struct Convolution {
    alpha: f64,
    scale: f64,
    weights: Vec<f64>,
    /// Samples oldest first. With a window it is trimmed to the window in amortised O(1).
    history: Vec<f64>,
    window: Option<usize>,
    caputo: bool,
    initial: Option<f64>,
    #[serde(skip)]
    far: FarSums,
}

/// The far sums of one block (see [`Convolution`]): derived data, recomputed when missing.
#[derive(Debug, Clone)]
struct FarSums {
    /// The block's first sample `m`, if the sums are those of the current history.
    block: Option<usize>,
    sums: [f64; BLOCK],
}

impl Default for FarSums {
    fn default() -> Self {
        FarSums { block: None, sums: [0.0; BLOCK] }
    }
}

/// Equal operators and histories; the far sums are a function of those, so they are not compared.
impl PartialEq for Convolution {
    fn eq(&self, other: &Self) -> bool {
        self.alpha == other.alpha
            && self.scale == other.scale
            && self.weights == other.weights
            && self.history == other.history
            && self.window == other.window
            && self.caputo == other.caputo
            && self.initial == other.initial
    }
}

/// The first sample of the block that sample index `k` falls in.
#[inline]
fn block_start(k: usize) -> usize {
    k / BLOCK * BLOCK
}

impl Convolution {
    pub(super) fn new(alpha: f64, dt: f64, window: Option<usize>, caputo: bool) -> Self {
        let weights = match window {
            Some(l) => grunwald_letnikov_weights(alpha, l),
            None => Vec::new(),
        };
        Convolution {
            alpha,
            scale: dt.powf(-alpha),
            weights,
            history: Vec::new(),
            window,
            caputo,
            initial: None,
            far: FarSums::default(),
        }
    }

    /// Take sample x into the history (trimming a window, extending the weights) without summing.
    /// Always inlined: the controller's sample calls it once per operator, and the compiler's heuristics
    /// left it out of line as the crate grew (30 instructions a sample of the fractional methods).
    #[inline(always)]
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
                // The far sums of a block need the weights of its last sample's oldest lag.
                if self.weights.len() < self.history.len() + BLOCK {
                    let target = (2 * self.weights.len()).max(self.history.len() + BLOCK);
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

    /// What the history would hold for sample `x` (Caputo: `x - x_0`, with `x_0 = x` for the first).
    #[inline]
    fn value(&self, x: f64) -> f64 {
        let x0 = self.initial.unwrap_or(x);
        if self.caputo {
            x - x0
        } else {
            x
        }
    }

    #[inline]
    pub(super) fn push(&mut self, x: f64) -> f64 {
        self.take(x);
        let v = self.scale * self.sum();
        self.prepare_far();
        v
    }

    /// Take sample `x` as [`Convolution::push`] does, without summing (its value was peeked).
    #[inline]
    pub(super) fn commit(&mut self, x: f64) {
        self.take(x);
        self.prepare_far();
    }

    /// `[a.commit(xa), b.commit(xb)]`, with the far sums of the two in one pass (as [`Convolution::push_pair`]).
    #[inline]
    pub(super) fn commit_pair(a: &mut Convolution, b: &mut Convolution, xa: f64, xb: f64) {
        a.take(xa);
        b.take(xb);
        Convolution::prepare_far_pair(a, b);
    }

    /// The block of the next sample, if its sum needs far sums (full memory, past the first block).
    #[inline]
    fn next_far_block(&self) -> Option<usize> {
        let m = block_start(self.history.len());
        (self.window.is_none() && m > 0).then_some(m)
    }

    /// Make the far sums of the next sample's block exist (after the push that completes a block, or the
    /// first after a restore), so that a peek can read them.
    #[inline]
    fn prepare_far(&mut self) {
        if let Some(m) = self.next_far_block().filter(|&m| self.far.block != Some(m)) {
            far_sums(&self.weights, &self.history[..m], &mut self.far.sums);
            self.far.block = Some(m);
        }
    }

    /// [`Convolution::prepare_far`] of two operators, in one pass when they have the same weights and
    /// history length.
    #[inline]
    fn prepare_far_pair(a: &mut Convolution, b: &mut Convolution) {
        let (na, nb) = (
            a.next_far_block().filter(|&m| a.far.block != Some(m)),
            b.next_far_block().filter(|&m| b.far.block != Some(m)),
        );
        match (na, nb) {
            (Some(m), Some(n)) if m == n && a.alpha.to_bits() == b.alpha.to_bits() => {
                far_sums_pair(&a.weights, &a.history[..m], &b.history[..m], [&mut a.far.sums, &mut b.far.sums]);
                (a.far.block, b.far.block) = (Some(m), Some(m));
            }
            _ => {
                a.prepare_far();
                b.prepare_far();
            }
        }
    }

    /// The weights a sum over `n` lags needs: the operator's own (a state restored from outside may hold
    /// fewer than the pushes would have grown; then the series is computed for this sum).
    #[inline]
    fn weights_for(&self, n: usize) -> Cow<'_, [f64]> {
        if self.weights.len() >= n {
            Cow::Borrowed(&self.weights)
        } else {
            Cow::Owned(grunwald_letnikov_weights(self.alpha, n))
        }
    }

    /// The history before the next sample that the next sum reads, oldest first: the window's last
    /// `l - 1` samples, or for full memory the next sample's block so far.
    #[inline]
    fn near_before(&self) -> &[f64] {
        match self.window {
            Some(l) => &self.history[self.history.len().saturating_sub(l - 1)..],
            None => &self.history[block_start(self.history.len())..],
        }
    }

    /// The far sum of the next sample (0 where there is none): the prepared block's, or computed here for a
    /// state whose far sums do not exist (restored, or a block not yet reached by a commit).
    #[inline]
    fn far_of_next(&self) -> f64 {
        let Some(m) = self.next_far_block() else { return 0.0 };
        let k = self.history.len();
        if self.far.block == Some(m) {
            return self.far.sums[k - m];
        }
        let mut sums = [0.0; BLOCK];
        far_sums(&self.weights_for(m + BLOCK), &self.history[..m], &mut sums);
        sums[k - m]
    }

    /// What [`Convolution::push`]`(x)` would return, bit for bit, without changing anything.
    #[inline]
    pub(super) fn peek(&self, x: f64) -> f64 {
        let v = self.value(x);
        let older = self.near_before();
        let near = dot_reversed_pushed(&self.weights_for(older.len() + 1), older, v);
        match self.next_far_block() {
            None => self.scale * near,
            Some(_) => self.scale * (near + self.far_of_next()),
        }
    }

    /// `[a.peek(xa), b.peek(xb)]`, bit for bit, in one interleaved pass for two operators of one order and
    /// history length (as [`Convolution::push_pair`]).
    #[inline]
    pub(super) fn peek_pair(a: &Convolution, b: &Convolution, xa: f64, xb: f64) -> [f64; 2] {
        if a.alpha.to_bits() != b.alpha.to_bits() || a.window != b.window || a.history.len() != b.history.len() {
            return [a.peek(xa), b.peek(xb)];
        }
        let (older_a, older_b) = (a.near_before(), b.near_before());
        let [na, nb] =
            dot_reversed_pair_pushed(&a.weights_for(older_a.len() + 1), older_a, older_b, [a.value(xa), b.value(xb)]);
        match a.next_far_block() {
            None => [a.scale * na, b.scale * nb],
            Some(m) if a.far.block == Some(m) && b.far.block == Some(m) => {
                let k = a.history.len() - m;
                [a.scale * (na + a.far.sums[k]), b.scale * (nb + b.far.sums[k])]
            }
            Some(_) => [a.scale * (na + a.far_of_next()), b.scale * (nb + b.far_of_next())],
        }
    }

    /// The sum over the history taken so far (its newest sample at lag 0).
    #[inline]
    fn sum(&mut self) -> f64 {
        if self.window.is_some() {
            return dot_reversed(&self.weights, self.active());
        }
        let k = self.history.len() - 1;
        let m = block_start(k);
        let near = dot_reversed(&self.weights, &self.history[m..]);
        if m == 0 {
            return near;
        }
        if self.far.block != Some(m) {
            far_sums(&self.weights, &self.history[..m], &mut self.far.sums);
            self.far.block = Some(m);
        }
        near + self.far.sums[k - m]
    }

    /// `[a.push(xa), b.push(xb)]`, bit for bit, with both sums in one interleaved pass when the two
    /// operators have the same weights and history length (two joints of one controller).
    #[inline]
    pub(super) fn push_pair(a: &mut Convolution, b: &mut Convolution, xa: f64, xb: f64) -> [f64; 2] {
        a.take(xa);
        b.take(xb);
        if a.alpha.to_bits() != b.alpha.to_bits() || a.window != b.window || a.history.len() != b.history.len() {
            let out = [a.scale * a.sum(), b.scale * b.sum()];
            Convolution::prepare_far_pair(a, b);
            return out;
        }
        if a.window.is_some() {
            let [sa, sb] = dot_reversed_pair(&a.weights, a.active(), b.active());
            return [a.scale * sa, b.scale * sb];
        }
        let k = a.history.len() - 1;
        let m = block_start(k);
        let [na, nb] = dot_reversed_pair(&a.weights, &a.history[m..], &b.history[m..]);
        if m == 0 {
            Convolution::prepare_far_pair(a, b);
            return [a.scale * na, b.scale * nb];
        }
        if a.far.block != Some(m) || b.far.block != Some(m) {
            far_sums_pair(&a.weights, &a.history[..m], &b.history[..m], [&mut a.far.sums, &mut b.far.sums]);
            (a.far.block, b.far.block) = (Some(m), Some(m));
        }
        let out = [a.scale * (na + a.far.sums[k - m]), b.scale * (nb + b.far.sums[k - m])];
        Convolution::prepare_far_pair(a, b);
        out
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
        self.far.block = None;
    }

    pub(super) fn memory(&self) -> usize {
        match self.window {
            Some(l) => self.history.len().min(l),
            None => self.history.len(),
        }
    }
}
