//! The controller's nominal model of the arm: inverse dynamics `τ = M̂(q) a + b̂(q, q̇)` for n joints.
//!
//! Every control law of the paper computes a commanded acceleration `a` per joint and turns it into a
//! torque through the nominal model (SPEC §3: `u = M̂(q)(a + a_ff) + Ĉ(q, q̇) q̇ + Ĝ(q) + …`). That is
//! the only place where the joints are coupled, so it is the one thing an n-joint controller needs to
//! know about its arm. [`NominalModel`] is that interface; its implementations:
//!
//! - [`TwoLinkParameters`], the paper's analytic two-link arm: `M̂(q) a + (Ĉ q̇ + Ĝ)` computed exactly as
//!   the two-link [`crate::TwoLinkController`] always has (`mass_matrix(q).mul_vec(a)` plus `bias_force(q, q̇)`),
//!   so its numbers are bit for bit the same through the trait. The controller's nominal model is
//!   `arm.scaled(ρ)`: every coefficient scaled, before the arithmetic.
//! - [`Scaled`]: `ρ · τ` of any model, the uncertainty model for a model that cannot scale its
//!   coefficients (a MuJoCo MJCF evaluated by `mj_inverse`: scaling every mass and inertia by ρ scales
//!   M, C and G by ρ, so `ρ · mj_inverse` is that arm with ρ-scaled inertial parameters).
//! - The MuJoCo model of an MJCF arm lives outside this crate (the library stays free of MuJoCo); it
//!   implements the same trait.
//!
//! `bias` here is everything of the inverse dynamics that does not multiply `a`: Coriolis, centrifugal
//! and gravity forces, and, for a MuJoCo model, minus its passive forces (joint damping, springs).
//!
//! The hot path ([`NominalModel::inverse_dynamics`]) writes into a caller's slice and must not allocate;
//! [`NominalModel::inertia_matrix`] and [`NominalModel::bias_forces`] return nalgebra matrices for tests
//! and analysis and may.

use nalgebra::{DMatrix, DVector};

use crate::error::{Error, Result};
use crate::plant::TwoLinkParameters;

/// Inverse dynamics of an n-joint arm as the controller knows it.
pub trait NominalModel {
    /// Number of joints n: the length of every slice the methods take.
    fn dof(&self) -> usize;

    /// `τ = M̂(q) a + b̂(q, q̇)` into `tau`. Every slice must have [`NominalModel::dof`] entries (else
    /// [`Error::InvalidParameter`] naming the slice). No allocation: the controller calls it once per
    /// sample.
    fn inverse_dynamics(&mut self, q: &[f64], dq: &[f64], a: &[f64], tau: &mut [f64]) -> Result<()>;

    /// M̂(q) (n × n). Default: column j is `τ(q, 0, e_j) - τ(q, 0, 0)` (exact for a model linear in `a`,
    /// up to the rounding of the subtraction); implementations with the matrix at hand return it.
    fn inertia_matrix(&mut self, q: &[f64]) -> Result<DMatrix<f64>> {
        let n = self.dof();
        let zero = vec![0.0; n];
        let mut bias = vec![0.0; n];
        self.inverse_dynamics(q, &zero, &zero, &mut bias)?;
        let mut m = DMatrix::zeros(n, n);
        let (mut unit, mut tau) = (vec![0.0; n], vec![0.0; n]);
        for j in 0..n {
            unit[j] = 1.0;
            self.inverse_dynamics(q, &zero, &unit, &mut tau)?;
            unit[j] = 0.0;
            for i in 0..n {
                m[(i, j)] = tau[i] - bias[i];
            }
        }
        Ok(m)
    }

    /// b̂(q, q̇) = τ(q, q̇, 0): Coriolis, centrifugal and gravity forces (minus passive forces, if the
    /// model has them).
    fn bias_forces(&mut self, q: &[f64], dq: &[f64]) -> Result<DVector<f64>> {
        let n = self.dof();
        let mut tau = vec![0.0; n];
        self.inverse_dynamics(q, dq, &vec![0.0; n], &mut tau)?;
        Ok(DVector::from_vec(tau))
    }
}

/// Check that `slice` (called `name`) has `n` entries.
pub fn check_len(name: &str, slice: &[f64], n: usize) -> Result<()> {
    if slice.len() == n {
        Ok(())
    } else {
        Err(Error::invalid(name, format!("{} entries", slice.len()), format!("{n} entries, one per joint")))
    }
}

/// The two-link analytic arm of eq. (35) with these coefficients.
impl NominalModel for TwoLinkParameters {
    fn dof(&self) -> usize {
        2
    }

    /// `mass_matrix(q).mul_vec(a) + bias_force(q, q̇)`, the two-link controller's own arithmetic.
    #[inline(always)]
    fn inverse_dynamics(&mut self, q: &[f64], dq: &[f64], a: &[f64], tau: &mut [f64]) -> Result<()> {
        let (&[q0, q1], &[dq0, dq1], &[a0, a1], [t0, t1]) = (q, dq, a, tau) else {
            for (name, s) in [("q", q), ("dq", dq), ("a", a)] {
                check_len(name, s, 2)?;
            }
            return Err(Error::invalid("tau", "a slice of another length", "2 entries, one per joint"));
        };
        let (mass, bias) = self.mass_and_bias([q0, q1], [dq0, dq1]);
        let [u0, u1] = crate::linalg::add(mass.mul_vec([a0, a1]), bias);
        (*t0, *t1) = (u0, u1);
        Ok(())
    }

    fn inertia_matrix(&mut self, q: &[f64]) -> Result<DMatrix<f64>> {
        check_len("q", q, 2)?;
        let m = self.mass_matrix([q[0], q[1]]).0;
        Ok(DMatrix::from_fn(2, 2, |i, j| m[i][j]))
    }

    fn bias_forces(&mut self, q: &[f64], dq: &[f64]) -> Result<DVector<f64>> {
        check_len("q", q, 2)?;
        check_len("dq", dq, 2)?;
        Ok(DVector::from_column_slice(&self.bias_force([q[0], q[1]], [dq[0], dq[1]])))
    }
}

/// `ρ · τ` of a model: the nominal model of an arm whose every mass and inertia is scaled by ρ
/// (`model_scale`), for a model that cannot scale its own coefficients.
#[derive(Debug, Clone, PartialEq)]
pub struct Scaled<M> {
    /// The model at scale 1.
    pub model: M,
    /// ρ > 0.
    rho: f64,
}

impl<M: NominalModel> Scaled<M> {
    /// `rho · model`; ρ must be finite and > 0 (field `model_scale`).
    pub fn new(model: M, rho: f64) -> Result<Self> {
        crate::error::check::positive("model_scale", rho)?;
        Ok(Scaled { model, rho })
    }

    /// ρ.
    pub fn scale(&self) -> f64 {
        self.rho
    }
}

impl<M: NominalModel> NominalModel for Scaled<M> {
    fn dof(&self) -> usize {
        self.model.dof()
    }

    #[inline]
    fn inverse_dynamics(&mut self, q: &[f64], dq: &[f64], a: &[f64], tau: &mut [f64]) -> Result<()> {
        self.model.inverse_dynamics(q, dq, a, tau)?;
        tau.iter_mut().for_each(|t| *t *= self.rho);
        Ok(())
    }

    fn inertia_matrix(&mut self, q: &[f64]) -> Result<DMatrix<f64>> {
        Ok(self.model.inertia_matrix(q)? * self.rho)
    }

    fn bias_forces(&mut self, q: &[f64], dq: &[f64]) -> Result<DVector<f64>> {
        Ok(self.model.bias_forces(q, dq)? * self.rho)
    }
}

impl<M: NominalModel + ?Sized> NominalModel for Box<M> {
    fn dof(&self) -> usize {
        (**self).dof()
    }

    #[inline]
    fn inverse_dynamics(&mut self, q: &[f64], dq: &[f64], a: &[f64], tau: &mut [f64]) -> Result<()> {
        (**self).inverse_dynamics(q, dq, a, tau)
    }

    fn inertia_matrix(&mut self, q: &[f64]) -> Result<DMatrix<f64>> {
        (**self).inertia_matrix(q)
    }

    fn bias_forces(&mut self, q: &[f64], dq: &[f64]) -> Result<DVector<f64>> {
        (**self).bias_forces(q, dq)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A model that only has inverse dynamics, to test the provided methods: an n-joint chain of
    /// decoupled joints with a known dense M and bias, `τ = M a + b(q̇)`.
    struct Dense {
        m: DMatrix<f64>,
    }

    impl NominalModel for Dense {
        fn dof(&self) -> usize {
            self.m.nrows()
        }
        fn inverse_dynamics(&mut self, q: &[f64], dq: &[f64], a: &[f64], tau: &mut [f64]) -> Result<()> {
            let n = self.dof();
            for (name, s) in [("q", q), ("dq", dq), ("a", a)] {
                check_len(name, s, n)?;
            }
            for i in 0..n {
                tau[i] = (0..n).map(|j| self.m[(i, j)] * a[j]).sum::<f64>() + 2.0 * dq[i] + q[i].sin();
            }
            Ok(())
        }
    }

    /// The analytic arm with only its inverse dynamics, so that the provided methods are the ones used.
    struct OnlyInverse(TwoLinkParameters);

    impl NominalModel for OnlyInverse {
        fn dof(&self) -> usize {
            2
        }
        fn inverse_dynamics(&mut self, q: &[f64], dq: &[f64], a: &[f64], tau: &mut [f64]) -> Result<()> {
            self.0.inverse_dynamics(q, dq, a, tau)
        }
    }

    /// Through the trait, the analytic arm gives exactly (bit for bit) what the two-link controller
    /// computes, `mass_matrix(q).mul_vec(a) + bias_force(q, q̇)`, at 1000 pseudo-random states.
    #[test]
    fn analytic_arm_is_bit_identical_to_the_two_link_arithmetic() {
        let mut nominal = TwoLinkParameters::default().scaled(0.8).unwrap();
        let mut x = 0.123_456_789_f64;
        let mut next = || {
            x = (x * 3.987_654_321 + 0.5).fract();
            4.0 * x - 2.0
        };
        for _ in 0..1000 {
            let (q, dq, a) = ([next(), next()], [next(), next()], [10.0 * next(), 10.0 * next()]);
            let want = crate::linalg::add(nominal.mass_matrix(q).mul_vec(a), nominal.bias_force(q, dq));
            let mut tau = [0.0; 2];
            nominal.inverse_dynamics(&q, &dq, &a, &mut tau).unwrap();
            assert_eq!(tau.map(f64::to_bits), want.map(f64::to_bits));
            // The provided-method route (columns of τ(e_j) minus τ(0)) agrees with the exact matrix to
            // the round-off of numbers of order 50 (1e-12 absolute).
            let exact = NominalModel::inertia_matrix(&mut nominal, &q).unwrap();
            let m = OnlyInverse(nominal).inertia_matrix(&q).unwrap();
            assert!((m - &exact).amax() <= 1e-12);
            assert_eq!(exact[(0, 1)], exact[(1, 0)]);
            let b = NominalModel::bias_forces(&mut nominal, &q, &dq).unwrap();
            assert_eq!([b[0], b[1]], nominal.bias_force(q, dq));
        }
    }

    #[test]
    fn provided_methods_recover_matrix_and_bias() {
        let m = DMatrix::from_row_slice(3, 3, &[4.0, 1.0, 0.5, 1.0, 3.0, 0.25, 0.5, 0.25, 2.0]);
        let mut model = Dense { m: m.clone() };
        let q = [0.3, -0.2, 1.1];
        assert_eq!(model.inertia_matrix(&q).unwrap(), m, "integer-exact entries survive τ(e_j) - τ(0)");
        let b = model.bias_forces(&q, &[1.0, -2.0, 0.5]).unwrap();
        assert_eq!(b, DVector::from_vec(vec![2.0 + 0.3f64.sin(), -4.0 + (-0.2f64).sin(), 1.0 + 1.1f64.sin()]));
        // Scaled multiplies every output by ρ.
        let mut scaled = Scaled::new(Dense { m: m.clone() }, 0.8).unwrap();
        let mut tau = [0.0; 3];
        scaled.inverse_dynamics(&q, &[0.0; 3], &[1.0, 0.0, 0.0], &mut tau).unwrap();
        let mut plain = [0.0; 3];
        Dense { m: m.clone() }.inverse_dynamics(&q, &[0.0; 3], &[1.0, 0.0, 0.0], &mut plain).unwrap();
        assert_eq!(tau, plain.map(|t| 0.8 * t));
        assert_eq!(scaled.inertia_matrix(&q).unwrap(), &m * 0.8);
        let boxed: Box<dyn NominalModel> = Box::new(scaled);
        assert_eq!(boxed.dof(), 3);
    }

    #[test]
    fn wrong_sizes_and_scales_are_refused_by_name() {
        let field = |r: Result<()>| match r {
            Err(Error::InvalidParameter { field, .. }) => field,
            other => panic!("expected InvalidParameter, got {other:?}"),
        };
        let mut arm = TwoLinkParameters::default();
        let mut tau = [0.0; 2];
        assert_eq!(field(arm.inverse_dynamics(&[0.0; 3], &[0.0; 2], &[0.0; 2], &mut tau)), "q");
        assert_eq!(field(arm.inverse_dynamics(&[0.0; 2], &[0.0; 2], &[0.0; 1], &mut tau)), "a");
        assert_eq!(field(arm.inverse_dynamics(&[0.0; 2], &[0.0; 2], &[0.0; 2], &mut [0.0; 3])), "tau");
        assert!(matches!(Scaled::new(arm, 0.0), Err(Error::InvalidParameter { field, .. }) if field == "model_scale"));
        assert!(matches!(Scaled::new(arm, f64::NAN), Err(Error::InvalidParameter { .. })));
    }
}
