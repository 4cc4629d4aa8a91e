//! Direct feedthrough of the arm controller FMU (`fosmc_arm_controller.fmu` of the six-joint gallery arm),
//! through the `fmi` crate, as fmu/fosmc/tests/feedthrough.rs checks the two-link controller FMU: reading
//! an output after new inputs gives the sample at the communication point, computed from the state before
//! it; repeated reads and sets advance nothing; inputs changed after a read take the sample again from
//! the same state; `fmi2DoStep` commits the sample once; a state taken with a sample read ahead restores
//! it. Every value is compared with the native [`ArmController`] (same nominal model, same parameters)
//! fed the same inputs, exactly: the FMU runs the same library code on the same numbers in the same order.
//!
//! The measurement is a smooth synthetic trajectory (no plant): what is tested is which sample the
//! outputs show, not the loop. Trials of 0.05 s (50 samples), so that three trial boundaries (learning
//! updates, operator restarts) fall inside the runs.

mod common;

use common::vrs;
use std::path::PathBuf;
use std::sync::OnceLock;

use fmi::fmi2::import::Fmi2Import;
use fmi::fmi2::instance::{CoSimulation, Common, InstanceCS};
use fmi::traits::{FmiInstance, FmiStatus};
use fosmc::nominal::Scaled;
use fosmc::{ArmController, ArmControllerConfig, Method};
use fosmc_mujoco::arm::ControlledArm;
use fosmc_mujoco::nominal::MujocoNominal;
use fosmc_mujoco_fmu::package::{package_controller, Inputs};
use mujoco_rs::prelude::*;

const ARM: &str = "models/six_joint_arm.xml";
const JOINTS: [&str; 6] = ["base_yaw", "shoulder", "elbow", "wrist_roll", "wrist_pitch", "flange_roll"];
const DT: f64 = 1e-3;
const TRIAL: f64 = 0.05;
const SAMPLES: usize = 160;

fn mjcf() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../..").join(ARM)
}

/// The arm controller FMU of the six-joint arm, packaged once per test binary from the cdylib cargo built
/// with it.
fn import() -> Fmi2Import {
    static PATH: OnceLock<(tempfile::TempDir, PathBuf)> = OnceLock::new();
    let (_, path) = PATH.get_or_init(|| {
        let exe = std::env::current_exe().expect("test executable path");
        let library = fmu_glue::package::find_cdylib(&exe, fosmc_mujoco_fmu::package::LIB_NAME)
            .expect("libfosmc_mujoco_fmu_cdylib.so next to the test executable");
        let dir = tempfile::tempdir().expect("temp dir");
        let inputs = Inputs { library, mujoco_dir: PathBuf::from(env!("MUJOCO_DYNAMIC_LINK_DIR")) };
        let out = package_controller(&mjcf(), None, &inputs, &dir.path().join("six_controller.fmu"))
            .expect("packaging the arm controller FMU");
        (dir, out)
    });
    fmi::import::from_path(path).expect("fmi crate imports the arm controller FMU")
}

fn names(kind: &str) -> Vec<String> {
    JOINTS.iter().map(|j| format!("{kind}_{j}")).collect()
}

/// The native controller the FMU holds: the defaults for `method`, trials of [`TRIAL`], nominal model
/// ρ · mj_inverse of the arm with the FMU's default ρ.
fn native(method: Method) -> ArmController<Scaled<MujocoNominal>> {
    let model = MjModel::from_xml(mjcf()).expect("the arm compiles");
    let arm = ControlledArm::of(&model).unwrap();
    let rho = fosmc::TwoLinkControllerConfig::default().model_scale;
    let nominal = Scaled::new(MujocoNominal::new(model, &arm).unwrap(), rho).unwrap();
    let config = ArmControllerConfig { trial_length: TRIAL, ..ArmControllerConfig::for_joints(method, JOINTS.len()) };
    ArmController::new(config, nominal).unwrap().with_joint_names(&arm.names()).unwrap()
}

/// The measurement at sample `n`: q then q̇ of the six joints (smooth, within the joints' ranges).
fn measurement(n: usize) -> Vec<f64> {
    let t = n as f64 * DT;
    let q = (0..6).map(|j| 0.4 * (3.0 * t + j as f64).sin());
    let dq = (0..6).map(|j| 1.2 * (3.0 * t + j as f64).cos() + 0.01 * j as f64);
    q.chain(dq).collect()
}

/// What an output read shows, against the native sample: tau, then e, then s of the six joints.
fn native_outputs(c: &mut ArmController<Scaled<MujocoNominal>>, x: &[f64]) -> Vec<f64> {
    let out = c.sample(&x[..6], &x[6..], None).unwrap();
    let mut v = out.tau.clone();
    v.extend(out.joints.iter().map(|j| j.e));
    v.extend(out.joints.iter().map(|j| j.s));
    v
}

struct Fmu {
    c: InstanceCS,
    inputs: Vec<u32>,
    outputs: Vec<u32>,
}

impl Fmu {
    /// Instantiated, `method` and `trial_length` set, in initialization mode.
    fn new(import: &Fmi2Import, name: &str, method: Method) -> Fmu {
        let mut c = import.instantiate_cs(name, false, false).expect("instantiate the arm controller");
        let k = Method::ALL.iter().position(|m| *m == method).unwrap() as i32 + 1;
        c.set_integer(&vrs(import, &["method"]), &[k]).unwrap();
        c.set_real(&vrs(import, &["trial_length"]), &[TRIAL]).unwrap();
        FmiInstance::enter_initialization_mode(&mut c, None, 0.0, None).unwrap();
        let inputs = vrs(import, &[names("q"), names("dq")].concat());
        let outputs = vrs(import, &[names("tau"), names("e"), names("s")].concat());
        Fmu { c, inputs, outputs }
    }

    fn set(&mut self, x: &[f64]) {
        self.c.set_real(&self.inputs, x).unwrap();
    }

    fn read(&mut self) -> Vec<f64> {
        let mut v = vec![0.0; self.outputs.len()];
        self.c.get_real(&self.outputs, &mut v).unwrap();
        v
    }
}

/// fmpy's container schedule, written out: in initialization mode the inputs are set and the outputs
/// read (the sample at t_0, read ahead); then at every t_n the FMU steps and the next inputs are set and
/// the outputs read. Every read is the native sample of the inputs just set.
#[test]
fn a_master_that_reads_before_it_steps_gets_the_native_samples() {
    let import = import();
    for method in [Method::Ismc, Method::Fism, Method::Rfismsc] {
        let mut reference = native(method);
        let mut fmu = Fmu::new(&import, &format!("ahead-{method}"), method);
        fmu.set(&measurement(0));
        assert_eq!(
            fmu.read(),
            native_outputs(&mut reference, &measurement(0)),
            "{method}: sample 0 read in initialization mode"
        );
        FmiInstance::exit_initialization_mode(&mut fmu.c).unwrap();
        for n in 1..SAMPLES {
            fmu.c.do_step((n - 1) as f64 * DT, DT, true).unwrap();
            fmu.set(&measurement(n));
            assert_eq!(
                fmu.read(),
                native_outputs(&mut reference, &measurement(n)),
                "{method}: sample {n} read before its step"
            );
        }
        assert_eq!(reference.trial(), 4, "three trial boundaries were crossed");
    }
}

/// A master that changes its mind within each communication point: it sets wrong inputs and reads, sets
/// the right ones and reads twice, sets them again and reads, steps, and reads after the step. Every read
/// with the right inputs, and the one after the step, is the native sample; until inputs are set the
/// outputs are the previous sample's. And a master that sets, steps, then reads (Gauss–Seidel, no read
/// ahead: the in-place path) gets the same numbers.
#[test]
fn reads_and_repeated_sets_advance_nothing_and_the_step_commits_once() {
    let import = import();
    let method = Method::Rfismsc;
    let mut reference = native(method);
    let mut fmu = Fmu::new(&import, "mind-changer", method);
    FmiInstance::exit_initialization_mode(&mut fmu.c).unwrap();
    let mut gauss_seidel = Fmu::new(&import, "gauss-seidel", method);
    FmiInstance::exit_initialization_mode(&mut gauss_seidel.c).unwrap();
    let mut previous = vec![0.0; 18];
    for n in 0..SAMPLES {
        let t = n as f64 * DT;
        let x = measurement(n);
        let expected = native_outputs(&mut reference, &x);
        assert_eq!(fmu.read(), previous, "sample {n}: outputs before new inputs");
        let wrong: Vec<f64> = x.iter().map(|v| v + 0.05).collect();
        fmu.set(&wrong);
        assert_ne!(fmu.read(), expected, "sample {n}: other inputs give other outputs");
        fmu.set(&x);
        for _ in 0..2 {
            assert_eq!(fmu.read(), expected, "sample {n}: read before the step");
        }
        fmu.set(&x);
        assert_eq!(fmu.read(), expected, "sample {n}: the same inputs set again");
        // Set to other values and back: the same bits, nothing is taken again.
        fmu.set(&x[..6].iter().chain(&wrong[6..]).copied().collect::<Vec<_>>());
        fmu.set(&x);
        assert_eq!(fmu.read(), expected, "sample {n}: set to other values and back");
        // Read with other inputs, then the right ones set and not read: the step takes the sample again
        // from the state before it.
        fmu.set(&wrong);
        assert_ne!(fmu.read(), expected);
        fmu.set(&x);
        fmu.c.do_step(t, DT, true).unwrap();
        assert_eq!(fmu.read(), expected, "sample {n}: after the step the outputs keep the sample's values");
        gauss_seidel.set(&x);
        gauss_seidel.c.do_step(t, DT, true).unwrap();
        assert_eq!(gauss_seidel.read(), expected, "sample {n}: set, step, read");
        previous = expected;
    }
}

/// An FMU state taken with a sample read ahead (after the inputs were set, before the step) restores to
/// the same outputs, and stepping from it gives the same next outputs as stepping from the original; so
/// does the state serialised and deserialised. The state's checks see the pending sample: edited
/// counters or pending outputs are refused at fmi2SetFMUstate, and the instance steps on.
#[test]
fn a_state_taken_with_a_sample_read_ahead_restores_it() {
    let import = import();
    let mut fmu = Fmu::new(&import, "state-ahead", Method::Fismsc);
    FmiInstance::exit_initialization_mode(&mut fmu.c).unwrap();
    for n in 0..7 {
        fmu.set(&measurement(n));
        fmu.c.do_step(n as f64 * DT, DT, true).unwrap();
    }
    fmu.set(&measurement(7));
    let ahead = fmu.read();
    let state = fmu.c.get_fmu_state().unwrap();
    let bytes = fmu.c.serialize_fmu_state(&state).unwrap();
    let t = 7.0 * DT;
    fmu.c.do_step(t, DT, true).unwrap();
    assert_eq!(fmu.read(), ahead, "committed");
    fmu.set(&measurement(8));
    let next = fmu.read();
    assert_ne!(next, ahead);
    let deserialized = fmu.c.deserialize_fmu_state(&bytes).unwrap();
    for (what, s) in [("fmi2GetFMUstate", &state), ("serialised and deserialised", &deserialized)] {
        assert!(fmu.c.set_fmu_state(s).ok().is_ok(), "fmi2SetFMUstate ({what})");
        assert_eq!(fmu.read(), ahead, "{what}: the restored outputs are those of the moment the state was taken");
        fmu.c.do_step(t, DT, true).unwrap();
        assert_eq!(fmu.read(), ahead, "{what}: the restored pending sample is committed");
        fmu.set(&measurement(8));
        assert_eq!(fmu.read(), next, "{what}: the sample after it");
    }
    // Edited: the counters no longer fit, it claims no input was set, or its outputs are not those of
    // its inputs (the step commits them without computing them again).
    let (guid, json): (String, serde_json::Value) = fmu_glue::state::decode(&bytes).unwrap();
    let pending =
        json["model"]["feedthrough"]["pending"].as_object().expect("the serialised state holds the pending sample");
    assert_eq!(
        pending.keys().map(String::as_str).collect::<Vec<_>>(),
        ["inputs", "out"],
        "its inputs and outputs only"
    );
    type Edit = fn(&mut serde_json::Value);
    let edits: [(&str, Edit); 4] = [
        ("steps", |v| v["model"]["steps"] = 3.into()),
        ("fresh", |v| v["model"]["feedthrough"]["fresh"] = false.into()),
        ("pending tau", |v| v["model"]["feedthrough"]["pending"]["out"]["tau"][0] = 1.5.into()),
        ("pending q", |v| v["model"]["feedthrough"]["pending"]["inputs"]["q"][0] = 0.25.into()),
    ];
    for (what, edit) in edits {
        let mut v = json.clone();
        edit(&mut v);
        assert!(fmu.c.set_fmu_state(&state).ok().is_ok());
        // Refused when deserialised (the glue's clock no longer fits the counters) or when restored.
        if let Ok(edited) = fmu.c.deserialize_fmu_state(&fmu_glue::state::encode(&guid, &v).unwrap()) {
            assert!(fmu.c.set_fmu_state(&edited).ok().is_err(), "an edited `{what}` was restored");
        }
        fmu.c.do_step(t, DT, true).unwrap_or_else(|e| panic!("a refused `{what}` state broke the instance: {e:?}"));
        assert_eq!(fmu.read(), ahead, "a refused `{what}` state left the instance as it was");
    }
}
