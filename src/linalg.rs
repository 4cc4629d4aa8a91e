//! The little linear algebra a two-link arm needs: 2-vectors and 2×2 matrices.

/// A 2-vector (one entry per joint).
pub type Vec2 = [f64; 2];

/// A 2×2 matrix, row major.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Mat2(pub [[f64; 2]; 2]);

impl Mat2 {
    /// `self · v`.
    pub fn mul_vec(&self, v: Vec2) -> Vec2 {
        let m = &self.0;
        [m[0][0] * v[0] + m[0][1] * v[1], m[1][0] * v[0] + m[1][1] * v[1]]
    }

    /// Determinant.
    pub fn det(&self) -> f64 {
        let m = &self.0;
        m[0][0] * m[1][1] - m[0][1] * m[1][0]
    }

    /// Solve `self · x = rhs` by Cramer's rule; `None` when the determinant is not > 0 and finite
    /// (a mass matrix must be positive definite).
    pub fn solve_spd(&self, rhs: Vec2) -> Option<Vec2> {
        let d = self.det();
        if !(d > 0.0 && d.is_finite() && self.0[0][0] > 0.0) {
            return None;
        }
        let m = &self.0;
        Some([(m[1][1] * rhs[0] - m[0][1] * rhs[1]) / d, (m[0][0] * rhs[1] - m[1][0] * rhs[0]) / d])
    }

    /// Transpose.
    pub fn transpose(&self) -> Mat2 {
        let m = &self.0;
        Mat2([[m[0][0], m[1][0]], [m[0][1], m[1][1]]])
    }

    /// Scale every entry.
    pub fn scale(&self, s: f64) -> Mat2 {
        let m = &self.0;
        Mat2([[s * m[0][0], s * m[0][1]], [s * m[1][0], s * m[1][1]]])
    }
}

/// `a + b`.
pub fn add(a: Vec2, b: Vec2) -> Vec2 {
    [a[0] + b[0], a[1] + b[1]]
}

/// `a - b`.
pub fn sub(a: Vec2, b: Vec2) -> Vec2 {
    [a[0] - b[0], a[1] - b[1]]
}
