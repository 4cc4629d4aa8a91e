//! Shared by the integration tests and the benchmark: the controller FMU and the MuJoCo FMU of the
//! project's arm, packaged once per test binary from the cdylibs cargo built with it, imported by the
//! `fmi` crate; a plain master loop; a bare mujoco-rs harness doing what tests/cosim.py's does.
//!
//! The controller FMU is packaged through `fosmc-fmu`'s rlib, the MuJoCo FMU by this crate's packager
//! binary (cargo builds it for the tests); both from the shared libraries cargo built as the tests'
//! dev-dependencies (`cdylib/` of each FMU crate).
#![allow(dead_code)] // each test binary uses a part

use std::path::{Path, PathBuf};
use std::sync::OnceLock;

use fmi::fmi2::import::Fmi2Import;
use fmi::fmi2::instance::{CoSimulation, Common, InstanceCS};
use fmi::traits::{FmiImport, FmiInstance};
use mujoco_rs::prelude::*;

#[path = "../../../fosmc/tests/common/shared.rs"]
mod shared;
#[allow(unused_imports)] // each test binary uses a part
pub use shared::*;

/// The project's arm (as `fosmc_mujoco_fmu::package::ARM_MJCF`).
pub const ARM_MJCF: &str = "models/two_link_arm.xml";

/// The workspace root.
pub fn workspace() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../..")
}

/// (controller FMU, MuJoCo FMU of the arm with --plant-compat), packaged into a temporary folder.
pub fn fmu_paths() -> &'static (PathBuf, PathBuf) {
    static PATHS: OnceLock<(tempfile::TempDir, (PathBuf, PathBuf))> = OnceLock::new();
    &PATHS
        .get_or_init(|| {
            let exe = std::env::current_exe().expect("test executable path");
            let dir = tempfile::tempdir().expect("temp dir");
            let ctrl_lib =
                fosmc_fmu::package::find_cdylib(&exe).expect("libfosmc_fmu_cdylib.so next to the test executable");
            let controller =
                fosmc_fmu::package::build_all(&ctrl_lib, dir.path()).expect("packaging the controller FMU")[0].clone();
            let mujoco = dir.path().join("fosmc_mujoco.fmu");
            package(&workspace().join(ARM_MJCF), &mujoco, &["--plant-compat"]);
            (dir, (controller, mujoco))
        })
        .1
}

/// Package `mjcf` into `out` with `package-mujoco-fmu` and the packaging `options` (`--plant-compat`,
/// `--controller`), from the cdylib cargo built with this test binary.
pub fn package(mjcf: &Path, out: &Path, options: &[&str]) {
    let exe = std::env::current_exe().expect("test executable path");
    let library = fmu_glue::package::find_cdylib(&exe, fosmc_mujoco_fmu::package::LIB_NAME)
        .expect("libfosmc_mujoco_fmu_cdylib.so next to the test executable");
    let status = std::process::Command::new(env!("CARGO_BIN_EXE_package-mujoco-fmu"))
        .arg("--mjcf")
        .arg(mjcf)
        .args(options)
        .arg("--lib")
        .arg(&library)
        .args(["--mujoco-dir", env!("MUJOCO_DYNAMIC_LINK_DIR"), "--out"])
        .arg(out)
        .status()
        .expect("run package-mujoco-fmu");
    assert!(status.success(), "packaging {} with {options:?}", mjcf.display());
}

pub fn controller_import() -> Fmi2Import {
    fmi::import::from_path(&fmu_paths().0).expect("fmi crate imports fosmc_controller.fmu")
}

pub fn mujoco_import() -> Fmi2Import {
    fmi::import::from_path(&fmu_paths().1).expect("fmi crate imports fosmc_mujoco.fmu")
}

pub fn vrs(import: &Fmi2Import, names: &[impl AsRef<str>]) -> Vec<u32> {
    names
        .iter()
        .map(|n| {
            let n = n.as_ref();
            import
                .model_description()
                .model_variable_by_name(n)
                .unwrap_or_else(|_| panic!("no variable {n}"))
                .value_reference
        })
        .collect()
}

/// Instantiate, set the Integer/Enumeration parameters `ints`, initialise at t = 0.
pub fn start(import: &Fmi2Import, name: &str, ints: &[(&str, i32)]) -> InstanceCS {
    let mut i = import.instantiate_cs(name, false, false).expect("instantiate");
    for (k, v) in ints {
        i.set_integer(&vrs(import, &[k]), &[*v]).expect("set parameter");
    }
    FmiInstance::enter_initialization_mode(&mut i, None, 0.0, None).expect("setup + enter init");
    FmiInstance::exit_initialization_mode(&mut i).expect("exit init");
    i
}

/// One sample of a closed loop: the measured state at t_n and the controller's e, tau and trial.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Sample {
    pub x: [f64; 4],
    pub e: [f64; 2],
    pub tau: [f64; 2],
    pub trial: i32,
}

/// The plain master: at t_n, plant outputs → controller inputs, controller step, torques → plant, plant
/// step; `samples` samples.
pub struct Loop {
    pub ctrl: InstanceCS,
    pub plant: InstanceCS,
    x_vr: Vec<u32>,
    m_vr: Vec<u32>,
    out_vr: Vec<u32>,
    trial_vr: Vec<u32>,
    tau_vr: Vec<u32>,
    n: usize,
}

impl Loop {
    pub fn new(ci: &Fmi2Import, pi: &Fmi2Import, tag: &str, method: i32) -> Loop {
        const STATE: [&str; 4] = ["q1", "q2", "dq1", "dq2"];
        Loop {
            ctrl: start(ci, &format!("ctrl-{tag}"), &[("method", method)]),
            plant: start(pi, &format!("plant-{tag}"), &[]),
            x_vr: vrs(pi, &STATE),
            m_vr: vrs(ci, &STATE),
            out_vr: vrs(ci, &["e1", "e2", "tau1", "tau2"]),
            trial_vr: vrs(ci, &["trial"]),
            tau_vr: vrs(pi, &["tau1", "tau2"]),
            n: 0,
        }
    }

    pub fn sample(&mut self, dt: f64) -> Sample {
        let t = self.n as f64 * dt;
        let (mut x, mut out, mut trial) = ([0.0; 4], [0.0; 4], [0]);
        self.plant.get_real(&self.x_vr, &mut x).expect("plant outputs");
        self.ctrl.set_real(&self.m_vr, &x).expect("controller inputs");
        self.ctrl.do_step(t, dt, true).expect("controller step");
        self.ctrl.get_real(&self.out_vr, &mut out).expect("controller outputs");
        self.ctrl.get_integer(&self.trial_vr, &mut trial).expect("trial");
        self.plant.set_real(&self.tau_vr, &out[2..4]).expect("plant inputs");
        self.plant.do_step(t, dt, true).expect("plant step");
        self.n += 1;
        Sample { x, e: [out[0], out[1]], tau: [out[2], out[3]], trial: trial[0] }
    }
}

/// The project's arm stepped by mujoco-rs as tests/cosim.py's harness steps it: ctrl = tau and
/// qfrc_applied = -F(t_n) held over one mj_step; qpos/qvel/ctrl/qfrc_applied and time reset per trial.
pub struct Harness {
    data: MjData<Box<MjModel>>,
    disturbance: fosmc::Disturbance,
    x0: fosmc::TwoLinkState,
    dt: f64,
    pub k: usize,
}

impl Harness {
    pub fn new() -> Harness {
        let model = MjModel::from_xml(workspace().join(ARM_MJCF)).expect("the arm compiles");
        let dt = model.opt().timestep;
        let p = fosmc::experiment::PlantConfig::default();
        let mut h =
            Harness { data: MjData::new(Box::new(model)), disturbance: p.disturbance, x0: p.initial_state, dt, k: 0 };
        h.reset();
        h
    }

    pub fn reset(&mut self) {
        self.data.set_time(0.0);
        self.data.qpos_mut().copy_from_slice(&self.x0.q);
        self.data.qvel_mut().copy_from_slice(&self.x0.dq);
        self.data.ctrl_mut().fill(0.0);
        self.data.qfrc_applied_mut().fill(0.0);
        self.k = 0;
    }

    pub fn state(&self) -> [f64; 4] {
        let (q, v) = (self.data.qpos(), self.data.qvel());
        [q[0], q[1], v[0], v[1]]
    }

    pub fn step(&mut self, tau: [f64; 2]) {
        let f = self.disturbance.at(self.k as f64 * self.dt);
        self.data.ctrl_mut().copy_from_slice(&tau);
        self.data.qfrc_applied_mut().fill(-f);
        self.data.step();
        self.k += 1;
    }
}
