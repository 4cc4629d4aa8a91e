//! Hostile FMU states: serialised states edited by hand are checked against their own
//! configuration at `fmi2DeSerializeFMUstate` (every FMU), refused with the reason, and a refused buffer
//! leaves a healthy instance healthy; no edited state can make `fmi2DoStep` run for ever.

mod common;

use common::*;
use fmi::fmi2::instance::{CoSimulation, Common, InstanceCS};
use fmi::fmi2::Fmi2Error;
use serde_json::Value;

const DT: f64 = 1e-3;

/// The instance's state, serialised and decoded (its GUID, its contents).
fn state_json(c: &mut InstanceCS) -> (String, Value) {
    let state = c.get_fmu_state().unwrap();
    state_value(&c.serialize_fmu_state(&state).unwrap())
}

/// `edit` applied to the instance's serialised state, then deserialised: must be refused with every one
/// of `parts` in the logged message, and the instance must step on afterwards.
fn refused(c: &mut InstanceCS, instance: &str, t: f64, edit: impl Fn(&mut Value), parts: &[&str]) {
    let (guid, mut v) = state_json(c);
    edit(&mut v);
    let bytes = state_bytes(&guid, &v);
    let result = c.deserialize_fmu_state(&bytes);
    assert!(matches!(result, Err(Fmi2Error::Error)), "{instance}: an edited state was accepted");
    let msg = last_error(instance).unwrap();
    for p in parts {
        assert!(msg.contains(p), "{instance}: message lacks `{p}`: {msg}");
    }
    c.do_step(t, DT, true).unwrap_or_else(|e| panic!("{instance}: a refused state broke the instance: {e:?}"));
}

#[test]
fn edited_plant_states_are_refused_and_none_hangs() {
    let pi = plant_import();
    let mut p = start_plant(&pi, "hostile-plant");
    p.set_real(&vrs(&pi, &["tau1", "tau2"]), &[1.0, -1.0]).unwrap();
    p.do_step(0.0, DT, true).unwrap();
    let mut t = DT;
    // The step size alone: the arm inside still has 1 ms (this state made fmi2DoStep loop).
    refused(
        &mut p,
        "hostile-plant",
        t,
        |v| v["model"]["step_size"] = 1e-300.into(),
        &["fmi2DeSerializeFMUstate", "inconsistent plant state", "step_size"],
    );
    t += DT;
    refused(&mut p, "hostile-plant", t, |v| v["model"]["steps"] = 7.into(), &["inconsistent plant state", "7 steps"]);
    t += DT;
    refused(&mut p, "hostile-plant", t, |v| v["model"]["config"]["arm"]["nu"] = (-1.0).into(), &["nu"]);
    t += DT;
    // Edited consistently (arm and parameter), the state is accepted, and the step is refused at once
    // instead of taking 10^297 RK4 steps.
    let (guid, mut v) = state_json(&mut p);
    v["model"]["step_size"] = 1e-300.into();
    v["model"]["arm"]["dt"] = 1e-300.into();
    v["model"]["steps_per_trial"] = Value::Null;
    v["model"]["trial_length"] = 0.0.into();
    v["model"]["trial"] = 1.into();
    v["model"]["steps"] = v["model"]["step_in_trial"].clone();
    v["model"]["arm"]["samples"] = v["model"]["step_in_trial"].clone();
    let state = p.deserialize_fmu_state(&state_bytes(&guid, &v)).expect("a consistent state is accepted");
    assert!(fmi::traits::FmiStatus::ok(p.set_fmu_state(&state)).is_ok());
    let started = std::time::Instant::now();
    assert!(p.do_step(p_time(&v), DT, true).is_err(), "a step of 10^297 grid steps must be refused");
    assert!(started.elapsed().as_secs_f64() < 1.0);
    assert!(last_error("hostile-plant").unwrap().contains("at most 1e6 per fmi2DoStep"));
    assert!(t > 0.0);
}

fn p_time(v: &Value) -> f64 {
    v["model"]["steps"].as_f64().unwrap() * v["model"]["step_size"].as_f64().unwrap()
}

#[test]
fn edited_controller_states_are_refused() {
    let ci = controller_import();
    let mut c = start_controller(&ci, "hostile-ctrl", 6);
    c.set_real(&vrs(&ci, &["q1", "q2", "dq1", "dq2"]), &[0.0, 1.0, 3.0, 0.0]).unwrap();
    c.do_step(0.0, DT, true).unwrap();
    let mut t = DT;
    // The FMU's own copy of the configuration against the library controller inside.
    refused(
        &mut c,
        "hostile-ctrl",
        t,
        |v| v["model"]["config"]["beta"] = 0.6.into(),
        &["inconsistent controller state", "configuration"],
    );
    t += DT;
    refused(
        &mut c,
        "hostile-ctrl",
        t,
        |v| v["model"]["ints"]["method"] = 1.into(),
        &["inconsistent controller state", "parameters give"],
    );
    t += DT;
    refused(
        &mut c,
        "hostile-ctrl",
        t,
        |v| v["model"]["steps"] = 99.into(),
        &["inconsistent controller state", "99 samples"],
    );
    t += DT;
    // The GUID is in the header only: bytes written for another one are refused by it.
    let (_, v) = state_json(&mut c);
    assert!(v.get("guid").is_none(), "the body holds no second copy of the GUID");
    assert!(matches!(c.deserialize_fmu_state(&state_bytes("{not this one}", &v)), Err(Fmi2Error::Error)));
    let message = last_error("hostile-ctrl").unwrap();
    assert!(message.contains("of GUID {not this one}"), "{message}");
    c.do_step(t, DT, true).expect("a refused state leaves the instance healthy");
    t += DT;
    // Bytes that are not a state at all: refused, the instance is not in the error state.
    assert!(matches!(c.deserialize_fmu_state(b"\x00\xffgarbage"), Err(Fmi2Error::Error)));
    c.do_step(t, DT, true).expect("garbage bytes leave the instance healthy");
}

/// Issue 10: a state taken after a non-finite value (an overflowing sample leaves inf in the operators'
/// histories) serialises and deserialises, and restoring it gives that moment back (the error state).
#[test]
fn a_state_with_non_finite_values_round_trips() {
    let ci = controller_import();
    let mut c = start_controller(&ci, "nan-ctrl", 6);
    c.set_real(&vrs(&ci, &["q1", "q2", "dq1", "dq2"]), &[1e308, -1e308, 1e308, -1e308]).unwrap();
    assert!(c.do_step(0.0, DT, true).is_err(), "the torque overflows");
    let state = c.get_fmu_state().unwrap();
    let bytes = c.serialize_fmu_state(&state).unwrap();
    let back = c
        .deserialize_fmu_state(&bytes)
        .unwrap_or_else(|e| panic!("{e:?}: {}", last_error("nan-ctrl").unwrap_or_default()));
    assert_eq!(c.serialize_fmu_state(&back).unwrap(), bytes, "serialise(deserialise(b)) = b");
    let (_, contents): (String, ciborium::Value) = fmu_glue::state::decode(&bytes).unwrap();
    assert!(non_finite(&contents) > 0, "the state holds non-finite values (else this test tests nothing)");
}

/// How many floats of a decoded state are not finite.
fn non_finite(v: &ciborium::Value) -> usize {
    match v {
        ciborium::Value::Float(x) => usize::from(!x.is_finite()),
        ciborium::Value::Array(items) => items.iter().map(non_finite).sum(),
        ciborium::Value::Map(entries) => entries.iter().map(|(k, v)| non_finite(k) + non_finite(v)).sum(),
        ciborium::Value::Tag(_, inner) => non_finite(inner),
        _ => 0,
    }
}
