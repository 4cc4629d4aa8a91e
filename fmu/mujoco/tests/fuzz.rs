//! Fuzzing the MuJoCo plant FMU through the C ABI: the seeded random driver of FMI 2.0
//! call sequences in `fmu/fuzz/driver.rs` (the one the controller and plant FMUs are fuzzed with), checked
//! against a shadow of the FMI 2.0.4 state machine, on several live instances at once, ≥ 10⁵ calls on each
//! kind: the project's arm `models/two_link_arm.xml` packaged with `--plant-compat` (the drop-in for
//! fosmc_plant.fmu), the same MJCF as a generic MuJoCo FMU, and the arm controller FMU of that arm (the
//! same library serves it). Their `resources/` are staged as `package-mujoco-fmu` stages them, and a good fmi2Instantiate passes that folder as a `file:` URI; a
//! NULL or nonexistent location is refused. `FUZZ_SEEDS=1,2,3` and `FUZZ_CALLS=...` override the defaults;
//! a failure names its seed.

use std::path::PathBuf;
use std::sync::OnceLock;

use fmu_glue::Model;
use fosmc_mujoco_fmu::package::{stage_controller_resources, stage_resources};
use fosmc_mujoco_fmu::{ArmControllerModel, MujocoModel};
use fosmc_mujoco_fmu_cdylib as fmu;

#[path = "../../fuzz/driver.rs"]
mod driver;

use driver::{kind_of, Kind};

/// The project's arm (as `fosmc_mujoco_fmu::package::ARM_MJCF`); its timestep is 1 ms.
const ARM_MJCF: &str = "models/two_link_arm.xml";

/// The staged `resources/` folders (with `--plant-compat`, generic, the arm controller), alive for the
/// whole test binary.
fn staged() -> &'static (PathBuf, PathBuf, PathBuf) {
    static DIRS: OnceLock<(tempfile::TempDir, (PathBuf, PathBuf, PathBuf))> = OnceLock::new();
    &DIRS
        .get_or_init(|| {
            let dir = tempfile::tempdir().expect("temp dir");
            let mjcf = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../..").join(ARM_MJCF);
            let stage = |sub: &str, compat: bool| {
                let resources = dir.path().join(sub).join("resources");
                stage_resources(&mjcf, compat, &resources).expect("staging resources/");
                resources
            };
            let controller = dir.path().join("controller").join("resources");
            stage_controller_resources(&mjcf, None, &controller).expect("staging the controller's resources/");
            let paths = (stage("compat", true), stage("generic", false), controller);
            (dir, paths)
        })
        .1
}

fn uri(resources: &std::path::Path) -> String {
    let path = resources.to_str().expect("a UTF-8 temp path");
    assert!(path.bytes().all(|b| b.is_ascii_alphanumeric() || b"/._-".contains(&b)), "{path} needs percent-escapes");
    format!("file://{path}")
}

fn load<M: Model>(resources: &std::path::Path) -> M {
    M::instantiate(Some(resources)).unwrap_or_else(|e| panic!("the staged {}: {}", resources.display(), e))
}

fn kinds() -> Vec<Kind> {
    let (compat, generic, controller) = staged();
    vec![
        kind_of(
            "mujoco plant-compat",
            load::<MujocoModel>(compat),
            &[
                ("disturbance_amplitude", &[0.0, 1000.0]),
                ("q1_0", &[0.0, 0.5]),
                ("q2_0", &[0.0, -0.3]),
                ("dq1_0", &[0.0, 1.0]),
                ("step_size", &[1e-3]),
                ("trial_length", &[0.0, 0.004, 5.0]),
            ],
            2e-3,
            &uri(compat),
            true,
        ),
        kind_of(
            "mujoco generic",
            load::<MujocoModel>(generic),
            &[("step_size", &[1e-3]), ("trial_length", &[0.0, 0.003, 5.0])],
            1e-3,
            &uri(generic),
            true,
        ),
        kind_of(
            "arm controller",
            load::<ArmControllerModel>(controller),
            &[
                ("k", &[10.0, 50.0, 80.0]),
                ("lambda", &[0.1, 0.5]),
                ("beta", &[0.6, 0.7]),
                ("sample_time", &[1e-3]),
                ("trial_length", &[0.0, 0.005, 5.0]),
            ],
            1e-3,
            &uri(controller),
            true,
        ),
    ]
}

#[test]
fn random_call_sequences_follow_the_fmi_state_machine() {
    driver::run(&kinds);
}

/// The same driver through the `fmi3*` functions of the same library (the same seeds and counts: ≥ 10⁵
/// calls per kind), checked against the same shadow where the standards agree and FMI 3.0's rules where
/// they differ (no fmi2SetupExperiment: fmi3EnterConfigurationMode is refused; the time is read as the
/// independent variable; fmi3DoStep's out-parameters).
#[test]
fn random_fmi3_call_sequences_follow_the_fmi3_state_machine() {
    driver::run_as(driver::Std::Fmi3, &kinds);
}
