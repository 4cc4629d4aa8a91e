//! What the paper reports (SPEC §4): tracking and chattering metrics per trial and joint, and the
//! unit-step metrics of Table 3.

use serde::{Deserialize, Serialize};

/// Metrics of one joint in one trial.
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize, Deserialize)]
pub struct TrialMetrics {
    /// max_t |e| \[rad\].
    pub max_abs_e: f64,
    /// max_t |ė| [rad/s].
    pub max_abs_de: f64,
    /// RMSE of e \[rad\].
    pub rmse_e: f64,
    /// Chattering as total variation of the torque per second, Σ|u_(n+1) - u_n| / T [N·m/s].
    pub tv_u: f64,
    /// RMS of u minus its centred 21-sample moving average (window shrinking at the edges) [N·m].
    pub hf_rms_u: f64,
}

/// Width of the centred moving average behind [`TrialMetrics::hf_rms_u`].
pub const HF_WINDOW: usize = 21;

fn rms(x: impl Iterator<Item = f64>) -> f64 {
    let (sum, n) = x.fold((0.0, 0usize), |(s, n), v| (s + v * v, n + 1));
    if n == 0 {
        0.0
    } else {
        (sum / n as f64).sqrt()
    }
}

/// Total variation per unit time of a sampled signal over a trial of length `duration`.
pub fn total_variation_per_second(u: &[f64], duration: f64) -> f64 {
    u.windows(2).map(|w| (w[1] - w[0]).abs()).sum::<f64>() / duration
}

/// RMS of `u` minus its centred moving average of `window` samples (odd); at the edges the window
/// shrinks to the samples that exist.
pub fn high_frequency_rms(u: &[f64], window: usize) -> f64 {
    let half = window / 2;
    let mut prefix = Vec::with_capacity(u.len() + 1);
    prefix.push(0.0);
    for v in u {
        prefix.push(prefix.last().unwrap() + v);
    }
    rms((0..u.len()).map(|n| {
        let lo = n.saturating_sub(half);
        let hi = (n + half + 1).min(u.len());
        u[n] - (prefix[hi] - prefix[lo]) / (hi - lo) as f64
    }))
}

impl TrialMetrics {
    /// Metrics of one joint's error `e`, error rate `ė` and torque `u` series over a trial of length
    /// `duration` \[s\].
    pub fn of_series(e: &[f64], de: &[f64], u: &[f64], duration: f64) -> Self {
        TrialMetrics {
            max_abs_e: e.iter().fold(0.0, |m, v| m.max(v.abs())),
            max_abs_de: de.iter().fold(0.0, |m, v| m.max(v.abs())),
            rmse_e: rms(e.iter().copied()),
            tv_u: total_variation_per_second(u, duration),
            hf_rms_u: high_frequency_rms(u, HF_WINDOW),
        }
    }
}

/// How hard one joint's torque pressed against its limit in one trial (an arm with torque limits; the
/// paper's arm has none, and its report has no such metric).
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize, Deserialize)]
pub struct SaturationMetrics {
    /// max_t |u_demanded| / limit: above 1 the law asked for more than the joint can give (0 for an
    /// infinite limit).
    pub peak_demand_ratio: f64,
    /// Share of the samples whose demanded torque was past the limit, so that the applied one was
    /// clamped, in [0, 1].
    pub saturated_share: f64,
}

impl SaturationMetrics {
    /// Metrics of one joint's demanded torque series against its limit (> 0, `inf` allowed).
    pub fn of_series(demanded: &[f64], limit: f64) -> Self {
        let peak = demanded.iter().fold(0.0, |m: f64, v| m.max(v.abs()));
        let saturated = demanded.iter().filter(|v| v.abs() > limit).count();
        SaturationMetrics {
            peak_demand_ratio: peak / limit,
            saturated_share: if demanded.is_empty() { 0.0 } else { saturated as f64 / demanded.len() as f64 },
        }
    }
}

/// The unit-step metrics of Table 3 for one joint.
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize, Deserialize)]
pub struct StepMetrics {
    /// max(0, max y - 1) · 100 [%].
    pub overshoot_pct: f64,
    /// First t with y ≥ 0.9 minus first t with y ≥ 0.1 \[s\]; `None` if either is never reached.
    pub rise_time: Option<f64>,
    /// 2 % settling time: the first sample after the last one with |y - 1| > 0.02; `Some(0)` if never
    /// outside, `None` if still outside at the end.
    pub settling_time: Option<f64>,
    /// RMSE of e = 1 - y over the window \[rad\].
    pub rmse: f64,
}

impl StepMetrics {
    /// Metrics of the response `y` sampled at `t` against a unit target.
    pub fn of(t: &[f64], y: &[f64]) -> Self {
        let first = |thr: f64| y.iter().position(|&v| v >= thr).map(|i| t[i]);
        let rise_time = match (first(0.1), first(0.9)) {
            (Some(a), Some(b)) => Some(b - a),
            _ => None,
        };
        let settling_time = match y.iter().rposition(|v| (v - 1.0).abs() > 0.02) {
            None => Some(t.first().copied().unwrap_or(0.0)),
            Some(i) if i + 1 < y.len() => Some(t[i + 1]),
            Some(_) => None,
        };
        let max = y.iter().copied().fold(f64::NEG_INFINITY, f64::max);
        StepMetrics {
            overshoot_pct: (max - 1.0).max(0.0) * 100.0,
            rise_time,
            settling_time,
            rmse: rms(y.iter().map(|v| 1.0 - v)),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::experiment::Trial;

    fn alternating(n: usize) -> Vec<f64> {
        (0..n).map(|i| if i % 2 == 0 { 1.0 } else { -1.0 }).collect()
    }

    #[test]
    fn total_variation_on_hand_signals() {
        assert_eq!(total_variation_per_second(&[3.7; 100], 0.1), 0.0);
        // ±1 alternating: 99 jumps of 2 over 0.1 s → 1980 per second (exact in binary arithmetic
        // up to the final division).
        let tv = total_variation_per_second(&alternating(100), 0.1);
        assert!((tv - 1980.0).abs() <= 1e-12 * 1980.0, "{tv}");
        assert_eq!(total_variation_per_second(&[0.0, 1.0, 3.0, 2.0], 2.0), 2.0);
        assert_eq!(total_variation_per_second(&[5.0], 1.0), 0.0);
    }

    /// A constant has no high-frequency part (exactly 0 for 0.25, whose prefix sums are exact; ≤ 1e-13
    /// for 3.7, where the prefix sums round). Alternating ±1 of length 100 with the 21-sample window:
    /// in the interior the window holds 11 samples of the centre's sign and 10 of the other, so the
    /// residual is ±(1 - 1/21) = ±20/21; at edge offset m = 0..9 the window has m + 11 samples, giving
    /// (m + 10)/(m + 11) for even m and 1 for odd m (balanced window). RMS² = (2 Σ_m r_m² + 80 (20/21)²)/100.
    #[test]
    fn high_frequency_rms_on_hand_signals() {
        assert_eq!(high_frequency_rms(&[0.25; 500], HF_WINDOW), 0.0);
        assert!(high_frequency_rms(&[3.7; 500], HF_WINDOW) <= 1e-13);
        let edge: f64 =
            (0..10).map(|m| if m % 2 == 0 { ((m + 10) as f64 / (m + 11) as f64).powi(2) } else { 1.0 }).sum();
        let want = ((2.0 * edge + 80.0 * (20.0f64 / 21.0).powi(2)) / 100.0).sqrt();
        let got = high_frequency_rms(&alternating(100), HF_WINDOW);
        assert!((got - want).abs() <= 1e-14, "{got} vs {want}");
        // A ramp is its own moving average in the interior: only the 2×10 edge samples contribute,
        // residuals ∓(10 - m)/2 at offset m (the window's mean is shifted by (10 - m)/2).
        let ramp: Vec<f64> = (0..200).map(|i| i as f64).collect();
        let edge: f64 = (0..10).map(|m| ((10 - m) as f64 / 2.0).powi(2)).sum();
        let want = (2.0 * edge / 200.0).sqrt();
        let got = high_frequency_rms(&ramp, HF_WINDOW);
        assert!((got - want).abs() <= 1e-12, "{got} vs {want}");
        assert_eq!(high_frequency_rms(&[], HF_WINDOW), 0.0);
    }

    /// A hand-made response on t = 0, 0.125, ..., 1.25 (exact in binary):
    /// y = 0, .05, .2, .5, .95, 1.1, 1.03, .99, 1.01, 1, 1.
    /// Overshoot 10 %; first y ≥ 0.1 at 0.25, first y ≥ 0.9 at 0.5 → rise 0.25; the last sample with
    /// |y - 1| > 0.02 is 1.03 at 0.75 → settling 0.875; RMSE = sqrt(2.8061 / 11).
    #[test]
    fn step_metrics_on_a_hand_response() {
        let t: Vec<f64> = (0..11).map(|i| i as f64 * 0.125).collect();
        let y = [0.0, 0.05, 0.2, 0.5, 0.95, 1.1, 1.03, 0.99, 1.01, 1.0, 1.0];
        let m = StepMetrics::of(&t, &y);
        assert!((m.overshoot_pct - 10.0).abs() < 1e-12, "{m:?}");
        assert_eq!(m.rise_time, Some(0.25));
        assert_eq!(m.settling_time, Some(0.875));
        assert!((m.rmse - (2.8061f64 / 11.0).sqrt()).abs() < 1e-15, "{m:?}");

        // Never settles: still outside the 2 % band at the last sample.
        let y2 = [0.0, 0.5, 0.95, 1.0, 0.97];
        let m2 = StepMetrics::of(&t[..5], &y2);
        assert_eq!(m2.settling_time, None);
        assert_eq!(m2.overshoot_pct, 0.0);
        assert_eq!(m2.rise_time, Some(0.125));
        // Never reaches 0.9: no rise time, no settling.
        let m3 = StepMetrics::of(&t[..4], &[0.0, 0.2, 0.5, 0.8]);
        assert_eq!((m3.rise_time, m3.settling_time), (None, None));
        // Never outside the band: settled from the first sample.
        let m4 = StepMetrics::of(&t[2..5], &[1.0, 1.01, 0.99]);
        assert_eq!(m4.settling_time, Some(0.25));
        assert_eq!(m4.rise_time, Some(0.0));
    }

    #[test]
    fn trial_metrics_on_a_hand_record() {
        let e = [0.1, -0.3, 0.2, 0.0];
        let u = [1.0, 4.0, 2.0, 2.0];
        let record = Trial {
            trial: 1,
            t: (0..4).map(|n| n as f64 * 0.5).collect(),
            e: vec![e.to_vec(), vec![0.0; 4]],
            de: vec![e.iter().map(|v| -v * 2.0).collect(), vec![1.0; 4]],
            u: vec![u.to_vec(), vec![0.0; 4]],
            ..Trial::default()
        };
        let m = record.metrics(0, 2.0);
        assert_eq!(m.max_abs_e, 0.3);
        assert_eq!(m.max_abs_de, 0.6);
        assert!((m.rmse_e - (0.14f64 / 4.0).sqrt()).abs() < 1e-15);
        assert_eq!(m.tv_u, 2.5);
        let m1 = record.metrics(1, 2.0);
        assert_eq!((m1.max_abs_e, m1.max_abs_de, m1.rmse_e, m1.tv_u, m1.hf_rms_u), (0.0, 1.0, 0.0, 0.0, 0.0));
        // No torque limit: no saturation metrics.
        assert_eq!(record.saturation(0), None);
    }

    /// Demands 1, -4, 2.5, 2 against a limit of 2: the peak |u| / limit is 4 / 2 = 2 (exact), and two
    /// of the four samples (-4 and 2.5; 2 is at the limit, not past it) are saturated. An infinite
    /// limit gives 0 and 0; a trial with limits gives the metric of each joint's own limit.
    #[test]
    fn saturation_metrics_on_a_hand_record() {
        let demanded = [1.0, -4.0, 2.5, 2.0];
        assert_eq!(
            SaturationMetrics::of_series(&demanded, 2.0),
            SaturationMetrics { peak_demand_ratio: 2.0, saturated_share: 0.5 }
        );
        assert_eq!(SaturationMetrics::of_series(&demanded, f64::INFINITY), SaturationMetrics::default());
        assert_eq!(SaturationMetrics::of_series(&[], 2.0), SaturationMetrics::default());
        let record = Trial {
            trial: 1,
            t: vec![0.0, 0.5, 1.0, 1.5],
            u_demanded: vec![demanded.to_vec(), vec![0.5; 4]],
            torque_limit: vec![2.0, 0.25],
            ..Trial::default()
        };
        assert_eq!(record.saturation(0), Some(SaturationMetrics { peak_demand_ratio: 2.0, saturated_share: 0.5 }));
        assert_eq!(record.saturation(1), Some(SaturationMetrics { peak_demand_ratio: 2.0, saturated_share: 1.0 }));
    }
}
