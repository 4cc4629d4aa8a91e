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
        self.with_amplitude(self.amplitude, t)
    }

    /// The pulse of this shape with peak `amplitude` at `t` (the same bits as [`Disturbance::at`] of a
    /// disturbance of that amplitude).
    #[inline]
    fn with_amplitude(&self, amplitude: f64, t: f64) -> f64 {
        if !self.enabled {
            return 0.0;
        }
        let d = t - self.centre;
        amplitude * (-d * d / (2.0 * self.width * self.width)).exp()
    }
}

/// The pulse of a [`Disturbance`] with a peak per joint: `F_i(t) = amplitude_i · exp(-(t - centre)² /
/// (2 width²))` [N·m], e.g. the paper's pulse sized to each joint of an arm
/// ([`crate::ArmControllerConfig::sized`]). An empty `amplitude` is the pulse's own on every joint.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct JointDisturbance {
    /// Shape, timing and on/off (its amplitude is used only where `amplitude` is empty).
    pub pulse: Disturbance,
    /// Peak torque of each joint [N·m].
    pub amplitude: Vec<f64>,
}

impl Default for JointDisturbance {
    fn default() -> Self {
        JointDisturbance::uniform(Disturbance::default())
    }
}

impl JointDisturbance {
    /// `pulse` on every joint.
    pub fn uniform(pulse: Disturbance) -> Self {
        JointDisturbance { pulse, amplitude: Vec::new() }
    }

    /// Check the pulse and the amplitudes (empty or one finite value per joint of `n`).
    pub fn validate(&self, n: usize) -> Result<()> {
        self.pulse.validate()?;
        if !self.amplitude.is_empty() && self.amplitude.len() != n {
            return Err(crate::error::Error::invalid(
                "disturbance.amplitude",
                format!("{} entries", self.amplitude.len()),
                format!("none (the pulse's amplitude on every joint) or one per joint ({n})"),
            ));
        }
        for (i, &a) in self.amplitude.iter().enumerate() {
            check::finite(&format!("disturbance.amplitude[{i}]"), a)?;
        }
        Ok(())
    }

    /// F_i(t) of joint `joint` (0-based) at trial-local time `t`.
    pub fn at(&self, joint: usize, t: f64) -> f64 {
        self.pulse.with_amplitude(self.amplitude.get(joint).copied().unwrap_or(self.pulse.amplitude), t)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A joint's pulse is the uniform pulse of its amplitude, bit for bit; an empty list is the pulse's
    /// own amplitude on every joint; the list is checked by name.
    #[test]
    fn joint_pulses_are_the_pulse_of_their_amplitude() {
        let pulse = Disturbance { amplitude: 5.0, ..Disturbance::default() };
        let sized = JointDisturbance { pulse, amplitude: vec![5.0, 0.013, -2.0] };
        for t in [0.0, 2.95, 3.0, 3.07, 4.9] {
            for (i, a) in [5.0, 0.013, -2.0].into_iter().enumerate() {
                assert_eq!(
                    sized.at(i, t).to_bits(),
                    Disturbance { amplitude: a, ..pulse }.at(t).to_bits(),
                    "joint {i} t = {t}"
                );
            }
            assert_eq!(JointDisturbance::uniform(pulse).at(7, t).to_bits(), pulse.at(t).to_bits());
        }
        assert_eq!(JointDisturbance { pulse: Disturbance::none(), ..sized.clone() }.at(0, 3.0), 0.0);
        assert!(sized.validate(3).is_ok());
        let field = |d: JointDisturbance, n| match d.validate(n) {
            Err(crate::error::Error::InvalidParameter { field, .. }) => field,
            other => panic!("{other:?}"),
        };
        assert_eq!(field(sized.clone(), 2), "disturbance.amplitude");
        assert_eq!(field(JointDisturbance { amplitude: vec![1.0, f64::NAN], ..sized }, 2), "disturbance.amplitude[1]");
    }
}
