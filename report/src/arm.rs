//! The report of an n-joint arm: the trials of `fosmc::experiment::run_trials` per method, named by
//! joint, drawn as the paper's kind of figures ([`crate::arm_figures`]) and written as per-sample trajectory
//! CSV files (both by [`crate::write_arm_files`]). Whoever ran the trials builds an [`ArmRuns`] (the `arm-experiment` command of `report/arm/`
//! on MuJoCo); this crate sees only the library's types, so it needs no MuJoCo, and the MuJoCo crates need
//! no plotting.

use fosmc::controller::Method;
use fosmc::error::{Error, Result};
use fosmc::experiment::Trial;
use fosmc::metrics::TrialMetrics;

/// One method's trials (`trials[k]`, trial k + 1) and their metrics (`metrics[trial][joint]`).
#[derive(Debug, Clone, Copy)]
pub struct ArmMethodRun<'a> {
    pub method: Method,
    pub trials: &'a [Trial],
    pub metrics: &'a [Vec<TrialMetrics>],
}

/// Every method's run on one arm, checked to fit together (so that drawing never indexes out of range).
#[derive(Debug, Clone)]
pub struct ArmRuns<'a> {
    arm: &'a str,
    joints: Vec<&'a str>,
    trial_length: f64,
    runs: Vec<ArmMethodRun<'a>>,
}

impl<'a> ArmRuns<'a> {
    /// The runs of the arm `arm` with joints `joints` (in the order of the series), trials of `trial_length`
    /// seconds. Refused, naming the field: no joint, no run, a run without trials, a trial or metrics row
    /// of another joint count, a trial without samples or with series of other lengths, a trial length that
    /// is no finite number > 0.
    pub fn new(arm: &'a str, joints: Vec<&'a str>, trial_length: f64, runs: Vec<ArmMethodRun<'a>>) -> Result<Self> {
        let n = joints.len();
        if n == 0 {
            return Err(Error::invalid("joints", "[]", "at least one joint"));
        }
        fosmc::error::check::positive("trial_length", trial_length)?;
        if runs.is_empty() {
            return Err(Error::invalid("runs", "[]", "at least one method's run"));
        }
        for r in &runs {
            let field = |what: &str| format!("runs[{}].{what}", r.method);
            if r.trials.is_empty() {
                return Err(Error::invalid(field("trials"), "[]", "at least one trial"));
            }
            if r.metrics.len() != r.trials.len() {
                return Err(Error::invalid(
                    field("metrics"),
                    format!("{} trials", r.metrics.len()),
                    format!("{} trials, as the trials", r.trials.len()),
                ));
            }
            for (k, (t, m)) in r.trials.iter().zip(r.metrics).enumerate() {
                if m.len() != n {
                    return Err(Error::invalid(
                        field(&format!("metrics[{k}]")),
                        format!("{} joints", m.len()),
                        format!("{n} joints"),
                    ));
                }
                let samples = t.t.len();
                if samples == 0 {
                    return Err(Error::invalid(field(&format!("trials[{k}].t")), "no samples", "at least one sample"));
                }
                for (name, series) in [
                    ("q", &t.q),
                    ("dq", &t.dq),
                    ("qd", &t.qd),
                    ("e", &t.e),
                    ("de", &t.de),
                    ("s", &t.s),
                    ("u", &t.u),
                    ("f_hat", &t.f_hat),
                    ("u_demanded", &t.u_demanded),
                ] {
                    if series.len() != n || series.iter().any(|s| s.len() != samples) {
                        return Err(Error::invalid(
                            field(&format!("trials[{k}].{name}")),
                            format!(
                                "{} joints of {:?} samples",
                                series.len(),
                                series.iter().map(Vec::len).collect::<Vec<_>>()
                            ),
                            format!("{n} joints of {samples} samples each"),
                        ));
                    }
                }
            }
        }
        Ok(ArmRuns { arm, joints, trial_length, runs })
    }

    pub fn arm(&self) -> &str {
        self.arm
    }

    pub fn joints(&self) -> &[&'a str] {
        &self.joints
    }

    pub fn trial_length(&self) -> f64 {
        self.trial_length
    }

    pub fn runs(&self) -> &[ArmMethodRun<'a>] {
        &self.runs
    }

    /// The run of `m`, if it was run.
    pub fn get(&self, m: Method) -> Option<&ArmMethodRun<'a>> {
        self.runs.iter().find(|r| r.method == m)
    }
}

impl ArmMethodRun<'_> {
    /// The first trial (there is one: [`ArmRuns::new`] checks).
    pub fn first(&self) -> &Trial {
        &self.trials[0]
    }

    /// The last trial.
    pub fn last(&self) -> &Trial {
        &self.trials[self.trials.len() - 1]
    }
}

/// The columns of an arm's trajectory file, named like the arm controller FMU's variables:
/// `trial,t,q_<j>…,dq_<j>…,qd_<j>…,e_<j>…,de_<j>…,s_<j>…,u_<j>…,f_hat_<j>…,u_demanded_<j>…` (each group
/// over the joints; `u` is the torque applied, after saturation at the joint's limit, `u_demanded` the
/// one the law asked for).
pub fn trajectory_header(joints: &[&str]) -> Vec<String> {
    let mut h = vec!["trial".to_string(), "t".to_string()];
    for group in ["q", "dq", "qd", "e", "de", "s", "u", "f_hat", "u_demanded"] {
        h.extend(joints.iter().map(|j| format!("{group}_{j}")));
    }
    h
}
