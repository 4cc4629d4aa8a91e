use super::pool::run_parallel;
use super::ReproduceConfig;
use fosmc::controller::{Method, ReachingLaw, Surface};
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

/// One experiment of a comparison: a method's tracking run or its step test.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum Job {
    /// The tracking experiment (all trials) of `methods[i]`.
    Tracking(usize),
    /// The unit-step test of `methods[i]`.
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
        // Longest first, so that no long experiment starts last while the other threads idle: the
        // direct fractional sums cost O(n) per sample and operator, so tracking runs with two operators
        // per joint (fismsc, rfismsc) come first, then those with one, then the rest. The results are
        // put back in job order, so the order of execution changes no number.
        let cost = |job: &Job| {
            // A step test is one short trial: after every tracking run.
            let (method, trials) = match *job {
                Job::Tracking(i) => (methods[i], config.trials),
                Job::Step(i) => (methods[i], 0),
            };
            let operators = match (method.surface(), method.reaching_law()) {
                (Surface::Fractional, _) => 2,
                (Surface::Classic, ReachingLaw::Fractional) => 1,
                (Surface::Classic, ReachingLaw::Exponential) => 0,
            };
            (trials, operators)
        };
        let mut order: Vec<usize> = (0..jobs.len()).collect();
        order.sort_by_key(|&j| std::cmp::Reverse(cost(&jobs[j])));
        let mut finished: Vec<Option<Result<Experiment>>> = (0..jobs.len()).map(|_| None).collect();
        let ran = run_parallel(jobs.len(), |k| {
            let experiment = match jobs[order[k]] {
                Job::Tracking(i) => config.tracking(methods[i]),
                Job::Step(i) => config.step_test(methods[i]),
            };
            let result = Experiment::run(&experiment);
            progress();
            result
        });
        for (k, result) in ran.into_iter().enumerate() {
            finished[order[k]] = Some(result);
        }
        let mut done = finished.into_iter().map(|r| r.expect("every job ran"));
        let mut results = Vec::with_capacity(methods.len());
        for &method in methods {
            let tracking = done.next().expect("tracking job")?;
            let step = done.next().expect("step job")?;
            let duration = tracking.config.controller.trial_length;
            let metrics = tracking.trials.iter().map(|t| [t.metrics(0, duration), t.metrics(1, duration)]).collect();
            let step_metrics = [step.trials[0].step_metrics(0), step.trials[0].step_metrics(1)];
            results.push(MethodResult { method, tracking, metrics, step, step_metrics });
        }
        Ok(Comparison { config: config.clone(), results })
    }

    /// The result of `method`, if it was run.
    pub fn get(&self, method: Method) -> Option<&MethodResult> {
        self.results.iter().find(|r| r.method == method)
    }
}
