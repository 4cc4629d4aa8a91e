//! Controller FMU + plant FMU, loaded and driven by the `fmi` crate with a plain master loop, give the
//! native library's numbers: 10 trials of every method, compared sample by sample.
//!
//! Tolerance: exact (0). The FMUs run the same library code on the same inputs in the same order as
//! `fosmc::Experiment::run` (the plant restarts by itself at each boundary, the controller applies the
//! learning update by itself), so every floating-point operation is the same.

mod common;

use common::*;
use fmi::fmi2::instance::Common;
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
            for i in 0..record.len() {
                let f = fmu[trial * n + i];
                assert_eq!(
                    f.trial as usize, record.trial,
                    "{method}: trial number at sample {i} of trial {}",
                    record.trial
                );
                assert_eq!(f.e, two(&record.e, i), "{method}: e at trial {} sample {i}", record.trial);
                assert_eq!(f.tau, two(&record.u, i), "{method}: tau at trial {} sample {i}", record.trial);
            }
            let fmu_max =
                (0..2).map(|j| fmu[trial * n..(trial + 1) * n].iter().map(|f| f.e[j].abs()).fold(0.0, f64::max));
            let native_max = (0..2).map(|j| record.metrics(j, cfg.trial_length).max_abs_e);
            assert!(fmu_max.eq(native_max), "{method}: per-trial max|e| of trial {}", record.trial);
        }
    }
}

#[test]
fn instances_in_one_process_are_independent() {
    // Two closed loops (ismc, rfismsc) stepped alternately in one process equal their separate native
    // runs (first trial), exactly.
    let (ci, pi) = (controller_import(), plant_import());
    let methods = [Method::Ismc, Method::Rfismsc];
    let native: Vec<_> = methods
        .iter()
        .map(|m| Experiment::run(&ExperimentConfig { trials: 1, ..ExperimentConfig::paper_tracking(*m) }).unwrap())
        .collect();
    let mut loops: Vec<_> = methods
        .iter()
        .map(|m| {
            let k = Method::ALL.iter().position(|a| a == m).unwrap() as i32 + 1;
            (start_controller(&ci, &format!("indep-ctrl-{m}"), k), start_plant(&pi, &format!("indep-plant-{m}")))
        })
        .collect();
    let n = native[0].trials[0].len();
    let mut records = [Vec::new(), Vec::new()];
    for step in 0..n {
        for (i, (c, p)) in loops.iter_mut().enumerate() {
            records[i].extend(run_loop(&ci, &pi, c, p, step, 1, 1e-3));
        }
    }
    for (i, nat) in native.iter().enumerate() {
        let e: Vec<[f64; 2]> = (0..n).map(|i| two(&nat.trials[0].e, i)).collect();
        let f: Vec<[f64; 2]> = records[i].iter().map(|s| s.e).collect();
        assert!(e == f, "{}: interleaved instance differs from the native run", methods[i]);
    }
}

#[test]
fn an_external_reference_equals_the_internal_one() {
    // reference = external, fed the sine reference sample by sample (trial-local time n·dt), gives the
    // same run as reference = sine. Exact: the same numbers enter the same code.
    use fmi::fmi2::instance::Common;
    use fmi::traits::FmiInstance;
    let (ci, pi) = (controller_import(), plant_import());
    let dt = 1e-3;
    let n = 5000;
    let internal = {
        let mut c = start_controller(&ci, "ext-internal", 5);
        let mut p = start_plant(&pi, "ext-internal-plant");
        run_loop(&ci, &pi, &mut c, &mut p, 0, 2 * n, dt)
    };
    let mut c = ci.instantiate_cs("ext-external", false, false).unwrap();
    c.set_integer(&vrs(&ci, &["method", "reference"]), &[5, 3]).unwrap();
    FmiInstance::enter_initialization_mode(&mut c, None, 0.0, None).unwrap();
    FmiInstance::exit_initialization_mode(&mut c).unwrap();
    let mut p = start_plant(&pi, "ext-external-plant");
    let ref_vr = vrs(&ci, &["qd1", "qd2", "dqd1", "dqd2", "ddqd1", "ddqd2"]);
    let mut external = Vec::with_capacity(2 * n);
    for step in 0..2 * n {
        let r = fosmc::Reference::Sine.at((step % n) as f64 * dt).unwrap();
        c.set_real(&ref_vr, &[r.qd[0], r.qd[1], r.dqd[0], r.dqd[1], r.ddqd[0], r.ddqd[1]]).unwrap();
        external.extend(run_loop(&ci, &pi, &mut c, &mut p, step, 1, dt));
    }
    assert!(internal == external, "external reference run differs from the internal sine");
}

/// Issue 10, item 9: the controller FMU pointed at another two-link arm (its nominal arm parameters and
/// the plant's set to the same lighter arm, model_scale = 1) runs the native loop of that arm exactly, and
/// an arm whose M(q) is not positive definite is refused by name.
#[test]
fn the_controller_can_be_pointed_at_another_arm() {
    let (ci, pi) = (controller_import(), plant_import());
    let arm = fosmc::TwoLinkParameters { nu: 6.0, a: 4.5, b: 3.0, g1: 7.0, g2: 4.0, g: 9.81 };
    let mut config = ExperimentConfig { trials: 1, ..ExperimentConfig::paper_tracking(Method::Rfismsc) };
    config.controller.arm = arm;
    config.controller.model_scale = 1.0;
    config.plant.arm = arm;
    let native = Experiment::run(&config).expect("native run on the other arm");
    let names = ["nu", "a", "b", "g1", "g2", "g"];
    let values = [arm.nu, arm.a, arm.b, arm.g1, arm.g2, arm.g];
    let mut ctrl = ci.instantiate_cs("other-arm-ctrl", false, false).unwrap();
    ctrl.set_integer(&[vr(&ci, "method")], &[6]).unwrap();
    ctrl.set_real(&vrs(&ci, &names), &values).unwrap();
    ctrl.set_real(&[vr(&ci, "model_scale")], &[1.0]).unwrap();
    fmi::traits::FmiInstance::enter_initialization_mode(&mut ctrl, None, 0.0, None).unwrap();
    fmi::traits::FmiInstance::exit_initialization_mode(&mut ctrl).unwrap();
    let mut plant = pi.instantiate_cs("other-arm-plant", false, false).unwrap();
    plant.set_real(&vrs(&pi, &names), &values).unwrap();
    fmi::traits::FmiInstance::enter_initialization_mode(&mut plant, None, 0.0, None).unwrap();
    fmi::traits::FmiInstance::exit_initialization_mode(&mut plant).unwrap();
    let cfg = &native.config.controller;
    let fmu = run_loop(&ci, &pi, &mut ctrl, &mut plant, 0, cfg.samples_per_trial().unwrap(), cfg.sample_time);
    assert_eq!(fmu.len(), native.trials[0].len(), "one FMU sample per native sample");
    for (i, sample) in fmu.iter().enumerate() {
        assert_eq!(sample.tau, two(&native.trials[0].u, i), "tau at sample {i}");
    }
    let default_run =
        Experiment::run(&ExperimentConfig { trials: 1, ..ExperimentConfig::paper_tracking(Method::Rfismsc) }).unwrap();
    assert_ne!(two(&default_run.trials[0].u, 10), two(&native.trials[0].u, 10), "the arm parameters matter");

    let mut bad = ci.instantiate_cs("other-arm-bad", false, false).unwrap();
    bad.set_real(&[vr(&ci, "b")], &[20.0]).unwrap();
    fmi::traits::FmiInstance::enter_initialization_mode(&mut bad, None, 0.0, None).unwrap();
    assert!(fmi::traits::FmiInstance::exit_initialization_mode(&mut bad).is_err());
    let msg = last_error("other-arm-bad").unwrap();
    assert!(msg.contains("`b` = 20") && msg.contains("positive definite"), "{msg}");
}
