//! The MuJoCo plant without FMI: the variable rules on the project's arm and on small MJCF files written
//! here, the refusals, and the project's arm against the Rust reference plant.

use std::path::PathBuf;

use fosmc::experiment::PlantConfig;
use fosmc::TwoLinkArm;
use fosmc_mujoco::layout::Layout;
use fosmc_mujoco::plant::{load_model, Plant, PlantError};

fn arm_path() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../models/two_link_arm.xml")
}

/// Compile an MJCF text (written into a temporary folder).
fn compile(mjcf: &str) -> Result<mujoco_rs::prelude::MjModel, String> {
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("model.xml");
    std::fs::write(&path, mjcf).unwrap();
    Ok(load_model(&path)?)
}

fn layout(mjcf: &str) -> Result<Layout, String> {
    Ok(Layout::of(&compile(mjcf).expect("the test MJCF compiles"), false)?)
}

fn names(l: &Layout) -> Vec<String> {
    l.names().into_iter().map(|(n, _)| n).collect()
}

#[test]
fn the_arm_gets_the_plant_fmu_names_with_plant_compat() {
    let l = Layout::of(&load_model(&arm_path()).unwrap(), true).unwrap();
    let n = names(&l);
    for name in
        ["tau1", "tau2", "q1", "q2", "dq1", "dq2", "q1_0", "q2_0", "dq1_0", "dq2_0", "step_size", "trial_length"]
    {
        assert!(n.iter().any(|x| x == name), "{name} missing from {n:?}");
    }
    assert_eq!(l.joints[1].qfrc, "qfrc_elbow");
    assert_eq!(l.actuators.iter().map(|a| a.unit).collect::<Vec<_>>(), [Some("N.m"); 2]);
    // Without the option, the generic rules.
    let l = Layout::of(&load_model(&arm_path()).unwrap(), false).unwrap();
    let n = names(&l);
    for name in ["tau1", "q_shoulder", "dq_elbow", "qfrc_shoulder", "q_elbow_0", "dq_shoulder_0"] {
        assert!(n.iter().any(|x| x == name), "{name} missing from {n:?}");
    }
    assert!(!n.iter().any(|x| x.starts_with("disturbance_")));
}

const SLIDER: &str = r#"<mujoco model="slider"><worldbody><body><joint type="slide" axis="1 0 0"/>
  <geom size="0.1" mass="1"/><body pos="0 0 -1"><joint name="pin" axis="0 1 0"/><geom size="0.1" mass="1"/></body></body></worldbody>
  <actuator><motor joint="pin"/><position name="servo" joint="pin" kp="10"/></actuator>
  <sensor><jointpos joint="pin"/><framepos name="tip" objtype="body" objname="world"/></sensor></mujoco>"#;

#[test]
fn unnamed_elements_are_named_by_kind_and_id_and_vector_sensors_per_value() {
    let l = layout(SLIDER).unwrap();
    assert_eq!(l.model_name, "slider");
    assert_eq!(l.joints[0].q, "q_joint0");
    assert_eq!(l.joints[0].kind.units(), ("m", "m/s", "N"));
    assert_eq!(l.actuators[0].name, "actuator0");
    assert_eq!(l.actuators[0].unit, Some("N.m"), "a direct motor on a hinge commands a torque");
    assert_eq!(l.actuators[1].unit, None, "a position servo's ctrl is no force");
    assert_eq!(l.sensors[0].names, ["sensor0"]);
    assert_eq!(l.sensors[1].names, ["tip_1", "tip_2", "tip_3"]);
}

#[test]
fn what_the_fmu_cannot_represent_is_refused_by_name() {
    // Free and ball joints are the scene's: outputs per qpos and qvel component, no input.
    let free = r#"<mujoco><worldbody><body name="ball"><freejoint name="float"/><geom size="0.1"/></body></worldbody>
        <actuator><motor name="m" site="s"/></actuator></mujoco>"#;
    let free = free.replace(r#"<geom size="0.1"/>"#, r#"<geom size="0.1"/><site name="s"/>"#);
    let l = layout(&free).unwrap();
    assert_eq!(
        l.multi_joints[0].q,
        ["q_float_x", "q_float_y", "q_float_z", "q_float_qw", "q_float_qx", "q_float_qy", "q_float_qz"]
    );
    assert_eq!(l.multi_joints[0].dq.len(), 6);
    let ball = r#"<mujoco><worldbody><body><joint type="ball"/><geom size="0.1"/></body>
        <body><joint name="h"/><geom size="0.1"/></body></worldbody></mujoco>"#;
    let l = layout(ball).unwrap();
    assert_eq!((l.multi_joints[0].q.len(), l.multi_joints[0].dq.len(), l.multi_joints[0].kind), (4, 3, "ball"));
    assert_eq!((l.joints[0].element.as_str(), l.joints[0].id, l.joints[0].qpos, l.joints[0].dof), ("h", 1, 4, 3));

    // No actuator is no refusal (the joints' qfrc_<j> are the inputs); nothing to drive at all is.
    let unactuated = r#"<mujoco><worldbody><body><joint name="j"/><geom size="0.1"/></body></worldbody></mujoco>"#;
    let l = layout(unactuated).unwrap();
    assert!(l.actuators.is_empty() && l.joints[0].qfrc == "qfrc_j", "{l:?}");
    let nothing = r#"<mujoco><worldbody><body><geom size="0.1"/></body></worldbody></mujoco>"#;
    let err = layout(nothing).unwrap_err();
    assert!(err.contains("no actuator and no hinge or slide joint"), "{err}");

    let twice = r#"<mujoco><worldbody><body><joint name="j"/><geom size="0.1"/></body></worldbody>
        <actuator><motor name="x" joint="j"/></actuator><sensor><jointpos name="x" joint="j"/></sensor></mujoco>"#;
    let err = layout(twice).unwrap_err();
    assert!(err.contains("`x` is used twice: by actuator `x` (id 0) and by sensor `x` (id 0)"), "{err}");

    // A name that equals another element's generated name, and one that equals the FMU's own.
    let generated = r#"<mujoco><worldbody><body><joint name="j"/><geom size="0.1"/></body></worldbody>
        <actuator><motor joint="j"/><motor name="actuator0" joint="j"/></actuator></mujoco>"#;
    let err = layout(generated).unwrap_err();
    assert!(err.contains("`actuator0` is used twice"), "{err}");
    let own = generated.replace(r#"<motor joint="j"/>"#, "").replace("actuator0", "step_size");
    let err = layout(&own).unwrap_err();
    assert!(err.contains("`step_size` is used twice: by the FMU itself and by actuator `step_size` (id 0)"), "{err}");

    let err = Layout::of(&compile(SLIDER).unwrap(), true).unwrap_err().to_string();
    assert!(err.starts_with("--plant-compat: expected exactly two hinge joints"), "{err}");
}

#[test]
fn a_broken_mjcf_reports_mujocos_own_error() {
    let err = compile("<mujoco><worldbody><body><joint name='j'/></worldbody></mujoco>").unwrap_err();
    assert!(err.contains("MuJoCo could not load") && err.contains("XML"), "{err}");
    let err = load_model(std::path::Path::new("/nonexistent/model.xml")).unwrap_err();
    assert!(matches!(&err, fosmc_mujoco::MujocoError::NoSuchModel { path } if path.ends_with("model.xml")), "{err:?}");
    let err = err.to_string();
    assert!(err.contains("does not exist"), "{err}");
}

fn arm_plant() -> Plant {
    let mut p = Plant::new(load_model(&arm_path()).unwrap(), true).unwrap();
    p.initialize().unwrap();
    p
}

/// `n` whole timesteps as one communication step (what the FMU does for a master on its grid).
fn steps(p: &mut Plant, n: usize, events: &mut Vec<String>) -> Result<(), String> {
    let dt = p.layout().timestep;
    let stepped = (0..n).try_for_each(|_| p.advance(0.0, dt, true, events));
    let ended = p.end_step();
    Ok(stepped.and(ended)?)
}

fn torque(n: usize) -> [f64; 2] {
    let t = n as f64 * 1e-3;
    [80.0 * (3.0 * t).sin() + 150.0, 30.0 * (2.0 * t).cos() + 50.0]
}

#[test]
fn the_arm_follows_the_rust_plant_over_two_trials_with_the_disturbance() {
    // SPEC §7: the same torque sequence into MuJoCo and the Rust plant agree to 1e-8 rad over a trial;
    // both restart at the boundary (trial_length 5 s) and see the disturbance pulse at 3 s.
    let mut mj = arm_plant();
    let c = PlantConfig::default();
    let mut rust = TwoLinkArm::new(c.arm, c.disturbance, c.initial_state, 1e-3).unwrap();
    let mut events = Vec::new();
    let mut worst: f64 = 0.0;
    for n in 0..10_000 {
        let u = torque(n % 5000);
        mj.ctrl.copy_from_slice(&u);
        steps(&mut mj, 1, &mut events).unwrap();
        let x = rust.step(u).unwrap();
        if n % 5000 == 4999 {
            rust.reset();
            let x0 = rust.state();
            assert_eq!([mj.q(0), mj.q(1), mj.dq(0), mj.dq(1)], [x0.q[0], x0.q[1], x0.dq[0], x0.dq[1]], "restart");
            continue;
        }
        worst = worst.max((mj.q(0) - x.q[0]).abs()).max((mj.q(1) - x.q[1]).abs());
    }
    eprintln!("MuJoCo (--plant-compat) vs the Rust plant, two trials: max |Δq| = {worst:e} rad");
    assert!(worst <= 1e-8, "max |Δq| = {worst:e} rad");
    assert!(worst > 0.0, "the disturbance and the torques moved the arm");
    assert_eq!(events.len(), 2, "{events:?}");
    assert_eq!(mj.counters().trial, 3);
}

#[test]
fn a_step_shorter_than_the_timestep_is_mujoco_at_that_timestep() {
    // Two half steps of the 1 ms arm (timestep set to 0.5 ms for each and restored) are, bit for bit,
    // two whole steps of the same arm with a 0.5 ms timestep; a whole step after them is the 1 ms arm's.
    let text = std::fs::read_to_string(arm_path()).unwrap();
    assert!(text.contains(r#"timestep="0.001""#), "the arm's timestep moved: update this test");
    let half = {
        let dir = tempfile::tempdir().unwrap();
        let path = dir.path().join("half.xml");
        std::fs::write(&path, text.replace(r#"timestep="0.001""#, r#"timestep="0.0005""#)).unwrap();
        let mut p = Plant::new(load_model(&path).unwrap(), true).unwrap();
        p.settings.step_size = 0.5e-3;
        p.initialize().unwrap();
        p
    };
    let (mut whole, mut half) = (arm_plant(), half);
    let mut ev = Vec::new();
    for n in 0..2000 {
        let u = torque(n);
        whole.ctrl.copy_from_slice(&u);
        half.ctrl.copy_from_slice(&u);
        whole.advance(0.0, 0.5e-3, false, &mut ev).unwrap();
        whole.advance(0.5e-3, 1e-3 - 0.5e-3, true, &mut ev).unwrap();
        whole.end_step().unwrap();
        steps(&mut half, 2, &mut ev).unwrap();
        assert_eq!(
            [whole.q(0), whole.q(1), whole.dq(0), whole.dq(1)],
            [half.q(0), half.q(1), half.dq(0), half.dq(1)],
            "sample {n}"
        );
    }
    assert_eq!((whole.counters().steps, half.counters().steps), (2000, 4000));
    let mut again = arm_plant();
    let (a, b) = (whole.save(), again.save());
    assert_eq!(a.physics.len(), b.physics.len());
    again.restore(&a).unwrap();
    steps(&mut whole, 1, &mut ev).unwrap();
    steps(&mut again, 1, &mut ev).unwrap();
    assert_eq!([whole.q(0), whole.dq(1)], [again.q(0), again.dq(1)], "the timestep was restored");
}

#[test]
fn bad_states_are_errors_never_silent_resets() {
    let mut p = arm_plant();
    let mut ev = Vec::new();
    steps(&mut p, 5, &mut ev).unwrap();
    assert_eq!(p.counters().steps, 5);
    // A control MuJoCo would zero (|ctrl| > 1e10) or an acceleration it would reset: fmi2Error.
    p.ctrl[0] = 1e12;
    let err = steps(&mut p, 1, &mut ev).unwrap_err();
    assert!(err.contains("MuJoCo warning") && err.contains("reset the simulation"), "{err}");
    let mut p = arm_plant();
    p.ctrl[0] = 1e9;
    let err = (0..1000).find_map(|_| steps(&mut p, 1, &mut ev).err()).expect("the arm blows up");
    assert!(err.contains("MuJoCo warning"), "{err}");
}

#[test]
fn a_saved_state_continues_exactly_and_a_foreign_one_is_refused() {
    let mut p = arm_plant();
    let mut ev = Vec::new();
    for n in 0..3100 {
        p.ctrl.copy_from_slice(&torque(n));
        steps(&mut p, 1, &mut ev).unwrap();
    }
    let saved = p.save();
    let run = |p: &mut Plant| {
        (3100..3300)
            .map(|n| {
                p.ctrl.copy_from_slice(&torque(n));
                steps(p, 1, &mut Vec::new()).unwrap();
                [p.q(0), p.q(1), p.dq(0), p.dq(1)]
            })
            .collect::<Vec<_>>()
    };
    let first = run(&mut p);
    p.restore(&saved).unwrap();
    let again = run(&mut p);
    assert_eq!(again[0], first[0]);
    assert_eq!(again, first);
    // Through JSON (as fmi2SerializeFMUstate does), too.
    let back: fosmc_mujoco::plant::PlantState = serde_json::from_str(&serde_json::to_string(&saved).unwrap()).unwrap();
    p.restore(&back).unwrap();
    assert_eq!(run(&mut p), first);

    let mut bad = saved.clone();
    bad.physics.pop();
    assert!(p.restore(&bad).unwrap_err().to_string().contains("another model"));
    let mut bad = saved.clone();
    bad.physics[3] = f64::NAN;
    assert!(p.restore(&bad).unwrap_err().to_string().contains("non-finite"));
    let mut bad = saved.clone();
    bad.counters.step_in_trial = 6000;
    assert!(p.restore(&bad).unwrap_err().to_string().contains("counters"));
    let mut bad = saved;
    bad.settings.step_size = 2e-3;
    assert!(p.restore(&bad).unwrap_err().to_string().contains("step_size"));
}

#[test]
fn other_mujoco_warnings_are_reported_once_per_kind_and_step() {
    // 20 boxes on a plane with too small an arena: MuJoCo drops contacts and constraints (warnings
    // CONTACTFULL, CNSTRFULL) but resets nothing; the step succeeds and each kind is reported once per
    // fmi2DoStep with its count.
    let boxes: String = (0..20)
        .map(|i| format!(r#"<body pos="{} 0 0.1"><joint name="j{i}" type="slide" axis="0 0 1"/><geom type="box" size=".1 .1 .1"/></body>"#, 0.25 * i as f64))
        .collect();
    let mjcf = format!(
        r#"<mujoco><size memory="40K"/><worldbody><geom type="plane" size="5 5 .1"/>{boxes}</worldbody>
           <actuator><motor joint="j0"/></actuator></mujoco>"#
    );
    let mut p = Plant::new(compile(&mjcf).unwrap(), false).unwrap();
    p.initialize().unwrap();
    let mut ev = Vec::new();
    steps(&mut p, 10, &mut ev).expect("dropped contacts are no error");
    let w = p.take_warnings();
    assert!(!w.is_empty() && w.len() <= 2, "{w:?}");
    assert!(w.iter().all(|m| m.starts_with("MuJoCo warning (") && m.contains("times)")), "{w:?}");
    assert!(w.iter().any(|m| m.contains("arena memory")), "{w:?}");
    assert!(p.take_warnings().is_empty(), "drained");
}

#[test]
fn after_a_fatal_mujoco_error_steps_are_refused_until_a_restart_or_a_restored_state() {
    // The boxes of tests/data/boxes_small_arena.xml: resting on the plane, the first mj_step overflows
    // the 4 KB arena (MuJoCo's fatal error, caught by the guard).
    let path = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("tests/data/boxes_small_arena.xml");
    let mut p = Plant::new(load_model(&path).unwrap(), false).unwrap();
    p.initialize().unwrap();
    let saved = p.save();
    let mut ev = Vec::new();
    let err = steps(&mut p, 1, &mut ev).unwrap_err();
    assert!(
        err.contains("fatal error in mj_step: mj_stackAlloc: out of memory") && err.contains("invalid from here"),
        "{err}"
    );
    // The data was cut off half-way through the step: no step runs on it.
    let err = steps(&mut p, 1, &mut ev).unwrap_err();
    assert!(err.contains("the MuJoCo data is invalid since") && err.contains("mj_stackAlloc"), "{err}");
    // A restored state replaces it (the step fails again the same way, from valid data), and so does a
    // restart: lifted, the boxes fall without error.
    p.restore(&saved).unwrap();
    let err = steps(&mut p, 1, &mut ev).unwrap_err();
    assert!(err.contains("fatal error in mj_step"), "{err}");
    p.settings.q0 = vec![0.5, 0.5];
    p.settings.dq0 = vec![0.0, 0.0];
    p.initialize().unwrap();
    steps(&mut p, 100, &mut ev).expect("a free fall fits into the arena");
    assert!(p.q(0) < 0.5 && p.q(0) > 0.4, "falling: {}", p.q(0));
}

#[test]
fn a_history_cursor_outside_its_buffer_is_refused_before_it_is_written() {
    // An actuator with a delay keeps a history buffer in the state; MuJoCo indexes the buffer with the
    // cursor stored in it, so a state whose cursor points outside is refused and changes nothing.
    let mut p = Plant::new(
        compile(r#"<mujoco><option timestep="0.001"/><worldbody><body><joint name="j"/><geom size=".1" mass="1"/></body></worldbody>
            <actuator><motor name="m" joint="j" nsample="3" delay="0.002"/></actuator></mujoco>"#)
        .unwrap(),
        false,
    )
    .unwrap();
    p.initialize().unwrap();
    p.ctrl[0] = 1.0;
    let mut ev = Vec::new();
    steps(&mut p, 5, &mut ev).unwrap();
    let saved = p.save();
    // time, qpos, qvel, then the history buffer: its user slot, then the cursor (nsample = 3: 0..=2).
    assert!((0.0..=2.0).contains(&saved.physics[4]) && saved.physics[4].fract() == 0.0, "{:?}", saved.physics);
    for cursor in [3.0, -1.0, 0.5] {
        let mut bad = saved.clone();
        bad.physics[4] = cursor;
        let err = p.restore(&bad).unwrap_err();
        assert!(matches!(&err, PlantError::StateRefused(_)), "{err:?}");
        let err = err.to_string();
        assert!(
            err.contains(&format!("history buffer of actuator 0 has the cursor {cursor}")) && err.contains("0..=2"),
            "{err}"
        );
        assert_eq!(p.save(), saved, "a refused state changed the plant");
    }
    p.restore(&saved).unwrap();
    steps(&mut p, 5, &mut ev).unwrap();
}

#[test]
fn geoms_that_only_graze_are_no_contact_of_the_arm() {
    // A ball spun about its vertical axis on a plane, no gravity. Resting on it at distance 0, MuJoCo
    // lists the pair but excludes it (in the margin's gap: no constraint, no force), as a Sawyer's first
    // link rests on its base: not counted. Sunk 1 mm into it, a contact at every step.
    let counted = |z: &str| {
        let mjcf = format!(
            r#"<mujoco><option gravity="0 0 0"/><worldbody><geom type="plane" size="1 1 .1"/>
               <body name="ball" pos="0 0 {z}"><joint name="spin" axis="0 0 1"/><geom size="0.1" mass="1"/></body>
               </worldbody><actuator><motor joint="spin"/></actuator></mujoco>"#
        );
        let mut p = Plant::new(compile(&mjcf).unwrap(), false).unwrap();
        p.initialize().unwrap();
        p.count_contacts(vec![false, true]);
        steps(&mut p, 20, &mut Vec::new()).unwrap();
        p.take_contacts().unwrap()
    };
    let grazing = counted("0.1");
    assert_eq!((grazing.steps, grazing.first.is_none()), (0, true), "{grazing:?}");
    let sunk = counted("0.099");
    assert_eq!(sunk.steps, 20, "{sunk:?}");
    assert_eq!(sunk.first.unwrap().bodies, ("world".to_string(), "ball".to_string()));
}
