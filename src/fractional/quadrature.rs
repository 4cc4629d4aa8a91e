//! Gauss–Legendre quadrature on [-1, 1], computed (not tabulated): Newton's method on the Legendre
//! polynomial P_m from Tricomi's initial guesses `cos(π (i - 1/4) / (m + 1/2))`, with P_m and P_m' from the
//! three-term recurrence `(k + 1) P_(k+1) = (2k + 1) x P_k - k P_(k-1)` (Abramowitz & Stegun 25.4.29,
//! 22.7.10). The weights are `2 / ((1 - x²) P_m'(x)²)`. Accurate to a few ulps for m ≤ 100.

/// P_m(x) and P_m'(x) by the recurrence.
fn legendre(m: usize, x: f64) -> (f64, f64) {
    let (mut p0, mut p1) = (1.0, x);
    for k in 1..m {
        let k = k as f64;
        let p2 = ((2.0 * k + 1.0) * x * p1 - k * p0) / (k + 1.0);
        p0 = p1;
        p1 = p2;
    }
    // P_m' = m (x P_m - P_(m-1)) / (x² - 1).
    let dp = m as f64 * (x * p1 - p0) / (x * x - 1.0);
    (p1, dp)
}

/// The m-point Gauss–Legendre rule on [-1, 1]: `(nodes, weights)`, nodes in increasing order. Exact for
/// polynomials of degree ≤ 2m - 1.
pub(super) fn gauss_legendre(m: usize) -> (Vec<f64>, Vec<f64>) {
    let mut nodes = vec![0.0; m];
    let mut weights = vec![0.0; m];
    for i in 0..m.div_ceil(2) {
        let mut x = (std::f64::consts::PI * (i as f64 + 0.75) / (m as f64 + 0.5)).cos();
        for _ in 0..100 {
            let (p, dp) = legendre(m, x);
            let step = p / dp;
            x -= step;
            if step.abs() <= 1e-16 {
                break;
            }
        }
        let (_, dp) = legendre(m, x);
        let w = 2.0 / ((1.0 - x * x) * dp * dp);
        // Symmetric pairs: x_i = -x_(m-1-i).
        nodes[m - 1 - i] = x;
        nodes[i] = -x;
        weights[i] = w;
        weights[m - 1 - i] = w;
    }
    if m % 2 == 1 {
        nodes[m / 2] = 0.0;
    }
    (nodes, weights)
}

#[cfg(test)]
mod tests {
    use super::gauss_legendre;

    /// The m-point rule integrates x^p exactly for p ≤ 2m - 1 (∫_{-1}^{1} x^p = 2/(p+1) for even p, 0 for
    /// odd) to 4e-16 · m absolute (the rounding of m products), and for m ≤ 10 misses x^(2m) by more than
    /// 1e-8 (its error constant 2^(2m+1) (m!)^4 / ((2m+1) ((2m)!)²) is ≥ 3e-7 there), so a rule of lower
    /// degree is caught.
    #[test]
    fn gauss_legendre_is_exact_to_degree_2m_minus_1() {
        for m in [1, 2, 5, 10, 16, 24, 40] {
            let (x, w) = gauss_legendre(m);
            assert!(x.windows(2).all(|p| p[0] < p[1]), "m = {m}: nodes not increasing");
            for p in 0..=2 * m {
                let q: f64 = x.iter().zip(&w).map(|(x, w)| w * x.powi(p as i32)).sum();
                let exact = if p % 2 == 0 { 2.0 / (p as f64 + 1.0) } else { 0.0 };
                if p < 2 * m {
                    assert!((q - exact).abs() <= 4e-16 * m as f64, "m = {m}, x^{p}: {q} vs {exact}");
                } else if m <= 10 {
                    assert!((q - exact).abs() > 1e-8, "m = {m}: degree {p} should not be exact ({q} vs {exact})");
                }
            }
        }
    }
}
