//! `tune`: each method's gains searched on the user's arm, on all cores, for the smallest last-trial
//! error within the arm's torque limits; the winner of each method written as an `arm-experiment`
//! configuration the user can edit and pass back.
//!
//! **What is searched.** The defaults sized to the arm are the starting point; the search scales them
//! along the two directions in which the methods' gains act, so that a candidate keeps their ratios
//! (which the paper's design fixes) and only their size changes:
//! - the *bandwidth* scale κ_ω multiplies the acceleration-unit gains of the surface and the reaching law
//!   (c, k and λ): how fast the error dynamics are asked to be;
//! - the *torque* scale κ_τ multiplies the torque-unit gains (γ of the robust term and Γ of the RBF
//!   adaptation): how hard the switching and the network push.
//!
//! A grid of [`BANDWIDTH_SCALES`] × [`TORQUE_SCALES`] per method; every candidate runs the experiment's
//! trials on MuJoCo. **Score**: the worst joint's max|e| in the last trial. **Within the limits**: a
//! candidate is admissible when it did not diverge and no joint's torque sat at its limit in more than
//! [`MAX_SATURATED_SHARE`] of the last trial's samples (a controller that leans on the limit has left
//! the law it was designed as); among admissible candidates the lowest score wins, and if none is
//! admissible the least saturated one is reported as such. A bandwidth scale that would put c or k above the
//! library's cap for the sample rate ([`bandwidth_cap`], π / (10 dt)) is skipped, except 1 (the gains as
//! configured): the sampled loop would no longer approximate the continuous law.

use std::sync::atomic::{AtomicUsize, Ordering};

use fosmc::controller::sizing::bandwidth_cap;
use fosmc::{ArmControllerConfig, Method};
use fosmc_mujoco::arm::ControlledArm;
use fosmc_mujoco::experiment::{run_methods, ArmExperimentConfig};

/// Multipliers of c, k and λ tried.
pub const BANDWIDTH_SCALES: [f64; 4] = [0.25, 0.5, 1.0, 2.0];
/// Multipliers of γ and Γ tried.
pub const TORQUE_SCALES: [f64; 3] = [0.25, 1.0, 4.0];
/// A candidate is admissible when no joint saturates in more than this share of its last trial.
pub const MAX_SATURATED_SHARE: f64 = 0.05;

/// One point of the search.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Candidate {
    /// κ_ω: multiplies c, k and λ.
    pub bandwidth: f64,
    /// κ_τ: multiplies γ and Γ.
    pub torque: f64,
}

/// How one candidate of one method did.
#[derive(Debug, Clone, PartialEq)]
pub struct Outcome {
    pub method: Method,
    pub candidate: Candidate,
    /// The configuration that ran (the sized defaults scaled).
    pub controller: ArmControllerConfig,
    /// The worst joint's max|e| in the last trial \[rad\] (infinite if it diverged).
    pub last_max_abs_e: f64,
    /// The worst joint's max|e| in the first trial \[rad\].
    pub first_max_abs_e: f64,
    /// The largest share of the last trial's samples any joint spent at its torque limit.
    pub saturated_share: f64,
    /// Why the run stopped early, if it did.
    pub diverged: Option<String>,
}

impl Outcome {
    /// Did not diverge and stayed off the limits ([`MAX_SATURATED_SHARE`]).
    pub fn admissible(&self) -> bool {
        self.diverged.is_none() && self.saturated_share <= MAX_SATURATED_SHARE
    }
}

/// `config` with its bandwidth and torque gains scaled by `candidate`.
pub fn scaled(config: &ArmControllerConfig, candidate: Candidate) -> ArmControllerConfig {
    let mut c = config.clone();
    c.c.iter_mut().for_each(|v| *v *= candidate.bandwidth);
    c.k *= candidate.bandwidth;
    c.lambda *= candidate.bandwidth;
    c.gamma *= candidate.torque;
    c.adaptation_gain *= candidate.torque;
    // Per-joint values, where a file gives them, scale the same way.
    let p = &mut c.per_joint;
    p.k.iter_mut().chain(p.lambda.iter_mut()).for_each(|v| *v *= candidate.bandwidth);
    p.gamma.iter_mut().chain(p.adaptation_gain.iter_mut()).for_each(|v| *v *= candidate.torque);
    c
}

/// Every candidate of the grid whose gains the sample rate supports: c and k within the library's cap
/// ([`bandwidth_cap`], which the sizing clamps them to; a larger scale would run as a copy of a smaller
/// one), and always the configured gains themselves (bandwidth scale 1).
pub fn candidates(config: &ArmControllerConfig) -> Vec<Candidate> {
    let largest = config.c.iter().copied().fold(config.k, f64::max);
    let cap = bandwidth_cap(config.sample_time);
    let mut out = Vec::new();
    for &bandwidth in &BANDWIDTH_SCALES {
        if bandwidth != 1.0 && largest * bandwidth > cap {
            continue;
        }
        for &torque in &TORQUE_SCALES {
            out.push(Candidate { bandwidth, torque });
        }
    }
    out
}

/// The starting point of the search: `config`'s controller with its surface gains filled for the arm
/// (so that they can be scaled) and its sample time the one that will run; the reference is left as the
/// file gives it, so that a default reference is still fitted to the limits by the run, and the gains
/// are the values the run sizes to the arm (`size_gains`) or runs as they are.
pub fn starting_point(config: &ArmExperimentConfig) -> Result<ArmControllerConfig, fosmc_mujoco::MujocoError> {
    let model = config.load_arm()?;
    let arm = ControlledArm::of_joints(&model, Some(&config.joints)).map_err(|e| e.in_model(&config.mjcf))?;
    let mut base = config.controller.clone();
    if base.c.is_empty() {
        base.c = ArmControllerConfig::for_joints(base.method, arm.dof()).c;
    }
    if base.sample_time == 0.0 {
        base.sample_time = arm.defaults(config.controller.clone()).sample_time;
    }
    Ok(base)
}

/// Run every candidate of every method of `config` on `threads` threads (0: all cores); `progress(done,
/// total, outcome)` after each. Outcomes in method order, then grid order.
pub fn search(
    config: &ArmExperimentConfig,
    threads: usize,
    progress: &(dyn Fn(usize, usize, &Outcome) + Sync),
) -> Result<Vec<Outcome>, String> {
    let base = starting_point(config)?;
    let jobs: Vec<(Method, Candidate)> = config
        .methods
        .iter()
        .flat_map(|&m| candidates(&ArmControllerConfig { method: m, ..base.clone() }).into_iter().map(move |c| (m, c)))
        .collect();
    if jobs.is_empty() {
        return Err(format!("no method to tune (sample_time = {} s)", base.sample_time));
    }
    let done = AtomicUsize::new(0);
    let total = jobs.len();
    let outcomes = fosmc_report::run_parallel_on(fosmc_report::sweep::thread_count(threads), total, |i| {
        let (method, candidate) = jobs[i];
        let controller = scaled(&ArmControllerConfig { method, ..base.clone() }, candidate);
        let one = ArmExperimentConfig { methods: vec![method], controller: controller.clone(), ..config.clone() };
        let outcome = evaluate(&one, method, candidate, controller);
        progress(done.fetch_add(1, Ordering::Relaxed) + 1, total, &outcome);
        outcome
    });
    Ok(outcomes)
}

/// One candidate's run, its failure recorded as a divergence.
fn evaluate(
    one: &ArmExperimentConfig,
    method: Method,
    candidate: Candidate,
    controller: ArmControllerConfig,
) -> Outcome {
    let mut outcome = Outcome {
        method,
        candidate,
        controller,
        last_max_abs_e: f64::INFINITY,
        first_max_abs_e: f64::INFINITY,
        saturated_share: 1.0,
        diverged: None,
    };
    // The methods alone: the reference point does not depend on the gains searched.
    match run_methods(one) {
        Err(e) => outcome.diverged = Some(e.to_string()),
        Ok(cmp) => {
            let Some(r) = cmp.runs.first() else {
                outcome.diverged = Some("no run".into());
                return outcome;
            };
            let worst = r.worst(|m| m.max_abs_e);
            if worst.len() < one.trials || worst.iter().any(|v| !v.is_finite()) {
                outcome.diverged = Some(format!("{} of {} trials finished", worst.len(), one.trials));
                return outcome;
            }
            outcome.first_max_abs_e = worst[0];
            outcome.last_max_abs_e = *worst.last().expect("trials >= 1");
            let last = r.trials.last().expect("trials >= 1");
            outcome.saturated_share =
                (0..last.u.len()).filter_map(|j| last.saturation(j)).map(|m| m.saturated_share).fold(0.0, f64::max);
        }
    }
    outcome
}

/// Per method, the winner (see the module's note) and whether it is admissible.
pub fn best(outcomes: &[Outcome]) -> Vec<&Outcome> {
    let mut methods: Vec<Method> = Vec::new();
    for o in outcomes {
        if !methods.contains(&o.method) {
            methods.push(o.method);
        }
    }
    methods
        .into_iter()
        .filter_map(|m| {
            let of = outcomes.iter().filter(|o| o.method == m);
            let admissible =
                of.clone().filter(|o| o.admissible()).min_by(|a, b| a.last_max_abs_e.total_cmp(&b.last_max_abs_e));
            admissible.or_else(|| {
                of.filter(|o| o.diverged.is_none()).min_by(|a, b| {
                    a.saturated_share.total_cmp(&b.saturated_share).then(a.last_max_abs_e.total_cmp(&b.last_max_abs_e))
                })
            })
        })
        .collect()
}

/// The `arm-experiment` configuration of one winner: `config` with its method and controller.
pub fn tuned_config(config: &ArmExperimentConfig, winner: &Outcome) -> ArmExperimentConfig {
    ArmExperimentConfig { methods: vec![winner.method], controller: winner.controller.clone(), ..config.clone() }
}

/// The TOML text of a configuration, with a header saying where it came from: the winner's errors over
/// the search's `searched_trials` trials, and how to rerun that run when the file's own `trials` (the
/// user's, which the file keeps) differs, since the last trial's error depends on how many there are.
pub fn to_toml(
    config: &ArmExperimentConfig,
    winner: &Outcome,
    searched_trials: usize,
) -> Result<String, toml::ser::Error> {
    let body = toml::to_string(config)?;
    let rerun = if config.trials == searched_trials {
        format!("{searched_trials} trials, the search's run to the bit")
    } else {
        format!("{} trials; add `--trials {searched_trials}` for the search's run to the bit", config.trials)
    };
    let state = if winner.admissible() {
        "admissible".to_string()
    } else {
        "NOT admissible: the least saturated candidate".to_string()
    };
    Ok(format!(
        "# Tuned by `tune` for {}: bandwidth scale {} (c, k, λ), torque scale {} (γ, Γ) of the sized defaults; {state}.\n\
         # Over the search's {searched_trials} trials: the last trial's worst max|e| {:.4e} rad (first {:.4e}), at most \
         {:.1} % of its samples at a torque limit.\n\
         # `arm-experiment --config THIS.toml` runs it ({rerun}); every field can be edited.\n{body}",
        winner.method,
        winner.candidate.bandwidth,
        winner.candidate.torque,
        winner.last_max_abs_e,
        winner.first_max_abs_e,
        100.0 * winner.saturated_share
    ))
}
