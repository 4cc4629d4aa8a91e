//! The RBF network that estimates the lumped uncertainty f(x) of eq. (8), and its adaptive law (eq. 14).

use serde::{Deserialize, Serialize};

use crate::error::{check, Error, Result};

/// One 2-m-1 Gaussian RBF network (eq. 9–11): input `x = [e, ė]`, centres `(c_j, c_j)`, common width `b`,
/// `h_j = exp(-‖x - c_j‖² / (2 b²))`, output `f̂ = Wᵀ h`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct RbfNetwork {
    centres: Vec<f64>,
    inv_two_b2: f64,
    weights: Vec<f64>,
}

impl RbfNetwork {
    /// A network with the given scalar centres (each used for both inputs) and width; weights start at 0.
    pub fn new(centres: &[f64], width: f64) -> Result<Self> {
        if centres.is_empty() {
            return Err(Error::invalid("rbf_centres", "[]", "at least one centre"));
        }
        for (j, c) in centres.iter().enumerate() {
            check::finite(&format!("rbf_centres[{j}]"), *c)?;
        }
        check::positive("rbf_width", width)?;
        Ok(RbfNetwork {
            centres: centres.to_vec(),
            inv_two_b2: 1.0 / (2.0 * width * width),
            weights: vec![0.0; centres.len()],
        })
    }

    /// h_j(x), eq. (9), for centre `c`.
    #[inline]
    fn activation(&self, x: [f64; 2], c: f64) -> f64 {
        let (d0, d1) = (x[0] - c, x[1] - c);
        (-(d0 * d0 + d1 * d1) * self.inv_two_b2).exp()
    }

    /// The hidden-layer outputs h_j(x), eq. (9).
    pub fn hidden(&self, x: [f64; 2]) -> Vec<f64> {
        self.centres.iter().map(|&c| self.activation(x, c)).collect()
    }

    /// f̂(x) = Wᵀ h(x) with the current weights (eq. 11), then the adaptive law of eq. (14) by one explicit
    /// Euler step, `W ← W + dt Γ h s` (SPEC §3: the output uses W before the update).
    pub fn output_then_adapt(&mut self, x: [f64; 2], s: f64, gain: f64, dt: f64) -> f64 {
        let step = dt * gain * s;
        let mut f = 0.0;
        for j in 0..self.weights.len() {
            let h = self.activation(x, self.centres[j]);
            f += self.weights[j] * h;
            self.weights[j] += step * h;
        }
        f
    }

    /// f̂(x) with the current weights, no adaptation.
    pub fn output(&self, x: [f64; 2]) -> f64 {
        self.weights.iter().zip(&self.centres).map(|(w, &c)| w * self.activation(x, c)).sum()
    }

    /// The weights W.
    pub fn weights(&self) -> &[f64] {
        &self.weights
    }

    /// Zero the weights (start of a trial, unless the weights are kept across trials).
    pub fn reset(&mut self) {
        self.weights.iter_mut().for_each(|w| *w = 0.0);
    }
}
