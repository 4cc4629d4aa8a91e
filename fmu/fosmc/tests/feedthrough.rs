//! Direct feedthrough of the controller FMU: reading an output after new inputs gives
//! the sample at the communication point, peeked without changing the controller; repeated reads and sets
//! advance nothing; `fmi2DoStep` commits the sample once. Checked against the native run, exactly (the
//! same library code on the same numbers in the same order, see `closed_loop.rs`).

mod common;

use common::*;
use fmi::fmi2::import::Fmi2Import;
use fmi::fmi2::instance::{CoSimulation, Common, InstanceCS};
use fmi::traits::{FmiInstance, FmiStatus};
use fosmc::{Experiment, ExperimentConfig, Method};

const STATE: [&str; 4] = ["q1", "q2", "dq1", "dq2"];

/// The master of fmpy's container FMU, written out: in initialization mode plant outputs → controller
/// inputs, controller torque → plant inputs; then at every t both FMUs step and the connections are walked
/// again in the same order (plant → controller first), each get followed by its set.
fn exchange_after_step(
    ci: &Fmi2Import,
    pi: &Fmi2Import,
    method: i32,
    name: &str,
    samples: usize,
    dt: f64,
) -> Vec<[f64; 2]> {
    let (x_vr, m_vr, tau_out, tau_in) =
        (vrs(pi, &STATE), vrs(ci, &STATE), vrs(ci, &["tau1", "tau2"]), vrs(pi, &["tau1", "tau2"]));
    let mut c = ci.instantiate_cs(&format!("{name}-ctrl"), false, false).unwrap();
    let mut p = pi.instantiate_cs(&format!("{name}-plant"), false, false).unwrap();
    c.set_integer(&[vr(ci, "method")], &[method]).unwrap();
    FmiInstance::enter_initialization_mode(&mut c, None, 0.0, None).unwrap();
    FmiInstance::enter_initialization_mode(&mut p, None, 0.0, None).unwrap();
    let (mut x, mut tau) = ([0.0; 4], [0.0; 2]);
    let exchange = |c: &mut InstanceCS, p: &mut InstanceCS, x: &mut [f64; 4], tau: &mut [f64; 2]| {
        for i in 0..4 {
            p.get_real(&x_vr[i..i + 1], &mut x[i..i + 1]).unwrap();
            c.set_real(&m_vr[i..i + 1], &x[i..i + 1]).unwrap();
        }
        for j in 0..2 {
            c.get_real(&tau_out[j..j + 1], &mut tau[j..j + 1]).unwrap();
            p.set_real(&tau_in[j..j + 1], &tau[j..j + 1]).unwrap();
        }
    };
    exchange(&mut c, &mut p, &mut x, &mut tau);
    FmiInstance::exit_initialization_mode(&mut c).unwrap();
    FmiInstance::exit_initialization_mode(&mut p).unwrap();
    let mut record = vec![tau];
    for n in 0..samples - 1 {
        let t = n as f64 * dt;
        c.do_step(t, dt, true).unwrap();
        p.do_step(t, dt, true).unwrap();
        exchange(&mut c, &mut p, &mut x, &mut tau);
        record.push(tau);
    }
    record
}

#[test]
fn a_master_that_exchanges_after_stepping_runs_the_native_loop() {
    let (ci, pi) = (controller_import(), plant_import());
    for method in [Method::Ismc, Method::Fism, Method::Rfismsc] {
        let mut config = ExperimentConfig::paper_tracking(method);
        config.trials = 2;
        let native = Experiment::run(&config).unwrap();
        let n = native.config.controller.samples_per_trial().unwrap();
        let k = Method::ALL.iter().position(|m| *m == method).unwrap() as i32 + 1;
        let fmu = exchange_after_step(
            &ci,
            &pi,
            k,
            &format!("exchange-{method}"),
            2 * n,
            native.config.controller.sample_time,
        );
        for (trial, record) in native.trials.iter().enumerate() {
            for i in 0..record.len() {
                assert_eq!(
                    fmu[trial * n + i],
                    two(&record.u, i),
                    "{method}: torque of trial {} sample {i}",
                    record.trial
                );
            }
        }
    }
}

/// A master that changes its mind within each communication point: it sets wrong inputs and reads, sets
/// the right ones and reads twice, sets them again and reads, steps, and reads after the step. Every read
/// with the right inputs, and the one after the step, is the native sample; the run stays the native one.
#[test]
fn reads_and_repeated_sets_advance_nothing_and_the_step_commits_once() {
    let (ci, pi) = (controller_import(), plant_import());
    let method = Method::Rfismsc;
    let native = Experiment::run(&ExperimentConfig { trials: 1, ..ExperimentConfig::paper_tracking(method) }).unwrap();
    let dt = native.config.controller.sample_time;
    let mut ctrl = start_controller(&ci, "feedthrough-ctrl", 6);
    let mut plant = start_plant(&pi, "feedthrough-plant");
    let (x_vr, m_vr, tau_out, tau_in) =
        (vrs(&pi, &STATE), vrs(&ci, &STATE), vrs(&ci, &["tau1", "tau2"]), vrs(&pi, &["tau1", "tau2"]));
    let e_vr = vrs(&ci, &["e1", "e2"]);
    let (mut x, mut tau, mut e) = ([0.0; 4], [0.0; 2], [0.0; 2]);
    let mut previous: Option<[f64; 2]> = None;
    for n in 0..native.trials[0].len() {
        let u = two(&native.trials[0].u, n);
        let t = n as f64 * dt;
        // Until inputs are set, the outputs are those of the previous sample.
        ctrl.get_real(&tau_out, &mut tau).unwrap();
        assert_eq!(tau, previous.unwrap_or([0.0; 2]), "sample {n}: outputs before new inputs");
        plant.get_real(&x_vr, &mut x).unwrap();
        let wrong = [x[0] + 0.1, x[1] - 0.2, x[2] * 2.0, -x[3]];
        ctrl.set_real(&m_vr, &wrong).unwrap();
        ctrl.get_real(&tau_out, &mut tau).unwrap();
        assert_ne!(tau, u, "sample {n}: other inputs give another torque");
        ctrl.set_real(&m_vr, &x).unwrap();
        for _ in 0..2 {
            ctrl.get_real(&tau_out, &mut tau).unwrap();
            assert_eq!(tau, u, "sample {n}: torque read before the step");
            ctrl.get_real(&e_vr, &mut e).unwrap();
            assert_eq!(e, two(&native.trials[0].e, n), "sample {n}: e read before the step");
        }
        ctrl.set_real(&m_vr, &x).unwrap();
        ctrl.get_real(&tau_out, &mut tau).unwrap();
        assert_eq!(tau, u, "sample {n}: the same inputs set again");
        ctrl.do_step(t, dt, true).unwrap();
        ctrl.get_real(&tau_out, &mut tau).unwrap();
        assert_eq!(tau, u, "sample {n}: after the step the outputs keep the sample's values");
        plant.set_real(&tau_in, &tau).unwrap();
        plant.do_step(t, dt, true).unwrap();
        previous = Some(tau);
    }
}

/// An FMU state taken with a sample read ahead (after the inputs were set, before the step) restores to
/// the same outputs, and stepping from it gives the same next outputs as stepping from the original.
#[test]
fn a_state_taken_with_a_sample_read_ahead_restores_it() {
    let (ci, pi) = (controller_import(), plant_import());
    let mut ctrl = start_controller(&ci, "ahead-ctrl", 4);
    let mut plant = start_plant(&pi, "ahead-plant");
    let (x_vr, m_vr, tau_out) = (vrs(&pi, &STATE), vrs(&ci, &STATE), vrs(&ci, &["tau1", "tau2"]));
    let mut x = [0.0; 4];
    plant.get_real(&x_vr, &mut x).unwrap();
    ctrl.set_real(&m_vr, &x).unwrap();
    let mut ahead = [0.0; 2];
    ctrl.get_real(&tau_out, &mut ahead).unwrap();
    let state = ctrl.get_fmu_state().unwrap();
    ctrl.do_step(0.0, 1e-3, true).unwrap();
    let mut after = [0.0; 2];
    ctrl.get_real(&tau_out, &mut after).unwrap();
    assert_eq!(after, ahead);
    assert!(ctrl.set_fmu_state(&state).ok().is_ok(), "fmi2SetFMUstate");
    let mut restored = [0.0; 2];
    ctrl.get_real(&tau_out, &mut restored).unwrap();
    assert_eq!(restored, ahead, "the restored outputs are those of the moment the state was taken");
    ctrl.do_step(0.0, 1e-3, true).unwrap();
    ctrl.get_real(&tau_out, &mut restored).unwrap();
    assert_eq!(restored, after);
}

/// The serialised state of a sample read ahead holds its inputs and outputs only (the controller is the
/// running one: no copy of it), and its outputs are checked against its inputs when restored — the step
/// commits them without computing them again — so an edited pending output or input is refused, and the
/// instance steps on from where it was.
#[test]
fn a_pending_sample_is_inputs_and_outputs_checked_when_restored() {
    let ci = controller_import();
    let mut ctrl = start_controller(&ci, "pending-ctrl", 6);
    let (m_vr, tau_out) = (vrs(&ci, &STATE), vrs(&ci, &["tau1", "tau2"]));
    for n in 0..70 {
        ctrl.set_real(&m_vr, &[0.01 * n as f64, 1.0, 3.0, -0.5]).unwrap();
        ctrl.do_step(n as f64 * 1e-3, 1e-3, true).unwrap();
    }
    ctrl.set_real(&m_vr, &[0.3, 1.1, 2.0, 0.0]).unwrap();
    let mut ahead = [0.0; 2];
    ctrl.get_real(&tau_out, &mut ahead).unwrap();
    let state = ctrl.get_fmu_state().unwrap();
    let bytes = ctrl.serialize_fmu_state(&state).unwrap();
    let (guid, json) = state_value(&bytes);
    let pending = &json["model"]["feedthrough"]["pending"];
    let keys: Vec<&str> = pending.as_object().expect("a pending sample").keys().map(String::as_str).collect();
    assert_eq!(keys, ["inputs", "out"], "inputs and outputs only");
    type Edit = fn(&mut serde_json::Value);
    let edits: [(&str, Edit); 2] = [
        ("the pending torque", |v| v["model"]["feedthrough"]["pending"]["out"]["tau"][0] = 1.5.into()),
        ("the pending input", |v| v["model"]["feedthrough"]["pending"]["inputs"]["measurement"]["q"][0] = 0.31.into()),
    ];
    for (what, edit) in edits {
        let mut v = json.clone();
        edit(&mut v);
        let refused = ctrl.deserialize_fmu_state(&state_bytes(&guid, &v)).map(|s| ctrl.set_fmu_state(&s).ok());
        assert!(!matches!(refused, Ok(Ok(_))), "{what} edited was accepted");
        let msg = last_error("pending-ctrl").unwrap_or_default();
        assert!(msg.contains("not those of its inputs"), "{what}: {msg}");
    }
    let mut shown = [0.0; 2];
    ctrl.get_real(&tau_out, &mut shown).unwrap();
    assert_eq!(shown, ahead, "the refused states left the pending sample as it was");
    ctrl.do_step(70e-3, 1e-3, true).unwrap();
    ctrl.get_real(&tau_out, &mut shown).unwrap();
    assert_eq!(shown, ahead, "committed");
}
