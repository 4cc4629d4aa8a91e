//! fmi2GetFMUstate / fmi2SetFMUstate and (de)serialisation, through the `fmi` crate: a state saved after
//! trial 5 and restored reproduces trials 6–10 exactly, also when it went through bytes and into fresh
//! instances. Tolerance: exact (0): the whole learned state (RBF weights, fractional histories, a_ff)
//! is restored, and the state's bytes (the glue's CBOR) round-trip every f64 exactly.

mod common;

use fmi::traits::FmiStatus;

use common::*;

const DT: f64 = 1e-3;
const N: usize = 5000;

#[test]
fn state_after_trial_5_reproduces_trials_6_to_10() {
    let (ci, pi) = (controller_import(), plant_import());
    // rfismsc: the method with the most state (surface integral, reaching derivative, RBF weights).
    let mut ctrl = start_controller(&ci, "state-ctrl", 6);
    let mut plant = start_plant(&pi, "state-plant");
    run_loop(&ci, &pi, &mut ctrl, &mut plant, 0, 5 * N, DT);
    let (cs, ps) =
        (ctrl.get_fmu_state().expect("get controller state"), plant.get_fmu_state().expect("get plant state"));
    let (c_bytes, p_bytes) =
        (ctrl.serialize_fmu_state(&cs).expect("serialise"), plant.serialize_fmu_state(&ps).expect("serialise"));
    let first = run_loop(&ci, &pi, &mut ctrl, &mut plant, 5 * N, 5 * N, DT);
    assert_eq!(first[0].trial, 6);
    assert_eq!(first.last().unwrap().trial, 10);

    // Back to the end of trial 5 in the same instances.
    assert!(ctrl.set_fmu_state(&cs).ok().is_ok() && plant.set_fmu_state(&ps).ok().is_ok());
    let again = run_loop(&ci, &pi, &mut ctrl, &mut plant, 5 * N, 5 * N, DT);
    assert_eq!(first, again, "restored state must replay trials 6-10 exactly");

    // Through bytes into fresh instances (which start in their own default state).
    let mut ctrl2 = start_controller(&ci, "state-ctrl-2", 1);
    let mut plant2 = start_plant(&pi, "state-plant-2");
    let (cs2, ps2) = (
        ctrl2.deserialize_fmu_state(&c_bytes).expect("deserialise"),
        plant2.deserialize_fmu_state(&p_bytes).expect("deserialise"),
    );
    assert!(ctrl2.set_fmu_state(&cs2).ok().is_ok() && plant2.set_fmu_state(&ps2).ok().is_ok());
    // Byte-identical round trip: the restored instance serialises to the same bytes.
    let again_state = ctrl2.get_fmu_state().unwrap();
    assert!(ctrl2.serialize_fmu_state(&again_state).unwrap() == c_bytes, "serialise(deserialise(b)) != b");
    let replay = run_loop(&ci, &pi, &mut ctrl2, &mut plant2, 5 * N, 5 * N, DT);
    assert_eq!(first, replay, "deserialised state must replay trials 6-10 exactly");
}

#[test]
fn a_state_of_the_plant_is_refused_by_the_controller() {
    let (ci, pi) = (controller_import(), plant_import());
    let mut ctrl = start_controller(&ci, "state-foreign-ctrl", 1);
    let mut plant = start_plant(&pi, "state-foreign-plant");
    let p_bytes = {
        let ps = plant.get_fmu_state().unwrap();
        plant.serialize_fmu_state(&ps).unwrap()
    };
    assert!(ctrl.deserialize_fmu_state(&p_bytes).is_err());
    let msg = last_error("state-foreign-ctrl").expect("logged");
    assert!(msg.contains("fmi2DeSerializeFMUstate") && msg.contains("GUID"), "{msg}");
    // Garbage bytes too, with the reason.
    let mut ctrl2 = start_controller(&ci, "state-garbage-ctrl", 1);
    assert!(ctrl2.deserialize_fmu_state(b"not a state").is_err());
    assert!(last_error("state-garbage-ctrl").unwrap().contains("not a serialised state"));
}

/// One endless trial (`trial_length = 0`, plant restarting never) of RFISMSC with
/// `fractional_method = fast_grunwald_letnikov`: a state saved after 3 s and deserialised into a fresh
/// instance replays the next 2 s exactly (the exponential modes and the ring of recent samples are part
/// of the state).
#[test]
fn fast_operator_state_round_trips_in_an_endless_run() {
    use fmi::fmi2::instance::Common;
    use fmi::traits::FmiInstance;
    let (ci, pi) = (controller_import(), plant_import());
    let start = |name: &str| {
        let mut c = ci.instantiate_cs(name, false, false).expect("instantiate controller");
        c.set_integer(&[vr(&ci, "method"), vr(&ci, "fractional_method")], &[6, 5]).expect("method, fractional_method");
        c.set_real(&[vr(&ci, "trial_length")], &[0.0]).expect("trial_length");
        FmiInstance::enter_initialization_mode(&mut c, None, 0.0, None).expect("enter init");
        FmiInstance::exit_initialization_mode(&mut c).expect("exit init");
        c
    };
    let plant_endless = |name: &str| {
        let mut p = pi.instantiate_cs(name, false, false).expect("instantiate plant");
        p.set_real(&[vr(&pi, "trial_length")], &[0.0]).expect("trial_length");
        FmiInstance::enter_initialization_mode(&mut p, None, 0.0, None).expect("enter init");
        FmiInstance::exit_initialization_mode(&mut p).expect("exit init");
        p
    };
    let (mut ctrl, mut plant) = (start("fast-ctrl"), plant_endless("fast-plant"));
    run_loop(&ci, &pi, &mut ctrl, &mut plant, 0, 3000, DT);
    let (cs, ps) = (ctrl.get_fmu_state().unwrap(), plant.get_fmu_state().unwrap());
    let (c_bytes, p_bytes) = (ctrl.serialize_fmu_state(&cs).unwrap(), plant.serialize_fmu_state(&ps).unwrap());
    let first = run_loop(&ci, &pi, &mut ctrl, &mut plant, 3000, 2000, DT);
    let (mut ctrl2, mut plant2) = (start("fast-ctrl-2"), plant_endless("fast-plant-2"));
    let (cs2, ps2) = (ctrl2.deserialize_fmu_state(&c_bytes).unwrap(), plant2.deserialize_fmu_state(&p_bytes).unwrap());
    assert!(ctrl2.set_fmu_state(&cs2).ok().is_ok() && plant2.set_fmu_state(&ps2).ok().is_ok());
    let replay = run_loop(&ci, &pi, &mut ctrl2, &mut plant2, 3000, 2000, DT);
    assert_eq!(first, replay, "deserialised fast-operator state must replay exactly");
    assert!(first.iter().all(|s| s.trial == 1), "one endless trial");
}

#[test]
fn a_state_taken_in_initialization_mode_restores_with_its_unchecked_parameters() {
    a_state_with_an_unchecked_parameter_restores(&controller_import(), "unchecked-ctrl", "trial_length", -2.76);
    a_state_with_an_unchecked_parameter_restores(&plant_import(), "unchecked-plant", "trial_length", -2.76);
}
