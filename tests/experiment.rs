//! Whole experiments (SPEC §2): errors shrink over the trials, runs are deterministic, the unit step
//! settles, and the records have the SPEC's shape.

use fosmc::error::Error;

use fosmc::{Experiment, ExperimentConfig, Method, Reference, TwoLinkState};

fn max_abs_e(ex: &Experiment, joint: usize) -> Vec<f64> {
    ex.trials.iter().map(|tr| tr.metrics(joint, 5.0).max_abs_e).collect()
}

/// Per-trial max|e| over the 10 trials. Measured (joint 1 / joint 2, trial 1 → trial 10, rad):
/// ismc 0.0279 → 0.0059 / 0.1086 → 0.0195; rism 0.0169 → 0.0082 / 0.0227 → 0.0153;
/// fismsc 0.0181 → 0.0074 / 0.0691 → 0.0263; rfismsc 0.0163 → 0.0057 / 0.0215 → 0.0150, each strictly
/// decreasing from trial to trial. Asserted: strictly decreasing, and trial 10 ≤ 0.75 × trial 1 (the
/// weakest measured ratio is 0.70, rfismsc joint 2).
#[test]
fn errors_shrink_over_the_trials() {
    for method in [Method::Ismc, Method::Rism, Method::Fismsc, Method::Rfismsc] {
        let ex = Experiment::run(&ExperimentConfig::paper_tracking(method)).unwrap();
        assert_eq!(ex.trials.len(), 10);
        for joint in 0..2 {
            let e = max_abs_e(&ex, joint);
            eprintln!("{method} joint {}: {:?}", joint + 1, e.iter().map(|v| format!("{v:.4}")).collect::<Vec<_>>());
            for k in 1..10 {
                assert!(
                    e[k] < e[k - 1],
                    "{method} joint {}: trial {} max|e| {} ≥ trial {} {}",
                    joint + 1,
                    k + 1,
                    e[k],
                    k,
                    e[k - 1]
                );
            }
            assert!(e[9] <= 0.75 * e[0], "{method} joint {}: {:?}", joint + 1, e);
        }
    }
}

/// FISM and RFISM are chattering-limited (SPEC §7: order of magnitude only): they run, stay finite and
/// bounded (measured max|e| ≤ 0.54 rad, trial 1 of FISM joint 2), and FISM's joint 2 still improves
/// from trial 1 (0.54) to trial 10 (0.013).
#[test]
fn fractional_reaching_law_methods_run_and_stay_bounded() {
    for method in [Method::Fism, Method::Rfism] {
        let ex = Experiment::run(&ExperimentConfig::paper_tracking(method)).unwrap();
        for joint in 0..2 {
            let e = max_abs_e(&ex, joint);
            eprintln!("{method} joint {}: {:?}", joint + 1, e.iter().map(|v| format!("{v:.4}")).collect::<Vec<_>>());
            assert!(e.iter().all(|v| v.is_finite() && *v < 1.0), "{method}: {e:?}");
        }
        if method == Method::Fism {
            let e = max_abs_e(&ex, 1);
            assert!(e[9] < 0.1 * e[0], "{e:?}");
        }
    }
}

fn bits(ex: &Experiment) -> Vec<u64> {
    ex.trials
        .iter()
        .flat_map(|tr| {
            let series = [&tr.q, &tr.dq, &tr.e, &tr.de, &tr.s, &tr.u, &tr.f_hat];
            std::iter::once(&tr.t).chain(series.into_iter().flatten()).flatten()
        })
        .map(|v| v.to_bits())
        .collect()
}

/// Two runs of the same configuration are bit-identical (no hidden state, no parallel reduction).
#[test]
fn two_runs_are_bit_identical() {
    for method in [Method::Rfismsc, Method::Fism] {
        let cfg = ExperimentConfig { trials: 3, ..ExperimentConfig::paper_tracking(method) };
        let (a, b) = (Experiment::run(&cfg).unwrap(), Experiment::run(&cfg).unwrap());
        assert_eq!(bits(&a), bits(&b), "{method}");
        assert_eq!(a.trials, b.trials);
    }
}

/// Each trial has N = 5000 samples at t_n = n dt, starts from the tracking start (e(0) = ė(0) = 0
/// exactly, since the start equals the reference at t = 0), and the plant restarts every trial.
#[test]
fn trial_records_have_the_spec_shape() {
    let ex =
        Experiment::run(&ExperimentConfig { trials: 2, ..ExperimentConfig::paper_tracking(Method::Ismc) }).unwrap();
    for (k, tr) in ex.trials.iter().enumerate() {
        assert_eq!(tr.trial, k + 1);
        assert_eq!(tr.len(), 5000);
        for (n, t) in tr.t.iter().enumerate() {
            assert_eq!(*t, n as f64 * 1e-3);
        }
        let start = TwoLinkState::tracking_start();
        for j in 0..2 {
            assert_eq!((tr.q[j][0], tr.dq[j][0]), (start.q[j], start.dq[j]));
            assert_eq!((tr.e[j][0], tr.de[j][0]), (0.0, 0.0));
        }
        assert!((tr.t[4999] - 4.999).abs() < 1e-12);
        assert!((tr.qd[0][4999] - (3.0 * 4.999f64).sin()).abs() < 1e-12);
    }
    // Learning changed the torques of trial 2 from the first sample on (a_ff(0) = L s_1(0) = 0 at
    // n = 0, so compare a later sample).
    assert_ne!([ex.trials[0].u[0][100], ex.trials[0].u[1][100]], [ex.trials[1].u[0][100], ex.trials[1].u[1][100]]);
}

/// The unit-step test (SPEC §2) for ISMC: one trial of 2 s from rest, qd = [1, 1]. Measured: overshoot
/// 0.43 % / 0.23 %, rise 0.064 / 0.089 s, 2 % settling 0.101 / 0.141 s, RMSE 0.119 / 0.127 rad.
/// Asserted: it settles (within 0.3 s), overshoot < 2 %, rise < 0.15 s, and the end is within 2 %.
#[test]
fn unit_step_settles_for_ismc() {
    let cfg = ExperimentConfig::paper_step(Method::Ismc);
    assert_eq!(cfg.controller.reference, Reference::Step);
    let ex = Experiment::run(&cfg).unwrap();
    assert_eq!(ex.trials.len(), 1);
    assert_eq!(ex.trials[0].len(), 2000);
    assert_eq!([ex.trials[0].q[0][0], ex.trials[0].q[1][0]], [0.0, 0.0]);
    for joint in 0..2 {
        let m = ex.trials[0].step_metrics(joint);
        eprintln!("ismc step joint {}: {m:?}", joint + 1);
        let settle = m.settling_time.expect("settles");
        assert!(settle < 0.3, "{m:?}");
        assert!(m.overshoot_pct < 2.0, "{m:?}");
        assert!(m.rise_time.unwrap() < 0.15, "{m:?}");
        assert!(m.rmse < 0.2, "{m:?}");
        let y_end = *ex.trials[0].q[joint].last().unwrap();
        assert!((y_end - 1.0).abs() < 0.02, "{y_end}");
    }
    // Every method's step experiment runs without error.
    for method in Method::ALL {
        Experiment::run(&ExperimentConfig::paper_step(method)).unwrap();
    }
}

#[test]
fn invalid_experiments_are_rejected_naming_the_field() {
    let field = |cfg: ExperimentConfig| match Experiment::run(&cfg) {
        Err(Error::InvalidParameter { field, .. }) => field,
        other => panic!("expected InvalidParameter, got {:?}", other.map(|e| e.trials.len())),
    };
    let d = || ExperimentConfig::paper_tracking(Method::Ismc);
    assert_eq!(field(ExperimentConfig { trials: 0, ..d() }), "trials");
    let mut c = d();
    c.controller.trial_length = 0.0;
    assert_eq!(field(c), "controller.trial_length");
    let mut c = d();
    c.controller.reference = Reference::External;
    assert_eq!(field(c), "controller.reference");
    let mut c = d();
    c.controller.beta = 1.2;
    assert_eq!(field(c), "beta");
    let mut c = d();
    c.plant.initial_state.dq[1] = f64::NAN;
    assert_eq!(field(c), "plant.initial_state.dq2");
}
