use serde::{Deserialize, Serialize};

/// One Tustin-discretised first-order section `(s + z)/(s + p)`:
/// `y_n = (b0 x_n + b1 x_{n-1} - a1 y_{n-1})`, normalised by a0.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
struct Section {
    b0: f64,
    b1: f64,
    a1: f64,
    x_prev: f64,
    y_prev: f64,
}

/// Oustaloup's recursive approximation of s^α on [ω_b, ω_h] (FOMCON `oustapp`):
///
/// ```text
/// G(s) = ω_h^α Π_{k=-N..N} (s + ω'_k)/(s + ω_k),
/// ω'_k = ω_b (ω_h/ω_b)^((k + N + (1 - α)/2)/(2N + 1)),   ω_k = ω_b (ω_h/ω_b)^((k + N + (1 + α)/2)/(2N + 1))
/// ```
///
/// each section discretised by Tustin at the sample time, zero initial state.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub(super) struct OustaloupFilter {
    gain: f64,
    sections: Vec<Section>,
}

impl OustaloupFilter {
    pub(super) fn new(alpha: f64, dt: f64, low: f64, high: f64, order: usize) -> Self {
        let n = order as f64;
        let m = 2.0 * n + 1.0;
        let ratio = high / low;
        let two_over_t = 2.0 / dt;
        let sections = (-(order as i64)..=order as i64)
            .map(|k| {
                let k = k as f64;
                let zero = low * ratio.powf((k + n + 0.5 * (1.0 - alpha)) / m);
                let pole = low * ratio.powf((k + n + 0.5 * (1.0 + alpha)) / m);
                let a0 = two_over_t + pole;
                Section {
                    b0: (two_over_t + zero) / a0,
                    b1: (zero - two_over_t) / a0,
                    a1: (pole - two_over_t) / a0,
                    x_prev: 0.0,
                    y_prev: 0.0,
                }
            })
            .collect();
        OustaloupFilter { gain: high.powf(alpha), sections }
    }

    #[inline]
    pub(super) fn push(&mut self, x: f64) -> f64 {
        let mut v = self.gain * x;
        for s in &mut self.sections {
            let y = s.b0 * v + s.b1 * s.x_prev - s.a1 * s.y_prev;
            s.x_prev = v;
            s.y_prev = y;
            v = y;
        }
        v
    }

    /// What [`OustaloupFilter::push`]`(x)` would return, bit for bit, without changing the sections' states.
    #[inline]
    pub(super) fn peek(&self, x: f64) -> f64 {
        let mut v = self.gain * x;
        for s in &self.sections {
            v = s.b0 * v + s.b1 * s.x_prev - s.a1 * s.y_prev;
        }
        v
    }

    /// Same gain and section coefficients (the filter states may differ).
    pub(super) fn same_operator_as(&self, reference: &OustaloupFilter) -> bool {
        let coefficients = |s: &Section| [s.b0.to_bits(), s.b1.to_bits(), s.a1.to_bits()];
        self.gain.to_bits() == reference.gain.to_bits()
            && self.sections.len() == reference.sections.len()
            && self.sections.iter().zip(&reference.sections).all(|(a, b)| coefficients(a) == coefficients(b))
    }

    pub(super) fn reset(&mut self) {
        for s in &mut self.sections {
            s.x_prev = 0.0;
            s.y_prev = 0.0;
        }
    }

    pub(super) fn sections(&self) -> usize {
        self.sections.len()
    }
}
