use serde::{Deserialize, Serialize};

use crate::error::{check, Result};

/// The external disturbance of eq. (35), a Gaussian pulse on both joints:
/// `F(t) = amplitude · exp(-(t - centre)² / (2 width²))` [N·m]. Unknown to the controller.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct Disturbance {
    /// Whether the pulse is applied at all.
    pub enabled: bool,
    /// Peak torque [N·m].
    pub amplitude: f64,
    /// Time of the peak within a trial \[s\].
    pub centre: f64,
    /// Standard deviation of the pulse \[s\].
    pub width: f64,
}

impl Default for Disturbance {
    fn default() -> Self {
        Disturbance { enabled: true, amplitude: 1000.0, centre: 3.0, width: 0.1 }
    }
}

impl Disturbance {
    /// No disturbance at all.
    pub fn none() -> Self {
        Disturbance { enabled: false, ..Self::default() }
    }

    /// Check the fields (width > 0, the rest finite).
    pub fn validate(&self) -> Result<()> {
        check::finite("disturbance.amplitude", self.amplitude)?;
        check::finite("disturbance.centre", self.centre)?;
        check::positive("disturbance.width", self.width)
    }

    /// F(t) at trial-local time `t`, the same on both joints.
    pub fn at(&self, t: f64) -> f64 {
        if !self.enabled {
            return 0.0;
        }
        let d = t - self.centre;
        self.amplitude * (-d * d / (2.0 * self.width * self.width)).exp()
    }
}
