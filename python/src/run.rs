//! `fosmc.run(config)`: one method's tracking experiment, its per-trial metrics rows and its trajectory.

use pyo3::prelude::*;
use pyo3::types::{PyBytes, PyDict, PyList};

use fosmc::experiment::{Experiment, TrialRecord};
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
    let mut cfg: ReproduceConfig = toml::Value::Table(table).try_into().map_err(|e: toml::de::Error| value_error(Error::Config(e.to_string())))?;
    let method = match method {
        Some(toml::Value::String(name)) => Method::from_name(&name).map_err(value_error)?,
        Some(other) => return Err(value_error(Error::invalid("method", other, "a method name"))),
        None => match cfg.methods.as_slice() {
            [m] if config.contains("methods")? => *m,
            _ => return Err(value_error(Error::invalid("method", "(missing)", "a method name, or `methods` with exactly one"))),
        },
    };
    cfg.methods = vec![method];
    cfg.validate().map_err(value_error)?;
    Ok((cfg, method))
}

/// Little-endian bytes of a column (numpy reads them without a copy per element).
fn column_bytes<'py>(py: Python<'py>, trials: &[TrialRecord], f: impl Fn(usize, &fosmc::experiment::TrialSample) -> f64) -> Bound<'py, PyBytes> {
    let mut bytes = Vec::with_capacity(trials.iter().map(|t| t.samples.len() * 8).sum());
    for t in trials {
        for s in &t.samples {
            bytes.extend_from_slice(&f(t.trial, s).to_le_bytes());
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
    let metrics: Vec<[TrialMetrics; 2]> = py.detach(|| trials.iter().map(|t| [0, 1].map(|j| TrialMetrics::of(t, j, duration))).collect());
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
    type Column = fn(usize, &fosmc::experiment::TrialSample) -> f64;
    let columns: [(&str, Column); 18] = [
        ("trial", |k, _| k as f64),
        ("t", |_, s| s.t),
        ("q1", |_, s| s.q[0]),
        ("q2", |_, s| s.q[1]),
        ("dq1", |_, s| s.dq[0]),
        ("dq2", |_, s| s.dq[1]),
        ("qd1", |_, s| s.qd[0]),
        ("qd2", |_, s| s.qd[1]),
        ("e1", |_, s| s.e[0]),
        ("e2", |_, s| s.e[1]),
        ("de1", |_, s| s.de[0]),
        ("de2", |_, s| s.de[1]),
        ("s1", |_, s| s.s[0]),
        ("s2", |_, s| s.s[1]),
        ("u1", |_, s| s.u[0]),
        ("u2", |_, s| s.u[1]),
        ("f_hat1", |_, s| s.f_hat[0]),
        ("f_hat2", |_, s| s.f_hat[1]),
    ];
    for (name, f) in columns {
        trajectory.set_item(name, column_bytes(py, &trials, f))?;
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
