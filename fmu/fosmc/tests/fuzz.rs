//! Fuzzing the controller and plant FMUs through the C ABI: the seeded random driver of
//! FMI 2.0 (and FMI 3.0) call sequences in `fmu/fuzz/driver.rs`, checked against a shadow of the FMI 2.0.4 state
//! machine, on several live instances of both FMUs at once, ≥ 10⁵ calls on each.
//! `FUZZ_SEEDS=1,2,3` and `FUZZ_CALLS=...` override the defaults; a failure names its seed.

use fosmc_fmu::{ControllerModel, PlantModel};
use fosmc_fmu_cdylib as fmu;

#[path = "../../fuzz/driver.rs"]
mod driver;

use driver::{kind_of, Kind};

/// Both models accept a NULL or nonexistent resource location (they load nothing).
const RESOURCES: &str = "file:///nonexistent/resources";

fn kinds() -> Vec<Kind> {
    vec![
        kind_of(
            "controller",
            ControllerModel::start(),
            &[
                ("k", &[10.0, 50.0, 80.0]),
                ("lambda", &[0.1, 0.5]),
                ("c1", &[20.0, 40.0]),
                ("beta", &[0.6, 0.7]),
                ("trial_length", &[0.0, 0.005, 5.0]),
            ],
            1e-3,
            RESOURCES,
            false,
        ),
        kind_of(
            "plant",
            PlantModel::start(),
            &[("disturbance_amplitude", &[0.0, 1000.0]), ("q1_0", &[0.0, 0.5]), ("trial_length", &[0.0, 0.004, 5.0])],
            1e-3,
            RESOURCES,
            false,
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
