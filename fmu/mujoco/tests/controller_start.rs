//! The arm controller FMU's start values (`package-mujoco-fmu --controller`): sized to the arm as
//! `arm-experiment` sizes them, from an `arm-experiment` configuration, or the library's; a file the FMU
//! cannot rerun is refused, naming the field and the value.

use std::path::PathBuf;

use fosmc::Method;
use fosmc_mujoco::experiment::{method_config, prepare, ArmExperimentConfig};
use fosmc_mujoco_fmu::controller_model::ArmControllerModel;
use fosmc_mujoco_fmu::package::{controller_start, ControllerStart, PackageError};

fn six() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../../models/six_joint_arm.xml")
}

#[test]
fn sized_start_values_are_what_arm_experiment_runs() {
    let mjcf = six();
    let (start, pulse) = controller_start(&mjcf, None, &[], &ControllerStart::Sized(Method::Rfismsc)).unwrap().unwrap();
    // The same configuration `arm-experiment` prepares and sizes for the method, bit for bit.
    let config = ArmExperimentConfig { mjcf: mjcf.clone(), methods: vec![Method::Rfismsc], ..Default::default() };
    let (prepared, arm) = prepare(&config).unwrap();
    let (expected, sized) = method_config(&prepared, &arm, Method::Rfismsc).unwrap();
    assert_eq!(start.controller, expected);
    assert_eq!(start.model_scale, config.model_scale);
    assert_eq!(pulse, sized.map(|s| s.disturbance));
    assert_eq!(start.controller.per_joint.gamma.len(), arm.dof(), "the per-joint gains are filled");
    // The FMU instantiates with them.
    ArmControllerModel::from_mjcf_started(&mjcf, None, &[], Some(&start)).unwrap();
    // --no-sizing: nothing recorded, the library's defaults.
    assert!(controller_start(&mjcf, None, &[], &ControllerStart::Configured).unwrap().is_none());
}

#[test]
fn a_file_the_fmu_cannot_rerun_is_refused() {
    let mjcf = six();
    let two = ArmExperimentConfig { methods: vec![Method::Ismc, Method::Rism], ..Default::default() };
    let e = controller_start(&mjcf, None, &[], &ControllerStart::File(Box::new(two))).unwrap_err();
    assert!(
        matches!(&e, PackageError::InvalidValue { field, value, .. } if field == "methods" && value == "2 methods"),
        "{e:?}"
    );
    let unkeyed = ArmExperimentConfig { methods: vec![Method::Ismc], keyframe: "none".into(), ..Default::default() };
    let e = controller_start(&mjcf, None, &[], &ControllerStart::File(Box::new(unkeyed))).unwrap_err();
    assert!(matches!(&e, PackageError::InvalidValue { field, .. } if field == "keyframe"), "{e:?}");
    assert!(e.to_string().starts_with("invalid value for `keyframe`: `none`"), "{e}");
}

#[test]
fn start_values_with_joints_without_a_limit_survive_the_fmus_json() {
    // An arm whose servos have a forcerange on some joints only (ALOHA's ViperX: none on its wrists): the
    // torque limits mix numbers and `inf`, which JSON cannot write. Through the FMU's JSON file and back,
    // the same start values to the bit, `inf` included.
    use fosmc_mujoco_fmu::controller_model::{Options, StartValues};
    let mjcf = six();
    let (mut start, _) = controller_start(&mjcf, None, &[], &ControllerStart::Sized(Method::Ismc)).unwrap().unwrap();
    start.controller.torque_limit = vec![40.0, f64::INFINITY, 12.5, f64::INFINITY, 3.0, f64::INFINITY];
    let options = Options {
        source: "arm.xml".into(),
        model: fosmc_mujoco_fmu::model::MODEL_FILE.into(),
        nominal: None,
        joints: Vec::new(),
        start: Some(start.clone()),
    };
    let text = serde_json::to_string_pretty(&options).unwrap();
    let written: serde_json::Value = serde_json::from_str(&text).unwrap();
    let limits = written["start"]["controller"]["torque_limit"].as_array().unwrap();
    assert_eq!(limits.iter().map(|l| l.as_f64().unwrap()).collect::<Vec<_>>(), [40.0, 0.0, 12.5, 0.0, 3.0, 0.0]);
    let back: Options = serde_json::from_str(&text).unwrap();
    let read: StartValues = back.start.unwrap();
    assert_eq!(read, start);
    assert_eq!(read.controller.torque_limit[1], f64::INFINITY);
    ArmControllerModel::from_mjcf_started(&mjcf, None, &[], Some(&read)).unwrap();
}
