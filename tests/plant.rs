//! The reference plant (SPEC §1): structural invariants of M and C, energy conservation of the RK4
//! integrator, the finiteness guard and parameter validation.

use fosmc::error::Error;
use fosmc::linalg::Mat2;
use fosmc::plant::{rk4_step, ContinuousSystem, Disturbance, TwoLinkArm, TwoLinkParameters, TwoLinkState};
use proptest::prelude::*;

fn params() -> TwoLinkParameters {
    TwoLinkParameters::default()
}

/// Ṁ(q, q̇) analytically: only M's cos q2 terms depend on q, so Ṁ = ∂M/∂q2 · q̇2.
fn mass_matrix_rate(p: &TwoLinkParameters, q: [f64; 2], dq: [f64; 2]) -> Mat2 {
    let bs = p.b * q[1].sin() * dq[1];
    Mat2([[-2.0 * bs, -bs], [-bs, 0.0]])
}

/// Ṁ by a central difference of M along the motion, q ± h q̇.
fn mass_matrix_rate_fd(p: &TwoLinkParameters, q: [f64; 2], dq: [f64; 2], h: f64) -> Mat2 {
    let plus = p.mass_matrix([q[0] + h * dq[0], q[1] + h * dq[1]]).0;
    let minus = p.mass_matrix([q[0] - h * dq[0], q[1] - h * dq[1]]).0;
    Mat2(std::array::from_fn(|i| std::array::from_fn(|j| (plus[i][j] - minus[i][j]) / (2.0 * h))))
}

fn n_matrix(mdot: &Mat2, c: &Mat2) -> [[f64; 2]; 2] {
    std::array::from_fn(|i| std::array::from_fn(|j| mdot.0[i][j] - 2.0 * c.0[i][j]))
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 2000, failure_persistence: None, ..ProptestConfig::default() })]

    /// M(q) is symmetric (exactly: both off-diagonal entries are the same expression) and positive
    /// definite: M11 > 0, det M > 0 and xᵀ M x > 0 for a random x. The bound on xᵀMx is the smallest
    /// eigenvalue: λ_min ≥ det / trace, and det M ≥ aν - b² = 43.1 while trace ≤ ν + 2a + 2b = 48.8, so
    /// λ_min ≥ 0.88 (asserted > 0.85) and xᵀMx ≥ (det/trace) |x|² (with a 1e-9 relative margin for rounding).
    #[test]
    fn mass_matrix_is_symmetric_positive_definite(
        q1 in -20.0f64..20.0, q2 in -20.0f64..20.0, x0 in -1e3f64..1e3, x1 in -1e3f64..1e3,
    ) {
        let p = params();
        let m = p.mass_matrix([q1, q2]);
        prop_assert_eq!(m.0[0][1], m.0[1][0]);
        prop_assert!(m.0[0][0] > 0.0);
        let det = m.det();
        prop_assert!(det >= p.a * p.nu - p.b * p.b - 1e-9, "det M = {det}");
        let trace = m.0[0][0] + m.0[1][1];
        let lambda_min = det / trace;
        prop_assert!(lambda_min > 0.85);
        let mx = m.mul_vec([x0, x1]);
        let quad = x0 * mx[0] + x1 * mx[1];
        let norm2 = x0 * x0 + x1 * x1;
        prop_assert!(quad >= lambda_min * norm2 * (1.0 - 1e-9), "xᵀMx = {quad}, λ_min |x|² = {}", lambda_min * norm2);
    }

    /// Ṁ - 2C is skew-symmetric, with Ṁ analytic: N + Nᵀ = 0 (to 1e-12 of the entries' size, since
    /// N12 and -N21 are computed by different roundings) and xᵀ N x = 0 for a random x.
    #[test]
    fn mdot_minus_two_c_is_skew_symmetric(
        q1 in -20.0f64..20.0, q2 in -20.0f64..20.0,
        dq1 in -50.0f64..50.0, dq2 in -50.0f64..50.0,
        x0 in -10.0f64..10.0, x1 in -10.0f64..10.0,
    ) {
        let p = params();
        let (q, dq) = ([q1, q2], [dq1, dq2]);
        let c = p.coriolis_matrix(q, dq);
        let n = n_matrix(&mass_matrix_rate(&p, q, dq), &c);
        let size = p.b * (dq1.abs() + dq2.abs()) * 3.0 + 1.0;
        for i in 0..2 {
            for j in 0..2 {
                prop_assert!((n[i][j] + n[j][i]).abs() <= 1e-12 * size, "N = {n:?}");
            }
        }
        let quad = x0 * (n[0][0] * x0 + n[0][1] * x1) + x1 * (n[1][0] * x0 + n[1][1] * x1);
        prop_assert!(quad.abs() <= 1e-12 * size * 100.0, "xᵀNx = {quad}");
    }

    /// The same with Ṁ from a central difference of the library's own M along q̇ (h = 1e-6): the
    /// difference error is O(h²·|q̇|³·b) ≲ 1e-7 plus rounding ε|M|/h ≈ 1e-9·|q̇|, so 1e-6·(1 + |q̇|) is a
    /// bound that an error in C or M (of any coefficient's size) cannot meet.
    #[test]
    fn skew_symmetry_with_finite_difference_mdot(
        q1 in -6.0f64..6.0, q2 in -6.0f64..6.0, dq1 in -10.0f64..10.0, dq2 in -10.0f64..10.0,
    ) {
        let p = params();
        let (q, dq) = ([q1, q2], [dq1, dq2]);
        let fd = mass_matrix_rate_fd(&p, q, dq, 1e-6);
        let an = mass_matrix_rate(&p, q, dq);
        let tol = 1e-6 * (1.0 + dq1.abs() + dq2.abs());
        for i in 0..2 {
            for j in 0..2 {
                prop_assert!((fd.0[i][j] - an.0[i][j]).abs() <= tol, "FD Ṁ {fd:?} vs analytic {an:?}");
            }
        }
        let n = n_matrix(&fd, &p.coriolis_matrix(q, dq));
        for i in 0..2 {
            for j in 0..2 {
                prop_assert!((n[i][j] + n[j][i]).abs() <= 2.0 * tol, "N = {n:?}");
            }
        }
    }

    /// The ODE solves the equation of motion: M q̈ + C q̇ + G = τ (relative 1e-12).
    #[test]
    fn derivative_satisfies_equation_of_motion(
        q1 in -6.0f64..6.0, q2 in -6.0f64..6.0, dq1 in -10.0f64..10.0, dq2 in -10.0f64..10.0,
        t1 in -500.0f64..500.0, t2 in -500.0f64..500.0,
    ) {
        let p = params();
        let x = [q1, q2, dq1, dq2];
        let d = p.derivative(0.0, &x, &[t1, t2]);
        prop_assert_eq!(d[0], dq1);
        prop_assert_eq!(d[1], dq2);
        let m = p.mass_matrix([q1, q2]).mul_vec([d[2], d[3]]);
        let bias = p.bias_force([q1, q2], [dq1, dq2]);
        for (i, tau) in [t1, t2].into_iter().enumerate() {
            let lhs = m[i] + bias[i];
            prop_assert!((lhs - tau).abs() <= 1e-12 * (1.0 + tau.abs() + bias[i].abs() + m[i].abs()));
        }
    }

    /// `mass_and_bias` (one `sin_cos`, what the plant and the controllers use) is `mass_matrix` and
    /// `bias_force` bit for bit, over angles far beyond one turn.
    #[test]
    fn mass_and_bias_is_mass_matrix_and_bias_force_bit_for_bit(
        q1 in -1e3f64..1e3, q2 in -1e3f64..1e3, dq1 in -50.0f64..50.0, dq2 in -50.0f64..50.0,
    ) {
        let p = params();
        let (m, bias) = p.mass_and_bias([q1, q2], [dq1, dq2]);
        let bits = |v: [f64; 2]| v.map(f64::to_bits);
        prop_assert_eq!(m.0.map(bits), p.mass_matrix([q1, q2]).0.map(bits));
        prop_assert_eq!(bits(bias), bits(p.bias_force([q1, q2], [dq1, dq2])));
    }
}

/// The SPEC's formula for G and the energy at a hand-checked point, q = [0, 1], q̇ = [3, 0]:
/// M11 = ν + a + 2b cos 1, KE = ½ M11 · 9, PE = 8.75 g sin 1.
#[test]
fn energy_and_gravity_at_the_tracking_start() {
    let p = params();
    let c1 = 1f64.cos();
    let m11 = 13.33 + 8.98 + 2.0 * 8.75 * c1;
    let e = 0.5 * m11 * 9.0 + 8.75 * 9.8 * 1f64.sin();
    assert!((p.energy([0.0, 1.0], [3.0, 0.0]) - e).abs() < 1e-12 * e);
    let g = p.gravity([0.0, 1.0]);
    assert!((g[0] - (15.0 * 9.8 + 8.75 * 9.8 * c1)).abs() < 1e-12);
    assert!((g[1] - 8.75 * 9.8 * c1).abs() < 1e-12);
    // C q̇ at this state: [0, b sin 1 · 9].
    let cq = p.coriolis_matrix([0.0, 1.0], [3.0, 0.0]).mul_vec([3.0, 0.0]);
    assert_eq!(cq[0], 0.0);
    assert!((cq[1] - 9.0 * 8.75 * 1f64.sin()).abs() < 1e-12);
}

/// Free motion (u = 0, F = 0) from the tracking start for 5 s; returns max_t |E(t) - E(0)| / |E(0)|.
fn relative_energy_drift(dt: f64) -> f64 {
    let mut arm = TwoLinkArm::new(params(), Disturbance::none(), TwoLinkState::tracking_start(), dt).unwrap();
    let p = *arm.parameters();
    let x0 = arm.state();
    let e0 = p.energy(x0.q, x0.dq);
    let steps = (5.0 / dt).round() as usize;
    let mut worst = 0.0f64;
    for _ in 0..steps {
        let x = arm.step([0.0, 0.0]).unwrap();
        worst = worst.max((p.energy(x.q, x.dq) - e0).abs() / e0.abs());
    }
    worst
}

/// Energy is conserved up to RK4's error. Measured (max over the 5 s of |E - E0|/|E0|):
/// 1.288e-8 at dt = 1 ms and 1.996e-7 at dt = 2 ms, an observed order log2(ratio) = 3.953.
/// Bounds: the 1 ms drift within [0.5e-8, 3e-8] (the SPEC's ≈ 1.3e-8) and the order within [3.6, 4.4]
/// (a second-order integrator would give 2, a bug in one RK4 stage typically ≤ 3).
#[test]
fn energy_drift_is_small_and_shrinks_as_dt_to_the_fourth() {
    let d1 = relative_energy_drift(1e-3);
    let d2 = relative_energy_drift(2e-3);
    let order = (d2 / d1).log2();
    eprintln!("energy drift: dt=1ms {d1:.3e}, dt=2ms {d2:.3e}, order {order:.3}");
    assert!((0.5e-8..3e-8).contains(&d1), "drift at 1 ms = {d1:e}");
    assert!((3.6..4.4).contains(&order), "observed order {order}");
}

/// Our RK4 on ẋ = A x (harmonic oscillator, ω = 2) against the exact rotation: RK4's one-step map is
/// the 4th-order Taylor polynomial of e^{A dt}, so after 1000 steps of 1e-2 the phase error is
/// ≈ t ω⁵ dt⁴/120 = 2.7e-8 rad, times |x| ≤ 2 (measured 3.3e-8) — bound 6e-8; and the order between
/// dt and dt/2 is 4 ± 0.2.
#[test]
fn rk4_step_on_a_harmonic_oscillator() {
    struct Osc;
    impl ContinuousSystem<2, 1> for Osc {
        fn derivative(&self, _t: f64, x: &[f64; 2], u: &[f64; 1]) -> [f64; 2] {
            [x[1], -4.0 * x[0] + u[0]]
        }
    }
    let run = |dt: f64| {
        let mut x = [1.0, 0.0];
        let steps = (10.0 / dt).round() as usize;
        for n in 0..steps {
            x = rk4_step(&Osc, n as f64 * dt, &x, &[0.0], dt);
        }
        let exact = [(20.0f64).cos(), -2.0 * (20.0f64).sin()];
        ((x[0] - exact[0]).powi(2) + (x[1] - exact[1]).powi(2)).sqrt()
    };
    let (e1, e2) = (run(1e-2), run(5e-3));
    assert!(e1 < 6e-8, "error {e1:e}");
    let order = (e1 / e2).log2();
    assert!((3.8..4.2).contains(&order), "order {order}");
    // A held constant input: ẍ = -4x + 4 from rest at 0 is x = 1 - cos 2t.
    let mut x = [0.0, 0.0];
    for n in 0..1000 {
        x = rk4_step(&Osc, n as f64 * 1e-3, &x, &[4.0], 1e-3);
    }
    assert!((x[0] - (1.0 - 2f64.cos())).abs() < 1e-12);
}

/// Zero-order hold of the disturbance: one step from t = 3 s (the pulse's peak, F = 1000) equals an RK4
/// step with the net force u - F held, bit for bit; and `time()` counts samples.
#[test]
fn disturbance_is_held_over_the_step() {
    let p = params();
    let d = Disturbance::default();
    assert_eq!(d.at(3.0), 1000.0);
    assert!((d.at(3.1) - 1000.0 * (-0.5f64).exp()).abs() < 1e-9);
    assert_eq!(Disturbance::none().at(3.0), 0.0);
    let mut arm = TwoLinkArm::new(p, d, TwoLinkState::tracking_start(), 1e-3).unwrap();
    for _ in 0..3000 {
        arm.step([0.0, 0.0]).unwrap();
    }
    assert_eq!(arm.time(), 3.0);
    let x = arm.state().to_array();
    let u = [100.0, -50.0];
    let expected = rk4_step(&p, 3.0, &x, &[u[0] - 1000.0, u[1] - 1000.0], 1e-3);
    assert_eq!(arm.step(u).unwrap().to_array(), expected);
    arm.reset();
    assert_eq!(arm.time(), 0.0);
    assert_eq!(arm.state(), TwoLinkState::tracking_start());
}

fn non_finite(err: Error) -> (String, f64) {
    match err {
        Error::NonFinite { quantity, time, .. } => (quantity, time),
        other => panic!("expected NonFinite, got {other:?}"),
    }
}

/// A NaN or infinite torque is refused with the quantity and the sample time named, and the state is
/// left untouched; a torque so large that the state overflows names a state entry at t + dt.
#[test]
fn non_finite_torque_is_an_error_naming_tau_and_time() {
    let mut arm = TwoLinkArm::paper_default();
    for _ in 0..7 {
        arm.step([10.0, 5.0]).unwrap();
    }
    let before = arm.state();
    let (quantity, time) = non_finite(arm.step([0.0, f64::NAN]).unwrap_err());
    assert_eq!(quantity, "tau2");
    assert!((time - 0.007).abs() < 1e-15, "time {time}");
    let (quantity, _) = non_finite(arm.step([f64::NEG_INFINITY, 0.0]).unwrap_err());
    assert_eq!(quantity, "tau1");
    assert_eq!(arm.state(), before);
    assert!((arm.time() - 0.007).abs() < 1e-15);

    let err = arm.step([1e308, -1e308]).unwrap_err();
    let (quantity, time) = non_finite(err.clone());
    assert!(["q1", "q2", "dq1", "dq2"].contains(&quantity.as_str()), "{quantity}");
    assert!((time - 0.008).abs() < 1e-15, "time {time}");
    assert!(err.to_string().contains(&quantity), "{err}");
    assert_eq!(arm.state(), before);
}

fn invalid_field(err: Error) -> String {
    match err {
        Error::InvalidParameter { field, .. } => field,
        other => panic!("expected InvalidParameter, got {other:?}"),
    }
}

#[test]
fn invalid_parameters_are_rejected_with_the_field_named() {
    let d = TwoLinkParameters::default();
    let cases: [(TwoLinkParameters, &str); 9] = [
        (TwoLinkParameters { nu: -1.0, ..d }, "nu"),
        (TwoLinkParameters { nu: f64::NAN, ..d }, "nu"),
        (TwoLinkParameters { a: 0.0, ..d }, "a"),
        (TwoLinkParameters { b: -1.0, ..d }, "b"),
        // b² ≥ a ν makes M singular at q2 = 0.
        (TwoLinkParameters { b: 11.0, ..d }, "b"),
        (TwoLinkParameters { g1: f64::INFINITY, ..d }, "g1"),
        (TwoLinkParameters { g2: f64::NAN, ..d }, "g2"),
        (TwoLinkParameters { g: f64::NAN, ..d }, "g"),
        (TwoLinkParameters { a: f64::NAN, ..d }, "a"),
    ];
    for (p, field) in cases {
        assert_eq!(invalid_field(p.validate().unwrap_err()), field, "{p:?}");
        assert_eq!(
            invalid_field(TwoLinkArm::new(p, Disturbance::default(), TwoLinkState::rest(), 1e-3).unwrap_err()),
            field
        );
    }
    assert!(TwoLinkParameters::new(13.33, 8.98, 8.75, 15.0, 8.75, 9.8).is_ok());
    assert_eq!(invalid_field(TwoLinkParameters::new(13.33, 8.98, 8.75, 15.0, 8.75, f64::NAN).unwrap_err()), "g");
    assert_eq!(invalid_field(d.scaled(0.0).unwrap_err()), "model_scale");
    assert_eq!(invalid_field(d.scaled(f64::NAN).unwrap_err()), "model_scale");
    // ρ scales every coefficient but g.
    let s = d.scaled(0.8).unwrap();
    assert_eq!((s.nu, s.a, s.b, s.g1, s.g2, s.g), (0.8 * 13.33, 0.8 * 8.98, 0.8 * 8.75, 12.0, 0.8 * 8.75, 9.8));

    let dist = Disturbance::default();
    let arm = |dist: Disturbance, init: TwoLinkState, dt: f64| TwoLinkArm::new(d, dist, init, dt).unwrap_err();
    let start = TwoLinkState::tracking_start();
    assert_eq!(invalid_field(arm(Disturbance { width: 0.0, ..dist }, start, 1e-3)), "disturbance.width");
    assert_eq!(invalid_field(arm(Disturbance { amplitude: f64::NAN, ..dist }, start, 1e-3)), "disturbance.amplitude");
    assert_eq!(invalid_field(arm(Disturbance { centre: f64::INFINITY, ..dist }, start, 1e-3)), "disturbance.centre");
    assert_eq!(invalid_field(arm(dist, start, 0.0)), "dt");
    assert_eq!(invalid_field(arm(dist, start, -1e-3)), "dt");
    assert_eq!(invalid_field(arm(dist, start, f64::NAN)), "dt");
    assert_eq!(invalid_field(arm(dist, TwoLinkState { q: [0.0, f64::NAN], dq: [0.0; 2] }, 1e-3)), "initial_state.q2");
    let mut ok = TwoLinkArm::paper_default();
    let err = ok.set_state(TwoLinkState { q: [0.0; 2], dq: [0.0, f64::INFINITY] }).unwrap_err();
    assert_eq!(invalid_field(err), "state.dq2");
    assert_eq!(ok.state(), start);
}
