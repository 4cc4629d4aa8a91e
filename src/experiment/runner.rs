//! The trial loop: any controller that samples joint positions and rates ([`SampledController`])
//! against any plant advanced one sample at a time ([`ArmPlant`]). Per sample: measure → controller →
//! record → advance the plant by one sample with the torque held.

use crate::controller::{ArmController, ArmOutput, TwoLinkController};
use crate::error::{Error, Result};
use crate::metrics::{SaturationMetrics, StepMetrics, TrialMetrics};
use crate::nominal::NominalModel;
use crate::plant::TwoLinkArm;

/// A controller the trial loop can run: one sample from the measured joint positions and rates (n
/// each), the torques in [`ArmOutput::tau`], its reference its own.
pub trait SampledController {
    /// Number of joints n.
    fn dof(&self) -> usize;
    /// Sample time \[s\].
    fn sample_time(&self) -> f64;
    /// Samples per trial (`None`: one endless trial).
    fn samples_per_trial(&self) -> Option<usize>;
    /// One sample (see [`ArmController::sample`]).
    fn sample(&mut self, q: &[f64], dq: &[f64]) -> Result<&ArmOutput>;
    /// The torque limit of each joint (empty: none), kept in each trial's record for its metrics. No
    /// default: a controller that saturates and forgot to say so would lose its saturation metrics.
    fn torque_limit(&self) -> &[f64];
}

/// An n-joint controller with its own reference (an external one is refused by its `sample`).
impl<M: NominalModel> SampledController for ArmController<M> {
    fn dof(&self) -> usize {
        ArmController::dof(self)
    }
    fn sample_time(&self) -> f64 {
        self.config().sample_time
    }
    fn samples_per_trial(&self) -> Option<usize> {
        ArmController::samples_per_trial(self)
    }
    fn sample(&mut self, q: &[f64], dq: &[f64]) -> Result<&ArmOutput> {
        ArmController::sample(self, q, dq, None)
    }
    fn torque_limit(&self) -> &[f64] {
        &self.config().torque_limit
    }
}

/// The paper's two-link controller, on its internal reference.
impl SampledController for TwoLinkController {
    fn dof(&self) -> usize {
        2
    }
    fn sample_time(&self) -> f64 {
        self.config().sample_time
    }
    fn samples_per_trial(&self) -> Option<usize> {
        TwoLinkController::samples_per_trial(self)
    }
    fn sample(&mut self, q: &[f64], dq: &[f64]) -> Result<&ArmOutput> {
        self.sample_joints(q, dq)
    }
    fn torque_limit(&self) -> &[f64] {
        &self.config().torque_limit
    }
}

/// An n-joint plant advanced one controller sample at a time, the torques held over the sample. It owns
/// whatever it adds by itself (a disturbance on trial-local time, damping, …); [`ArmPlant::reset`]
/// restarts it, and its trial-local time, at a state.
pub trait ArmPlant {
    /// Number of joints n.
    fn dof(&self) -> usize;
    /// Restart at `(q, q̇)` with trial-local time 0.
    fn reset(&mut self, q: &[f64], dq: &[f64]) -> Result<()>;
    /// Current joint positions \[rad\] and velocities [rad/s].
    fn state(&self) -> (&[f64], &[f64]);
    /// Advance by one sample with the torques `tau` [N·m] held.
    fn step(&mut self, tau: &[f64]) -> Result<()>;
}

/// The Rust-native two-link plant as an [`ArmPlant`] (its own disturbance and step size).
impl ArmPlant for TwoLinkArm {
    fn dof(&self) -> usize {
        2
    }

    fn reset(&mut self, q: &[f64], dq: &[f64]) -> Result<()> {
        crate::nominal::check_len("q", q, 2)?;
        crate::nominal::check_len("dq", dq, 2)?;
        TwoLinkArm::reset(self);
        self.set_state(crate::plant::TwoLinkState { q: [q[0], q[1]], dq: [dq[0], dq[1]] })
    }

    fn state(&self) -> (&[f64], &[f64]) {
        let s = self.state_ref();
        (&s.q, &s.dq)
    }

    fn step(&mut self, tau: &[f64]) -> Result<()> {
        crate::nominal::check_len("tau", tau, 2)?;
        TwoLinkArm::step(self, [tau[0], tau[1]]).map(|_| ())
    }
}

/// Every sample of one trial, one series per joint (`q[i][n]` is joint i at sample n).
#[derive(Debug, Clone, PartialEq, Default)]
pub struct Trial {
    /// Trial number (1-based).
    pub trial: usize,
    /// Trial-local sample times t_n \[s\].
    pub t: Vec<f64>,
    /// Measured q \[rad\].
    pub q: Vec<Vec<f64>>,
    /// Measured q̇ [rad/s].
    pub dq: Vec<Vec<f64>>,
    /// Reference q_d \[rad\].
    pub qd: Vec<Vec<f64>>,
    /// e = q_d - q \[rad\].
    pub e: Vec<Vec<f64>>,
    /// ė [rad/s].
    pub de: Vec<Vec<f64>>,
    /// Sliding surface s.
    pub s: Vec<Vec<f64>>,
    /// Torque u [N·m] applied (after saturation at the torque limit), held over [t_n, t_n+1).
    pub u: Vec<Vec<f64>>,
    /// Torque the law demanded before saturation [N·m] (= `u` without a limit).
    pub u_demanded: Vec<Vec<f64>>,
    /// RBF estimate f̂ [N·m].
    pub f_hat: Vec<Vec<f64>>,
    /// The controller's torque limit of each joint [N·m] (empty: none, as on the paper's arm).
    pub torque_limit: Vec<f64>,
}

impl Trial {
    fn with_capacity(trial: usize, joints: usize, samples: usize) -> Self {
        let series = || vec![Vec::with_capacity(samples); joints];
        Trial {
            trial,
            t: Vec::with_capacity(samples),
            q: series(),
            dq: series(),
            qd: series(),
            e: series(),
            de: series(),
            s: series(),
            u: series(),
            u_demanded: series(),
            f_hat: series(),
            torque_limit: Vec::new(),
        }
    }

    /// Number of samples.
    pub fn len(&self) -> usize {
        self.t.len()
    }

    /// Whether it has no sample.
    pub fn is_empty(&self) -> bool {
        self.t.is_empty()
    }

    /// The SPEC §4 metrics of joint `joint` (0-based) over a trial of `duration` seconds.
    pub fn metrics(&self, joint: usize, duration: f64) -> TrialMetrics {
        TrialMetrics::of_series(&self.e[joint], &self.de[joint], &self.u[joint], duration)
    }

    /// How hard joint `joint` (0-based) pressed against its torque limit: `None` without limits.
    pub fn saturation(&self, joint: usize) -> Option<SaturationMetrics> {
        let limit = *self.torque_limit.get(joint)?;
        Some(SaturationMetrics::of_series(&self.u_demanded[joint], limit))
    }

    /// The unit-step metrics of joint `joint` (Table 3).
    pub fn step_metrics(&self, joint: usize) -> StepMetrics {
        StepMetrics::of(&self.t, &self.q[joint])
    }
}

/// Run `trials` trials of `controller` (configured with a finite trial length) against `plant`, each
/// starting the plant at `(q0, q̇0)`, and keep them. The controller applies its learning update at each
/// trial boundary by itself; the plant is reset here. Sizes must agree (field `plant`).
pub fn run_trials(
    controller: &mut impl SampledController,
    plant: &mut impl ArmPlant,
    trials: usize,
    q0: &[f64],
    dq0: &[f64],
) -> Result<Vec<Trial>> {
    let mut out = Vec::with_capacity(trials);
    for_each_trial(controller, plant, trials, q0, dq0, |t| out.push(t))?;
    Ok(out)
}

/// [`run_trials`], handing each finished trial to `on_trial` instead of keeping them all. On an error the
/// trials handed over so far are the ones that finished; the failing one is the next.
pub fn for_each_trial(
    controller: &mut impl SampledController,
    plant: &mut impl ArmPlant,
    trials: usize,
    q0: &[f64],
    dq0: &[f64],
    mut on_trial: impl FnMut(Trial),
) -> Result<()> {
    let n = controller.dof();
    if plant.dof() != n {
        return Err(Error::invalid(
            "plant",
            format!("{} joints", plant.dof()),
            format!("{n} joints, as the controller"),
        ));
    }
    let samples = controller
        .samples_per_trial()
        .ok_or_else(|| Error::invalid("trial_length", 0, "a finite trial length (> 0) for trials"))?;
    let dt = controller.sample_time();
    for k in 1..=trials {
        plant.reset(q0, dq0)?;
        let mut rec = Trial::with_capacity(k, n, samples);
        rec.torque_limit = controller.torque_limit().to_vec();
        for step in 0..samples {
            let (q, dq) = plant.state();
            let o = controller.sample(q, dq)?;
            rec.t.push(step as f64 * dt);
            for i in 0..n {
                let j = &o.joints[i];
                rec.q[i].push(q[i]);
                rec.dq[i].push(dq[i]);
                rec.qd[i].push(j.setpoint.qd);
                rec.e[i].push(j.e);
                rec.de[i].push(j.de);
                rec.s[i].push(j.s);
                rec.u[i].push(o.tau[i]);
                rec.u_demanded[i].push(o.tau_demanded[i]);
                rec.f_hat[i].push(j.f_hat);
            }
            plant.step(&o.tau)?;
        }
        on_trial(rec);
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::controller::{ArmControllerConfig, Method, TwoLinkControllerConfig};
    use crate::experiment::{Experiment, ExperimentConfig};
    use crate::reference::ArmReference;

    /// The runner against the two-link plant with the paper's reference written as two sines
    /// (sin 3t, and cos 3t = sin(3t + π/2)): the same per-trial max|e| as the two-link [`Experiment`],
    /// to 1e-9 rad (the two references differ by the rounding of sin(3t + π/2) vs cos 3t, ≈ 1e-16,
    /// amplified by the closed loop), for ismc, and errors shrink over the trials.
    #[test]
    fn two_link_through_the_runner_matches_the_experiment() {
        let method = Method::Ismc;
        let cfg = ExperimentConfig { trials: 4, ..ExperimentConfig::paper_tracking(method) };
        let paper = Experiment::run(&cfg).unwrap();
        let arm_cfg = ArmControllerConfig { reference: ArmReference::paper_sine(), ..cfg.controller.arm_config() };
        let nominal = cfg.controller.arm.scaled(cfg.controller.model_scale).unwrap();
        let mut controller = ArmController::new(arm_cfg, nominal).unwrap();
        let mut plant = TwoLinkArm::paper_default();
        let (q0, dq0) = controller.config().reference.initial_state().unwrap();
        let trials = run_trials(&mut controller, &mut plant, 4, &q0, &dq0).unwrap();
        let mut last = f64::INFINITY;
        for (k, (a, b)) in paper.trials.iter().zip(&trials).enumerate() {
            for joint in 0..2 {
                let (ma, mb) = (a.metrics(joint, 5.0), b.metrics(joint, 5.0));
                assert!((ma.max_abs_e - mb.max_abs_e).abs() <= 1e-9, "trial {} joint {joint}: {ma:?} vs {mb:?}", k + 1);
            }
            let worst = b.metrics(1, 5.0).max_abs_e;
            assert!(worst < last, "trial {}: max|e2| {worst} not below {last}", k + 1);
            last = worst;
        }
    }

    /// A limited arm through the runner: each trial keeps the controller's limits, the demanded torque as
    /// a series of its own and the applied one clamped at the limit; the paper's arm limited to 40 and
    /// 15 N·m (its torques reach about 56 and 25 N·m) saturates at some samples of each joint and not
    /// at others, and the two-link controller (no limit) records the same series twice.
    #[test]
    fn limited_trials_keep_the_demanded_torque_and_its_metrics() {
        let two = TwoLinkControllerConfig { trial_length: 1.0, ..TwoLinkControllerConfig::for_method(Method::Rfismsc) };
        let arm_cfg = ArmControllerConfig {
            reference: ArmReference::paper_sine(),
            torque_limit: vec![40.0, 15.0],
            ..two.arm_config()
        };
        let mut controller = ArmController::new(arm_cfg, two.arm.scaled(two.model_scale).unwrap()).unwrap();
        let (q0, dq0) = controller.config().reference.initial_state().unwrap();
        let trials = run_trials(&mut controller, &mut TwoLinkArm::paper_default(), 2, &q0, &dq0).unwrap();
        for t in &trials {
            assert_eq!(t.torque_limit, [40.0, 15.0]);
            for (i, limit) in [40.0f64, 15.0].into_iter().enumerate() {
                for (u, d) in t.u[i].iter().zip(&t.u_demanded[i]) {
                    assert_eq!(u.to_bits(), d.clamp(-limit, limit).to_bits());
                }
                let m = t.saturation(i).unwrap();
                assert!(
                    m.peak_demand_ratio > 1.0 && m.saturated_share > 0.0 && m.saturated_share < 1.0,
                    "trial {} joint {i}: {m:?}",
                    t.trial
                );
            }
        }
        let mut paper = TwoLinkController::new(two.clone()).unwrap();
        let free = run_trials(&mut paper, &mut TwoLinkArm::paper_default(), 1, &q0, &dq0).unwrap();
        assert_eq!((free[0].u_demanded == free[0].u, free[0].saturation(0)), (true, None));
        // The same two-link controller given the limits records them, and saturates as the n-joint one.
        let mut limited =
            TwoLinkController::new(TwoLinkControllerConfig { torque_limit: vec![40.0, 15.0], ..two }).unwrap();
        let kept = run_trials(&mut limited, &mut TwoLinkArm::paper_default(), 1, &q0, &dq0).unwrap();
        assert_eq!(kept[0].torque_limit, [40.0, 15.0]);
        assert!(kept[0].saturation(1).is_some_and(|m| m.saturated_share > 0.0), "{:?}", kept[0].saturation(1));
    }

    #[test]
    fn sizes_must_agree() {
        let cfg = ArmControllerConfig::for_joints(Method::Ismc, 3);
        struct Three;
        impl NominalModel for Three {
            fn dof(&self) -> usize {
                3
            }
            fn inverse_dynamics(&mut self, _: &[f64], _: &[f64], a: &[f64], tau: &mut [f64]) -> Result<()> {
                tau.copy_from_slice(a);
                Ok(())
            }
        }
        let mut controller = ArmController::new(cfg, Three).unwrap();
        let err = run_trials(&mut controller, &mut TwoLinkArm::paper_default(), 1, &[0.0; 3], &[0.0; 3]).unwrap_err();
        assert!(matches!(err, Error::InvalidParameter { ref field, .. } if field == "plant"), "{err}");
    }
}
