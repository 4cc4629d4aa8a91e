//! Controller FMU + plant FMU, loaded and driven by the `fmi` crate with a plain master loop, give the
//! native library's numbers: 10 trials of every method, compared sample by sample.
//!
//! Tolerance: exact (0). The FMUs run the same library code on the same inputs in the same order as
//! `fosmc::Experiment::run` (the plant restarts by itself at each boundary, the controller applies the
//! learning update by itself), so every floating-point operation is the same.

mod common;

use common::*;
use fosmc::{Experiment, ExperimentConfig, Method};

#[test]
fn ten_trials_of_every_method_equal_the_native_run() {
    let (ci, pi) = (controller_import(), plant_import());
    for (k, method) in Method::ALL.into_iter().enumerate() {
        let native = Experiment::run(&ExperimentConfig::paper_tracking(method)).expect("native run");
        let cfg = &native.config.controller;
        let n = cfg.samples_per_trial().unwrap();
        let mut ctrl = start_controller(&ci, &format!("loop-ctrl-{method}"), k as i32 + 1);
        let mut plant = start_plant(&pi, &format!("loop-plant-{method}"));
        let fmu = run_loop(&ci, &pi, &mut ctrl, &mut plant, 0, n * native.trials.len(), cfg.sample_time);
        for (trial, record) in native.trials.iter().enumerate() {
            for (i, s) in record.samples.iter().enumerate() {
                let f = fmu[trial * n + i];
                assert_eq!(f.trial as usize, record.trial, "{method}: trial number at sample {i} of trial {}", record.trial);
                assert_eq!(f.e, s.e, "{method}: e at trial {} sample {i}", record.trial);
                assert_eq!(f.tau, s.u, "{method}: tau at trial {} sample {i}", record.trial);
            }
            let fmu_max = (0..2).map(|j| fmu[trial * n..(trial + 1) * n].iter().map(|f| f.e[j].abs()).fold(0.0, f64::max));
            let native_max = (0..2).map(|j| fosmc::metrics::TrialMetrics::of(record, j, cfg.trial_length).max_abs_e);
            assert!(fmu_max.eq(native_max), "{method}: per-trial max|e| of trial {}", record.trial);
        }
    }
}
