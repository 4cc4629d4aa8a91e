//! A diverged run's report names the joint from the failure's typed fields, not from its text: the
//! library's `Error::NonFinite` quantity, or what the MuJoCo plant knows of its failed step (the dof of
//! MuJoCo's warning); and a failure before the plant's first step is one of the setup, not a divergence
//! at t = 0.

use std::path::PathBuf;

use fosmc::experiment::ArmPlant;
use fosmc::Disturbance;
use fosmc_mujoco::arm::{ControlledArm, MujocoArmPlant};
use fosmc_mujoco::experiment::divergence;
use fosmc_mujoco::plant::load_model;

fn three_link() -> (ControlledArm, MujocoArmPlant) {
    let path = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../models/three_link_arm.xml");
    let arm = ControlledArm::of(&load_model(&path).unwrap()).unwrap();
    let plant = MujocoArmPlant::new(load_model(&path).unwrap(), &arm, Disturbance::none()).unwrap();
    (arm, plant)
}

#[test]
fn the_library_s_non_finite_quantity_names_the_joint() {
    let (arm, mut plant) = three_link();
    let non_finite = |quantity: &str| fosmc::Error::NonFinite { quantity: quantity.into(), time: 0.0, value: f64::NAN };
    // Before any step: the setup's.
    let d = divergence(&plant, &arm, &non_finite("tau_elbow"));
    assert_eq!(d.joint.as_deref(), Some("elbow"));
    assert!(d.before_first_step, "{d:?}");
    plant.reset(&[0.0; 3], &[0.0; 3]).unwrap();
    plant.step(&[0.0; 3]).unwrap();
    for (quantity, joint) in
        [("measured q_wrist", Some("wrist")), ("measured dq_shoulder", Some("shoulder")), ("s", None)]
    {
        let d = divergence(&plant, &arm, &non_finite(quantity));
        assert_eq!(d.joint.as_deref(), joint, "{quantity}");
        assert!(!d.before_first_step, "{d:?}");
        assert_eq!((d.trial, d.time), (1, 0.001), "{d:?}");
    }
    // A name that only starts like a joint's is not that joint.
    assert_eq!(divergence(&plant, &arm, &non_finite("tau_elbow2")).joint, None);
}

#[test]
fn a_mujoco_instability_names_the_joint_of_its_actuator() {
    let (arm, mut plant) = three_link();
    plant.reset(&[0.0; 3], &[0.0; 3]).unwrap();
    // A torque far past MuJoCo's bound on the wrist alone: MuJoCo refuses its actuator's ctrl.
    let mut error = None;
    for _ in 0..10 {
        if let Err(e) = plant.step(&[0.0, 0.0, 1e30]) {
            error = Some(e);
            break;
        }
    }
    let error = error.expect("MuJoCo refuses a torque of 1e30 N·m");
    let d = divergence(&plant, &arm, &error);
    assert_eq!(d.joint.as_deref(), Some("wrist"), "{d:?}");
    assert!(d.reason.contains("MuJoCo warning"), "{d:?}");
    assert!(!d.before_first_step, "{d:?}");
}
