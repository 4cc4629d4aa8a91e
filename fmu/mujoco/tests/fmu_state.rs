//! FMU states of the MuJoCo FMU and the arm controller FMU through the `fmi` crate: a state taken in
//! initialization mode, before the parameters are checked, restores with them as they were set (the
//! check stays at fmi2ExitInitializationMode), as in the controller and plant FMUs.

mod common;

use std::path::PathBuf;

#[test]
fn a_state_taken_in_initialization_mode_restores_with_its_unchecked_parameters() {
    common::a_state_with_an_unchecked_parameter_restores(
        &common::mujoco_import(),
        "unchecked-mujoco",
        "trial_length",
        -2.76,
    );
    let dir = tempfile::tempdir().expect("temp dir");
    let controller: PathBuf = dir.path().join("arm_controller.fmu");
    common::package(&common::workspace().join(common::ARM_MJCF), &controller, &["--controller"]);
    let import = fmi::import::from_path(&controller).expect("fmi crate imports the arm controller FMU");
    common::a_state_with_an_unchecked_parameter_restores(&import, "unchecked-arm-controller", "trial_length", -2.76);
}
