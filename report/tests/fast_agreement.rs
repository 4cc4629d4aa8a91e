//! `fast_grunwald_letnikov` against the default full-memory Grünwald–Letnikov on the whole `reproduce`
//! comparison: the Table 1–3 values of FISMSC and RFISMSC agree to 1e-6 relative;
//! FISM and RFISM, whose D^(1-β) acts on a sign(s) that switches every sample, only in order of magnitude
//! (the measured differences are printed and stated in the README).

use fosmc::{FractionalMethod, Method};
use fosmc_report::{Comparison, MethodResult, ReproduceConfig};

/// The Table 1–3 values of one method: per joint the max and min over the trials of max|e| and max|ė|
/// (Tables 1, 2), and the step test's overshoot, rise time, settling time and RMSE (Table 3); also the
/// last trial's chattering (TV, HF-RMS) and RMSE, which the tables print beside them.
fn table_values(r: &MethodResult) -> Vec<(String, f64)> {
    let mut v = Vec::new();
    for j in 0..2 {
        let name = |what: &str| format!("{} joint {} {what}", r.method, j + 1);
        v.push((name("max over trials of max|e|"), r.max_over_trials(j, |m| m.max_abs_e)));
        v.push((name("min over trials of max|e|"), r.min_over_trials(j, |m| m.max_abs_e)));
        v.push((name("max over trials of max|de|"), r.max_over_trials(j, |m| m.max_abs_de)));
        v.push((name("min over trials of max|de|"), r.min_over_trials(j, |m| m.max_abs_de)));
        let last = &r.last()[j];
        v.push((name("last-trial RMSE(e)"), last.rmse_e));
        v.push((name("last-trial TV(u)"), last.tv_u));
        v.push((name("last-trial HF-RMS(u)"), last.hf_rms_u));
        let s = &r.step_metrics[j];
        v.push((name("step overshoot %"), s.overshoot_pct));
        v.push((name("step rise time"), s.rise_time.unwrap_or(f64::NAN)));
        v.push((name("step settling time"), s.settling_time.unwrap_or(f64::NAN)));
        v.push((name("step RMSE"), s.rmse));
    }
    v
}

/// Largest relative difference between two value lists (a time undefined in both counts as equal; an
/// overshoot of exactly 0 in both too).
fn worst(a: &[(String, f64)], b: &[(String, f64)]) -> (f64, String) {
    let mut out = (0.0f64, String::new());
    for ((name, x), (_, y)) in a.iter().zip(b) {
        let rel = if x.is_nan() && y.is_nan() || x == y {
            0.0
        } else if x.is_nan() || y.is_nan() {
            f64::INFINITY
        } else {
            (x - y).abs() / x.abs().max(y.abs())
        };
        if rel > out.0 {
            out = (rel, format!("{name}: {x} vs {y}"));
        }
    }
    out
}

/// Tolerance 1e-6 relative (the issue's) for FISMSC and RFISMSC, on every value of `table_values`: the
/// operator differs from the direct sum by ≤ 1e-10 · Σ|w x| per sample (measured ≤ 6e-13), and those
/// loops are smooth, so the difference stays far below (measured 9.5e-15 FISMSC, 1.6e-13 RFISMSC). FISM
/// and RFISM are only required to agree to 10 % (their sign(s) flips every sample, so a 1e-13 change can
/// flip a switching decision and the trajectories part at the chattering level): measured 4.5e-7 (FISM,
/// last-trial RMSE of joint 1) and 6.5e-3 (RFISM, the same value). ISMC and RISM have no fractional
/// operator: exactly equal.
#[test]
fn fast_operator_reproduces_the_tables_of_full_memory() {
    let direct = Comparison::run(&ReproduceConfig::default(), &|| {}).unwrap();
    let mut cfg = ReproduceConfig::default();
    cfg.controller.fractional.method = FractionalMethod::FastGrunwaldLetnikov;
    let fast = Comparison::run(&cfg, &|| {}).unwrap();
    for method in Method::ALL {
        let (a, b) = (table_values(direct.get(method).unwrap()), table_values(fast.get(method).unwrap()));
        let (rel, which) = worst(&a, &b);
        eprintln!("{:8}: largest relative difference fast vs full memory {rel:.2e} ({which})", method.name());
        match method {
            Method::Fismsc | Method::Rfismsc => assert!(rel <= 1e-6, "{method}: {rel:e} at {which}"),
            Method::Ismc | Method::Rism => assert_eq!(rel, 0.0, "{method} has no fractional operator"),
            Method::Fism | Method::Rfism => assert!(rel <= 0.1, "{method}: {rel:e} at {which}"),
        }
    }
}

/// The TOML spelling of the method and its Caputo flag, and the CLI's error listing every method.
#[test]
fn fast_operator_is_configurable_by_name() {
    let cfg = ReproduceConfig::from_toml_str(
        "[controller.fractional]\nmethod = \"fast_grunwald_letnikov\"\nfast_caputo = true\n",
    )
    .unwrap();
    assert_eq!(cfg.controller.fractional.method, FractionalMethod::FastGrunwaldLetnikov);
    assert!(cfg.controller.fractional.fast_caputo);
    let out = std::process::Command::new(env!("CARGO_BIN_EXE_fosmc"))
        .args(["simulate", "--fractional-method", "fastgl", "--out", "/dev/null"])
        .output()
        .unwrap();
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(
        !out.status.success() && err.contains("`fractional_method`: fastgl") && err.contains("fast_grunwald_letnikov"),
        "{err}"
    );
}
