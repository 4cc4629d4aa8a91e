//! Minimal models for the glue's own unit tests: a continuous one that sums its input over the time it
//! integrates, and a sampled one with direct feedthrough that records its samples.

use std::path::Path;
use std::sync::{Arc, OnceLock};

use serde::{Deserialize, Serialize};

use crate::clock::Timing;
use crate::model::{Model, ModelError, ModelInfo, Tick};
use crate::variables::{Access, Initial, Variability, Variable};

/// A continuous model: `y ← y + gain · u · h/dt` over every span of `h`, counting whole grid steps.
#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize)]
pub struct Counter {
    pub gain: f64,
    pub u: f64,
    pub y: f64,
    /// Whole grid steps completed.
    pub steps: u64,
    /// Spans that did not complete a grid step.
    pub partial: u64,
    /// Time integrated \[s\].
    pub integrated: f64,
    /// The grid step \[s\].
    pub dt: f64,
}

impl Model for Counter {
    crate::state_is_the_model!();

    fn instantiate(_resources: Option<&Path>) -> Result<Self, ModelError> {
        Ok(Counter { gain: 1.0, dt: 0.1, ..Counter::default() })
    }

    fn info(&self) -> ModelInfo {
        ModelInfo {
            identifier: "counter".into(),
            description: "test model".into(),
            default_experiment: (0.0, 1.0, 0.1),
        }
    }

    fn variables(&self) -> Arc<[Variable<Self>]> {
        static TABLE: OnceLock<Arc<[Variable<Counter>]>> = OnceLock::new();
        TABLE
            .get_or_init(|| {
                Arc::from(vec![
                    Variable::parameter(1, "gain", "gain", Access::real(None, |m: &Counter| m.gain, |m, v| m.gain = v)),
                    Variable::input(100, "u", "input", Access::real(None, |m: &Counter| m.u, |m, v| m.u = v)),
                    Variable::output(
                        200,
                        "y",
                        "sum",
                        Variability::Discrete,
                        Initial::Exact,
                        Access::real_out(None, |m: &Counter| m.y),
                    ),
                ])
            })
            .clone()
    }

    fn initialize(&mut self) -> Result<(), ModelError> {
        Ok(())
    }

    fn timing(&self) -> Timing {
        Timing::Continuous { step: self.dt }
    }

    fn step(&mut self, tick: Tick, _events: &mut Vec<String>) -> Result<(), ModelError> {
        let Tick::Span(span) = tick else { return Err(ModelError::WrongTick { model: "counter", tick: "sampled" }) };
        self.y += self.gain * self.u * span.h / self.dt;
        self.integrated += span.h;
        if span.completes {
            self.steps += 1;
        } else {
            self.partial += 1;
        }
        Ok(())
    }

    fn progress(state: &Self::State) -> (Timing, u64) {
        (state.timing(), state.steps)
    }
}

/// A sampled model with direct feedthrough: its output is the input of its last sample (read ahead
/// when a sample is due), and it records every sample it takes.
#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize)]
pub struct Sampler {
    pub u: f64,
    pub y: f64,
    /// (index, input) of every sample taken.
    pub taken: Vec<(u64, f64)>,
    /// How often the outputs were brought up to date ahead of a step.
    pub peeks: u64,
    pub dt: f64,
}

impl Model for Sampler {
    crate::state_is_the_model!();

    fn instantiate(_resources: Option<&Path>) -> Result<Self, ModelError> {
        Ok(Sampler { dt: 0.1, ..Sampler::default() })
    }

    fn info(&self) -> ModelInfo {
        ModelInfo {
            identifier: "sampler".into(),
            description: "test model".into(),
            default_experiment: (0.0, 1.0, 0.1),
        }
    }

    fn variables(&self) -> Arc<[Variable<Self>]> {
        static TABLE: OnceLock<Arc<[Variable<Sampler>]>> = OnceLock::new();
        TABLE
            .get_or_init(|| {
                Arc::from(vec![
                    Variable::input(100, "u", "input", Access::real(None, |m: &Sampler| m.u, |m, v| m.u = v)),
                    Variable::output(
                        200,
                        "y",
                        "held sample",
                        Variability::Discrete,
                        Initial::Exact,
                        Access::real_out(None, |m: &Sampler| m.y),
                    ),
                ])
            })
            .clone()
    }

    fn initialize(&mut self) -> Result<(), ModelError> {
        Ok(())
    }

    fn timing(&self) -> Timing {
        Timing::Sampled { period: self.dt }
    }

    fn update_outputs(&mut self) -> Result<(), ModelError> {
        self.peeks += 1;
        self.y = self.u;
        Ok(())
    }

    fn step(&mut self, tick: Tick, _events: &mut Vec<String>) -> Result<(), ModelError> {
        let Tick::Sample { index } = tick else {
            return Err(ModelError::WrongTick { model: "recorder", tick: "integrated" });
        };
        self.taken.push((index, self.u));
        self.y = self.u;
        Ok(())
    }

    fn progress(state: &Self::State) -> (Timing, u64) {
        (state.timing(), state.taken.len() as u64)
    }
}

/// The FMI 3.0 functions of a cdylib serving [`Counter`], for the unit tests of the glue's FMI 3.0 bodies.
pub mod fmi3 {
    use super::Counter;
    crate::export_fmi3!(Counter);
}
