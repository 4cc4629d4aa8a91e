//! Criterion benchmarks of the n-joint controller on the six-joint gallery arm
//! (`cargo bench -p fosmc-mujoco-fmu --bench arm`, or `make bench`):
//!
//! - one controller sample per method, MuJoCo inverse dynamics included (`ArmController` with the
//!   nominal model 0.8 · mj_inverse of `models/six_joint_arm.xml`), fed the measurements of a closed-loop
//!   trial in order: over a long run the controller cycles through whole trials (5000 samples, its
//!   fractional histories restarting with them), so the figure is the average over a trial;
//!   `_fast`: the same with `fast_grunwald_letnikov` (full memory at constant cost);
//! - `mj_inverse` alone (the nominal model's share);
//! - one closed-loop sample of the six-joint controller FMU + the six-joint MuJoCo plant FMU through the
//!   `fmi` crate (plant outputs → controller inputs, controller step, torques → plant, plant step), for
//!   ismc and rfismsc; samples per second = 1 / time.

use std::hint::black_box;
use std::path::PathBuf;

use criterion::{criterion_group, criterion_main, Criterion};
use fmi::fmi2::import::Fmi2Import;
use fmi::fmi2::instance::{CoSimulation, Common, InstanceCS};
use fmi::traits::{FmiImport, FmiInstance};
use mujoco_rs::prelude::*;

use fosmc::experiment::ArmPlant;
use fosmc::nominal::{NominalModel, Scaled};
use fosmc::{ArmController, ArmControllerConfig, Disturbance, FractionalMethod, Method};
use fosmc_mujoco::arm::{ControlledArm, MujocoArmPlant};
use fosmc_mujoco::nominal::MujocoNominal;

fn six() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../../models/six_joint_arm.xml")
}

fn controller(method: Method, fast: bool) -> ArmController<Scaled<MujocoNominal>> {
    let model = MjModel::from_xml(six()).expect("six-joint arm");
    let arm = ControlledArm::of(&model).expect("controllable");
    let nominal = Scaled::new(MujocoNominal::new(model, &arm).expect("nominal"), 0.8).expect("scale");
    let mut config = ArmControllerConfig::for_joints(method, arm.dof());
    if fast {
        config.fractional.method = FractionalMethod::FastGrunwaldLetnikov;
    }
    ArmController::new(config, nominal).expect("controller")
}

/// The measurements of one closed-loop trial of `method` against the MuJoCo plant (disturbance 5 N·m).
fn one_trial(method: Method) -> Vec<(Vec<f64>, Vec<f64>)> {
    let mut c = controller(method, false);
    let model = MjModel::from_xml(six()).expect("arm");
    let arm = ControlledArm::of(&model).expect("controllable");
    let mut plant =
        MujocoArmPlant::new(model, &arm, Disturbance { amplitude: 5.0, ..Disturbance::default() }).expect("plant");
    let (q0, dq0) = c.config().reference.initial_state().expect("sine");
    plant.reset(&q0, &dq0).expect("reset");
    (0..5000)
        .map(|_| {
            let (q, dq) = plant.state();
            let m = (q.to_vec(), dq.to_vec());
            let tau = c.sample(q, dq, None).expect("sample").tau.clone();
            plant.step(&tau).expect("step");
            m
        })
        .collect()
}

fn controller_sample(c: &mut Criterion) {
    let mut g = c.benchmark_group("six_joint_controller_sample");
    let kinds = Method::ALL
        .iter()
        .map(|&m| (m, false))
        .chain([Method::Fism, Method::Fismsc, Method::Rfismsc].map(|m| (m, true)));
    for (method, fast) in kinds {
        let inputs = one_trial(method);
        let mut ctl = controller(method, fast);
        let name = if fast { format!("{}_fast", method.name()) } else { method.name().to_string() };
        g.bench_function(name, |b| {
            b.iter(|| {
                let (q, dq) = &inputs[ctl.sample_index()];
                black_box(ctl.sample(black_box(q), black_box(dq), None).expect("sample").tau[0]);
            })
        });
    }
    let model = MjModel::from_xml(six()).expect("arm");
    let arm = ControlledArm::of(&model).expect("controllable");
    let mut nominal = MujocoNominal::new(model, &arm).expect("nominal");
    let (q, dq, a) = ([0.1, 0.2, -0.3, 0.4, -0.5, 0.6], [1.0; 6], [2.0; 6]);
    let mut tau = [0.0; 6];
    g.bench_function("mj_inverse alone", |b| {
        b.iter(|| nominal.inverse_dynamics(black_box(&q), &dq, &a, &mut tau).expect("inverse"))
    });
    g.finish();
}

fn package(out: &std::path::Path, controller: bool) {
    let mut cmd = std::process::Command::new(env!("CARGO_BIN_EXE_package-mujoco-fmu"));
    if controller {
        cmd.arg("--controller");
    }
    let status = cmd
        .arg("--mjcf")
        .arg(six())
        .args(["--mujoco-dir", env!("MUJOCO_DYNAMIC_LINK_DIR"), "--out"])
        .arg(out)
        .status()
        .expect("packager");
    assert!(status.success(), "packaging {}", out.display());
}

fn vrs(import: &Fmi2Import, names: &[String]) -> Vec<u32> {
    names
        .iter()
        .map(|n| {
            import.model_description().model_variable_by_name(n).unwrap_or_else(|_| panic!("no {n}")).value_reference
        })
        .collect()
}

fn start(import: &Fmi2Import, name: &str, ints: &[(&str, i32)], reals: &[(String, f64)]) -> InstanceCS {
    let mut i = import.instantiate_cs(name, false, false).expect("instantiate");
    for (k, v) in ints {
        i.set_integer(&vrs(import, &[k.to_string()]), &[*v]).expect("integer parameter");
    }
    for (k, v) in reals {
        i.set_real(&vrs(import, std::slice::from_ref(k)), &[*v]).expect("real parameter");
    }
    FmiInstance::enter_initialization_mode(&mut i, None, 0.0, None).expect("enter init");
    FmiInstance::exit_initialization_mode(&mut i).expect("exit init");
    i
}

fn closed_loop(c: &mut Criterion) {
    let dir = tempfile::tempdir().expect("temp dir");
    let (cp, pp) = (dir.path().join("six_controller.fmu"), dir.path().join("six_plant.fmu"));
    package(&cp, true);
    package(&pp, false);
    let (ci, pi): (Fmi2Import, Fmi2Import) =
        (fmi::import::from_path(&cp).expect("controller"), fmi::import::from_path(&pp).expect("plant"));
    let joints = ControlledArm::of(&MjModel::from_xml(six()).expect("arm"))
        .expect("arm")
        .names()
        .iter()
        .map(|s| s.to_string())
        .collect::<Vec<_>>();
    let names = |f: &dyn Fn(&str) -> String| joints.iter().map(|j| f(j)).collect::<Vec<_>>();
    let state: Vec<String> = names(&|j| format!("q_{j}")).into_iter().chain(names(&|j| format!("dq_{j}"))).collect();
    let mut g = c.benchmark_group("six_joint_closed_loop_sample");
    for (name, method) in [("ismc", 1), ("rfismsc", 6)] {
        let mut ctrl = start(&ci, &format!("ctrl-{name}"), &[("method", method)], &[]);
        let start_reals: Vec<(String, f64)> = [("trial_length".to_string(), 5.0)]
            .into_iter()
            .chain(joints.iter().map(|j| (format!("dq_{j}_0"), 1.5)))
            .collect();
        let mut plant = start(&pi, &format!("plant-{name}"), &[], &start_reals);
        let (x_vr, m_vr, tau_vr, qfrc_vr) = (
            vrs(&pi, &state),
            vrs(&ci, &state),
            vrs(&ci, &names(&|j| format!("tau_{j}"))),
            vrs(&pi, &names(&|j| format!("qfrc_{j}"))),
        );
        let (mut x, mut tau, mut n) = (vec![0.0; 12], vec![0.0; 6], 0u64);
        g.bench_function(format!("controller FMU + MuJoCo FMU, {name}"), |b| {
            b.iter(|| {
                let t = n as f64 * 1e-3;
                plant.get_real(&x_vr, &mut x).expect("plant outputs");
                ctrl.set_real(&m_vr, &x).expect("controller inputs");
                ctrl.do_step(t, 1e-3, true).expect("controller step");
                ctrl.get_real(&tau_vr, &mut tau).expect("torques");
                plant.set_real(&qfrc_vr, &tau).expect("plant inputs");
                plant.do_step(t, 1e-3, true).expect("plant step");
                n += 1;
            })
        });
        // fmpy's container order: the torques read after the inputs are set and before the controller
        // steps (direct feedthrough: the sample is read ahead, keeping a copy of the state before it).
        let mut ctrl = start(&ci, &format!("ctrl-ahead-{name}"), &[("method", method)], &[]);
        let mut plant = start(&pi, &format!("plant-ahead-{name}"), &[], &start_reals);
        let mut n = 0u64;
        g.bench_function(format!("controller FMU + MuJoCo FMU, read before the step, {name}"), |b| {
            b.iter(|| {
                let t = n as f64 * 1e-3;
                plant.get_real(&x_vr, &mut x).expect("plant outputs");
                ctrl.set_real(&m_vr, &x).expect("controller inputs");
                ctrl.get_real(&tau_vr, &mut tau).expect("torques read ahead");
                ctrl.do_step(t, 1e-3, true).expect("controller step");
                plant.set_real(&qfrc_vr, &tau).expect("plant inputs");
                plant.do_step(t, 1e-3, true).expect("plant step");
                n += 1;
            })
        });
    }
    g.finish();
}

criterion_group! {
    name = benches;
    config = Criterion::default().warm_up_time(std::time::Duration::from_millis(500)).measurement_time(std::time::Duration::from_secs(2)).sample_size(30);
    targets = controller_sample, closed_loop
}
criterion_main!(benches);
