//! What the paper reports (SPEC §4): tracking and chattering metrics per trial and joint, and the
//! unit-step metrics of Table 3.

use serde::{Deserialize, Serialize};

use crate::experiment::TrialRecord;

/// Metrics of one joint in one trial.
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize, Deserialize)]
pub struct TrialMetrics {
    /// max_t |e| [rad].
    pub max_abs_e: f64,
    /// max_t |ė| [rad/s].
    pub max_abs_de: f64,
    /// RMSE of e [rad].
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
    /// Metrics of `joint` (0-based) over a trial of length `duration` [s].
    pub fn of(record: &TrialRecord, joint: usize, duration: f64) -> Self {
        let s = &record.samples;
        let e = s.iter().map(|x| x.e[joint]);
        let u: Vec<f64> = s.iter().map(|x| x.u[joint]).collect();
        TrialMetrics {
            max_abs_e: e.clone().fold(0.0, |m, v| m.max(v.abs())),
            max_abs_de: s.iter().fold(0.0, |m, x| m.max(x.de[joint].abs())),
            rmse_e: rms(e),
            tv_u: total_variation_per_second(&u, duration),
            hf_rms_u: high_frequency_rms(&u, HF_WINDOW),
        }
    }
}

/// The unit-step metrics of Table 3 for one joint.
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize, Deserialize)]
pub struct StepMetrics {
    /// max(0, max y - 1) · 100 [%].
    pub overshoot_pct: f64,
    /// First t with y ≥ 0.9 minus first t with y ≥ 0.1 [s]; `None` if either is never reached.
    pub rise_time: Option<f64>,
    /// 2 % settling time: the first sample after the last one with |y - 1| > 0.02; `Some(0)` if never
    /// outside, `None` if still outside at the end.
    pub settling_time: Option<f64>,
    /// RMSE of e = 1 - y over the window [rad].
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

    /// Step metrics of `joint` in a step-test trial.
    pub fn of_trial(record: &TrialRecord, joint: usize) -> Self {
        let t: Vec<f64> = record.samples.iter().map(|s| s.t).collect();
        let y: Vec<f64> = record.samples.iter().map(|s| s.q[joint]).collect();
        Self::of(&t, &y)
    }
}
