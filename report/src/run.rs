use super::pool::run_parallel;
use super::ReproduceConfig;
use fosmc::controller::Method;
use fosmc::error::Result;
use fosmc::experiment::Experiment;
use fosmc::metrics::{StepMetrics, TrialMetrics};

/// Everything measured for one method.
#[derive(Debug, Clone)]
pub struct MethodResult {
    /// The method.
    pub method: Method,
    /// The tracking experiment (all trials).
    pub tracking: Experiment,
    /// Per trial, per joint tracking and chattering metrics.
    pub metrics: Vec<[TrialMetrics; 2]>,
    /// The unit-step test.
    pub step: Experiment,
    /// Step metrics per joint.
    pub step_metrics: [StepMetrics; 2],
}

impl MethodResult {
    /// Max over trials of a per-trial metric of `joint`.
    pub fn max_over_trials(&self, joint: usize, f: impl Fn(&TrialMetrics) -> f64) -> f64 {
        self.metrics.iter().map(|m| f(&m[joint])).fold(f64::NEG_INFINITY, f64::max)
    }

    /// Min over trials of a per-trial metric of `joint`.
    pub fn min_over_trials(&self, joint: usize, f: impl Fn(&TrialMetrics) -> f64) -> f64 {
        self.metrics.iter().map(|m| f(&m[joint])).fold(f64::INFINITY, f64::min)
    }

    /// Metrics of the last trial.
    pub fn last(&self) -> &[TrialMetrics; 2] {
        self.metrics.last().expect("at least one trial")
    }
}

/// The whole comparison: one [`MethodResult`] per method, in the configured order.
#[derive(Debug, Clone)]
pub struct Comparison {
    /// What was run.
    pub config: ReproduceConfig,
    /// One entry per method.
    pub results: Vec<MethodResult>,
}

enum Job {
    Tracking(usize),
    Step(usize),
}

impl Comparison {
    /// Run every method's tracking experiment and step test, on as many threads as the machine has.
    /// Each experiment is sequential and independent, so the numbers do not depend on the scheduling.
    /// `progress` is called once per finished experiment.
    pub fn run(config: &ReproduceConfig, progress: &(dyn Fn() + Sync)) -> Result<Comparison> {
        config.validate()?;
        let methods = &config.methods;
        let jobs: Vec<Job> = (0..methods.len()).flat_map(|i| [Job::Tracking(i), Job::Step(i)]).collect();
        let finished = run_parallel(jobs.len(), |j| {
            let experiment = match jobs[j] {
                Job::Tracking(i) => config.tracking(methods[i]),
                Job::Step(i) => config.step_test(methods[i]),
            };
            let result = Experiment::run(&experiment);
            progress();
            result
        });
        let mut done = finished.into_iter();
        let mut results = Vec::with_capacity(methods.len());
        for &method in methods {
            let tracking = done.next().expect("tracking job")?;
            let step = done.next().expect("step job")?;
            let duration = tracking.config.controller.trial_length;
            let metrics = tracking
                .trials
                .iter()
                .map(|t| [TrialMetrics::of(t, 0, duration), TrialMetrics::of(t, 1, duration)])
                .collect();
            let step_metrics = [StepMetrics::of_trial(&step.trials[0], 0), StepMetrics::of_trial(&step.trials[0], 1)];
            results.push(MethodResult { method, tracking, metrics, step, step_metrics });
        }
        Ok(Comparison { config: config.clone(), results })
    }

    /// The result of `method`, if it was run.
    pub fn get(&self, method: Method) -> Option<&MethodResult> {
        self.results.iter().find(|r| r.method == method)
    }
}
