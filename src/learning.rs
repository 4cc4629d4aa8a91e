//! Iterative learning across trials: the "iterative" in every method (SPEC §3).

use serde::{Deserialize, Deserializer, Serialize, Serializer};

/// Acceleration-level P-type learning on the method's own surface, per joint:
/// `a_ff,k(t_n) = a_ff,k-1(t_n) + L s_(k-1)(t_n)`, `a_ff,1 = 0`, applied between trials. Since
/// `s = c e + ė`, this is a PD-type update on the error. One learning array per joint, stored
/// sample-major (the n joints of sample t_n side by side, so a sample reads one contiguous row).
/// Serialised as one row per sample (`feedforward: [[a_1, …, a_n], …]`).
#[derive(Debug, Clone, PartialEq)]
pub struct IterativeLearning {
    gain: f64,
    /// L_i of each joint, when they differ from `gain` (empty: `gain` on every joint).
    joint_gains: Vec<f64>,
    joints: usize,
    feedforward: Vec<f64>,
    surface: Vec<f64>,
}

impl IterativeLearning {
    /// Learning for `joints` joints over trials of `samples` samples with gain `L` [1/s].
    /// A failed allocation is reported as an error naming the size.
    pub fn try_new(gain: f64, joints: usize, samples: usize) -> crate::error::Result<Self> {
        let len = joints.saturating_mul(samples);
        let zeros = |what: &str| -> crate::error::Result<Vec<f64>> {
            let mut v = Vec::new();
            v.try_reserve_exact(len).map_err(|_| {
                crate::error::Error::invalid(
                    "trial_length",
                    format!("{samples} samples of {joints} joints"),
                    format!("a trial whose {what} profile fits in memory"),
                )
            })?;
            v.resize(len, 0.0);
            Ok(v)
        };
        Ok(IterativeLearning {
            gain,
            joint_gains: Vec::new(),
            joints,
            feedforward: zeros("feed-forward")?,
            surface: zeros("surface")?,
        })
    }

    /// The same learning with gain `gains[i]` on joint i (one per joint; another length is ignored).
    pub fn with_joint_gains(mut self, gains: Vec<f64>) -> Self {
        if gains.len() == self.joints {
            self.joint_gains = gains;
        }
        self
    }

    /// Samples per trial (0: no learning, e.g. one endless trial).
    pub fn samples(&self) -> usize {
        self.feedforward.len().checked_div(self.joints).unwrap_or(0)
    }

    /// Number of joints.
    pub fn joints(&self) -> usize {
        self.joints
    }

    /// a_ff,k(t_n) of every joint for the running trial; `None` beyond the trial's length (read as 0).
    #[inline]
    pub fn feedforward_row(&self, n: usize) -> Option<&[f64]> {
        self.feedforward.get(n * self.joints..(n + 1) * self.joints)
    }

    /// Row `n` of the feed-forward (to read) and of the recorded surface (to fill) at once; `None`
    /// beyond the trial's length.
    #[inline]
    pub fn rows(&mut self, n: usize) -> (Option<&[f64]>, Option<&mut [f64]>) {
        let range = n * self.joints..(n + 1) * self.joints;
        (self.feedforward.get(range.clone()), self.surface.get_mut(range))
    }

    /// Remember s_k(t_n) of every joint for the next update (ignored beyond the trial's length or for
    /// a row of another length).
    #[inline]
    pub fn record(&mut self, n: usize, s: &[f64]) {
        let joints = self.joints;
        if let Some(slot) = self.surface.get_mut(n * joints..(n + 1) * joints) {
            if slot.len() == s.len() {
                slot.copy_from_slice(s);
            }
        }
    }

    /// End of a trial: `a_ff ← a_ff + L s`, and clear the recorded surface (a sample that a shortened
    /// trial never reached contributes 0).
    pub fn end_trial(&mut self) {
        let joints = self.joints.max(1);
        for (n, (ff, s)) in self.feedforward.iter_mut().zip(self.surface.iter_mut()).enumerate() {
            *ff += self.joint_gains.get(n % joints).copied().unwrap_or(self.gain) * *s;
            *s = 0.0;
        }
    }

    /// Same gain, joints and length as `reference`, with a recorded surface of that length too.
    pub fn same_learning_as(&self, reference: &IterativeLearning) -> bool {
        self.gain.to_bits() == reference.gain.to_bits()
            && self.joint_gains.len() == reference.joint_gains.len()
            && self.joint_gains.iter().zip(&reference.joint_gains).all(|(a, b)| a.to_bits() == b.to_bits())
            && self.joints == reference.joints
            && self.feedforward.len() == reference.feedforward.len()
            && self.surface.len() == self.feedforward.len()
    }

    /// The whole learned feed-forward, `joints` values per sample, sample-major.
    pub fn profile(&self) -> &[f64] {
        &self.feedforward
    }
}

/// `values` as one row of `width` per sample.
struct Rows<'a>(&'a [f64], usize);

impl Serialize for Rows<'_> {
    fn serialize<S: Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        s.collect_seq(self.0.chunks(self.1.max(1)))
    }
}

impl Serialize for IterativeLearning {
    fn serialize<S: Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        #[derive(Serialize)]
        struct Saved<'a> {
            gain: f64,
            #[serde(skip_serializing_if = "<[f64]>::is_empty")]
            joint_gains: &'a [f64],
            joints: usize,
            feedforward: Rows<'a>,
            surface: Rows<'a>,
        }
        Saved {
            gain: self.gain,
            joint_gains: &self.joint_gains,
            joints: self.joints,
            feedforward: Rows(&self.feedforward, self.joints),
            surface: Rows(&self.surface, self.joints),
        }
        .serialize(s)
    }
}

impl<'de> Deserialize<'de> for IterativeLearning {
    /// Rows of `joints` values each (else an error naming the row), flattened.
    fn deserialize<D: Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
        #[derive(Deserialize)]
        #[serde(deny_unknown_fields)]
        struct Saved {
            gain: f64,
            #[serde(default)]
            joint_gains: Vec<f64>,
            joints: usize,
            feedforward: Vec<Vec<f64>>,
            surface: Vec<Vec<f64>>,
        }
        let saved = Saved::deserialize(d)?;
        let flatten = |what: &str, rows: Vec<Vec<f64>>| -> Result<Vec<f64>, D::Error> {
            if let Some((n, row)) = rows.iter().enumerate().find(|(_, r)| r.len() != saved.joints) {
                return Err(serde::de::Error::custom(format!(
                    "learning {what} row {n} has {} values, expected one per joint ({})",
                    row.len(),
                    saved.joints
                )));
            }
            Ok(rows.into_iter().flatten().collect())
        };
        Ok(IterativeLearning {
            gain: saved.gain,
            joint_gains: saved.joint_gains,
            joints: saved.joints,
            feedforward: flatten("feedforward", saved.feedforward)?,
            surface: flatten("surface", saved.surface)?,
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// After a trial, a_ff(t_n) = L s(t_n) exactly (0 + L s is one rounding, the same as the test's), and
    /// the next trial adds to it, for every joint.
    #[test]
    fn update_after_a_trial_is_gain_times_surface() {
        let mut il = IterativeLearning::try_new(10.0, 2, 5).unwrap();
        assert_eq!((il.samples(), il.joints()), (5, 2));
        let s1: Vec<[f64; 2]> = (0..5).map(|n| [0.1 * n as f64 - 0.2, -0.37 * n as f64]).collect();
        for (n, s) in s1.iter().enumerate() {
            assert_eq!(il.feedforward_row(n), Some(&[0.0, 0.0][..]));
            il.record(n, s);
        }
        il.end_trial();
        for (n, s) in s1.iter().enumerate() {
            assert_eq!(il.feedforward_row(n), Some(&[10.0 * s[0], 10.0 * s[1]][..]));
        }
        let s2: Vec<[f64; 2]> = (0..5).map(|n| [0.05, 0.01 * n as f64]).collect();
        for (n, s) in s2.iter().enumerate() {
            il.record(n, s);
        }
        il.end_trial();
        for n in 0..5 {
            let want = [10.0 * s1[n][0] + 10.0 * s2[n][0], 10.0 * s1[n][1] + 10.0 * s2[n][1]];
            assert_eq!(il.feedforward_row(n), Some(&want[..]));
            assert_eq!(&il.profile()[2 * n..2 * n + 2], &want[..]);
        }
    }

    /// A trial that stopped early (only samples 0..2 recorded) leaves the rest unchanged, and the surface
    /// is cleared after each update, so a trial with no records changes nothing. Beyond the trial's
    /// length there is no row and `record` is ignored, as is a row of another length.
    #[test]
    fn shorter_records_contribute_zero() {
        let mut il = IterativeLearning::try_new(2.0, 2, 6).unwrap();
        for n in 0..6 {
            il.record(n, &[1.0, -1.0]);
        }
        il.end_trial();
        for n in 0..2 {
            il.record(n, &[0.5, 0.25]);
        }
        il.record(6, &[100.0, 100.0]);
        il.record(3, &[100.0, 100.0, 100.0]);
        il.end_trial();
        assert_eq!(il.feedforward_row(0), Some(&[3.0, -1.5][..]));
        assert_eq!(il.feedforward_row(1), Some(&[3.0, -1.5][..]));
        for n in 2..6 {
            assert_eq!(il.feedforward_row(n), Some(&[2.0, -2.0][..]), "n = {n}");
        }
        assert_eq!(il.feedforward_row(6), None);
        let before = il.profile().to_vec();
        il.end_trial();
        assert_eq!(il.profile(), &before[..]);
        let mut none = IterativeLearning::try_new(10.0, 2, 0).unwrap();
        none.record(0, &[1.0, 1.0]);
        none.end_trial();
        assert_eq!(none.feedforward_row(0), None);
    }

    /// The saved form is one row per sample; a row of another length is refused by name.
    #[test]
    fn saved_rows_are_checked() {
        let mut il = IterativeLearning::try_new(10.0, 3, 2).unwrap();
        il.record(1, &[0.5, -0.25, 2.0]);
        il.end_trial();
        let json = serde_json::to_string(&il).unwrap();
        assert_eq!(
            json,
            r#"{"gain":10.0,"joints":3,"feedforward":[[0.0,0.0,0.0],[5.0,-2.5,20.0]],"surface":[[0.0,0.0,0.0],[0.0,0.0,0.0]]}"#
        );
        assert_eq!(serde_json::from_str::<IterativeLearning>(&json).unwrap(), il);
        let short = json.replacen("[5.0,-2.5,20.0]", "[5.0,-2.5]", 1);
        let err = serde_json::from_str::<IterativeLearning>(&short).unwrap_err().to_string();
        assert!(err.contains("feedforward row 1 has 2 values, expected one per joint (3)"), "{err}");
    }
}
