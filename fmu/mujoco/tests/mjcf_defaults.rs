//! An MJCF arm as many are published (DeepMind's Kinova Jaco, URDF conversions): no actuator at all, mesh
//! links, an `<include>`, default classes with armature and frictionloss, joints limited away from 0 and
//! MuJoCo's default 2 ms timestep. Both FMUs package it with the joints' `qfrc_<j>` as the only inputs;
//! their defaults fit it (each joint's reference inside its range, the plant starting on it, the
//! controller sampling at the timestep), so the pair and `arm-experiment` run it as it is. The gallery
//! arms keep the library's defaults exactly.

use std::path::{Path, PathBuf};

use fmi::fmi2::import::Fmi2Import;
use fmi::fmi2::instance::{CoSimulation, Common};
use fmi::schema::fmi2::{Causality, ScalarVariableElement};
use fmi::traits::{FmiImport, FmiInstance};
use fosmc::{ArmReference, JointReference, Method, Reference};
use fosmc_mujoco::arm::ControlledArm;
use fosmc_mujoco::experiment::{run, ArmExperimentConfig, SAMPLE_TIME_OF_THE_MJCF};
use fosmc_mujoco::layout::Layout;
use fosmc_mujoco::plant::load_model;
use fosmc_mujoco_fmu::package::{package, package_controller, Inputs};

/// The Jaco's joint_2 and joint_3 ranges; qpos0 = 0 lies outside both.
const SHOULDER: (f64, f64) = (0.820305, 5.462881);
const ELBOW: (f64, f64) = (0.331613, 5.951573);
const JOINTS: [&str; 3] = ["yaw", "shoulder", "elbow"];

const ARM: &str = r#"<mujoco model="meshy">
  <compiler angle="radian" meshdir="meshes/"/>
  <include file="common.xml"/>
  <asset><mesh name="link" file="link.obj"/></asset>
  <default>
    <geom type="mesh" mesh="link" contype="0" conaffinity="0"/>
    <joint type="hinge" damping="0.01"/>
    <default class="large_joint"><joint armature="4" frictionloss="2"/></default>
  </default>
  <worldbody>
    <body name="b1" pos="0 0 0.15">
      <joint name="yaw" class="large_joint" axis="0 0 1"/>
      <geom mass="0.6"/>
      <body name="b2" pos="0 0 0.1">
        <joint name="shoulder" class="large_joint" axis="0 1 0" limited="true" range="0.820305 5.462881"/>
        <geom mass="1.2"/>
        <body name="b3" pos="0.4 0 0">
          <joint name="elbow" class="large_joint" axis="0 1 0" limited="true" range="0.331613 5.951573"/>
          <geom mass="0.7"/>
        </body>
      </body>
    </body>
  </worldbody>
</mujoco>
"#;
const COMMON: &str = r#"<mujoco><option><flag nativeccd="disable"/></option>
  <default><geom solimp="0.99 0.999 0.001" solref="0.01 1"/></default></mujoco>
"#;
const TETRA: &str = "v 0 0 0\nv 0.1 0 0\nv 0 0.1 0\nv 0 0 0.1\nf 1 3 2\nf 1 2 4\nf 1 4 3\nf 2 3 4\n";

/// The arm's files in a temporary folder; returns (folder, path of the main MJCF).
fn write_arm() -> (tempfile::TempDir, PathBuf) {
    let dir = tempfile::tempdir().unwrap();
    std::fs::create_dir(dir.path().join("meshes")).unwrap();
    std::fs::write(dir.path().join("meshes/link.obj"), TETRA).unwrap();
    std::fs::write(dir.path().join("common.xml"), COMMON).unwrap();
    let mjcf = dir.path().join("meshy.xml");
    std::fs::write(&mjcf, ARM).unwrap();
    (dir, mjcf)
}

fn workspace() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../..")
}

fn inputs() -> Inputs {
    let exe = std::env::current_exe().unwrap();
    let library = fmu_glue::package::find_cdylib(&exe, fosmc_mujoco_fmu::package::LIB_NAME)
        .expect("libfosmc_mujoco_fmu_cdylib.so next to the test executable");
    Inputs { library, mujoco_dir: PathBuf::from(env!("MUJOCO_DYNAMIC_LINK_DIR")) }
}

/// (plant FMU, controller FMU) of the arm, packaged into `dir`.
fn packaged(mjcf: &Path, dir: &Path) -> (Fmi2Import, Fmi2Import) {
    let plant = package(mjcf, false, &inputs(), &dir.join("plant.fmu"))
        .expect("the plant FMU packages an arm without actuators");
    let ctrl =
        package_controller(mjcf, None, &inputs(), &dir.join("ctrl.fmu")).expect("the controller FMU packages it too");
    (fmi::import::from_path(&plant).unwrap(), fmi::import::from_path(&ctrl).unwrap())
}

fn start(import: &Fmi2Import, name: &str) -> f64 {
    let v = import.model_description().model_variable_by_name(name).unwrap_or_else(|_| panic!("no variable {name}"));
    match &v.elem {
        ScalarVariableElement::Real(r) => r.start.unwrap_or_else(|| panic!("{name} has no start value")),
        other => panic!("{name} is not a Real: {other:?}"),
    }
}

fn vr(import: &Fmi2Import, name: &str) -> u32 {
    import
        .model_description()
        .model_variable_by_name(name)
        .unwrap_or_else(|_| panic!("no variable {name}"))
        .value_reference
}

fn names_of(import: &Fmi2Import, causality: Causality) -> Vec<String> {
    import
        .model_description()
        .get_model_variables()
        .filter(|v| v.causality == causality)
        .map(|v| v.name.clone())
        .collect()
}

#[test]
fn an_arm_without_actuators_is_packaged_with_only_the_qfrc_inputs() {
    let (dir, mjcf) = write_arm();
    let (plant, ctrl) = packaged(&mjcf, dir.path());
    assert_eq!(names_of(&plant, Causality::Input), ["qfrc_yaw", "qfrc_shoulder", "qfrc_elbow"]);
    let l = Layout::of(&load_model(&mjcf).unwrap(), false).unwrap();
    assert!(l.actuators.is_empty());
    assert_eq!(l.joints.iter().map(|j| j.range).collect::<Vec<_>>(), [None, Some(SHOULDER), Some(ELBOW)]);
    // The controller's inputs are the measurement and the external reference of each joint, as for any arm.
    assert_eq!(names_of(&ctrl, Causality::Input).len(), 5 * 3);
    assert!(plant.model_description().description.as_deref().unwrap_or("").contains("0 actuators, 3 joints"));
}

#[test]
fn the_defaults_fit_the_joint_ranges_and_the_plant_starts_on_the_reference() {
    let (dir, mjcf) = write_arm();
    let (plant, ctrl) = packaged(&mjcf, dir.path());
    let arm = ControlledArm::of(&load_model(&mjcf).unwrap()).unwrap();
    for (i, (j, range)) in JOINTS.iter().zip([None, Some(SHOULDER), Some(ELBOW)]).enumerate() {
        let (a, w, phi, off, step) =
            ["amplitude", "omega", "phase", "offset", "step"].map(|p| start(&ctrl, &format!("{p}_{j}"))).into();
        // The rule, spelled out for this arm: the yaw is unlimited (qpos0 = 0, the library's defaults), the
        // other two swing ±0.5 rad about the middle of their ranges (qpos0 = 0 lies below both).
        let expected = match range {
            None => JointReference::default(),
            Some((lo, hi)) => {
                JointReference { offset: 0.5 * (lo + hi), step: 0.5 * (lo + hi) + 1.0, ..JointReference::default() }
            }
        };
        assert_eq!(JointReference { amplitude: a, omega: w, phase: phi, offset: off, step }, expected, "joint `{j}`");
        assert_eq!(
            arm.default_reference().joints[i],
            expected,
            "joint `{j}`: the FMU's start values are the arm's default reference"
        );
        if let Some((lo, hi)) = range {
            assert!(
                lo <= off - 2.0 * a && off + 2.0 * a <= hi && step + a <= hi,
                "joint `{j}`: {expected:?} in [{lo}, {hi}] with a margin"
            );
        }
        // The plant FMU starts on the sine at t = 0: q = offset + A sin φ, q̇ = A ω cos φ (bit for bit: one function).
        assert_eq!(start(&plant, &format!("q_{j}_0")), off + a * phi.sin(), "joint `{j}`");
        assert_eq!(start(&plant, &format!("dq_{j}_0")), a * w * phi.cos(), "joint `{j}`");
    }
}

#[test]
fn the_controller_samples_at_the_timestep_and_the_pair_runs_on_its_defaults() {
    let (dir, mjcf) = write_arm();
    let (plant, ctrl) = packaged(&mjcf, dir.path());
    assert_eq!(start(&ctrl, "sample_time"), 0.002, "MuJoCo's default timestep, the MJCF sets none");
    assert_eq!(start(&plant, "step_size"), 0.002);
    for import in [&plant, &ctrl] {
        assert_eq!(import.model_description().default_experiment.as_ref().and_then(|d| d.step_size), Some(0.002));
    }
    // Both instantiated and initialised without setting anything (the controller refuses a reference
    // outside a joint's range at initialisation), then 500 samples (1 s) of the closed loop at h = 2 ms.
    let init = |import: &Fmi2Import, name: &str| {
        let mut i = import.instantiate_cs(name, false, false).expect("instantiate");
        FmiInstance::enter_initialization_mode(&mut i, None, 0.0, None).expect("enter initialisation");
        FmiInstance::exit_initialization_mode(&mut i).expect("exit initialisation on the defaults");
        i
    };
    let (mut p, mut c) = (init(&plant, "plant"), init(&ctrl, "ctrl"));
    let state: Vec<String> = ["q", "dq"].iter().flat_map(|k| JOINTS.map(|j| format!("{k}_{j}"))).collect();
    let x_vr: Vec<u32> = state.iter().map(|n| vr(&plant, n)).collect();
    let m_vr: Vec<u32> = state.iter().map(|n| vr(&ctrl, n)).collect();
    let e_vr: Vec<u32> = JOINTS.iter().map(|j| vr(&ctrl, &format!("e_{j}"))).collect();
    let tau_vr: Vec<u32> = JOINTS.iter().map(|j| vr(&ctrl, &format!("tau_{j}"))).collect();
    let qfrc_vr: Vec<u32> = JOINTS.iter().map(|j| vr(&plant, &format!("qfrc_{j}"))).collect();
    let (dt, mut x, mut e, mut tau, mut worst) = (0.002, [0.0; 6], [0.0; 3], [0.0; 3], 0.0f64);
    for n in 0..500 {
        let t = n as f64 * dt;
        p.get_real(&x_vr, &mut x).unwrap();
        c.set_real(&m_vr, &x).unwrap();
        c.do_step(t, dt, true).expect("controller step of h = sample_time");
        c.get_real(&e_vr, &mut e).unwrap();
        c.get_real(&tau_vr, &mut tau).unwrap();
        p.set_real(&qfrc_vr, &tau).unwrap();
        p.do_step(t, dt, true).expect("plant step of h = the timestep");
        worst = e.iter().fold(worst, |w, v| w.max(v.abs()));
    }
    // Started on the reference, ismc tracks it within 5 mrad over its first second (measured 4.1e-4 rad);
    // a plant started elsewhere (qpos0 = 0, below the shoulder's range) would start 3.1 rad off.
    assert!(worst < 5e-3, "max|e| over the first second: {worst} rad");
}

#[test]
fn arm_experiment_runs_it_at_the_timestep_and_checks_a_given_sample_time() {
    let (_dir, mjcf) = write_arm();
    let config = ArmExperimentConfig {
        mjcf: mjcf.clone(),
        trials: 1,
        methods: vec![Method::Ismc],
        ..ArmExperimentConfig::default()
    };
    assert_eq!(config.controller.sample_time, SAMPLE_TIME_OF_THE_MJCF);
    let cmp = run(&config).expect("the defaults run an arm without actuators");
    let trial = &cmp.runs[0].trials[0];
    assert_eq!(trial.t.len(), 2500, "5 s at the 2 ms timestep");
    assert_eq!(trial.t[1], 0.002);
    assert_eq!(cmp.config.controller.sample_time, 0.002, "the comparison records the sample time it ran at");
    assert_eq!(cmp.config.controller.reference, *cmp.arm.default_reference());
    // An integer multiple of the timestep: one sample is two mj_step calls with the torque held.
    let twice = ArmExperimentConfig {
        controller: fosmc::ArmControllerConfig { sample_time: 0.004, ..config.controller.clone() },
        ..config.clone()
    };
    assert_eq!(run(&twice).unwrap().runs[0].trials[0].t.len(), 1250);
    // Anything else is refused by name (the library's 1 ms would run the controller at twice the plant's rate).
    let half = ArmExperimentConfig {
        controller: fosmc::ArmControllerConfig { sample_time: 0.001, ..config.controller.clone() },
        ..config
    };
    let e = run(&half).unwrap_err().to_string();
    assert!(
        e.contains("`controller.sample_time`: 0.001") && e.contains("integer multiple of the MJCF's timestep 0.002"),
        "{e}"
    );
}

#[test]
fn a_toml_file_without_a_sample_time_gets_the_timestep() {
    let dir = tempfile::tempdir().unwrap();
    let file = dir.path().join("arm.toml");
    std::fs::write(&file, "trials = 2\n[controller]\nk = 40.0\n").unwrap();
    let c = ArmExperimentConfig::from_toml_file(&file).unwrap();
    assert_eq!((c.trials, c.controller.k, c.controller.sample_time), (2, 40.0, SAMPLE_TIME_OF_THE_MJCF));
    std::fs::write(&file, "[controller]\nsample_time = 0.004\n").unwrap();
    assert_eq!(ArmExperimentConfig::from_toml_file(&file).unwrap().controller.sample_time, 0.004);
    std::fs::write(&file, "trials = 2\n").unwrap();
    assert_eq!(ArmExperimentConfig::from_toml_file(&file).unwrap().controller.sample_time, SAMPLE_TIME_OF_THE_MJCF);
    // The gallery's files set none: they run at their MJCFs' 1 ms, as before.
    for name in ["three_link_arm", "six_joint_arm"] {
        let c = ArmExperimentConfig::from_toml_file(&workspace().join(format!("models/{name}.toml"))).unwrap();
        assert_eq!(c.controller.sample_time, SAMPLE_TIME_OF_THE_MJCF, "{name}");
    }
}

#[test]
fn the_gallery_arms_keep_the_library_defaults() {
    for name in ["two_link_arm", "three_link_arm", "six_joint_arm"] {
        let arm = ControlledArm::of(&load_model(&workspace().join(format!("models/{name}.xml"))).unwrap()).unwrap();
        assert_eq!(*arm.default_reference(), ArmReference::new(Reference::Sine, arm.dof()), "{name}");
        assert_eq!(arm.timestep, 1e-3, "{name}");
    }
}
