//! A fatal MuJoCo error inside the MuJoCo FMU, through the `fmi` crate: two boxes on a plane in an MJCF
//! whose arena (`<size memory="4K"/>`) is too small for the collision of a step ([`BOXES`]). With MuJoCo's default
//! handler `mju_error` ends the process (this test binary); through the FMU's guard the step returns
//! fmi2Error with MuJoCo's text logged, the process lives, a saved state or a reset recovers the instance
//! (stepping on exactly as before), and other instances in the process run on.
//!
//! In the air (both boxes lifted by 0.5 m) a step fits into the arena: they fall freely, and the first step
//! after they touch the plane (at t ≈ 0.31 s; Python's `mujoco` raises its FatalError at the same step)
//! overflows it.

mod common;

use std::path::PathBuf;
use std::sync::OnceLock;

use fmi::fmi2::import::Fmi2Import;
use fmi::fmi2::instance::{CoSimulation, Common, InstanceCS};
use fmi::fmi2::Fmi2Error;
use fmi::traits::{FmiInstance, FmiStatus};

use common::{install_log_capture, last_error, vrs};

const DT: f64 = 1e-3;

/// The MJCF: two boxes on a plane, `<size memory="4K"/>`.
const BOXES: &str = "../../mujoco/tests/data/boxes_small_arena.xml";

/// The MuJoCo FMU of [`BOXES`], packaged once per test binary.
fn boxes() -> Fmi2Import {
    static PATH: OnceLock<(tempfile::TempDir, PathBuf)> = OnceLock::new();
    let (_, path) = PATH.get_or_init(|| {
        let dir = tempfile::tempdir().expect("temp dir");
        let out = dir.path().join("boxes.fmu");
        common::package(&PathBuf::from(env!("CARGO_MANIFEST_DIR")).join(BOXES), &out, &[]);
        (dir, out)
    });
    install_log_capture();
    fmi::import::from_path(path).expect("fmi crate imports boxes.fmu")
}

/// Instantiated, both boxes `lift` m above the plane, initialised at t = 0.
fn start(import: &Fmi2Import, name: &str, lift: f64) -> InstanceCS {
    let mut i = import.instantiate_cs(name, false, false).expect("instantiate");
    // At rest (the default initial velocity is the default reference's, which would throw the boxes up).
    i.set_real(&vrs(import, &["q_za_0", "q_zb_0", "dq_za_0", "dq_zb_0"]), &[lift, lift, 0.0, 0.0])
        .expect("initial state");
    FmiInstance::enter_initialization_mode(&mut i, None, 0.0, None).expect("setup + enter init");
    FmiInstance::exit_initialization_mode(&mut i).expect("exit init");
    i
}

fn heights(import: &Fmi2Import, i: &mut InstanceCS) -> [f64; 2] {
    let mut q = [0.0; 2];
    i.get_real(&vrs(import, &["q_za", "q_zb"]), &mut q).expect("outputs");
    q
}

/// The fmi2Error of a step MuJoCo could not finish: MuJoCo's text (`mj_stackAlloc`, its advice) logged.
fn assert_overflow(result: Result<(), Fmi2Error>, instance: &str) -> String {
    assert!(matches!(result, Err(Fmi2Error::Error)), "{instance}: expected fmi2Error, got {result:?}");
    let msg = last_error(instance).unwrap_or_else(|| panic!("{instance}: no error was logged"));
    for part in [
        "fmi2DoStep",
        "MuJoCo raised a fatal error in mj_step",
        "mj_stackAlloc: out of memory",
        "increase <size memory",
    ] {
        assert!(msg.contains(part), "{instance}: the message lacks `{part}`: {msg}");
    }
    eprintln!("{instance}: {msg}");
    msg
}

/// Step from `from` until a step fails (at most `limit` steps): the index of the failed step and the
/// heights after every step before it.
fn run_until_error(
    import: &Fmi2Import,
    i: &mut InstanceCS,
    from: usize,
    limit: usize,
) -> (Option<usize>, Vec<[f64; 2]>, Result<(), Fmi2Error>) {
    let mut trajectory = Vec::new();
    for n in from..from + limit {
        let result = i.do_step(n as f64 * DT, DT, true).map(|_| ());
        if result.is_err() {
            return (Some(n), trajectory, result);
        }
        trajectory.push(heights(import, i));
    }
    (None, trajectory, Ok(()))
}

#[test]
fn an_arena_overflow_is_an_error_and_the_process_and_other_instances_live() {
    let import = boxes();
    // Resting on the plane: the very first step overflows.
    let mut resting = start(&import, "arena-resting", 0.0);
    assert_overflow(resting.do_step(0.0, DT, true).map(|_| ()), "arena-resting");
    // The instance is in the error state: further steps are refused, its outputs can still be read.
    assert!(resting.do_step(0.0, DT, true).is_err());
    assert!(last_error("arena-resting").unwrap().contains("illegal call sequence"));
    heights(&import, &mut resting);
    // Another instance of the same FMU, and one of another FMU, in the same process step on.
    let mut lifted = start(&import, "arena-other", 0.5);
    let (failed, trajectory, _) = run_until_error(&import, &mut lifted, 0, 100);
    assert_eq!(failed, None, "a free fall fits into the arena");
    assert!(trajectory[99][0] < 0.5 && trajectory[99][0] > 0.4, "falling: {:?}", trajectory[99]);
    let arm = common::mujoco_import();
    let mut plant = common::start(&arm, "arena-arm", &[]);
    let x0 = common::vrs(&arm, &["q1", "q2"]);
    let mut q = [0.0; 2];
    for n in 0..100 {
        plant.do_step(n as f64 * DT, DT, true).expect("the arm's MuJoCo FMU steps");
    }
    plant.get_real(&x0, &mut q).unwrap();
    assert!(q.iter().all(|v| v.is_finite()) && q != [0.0, 1.0], "the arm moved from its initial state: {q:?}");
}

#[test]
fn a_saved_state_or_a_reset_recovers_the_instance_exactly() {
    let import = boxes();
    let name = "arena-recover";
    let mut i = start(&import, name, 0.5);
    let (before, fall, _) = run_until_error(&import, &mut i, 0, 100);
    assert_eq!(before, None);
    let saved = i.get_fmu_state().expect("fmi2GetFMUstate");
    let (landing, first, result) = run_until_error(&import, &mut i, 100, 400);
    let landing = landing.expect("the boxes land within 0.5 s and overflow the arena");
    assert!(landing > 250, "the first overflow is at the landing, not in the free fall: step {landing}");
    let message = assert_overflow(result, name);

    // fmi2SetFMUstate leaves the error state; from the restored data the boxes fall exactly as before and
    // overflow at the same step with the same message.
    assert!(i.set_fmu_state(&saved).ok().is_ok(), "fmi2SetFMUstate after the fatal error");
    let (again, second, result) = run_until_error(&import, &mut i, 100, 400);
    assert_eq!(again, Some(landing));
    assert_eq!(second, first, "the restored instance steps bit for bit as before the error");
    assert_eq!(assert_overflow(result, name), message);

    // fmi2Reset too: a fresh start in the air, as the first.
    FmiInstance::reset(&mut i).expect("fmi2Reset after the fatal error");
    i.set_real(&vrs(&import, &["q_za_0", "q_zb_0", "dq_za_0", "dq_zb_0"]), &[0.5, 0.5, 0.0, 0.0]).unwrap();
    FmiInstance::enter_initialization_mode(&mut i, None, 0.0, None).unwrap();
    FmiInstance::exit_initialization_mode(&mut i).unwrap();
    let (after_reset, third, _) = run_until_error(&import, &mut i, 0, 100);
    assert_eq!(after_reset, None);
    assert_eq!(third, fall, "after fmi2Reset the boxes fall bit for bit as the first time");
}
