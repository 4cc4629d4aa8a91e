//! Tests of the fractional operators (SPEC §3): closed forms and convergence, the inverse pair
//! D^α D^-α = 1, online = offline, the memory variants, Oustaloup's accuracy, reset and serde.

#![allow(clippy::excessive_precision)] // the Lanczos coefficients and Γ(1/4) as published

use super::*;
use proptest::prelude::*;

/// Γ(x) by Lanczos (g = 7, 9 coefficients; relative error ≈ 1e-15 for x > 0), with the reflection
/// formula below 1/2. A test-local implementation so the closed forms do not depend on the library.
fn gamma(x: f64) -> f64 {
    const G: f64 = 7.0;
    const C: [f64; 9] = [
        0.999_999_999_999_809_93,
        676.520_368_121_885_1,
        -1_259.139_216_722_402_8,
        771.323_428_777_653_13,
        -176.615_029_162_140_59,
        12.507_343_278_686_905,
        -0.138_571_095_265_720_12,
        9.984_369_578_019_571_6e-6,
        1.505_632_735_149_311_6e-7,
    ];
    if x < 0.5 {
        std::f64::consts::PI / ((std::f64::consts::PI * x).sin() * gamma(1.0 - x))
    } else {
        let x = x - 1.0;
        let mut a = C[0];
        let t = x + G + 0.5;
        for (i, c) in C.iter().enumerate().skip(1) {
            a += c / (x + i as f64);
        }
        (2.0 * std::f64::consts::PI).sqrt() * t.powf(x + 0.5) * (-t).exp() * a
    }
}

fn gl(order: f64, dt: f64) -> FractionalDerivative {
    FractionalDerivative::new(order, dt, &FractionalConfig::default()).unwrap()
}

fn with_method(order: f64, dt: f64, method: FractionalMethod) -> FractionalDerivative {
    FractionalDerivative::new(order, dt, &FractionalConfig { method, ..FractionalConfig::default() }).unwrap()
}

fn run(op: &mut FractionalDerivative, x: &[f64]) -> Vec<f64> {
    x.iter().map(|&v| op.push(v)).collect()
}

/// `dt^-α Σ_j |w_j x_(n-j)|` at the last sample of `x`: the scale the rounding of a sum is measured in.
fn sum_of_abs_terms(alpha: f64, dt: f64, x: &[f64]) -> f64 {
    let w = grunwald_letnikov_weights(alpha, x.len());
    let n = x.len() - 1;
    dt.powf(-alpha) * (0..=n).map(|j| (w[j] * x[n - j]).abs()).sum::<f64>()
}

/// A deterministic, non-smooth test signal (a hash-like sequence in [-1, 1] plus a slow sine).
fn rough_signal(n: usize) -> Vec<f64> {
    (0..n)
        .map(|j| {
            let h = ((j as u64).wrapping_mul(0x9E37_79B9_7F4A_7C15) >> 11) as f64 / (1u64 << 53) as f64;
            2.0 * h - 1.0 + (0.01 * j as f64).sin()
        })
        .collect()
}

#[test]
fn lanczos_gamma_is_accurate() {
    let sqrt_pi = std::f64::consts::PI.sqrt();
    for (x, exact) in [
        (0.5, sqrt_pi),
        (1.0, 1.0),
        (1.5, 0.5 * sqrt_pi),
        (2.5, 0.75 * sqrt_pi),
        (5.0, 24.0),
        (0.25, 3.625_609_908_221_908_3),
    ] {
        assert!((gamma(x) - exact).abs() <= 1e-14 * exact, "Γ({x}) = {} vs {exact}", gamma(x));
    }
}

/// w_j = (-1)^j binom(α, j): integer orders give finite differences and sums exactly; fractional ones
/// match Γ(j - α) / (Γ(-α) Γ(j + 1)) (relative 1e-13: Lanczos ≈ 1e-15 and the recursion's rounding).
#[test]
fn weights_follow_the_binomial_series() {
    assert_eq!(grunwald_letnikov_weights(1.0, 5), vec![1.0, -1.0, 0.0, 0.0, 0.0]);
    assert_eq!(grunwald_letnikov_weights(2.0, 5), vec![1.0, -2.0, 1.0, 0.0, 0.0]);
    assert_eq!(grunwald_letnikov_weights(-1.0, 5), vec![1.0; 5]);
    assert_eq!(grunwald_letnikov_weights(0.0, 4), vec![1.0, 0.0, 0.0, 0.0]);
    assert!(grunwald_letnikov_weights(0.3, 0).is_empty());
    for alpha in [0.3, -0.3, 0.5, -0.5, 0.7] {
        let w = grunwald_letnikov_weights(alpha, 60);
        for (j, wj) in w.iter().enumerate() {
            let exact = gamma(j as f64 - alpha) / (gamma(-alpha) * gamma(j as f64 + 1.0));
            assert!((wj - exact).abs() <= 1e-13 * exact.abs(), "α = {alpha}, w_{j} = {wj} vs {exact}");
        }
    }
}

/// D^1 is the backward difference and D^-1 the rectangle sum (both exact in binary at dt = 1/8).
#[test]
fn integer_orders_are_differences_and_sums() {
    let dt = 0.125;
    let x = [3.0, 5.0, 4.0, -2.0, 7.5];
    let d1 = run(&mut gl(1.0, dt), &x);
    assert_eq!(d1, vec![24.0, 16.0, -8.0, -48.0, 76.0]);
    let i1 = run(&mut gl(-1.0, dt), &x);
    assert_eq!(i1, vec![0.375, 1.0, 1.5, 1.25, 2.1875]);
}

/// |GL(f) - exact| at t = 1 with step h. (The maximum over the grid is at t = h, where the exact value
/// behaves like t^(p-α) and the error is O(h^(p-α)); first order is a statement away from 0.)
fn closed_form_error(alpha: f64, h: f64, power: i32) -> f64 {
    let n = (1.0 / h).round() as usize;
    let mut op = gl(alpha, h);
    let mut last = 0.0;
    for j in 0..=n {
        last = op.push((j as f64 * h).powi(power));
    }
    let exact = gamma(power as f64 + 1.0) / gamma(power as f64 + 1.0 - alpha);
    (last - exact).abs()
}

/// D^α t = t^(1-α)/Γ(2-α) and D^α t² = 2 t^(2-α)/Γ(3-α) (Riemann–Liouville, which GL with zero pre-history
/// approximates to first order). Measured error at t = 1 with h = 1/800 (t, then t²):
/// α=0.3: 1.44e-4, 4.13e-4; α=-0.3: 2.09e-4, 3.21e-4; α=0.5: 1.76e-4, 7.05e-4; α=-0.5: 3.53e-4, 4.70e-4;
/// α=0.7: 1.46e-4, 9.75e-4; the error ratio between h and h/2 is 2.000 ± 0.002 for h = 1/100 .. 1/800.
/// Bounds: ratio in [1.95, 2.05] for every halving (an O(h²) or O(h^(1-α)) scheme falls outside), and
/// the finest error below 2e-3.
#[test]
fn grunwald_letnikov_matches_closed_forms_to_first_order() {
    for alpha in [0.3, -0.3, 0.5, -0.5, 0.7] {
        for power in [1, 2] {
            let errs: Vec<f64> =
                [100.0, 200.0, 400.0, 800.0].iter().map(|n| closed_form_error(alpha, 1.0 / n, power)).collect();
            let ratios: Vec<f64> = errs.windows(2).map(|w| w[0] / w[1]).collect();
            eprintln!(
                "α = {alpha:5}, t^{power}: errors {:?}, ratios {:?}",
                errs.iter().map(|e| format!("{e:.2e}")).collect::<Vec<_>>(),
                ratios.iter().map(|r| format!("{r:.4}")).collect::<Vec<_>>()
            );
            for r in &ratios {
                assert!((1.95..2.05).contains(r), "α = {alpha}, t^{power}: ratios {ratios:?}");
            }
            assert!(errs[3] < 2e-3, "α = {alpha}, t^{power}: error {:e}", errs[3]);
        }
    }
}

/// D^α of a constant c is c t^-α / Γ(1-α) (Riemann–Liouville); GL converges to first order away
/// from t = 0 (at t = 0 the exact value is singular). Compared at t = 1 with h = 1e-3: relative error
/// measured 1.05e-4 (α = 0.3 and 0.7), 3.75e-4 (α = -0.5); bound 1e-3.
#[test]
fn grunwald_letnikov_of_a_constant() {
    for alpha in [0.3, 0.7, -0.5] {
        let h = 1e-3;
        let mut op = gl(alpha, h);
        let mut last = 0.0;
        for _ in 0..=1000 {
            last = op.push(2.0);
        }
        let exact = 2.0 / gamma(1.0 - alpha);
        let rel = (last - exact).abs() / exact;
        eprintln!("α = {alpha}: D^α 2 at t=1: {last} vs {exact} (rel {rel:.2e})");
        assert!(rel < 1e-3, "α = {alpha}: {last} vs {exact}");
    }
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 200, failure_persistence: None, ..ProptestConfig::default() })]

    /// The generating functions (1 - z)^α (1 - z)^-α = 1, so the GL weights of α and -α are inverse
    /// convolution series and dt^α dt^-α = 1: D^α D^-α f = f at full memory, to rounding (bound 1e-12
    /// relative to max|f|; the 5000-sample test below reports the actual error).
    #[test]
    fn derivative_inverts_the_integral(
        alpha in 0.05f64..0.95,
        dt in 1e-4f64..1e-1,
        x in proptest::collection::vec(-10.0f64..10.0, 1..400),
    ) {
        let mut int = gl(-alpha, dt);
        let mut der = gl(alpha, dt);
        let scale = x.iter().fold(1e-300f64, |m, v| m.max(v.abs()));
        for (n, &v) in x.iter().enumerate() {
            let back = der.push(int.push(v));
            prop_assert!((back - v).abs() <= 1e-12 * scale, "n = {}: {} vs {}", n, back, v);
        }
        // The weights themselves: Σ_k w_k(α) w_(j-k)(-α) = δ_j.
        let wa = grunwald_letnikov_weights(alpha, 50);
        let wb = grunwald_letnikov_weights(-alpha, 50);
        for j in 0..50 {
            let conv: f64 = (0..=j).map(|k| wa[k] * wb[j - k]).sum();
            let delta = if j == 0 { 1.0 } else { 0.0 };
            prop_assert!((conv - delta).abs() <= 1e-14, "j = {}: {}", j, conv);
        }
    }

    /// Short memory with a window at least as long as the history is full memory, for any signal: to
    /// rounding, since full memory sums in blocks and the window sample by sample (bound 1e-13 of the sum
    /// of |terms|; the first block, 64 samples, is summed alike and is bit-identical).
    #[test]
    fn short_memory_with_a_long_window_is_full_memory(
        alpha in -0.95f64..0.95,
        extra in 0usize..50,
        x in proptest::collection::vec(-10.0f64..10.0, 1..300),
    ) {
        let cfg = FractionalConfig { method: FractionalMethod::ShortMemory, memory_length: x.len() + extra, ..FractionalConfig::default() };
        let mut short = FractionalDerivative::new(alpha, 1e-3, &cfg).unwrap();
        let mut full = gl(alpha, 1e-3);
        for (n, &v) in x.iter().enumerate() {
            let (a, b) = (short.push(v), full.push(v));
            if n < 64 {
                prop_assert_eq!(a.to_bits(), b.to_bits());
            }
            let abs = sum_of_abs_terms(alpha, 1e-3, &x[..=n]);
            prop_assert!((a - b).abs() <= 1e-13 * abs, "n = {}: {} vs {}", n, a, b);
        }
    }
}

/// The same at the scale the controllers run (5000 samples, a 5000-sample window: measured below) and the worst-case
/// D^α D^-α error over the whole trial (max|f| ≈ 2): measured 3.3e-15 (α = 0.3), 2.0e-14 (0.5),
/// 1.5e-13 (0.7) with the blocked sums (2.2e-14, 4.2e-14, 1.4e-13 per-sample); bound 1e-12. The window
/// differs from full memory by 2.1e-15 of Σ|w x| (bound 1e-13).
#[test]
fn inverse_pair_and_long_window_over_a_whole_trial() {
    let x = rough_signal(5000);
    for alpha in [0.3, 0.5, 0.7] {
        let (mut int, mut der) = (gl(-alpha, 1e-3), gl(alpha, 1e-3));
        let worst = x.iter().map(|&v| (der.push(int.push(v)) - v).abs()).fold(0.0, f64::max);
        eprintln!("α = {alpha}: max |D^α D^-α f - f| = {worst:.2e}");
        assert!(worst <= 1e-12, "α = {alpha}: {worst:e}");
    }
    let cfg =
        FractionalConfig { method: FractionalMethod::ShortMemory, memory_length: 5000, ..FractionalConfig::default() };
    let mut short = FractionalDerivative::new(0.3, 1e-3, &cfg).unwrap();
    let mut full = gl(0.3, 1e-3);
    let w = grunwald_letnikov_weights(0.3, x.len());
    let mut worst = 0.0f64;
    for (n, &v) in x.iter().enumerate() {
        let (a, b) = (short.push(v), full.push(v));
        // Relative to Σ|w_j x_(n-j)| (the scale dt^-α cancels); bound 1e-13, as in the property above.
        let abs: f64 = (0..=n).map(|j| (w[j] * x[n - j]).abs()).sum::<f64>() * 1e-3f64.powf(-0.3);
        worst = worst.max((a - b).abs() / abs);
    }
    eprintln!("window 5000 vs full memory over 5000 samples: {worst:.2e} of Σ|w x|");
    assert!(worst <= 1e-13, "{worst:e}");
    assert_eq!(short.memory(), 5000);
}

/// Short memory with a window shorter than the history is the truncated sum dt^-α Σ_(j<L) w_j x_(n-j),
/// computed here directly (relative 1e-12 of the sum of |terms|, for different summation orders), and
/// it remembers exactly min(n, L) samples while trimming its buffer.
#[test]
fn short_memory_is_the_truncated_sum() {
    let (alpha, dt, l) = (0.3, 1e-3, 100);
    let cfg =
        FractionalConfig { method: FractionalMethod::ShortMemory, memory_length: l, ..FractionalConfig::default() };
    let mut op = FractionalDerivative::new(alpha, dt, &cfg).unwrap();
    let x = rough_signal(1000);
    let w = grunwald_letnikov_weights(alpha, l);
    let scale = dt.powf(-alpha);
    for n in 0..x.len() {
        let got = op.push(x[n]);
        let terms = (0..l.min(n + 1)).map(|j| scale * w[j] * x[n - j]);
        let (sum, abs) = terms.fold((0.0, 0.0), |(s, a), t| (s + t, a + t.abs()));
        assert!((got - sum).abs() <= 1e-12 * abs, "n = {n}: {got} vs {sum}");
        assert_eq!(op.memory(), (n + 1).min(l));
    }
}

/// The online operator equals the offline linear convolution `grunwald_letnikov_offline`: measured
/// max |online - offline| / max |offline| = 0.8e-14..1.5e-14 over 5000 samples for the six orders; the
/// bound is 1e-12 (the two sum in different orders, so they are not bit-identical).
#[test]
fn online_equals_offline_convolution() {
    let x = rough_signal(5000);
    for alpha in [0.3, -0.3, 0.5, -0.5, 0.7, 1.3] {
        let off = grunwald_letnikov_offline(alpha, 1e-3, &x);
        let on = run(&mut gl(alpha, 1e-3), &x);
        let scale = off.iter().fold(0.0f64, |m, v| m.max(v.abs()));
        let worst = on.iter().zip(&off).map(|(a, b)| (a - b).abs()).fold(0.0, f64::max) / scale;
        eprintln!("α = {alpha}: online vs offline, relative {worst:.2e}");
        assert!(worst <= 1e-12, "α = {alpha}: {worst:e}");
    }
}

/// Caputo (α > 0) acts on x - x(0): a constant gives exactly 0, a signal with x(0) = 0 gives GL bit for
/// bit, and x + c gives the GL of x - x(0). For α < 0 Caputo is the RL integral, i.e. GL.
#[test]
fn caputo_kills_constants_and_equals_gl_from_zero() {
    for alpha in [0.3, 0.7] {
        let mut cap = with_method(alpha, 1e-3, FractionalMethod::Caputo);
        for _ in 0..2000 {
            assert_eq!(cap.push(4.2), 0.0);
        }
        let mut x = rough_signal(3000);
        x[0] = 0.0;
        let (mut cap, mut full) = (with_method(alpha, 1e-3, FractionalMethod::Caputo), gl(alpha, 1e-3));
        for &v in &x {
            assert_eq!(cap.push(v).to_bits(), full.push(v).to_bits());
        }
        let (mut cap, mut full) = (with_method(alpha, 1e-3, FractionalMethod::Caputo), gl(alpha, 1e-3));
        for &v in &x {
            assert_eq!(cap.push(v + 1.5), full.push((v + 1.5) - 1.5));
        }
    }
    let x = rough_signal(1000);
    let (mut cap, mut full) = (with_method(-0.3, 1e-3, FractionalMethod::Caputo), gl(-0.3, 1e-3));
    for &v in &x {
        assert_eq!(cap.push(v + 1.0).to_bits(), full.push(v + 1.0).to_bits());
    }
}

/// Oustaloup (band [1e-3, 1e3] rad/s, N = 5, Tustin at 1 ms) against full-memory GL on sin(3t) over
/// 20 s, compared over t ∈ [10, 20] s after the start-up transient (amplitude of D^α sin 3t is 3^α).
/// Measured max |Oustaloup - GL| / 3^α: α = 0.3: 4.9e-4, α = -0.3: 8.3e-4, α = 0.5: 6.5e-4
/// (the ripple of an order-5 fit over six decades; GL's own O(h) error is ≈ 5e-4). Bound: 2e-3.
/// Both are also checked against the steady state 3^α sin(3t + απ/2) over the last 2 s: the start-up
/// tail decays only algebraically, so they are still 1.4e-3..1.9e-3 (α > 0) and 2.0e-2 (α = -0.3)
/// away from it, together; bound 3e-2.
#[test]
fn oustaloup_is_close_to_full_memory_after_the_transient() {
    let dt = 1e-3;
    let n = 20_000;
    let x: Vec<f64> = (0..n).map(|j| (3.0 * j as f64 * dt).sin()).collect();
    for alpha in [0.3, -0.3, 0.5] {
        let full = run(&mut gl(alpha, dt), &x);
        let oust = run(&mut with_method(alpha, dt, FractionalMethod::Oustaloup), &x);
        let amp = 3f64.powf(alpha);
        let worst = (n / 2..n).map(|j| (full[j] - oust[j]).abs()).fold(0.0, f64::max) / amp;
        let steady = |j: usize| amp * (3.0 * j as f64 * dt + alpha * std::f64::consts::FRAC_PI_2).sin();
        let gl_ss = (n - 2000..n).map(|j| (full[j] - steady(j)).abs()).fold(0.0, f64::max) / amp;
        let ou_ss = (n - 2000..n).map(|j| (oust[j] - steady(j)).abs()).fold(0.0, f64::max) / amp;
        eprintln!(
            "α = {alpha}: |Oustaloup - GL| / 3^α = {worst:.2e}; vs steady state: GL {gl_ss:.2e}, Oustaloup {ou_ss:.2e}"
        );
        assert!(worst < 2e-3, "α = {alpha}: {worst:e}");
        assert!(gl_ss < 3e-2 && ou_ss < 3e-2, "α = {alpha}: {gl_ss:e} {ou_ss:e}");
    }
}

/// After `reset` every operator reproduces its first outputs exactly (zero pre-history again); for GL
/// the first output is dt^-α x_0.
#[test]
fn reset_restores_the_first_output() {
    let x = rough_signal(300);
    for method in FractionalMethod::ALL {
        let mut op = with_method(0.3, 1e-3, method);
        let first = run(&mut op, &x);
        op.reset();
        assert_eq!(op.memory(), if method == FractionalMethod::Oustaloup { 11 } else { 0 });
        let again = run(&mut op, &x);
        assert_eq!(first, again, "{method:?}");
    }
    let mut op = gl(0.3, 1e-3);
    assert_eq!(op.push(2.0), 2.0 * 1e-3f64.powf(-0.3));
}

/// A serialised operator (TOML, through serde) mid-run continues bit-identically to the original.
#[test]
fn serde_round_trip_mid_run_continues_identically() {
    let x = rough_signal(1500);
    for method in FractionalMethod::ALL {
        for alpha in [0.3, -0.3] {
            let cfg = FractionalConfig { method, memory_length: 200, ..FractionalConfig::default() };
            let mut op = FractionalDerivative::new(alpha, 1e-3, &cfg).unwrap();
            run(&mut op, &x[..777]);
            let text = toml::to_string(&op).unwrap();
            let mut back: FractionalDerivative = toml::from_str(&text).unwrap();
            assert_eq!(back, op, "{method:?}");
            for &v in &x[777..] {
                assert_eq!(back.push(v).to_bits(), op.push(v).to_bits(), "{method:?} α = {alpha}");
            }
        }
    }
}

fn invalid_field(r: Result<FractionalDerivative>) -> String {
    match r {
        Err(Error::InvalidParameter { field, .. }) => field,
        other => panic!("expected InvalidParameter, got {other:?}"),
    }
}

#[test]
fn invalid_settings_are_rejected_with_the_field_named() {
    let d = FractionalConfig::default();
    assert_eq!(invalid_field(FractionalDerivative::new(f64::NAN, 1e-3, &d)), "fractional order");
    assert_eq!(invalid_field(FractionalDerivative::new(0.3, 0.0, &d)), "sample_time");
    let short = FractionalConfig { method: FractionalMethod::ShortMemory, memory_length: 0, ..d };
    assert_eq!(invalid_field(FractionalDerivative::new(0.3, 1e-3, &short)), "fractional.memory_length");
    let ou = FractionalConfig { method: FractionalMethod::Oustaloup, ..d };
    assert_eq!(invalid_field(FractionalDerivative::new(1.2, 1e-3, &ou)), "fractional order");
    let cases = [
        (FractionalConfig { oustaloup_low: 0.0, ..ou }, "fractional.oustaloup_low"),
        (FractionalConfig { oustaloup_high: 1e-4, ..ou }, "fractional.oustaloup_high"),
        (FractionalConfig { oustaloup_high: 4e3, ..ou }, "fractional.oustaloup_high"),
        (FractionalConfig { oustaloup_order: 0, ..ou }, "fractional.oustaloup_order"),
    ];
    for (cfg, field) in cases {
        assert_eq!(invalid_field(FractionalDerivative::new(0.3, 1e-3, &cfg)), field);
    }
    // Settings irrelevant to the chosen method are not checked.
    assert!(FractionalDerivative::new(0.3, 1e-3, &FractionalConfig { memory_length: 0, ..d }).is_ok());
}

/// `push_pair` is two pushes, bit for bit, for every method (the direct sums interleave; the others
/// fall back), over a history long enough for weight extensions and window trims; and for two
/// operators of different orders (no shared weights: the fallback).
#[test]
fn push_pair_is_two_pushes_bit_for_bit() {
    let (x, y) = (rough_signal(2500), rough_signal(2600));
    for method in FractionalMethod::ALL {
        for (oa, ob) in [(0.3, 0.3), (-0.3, -0.3), (0.3, -0.3)] {
            let cfg = FractionalConfig { method, memory_length: 300, ..FractionalConfig::default() };
            let new = |o| FractionalDerivative::new(o, 1e-3, &cfg).unwrap();
            let (mut a, mut b, mut c, mut d) = (new(oa), new(ob), new(oa), new(ob));
            for n in 0..x.len() {
                let pair = FractionalDerivative::push_pair(&mut a, &mut b, x[n], y[n + 100]);
                let single = [c.push(x[n]), d.push(y[n + 100])];
                assert_eq!(pair.map(f64::to_bits), single.map(f64::to_bits), "{method:?} ({oa}, {ob}) n = {n}");
            }
            assert_eq!((a, b), (c, d), "{method:?}: the states differ");
        }
    }
}

/// The far sums of a block are derived data: an operator restored from its serialised form (exact JSON,
/// as the FMU states are) in the
/// middle of a block (where it has to recompute them), a clone, and one reset in the middle of a block and
/// run again all continue bit for bit like an operator that never stopped, or a fresh one.
#[test]
fn far_sums_are_recomputed_exactly_after_restore_and_reset() {
    let x = rough_signal(700);
    for method in [FractionalMethod::GrunwaldLetnikov, FractionalMethod::Caputo] {
        for alpha in [0.4, -0.6] {
            let mut op = with_method(alpha, 1e-3, method);
            for &v in &x[..150] {
                op.push(v);
            }
            let mut restored: FractionalDerivative =
                serde_json::from_str(&serde_json::to_string(&op).unwrap()).unwrap();
            let mut cloned = op.clone();
            assert_eq!(restored, op);
            for &v in &x[150..] {
                let expected = op.push(v).to_bits();
                assert_eq!(restored.push(v).to_bits(), expected, "{method:?} α = {alpha}");
                assert_eq!(cloned.push(v).to_bits(), expected);
            }
            // Reset in the middle of block 64..128, the first one the new run computes far sums for.
            let (mut again, mut fresh) = (with_method(alpha, 1e-3, method), with_method(alpha, 1e-3, method));
            for &v in &x[300..400] {
                again.push(v);
            }
            again.reset();
            for &v in &x[..400] {
                assert_eq!(again.push(v).to_bits(), fresh.push(v).to_bits(), "{method:?} α = {alpha} after reset");
            }
        }
    }
}

/// Every discretisation, with a short window (so that the window wraps within the tests' signals).
fn every_operator(order: f64, window: usize) -> Vec<FractionalDerivative> {
    FractionalMethod::ALL
        .into_iter()
        .filter(|m| {
            !matches!(m, FractionalMethod::Oustaloup | FractionalMethod::FastGrunwaldLetnikov) || order.abs() < 1.0
        })
        .map(|method| {
            let cfg =
                FractionalConfig { method, memory_length: window, fast_caputo: true, ..FractionalConfig::default() };
            FractionalDerivative::new(order, 1e-3, &cfg).unwrap()
        })
        .collect()
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 48, failure_persistence: None, ..ProptestConfig::default() })]

    /// Peek, then commit, is push: the peeked value is the pushed one bit for bit, peeking changes
    /// nothing, and a committed operator is the pushed one (its next values too), for every
    /// discretisation and order, alone and paired (same order: the interleaved pass; or different
    /// histories' lengths), across full-memory blocks (64 samples) and windows, through resets (trial
    /// boundaries) and serde round trips (far sums not saved: a restored operator computes them itself).
    #[test]
    fn peek_then_commit_is_push(
        order in prop_oneof![-0.95f64..-0.05, 0.05f64..0.95, Just(0.0), Just(-0.3)],
        window in 1usize..90,
        x in proptest::collection::vec(-10.0f64..10.0, 1..300),
        resets in proptest::collection::vec(0usize..300, 0..3),
        restore_at in 0usize..300,
        lag in 0usize..3,
    ) {
        let ops = every_operator(order, window);
        for op in ops {
            let (mut pushed, mut peeked) = (op.clone(), op.clone());
            let (mut pair_pushed, mut pair_peeked) = ([op.clone(), op.clone()], [op.clone(), op.clone()]);
            // A pair whose second operator runs `lag` samples behind (different history lengths).
            let mut lagging = [op.clone(), op.clone()];
            for (n, &v) in x.iter().enumerate() {
                if resets.contains(&n) {
                    for o in [&mut pushed, &mut peeked].into_iter().chain(&mut pair_pushed).chain(&mut pair_peeked).chain(&mut lagging) {
                        o.reset();
                    }
                }
                if n == restore_at {
                    peeked = serde_json::from_str(&serde_json::to_string(&peeked).unwrap()).unwrap();
                    pair_peeked = serde_json::from_str(&serde_json::to_string(&pair_peeked).unwrap()).unwrap();
                }
                let before = peeked.clone();
                let p = peeked.peek(v);
                prop_assert_eq!(&peeked, &before);
                let want = pushed.push(v);
                prop_assert_eq!(p.to_bits(), want.to_bits(), "{:?} n = {}", op, n);
                peeked.commit(v);
                prop_assert_eq!(&peeked, &pushed);

                let w = -0.5 * v + 1.0;
                let [a, b] = &mut pair_peeked;
                let got = FractionalDerivative::peek_pair(a, b, v, w);
                FractionalDerivative::commit_pair(a, b, v, w);
                let [c, d] = &mut pair_pushed;
                let want = FractionalDerivative::push_pair(c, d, v, w);
                prop_assert_eq!(got.map(f64::to_bits), want.map(f64::to_bits), "pair n = {}", n);
                prop_assert_eq!(&pair_peeked, &pair_pushed);

                if n >= lag {
                    let [a, b] = &mut lagging;
                    let mut alone = [a.clone(), b.clone()];
                    let got = FractionalDerivative::peek_pair(a, b, v, x[n - lag]);
                    let want = [alone[0].push(v), alone[1].push(x[n - lag])];
                    prop_assert_eq!(got.map(f64::to_bits), want.map(f64::to_bits), "lagging pair n = {}", n);
                    FractionalDerivative::commit_pair(a, b, v, x[n - lag]);
                    prop_assert_eq!(&lagging, &alone);
                } else {
                    lagging[0].push(v);
                }
            }
        }
    }
}
