//! Tests of the n-joint core [`ArmController`]: it is per joint (a diagonal nominal model makes an
//! n-joint controller n independent one-joint controllers, bit for bit), its external-reference path
//! equals the two-link controller's, sizes and names are checked, and its state saves and restores exactly.

use super::*;
use crate::error::Error;
use crate::nominal::{check_len, NominalModel};
use crate::plant::TwoLinkArm;
use crate::reference::{ArmReference, JointReference, JointSetpoint};

/// A decoupled arm: `τ_i = m_i a_i + d_i q̇_i + g_i cos q_i` (diagonal M, viscous damping, gravity). The
/// sizing's tests use it too.
#[derive(Debug, Clone, PartialEq)]
pub(super) struct Diagonal {
    pub(super) m: Vec<f64>,
    pub(super) d: Vec<f64>,
    pub(super) g: Vec<f64>,
}

impl Diagonal {
    fn joint(&self, i: usize) -> Diagonal {
        Diagonal { m: vec![self.m[i]], d: vec![self.d[i]], g: vec![self.g[i]] }
    }
}

impl NominalModel for Diagonal {
    fn dof(&self) -> usize {
        self.m.len()
    }
    fn inverse_dynamics(&mut self, q: &[f64], dq: &[f64], a: &[f64], tau: &mut [f64]) -> Result<()> {
        for (name, s) in [("q", q), ("dq", dq), ("a", a)] {
            check_len(name, s, self.dof())?;
        }
        for i in 0..self.dof() {
            tau[i] = self.m[i] * a[i] + self.d[i] * dq[i] + self.g[i] * q[i].cos();
        }
        Ok(())
    }
}

fn three_joints() -> Diagonal {
    Diagonal { m: vec![2.0, 0.7, 0.05], d: vec![0.5, 0.3, 0.01], g: vec![30.0, 8.0, 0.2] }
}

fn reference3() -> ArmReference {
    ArmReference {
        kind: Reference::Sine,
        joints: vec![
            JointReference::default(),
            JointReference { amplitude: 0.3, omega: 2.0, phase: 0.7, offset: -0.4, step: 0.5 },
            JointReference { amplitude: 0.8, omega: 5.0, phase: -1.0, offset: 1.2, step: -1.0 },
        ],
    }
}

fn config3(method: Method) -> ArmControllerConfig {
    ArmControllerConfig {
        c: vec![40.0, 25.0, 60.0],
        reference: reference3(),
        trial_length: 0.05,
        ..ArmControllerConfig::for_joints(method, 3)
    }
}

/// Open-loop measurements near each joint's reference, rough enough that s changes sign.
fn measured(r: &ArmReference, n: usize) -> (Vec<f64>, Vec<f64>) {
    let t = (n % 50) as f64 * 1e-3;
    (0..r.len())
        .map(|i| {
            let p = r.setpoint(i, t).unwrap();
            let wobble = 0.02 * (37.0 * t + i as f64).sin() + 0.004 * (((n * 7 + i * 3) % 11) as f64 - 5.0) / 5.0;
            (p.qd + wobble, p.dqd + 0.3 * (4.0 * t + i as f64).cos())
        })
        .unzip()
}

/// With a diagonal nominal model nothing couples the joints, so a three-joint controller is three
/// one-joint controllers (each with its joint's gain, reference and model): every output of every
/// joint is bit-identical, for every method, over three trials (learning and resets included).
#[test]
fn an_n_joint_controller_is_n_one_joint_controllers() {
    for method in Method::ALL {
        let cfg = config3(method);
        let mut all = ArmController::new(cfg.clone(), three_joints()).unwrap();
        let mut single: Vec<ArmController<Diagonal>> = (0..3)
            .map(|i| {
                let one = ArmControllerConfig {
                    c: vec![cfg.c[i]],
                    reference: ArmReference { kind: Reference::Sine, joints: vec![cfg.reference.joints[i]] },
                    ..cfg.clone()
                };
                ArmController::new(one, three_joints().joint(i)).unwrap()
            })
            .collect();
        let (mut sign_changes, mut last_s) = (0, 0.0);
        for n in 0..150 {
            let (q, dq) = measured(&cfg.reference, n);
            let out = all.sample(&q, &dq, None).unwrap().clone();
            for i in 0..3 {
                let one = single[i].sample(&q[i..=i], &dq[i..=i], None).unwrap();
                assert_eq!(out.tau[i].to_bits(), one.tau[0].to_bits(), "{method} n = {n} joint {i}: tau");
                assert_eq!(out.joints[i], one.joints[0], "{method} n = {n} joint {i}");
                assert_eq!((out.trial, out.sample), (one.trial, one.sample));
            }
            sign_changes += usize::from(out.joints[2].s * last_s < 0.0);
            last_s = out.joints[2].s;
        }
        assert_eq!(all.trial(), 4, "{method}: three trials of 50 samples done");
        assert!(all.learning().profile().iter().any(|&a| a != 0.0), "{method}: learned something");
        assert!(sign_changes > 0, "{method}: the switching term took both signs");
    }
}

/// The public n-joint path (inputs checked under its own names, external reference) gives the
/// two-link controller's numbers bit for bit when handed the paper's reference: the two-link
/// controller's computed reference takes the same path as a checked external one.
#[test]
fn the_two_link_controller_is_the_core_over_the_analytic_arm() {
    for method in Method::ALL {
        let two = TwoLinkControllerConfig { trial_length: 0.3, ..TwoLinkControllerConfig::for_method(method) };
        let mut paper = TwoLinkController::new(two.clone()).unwrap();
        let nominal = two.arm.scaled(two.model_scale).unwrap();
        let mut core = ArmController::new(two.arm_config(), nominal).unwrap();
        let mut plant = TwoLinkArm::paper_default();
        for n in 0..700 {
            let x = plant.state();
            let r = Reference::Sine.at((n % 300) as f64 * 1e-3).unwrap();
            let sp = [0, 1].map(|i| JointSetpoint { qd: r.qd[i], dqd: r.dqd[i], ddqd: r.ddqd[i] });
            let a = paper.sample(&TwoLinkMeasurement { q: x.q, dq: x.dq }, None).unwrap();
            let b = core.sample(&x.q, &x.dq, Some(&sp)).unwrap();
            assert_eq!(a.tau.map(f64::to_bits), [b.tau[0].to_bits(), b.tau[1].to_bits()], "{method} n = {n}");
            assert_eq!(a.s, [b.joints[0].s, b.joints[1].s]);
            plant.step(a.tau).unwrap();
            if n % 300 == 299 {
                plant.reset();
            }
        }
    }
}

#[test]
fn sizes_are_checked_by_name() {
    let field = |r: Result<ArmController<Diagonal>>| match r {
        Err(Error::InvalidParameter { field, .. }) => field,
        other => panic!("expected InvalidParameter, got {:?}", other.map(|_| ())),
    };
    // A configuration for two joints on a three-joint model, and the other way round.
    let two = ArmControllerConfig::for_joints(Method::Ismc, 2);
    assert_eq!(field(ArmController::new(two.clone(), three_joints())), "c");
    assert_eq!(field(ArmController::new(config3(Method::Ismc), three_joints().joint(0))), "c");
    // The reference must have one entry per joint too.
    let short_ref = ArmControllerConfig { reference: ArmReference::new(Reference::Sine, 2), ..config3(Method::Ismc) };
    assert_eq!(field(ArmController::new(short_ref, three_joints())), "reference.joints");
    // Per-joint values are named with their joint.
    let bad_c = ArmControllerConfig { c: vec![40.0, -1.0, 40.0], ..config3(Method::Ismc) };
    assert_eq!(field(ArmController::new(bad_c, three_joints())), "c[1]");
    let zero = Diagonal { m: vec![], d: vec![], g: vec![] };
    assert_eq!(field(ArmController::new(ArmControllerConfig::default(), zero)), "joints");
    // Empty lists in a file become the defaults of the arm.
    let resized = ArmControllerConfig::default().resized(3);
    assert_eq!((resized.c.clone(), resized.reference.len()), (vec![40.0; 3], 3));

    let mut ctl = ArmController::new(config3(Method::Rfismsc), three_joints()).unwrap();
    let before = ctl.clone();
    let err = |r: Result<&ArmOutput>| r.map(|_| ()).unwrap_err();
    assert!(
        matches!(err(ctl.sample(&[0.0; 2], &[0.0; 3], None)), Error::InvalidParameter { field, .. } if field == "q")
    );
    assert!(
        matches!(err(ctl.sample(&[0.0; 3], &[0.0; 4], None)), Error::InvalidParameter { field, .. } if field == "dq")
    );
    assert_eq!(ctl, before, "a refused sample changes nothing");
}

/// Run-time errors name the joint: `measured dq3` by default, `measured q_elbow` / `tau_wrist` after
/// naming the joints; a missing or short external reference is refused.
#[test]
fn run_time_errors_name_the_joint() {
    let mut ctl = ArmController::new(config3(Method::Ismc), three_joints()).unwrap();
    let quantity = |r: Result<&ArmOutput>| match r.map(|_| ()) {
        Err(Error::NonFinite { quantity, .. }) => quantity,
        other => panic!("expected NonFinite, got {other:?}"),
    };
    assert_eq!(quantity(ctl.sample(&[0.0; 3], &[0.0, 0.0, f64::NAN], None)), "measured dq3");
    let mut named = ArmController::new(config3(Method::Ismc), three_joints())
        .unwrap()
        .with_joint_names(&["shoulder", "elbow", "wrist"])
        .unwrap();
    assert_eq!(quantity(named.sample(&[0.0, f64::INFINITY, 0.0], &[0.0; 3], None)), "measured q_elbow");
    // A model that returns an infinite torque on its last joint.
    let huge = Diagonal { g: vec![30.0, 8.0, f64::MAX], m: vec![2.0, 0.7, f64::MAX], ..three_joints() };
    let mut named = ArmController::new(config3(Method::Ismc), huge)
        .unwrap()
        .with_joint_names(&["shoulder", "elbow", "wrist"])
        .unwrap();
    assert_eq!(quantity(named.sample(&[0.0; 3], &[0.0; 3], None)), "tau_wrist");
    assert!(ArmController::new(config3(Method::Ismc), three_joints()).unwrap().with_joint_names(&["a", "b"]).is_err());

    let ext_cfg = ArmControllerConfig {
        reference: ArmReference { kind: Reference::External, ..reference3() },
        ..config3(Method::Ismc)
    };
    let mut ext = ArmController::new(ext_cfg, three_joints()).unwrap();
    assert!(
        matches!(ext.sample(&[0.0; 3], &[0.0; 3], None).map(|_| ()), Err(Error::InvalidParameter { field, .. }) if field == "reference")
    );
    let sp = [JointSetpoint::default(); 2];
    assert!(ext.sample(&[0.0; 3], &[0.0; 3], Some(&sp)).is_err());
    let bad = [
        JointSetpoint::default(),
        JointSetpoint { ddqd: f64::NAN, ..JointSetpoint::default() },
        JointSetpoint::default(),
    ];
    assert_eq!(quantity(ext.sample(&[0.0; 3], &[0.0; 3], Some(&bad))), "reference ddqd2");
    // The external reference equal to the configured sine gives the same torques.
    let mut own = ArmController::new(config3(Method::Ismc), three_joints()).unwrap();
    let at0: Vec<JointSetpoint> = reference3().at(0.0).unwrap();
    let (q, dq) = measured(&reference3(), 0);
    assert_eq!(ext.sample(&q, &dq, Some(&at0)).unwrap().tau, own.sample(&q, &dq, None).unwrap().tau);
}

/// The saved state (TOML: floats round-trip exactly) restores into a fresh controller, which then continues bit for bit; a state
/// of another structure is refused, naming what does not match.
#[test]
fn state_round_trip_and_refusals() {
    let mut ctl = ArmController::new(config3(Method::Rfismsc), three_joints()).unwrap();
    for n in 0..73 {
        let (q, dq) = measured(&reference3(), n);
        ctl.sample(&q, &dq, None).unwrap();
    }
    let text = toml::to_string(ctl.state()).unwrap();
    let mut back = ArmController::new(config3(Method::Rfismsc), three_joints()).unwrap();
    back.restore(toml::from_str(&text).unwrap()).unwrap();
    assert_eq!(back, ctl);
    for n in 73..160 {
        let (q, dq) = measured(&reference3(), n);
        let a = ctl.sample(&q, &dq, None).unwrap().clone();
        assert_eq!(&a, back.sample(&q, &dq, None).unwrap(), "n = {n}");
    }
    let saved: ArmControllerState = toml::from_str(&text).unwrap();
    let refused = |cfg: ArmControllerConfig, model: Diagonal| {
        let mut other = ArmController::new(cfg, model).unwrap();
        match other.restore(saved.clone()) {
            Err(Error::InconsistentState(msg)) => msg,
            other => panic!("expected InconsistentState, got {other:?}"),
        }
    };
    assert!(refused(config3(Method::Ismc), three_joints()).contains("joint 1"));
    assert!(refused(ArmControllerConfig { trial_length: 0.1, ..config3(Method::Rfismsc) }, three_joints())
        .contains("trial length"));
    let two = ArmControllerConfig {
        c: vec![40.0; 2],
        reference: ArmReference::new(Reference::Sine, 2),
        ..config3(Method::Rfismsc)
    };
    assert!(
        refused(two, Diagonal { m: vec![1.0; 2], d: vec![0.0; 2], g: vec![0.0; 2] }).contains("learned feed-forward")
    );
    // A learning row of the wrong width is refused by the deserialiser.
    let mut wide: toml::Table = toml::from_str(&text).unwrap();
    wide["learning"]["feedforward"].as_array_mut().unwrap()[0].as_array_mut().unwrap().push(0.0.into());
    let err = toml::from_str::<ArmControllerState>(&toml::to_string(&wide).unwrap()).unwrap_err().to_string();
    assert!(err.contains("row 0 has 4 values"), "{err}");
}

/// Peek then commit is sample for the n-joint controller too, bit for bit: three joints (a pair and an
/// odd last one), every method and discretisation, with and without torque limits (the anti-windup's
/// held joints included), across trials; a peek leaves the state as it was,
/// and a commit without a peek is refused.
#[test]
fn peek_then_commit_is_sample() {
    for method in Method::ALL {
        for fractional in crate::fractional::FractionalMethod::ALL {
            for torque_limit in [Vec::new(), limits3(method)] {
                let cfg = ArmControllerConfig {
                    fractional: crate::fractional::FractionalConfig {
                        method: fractional,
                        memory_length: 29,
                        ..Default::default()
                    },
                    torque_limit,
                    ..config3(method)
                };
                let mut sampled = ArmController::new(cfg.clone(), three_joints()).unwrap();
                let mut committed = sampled.clone();
                assert!(matches!(committed.commit(), Err(Error::InconsistentState(_))));
                for n in 0..160 {
                    let (q, dq) = measured(&cfg.reference, n);
                    let before = committed.state().clone();
                    let (q2, dq2) = measured(&cfg.reference, n + 7);
                    committed.peek(&q2, &dq2, None).unwrap();
                    let peeked = committed.peek(&q, &dq, None).unwrap().clone();
                    assert_eq!(committed.state(), &before);
                    let want = sampled.sample(&q, &dq, None).unwrap().clone();
                    let tau_bits = |o: &ArmOutput| o.tau.iter().map(|t| t.to_bits()).collect::<Vec<_>>();
                    assert_eq!(tau_bits(&peeked), tau_bits(&want), "{method} {fractional:?} n = {n}");
                    assert_eq!(peeked, want, "{method} {fractional:?} n = {n}");
                    assert_eq!(committed.commit().unwrap(), &want);
                    assert_eq!(committed.state(), sampled.state(), "{method} {fractional:?} n = {n}");
                    assert!(committed.commit().is_err(), "committed once");
                }
                assert_eq!(committed.trial(), 4);
            }
        }
    }
}

/// Torque limits that `method`'s demands on the open-loop measurements of [`measured`] exceed at about
/// half the samples of each joint: the median of each joint's |demanded torque| over 150 samples
/// without a limit.
fn limits3(method: Method) -> Vec<f64> {
    let cfg = config3(method);
    let mut ctl = ArmController::new(cfg.clone(), three_joints()).unwrap();
    let mut demands = vec![Vec::new(); 3];
    for n in 0..150 {
        let (q, dq) = measured(&cfg.reference, n);
        let out = ctl.sample(&q, &dq, None).unwrap();
        for (i, d) in demands.iter_mut().enumerate() {
            d.push(out.tau_demanded[i].abs());
        }
    }
    demands
        .into_iter()
        .map(|mut d| {
            d.sort_by(f64::total_cmp);
            d[d.len() / 2]
        })
        .collect()
}

/// With torque limits every method's applied torque is its demanded one clamped at the limit, and the
/// anti-windup holds a joint exactly at the samples where the demand is past the limit and s drives it
/// further out: there the joint's RBF weights do not move and its learning records 0; elsewhere they
/// take the sample as without limits (the weights move by dt Γ s h, the learning records s).
#[test]
fn saturated_samples_hold_the_adaptation() {
    let mut saturated_back = 0;
    for method in Method::ALL {
        let limits = limits3(method);
        let cfg = ArmControllerConfig { torque_limit: limits.clone(), ..config3(method) };
        let mut ctl = ArmController::new(cfg.clone(), three_joints()).unwrap();
        let (mut held, mut saturated_free, mut free) = ([0usize; 3], [0usize; 3], [0usize; 3]);
        for n in 0..150 {
            let (q, dq) = measured(&cfg.reference, n);
            let before = ctl.state().clone();
            let row = ctl.sample_index();
            let out = ctl.sample(&q, &dq, None).unwrap().clone();
            let mut learning = ctl.state().learning.clone();
            for i in 0..3 {
                let (d, l, s) = (out.tau_demanded[i], limits[i], out.joints[i].s);
                assert_eq!(out.tau[i].to_bits(), d.clamp(-l, l).to_bits(), "{method} n = {n} joint {i}");
                let pushes_out = (d > l && s > 0.0) || (d < -l && s < 0.0);
                assert_eq!(out.joints[i].adaptation_held, pushes_out, "{method} n = {n} joint {i}");
                if pushes_out {
                    held[i] += 1;
                } else if d.abs() > l {
                    saturated_free[i] += 1;
                } else {
                    free[i] += 1;
                }
                // The last sample of a trial has already been learned from: its row is cleared.
                if row + 1 < 50 {
                    let recorded = learning.rows(row).1.unwrap()[i];
                    assert_eq!(
                        recorded.to_bits(),
                        if pushes_out { 0.0f64 } else { s }.to_bits(),
                        "{method} n = {n} joint {i}"
                    );
                }
                if let (Some(w0), Some(w1)) = (before.joints[i].rbf.as_ref(), ctl.state().joints[i].rbf.as_ref()) {
                    if row + 1 < 50 {
                        assert_eq!(
                            w0.weights() == w1.weights(),
                            pushes_out || s == 0.0,
                            "{method} n = {n} joint {i}: weights"
                        );
                    }
                }
            }
        }
        for i in 0..3 {
            assert!(
                held[i] > 0 && free[i] > 0,
                "{method} joint {i}: held {} free {} (the limit must bite at some samples only)",
                held[i],
                free[i]
            );
        }
        saturated_back += saturated_free.iter().sum::<usize>();
    }
    assert!(saturated_back > 0, "no saturated sample whose s drives the torque back");
}

/// Without a torque limit nothing is ever held; with limits, a commit of a kept output's surfaces and
/// demanded torques (the two-link controller's commit) decides the anti-windup as the sample does: the
/// same state, bit for bit, even after other inputs were peeked in between.
#[test]
fn no_limit_holds_nothing_and_kept_outputs_commit_as_samples() {
    let cfg = config3(Method::Rfismsc);
    let mut free = ArmController::new(cfg.clone(), three_joints()).unwrap();
    for n in 0..60 {
        let (q, dq) = measured(&cfg.reference, n);
        let out = free.sample(&q, &dq, None).unwrap();
        assert!(out.joints.iter().all(|j| !j.adaptation_held));
        assert_eq!(out.tau, out.tau_demanded);
    }
    let limited_cfg = ArmControllerConfig { torque_limit: limits3(Method::Rfismsc), ..cfg.clone() };
    let mut sampled = ArmController::new(limited_cfg.clone(), three_joints()).unwrap();
    let mut committed = sampled.clone();
    let mut held = 0;
    for n in 0..150 {
        let (q, dq) = measured(&cfg.reference, n);
        let out = committed.peek(&q, &dq, None).unwrap().clone();
        let (q2, dq2) = measured(&cfg.reference, n + 3);
        committed.peek(&q2, &dq2, None).unwrap();
        let pick = |f: fn(&JointOutput) -> f64| out.joints.iter().map(f).collect::<Vec<_>>();
        committed.commit_surfaces(&pick(|j| j.e), &pick(|j| j.de), &pick(|j| j.s), &out.tau_demanded).unwrap();
        let want = sampled.sample(&q, &dq, None).unwrap();
        held += want.joints.iter().filter(|j| j.adaptation_held).count();
        assert_eq!(committed.state(), sampled.state(), "n = {n}");
    }
    assert!(held > 0, "the limits held some adaptation");
}

/// Per-joint gains: a three-joint controller whose every per-joint list differs from joint to joint is,
/// bit for bit, three one-joint controllers each given its joint's values as the scalars (over three
/// trials, the learning and the networks included).
#[test]
fn per_joint_gains_are_each_joints_scalars() {
    let per_joint = JointGains {
        lambda: vec![0.5, 2.0, 0.1],
        k: vec![50.0, 20.0, 80.0],
        gamma: vec![0.5, 0.05, 0.002],
        adaptation_gain: vec![500.0, 60.0, 3.0],
        rbf_width: vec![10.0, 2.0, 0.5],
        rbf_centres: vec![vec![-1.0, 0.0, 1.0], vec![-0.2, 0.0, 0.3], vec![-3.0, 0.5, 2.0]],
        learning_gain: vec![10.0, 4.0, 1.5],
        boundary_layer: vec![0.0, 0.05, 0.3],
    };
    for method in Method::ALL {
        let cfg = ArmControllerConfig { per_joint: per_joint.clone(), rbf_centres: vec![0.0; 3], ..config3(method) };
        let mut all = ArmController::new(cfg.clone(), three_joints()).unwrap();
        let mut single: Vec<ArmController<Diagonal>> = (0..3)
            .map(|i| {
                let one = ArmControllerConfig {
                    c: vec![cfg.c[i]],
                    reference: ArmReference { kind: Reference::Sine, joints: vec![cfg.reference.joints[i]] },
                    lambda: per_joint.lambda[i],
                    k: per_joint.k[i],
                    gamma: per_joint.gamma[i],
                    adaptation_gain: per_joint.adaptation_gain[i],
                    rbf_width: per_joint.rbf_width[i],
                    rbf_centres: per_joint.rbf_centres[i].clone(),
                    learning_gain: per_joint.learning_gain[i],
                    boundary_layer: per_joint.boundary_layer[i],
                    per_joint: JointGains::default(),
                    ..cfg.clone()
                };
                ArmController::new(one, three_joints().joint(i)).unwrap()
            })
            .collect();
        for n in 0..150 {
            let (q, dq) = measured(&cfg.reference, n);
            let out = all.sample(&q, &dq, None).unwrap().clone();
            for i in 0..3 {
                let one = single[i].sample(&q[i..=i], &dq[i..=i], None).unwrap();
                assert_eq!(out.tau[i].to_bits(), one.tau[0].to_bits(), "{method} n = {n} joint {i}: tau");
                assert_eq!(out.joints[i], one.joints[0], "{method} n = {n} joint {i}");
            }
        }
        for (i, one) in single.iter().enumerate() {
            assert_eq!(all.rbf_weights(i), one.rbf_weights(0), "{method} joint {i}");
        }
        // The learned feed-forward of joint i is the one-joint controller's, row by row.
        let ff = all.learning().profile();
        for i in 0..3 {
            let mine: Vec<f64> = ff.chunks(3).map(|row| row[i]).collect();
            assert_eq!(mine, single[i].learning().profile(), "{method} joint {i}: learning");
        }
        // The state with per-joint learning gains saves and restores.
        let json = serde_json::to_string(all.state()).unwrap();
        let mut back = ArmController::new(cfg.clone(), three_joints()).unwrap();
        back.restore(serde_json::from_str(&json).unwrap()).unwrap();
        assert_eq!(back.state(), all.state());
    }
}

/// Per-joint lists whose entries are the same on every joint (as a sized configuration's are on an arm
/// whose joints all get the same gains) take the uniform copy of the sample, which reads the gains as
/// loop invariants, and give the bits of those values set as the scalars, over three trials (learning,
/// networks and torque limits included) for every method; even when they differ from the scalars they
/// replace. One differing entry takes the per-joint copy.
#[test]
fn equal_per_joint_gains_take_the_uniform_path() {
    let same = JointGains {
        lambda: vec![2.0; 3],
        k: vec![20.0; 3],
        gamma: vec![0.05; 3],
        adaptation_gain: vec![60.0; 3],
        rbf_width: vec![2.0; 3],
        rbf_centres: vec![vec![-0.2, 0.0, 0.3]; 3],
        learning_gain: vec![4.0; 3],
        boundary_layer: vec![0.05; 3],
    };
    for method in Method::ALL {
        for torque_limit in [Vec::new(), limits3(method)] {
            let listed = ArmControllerConfig {
                per_joint: same.clone(),
                rbf_centres: vec![0.0; 3],
                torque_limit: torque_limit.clone(),
                ..config3(method)
            };
            let scalars = ArmControllerConfig {
                lambda: 2.0,
                k: 20.0,
                gamma: 0.05,
                adaptation_gain: 60.0,
                rbf_width: 2.0,
                rbf_centres: vec![-0.2, 0.0, 0.3],
                learning_gain: 4.0,
                boundary_layer: 0.05,
                per_joint: JointGains::default(),
                ..listed.clone()
            };
            let mut a = ArmController::new(listed.clone(), three_joints()).unwrap();
            let mut b = ArmController::new(scalars, three_joints()).unwrap();
            assert!(a.has_uniform_gains() && b.has_uniform_gains(), "{method}");
            for n in 0..150 {
                let (q, dq) = measured(&listed.reference, n);
                let x = a.sample(&q, &dq, None).unwrap().clone();
                let y = b.sample(&q, &dq, None).unwrap();
                assert_eq!(
                    x.tau.iter().map(|t| t.to_bits()).collect::<Vec<_>>(),
                    y.tau.iter().map(|t| t.to_bits()).collect::<Vec<_>>(),
                    "{method} n = {n}"
                );
                assert_eq!(&x.joints, &y.joints, "{method} n = {n}");
            }
            assert_eq!(a.learning().profile(), b.learning().profile(), "{method}");
            let mut one_differs = listed.clone();
            one_differs.per_joint.k[2] = 21.0;
            assert!(!ArmController::new(one_differs, three_joints()).unwrap().has_uniform_gains(), "{method}");
        }
    }
}

/// The per-joint lists are checked by name: a list of another length than the arm's joints, an entry
/// out of its scalar's range, a joint's centres of another count than `rbf_centres`.
#[test]
fn per_joint_lists_are_checked_by_name() {
    let field = |p: JointGains| match ArmController::new(
        ArmControllerConfig { per_joint: p, ..config3(Method::Rfismsc) },
        three_joints(),
    ) {
        Err(Error::InvalidParameter { field, .. }) => field,
        other => panic!("expected InvalidParameter, got {:?}", other.map(|_| ())),
    };
    assert_eq!(field(JointGains { gamma: vec![0.5, 0.5], ..JointGains::default() }), "per_joint.gamma");
    assert_eq!(field(JointGains { gamma: vec![0.5, 0.5, -1.0], ..JointGains::default() }), "per_joint.gamma[2]");
    assert_eq!(field(JointGains { k: vec![1.0, f64::NAN, 1.0], ..JointGains::default() }), "per_joint.k[1]");
    assert_eq!(field(JointGains { rbf_width: vec![1.0, 0.0, 1.0], ..JointGains::default() }), "per_joint.rbf_width[1]");
    assert_eq!(field(JointGains { boundary_layer: vec![0.0; 4], ..JointGains::default() }), "per_joint.boundary_layer");
    assert_eq!(
        field(JointGains { rbf_centres: vec![vec![0.0; 7], vec![0.0; 6], vec![0.0; 7]], ..JointGains::default() }),
        "per_joint.rbf_centres[1]"
    );
    assert_eq!(
        field(JointGains {
            rbf_centres: vec![vec![0.0; 7], vec![0.0, f64::INFINITY, 0.0, 0.0, 0.0, 0.0, 0.0], vec![0.0; 7]],
            ..JointGains::default()
        }),
        "per_joint.rbf_centres[1][1]"
    );
    // A TOML file sets them in `[per_joint]` under the controller's table; unknown keys are refused.
    let cfg: ArmControllerConfig = toml::from_str("[per_joint]\ngamma = [0.5, 0.1, 0.01]\n").unwrap();
    assert_eq!(cfg.per_joint.gamma, [0.5, 0.1, 0.01]);
    assert!(toml::from_str::<ArmControllerConfig>("[per_joint]\ngama = [0.5]\n").is_err());
}
