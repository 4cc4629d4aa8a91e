//! Golden files (Reference-FMUs style): the default `reproduce` numbers are pinned in `report/tests/golden/`, so a
//! change that moves any number is seen. Regenerate deliberately with
//! `cargo run --release -- reproduce --no-figures --no-trajectories --out /tmp/g && cp /tmp/g/*metrics.csv report/tests/golden/`.
//!
//! Tolerance: relative 1e-9 (absolute 1e-12 near zero). On one toolchain and CPU the numbers are bit-identical;
//! the slack allows a different libm's last-bit differences in sin/cos/exp/powf. FISM and RFISM chatter
//! (switching every sample), so a last-bit difference can flip a sign decision and move their numbers by
//! more; their tracking numbers get a relative 1e-3 and their chattering numbers 1e-2, stated here rather than
//! loosened silently.

use fosmc_report::{Comparison, ReproduceConfig};
use fosmc::Method;

fn read(path: &str) -> Vec<Vec<String>> {
    let text = std::fs::read_to_string(path).unwrap_or_else(|e| panic!("{path}: {e}"));
    text.lines().skip(1).map(|l| l.split(',').map(str::to_string).collect()).collect()
}

fn close(ours: f64, golden: f64, rel: f64) -> bool {
    (ours - golden).abs() <= rel * golden.abs().max(ours.abs()) + 1e-12
}

fn tolerance(method: &str, chattering: bool) -> f64 {
    match (method, chattering) {
        ("fism" | "rfism", false) => 1e-3,
        ("fism" | "rfism", true) => 1e-2,
        _ => 1e-9,
    }
}

#[test]
fn default_reproduce_matches_the_golden_metrics() {
    let cmp = Comparison::run(&ReproduceConfig::default(), &|| {}).unwrap();
    let rows = read(concat!(env!("CARGO_MANIFEST_DIR"), "/tests/golden/metrics.csv"));
    assert_eq!(rows.len(), 6 * 10 * 2);
    for row in rows {
        let r = cmp.get(Method::from_name(&row[0]).unwrap()).unwrap();
        let (k, j): (usize, usize) = (row[1].parse().unwrap(), row[2].parse().unwrap());
        let m = &r.metrics[k - 1][j - 1];
        let ours = [m.max_abs_e, m.max_abs_de, m.rmse_e, m.tv_u, m.hf_rms_u];
        for (i, name) in ["max_abs_e", "max_abs_de", "rmse_e", "tv_u", "hf_rms_u"].iter().enumerate() {
            let golden: f64 = row[3 + i].parse().unwrap();
            let rel = tolerance(&row[0], i >= 3);
            assert!(close(ours[i], golden, rel), "{} trial {k} joint {j} {name}: {} vs golden {golden}", row[0], ours[i]);
        }
    }
}

#[test]
fn default_step_test_matches_the_golden_step_metrics() {
    let cmp = Comparison::run(&ReproduceConfig::default(), &|| {}).unwrap();
    let rows = read(concat!(env!("CARGO_MANIFEST_DIR"), "/tests/golden/step_metrics.csv"));
    assert_eq!(rows.len(), 6 * 2);
    for row in rows {
        let r = cmp.get(Method::from_name(&row[0]).unwrap()).unwrap();
        let j: usize = row[1].parse().unwrap();
        let m = &r.step_metrics[j - 1];
        let rel = tolerance(&row[0], false);
        let opt = |s: &str| if s.is_empty() { None } else { Some(s.parse::<f64>().unwrap()) };
        assert!(close(m.overshoot_pct, row[2].parse().unwrap(), rel), "{row:?}: overshoot {}", m.overshoot_pct);
        // Times are sample instants: equal to the sample unless a threshold crossing moved.
        assert_eq!(m.rise_time.map(|v| (v * 1e3).round()), opt(&row[3]).map(|v| (v * 1e3).round()), "{row:?}");
        assert_eq!(m.settling_time.map(|v| (v * 1e3).round()), opt(&row[4]).map(|v| (v * 1e3).round()), "{row:?}");
        assert!(close(m.rmse, row[5].parse().unwrap(), rel), "{row:?}: rmse {}", m.rmse);
    }
}
