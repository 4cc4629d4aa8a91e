//! Tests of the six controllers (SPEC §3): the first torque by hand, sign(0) = 0, every method against a
//! direct implementation of the SPEC table, trial boundaries and learning, serde, validation and the
//! finiteness guards.

#![allow(clippy::needless_range_loop)] // per-joint loops read clearer with indices

use super::*;
use crate::plant::Disturbance;
use crate::reference::Reference;

/// An open-loop measurement sequence near the sine reference, rough enough that s changes sign.
fn measurement(n: usize) -> TwoLinkMeasurement {
    let t = n as f64 * 1e-3;
    let r = Reference::Sine.at(t).unwrap();
    let wobble = |i: usize| 0.02 * (37.0 * t + i as f64).sin() + 0.004 * (((n * 7 + i * 3) % 11) as f64 - 5.0) / 5.0;
    TwoLinkMeasurement {
        q: [r.qd[0] + wobble(0), r.qd[1] + wobble(1)],
        dq: [r.dqd[0] + 0.3 * (4.0 * t).cos(), r.dqd[1] - 0.2 * (6.0 * t + 1.0).sin()],
    }
}

fn sign(x: f64) -> f64 {
    if x > 0.0 {
        1.0
    } else if x < 0.0 {
        -1.0
    } else {
        0.0
    }
}

/// A full-memory Grünwald–Letnikov operator written out from SPEC §3 (weights by the recursion).
struct Gl {
    alpha: f64,
    dt: f64,
    x: Vec<f64>,
    w: Vec<f64>,
}

impl Gl {
    fn new(alpha: f64, dt: f64) -> Self {
        Gl { alpha, dt, x: Vec::new(), w: vec![1.0] }
    }
    fn push(&mut self, v: f64) -> f64 {
        self.x.push(v);
        while self.w.len() < self.x.len() {
            let j = self.w.len() as f64;
            let prev = *self.w.last().unwrap();
            self.w.push(prev * (1.0 - (self.alpha + 1.0) / j));
        }
        let n = self.x.len() - 1;
        self.dt.powf(-self.alpha) * (0..=n).map(|j| self.w[j] * self.x[n - j]).sum::<f64>()
    }
}

/// Every method of the SPEC table, implemented directly and independently of the library: nominal
/// model ρ(M, C, G) written out, three separate D^(1-β) operators for FISMSC (the library uses one on
/// the sum), the RBF network from its formula. One trial, no learning (a_ff = 0).
struct Direct {
    method: Method,
    rho: f64,
    phi: f64,
    surface: [Gl; 2],
    d_de: [Gl; 2],
    d_sw: [Gl; 2],
    d_s: [Gl; 2],
    w: [[f64; 7]; 2],
    n: usize,
}

impl Direct {
    fn new(method: Method, phi: f64) -> Self {
        let (beta, dt) = (0.7, 1e-3);
        let pair = |a: f64| [Gl::new(a, dt), Gl::new(a, dt)];
        Direct {
            method,
            rho: 0.8,
            phi,
            surface: pair(beta - 1.0),
            d_de: pair(1.0 - beta),
            d_sw: pair(1.0 - beta),
            d_s: pair(1.0 - beta),
            w: [[0.0; 7]; 2],
            n: 0,
        }
    }

    /// Returns (τ, s, commanded acceleration a without q̈d).
    fn sample(&mut self, m: &TwoLinkMeasurement) -> ([f64; 2], [f64; 2], [f64; 2]) {
        let (c, lambda, k, gamma, big_gamma, dt) = (40.0, 0.5, 50.0, 0.5, 500.0, 1e-3);
        let t = self.n as f64 * dt;
        let (qd, dqd, ddqd) = (
            [(3.0 * t).sin(), (3.0 * t).cos()],
            [3.0 * (3.0 * t).cos(), -3.0 * (3.0 * t).sin()],
            [-9.0 * (3.0 * t).sin(), -9.0 * (3.0 * t).cos()],
        );
        let centres = [-1.5, -1.0, -0.5, 0.0, 0.5, 1.0, 1.5];
        let mut s = [0.0; 2];
        let mut a = [0.0; 2];
        let mut extra = [0.0; 2];
        for i in 0..2 {
            let e = qd[i] - m.q[i];
            let de = dqd[i] - m.dq[i];
            s[i] = match self.method {
                Method::Fismsc | Method::Rfismsc => c * e + self.surface[i].push(de),
                _ => c * e + de,
            };
            let sw = if self.phi > 0.0 { (s[i] / self.phi).clamp(-1.0, 1.0) } else { sign(s[i]) };
            a[i] = match self.method {
                Method::Ismc | Method::Rism => c * de + lambda * sw + k * s[i],
                Method::Fism | Method::Rfism => c * de + k * self.d_sw[i].push(sw),
                Method::Fismsc | Method::Rfismsc => {
                    c * self.d_de[i].push(de) + lambda * self.d_sw[i].push(sw) + k * self.d_s[i].push(s[i])
                }
            };
            if self.method.uses_rbf() {
                let h: Vec<f64> =
                    centres.iter().map(|cj| (-((e - cj).powi(2) + (de - cj).powi(2)) / (2.0 * 100.0)).exp()).collect();
                let f_hat: f64 = (0..7).map(|j| self.w[i][j] * h[j]).sum();
                for j in 0..7 {
                    self.w[i][j] += dt * big_gamma * h[j] * s[i];
                }
                extra[i] = f_hat + gamma * sw;
            }
        }
        let acc = [ddqd[0] + a[0], ddqd[1] + a[1]];
        let r = self.rho;
        let (nu, pa, pb, g1, g2, g) = (r * 13.33, r * 8.98, r * 8.75, r * 15.0, r * 8.75, 9.8);
        let (q, dq) = (m.q, m.dq);
        let (c2, s2) = (q[1].cos(), q[1].sin());
        let m11 = nu + pa + 2.0 * pb * c2;
        let m12 = pa + pb * c2;
        let cq = [-pb * s2 * dq[1] * dq[0] - pb * s2 * (dq[0] + dq[1]) * dq[1], pb * s2 * dq[0] * dq[0]];
        let gv = [g1 * g * q[0].cos() + g2 * g * (q[0] + q[1]).cos(), g2 * g * (q[0] + q[1]).cos()];
        let tau = [
            m11 * acc[0] + m12 * acc[1] + cq[0] + gv[0] + extra[0],
            m12 * acc[0] + pa * acc[1] + cq[1] + gv[1] + extra[1],
        ];
        self.n += 1;
        (tau, s, a)
    }
}

fn controller(method: Method) -> TwoLinkController {
    TwoLinkController::new(TwoLinkControllerConfig::for_method(method)).unwrap()
}

/// The default scenario (ρ = 0.8), first sample, q = [0, 1], q̇ = [3, 0]: e = ė = s = 0, so
/// a = q̈d(0) = [0, -9] and u = 0.8 (M(q) [0, -9] + C q̇ + G). By hand: M12 = 8.98 + 8.75 cos 1 =
/// 13.7076, C q̇ = [0, 9 · 8.75 sin 1] = [0, 66.2655], G = [147 + 85.75 cos 1, 85.75 cos 1] =
/// [193.3313, 46.3313]; u1 = 0.8 (-123.3685 + 193.3313) = 55.9697, u2 = 0.8 (-80.82 + 66.2655 + 46.3313)
/// = 25.4214 N·m. Tolerance 5e-5: the hand values are rounded to 4 decimals.
#[test]
fn first_torque_of_ismc_by_hand() {
    let mut ctl = controller(Method::Ismc);
    let out = ctl.sample(&TwoLinkMeasurement { q: [0.0, 1.0], dq: [3.0, 0.0] }, None).unwrap();
    assert!((out.tau[0] - 55.9697).abs() < 5e-5 && (out.tau[1] - 25.4214).abs() < 5e-5, "u(0) = {:?}", out.tau);
    assert_eq!((out.e, out.de, out.s), ([0.0; 2], [0.0; 2], [0.0; 2]));
    assert_eq!((out.trial, out.sample, out.a_ff, out.f_hat), (1, 0, [0.0; 2], [0.0; 2]));
    // With e = ė = s = 0 all six methods command the same torque at the first sample (the RBF output
    // is 0 with W = 0 and γ sign(0) = 0).
    for method in Method::ALL {
        let out2 = controller(method).sample(&TwoLinkMeasurement { q: [0.0, 1.0], dq: [3.0, 0.0] }, None).unwrap();
        assert_eq!(out2.tau, out.tau, "{method}");
    }
}

#[test]
fn switching_is_sign_with_sign_of_zero_zero() {
    assert_eq!(switching(0.0, 0.0), 0.0);
    assert_eq!(switching(-0.0, 0.0), 0.0);
    assert_eq!(switching(1e-300, 0.0), 1.0);
    assert_eq!(switching(-1e-300, 0.0), -1.0);
    assert_eq!(switching(42.0, 0.0), 1.0);
    assert_eq!(switching(-42.0, 0.0), -1.0);
    // Boundary layer φ: sat(s/φ).
    assert_eq!(switching(0.05, 0.1), 0.5);
    assert_eq!(switching(-0.05, 0.1), -0.5);
    assert_eq!(switching(0.3, 0.1), 1.0);
    assert_eq!(switching(-0.3, 0.1), -1.0);
    assert_eq!(switching(0.0, 0.1), 0.0);
}

/// One state with nonzero e, written out inline for ismc and rism (first sample, W = 0, so rism adds
/// only γ sign(s)): q = [0.1, 0.9], q̇ = [2.5, 0.3] at t = 0, where qd = [0, 1], q̇d = [3, 0], q̈d = [0, -9].
/// e = [-0.1, 0.1], ė = [0.5, -0.3], s = 40 e + ė = [-3.5, 3.7], a = q̈d + 40 ė + 0.5 sign(s) + 50 s.
/// Relative tolerance 1e-13: both sides evaluate the same sums in different orders.
#[test]
fn ismc_and_rism_at_one_state_by_formula() {
    let m = TwoLinkMeasurement { q: [0.1, 0.9], dq: [2.5, 0.3] };
    let s = [40.0 * -0.1 + 0.5, 40.0 * 0.1 - 0.3];
    let a = [0.0 + 40.0 * 0.5 - 0.5 + 50.0 * s[0], -9.0 + 40.0 * -0.3 + 0.5 + 50.0 * s[1]];
    let p = TwoLinkParameters::default().scaled(0.8).unwrap();
    let mass = p.mass_matrix(m.q).mul_vec(a);
    let bias = p.bias_force(m.q, m.dq);
    let u = [mass[0] + bias[0], mass[1] + bias[1]];
    let ismc = controller(Method::Ismc).sample(&m, None).unwrap();
    let rism = controller(Method::Rism).sample(&m, None).unwrap();
    for i in 0..2 {
        assert!((ismc.s[i] - s[i]).abs() < 1e-14);
        assert!((ismc.tau[i] - u[i]).abs() <= 1e-13 * u[i].abs(), "ismc {:?} vs {u:?}", ismc.tau);
        let robust = 0.5 * sign(s[i]);
        assert!((rism.tau[i] - (u[i] + robust)).abs() <= 1e-13 * u[i].abs(), "rism {:?} vs {u:?}", rism.tau);
    }
    assert!(ismc.tau[0] < -2000.0, "a large corrective torque: {:?}", ismc.tau);
}

/// Every method against the direct implementation over 400 samples of an open-loop measurement sequence
/// in which s changes sign (so sign, the fractional memories and the RBF weights all matter), with and
/// without a boundary layer. The commanded acceleration is recovered from τ as
/// a = M̂⁻¹(τ - Ĉq̇ - Ĝ - f̂ - γ sign s) - q̈d and compared too (relative 1e-9: the recovery subtracts
/// torques of ~1e4 N·m and inverts M̂). Measured max |Δτ| / max |τ|: 1.1e-16 (ismc), 1.9e-16 (rism),
/// 8.6e-16 (fism, rfism), 2.0e-15 (fismsc, rfismsc: three operators against one on the sum), with
/// max |τ| between 2.1e3 and 2.3e4 N·m; bound 1e-12, far below any term of the law (the smallest,
/// λ sign(s) through M̂, is ≈ 4 N·m, i.e. ≥ 2e-4 of max |τ|).
#[test]
fn every_method_matches_the_spec_table() {
    for phi in [0.0, 0.05] {
        for method in Method::ALL {
            let cfg = TwoLinkControllerConfig { boundary_layer: phi, ..TwoLinkControllerConfig::for_method(method) };
            let mut ctl = TwoLinkController::new(cfg).unwrap();
            let nominal = TwoLinkParameters::default().scaled(0.8).unwrap();
            let mut direct = Direct::new(method, phi);
            let mut sign_changes = 0;
            let mut last_sign = 0.0;
            let mut worst = 0.0f64;
            let mut scale = 0.0f64;
            for n in 0..400 {
                let m = measurement(n);
                let out = ctl.sample(&m, None).unwrap();
                let (tau, s, a) = direct.sample(&m);
                for i in 0..2 {
                    worst = worst.max((out.tau[i] - tau[i]).abs());
                    scale = scale.max(tau[i].abs());
                    assert!(
                        (out.s[i] - s[i]).abs() <= 1e-12 * s[i].abs().max(1.0),
                        "{method} n = {n}: s {:?} vs {s:?}",
                        out.s
                    );
                }
                // Recover a from the library's torque.
                let bias = nominal.bias_force(m.q, m.dq);
                let sw = [switching(out.s[0], phi), switching(out.s[1], phi)];
                let rbf =
                    if method.uses_rbf() { [out.f_hat[0] + 0.5 * sw[0], out.f_hat[1] + 0.5 * sw[1]] } else { [0.0; 2] };
                let rhs = [out.tau[0] - bias[0] - rbf[0], out.tau[1] - bias[1] - rbf[1]];
                let acc = nominal.mass_matrix(m.q).solve_spd(rhs).unwrap();
                for i in 0..2 {
                    let a_lib = acc[i] - out.reference.ddqd[i];
                    assert!(
                        (a_lib - a[i]).abs() <= 1e-9 * a[i].abs().max(1.0),
                        "{method} n = {n}: a {a_lib} vs {}",
                        a[i]
                    );
                }
                if sign(out.s[0]) != last_sign {
                    sign_changes += 1;
                    last_sign = sign(out.s[0]);
                }
            }
            let worst = worst / scale;
            eprintln!("{method} φ = {phi}: max |Δτ| / max |τ| = {worst:.2e} (max |τ| = {scale:.0}), {sign_changes} sign changes of s1");
            assert!(worst <= 1e-12, "{method} φ = {phi}: {worst:e}");
            assert!(sign_changes >= 3, "{method}: the sequence must exercise sign(s)");
        }
    }
}

/// After N = 5000 samples the controller is in trial 2 at sample 0, at global time 5 s; the learned
/// feed-forward equals L s_1(t_n) exactly (0 + 10 s is one rounding on both sides); the first output of
/// trial 2 carries a_ff = L s_1(0) and, with operators and weights restarted, the same surface as the
/// first sample of trial 1 for the same measurement. With `keep_weights` the RBF weights survive.
#[test]
fn trial_boundary_applies_the_learning_update() {
    for method in [Method::Ismc, Method::Rfismsc] {
        let mut ctl = controller(method);
        assert_eq!(ctl.samples_per_trial(), Some(5000));
        let mut s1 = Vec::new();
        let mut first = None;
        for n in 0..5000 {
            assert_eq!((ctl.trial(), ctl.sample_index()), (1, n));
            let out = ctl.sample(&measurement(n), None).unwrap();
            assert_eq!(out.a_ff, [0.0; 2]);
            first.get_or_insert(out);
            s1.push(out.s);
        }
        assert_eq!((ctl.trial(), ctl.sample_index()), (2, 0));
        assert_eq!(ctl.next_sample_time(), 5.0);
        for (n, (ff, s)) in ctl.learned_feedforward().chunks(2).zip(&s1).enumerate() {
            assert_eq!(ff, [10.0 * s[0], 10.0 * s[1]], "n = {n}");
        }
        if method.uses_rbf() {
            assert!(ctl.rbf_weights(0).unwrap().iter().all(|&w| w == 0.0));
        } else {
            assert!(ctl.rbf_weights(0).is_none());
        }
        let out = ctl.sample(&measurement(0), None).unwrap();
        let first = first.unwrap();
        assert_eq!((out.trial, out.sample), (2, 0));
        assert_eq!(out.a_ff, [10.0 * s1[0][0], 10.0 * s1[0][1]]);
        assert_eq!(out.s, first.s);
        assert_eq!(out.f_hat, first.f_hat);
        // The torque differs from trial 1's first one by M̂(q) a_ff.
        let m = measurement(0);
        let extra = TwoLinkParameters::default().scaled(0.8).unwrap().mass_matrix(m.q).mul_vec(out.a_ff);
        for i in 0..2 {
            assert!((out.tau[i] - first.tau[i] - extra[i]).abs() <= 1e-12 * out.tau[i].abs().max(1.0));
        }
        assert!(out.a_ff != [0.0; 2]);
    }

    let mut keep = TwoLinkController::new(TwoLinkControllerConfig {
        keep_weights: true,
        trial_length: 0.01,
        ..TwoLinkControllerConfig::for_method(Method::Rism)
    })
    .unwrap();
    for n in 0..10 {
        keep.sample(&measurement(n), None).unwrap();
    }
    assert_eq!(keep.trial(), 2);
    assert!(keep.rbf_weights(1).unwrap().iter().all(|&w| w != 0.0));

    // trial_length = 0: one endless trial, no learning.
    let mut endless =
        TwoLinkController::new(TwoLinkControllerConfig { trial_length: 0.0, ..TwoLinkControllerConfig::default() })
            .unwrap();
    for n in 0..6000 {
        let out = endless.sample(&measurement(n % 5000), None).unwrap();
        assert_eq!((out.trial, out.a_ff), (1, [0.0; 2]));
    }
    assert_eq!(endless.samples_per_trial(), None);
    assert!((endless.next_sample_time() - 6.0).abs() < 1e-12);
}

/// A controller serialised mid-run (TOML through serde) and restored continues bit-identically, across
/// a trial boundary, for every method.
#[test]
fn serde_round_trip_mid_run_is_bit_identical() {
    for method in Method::ALL {
        let cfg = TwoLinkControllerConfig { trial_length: 1.0, ..TwoLinkControllerConfig::for_method(method) };
        let mut ctl = TwoLinkController::new(cfg).unwrap();
        for n in 0..1234 {
            ctl.sample(&measurement(n), None).unwrap();
        }
        let text = toml::to_string(&ctl).unwrap();
        let mut back: TwoLinkController = toml::from_str(&text).unwrap();
        assert_eq!(back, ctl, "{method}");
        for n in 1234..2100 {
            let m = measurement(n % 1000);
            let (a, b) = (ctl.sample(&m, None).unwrap(), back.sample(&m, None).unwrap());
            assert_eq!(a.tau.map(f64::to_bits), b.tau.map(f64::to_bits), "{method} n = {n}");
            assert_eq!(a.s.map(f64::to_bits), b.s.map(f64::to_bits));
        }
        assert_eq!(back.trial(), 3);
        assert_eq!(back, ctl);
    }
}

/// The known-disturbance option adds F(t_n) to both torques and nothing else (at t = 3 s, F = 1000 N·m;
/// tolerance 1e-9 N·m for one rounding of a ~1e3 sum).
#[test]
fn disturbance_feedforward_adds_f() {
    let mut plain = controller(Method::Ismc);
    let mut with_f = TwoLinkController::new(TwoLinkControllerConfig {
        disturbance_feedforward: true,
        model_scale: 1.0,
        ..TwoLinkControllerConfig::default()
    })
    .unwrap();
    let mut exact =
        TwoLinkController::new(TwoLinkControllerConfig { model_scale: 1.0, ..TwoLinkControllerConfig::default() })
            .unwrap();
    for n in 0..3001 {
        let m = measurement(n);
        let (a, b) = (exact.sample(&m, None).unwrap(), with_f.sample(&m, None).unwrap());
        plain.sample(&m, None).unwrap();
        let f = Disturbance::default().at(n as f64 * 1e-3);
        for i in 0..2 {
            assert!((b.tau[i] - a.tau[i] - f).abs() <= 1e-9, "n = {n}");
        }
        if n == 3000 {
            assert_eq!(f, 1000.0);
        }
    }
}

fn invalid_field(r: Result<TwoLinkController>) -> String {
    match r {
        Err(Error::InvalidParameter { field, .. }) => field,
        other => panic!("expected InvalidParameter, got {other:?}"),
    }
}

#[test]
fn invalid_configs_are_rejected_naming_the_field() {
    let d = TwoLinkControllerConfig::default;
    let cases: Vec<(TwoLinkControllerConfig, &str)> = vec![
        (TwoLinkControllerConfig { beta: 1.2, ..d() }, "beta"),
        (TwoLinkControllerConfig { beta: 0.0, ..d() }, "beta"),
        (TwoLinkControllerConfig { beta: f64::NAN, ..d() }, "beta"),
        (TwoLinkControllerConfig { k: -1.0, ..d() }, "k"),
        (TwoLinkControllerConfig { sample_time: 0.0, ..d() }, "sample_time"),
        (TwoLinkControllerConfig { sample_time: f64::NAN, ..d() }, "sample_time"),
        (TwoLinkControllerConfig { lambda: f64::NAN, ..d() }, "lambda"),
        (TwoLinkControllerConfig { c: [40.0, f64::NAN], ..d() }, "c2"),
        (TwoLinkControllerConfig { c: [0.0, 40.0], ..d() }, "c1"),
        (TwoLinkControllerConfig { gamma: -0.5, ..d() }, "gamma"),
        (TwoLinkControllerConfig { adaptation_gain: f64::INFINITY, ..d() }, "adaptation_gain"),
        (TwoLinkControllerConfig { rbf_width: 0.0, ..d() }, "rbf_width"),
        (TwoLinkControllerConfig { rbf_centres: vec![], ..d() }, "rbf_centres"),
        (TwoLinkControllerConfig { rbf_centres: vec![0.0, f64::NAN], ..d() }, "rbf_centres[1]"),
        (TwoLinkControllerConfig { learning_gain: -10.0, ..d() }, "learning_gain"),
        (TwoLinkControllerConfig { trial_length: 1e-4, ..d() }, "trial_length"),
        (TwoLinkControllerConfig { trial_length: f64::NAN, ..d() }, "trial_length"),
        (TwoLinkControllerConfig { model_scale: 0.0, ..d() }, "model_scale"),
        // Issue 10: the nominal model overflows to infinity.
        (TwoLinkControllerConfig { model_scale: 1e308, ..d() }, "model_scale"),
        // Issue 10: sizes that would abort the host on allocation (5e9 and 1e15 samples per trial).
        (TwoLinkControllerConfig { sample_time: 1e-9, ..d() }, "trial_length"),
        (TwoLinkControllerConfig { trial_length: 1e12, ..d() }, "trial_length"),
        (
            TwoLinkControllerConfig {
                fractional: crate::fractional::FractionalConfig {
                    method: crate::fractional::FractionalMethod::ShortMemory,
                    memory_length: usize::MAX / 2,
                    ..Default::default()
                },
                ..d()
            },
            "fractional.memory_length",
        ),
        (TwoLinkControllerConfig { boundary_layer: -1.0, ..d() }, "boundary_layer"),
        (
            TwoLinkControllerConfig {
                method: Method::Fism,
                fractional: crate::fractional::FractionalConfig {
                    method: crate::fractional::FractionalMethod::ShortMemory,
                    memory_length: 0,
                    ..Default::default()
                },
                ..d()
            },
            "fractional.memory_length",
        ),
        (TwoLinkControllerConfig { arm: TwoLinkParameters { b: 20.0, ..TwoLinkParameters::default() }, ..d() }, "b"),
        (
            TwoLinkControllerConfig { disturbance: Disturbance { width: 0.0, ..Disturbance::default() }, ..d() },
            "disturbance.width",
        ),
    ];
    for (cfg, field) in cases {
        assert!(matches!(cfg.validate(), Err(Error::InvalidParameter { field: f, .. }) if f == field), "{cfg:?}");
        assert_eq!(invalid_field(TwoLinkController::new(cfg.clone())), field, "{cfg:?}");
    }
    assert!(TwoLinkControllerConfig::default().validate().is_ok());
    let msg = TwoLinkController::new(TwoLinkControllerConfig { beta: 1.2, ..d() }).unwrap_err().to_string();
    assert!(msg.contains("beta") && msg.contains("1.2"), "{msg}");
}

/// A NaN (or infinite) measurement is an error naming the quantity and the global sample time, and it
/// does not advance the controller. A missing or non-finite external reference is an error too.
#[test]
fn non_finite_inputs_are_errors() {
    let mut ctl =
        TwoLinkController::new(TwoLinkControllerConfig { trial_length: 0.01, ..TwoLinkControllerConfig::default() })
            .unwrap();
    for n in 0..13 {
        ctl.sample(&measurement(n), None).unwrap();
    }
    let before = ctl.clone();
    let bad = TwoLinkMeasurement { q: [0.0, 1.0], dq: [f64::NAN, 0.0] };
    match ctl.sample(&bad, None) {
        Err(Error::NonFinite { quantity, time, value }) => {
            assert_eq!(quantity, "measured dq1");
            assert!((time - 0.013).abs() < 1e-15, "{time}");
            assert!(value.is_nan());
        }
        other => panic!("expected NonFinite, got {other:?}"),
    }
    let inf = TwoLinkMeasurement { q: [0.0, f64::INFINITY], dq: [0.0, 0.0] };
    assert!(matches!(ctl.sample(&inf, None), Err(Error::NonFinite { quantity, .. }) if quantity == "measured q2"));
    assert_eq!(ctl, before);

    let mut ext = TwoLinkController::new(TwoLinkControllerConfig {
        reference: Reference::External,
        ..TwoLinkControllerConfig::default()
    })
    .unwrap();
    let m = TwoLinkMeasurement { q: [0.0, 1.0], dq: [3.0, 0.0] };
    assert!(matches!(ext.sample(&m, None), Err(Error::InvalidParameter { field, .. }) if field == "reference"));
    let bad_ref = ReferenceSample { ddqd: [f64::NAN, 0.0], ..ReferenceSample::default() };
    assert!(
        matches!(ext.sample(&m, Some(&bad_ref)), Err(Error::NonFinite { quantity, .. }) if quantity == "reference ddqd1")
    );
    // The external reference equal to the sine at t = 0 gives the same torque as the built-in one.
    let r0 = Reference::Sine.at(0.0).unwrap();
    let out = ext.sample(&m, Some(&r0)).unwrap();
    assert_eq!(out.tau, controller(Method::Ismc).sample(&m, None).unwrap().tau);
}

/// A saved state edited so that it contradicts its configuration is refused with
/// `Error::InconsistentState`, whatever was edited; an unedited one is accepted. (The nominal model is
/// not state: it is built from the configuration's arm and ρ.)
#[test]
fn inconsistent_saved_states_are_refused() {
    let mut c = TwoLinkController::new(TwoLinkControllerConfig::for_method(Method::Rfismsc)).unwrap();
    for _ in 0..10 {
        c.sample(&TwoLinkMeasurement { q: [0.0, 1.0], dq: [3.0, 0.0] }, None).unwrap();
    }
    let saved: toml::Table = toml::from_str(&toml::to_string(&c).unwrap()).unwrap();
    let back: TwoLinkController = toml::from_str(&toml::to_string(&saved).unwrap()).unwrap();
    assert_eq!(back, c);

    type Edit = fn(&mut toml::Table);
    let edits: [(&str, Edit, &str); 5] = [
        (
            "method without its operators",
            |t| {
                t["config"]["method"] = "fism".into();
            },
            "joint 1",
        ),
        (
            "sample past the trial",
            |t| {
                t["state"]["sample"] = 5000.into();
            },
            "sample 5000",
        ),
        (
            "trial 0",
            |t| {
                t["state"]["trial"] = 0.into();
            },
            "trial 0",
        ),
        (
            "beta without its weights",
            |t| {
                t["config"]["beta"] = 0.6.into();
            },
            "joint 1",
        ),
        (
            "trial length without its learning",
            |t| {
                t["config"]["trial_length"] = 2.0.into();
            },
            "trial length",
        ),
    ];
    for (what, edit, expected) in edits {
        let mut t = saved.clone();
        edit(&mut t);
        let err = toml::from_str::<TwoLinkController>(&toml::to_string(&t).unwrap()).unwrap_err().to_string();
        assert!(err.contains("inconsistent saved state") && err.contains(expected), "{what}: {err}");
    }
    // An invalid configuration inside a saved state is named like any invalid configuration.
    let mut t = saved.clone();
    t["config"]["beta"] = 1.5.into();
    let err = toml::from_str::<TwoLinkController>(&toml::to_string(&t).unwrap()).unwrap_err().to_string();
    assert!(err.contains("`beta`") && err.contains("1.5"), "{err}");
}

proptest::proptest! {
    #![proptest_config(proptest::prelude::ProptestConfig { cases: 24, failure_persistence: None, ..Default::default() })]

    /// Peek then commit is sample, bit for bit: for every method and discretisation (windows shorter
    /// than the trials, so they wrap), with and without a boundary layer, across full-memory blocks and
    /// trial boundaries (the learning update and the restart of the operators and networks). A peek
    /// changes nothing (peeking other inputs first included), and the committed controller equals the
    /// sampled one.
    #[test]
    fn peek_then_commit_is_sample(
        method in proptest::sample::select(Method::ALL.to_vec()),
        fractional in proptest::sample::select(crate::fractional::FractionalMethod::ALL.to_vec()),
        trial_samples in 20usize..150,
        phi in proptest::prop_oneof![proptest::strategy::Just(0.0), 0.01f64..0.1],
        keep_weights in proptest::bool::ANY,
        samples in 1usize..330,
    ) {
        let config = TwoLinkControllerConfig {
            trial_length: trial_samples as f64 * 1e-3,
            boundary_layer: phi,
            keep_weights,
            fractional: crate::fractional::FractionalConfig { method: fractional, memory_length: 37, ..Default::default() },
            ..TwoLinkControllerConfig::for_method(method)
        };
        let mut sampled = TwoLinkController::new(config).unwrap();
        let mut committed = sampled.clone();
        for n in 0..samples {
            let m = measurement(n);
            let before = committed.clone();
            let other = committed.peek(&measurement(n + 1), None).unwrap();
            let out = committed.peek(&m, None).unwrap();
            proptest::prop_assert_eq!(&committed, &before);
            let want = sampled.sample(&m, None).unwrap();
            proptest::prop_assert_eq!(bits(&out), bits(&want), "{} {:?} n = {}", method, fractional, n);
            proptest::prop_assert_eq!((other.trial, other.sample), (out.trial, out.sample));
            committed.commit(&out).unwrap();
            proptest::prop_assert_eq!(&committed, &sampled, "{} n = {}", method, n);
        }
    }
}

/// Every number of an output by its bits (so that -0.0 and NaN compare exactly).
fn bits(o: &TwoLinkOutput) -> Vec<u64> {
    let r = &o.reference;
    [o.tau, r.qd, r.dqd, r.ddqd, o.e, o.de, o.s, o.f_hat, o.a_ff]
        .iter()
        .flatten()
        .map(|v| v.to_bits())
        .chain([o.trial as u64, o.sample as u64])
        .collect()
}

/// A commit refuses the output of another sample; a peek that fails (a non-finite torque from absurd
/// but finite inputs) leaves the controller as it was.
#[test]
fn commit_refuses_another_samples_output_and_a_failed_peek_changes_nothing() {
    let mut c = controller(Method::Rfismsc);
    let first = c.peek(&measurement(0), None).unwrap();
    c.commit(&first).unwrap();
    let before = c.clone();
    assert!(matches!(c.commit(&first), Err(Error::InconsistentState(_))));
    assert_eq!(c, before);
    let absurd = TwoLinkMeasurement { q: [0.0, 1.7e308], dq: [1.7e308, -1.7e308] };
    assert!(c.peek(&absurd, None).is_err());
    assert_eq!(c, before);
}
