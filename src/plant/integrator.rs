/// One signature for every continuous-time system in the crate (python-control style):
/// `ẋ = f(t, x, u)` with the input `u` held over the step.
pub trait ContinuousSystem<const NX: usize, const NU: usize> {
    /// State derivative at `(t, x)` under input `u`.
    fn derivative(&self, t: f64, x: &[f64; NX], u: &[f64; NU]) -> [f64; NX];
}

/// One classical RK4 step of `dt` from `(t, x)`, with `u` held constant over the step (zero-order hold).
/// This matches MuJoCo's RK4, which holds `ctrl` and `qfrc_applied` over its four stages.
pub fn rk4_step<S, const NX: usize, const NU: usize>(
    sys: &S,
    t: f64,
    x: &[f64; NX],
    u: &[f64; NU],
    dt: f64,
) -> [f64; NX]
where
    S: ContinuousSystem<NX, NU> + ?Sized,
{
    let axpy = |a: f64, k: &[f64; NX]| -> [f64; NX] { std::array::from_fn(|i| x[i] + a * k[i]) };
    let k1 = sys.derivative(t, x, u);
    let k2 = sys.derivative(t + 0.5 * dt, &axpy(0.5 * dt, &k1), u);
    let k3 = sys.derivative(t + 0.5 * dt, &axpy(0.5 * dt, &k2), u);
    let k4 = sys.derivative(t + dt, &axpy(dt, &k3), u);
    std::array::from_fn(|i| x[i] + dt / 6.0 * (k1[i] + 2.0 * k2[i] + 2.0 * k3[i] + k4[i]))
}
