//! Golden files (Reference-FMUs style): the default `reproduce` numbers are pinned in `report/tests/golden/`, so a
//! change that moves any number is seen. Regenerate deliberately with
//! `cargo run --release -- reproduce --no-figures --no-trajectories --out /tmp/g && cp /tmp/g/*metrics.csv report/tests/golden/`.
//!
//! Tolerance: relative 1e-9 (absolute 1e-12 near zero) for every value of ISMC, RISM, FISMSC and RFISMSC, of
//! every step test, and of FISM's and RFISM's first trial. On one toolchain and CPU the numbers are
//! bit-identical; the slack allows a different libm's last-bit differences in sin/cos/exp/powf.
//!
//! FISM and RFISM switch every sample (their D^(1-β) sign(s) flips sign each step), so a last-bit change
//! anywhere — summing the same exact sum in another order, another libm — flips switching decisions, and
//! the trajectories part by an amount that grows about tenfold per trial: RFISM's trial 1 moves by ≤ 1e-8,
//! its trial 3 by 1e-6, its last trials by up to 8e-3 (RMSE) and 4e-2 (torque total variation). Single
//! trials of theirs are not defined to much better than that, so from trial 2 on their tracking numbers are
//! compared as statistics over the ten trials that do survive such a change ([`STATS`]), each with a
//! tolerance set from its measured sensitivity.

use fosmc::metrics::TrialMetrics;
use fosmc::Method;
use fosmc_report::{Comparison, ReproduceConfig};

fn read(path: &str) -> Vec<Vec<String>> {
    let text = std::fs::read_to_string(path).unwrap_or_else(|e| panic!("{path}: {e}"));
    text.lines().skip(1).map(|l| l.split(',').map(str::to_string).collect()).collect()
}

fn close(ours: f64, golden: f64, rel: f64) -> bool {
    (ours - golden).abs() <= rel * golden.abs().max(ours.abs()) + 1e-12
}

/// Relative tolerance of single values (the libm slack); see the module docs.
const EXACT: f64 = 1e-9;

fn chattering_limited(method: &str) -> bool {
    matches!(method, "fism" | "rfism")
}

/// A statistic over the trials of one method and joint.
type Statistic = fn(&[TrialMetrics]) -> f64;

fn max_of(t: &[TrialMetrics], f: fn(&TrialMetrics) -> f64) -> f64 {
    t.iter().map(f).fold(f64::NEG_INFINITY, f64::max)
}

fn mean_of(t: &[TrialMetrics], f: fn(&TrialMetrics) -> f64) -> f64 {
    t.iter().map(f).sum::<f64>() / t.len() as f64
}

/// FISM's and RFISM's statistics over the ten trials, per joint: name, statistic, and for FISM then RFISM
/// the relative tolerance. The sensitivity of each was measured (in the comments: the largest relative
/// change over both joints) by running the default comparison under seven perturbations at the rounding
/// level — the two other summation orders of the same full-memory sum (`fast_grunwald_letnikov`, and
/// `short_memory` with a 5000-sample window, i.e. the whole trial), and a one-ulp change of each of
/// `model_scale` (up and down), `beta`, `k` and `lambda` — against the default. Tolerances are about ten
/// times the measured change (at least the 1e-9 of single values), four to seven times for RFISM's RMSE
/// and chattering. The chattering is compared as the trial mean, not the median: a late trial moving by
/// 3e-2 can cross the median, which moved by 1.3e-2 where the mean moved by 6.6e-3.
const STATS: [(&str, Statistic, f64, f64); 7] = [
    // FISM 1.3e-9, RFISM 2.0e-7
    ("max over trials of max|e|", |t| max_of(t, |m| m.max_abs_e), 1e-8, 2e-6),
    // FISM 2.0e-9, RFISM 6.5e-8
    ("trial mean of max|e|", |t| mean_of(t, |m| m.max_abs_e), 2e-8, 1e-6),
    // FISM 2.8e-14, RFISM 4.7e-10
    ("max over trials of max|ė|", |t| max_of(t, |m| m.max_abs_de), EXACT, 5e-9),
    // FISM 2.4e-10, RFISM 4.6e-8
    ("trial mean of max|ė|", |t| mean_of(t, |m| m.max_abs_de), 3e-9, 5e-7),
    // FISM 2.8e-7, RFISM 6.8e-4
    ("trial mean of RMSE(e)", |t| mean_of(t, |m| m.rmse_e), 3e-6, 5e-3),
    // FISM 9.6e-12, RFISM 6.6e-3
    ("trial mean of TV(u)", |t| mean_of(t, |m| m.tv_u), EXACT, 3e-2),
    // FISM 1.2e-11, RFISM 4.9e-3
    ("trial mean of HF-RMS(u)", |t| mean_of(t, |m| m.hf_rms_u), EXACT, 3e-2),
];

/// FISM's and RFISM's first trial, value by value: measured ≤ 3.2e-13 (FISM) and 9.7e-9 (RFISM) under the
/// same perturbations; ten times RFISM's.
const FIRST_TRIAL: f64 = 1e-7;

fn metrics(row: &[String]) -> TrialMetrics {
    let v: Vec<f64> = row[3..8].iter().map(|s| s.parse().unwrap()).collect();
    TrialMetrics { max_abs_e: v[0], max_abs_de: v[1], rmse_e: v[2], tv_u: v[3], hf_rms_u: v[4] }
}

#[test]
fn default_reproduce_matches_the_golden_metrics() {
    let cmp = Comparison::run(&ReproduceConfig::default(), &|| {}).unwrap();
    let rows = read(concat!(env!("CARGO_MANIFEST_DIR"), "/tests/golden/metrics.csv"));
    assert_eq!(rows.len(), 6 * 10 * 2);
    for row in &rows {
        let r = cmp.get(Method::from_name(&row[0]).unwrap()).unwrap();
        let (k, j): (usize, usize) = (row[1].parse().unwrap(), row[2].parse().unwrap());
        let rel = match (chattering_limited(&row[0]), k) {
            (false, _) => EXACT,
            (true, 1) => FIRST_TRIAL,
            (true, _) => continue,
        };
        let m = &r.metrics[k - 1][j - 1];
        let (ours, golden) = ([m.max_abs_e, m.max_abs_de, m.rmse_e, m.tv_u, m.hf_rms_u], metrics(row));
        let golden = [golden.max_abs_e, golden.max_abs_de, golden.rmse_e, golden.tv_u, golden.hf_rms_u];
        for (i, name) in ["max_abs_e", "max_abs_de", "rmse_e", "tv_u", "hf_rms_u"].iter().enumerate() {
            assert!(
                close(ours[i], golden[i], rel),
                "{} trial {k} joint {j} {name}: {} vs golden {} (tolerance {rel})",
                row[0],
                ours[i],
                golden[i]
            );
        }
    }
    for method in [Method::Fism, Method::Rfism] {
        let r = cmp.get(method).unwrap();
        for j in 0..2 {
            let golden: Vec<TrialMetrics> = rows
                .iter()
                .filter(|row| row[0] == method.to_string() && row[2] == (j + 1).to_string())
                .map(|row| metrics(row))
                .collect();
            let ours: Vec<TrialMetrics> = r.metrics.iter().map(|m| m[j]).collect();
            assert_eq!(golden.len(), ours.len());
            for stat in STATS {
                let rel = if method == Method::Fism { stat.2 } else { stat.3 };
                let (a, b) = (stat.1(&ours), stat.1(&golden));
                assert!(close(a, b, rel), "{method} joint {} {}: {a} vs golden {b} (tolerance {rel})", j + 1, stat.0);
            }
        }
    }
}

/// The step test is one trial of 2 s, firm for every method: FISM and RFISM too moved by ≤ 6.4e-15 under the
/// perturbations of [`STATS`], so all get the 1e-9 of single values.
#[test]
fn default_step_test_matches_the_golden_step_metrics() {
    let cmp = Comparison::run(&ReproduceConfig::default(), &|| {}).unwrap();
    let rows = read(concat!(env!("CARGO_MANIFEST_DIR"), "/tests/golden/step_metrics.csv"));
    assert_eq!(rows.len(), 6 * 2);
    for row in rows {
        let r = cmp.get(Method::from_name(&row[0]).unwrap()).unwrap();
        let j: usize = row[1].parse().unwrap();
        let m = &r.step_metrics[j - 1];
        let opt = |s: &str| if s.is_empty() { None } else { Some(s.parse::<f64>().unwrap()) };
        assert!(close(m.overshoot_pct, row[2].parse().unwrap(), EXACT), "{row:?}: overshoot {}", m.overshoot_pct);
        // Times are sample instants: equal to the sample unless a threshold crossing moved.
        assert_eq!(m.rise_time.map(|v| (v * 1e3).round()), opt(&row[3]).map(|v| (v * 1e3).round()), "{row:?}");
        assert_eq!(m.settling_time.map(|v| (v * 1e3).round()), opt(&row[4]).map(|v| (v * 1e3).round()), "{row:?}");
        assert!(close(m.rmse, row[5].parse().unwrap(), EXACT), "{row:?}: rmse {}", m.rmse);
    }
}
