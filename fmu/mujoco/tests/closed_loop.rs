//! Controller FMU + MuJoCo FMU through the `fmi` crate (rust-fmi), 10 trials of every method: per sample
//! equal to the native controller driving a bare mujoco-rs harness (the operations of tests/cosim.py's
//! Python harness), and within SPEC §7 of the native run against the Rust plant.
//!
//! Tolerances: the state within 1e-12 (same libmujoco, same calls; in practice 0); per-trial max|e|
//! within 1e-6 rad of the native run for ismc, rism, fismsc, rfismsc, within a factor 2 for the
//! chattering-limited fism and rfism (tests/test_mujoco.py explains why).

mod common;

use common::*;
use fosmc::{Experiment, ExperimentConfig, Method, TwoLinkController, TwoLinkMeasurement};

#[test]
fn ten_trials_of_every_method_equal_the_bare_mujoco_harness() {
    let (ci, pi) = (controller_import(), mujoco_import());
    for (k, method) in Method::ALL.into_iter().enumerate() {
        let native = Experiment::run(&ExperimentConfig::paper_tracking(method)).expect("native run");
        let cfg = &native.config.controller;
        let n = cfg.samples_per_trial().unwrap();
        let trials = native.trials.len();
        let mut fmu = Loop::new(&ci, &pi, &method.to_string(), k as i32 + 1);
        let mut controller = TwoLinkController::new(cfg.clone()).unwrap();
        let mut arm = Harness::new();
        let mut worst: f64 = 0.0;
        for trial in 0..trials {
            let mut max_e = [0.0f64; 2];
            for i in 0..n {
                let s = fmu.sample(cfg.sample_time);
                let x = arm.state();
                let out = controller.sample(&TwoLinkMeasurement { q: [x[0], x[1]], dq: [x[2], x[3]] }, None).unwrap();
                arm.step(out.tau);
                worst = s.x.iter().zip(x).fold(worst, |w, (a, b)| w.max((a - b).abs()));
                assert_eq!(s.trial as usize, trial + 1, "{method}: trial at sample {i}");
                for (m, e) in max_e.iter_mut().zip(s.e) {
                    *m = m.max(e.abs());
                }
            }
            arm.reset();
            for (j, m) in max_e.iter().enumerate() {
                let reference = native.trials[trial].metrics(j, cfg.trial_length).max_abs_e;
                let ok = match method {
                    Method::Fism | Method::Rfism => m.max(reference) / m.min(reference) <= 2.0,
                    _ => (m - reference).abs() <= 1e-6,
                };
                assert!(
                    ok,
                    "{method}: trial {} joint {}: max|e| {m} (MuJoCo FMU) vs {reference} (native)",
                    trial + 1,
                    j + 1
                );
            }
        }
        assert!(worst <= 1e-12, "{method}: MuJoCo FMU vs bare mujoco-rs harness: max |Δx| = {worst:e}");
    }
}
