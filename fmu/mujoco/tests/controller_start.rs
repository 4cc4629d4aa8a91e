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
