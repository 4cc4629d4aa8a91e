//! The n-joint controller with MuJoCo's inverse dynamics as its nominal model:
//! - on the project's two-link arm it computes the analytic controller's torques to 1e-9 N·m at every
//!   sample of a 10-trial closed-loop run, for every method;
//! - M̂ from MuJoCo equals the analytic M̂;
//! - arms it cannot control are refused with the element named.

use std::path::PathBuf;

use mujoco_rs::prelude::*;

use fosmc::nominal::{NominalModel, Scaled};
use fosmc::{
    ArmController, ArmReference, JointSetpoint, Method, Reference, TwoLinkArm, TwoLinkController,
    TwoLinkControllerConfig, TwoLinkMeasurement,
};
use fosmc_mujoco::arm::ControlledArm;
use fosmc_mujoco::nominal::MujocoNominal;

fn models() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../models")
}

fn load(name: &str) -> MjModel {
    MjModel::from_xml(models().join(name)).expect("the gallery MJCF loads")
}

fn nominal_of(name: &str) -> MujocoNominal {
    let model = load(name);
    let arm = ControlledArm::of(&model).unwrap();
    MujocoNominal::new(model, &arm).unwrap()
}

/// Tolerance on the torques [N·m]: ρ·mj_inverse against ρ-scaled coefficients in the analytic formula
/// differ by the rounding of two evaluations of quantities of order 10²–10³ (measured: ≤ 2.3e-12 N·m
/// for ismc, rism, fismsc, rfismsc, ≤ 2.2e-11 N·m for the chattering fism and rfism, whose torques reach
/// 10⁴ N·m), far below the issue's 1e-9.
const TAU_TOL: f64 = 1e-9;

/// Along the analytic controller's own closed loop (10 trials of 5 s against the Rust plant), the
/// MuJoCo-nominal controller fed the same measurement and the same reference gives the same torque at
/// every sample (all internal state — operators, weights, learning — depends on e and ė only, which are
/// the same; only M̂ a + b̂ is evaluated differently).
#[test]
fn two_link_through_mujoco_equals_the_analytic_controller() {
    for method in Method::ALL {
        let cfg = TwoLinkControllerConfig::for_method(method);
        let mut analytic = TwoLinkController::new(cfg.clone()).unwrap();
        let arm_cfg = cfg.arm_config();
        assert_eq!(arm_cfg.reference.kind, Reference::External);
        let nominal = Scaled::new(nominal_of("two_link_arm.xml"), cfg.model_scale).unwrap();
        let mut through_mujoco = ArmController::new(arm_cfg, nominal).unwrap();
        let mut plant = TwoLinkArm::paper_default();
        let n = cfg.samples_per_trial().unwrap();
        let mut worst: f64 = 0.0;
        for trial in 0..10 {
            plant.reset();
            for step in 0..n {
                let x = plant.state();
                let r = Reference::Sine.at(step as f64 * cfg.sample_time).unwrap();
                let sp = [0, 1].map(|i| JointSetpoint { qd: r.qd[i], dqd: r.dqd[i], ddqd: r.ddqd[i] });
                let a = analytic.sample(&TwoLinkMeasurement { q: x.q, dq: x.dq }, None).unwrap();
                let b = through_mujoco.sample(&x.q, &x.dq, Some(&sp)).unwrap();
                for i in 0..2 {
                    let d = (a.tau[i] - b.tau[i]).abs();
                    worst = worst.max(d);
                    assert!(
                        d <= TAU_TOL,
                        "{method} trial {} sample {step} joint {}: {} vs {}",
                        trial + 1,
                        i + 1,
                        a.tau[i],
                        b.tau[i]
                    );
                }
                plant.step(a.tau).unwrap();
            }
        }
        assert_eq!(through_mujoco.trial(), 11);
        eprintln!("{method}: max |Δτ| = {worst:e} N·m over 10 trials");
    }
}

/// M̂(q) from MuJoCo (columns of τ(e_j) - τ(0)) equals ρ M(q) of eq. (35) to 1e-12 kg·m² at 1000
/// pseudo-random states (entries up to ≈ 35; measured 2.8e-14), and b̂ equals ρ (C q̇ + G) to 1e-11 N·m
/// (entries up to ≈ 250; measured 2.8e-13).
#[test]
fn mujoco_mass_matrix_and_bias_equal_the_analytic_ones() {
    let rho = 0.8;
    let mut mujoco = Scaled::new(nominal_of("two_link_arm.xml"), rho).unwrap();
    let mut analytic = fosmc::TwoLinkParameters::default().scaled(rho).unwrap();
    let mut x = 0.271_828_f64;
    let mut next = || {
        x = (x * 7.123_456_789 + 0.1).fract();
        6.0 * x - 3.0
    };
    let (mut dm, mut db): (f64, f64) = (0.0, 0.0);
    for _ in 0..1000 {
        let (q, dq) = ([next(), next()], [2.0 * next(), 2.0 * next()]);
        dm = dm.max(
            (mujoco.inertia_matrix(&q).unwrap() - NominalModel::inertia_matrix(&mut analytic, &q).unwrap()).amax(),
        );
        db = db.max(
            (mujoco.bias_forces(&q, &dq).unwrap() - NominalModel::bias_forces(&mut analytic, &q, &dq).unwrap()).amax(),
        );
    }
    assert!(dm <= 1e-12, "max |ΔM̂| = {dm:e}");
    assert!(db <= 1e-11, "max |Δb̂| = {db:e}");
    eprintln!("max |ΔM̂| = {dm:e} kg·m², max |Δb̂| = {db:e} N·m");
}

/// The gallery arms: damping is part of b̂ (Coriolis and centrifugal forces are even in q̇, damping odd,
/// so b̂(q, q̇) - b̂(q, -q̇) = 2 D q̇ exactly, up to rounding of numbers of order 60 N·m: 1e-10 N·m), the joint
/// limits are not (a state beyond every limit has the inverse dynamics of the model without limits), and
/// M̂ is symmetric positive definite.
#[test]
fn gallery_nominal_models_include_damping_not_limits() {
    for (name, damping) in
        [("three_link_arm.xml", vec![0.5, 0.3, 0.1]), ("six_joint_arm.xml", vec![1.0, 1.0, 0.6, 0.2, 0.2, 0.1])]
    {
        let mut nominal = nominal_of(name);
        let n = nominal.dof();
        assert_eq!(n, damping.len());
        let q: Vec<f64> = (0..n).map(|i| 0.3 - 0.1 * i as f64).collect();
        let dq: Vec<f64> = (0..n).map(|i| 0.5 - 0.2 * i as f64).collect();
        let minus: Vec<f64> = dq.iter().map(|v| -v).collect();
        let b = nominal.bias_forces(&q, &dq).unwrap() - nominal.bias_forces(&q, &minus).unwrap();
        for i in 0..n {
            assert!(
                (b[i] - 2.0 * damping[i] * dq[i]).abs() <= 1e-10,
                "{name} joint {i}: {} vs {}",
                b[i],
                2.0 * damping[i] * dq[i]
            );
        }
        // Far beyond every limit (3.5 rad): still the smooth rigid-body inverse dynamics.
        let beyond = vec![3.5; n];
        let m = nominal.inertia_matrix(&beyond).unwrap();
        let mut unlimited_model = load(name);
        for l in unlimited_model.jnt_limited_mut().iter_mut() {
            *l = false;
        }
        let arm = ControlledArm::of(&unlimited_model).unwrap();
        let mut unlimited = MujocoNominal::new(unlimited_model, &arm).unwrap();
        assert!((m.clone() - unlimited.inertia_matrix(&beyond).unwrap()).amax() <= 1e-12);
        assert_eq!(nominal.bias_forces(&beyond, &dq).unwrap(), unlimited.bias_forces(&beyond, &dq).unwrap());
        assert!((m.clone() - m.transpose()).amax() <= 1e-12);
        assert!(m.symmetric_eigenvalues().min() > 1e-3, "{name}: M̂ positive definite");
    }
}

fn refusal(xml: &str) -> String {
    let model = MjModel::from_xml_string(xml).expect("test MJCF compiles");
    ControlledArm::of(&model).unwrap_err().to_string()
}

#[test]
fn arms_the_controller_cannot_drive_are_refused() {
    let free = r#"<mujoco model="floating"><worldbody><body name="b"><freejoint name="float"/>
        <inertial pos="0 0 0" mass="1" diaginertia="1 1 1"/></body></worldbody>
        <actuator><motor name="m" joint="float"/></actuator></mujoco>"#;
    let e = refusal(free);
    assert!(e.contains("no hinge or slide joint"), "{e}");
    // A joint named for control that is a free joint, or no joint at all.
    let scene = r#"<mujoco model="scene"><worldbody><body name="a"><joint name="driven" axis="0 1 0"/>
        <inertial pos="0 0 0" mass="1" diaginertia="1 1 1"/></body><body name="box"><freejoint name="float"/>
        <inertial pos="0 0 0" mass="1" diaginertia="1 1 1"/></body></worldbody>
        <actuator><motor name="m" joint="driven"/></actuator></mujoco>"#;
    let model = MjModel::from_xml_string(scene).expect("test MJCF compiles");
    let e = ControlledArm::of_joints(&model, Some(&["float".to_string()])).unwrap_err().to_string();
    assert!(e.contains("`float` is a free joint") && e.contains("joints: driven"), "{e}");
    let e = ControlledArm::of_joints(&model, Some(&["elbow".to_string()])).unwrap_err().to_string();
    assert!(e.contains("`elbow` is not a joint of the model"), "{e}");
    // An actuator with activation dynamics cannot pass a torque sample by sample: refused, naming it.
    let filtered = r#"<mujoco model="filtered"><worldbody><body name="a"><joint name="j" axis="0 1 0"/>
        <inertial pos="0 0 0" mass="1" diaginertia="1 1 1"/></body></worldbody>
        <actuator><position name="slow" joint="j" kp="10" timeconst="0.1"/></actuator></mujoco>"#;
    let e = refusal(filtered);
    assert!(
        e.contains("joint `j`")
            && e.contains("actuator `slow`")
            && e.contains("activation dynamics")
            && e.contains("<motor"),
        "{e}"
    );
    // A motor that can only push one way.
    let one_way = r#"<mujoco model="one_way"><worldbody><body name="a"><joint name="j" axis="0 1 0"/>
        <inertial pos="0 0 0" mass="1" diaginertia="1 1 1"/></body></worldbody>
        <actuator><motor name="push" joint="j" ctrlrange="0 1"/></actuator></mujoco>"#;
    let e = refusal(one_way);
    assert!(e.contains("joint `j`") && e.contains("actuator `push`") && e.contains("one way"), "{e}");
    let nothing = r#"<mujoco model="empty"><worldbody><body name="a"><inertial pos="0 0 0" mass="1" diaginertia="1 1 1"/>
        </body></worldbody></mujoco>"#;
    assert!(refusal(nothing).contains("no hinge or slide joint"));
    // A nominal model with other joints than the arm's.
    let six = ControlledArm::of(&load("six_joint_arm.xml")).unwrap();
    let e = MujocoNominal::new(load("three_link_arm.xml"), &six).unwrap_err().to_string();
    assert!(e.contains("3 joints") && e.contains("6 joints") && e.contains("`wrist`"), "{e}");
    // A reference outside a joint's range.
    let three = ControlledArm::of(&load("three_link_arm.xml")).unwrap();
    let mut reference = ArmReference::new(Reference::Sine, 3);
    assert!(three.check_reference(&reference).is_ok());
    reference.joints[2].offset = 2.2;
    let e = three.check_reference(&reference).unwrap_err();
    assert_eq!(
        e,
        fosmc_mujoco::MujocoError::ReferenceOutOfRange {
            joint: "wrist".into(),
            min: 2.2 - 0.5,
            max: 2.7,
            lo: -2.4,
            hi: 2.4
        },
        "the values carried"
    );
    let e = e.to_string();
    assert!(e.contains("joint `wrist`") && e.contains(", 2.7]") && e.contains("[-2.4, 2.4]"), "{e}");
}

/// Sizing through MuJoCo: the paper's arm as an MJCF (0.8 · mj_inverse) gets the paper's gains bit for
/// bit (σ = 1 on both joints: the rounding to 2 digits absorbs mj_inverse's ulps); the six-joint gallery
/// arm gets a positive, finite σ per joint, its torque-unit gains and pulse scaled by it.
#[test]
fn gains_sized_through_mujoco() {
    let paper = fosmc::ArmControllerConfig {
        reference: ArmReference::paper_sine(),
        ..TwoLinkControllerConfig::for_method(Method::Rfismsc).arm_config()
    };
    let mut nominal = Scaled::new(nominal_of("two_link_arm.xml"), 0.8).unwrap();
    let sized = paper.clone().sized(&mut nominal, 0.8, fosmc::Disturbance::default()).unwrap();
    assert_eq!(sized.joints.iter().map(|j| j.sigma).collect::<Vec<_>>(), [1.0, 1.0]);
    assert_eq!(
        (sized.config.per_joint.gamma.clone(), sized.config.per_joint.adaptation_gain.clone()),
        (vec![paper.gamma; 2], vec![paper.adaptation_gain; 2])
    );

    let model = load("six_joint_arm.xml");
    let arm = ControlledArm::of(&model).unwrap();
    let cfg =
        arm.defaults(fosmc::ArmControllerConfig { method: Method::Rfismsc, sample_time: 0.0, ..Default::default() });
    let mut six = Scaled::new(MujocoNominal::new(model, &arm).unwrap(), 0.8).unwrap();
    let pulse = fosmc::Disturbance { amplitude: 5.0, ..Default::default() };
    let sized = cfg.clone().sized(&mut six, 0.8, pulse).unwrap();
    eprintln!("{}", sized.table(&arm.names()));
    for (i, j) in sized.joints.iter().enumerate() {
        assert!(j.sigma > 0.0 && j.sigma.is_finite(), "joint {i}: {j:?}");
        assert_eq!(sized.config.per_joint.gamma[i], j.sigma * cfg.gamma);
        assert_eq!(sized.disturbance.amplitude[i], j.sigma * 5.0);
    }
}

/// The MuJoCo arm plant applies a pulse per joint: amplitudes all equal to the pulse's give the uniform
/// pulse's trajectory bit for bit, and a joint given no pulse moves otherwise; a list of another length
/// is refused by name.
#[test]
fn the_mujoco_plant_applies_a_pulse_per_joint() {
    use fosmc::experiment::ArmPlant;
    let pulse = fosmc::Disturbance { enabled: true, amplitude: 2.0, centre: 0.01, width: 0.005 };
    let run = |amplitude: Vec<f64>| {
        let mut plant = six_joint_plant(pulse).unwrap();
        if !amplitude.is_empty() {
            plant = plant.with_joint_disturbance(fosmc::JointDisturbance { pulse, amplitude }).unwrap();
        }
        plant.reset(&[0.0; 6], &[0.0; 6]).unwrap();
        let mut bits = Vec::new();
        for _ in 0..30 {
            plant.step(&[0.0; 6]).unwrap();
            bits.extend(plant.state().0.iter().map(|q| q.to_bits()));
        }
        bits
    };
    let uniform = run(Vec::new());
    assert_eq!(run(vec![2.0; 6]), uniform);
    assert_ne!(run(vec![2.0, 2.0, 2.0, 2.0, 2.0, 0.0]), uniform);
    let err = six_joint_plant(pulse)
        .unwrap()
        .with_joint_disturbance(fosmc::JointDisturbance { pulse, amplitude: vec![1.0; 2] })
        .err()
        .unwrap();
    assert!(err.to_string().contains("disturbance.amplitude"), "{err}");
}

/// The controlled joints of an arm in a scene: the actuated ones; a passive joint and a free body are the
/// scene's. Each joint's torque limit is the tightest of ctrlrange × gear, forcerange × gear and the
/// joint's actuatorfrcrange that apply (values chosen so that each rule is the tightest once).
#[test]
fn the_arm_in_its_scene_and_its_torque_limits() {
    let xml = r#"<mujoco model="scene"><worldbody>
        <body name="l1"><joint name="a" axis="0 1 0"/><inertial pos="0 0 0" mass="1" diaginertia="1 1 1"/>
          <body name="l2"><joint name="b" axis="0 1 0" actuatorfrcrange="-3 3"/><inertial pos="0 0 0" mass="1" diaginertia="1 1 1"/>
            <body name="l3"><joint name="c" axis="0 1 0"/><inertial pos="0 0 0" mass="1" diaginertia="1 1 1"/>
              <body name="l4"><joint name="loose" axis="0 1 0"/><inertial pos="0 0 0" mass="1" diaginertia="1 1 1"/>
                <body name="l5"><joint name="d" axis="0 1 0"/><inertial pos="0 0 0" mass="1" diaginertia="1 1 1"/></body>
              </body>
            </body>
          </body>
        </body>
        <body name="box"><freejoint name="float"/><inertial pos="0 0 0" mass="1" diaginertia="1 1 1"/></body>
        </worldbody>
        <actuator>
          <motor name="ma" joint="a" gear="10" ctrlrange="-2 3"/>
          <motor name="mb" joint="b" gear="2" ctrlrange="-5 5"/>
          <position name="sc" joint="c" kp="50" gear="4" forcerange="-1.5 2" ctrlrange="-1 1"/>
          <motor name="md" joint="d"/>
        </actuator></mujoco>"#;
    let model = MjModel::from_xml_string(xml).expect("test MJCF compiles");
    let arm = ControlledArm::of(&model).unwrap();
    assert_eq!(arm.names(), ["a", "b", "c", "d"]);
    let limits: Vec<Option<f64>> = arm.joints.iter().map(|j| j.torque_limit).collect();
    // a: ctrlrange [-2, 3] × gear 10 → 20 (the sign that reaches less); b: actuatorfrcrange 3 < 5 × 2;
    // c: a servo's ctrlrange is a setpoint, its forcerange [-1.5, 2] × gear 4 → 6; d: none.
    assert_eq!(limits, [Some(20.0), Some(3.0), Some(6.0), None]);
    assert_eq!(arm.torque_limits(), [20.0, 3.0, 6.0, f64::INFINITY]);
    assert_eq!(arm.joints[2].actuator, Some(("sc".to_string(), Some("position"))));
    // The arm's bodies: the ones its joints move (l4 too, carried by c); not the world nor the box.
    let bodies = arm.bodies(&model);
    let name = |b: usize| model.id_to_name(mujoco_rs::prelude::MjtObjBase::mjOBJ_BODY, b).unwrap_or("").to_string();
    let arm_bodies: Vec<String> = (0..bodies.len()).filter(|&b| bodies[b]).map(name).collect();
    assert_eq!(arm_bodies, ["l1", "l2", "l3", "l4", "l5"]);
    // The nominal model works on the controlled dofs, the others held at rest.
    let mut nominal = MujocoNominal::new(model, &arm).unwrap();
    let mut tau = [0.0; 4];
    nominal.inverse_dynamics(&[0.1, 0.2, 0.3, 0.4], &[0.0; 4], &[1.0, 0.0, 0.0, 0.0], &mut tau).unwrap();
    assert!(tau.iter().all(|t| t.is_finite()) && tau[0] > 0.0, "{tau:?}");
}

/// The six-joint gallery arm's plant with `pulse` on its joints.
fn six_joint_plant(pulse: fosmc::Disturbance) -> Result<fosmc_mujoco::arm::MujocoArmPlant, String> {
    let model = load("six_joint_arm.xml");
    let arm = ControlledArm::of(&model).unwrap();
    Ok(fosmc_mujoco::arm::MujocoArmPlant::new(model, &arm, pulse)?)
}

/// Where the integrator treats damping implicitly (Euler, MuJoCo's default), the nominal model's torque
/// for an acceleration a, held over one step, changes q̇ by h a as the step solves it: discrete-time
/// inverse dynamics, (M + h D) a + b. On a joint of 2.6e-3 kg·m² with 10 N·m·s/rad at 2 ms (a Franka's
/// wrist: h D / M ≈ 7.7), continuous-time inverse dynamics would deliver a / (1 + h D / M), an eighth of
/// it. The test asks for h a to 1e-9 relative (the step's own rounding: measured ~1e-15) on two joints at
/// once, the implicitfast arm's first joint driven by a position servo (kv = 400) the plant switches off; and
/// for the RK4 arm, which integrates damping explicitly, continuous-time M a + b: the Euler
/// model's torque less h D a, to 1e-12 N·m (a few roundings of torques below 1 N·m).
#[test]
fn the_nominal_torque_steps_the_damped_arm_by_the_commanded_acceleration() {
    use fosmc::experiment::ArmPlant;
    let (h, damping) = (0.002, [10.0, 1.0]);
    let arm_xml = |integrator: &str| {
        format!(
            r#"<mujoco model="wrists"><option timestep="{h}" integrator="{integrator}" gravity="0 0 0"/><worldbody>
            <body name="l1"><joint name="w1" axis="0 0 1" damping="{}"/><inertial pos="0 0 0" mass="0.1" diaginertia="2.6e-3 2.6e-3 2.6e-3"/>
              <body name="l2" pos="0 0 0.1"><joint name="w2" axis="0 1 0" damping="{}"/><inertial pos="0 0 0" mass="0.1" diaginertia="1e-3 1e-3 1e-3"/></body>
            </body></worldbody>
            <actuator>{}</actuator></mujoco>"#,
            damping[0],
            damping[1],
            // implicitfast would take a servo's velocity gain into its step; the plant switches the servo
            // off for torque control, and the nominal model must not see it either.
            if integrator == "implicitfast" {
                r#"<general joint="w1" gainprm="2000" biastype="affine" biasprm="0 -2000 -400"/><motor joint="w2"/>"#
            } else {
                r#"<motor joint="w1"/><motor joint="w2"/>"#
            }
        )
    };
    let (q, dq, a) = ([0.2, -0.1], [0.5, -0.3], [40.0, -25.0]);
    let torque = |integrator: &str| {
        let model = MjModel::from_xml_string(&arm_xml(integrator)).expect("test MJCF compiles");
        let arm = ControlledArm::of(&model).unwrap();
        let mut tau = [0.0; 2];
        MujocoNominal::new(model, &arm).unwrap().inverse_dynamics(&q, &dq, &a, &mut tau).unwrap();
        tau
    };
    for integrator in ["Euler", "implicitfast"] {
        let tau = torque(integrator);
        let model = MjModel::from_xml_string(&arm_xml(integrator)).unwrap();
        let arm = ControlledArm::of(&model).unwrap();
        let mut plant = fosmc_mujoco::arm::MujocoArmPlant::new(model, &arm, fosmc::Disturbance::default()).unwrap();
        plant.reset(&q, &dq).unwrap();
        plant.step(&tau).unwrap();
        for i in 0..2 {
            let gained = (plant.state().1[i] - dq[i]) / h;
            assert!((gained / a[i] - 1.0).abs() < 1e-9, "{integrator} joint {i}: {gained} for {}", a[i]);
        }
    }
    let (discrete, continuous) = (torque("Euler"), torque("RK4"));
    for i in 0..2 {
        let d = discrete[i] - continuous[i] - h * damping[i] * a[i];
        assert!(
            d.abs() <= 1e-12,
            "joint {i}: Euler {} RK4 {} h D a {}",
            discrete[i],
            continuous[i],
            h * damping[i] * a[i]
        );
    }
}

/// A joint's frictionloss is a soft constraint MuJoCo's inverse dynamics inverts, and the nominal model
/// keeps it: its torque for an acceleration a steps the light, rubbing joint (1e-4 kg·m², 1 N·m of
/// frictionloss, as robosuite's xArm7 wrist) by h a at slow, medium and fast speeds, to 1e-6 relative
/// (the forward step's constraint solver stops at its tolerance, 1e-8, on an acceleration of order 10³).
/// The friction it adds reaches its 1 N·m bound only when fast, and depends on the acceleration too (a soft
/// constraint): what a feedforward of the bound, F sign(q̇), would get wrong.
#[test]
fn the_nominal_torque_holds_the_joints_soft_friction() {
    use fosmc::experiment::ArmPlant;
    let xml = |friction: f64| {
        format!(
            r#"<mujoco model="rubbing"><option timestep="0.002" gravity="0 0 0"/><worldbody>
            <body name="l"><joint name="w" axis="0 0 1" damping="0.01" frictionloss="{friction}"/>
            <inertial pos="0 0 0" mass="0.1" diaginertia="1e-4 1e-4 1e-4"/></body></worldbody>
            <actuator><motor joint="w"/></actuator></mujoco>"#
        )
    };
    let torque = |friction: f64, dq: f64, a: f64| {
        let model = MjModel::from_xml_string(&xml(friction)).expect("test MJCF compiles");
        let arm = ControlledArm::of(&model).unwrap();
        let mut tau = [0.0];
        MujocoNominal::new(model, &arm).unwrap().inverse_dynamics(&[0.0], &[dq], &[a], &mut tau).unwrap();
        tau[0]
    };
    let mut frictions = Vec::new();
    for (dq, a) in [(0.05, 20.0), (1.4, -300.0), (8.0, 1500.0)] {
        let tau = torque(1.0, dq, a);
        let model = MjModel::from_xml_string(&xml(1.0)).unwrap();
        let arm = ControlledArm::of(&model).unwrap();
        let mut plant = fosmc_mujoco::arm::MujocoArmPlant::new(model, &arm, fosmc::Disturbance::default()).unwrap();
        plant.reset(&[0.0], &[dq]).unwrap();
        plant.step(&[tau]).unwrap();
        let gained = (plant.state().1[0] - dq) / 0.002;
        assert!((gained / a - 1.0).abs() < 1e-6, "q̇ = {dq}: {gained} for {a}");
        let friction = tau - torque(0.0, dq, a);
        frictions.push(friction);
    }
    // Measured: 0.026 N·m at 0.05 rad/s, −0.19 at 1.4 rad/s while braking at 300 rad/s², the bound 1 N·m
    // at 8 rad/s. Asked: nonzero, within the bound (to rounding), a fortieth of it at the slow speed, and
    // against the motion while braking.
    assert!(frictions.iter().all(|f| *f != 0.0 && f.abs() <= 1.0 + 1e-12), "{frictions:?}");
    assert!(frictions[0] < 0.05 && frictions[1] < 0.0 && (frictions[2] - 1.0).abs() < 1e-9, "{frictions:?}");
}
