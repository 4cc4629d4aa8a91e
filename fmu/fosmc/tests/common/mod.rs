//! Shared by the integration tests: package both FMUs from the cdylib cargo built for this test run,
//! load them with the `fmi` crate (rust-fmi) as an importer, and capture what they log.
#![allow(dead_code)] // each test binary uses a part

use std::path::PathBuf;
use std::sync::OnceLock;

use fmi::fmi2::import::Fmi2Import;
use fmi::fmi2::instance::{CoSimulation, Common, InstanceCS};
use fmi::traits::{FmiImport, FmiInstance};
use fosmc_fmu::package::{build_all, find_cdylib};

mod shared;
#[allow(unused_imports)] // each test binary uses a part
pub use shared::*;

/// The two `.fmu` files, packaged once per test binary into a temporary directory from the cdylib next
/// to this test executable (cargo builds it with the tests: same crate, crate-type cdylib).
pub fn fmu_paths() -> &'static (PathBuf, PathBuf) {
    static PATHS: OnceLock<(tempfile::TempDir, (PathBuf, PathBuf))> = OnceLock::new();
    &PATHS
        .get_or_init(|| {
            let exe = std::env::current_exe().expect("test executable path");
            let lib = find_cdylib(&exe)
                .unwrap_or_else(|| panic!("libfosmc_fmu_cdylib.so not found next to {}", exe.display()));
            let dir = tempfile::tempdir().expect("temp dir");
            let paths = build_all(&lib, dir.path()).expect("packaging the FMUs");
            (dir, (paths[0].clone(), paths[1].clone()))
        })
        .1
}

/// The controller FMU, imported (unzipped) by the `fmi` crate.
pub fn controller_import() -> Fmi2Import {
    install_log_capture();
    fmi::import::from_path(&fmu_paths().0).expect("fmi crate imports fosmc_controller.fmu")
}

/// The plant FMU, imported by the `fmi` crate.
pub fn plant_import() -> Fmi2Import {
    install_log_capture();
    fmi::import::from_path(&fmu_paths().1).expect("fmi crate imports fosmc_plant.fmu")
}

/// Value reference of `name` in the imported model description.
pub fn vr(import: &Fmi2Import, name: &str) -> u32 {
    import
        .model_description()
        .model_variable_by_name(name)
        .unwrap_or_else(|_| panic!("no variable {name}"))
        .value_reference
}

/// Value references of several names.
pub fn vrs(import: &Fmi2Import, names: &[&str]) -> Vec<u32> {
    names.iter().map(|n| vr(import, n)).collect()
}

/// Instantiate, set the `method` enumeration (1-based), set up at t = 0 and initialise.
pub fn start_controller(import: &Fmi2Import, name: &str, method: i32) -> InstanceCS {
    let mut c = import.instantiate_cs(name, false, false).expect("instantiate controller");
    c.set_integer(&[vr(import, "method")], &[method]).expect("set method");
    FmiInstance::enter_initialization_mode(&mut c, None, 0.0, None).expect("setup + enter init");
    FmiInstance::exit_initialization_mode(&mut c).expect("exit init");
    c
}

/// Instantiate the plant with its defaults and initialise at t = 0.
pub fn start_plant(import: &Fmi2Import, name: &str) -> InstanceCS {
    let mut p = import.instantiate_cs(name, false, false).expect("instantiate plant");
    FmiInstance::enter_initialization_mode(&mut p, None, 0.0, None).expect("setup + enter init");
    FmiInstance::exit_initialization_mode(&mut p).expect("exit init");
    p
}

/// Per sample of a closed-loop run: the controller's `e1, e2, tau1, tau2` and `trial`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Sample {
    pub e: [f64; 2],
    pub tau: [f64; 2],
    pub trial: i32,
}

/// The plain master loop: `samples` steps of dt from `from_step`, plant outputs → controller inputs →
/// controller step → torques → plant step.
pub fn run_loop(
    ci: &Fmi2Import,
    pi: &Fmi2Import,
    ctrl: &mut InstanceCS,
    plant: &mut InstanceCS,
    from_step: usize,
    samples: usize,
    dt: f64,
) -> Vec<Sample> {
    let x_vr = vrs(pi, &["q1", "q2", "dq1", "dq2"]);
    let m_vr = vrs(ci, &["q1", "q2", "dq1", "dq2"]);
    let out_vr = vrs(ci, &["e1", "e2", "tau1", "tau2"]);
    let trial_vr = [vr(ci, "trial")];
    let tau_vr = vrs(pi, &["tau1", "tau2"]);
    let mut x = [0.0; 4];
    let mut out = [0.0; 4];
    let mut trial = [0];
    let mut record = Vec::with_capacity(samples);
    for n in from_step..from_step + samples {
        let t = n as f64 * dt;
        plant.get_real(&x_vr, &mut x).expect("plant outputs");
        ctrl.set_real(&m_vr, &x).expect("controller inputs");
        ctrl.do_step(t, dt, true).expect("controller step");
        ctrl.get_real(&out_vr, &mut out).expect("controller outputs");
        ctrl.get_integer(&trial_vr, &mut trial).expect("trial");
        plant.set_real(&tau_vr, &out[2..4]).expect("plant inputs");
        plant.do_step(t, dt, true).expect("plant step");
        record.push(Sample { e: [out[0], out[1]], tau: [out[2], out[3]], trial: trial[0] });
    }
    record
}

/// 1000 plant states of a native closed loop of `config`, for the benchmarks to feed cyclically.
pub fn measurements(config: &fosmc::TwoLinkControllerConfig) -> Vec<fosmc::TwoLinkMeasurement> {
    let mut ctl = fosmc::TwoLinkController::new(config.clone()).unwrap();
    let mut plant = fosmc::TwoLinkArm::paper_default();
    (0..1000)
        .map(|_| {
            let x = plant.state();
            let m = fosmc::TwoLinkMeasurement { q: x.q, dq: x.dq };
            plant.step(ctl.sample(&m, None).unwrap().tau).unwrap();
            m
        })
        .collect()
}

/// Joints 1 and 2 of a trial's series `s` (one per joint) at sample `i`.
#[allow(dead_code)]
pub fn two(s: &[Vec<f64>], i: usize) -> [f64; 2] {
    [s[0][i], s[1][i]]
}
