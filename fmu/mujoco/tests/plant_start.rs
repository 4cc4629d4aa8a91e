//! The MuJoCo plant FMU's start values for an arm (`package-mujoco-fmu`): where `arm-experiment` starts
//! each trial on its defaults (the reference sized to the arm at t = 0, the scene at its keyframe at rest,
//! the reference's trial length), `--no-sizing`, or a configuration file; values that do not fit the model
//! are refused, naming the field.

use std::path::{Path, PathBuf};

use fosmc::Method;
use fosmc_mujoco::experiment::{prepare, ArmExperimentConfig};
use fosmc_mujoco_fmu::model::{LoadError, MujocoModel, PlantStart};
use fosmc_mujoco_fmu::package::{plant_start, ControllerStart};

/// Two hinges on ±1 N·m motors carrying 2 kg at 0.5 m, the upper one resting at 0.3 rad in the keyframe,
/// so that the default swing asks more torque than half the limit and the sizing cuts it; a door on a
/// hinge nothing drives (the scene), resting at 0.2 rad in the keyframe.
const ARM: &str = r#"<mujoco model="limited">
  <compiler angle="radian"/>
  <option timestep="0.002"/>
  <worldbody>
    <body name="upper" pos="0 0 1">
      <joint name="shoulder" axis="0 1 0" range="-2 2" damping="0.5"/>
      <geom type="capsule" fromto="0 0 0 0.5 0 0" size="0.03" mass="2"/>
      <body name="lower" pos="0.5 0 0">
        <joint name="elbow" axis="0 1 0" range="-2 2" damping="0.5"/>
        <geom type="capsule" fromto="0 0 0 0.5 0 0" size="0.03" mass="2"/>
      </body>
    </body>
    <body name="door" pos="3 0 1">
      <joint name="door" axis="0 0 1" range="-1 1"/>
      <geom type="box" size="0.3 0.02 0.3" mass="1"/>
    </body>
  </worldbody>
  <actuator>
    <motor joint="shoulder" ctrlrange="-1 1" ctrllimited="true"/>
    <motor joint="elbow" ctrlrange="-1 1" ctrllimited="true"/>
  </actuator>
  <keyframe><key qpos="0.3 0 0.2"/></keyframe>
</mujoco>
"#;

fn arm(dir: &Path) -> PathBuf {
    let path = dir.join("limited.xml");
    std::fs::write(&path, ARM).unwrap();
    path
}

#[test]
fn the_plant_starts_where_arm_experiment_starts_each_trial() {
    let dir = tempfile::tempdir().unwrap();
    let mjcf = arm(dir.path());
    let sized = plant_start(&mjcf, &ControllerStart::Sized(Method::Ismc)).unwrap();
    // arm-experiment on its defaults: the prepared (sized) reference at t = 0 for the arm's two joints.
    let (prepared, _) = prepare(&ArmExperimentConfig { mjcf: mjcf.clone(), ..Default::default() }).unwrap();
    let (q, dq) = prepared.controller.reference.initial_state().unwrap();
    assert_eq!((&sized.q0[..2], &sized.dq0[..2]), (&q[..], &dq[..]));
    // The door, the scene's: at its keyframe value, at rest; the trial length the reference's.
    assert_eq!((sized.q0[2], sized.dq0[2]), (0.2, 0.0));
    assert_eq!(sized.trial_length, prepared.controller.trial_length);
    assert_eq!(sized.q0[0], 0.3, "the shoulder's sine is centred on its keyframe value");
    // `--no-sizing`: the unsized default reference, which the plant starts on without recorded values.
    let no_sizing = plant_start(&mjcf, &ControllerStart::Configured).unwrap();
    let plain = MujocoModel::from_mjcf(&mjcf, false).unwrap();
    assert_eq!((&no_sizing.q0, &no_sizing.dq0), (&plain.plant.settings.q0, &plain.plant.settings.dq0));
    // On this arm the sizing cuts the swing (half of ±1 N·m does not hold 2 kg at 0.5 m through a
    // 0.5 rad swing), so the two starts differ in the velocity A ω.
    assert!(sized.dq0[0] < no_sizing.dq0[0], "sized {:?}, unsized {:?}", sized.dq0, no_sizing.dq0);
    // The FMU's model starts there, and so do its start values.
    let model = MujocoModel::from_mjcf_started(&mjcf, false, Some(&sized)).unwrap();
    let s = &model.plant.settings;
    assert_eq!((&s.q0, &s.dq0, s.trial_length), (&sized.q0, &sized.dq0, sized.trial_length));
    // A configuration file: its reference (here `arm-experiment --no-sizing`'s, written out).
    let file = ArmExperimentConfig { size_gains: false, methods: vec![Method::Ismc], ..prepared.clone() };
    let from_file = plant_start(&mjcf, &ControllerStart::File(Box::new(file))).unwrap();
    assert_eq!(from_file, sized, "the file holds the sized reference, which is not sized again");
}

#[test]
fn start_values_that_do_not_fit_are_refused_naming_the_field() {
    let dir = tempfile::tempdir().unwrap();
    let mjcf = arm(dir.path());
    let good = plant_start(&mjcf, &ControllerStart::Sized(Method::Ismc)).unwrap();
    let refused = |start: PlantStart| match MujocoModel::from_mjcf_started(&mjcf, false, Some(&start)) {
        Err(e @ LoadError::PlantStart { .. }) => e.to_string(),
        other => panic!("{other:?}"),
    };
    let e = refused(PlantStart { q0: vec![0.0; 2], ..good.clone() });
    assert!(e.contains("`q0`: 2 values (expected one per hinge and slide joint: 3)"), "{e}");
    let e = refused(PlantStart { dq0: vec![0.0, f64::NAN, 0.0], ..good.clone() });
    assert!(e.contains("`dq0[1]`: NaN (expected a finite number (joint `elbow`))"), "{e}");
    let e = refused(PlantStart { trial_length: -1.0, ..good });
    assert!(e.contains("`trial_length`: -1"), "{e}");
}
