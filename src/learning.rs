//! Iterative learning across trials: the "iterative" in every method (SPEC §3).

use serde::{Deserialize, Serialize};

use crate::linalg::Vec2;

/// Acceleration-level P-type learning on the method's own surface:
/// `a_ff,k(t_n) = a_ff,k-1(t_n) + L s_(k-1)(t_n)`, `a_ff,1 = 0`, applied between trials. Since
/// `s = c e + ė`, this is a PD-type update on the error.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct IterativeLearning {
    gain: f64,
    feedforward: Vec<Vec2>,
    surface: Vec<Vec2>,
}

impl IterativeLearning {
    /// Learning over trials of `samples` samples with gain `L` [1/s].
    pub fn new(gain: f64, samples: usize) -> Self {
        IterativeLearning { gain, feedforward: vec![[0.0; 2]; samples], surface: vec![[0.0; 2]; samples] }
    }

    /// Samples per trial (0: no learning, e.g. one endless trial).
    pub fn samples(&self) -> usize {
        self.feedforward.len()
    }

    /// a_ff,k(t_n) for the running trial (0 beyond the trial's length).
    #[inline]
    pub fn feedforward(&self, n: usize) -> Vec2 {
        self.feedforward.get(n).copied().unwrap_or([0.0; 2])
    }

    /// Remember s_k(t_n) for the next update.
    #[inline]
    pub fn record(&mut self, n: usize, s: Vec2) {
        if let Some(slot) = self.surface.get_mut(n) {
            *slot = s;
        }
    }

    /// End of a trial: `a_ff ← a_ff + L s`, and clear the recorded surface (a sample that a shortened
    /// trial never reached contributes 0).
    pub fn end_trial(&mut self) {
        for (ff, s) in self.feedforward.iter_mut().zip(self.surface.iter_mut()) {
            ff[0] += self.gain * s[0];
            ff[1] += self.gain * s[1];
            *s = [0.0; 2];
        }
    }

    /// The whole learned feed-forward, one entry per sample.
    pub fn profile(&self) -> &[Vec2] {
        &self.feedforward
    }
}
