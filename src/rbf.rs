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

    /// What [`RbfNetwork::output_then_adapt`] returns, without the update (the same additions in the same
    /// order, so the same bits; [`RbfNetwork::output`] sums in another order).
    #[inline]
    pub fn peek(&self, x: [f64; 2]) -> f64 {
        let mut f = 0.0;
        for (w, &c) in self.weights.iter().zip(&self.centres) {
            f += w * self.activation(x, c);
        }
        f
    }

    /// [`RbfNetwork::peek`], keeping the hidden layer h(x) in `hidden` (one value per centre) for
    /// [`RbfNetwork::adapt_hidden`]: direct feedthrough peeks a sample and commits it later, and the
    /// Gaussians are most of what a sample of the network costs.
    #[inline]
    pub fn peek_hidden(&self, x: [f64; 2], hidden: &mut [f64]) -> f64 {
        let mut f = 0.0;
        for ((w, &c), h) in self.weights.iter().zip(&self.centres).zip(hidden.iter_mut()) {
            *h = self.activation(x, c);
            f += w * *h;
        }
        f
    }

    /// [`RbfNetwork::adapt`] with the hidden layer [`RbfNetwork::peek_hidden`] kept for the same x: the
    /// same bits.
    #[inline]
    pub fn adapt_hidden(&mut self, hidden: &[f64], s: f64, gain: f64, dt: f64) {
        let step = dt * gain * s;
        for (w, h) in self.weights.iter_mut().zip(hidden) {
            *w += step * h;
        }
    }

    /// The update of [`RbfNetwork::output_then_adapt`] alone, `W ← W + dt Γ h s` (eq. 14), after its
    /// output was peeked with the weights before it.
    #[inline]
    pub fn adapt(&mut self, x: [f64; 2], s: f64, gain: f64, dt: f64) {
        let step = dt * gain * s;
        for j in 0..self.weights.len() {
            self.weights[j] += step * self.activation(x, self.centres[j]);
        }
    }

    /// f̂(x) with the current weights, no adaptation.
    pub fn output(&self, x: [f64; 2]) -> f64 {
        self.weights.iter().zip(&self.centres).map(|(w, &c)| w * self.activation(x, c)).sum()
    }

    /// The weights W.
    pub fn weights(&self) -> &[f64] {
        &self.weights
    }

    /// Same centres and width as `reference`, and one weight per centre (the weights' values may differ).
    /// Checks a deserialised network against one built from the configuration.
    pub fn same_network_as(&self, reference: &RbfNetwork) -> bool {
        self.centres == reference.centres
            && self.inv_two_b2.to_bits() == reference.inv_two_b2.to_bits()
            && self.weights.len() == self.centres.len()
    }

    /// Zero the weights (start of a trial, unless the weights are kept across trials).
    pub fn reset(&mut self) {
        self.weights.iter_mut().for_each(|w| *w = 0.0);
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    const CENTRES: [f64; 7] = [-1.5, -1.0, -0.5, 0.0, 0.5, 1.0, 1.5];

    fn paper_net() -> RbfNetwork {
        RbfNetwork::new(&CENTRES, 10.0).unwrap()
    }

    /// h_j at x = [0.3, -0.2] with b = 10: exp(-((0.3 - c_j)² + (-0.2 - c_j)²) / 200), evaluated outside
    /// the library (e.g. c = 0: exp(-0.13/200) = exp(-0.00065)). Tolerance 1e-15: values ≈ 1, so a few
    /// ulps of rounding in 1/(2b²) and exp.
    #[test]
    fn hidden_layer_by_hand() {
        let expected = [
            0.975_651_330_242_244_7, // c = -1.5: (1.8² + 1.3²)/200 = 0.02465
            0.988_417_598_487_885_8, // c = -1.0: (1.3² + 0.8²)/200 = 0.01165
            0.996_356_653_152_869_1, // c = -0.5: (0.8² + 0.3²)/200 = 0.00365
            0.999_350_211_204_236_6, // c =  0.0: (0.3² + 0.2²)/200 = 0.00065
            0.997_353_508_150_449_5, // c =  0.5: (0.2² + 0.7²)/200 = 0.00265
            0.990_396_411_838_607_9, // c =  1.0: (0.7² + 1.2²)/200 = 0.00965
            0.978_582_679_057_683_4, // c =  1.5: (1.2² + 1.7²)/200 = 0.02165
        ];
        let h = paper_net().hidden([0.3, -0.2]);
        assert_eq!(h.len(), 7);
        for (j, (got, want)) in h.iter().zip(expected).enumerate() {
            assert!((got - want).abs() <= 1e-15, "h_{j} = {got} vs {want}");
        }
        // A narrow width separates the centres: b = 0.5 at x = [0, 0]: h_j = exp(-2 c_j² / 0.5) = exp(-4 c_j²).
        let narrow = RbfNetwork::new(&CENTRES, 0.5).unwrap().hidden([0.0, 0.0]);
        for (c, got) in CENTRES.iter().zip(narrow) {
            let want = (-4.0 * c * c).exp();
            assert!((got - want).abs() <= 1e-16 + 1e-15 * want, "c = {c}: {got} vs {want}");
        }
        assert_eq!(paper_net().output([0.3, -0.2]), 0.0);
    }

    /// output_then_adapt returns Wᵀh with the weights *before* the update (0 on the first call), then
    /// W ← W + dt Γ h s exactly. Second call at x2 = [-0.7, 1.1]: f̂ = dt Γ s1 Σ_j h_j(x1) h_j(x2)
    /// = 1.359999255034245 (evaluated outside the library, relative tolerance 1e-14).
    #[test]
    fn output_uses_the_weights_before_the_update() {
        let mut net = paper_net();
        let (x1, s1, gain, dt) = ([0.3, -0.2], 0.4, 500.0, 1e-3);
        let h1 = net.hidden(x1);
        assert_eq!(net.output_then_adapt(x1, s1, gain, dt), 0.0);
        for (w, h) in net.weights().iter().zip(&h1) {
            assert_eq!(*w, dt * gain * s1 * h);
        }
        let x2 = [-0.7, 1.1];
        let before = net.output(x2);
        let w_before = net.weights().to_vec();
        let f = net.output_then_adapt(x2, -2.0, gain, dt);
        assert_eq!(f, before);
        assert!((f - 1.359_999_255_034_245).abs() <= 1e-14 * f, "f̂ = {f}");
        let h2 = net.hidden(x2);
        for j in 0..7 {
            assert_eq!(net.weights()[j], w_before[j] + dt * gain * -2.0 * h2[j], "W_{j}");
        }
        net.reset();
        assert!(net.weights().iter().all(|&w| w == 0.0));
    }

    /// Over many steps the weights follow the Euler sum W = Σ_n dt Γ h(x_n) s_n, recomputed here
    /// (relative 1e-13 for 1000 additions of same-signed terms).
    #[test]
    fn weights_follow_the_adaptive_law() {
        let mut net = paper_net();
        let (gain, dt) = (500.0, 1e-3);
        let mut w = [0.0f64; 7];
        for n in 0..1000 {
            let t = n as f64 * dt;
            let x = [0.2 * (3.0 * t).sin(), 0.6 * (3.0 * t).cos()];
            let s = 40.0 * x[0] + x[1];
            let f_expected: f64 = w.iter().zip(net.hidden(x)).map(|(w, h)| w * h).sum();
            let f = net.output_then_adapt(x, s, gain, dt);
            assert!((f - f_expected).abs() <= 1e-12 * (1.0 + f_expected.abs()));
            for (wj, c) in w.iter_mut().zip(CENTRES) {
                let h = (-((x[0] - c).powi(2) + (x[1] - c).powi(2)) / 200.0).exp();
                *wj += dt * gain * h * s;
            }
        }
        for (got, want) in net.weights().iter().zip(w) {
            assert!((got - want).abs() <= 1e-13 * want.abs().max(1.0), "{got} vs {want}");
        }
    }

    #[test]
    fn invalid_networks_are_rejected_with_the_field_named() {
        let field = |r: Result<RbfNetwork>| match r {
            Err(Error::InvalidParameter { field, .. }) => field,
            other => panic!("expected InvalidParameter, got {other:?}"),
        };
        assert_eq!(field(RbfNetwork::new(&[], 10.0)), "rbf_centres");
        assert_eq!(field(RbfNetwork::new(&[0.0, f64::NAN], 10.0)), "rbf_centres[1]");
        assert_eq!(field(RbfNetwork::new(&CENTRES, 0.0)), "rbf_width");
        assert_eq!(field(RbfNetwork::new(&CENTRES, f64::INFINITY)), "rbf_width");
    }
}
