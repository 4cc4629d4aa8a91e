use serde::{Deserialize, Serialize};

use crate::error::{check, Error, Result};
use crate::linalg::{Mat2, Vec2};

/// Coefficients of the two-link arm, paper eq. (35):
///
/// ```text
/// M = [[ν + a + 2b cos q2, a + b cos q2], [a + b cos q2, a]]
/// C = [[-b q̇2 sin q2, -b (q̇1 + q̇2) sin q2], [b q̇1 sin q2, 0]]
/// G = [g1 g cos q1 + g2 g cos(q1 + q2), g2 g cos(q1 + q2)]
/// ```
///
/// with ν = 13.33, a = 8.98 (the paper's q01), b = 8.75 (q02), g1 = 15, g2 = 8.75 and g = 9.8.
/// The controller's nominal model is the same structure with every coefficient but `g` scaled by ρ
/// ([`TwoLinkParameters::scaled`]).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct TwoLinkParameters {
    /// ν [kg·m²].
    pub nu: f64,
    /// a = q01 [kg·m²].
    pub a: f64,
    /// b = q02 [kg·m²].
    pub b: f64,
    /// First gravity coefficient (m1 lc1 + m2 l1) [kg·m].
    pub g1: f64,
    /// Second gravity coefficient (m2 lc2) [kg·m].
    pub g2: f64,
    /// Gravitational acceleration [m/s²].
    pub g: f64,
}

impl Default for TwoLinkParameters {
    fn default() -> Self {
        TwoLinkParameters { nu: 13.33, a: 8.98, b: 8.75, g1: 15.0, g2: 8.75, g: 9.8 }
    }
}

impl TwoLinkParameters {
    /// Checked constructor: every coefficient finite, ν, a, b > 0, `a·ν > b²`-style positivity is
    /// checked through [`TwoLinkParameters::validate`].
    pub fn new(nu: f64, a: f64, b: f64, g1: f64, g2: f64, g: f64) -> Result<Self> {
        let p = TwoLinkParameters { nu, a, b, g1, g2, g };
        p.validate()?;
        Ok(p)
    }

    /// M(q) is positive definite for every q iff a > 0 and ν·a > b² (det M = a ν + a² - b² cos² q2 ... ≥ a ν - b² + a²);
    /// we require a > 0, ν > 0, b ≥ 0 and det M > 0 at its minimum over q2.
    pub fn validate(&self) -> Result<()> {
        check::positive("nu", self.nu)?;
        check::positive("a", self.a)?;
        check::non_negative("b", self.b)?;
        check::finite("g1", self.g1)?;
        check::finite("g2", self.g2)?;
        check::finite("g", self.g)?;
        // det M(q2) = a(ν + a + 2b cos q2) - (a + b cos q2)² = aν - b² cos² q2 ≥ aν - b².
        if self.a * self.nu - self.b * self.b <= 0.0 {
            return Err(Error::invalid(
                "b",
                self.b,
                format!("b² < a·ν = {} so that M(q) is positive definite", self.a * self.nu),
            ));
        }
        Ok(())
    }

    /// The nominal model the controller knows: every coefficient but g multiplied by ρ (SPEC §3).
    pub fn scaled(&self, rho: f64) -> Result<Self> {
        check::positive("model_scale", rho)?;
        Ok(TwoLinkParameters {
            nu: rho * self.nu,
            a: rho * self.a,
            b: rho * self.b,
            g1: rho * self.g1,
            g2: rho * self.g2,
            g: self.g,
        })
    }

    /// Inertia matrix M(q), eq. (35).
    pub fn mass_matrix(&self, q: Vec2) -> Mat2 {
        let c2 = q[1].cos();
        let m12 = self.a + self.b * c2;
        Mat2([[self.nu + self.a + 2.0 * self.b * c2, m12], [m12, self.a]])
    }

    /// Coriolis/centrifugal matrix C(q, q̇), eq. (35). With this C, Ṁ - 2C is skew-symmetric.
    pub fn coriolis_matrix(&self, q: Vec2, dq: Vec2) -> Mat2 {
        let bs = self.b * q[1].sin();
        Mat2([[-bs * dq[1], -bs * (dq[0] + dq[1])], [bs * dq[0], 0.0]])
    }

    /// Gravity vector G(q), eq. (35).
    pub fn gravity(&self, q: Vec2) -> Vec2 {
        let c12 = (q[0] + q[1]).cos();
        [self.g1 * self.g * q[0].cos() + self.g2 * self.g * c12, self.g2 * self.g * c12]
    }

    /// Bias force C(q, q̇) q̇ + G(q) (what MuJoCo calls `qfrc_bias`).
    pub fn bias_force(&self, q: Vec2, dq: Vec2) -> Vec2 {
        let cq = self.coriolis_matrix(q, dq).mul_vec(dq);
        let g = self.gravity(q);
        [cq[0] + g[0], cq[1] + g[1]]
    }

    /// `(M(q), C(q, q̇) q̇ + G(q))` at once: the same arithmetic as [`Self::mass_matrix`] and
    /// [`Self::bias_force`], with sin q2 and cos q2 from one `sin_cos` (one libm call instead of two, in the
    /// plant's four RK4 stages and every controller sample).
    #[inline]
    pub fn mass_and_bias(&self, q: Vec2, dq: Vec2) -> (Mat2, Vec2) {
        let (s2, c2) = q[1].sin_cos();
        let m12 = self.a + self.b * c2;
        let m = Mat2([[self.nu + self.a + 2.0 * self.b * c2, m12], [m12, self.a]]);
        let bs = self.b * s2;
        let cq = Mat2([[-bs * dq[1], -bs * (dq[0] + dq[1])], [bs * dq[0], 0.0]]).mul_vec(dq);
        let g = self.gravity(q);
        (m, [cq[0] + g[0], cq[1] + g[1]])
    }

    /// Total energy ½ q̇ᵀ M q̇ + g1 g sin q1 + g2 g sin(q1 + q2) (q = 0 is horizontal).
    pub fn energy(&self, q: Vec2, dq: Vec2) -> f64 {
        let mdq = self.mass_matrix(q).mul_vec(dq);
        0.5 * (dq[0] * mdq[0] + dq[1] * mdq[1]) + self.g1 * self.g * q[0].sin() + self.g2 * self.g * (q[0] + q[1]).sin()
    }
}
