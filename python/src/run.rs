//! `fosmc.run(config)`: one method's tracking experiment, its per-trial metrics rows and its trajectory.

use pyo3::prelude::*;
use pyo3::types::{PyBytes, PyDict, PyList};

use fosmc::experiment::{Experiment, Trial};
use fosmc::metrics::TrialMetrics;
use fosmc::{Error, Method};
use fosmc_report::sweep::METRIC_COLUMNS;
use fosmc_report::ReproduceConfig;

use crate::convert::to_table;
use crate::value_error;

/// The configuration of `fosmc.run`: reproduce's fields, with `method` (or a one-element `methods`).
fn config_of(config: &Bound<'_, PyDict>) -> PyResult<(ReproduceConfig, Method)> {
    let mut table = to_table(config, "")?;
    let method = table.remove("method");
    let mut cfg: ReproduceConfig =
        toml::Value::Table(table).try_into().map_err(|e: toml::de::Error| value_error(Error::Config(e.to_string())))?;
    let method = match method {
        Some(toml::Value::String(name)) => Method::from_name(&name).map_err(value_error)?,
        Some(other) => return Err(value_error(Error::invalid("method", other, "a method name"))),
        None => match cfg.methods.as_slice() {
            [m] if config.contains("methods")? => *m,
            _ => {
                return Err(value_error(Error::invalid(
                    "method",
                    "(missing)",
                    "a method name, or `methods` with exactly one",
                )))
            }
        },
    };
    cfg.methods = vec![method];
    cfg.validate().map_err(value_error)?;
    Ok((cfg, method))
}

/// Little-endian bytes of a column: `f(trial)` of every trial, one after the other (numpy reads them
/// without a copy per element).
fn column_bytes<'py>(py: Python<'py>, trials: &[Trial], f: impl Fn(&Trial) -> &[f64]) -> Bound<'py, PyBytes> {
    let mut bytes = Vec::with_capacity(trials.iter().map(|t| t.len() * 8).sum());
    for t in trials {
        for v in f(t) {
            bytes.extend_from_slice(&v.to_le_bytes());
        }
    }
    PyBytes::new(py, &bytes)
}

/// Run the tracking experiment of `config` (a dict of reproduce's configuration fields plus `method`).
///
/// Returns `{"method", "metrics": [row, ...], "trajectory": {column: bytes of float64}, "diverged": None
/// or {"trial", "time"}}`; the Python wrapper turns the bytes into numpy arrays.
#[pyfunction]
pub fn run<'py>(py: Python<'py>, config: &Bound<'py, PyDict>) -> PyResult<Bound<'py, PyDict>> {
    let (cfg, method) = config_of(config)?;
    let experiment = cfg.tracking(method);
    let duration = experiment.controller.trial_length;
    let mut trials = Vec::with_capacity(experiment.trials);
    let outcome = py.detach(|| Experiment::for_each_trial(&experiment, |t| trials.push(t)));
    let diverged = match outcome {
        Ok(()) => None,
        Err(Error::NonFinite { time, .. }) => Some((trials.len() + 1, time)),
        Err(e) => return Err(value_error(e)),
    };
    let metrics: Vec<[TrialMetrics; 2]> =
        py.detach(|| trials.iter().map(|t| [0, 1].map(|j| t.metrics(j, duration))).collect());
    let rows = PyList::empty(py);
    for (k, trial) in metrics.iter().enumerate() {
        for (j, m) in trial.iter().enumerate() {
            let row = PyDict::new(py);
            row.set_item("method", method.name())?;
            row.set_item("trial", k + 1)?;
            row.set_item("joint", j + 1)?;
            for (name, v) in METRIC_COLUMNS.iter().zip([m.max_abs_e, m.max_abs_de, m.rmse_e, m.tv_u, m.hf_rms_u]) {
                row.set_item(*name, v)?;
            }
            rows.append(row)?;
        }
    }
    let trajectory = PyDict::new(py);
    // The trial number as a column of its own, then each quantity per joint: the trajectory file's columns.
    let mut bytes = Vec::with_capacity(trials.iter().map(|t| t.len() * 8).sum());
    for t in &trials {
        let number = (t.trial as f64).to_le_bytes();
        (0..t.len()).for_each(|_| bytes.extend_from_slice(&number));
    }
    trajectory.set_item("trial", PyBytes::new(py, &bytes))?;
    trajectory.set_item("t", column_bytes(py, &trials, |t| &t.t))?;
    type Column = fn(&Trial) -> &Vec<Vec<f64>>;
    let quantities: [(&str, Column); 8] = [
        ("q", |t| &t.q),
        ("dq", |t| &t.dq),
        ("qd", |t| &t.qd),
        ("e", |t| &t.e),
        ("de", |t| &t.de),
        ("s", |t| &t.s),
        ("u", |t| &t.u),
        ("f_hat", |t| &t.f_hat),
    ];
    for (name, f) in quantities {
        for j in 0..2 {
            trajectory.set_item(format!("{name}{}", j + 1), column_bytes(py, &trials, |t| &f(t)[j]))?;
        }
    }
    let result = PyDict::new(py);
    result.set_item("method", method.name())?;
    result.set_item("metrics", rows)?;
    result.set_item("trajectory", trajectory)?;
    match diverged {
        Some((trial, time)) => {
            let d = PyDict::new(py);
            d.set_item("trial", trial)?;
            d.set_item("time", time)?;
            result.set_item("diverged", d)?;
        }
        None => result.set_item("diverged", py.None())?,
    }
    Ok(result)
}
