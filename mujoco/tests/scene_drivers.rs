//! An arm driven through its scene: a weld of its hand to a mocap body (Meta-World's way of moving its
//! Sawyer) is switched off for torque control, and the run names it (`fosmc_mujoco::arm::MocapDriver`).

use std::path::Path;

use fosmc_mujoco::arm::ControlledArm;
use fosmc_mujoco::keyframe::{load_model_at, FIRST_KEYFRAME};

fn write(dir: &Path, text: &str) -> std::path::PathBuf {
    let path = dir.join("model.xml");
    std::fs::write(&path, text).unwrap();
    path
}

/// A two-hinge arm in a vertical plane whose hand is welded to a mocap body, as Meta-World drives its
/// Sawyer; a second weld ties a scene box to the mocap body and is no driver of the arm.
const MOCAP_DRIVEN: &str = r#"<mujoco model="driven">
  <worldbody>
    <body name="mocap" mocap="true" pos="0.6 0 0"/>
    <body name="upper">
      <joint name="shoulder" type="hinge" axis="0 1 0"/>
      <geom type="capsule" fromto="0 0 0 0.3 0 0" size="0.02" mass="1" contype="0" conaffinity="0"/>
      <body name="hand" pos="0.3 0 0">
        <joint name="elbow" type="hinge" axis="0 1 0"/>
        <geom type="capsule" fromto="0 0 0 0.3 0 0" size="0.02" mass="1" contype="0" conaffinity="0"/>
      </body>
    </body>
    <body name="box" pos="0 1 0"><joint name="lift" type="slide" axis="0 0 1"/><geom type="box" size="0.05 0.05 0.05" mass="1"/></body>
  </worldbody>
  <equality>
    <weld name="drive" body1="hand" body2="mocap"/>
    <connect body1="mocap" body2="box" anchor="0 0 0"/>
  </equality>
  <actuator><motor joint="shoulder"/><motor joint="elbow"/></actuator>
</mujoco>"#;

#[test]
fn a_weld_to_a_mocap_body_is_switched_off_for_torque_control() {
    use fosmc::experiment::ArmPlant;
    use fosmc_mujoco::arm::MujocoArmPlant;

    let dir = tempfile::tempdir().unwrap();
    let path = write(dir.path(), MOCAP_DRIVEN);
    let arm = ControlledArm::of(&load_model_at(&path, FIRST_KEYFRAME).unwrap()).unwrap();
    let drivers: Vec<String> = arm.mocap_drivers.iter().map(ToString::to_string).collect();
    assert_eq!(drivers, ["equality `drive` (weld of the arm's `hand` to the mocap body `mocap`)"]);
    // Under gravity, no torque: with the weld switched off the arm falls as a double pendulum; held by
    // the weld, it would stay within the weld's softness of its start (well under 0.1 rad in 0.2 s).
    let mut plant =
        MujocoArmPlant::new(load_model_at(&path, FIRST_KEYFRAME).unwrap(), &arm, fosmc::Disturbance::none()).unwrap();
    plant.reset(&[0.0, 0.0], &[0.0, 0.0]).unwrap();
    for _ in 0..200 {
        plant.step(&[0.0, 0.0]).unwrap();
    }
    let (q, _) = plant.state();
    assert!(q[0].abs() > 0.1, "the arm was held: q = {q:?}");
    // The model as written holds it there.
    let written = fosmc_mujoco::plant::load_model_raw(&path).unwrap();
    let mut data = mujoco_rs::prelude::MjData::new(&written);
    for _ in 0..200 {
        data.step();
    }
    assert!(data.qpos()[0].abs() < 0.1, "q = {:?}", data.qpos());
}
