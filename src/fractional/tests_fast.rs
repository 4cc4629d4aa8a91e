//! Tests of `fast_grunwald_letnikov` (`fast.rs`): the exponential sum against the recursion weights, the
//! operator against the direct full-memory sum at 1e3..1e5 (1e6: ignored test) samples of history,
//! Caputo, memory, serde and the checked deserialisation.

use super::fast::{exponential_sum, FastConvolution, DIRECT, MODES};
use super::*;

/// The orders of the bound tests: a grid over [-0.95, 0.95] with ±0.3, ±0.7, ±0.95, and 0 and ±1e-3
/// (sin πα → 0: the measure of (2) vanishes with α, and so must every tail weight).
const ORDERS: [f64; 15] = [-0.95, -0.85, -0.7, -0.5, -0.3, -0.1, -1e-3, 0.0, 1e-3, 0.1, 0.3, 0.5, 0.7, 0.85, 0.95];

fn fast(order: f64, dt: f64, caputo: bool) -> FractionalDerivative {
    let cfg = FractionalConfig {
        method: FractionalMethod::FastGrunwaldLetnikov,
        fast_caputo: caputo,
        ..FractionalConfig::default()
    };
    FractionalDerivative::new(order, dt, &cfg).unwrap()
}

/// Max relative error of the exponential sum against the recursion weights over lags j in [J, jmax]
/// (every lag up to 1e4, then log-spaced by 1 %), and the worst lag.
fn weight_error(alpha: f64, jmax: usize) -> (f64, usize) {
    let terms = exponential_sum(alpha);
    let w = grunwald_letnikov_weights(alpha, jmax + 1);
    let mut worst = (0.0f64, 0usize);
    let mut j = DIRECT;
    while j <= jmax {
        let approx: f64 = terms.iter().map(|&(u, a)| a * (-(j as f64) * u).exp()).sum();
        let rel = if w[j] == 0.0 { approx.abs() } else { (approx - w[j]).abs() / w[j].abs() };
        if rel > worst.0 {
            worst = (rel, j);
        }
        j = if j < 10_000 { j + 1 } else { (j as f64 * 1.01) as usize };
    }
    worst
}

/// Every tail weight w_j, J ≤ j ≤ 2e6, is reproduced by the exponential sum to a relative 2e-11
/// (measured ≤ 9.3e-12, largest at α = 0.95..0.99; ≤ 1.6e-13 for α ≤ -0.7). The bound leaves most of the
/// operator's 1e-10 budget to rounding. All amplitudes share the sign of the measure in (2): -sin πα.
#[test]
fn exponential_sum_reproduces_the_recursion_weights() {
    for alpha in ORDERS.into_iter().chain([0.99]) {
        let terms = exponential_sum(alpha);
        if alpha == 0.0 {
            assert!(terms.is_empty());
            continue;
        }
        assert_eq!(terms.len(), MODES);
        let sign = -(std::f64::consts::PI * alpha).sin().signum();
        assert!(terms.iter().all(|&(u, a)| u > 0.0 && a.signum() == sign), "α = {alpha}: amplitudes of mixed sign");
        let (e, j) = weight_error(alpha, 2_000_000);
        eprintln!("α = {alpha:5}: max relative weight error {e:.2e} at j = {j}");
        assert!(e <= 2e-11, "α = {alpha}: {e:e} at j = {j}");
    }
}

/// The test inputs: sin 3t (dt = 1 ms), a unit step at sample 100, ±1 flipping every sample, and a
/// seeded random ±1 sequence (a 64-bit LCG's top bit).
fn signals(n: usize) -> Vec<(&'static str, Vec<f64>)> {
    let mut state = 0x2545_F491_4F6C_DD1Du64;
    let random = (0..n)
        .map(|_| {
            state = state.wrapping_mul(6_364_136_223_846_793_005).wrapping_add(1_442_695_040_888_963_407);
            if state >> 63 == 1 {
                1.0
            } else {
                -1.0
            }
        })
        .collect();
    vec![
        ("sin 3t", (0..n).map(|j| (3.0 * j as f64 * 1e-3).sin()).collect()),
        ("step", (0..n).map(|j| if j >= 100 { 1.0 } else { 0.0 }).collect()),
        ("±1 flipping", (0..n).map(|j| if j % 2 == 0 { 1.0 } else { -1.0 }).collect()),
        ("random ±1", random),
    ]
}

/// The direct sum `dt^-α Σ_{j=0..n} w_j x_{n-j}` at sample n (Neumaier-compensated, so the reference is
/// exact to ~1 ulp of Σ|terms|) and `dt^-α Σ_j |w_j x_{n-j}|`.
fn direct_sum(w: &[f64], x: &[f64], n: usize, scale: f64) -> (f64, f64) {
    let (mut sum, mut comp, mut abs) = (0.0f64, 0.0f64, 0.0f64);
    for j in 0..=n {
        let t = w[j] * x[n - j];
        let s = sum + t;
        comp += if sum.abs() >= t.abs() { (sum - s) + t } else { (t - s) + sum };
        sum = s;
        abs += t.abs();
    }
    (scale * (sum + comp), scale * abs)
}

/// Runs the fast operator over `len` samples of every signal for every order and checks
/// `|fast - direct| ≤ 1e-10 · dt^-α Σ_j |w_j x_{n-j}|` at every sample n < 2000 and at the checkpoints;
/// returns the worst ratio error / (dt^-α Σ_j |w_j x_{n-j}|) seen.
fn check_bound(len: usize, checkpoints: &[usize]) -> f64 {
    let dt = 1e-3f64;
    let mut worst = 0.0f64;
    for alpha in ORDERS {
        let w = grunwald_letnikov_weights(alpha, len);
        let scale = dt.powf(-alpha);
        for (name, x) in signals(len) {
            let mut op = fast(alpha, dt, false);
            let mut worst_here = 0.0f64;
            for n in 0..len {
                let got = op.push(x[n]);
                if n < 2000 || checkpoints.contains(&(n + 1)) {
                    let (exact, abs) = direct_sum(&w, &x, n, scale);
                    let ratio = if abs == 0.0 { got.abs() } else { (got - exact).abs() / abs };
                    assert!(
                        ratio <= 1e-10,
                        "α = {alpha}, {name}, n = {}: {got} vs {exact} (Σ|terms| {abs}, ratio {ratio:e})",
                        n + 1
                    );
                    worst_here = worst_here.max(ratio);
                }
            }
            eprintln!("α = {alpha:5}, {name:12}: worst |fast - direct| / Σ|w x| = {worst_here:.2e}");
            worst = worst.max(worst_here);
        }
    }
    worst
}

/// The bound at 1e3, 1e4 and 1e5 samples of history (and every sample below 2000, where the
/// direct window hands over to the modes), for every order of the grid and the four inputs. Tolerance
/// 1e-10 · Σ_j |w_j x_{n-j}|, the issue's: on a smooth signal it is ≤ 1e-10 relative; on a sign-switching
/// one Σ|w x| can be far above the sum itself, which is the honest scale of the rounding of any method.
/// Measured worst ratio over all: 7.0e-14 (α = 1e-3, sin 3t; 6.5e-14 at α = -0.95, step). (Σ|w x| includes
/// |w_0 x_n|, so the 1e-11 error of the tail weights shows up diluted.)
#[test]
fn fast_equals_the_direct_sum_up_to_1e5_samples() {
    let worst = check_bound(100_000, &[1_000, 4_096, 10_000, 33_333, 65_536, 100_000]);
    eprintln!("worst ratio over all: {worst:.2e}");
}

/// The same at 1e6 samples of history (10–20 s in release: 15 orders × 4 inputs × 1e6 samples).
/// Measured worst ratio 6.4e-13.
#[test]
#[ignore]
fn fast_equals_the_direct_sum_at_1e6_samples() {
    let worst = check_bound(1_000_000, &[100_000, 250_000, 500_000, 1_000_000]);
    eprintln!("worst ratio over all: {worst:.2e}");
}

/// The fast Caputo form (α > 0) acts on x - x(0): a constant gives exactly 0, and x + c gives bit for
/// bit the fast GL of x + c - x(0). For α < 0 the flag changes nothing (Caputo = RL for integrals).
#[test]
fn fast_caputo_acts_on_the_increment() {
    let x = signals(3000).remove(0).1;
    for alpha in [0.3, 0.7] {
        let mut cap = fast(alpha, 1e-3, true);
        assert!((0..3000).all(|_| cap.push(4.2) == 0.0));
        let (mut cap, mut rl) = (fast(alpha, 1e-3, true), fast(alpha, 1e-3, false));
        for &v in &x {
            assert_eq!(cap.push(v + 1.5).to_bits(), rl.push((v + 1.5) - 1.5).to_bits());
        }
    }
    let (mut cap, mut rl) = (fast(-0.3, 1e-3, true), fast(-0.3, 1e-3, false));
    for &v in &x {
        assert_eq!(cap.push(v + 1.0).to_bits(), rl.push(v + 1.0).to_bits());
    }
}

/// Memory independent of the history: the vectors keep their lengths (J weights, 2J ring, K modes of
/// three values) after 1e5 samples, and the total is `FAST_GRUNWALD_LETNIKOV_BYTES` = 726 f64 + the struct.
#[test]
fn fast_memory_is_constant() {
    let mut op = fast(0.3, 1e-3, false);
    let lengths = |op: &FractionalDerivative| -> usize {
        let v: toml::Table = toml::from_str(&toml::to_string(op).unwrap()).unwrap();
        let k = v["kernel"]["Fast"].as_table().unwrap();
        ["weights", "decay", "coefficients", "modes", "recent"].iter().map(|f| k[*f].as_array().unwrap().len()).sum()
    };
    assert_eq!(lengths(&op), DIRECT + 2 * DIRECT + 3 * MODES);
    for j in 0..100_000 {
        op.push((j as f64).sin());
    }
    assert_eq!(lengths(&op), 726);
    assert_eq!(op.memory(), 100_000);
    assert_eq!(FAST_GRUNWALD_LETNIKOV_BYTES, 726 * 8 + std::mem::size_of::<FastConvolution>());
    eprintln!("fast_grunwald_letnikov: {FAST_GRUNWALD_LETNIKOV_BYTES} bytes per operator");
    const { assert!(FAST_GRUNWALD_LETNIKOV_BYTES < 6_200) };
}

/// A saved fast operator (TOML) continues bit-identically after 5000 samples (the modes are in use); and
/// the checked comparison refuses edited coefficients, decays, weights or a ring whose copies disagree.
#[test]
fn fast_state_round_trip_and_tampering() {
    let x = signals(8000).remove(3).1;
    for alpha in [0.3, -0.3] {
        let mut op = fast(alpha, 1e-3, false);
        x[..5000].iter().for_each(|&v| {
            op.push(v);
        });
        let saved: toml::Table = toml::from_str(&toml::to_string(&op).unwrap()).unwrap();
        let mut back: FractionalDerivative = toml::from_str(&toml::to_string(&saved).unwrap()).unwrap();
        let reference = fast(alpha, 1e-3, false);
        assert!(back.same_operator_as(&reference) && back == op);
        for &v in &x[5000..] {
            assert_eq!(back.push(v).to_bits(), op.push(v).to_bits(), "α = {alpha}");
        }
        for (field, index) in [("coefficients", 5), ("decay", 100), ("weights", 3), ("recent", 7)] {
            let mut t = saved.clone();
            let arr = t["kernel"]["Fast"][field].as_array_mut().unwrap();
            let v = arr[index].as_float().unwrap();
            arr[index] = toml::Value::Float(if v == 0.0 { 1e-300 } else { v * (1.0 + 1e-15) });
            let edited: FractionalDerivative = toml::from_str(&toml::to_string(&t).unwrap()).unwrap();
            assert!(!edited.same_operator_as(&reference), "α = {alpha}: edited {field}[{index}] accepted");
        }
        let mut t = saved.clone();
        t["kernel"]["Fast"]["modes"].as_array_mut().unwrap().pop();
        let edited: FractionalDerivative = toml::from_str(&toml::to_string(&t).unwrap()).unwrap();
        assert!(!edited.same_operator_as(&reference), "a missing mode accepted");
        assert!(!op.same_operator_as(&fast(alpha, 1e-3, true)) || alpha < 0.0);
    }
}

#[test]
fn fast_rejects_orders_outside_minus_one_one() {
    let cfg = FractionalConfig { method: FractionalMethod::FastGrunwaldLetnikov, ..FractionalConfig::default() };
    for order in [-1.0, 1.0, 1.3, -2.0] {
        match FractionalDerivative::new(order, 1e-3, &cfg) {
            Err(Error::InvalidParameter { field, expected, .. }) => {
                assert_eq!(field, "fractional order");
                assert!(expected.contains("fast_grunwald_letnikov"), "{expected}");
            }
            other => panic!("order {order}: {other:?}"),
        }
    }
    assert_eq!(
        FractionalMethod::from_name("method", "fast_grunwald_letnikov").unwrap(),
        FractionalMethod::FastGrunwaldLetnikov
    );
    let err = FractionalMethod::from_name("method", "fast").unwrap_err().to_string();
    assert!(err.contains("`method`") && err.contains("fast_grunwald_letnikov") && err.contains("oustaloup"), "{err}");
}

/// Through the controller (the FMU's state): an RFISMSC controller with the fast operator, saved after
/// 3000 samples (TOML through serde) and restored, continues bit-identically across a trial boundary; a
/// saved state whose fast coefficients were edited is refused as inconsistent.
#[test]
fn controller_state_with_the_fast_operator() {
    use crate::controller::{Method, TwoLinkController, TwoLinkControllerConfig, TwoLinkMeasurement};
    let fractional = FractionalConfig { method: FractionalMethod::FastGrunwaldLetnikov, ..FractionalConfig::default() };
    let cfg = TwoLinkControllerConfig {
        trial_length: 4.0,
        fractional,
        ..TwoLinkControllerConfig::for_method(Method::Rfismsc)
    };
    let measure = |n: usize| {
        let t = n as f64 * 1e-3;
        TwoLinkMeasurement {
            q: [0.9 * (3.0 * t).sin(), 1.1 * (3.0 * t).cos()],
            dq: [2.8 * (3.0 * t).cos(), -3.1 * (3.0 * t).sin()],
        }
    };
    let mut ctl = TwoLinkController::new(cfg).unwrap();
    for n in 0..3000 {
        ctl.sample(&measure(n), None).unwrap();
    }
    let saved: toml::Table = toml::from_str(&toml::to_string(&ctl).unwrap()).unwrap();
    let mut back: TwoLinkController = toml::from_str(&toml::to_string(&saved).unwrap()).unwrap();
    for n in 3000..5500 {
        let (a, b) = (ctl.sample(&measure(n), None).unwrap(), back.sample(&measure(n), None).unwrap());
        assert_eq!(a.tau.map(f64::to_bits), b.tau.map(f64::to_bits), "n = {n}");
    }
    assert_eq!(back, ctl);
    let mut t = saved.clone();
    let c = t["state"]["joints"][1]["reaching_derivative"]["kernel"]["Fast"]["coefficients"].as_array_mut().unwrap();
    c[42] = toml::Value::Float(c[42].as_float().unwrap() * 1.000_001);
    let err = toml::from_str::<TwoLinkController>(&toml::to_string(&t).unwrap()).unwrap_err().to_string();
    assert!(err.contains("inconsistent saved state") && err.contains("joint 2"), "{err}");
}
