//! A minimal model for the glue's own unit tests: one parameter, one input, one output that sums the
//! input over the steps.

use std::path::Path;
use std::sync::{Arc, OnceLock};

use serde::{Deserialize, Serialize};

use crate::model::{Model, ModelError, ModelInfo};
use crate::variables::{Access, EnumType, Initial, Variability, Variable};

/// `y ← y + gain · u` at every step of `dt`.
#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize)]
pub struct Counter {
    pub gain: f64,
    pub u: f64,
    pub y: f64,
    pub steps: u64,
    /// The step (time quantum) \[s\].
    pub dt: f64,
}

impl Model for Counter {
    type State = Counter;

    fn instantiate(_resources: Option<&Path>) -> Result<Self, ModelError> {
        Ok(Counter { gain: 1.0, dt: 0.1, ..Counter::default() })
    }

    fn info(&self) -> ModelInfo {
        ModelInfo { identifier: "counter".into(), description: "test model".into(), default_experiment: (0.0, 1.0, 0.1) }
    }

    fn variables(&self) -> Arc<[Variable<Self>]> {
        static TABLE: OnceLock<Arc<[Variable<Counter>]>> = OnceLock::new();
        TABLE
            .get_or_init(|| {
                Arc::from(vec![
                    Variable::parameter(1, "gain", "gain", Access::real(None, |m: &Counter| m.gain, |m, v| m.gain = v)),
                    Variable::input(100, "u", "input", Access::real(None, |m: &Counter| m.u, |m, v| m.u = v)),
                    Variable::output(200, "y", "sum", Variability::Discrete, Initial::Exact, Access::real_out(None, |m: &Counter| m.y)),
                ])
            })
            .clone()
    }

    fn enum_types(&self) -> Vec<&'static EnumType> {
        Vec::new()
    }

    fn initialize(&mut self) -> Result<(), ModelError> {
        Ok(())
    }

    fn time_quantum(&self) -> f64 {
        self.dt
    }

    fn elapsed(&self) -> f64 {
        self.steps as f64 * self.dt
    }

    fn do_step(&mut self, h: f64, _events: &mut Vec<String>) -> Result<(), ModelError> {
        let n = (h / self.dt).round() as u64;
        self.y += n as f64 * self.gain * self.u;
        self.steps += n;
        Ok(())
    }

    fn save(&self) -> Self::State {
        self.clone()
    }

    fn restore(&mut self, state: &Self::State) -> Result<(), ModelError> {
        *self = state.clone();
        Ok(())
    }
}
