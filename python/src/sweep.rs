//! Sweeps from Python: the spec (`Sweep`), runs as payloads for remote workers, and the resumable
//! `runs.csv` store (`Store`) that the Dask path writes through, so its file is the CLI's byte for byte.

use std::path::PathBuf;

use pyo3::exceptions::PyValueError;
use pyo3::prelude::*;
use pyo3::types::{PyDict, PyList};

use fosmc::Error;
use fosmc_report::sweep::{self as sw, RunOutcome, RunsStore, SweepOptions, SweepSpec, METRIC_COLUMNS};

use crate::convert::{to_py, to_table};
use crate::value_error;

/// A parsed, validated sweep spec (from a TOML file path or a dict of the same structure).
#[pyclass(module = "fosmc._native", frozen)]
pub struct Sweep {
    spec: SweepSpec,
}

fn spec_of(spec: &Bound<'_, PyAny>) -> PyResult<SweepSpec> {
    if let Ok(d) = spec.cast::<PyDict>() {
        return SweepSpec::from_table(&to_table(d, "")?).map_err(value_error);
    }
    let path: PathBuf =
        spec.extract().map_err(|_| PyValueError::new_err("spec: expected a TOML file path or a dict"))?;
    SweepSpec::from_toml_file(&path).map_err(value_error)
}

/// The rows of `outcome` as dicts with the keys of `runs.csv`'s header.
fn rows_of<'py>(py: Python<'py>, spec: &SweepSpec, outcome: &RunOutcome, out: &Bound<'py, PyList>) -> PyResult<()> {
    let (method, point) =
        spec.method_and_point(outcome.run).ok_or_else(|| PyValueError::new_err("run id beyond the sweep"))?;
    let columns = spec.columns();
    let values = spec.point_values(point);
    let row = |trial: usize| -> PyResult<Bound<'py, PyDict>> {
        let d = PyDict::new(py);
        d.set_item("run", outcome.run)?;
        d.set_item("method", method.name())?;
        for (c, v) in columns.iter().zip(&values) {
            d.set_item(c, to_py(py, v)?)?;
        }
        d.set_item("trial", trial)?;
        Ok(d)
    };
    for (k, trial) in outcome.trials.iter().enumerate() {
        for (j, m) in trial.iter().enumerate() {
            let d = row(k + 1)?;
            d.set_item("joint", j + 1)?;
            for (name, v) in METRIC_COLUMNS.iter().zip([m.max_abs_e, m.max_abs_de, m.rmse_e, m.tv_u, m.hf_rms_u]) {
                d.set_item(*name, v)?;
            }
            d.set_item("diverged_at", py.None())?;
            out.append(d)?;
        }
    }
    if let Some(div) = outcome.diverged {
        let d = row(div.trial)?;
        d.set_item("joint", py.None())?;
        for name in METRIC_COLUMNS {
            d.set_item(name, py.None())?;
        }
        d.set_item("diverged_at", div.time)?;
        out.append(d)?;
    }
    Ok(())
}

#[pymethods]
impl Sweep {
    /// Parse and validate `spec` (a TOML file path or a dict); raises ValueError with the CLI's message.
    #[new]
    fn new(spec: &Bound<'_, PyAny>) -> PyResult<Self> {
        Ok(Sweep { spec: spec_of(spec)? })
    }

    /// Column names of the axes (grid, then random), as in `runs.csv`.
    fn columns(&self) -> Vec<String> {
        self.spec.columns()
    }

    /// Number of runs (methods × points).
    fn run_count(&self) -> usize {
        self.spec.run_count()
    }

    /// The header line of `runs.csv`.
    fn header(&self) -> String {
        sw::header(&self.spec)
    }

    /// The spec in canonical form (what `sweep.toml` in an output directory holds).
    fn canonical(&self) -> String {
        self.spec.canonical_toml()
    }

    /// Every run: `{"run", "method", "values": {column: value}, "config": dict}`; `config` is the complete
    /// reproduce configuration of the run (`fosmc.run(config)` computes the run's rows).
    fn runs<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyList>> {
        let out = PyList::empty(py);
        let columns = self.spec.columns();
        for id in 0..self.spec.run_count() {
            let run = self.spec.run(id).expect("in range");
            let d = PyDict::new(py);
            d.set_item("run", id)?;
            d.set_item("method", run.method.name())?;
            let values = PyDict::new(py);
            for (c, v) in columns.iter().zip(&run.values) {
                values.set_item(c, to_py(py, v)?)?;
            }
            d.set_item("values", values)?;
            let config = toml::Value::try_from(&run.config).map_err(|e| PyValueError::new_err(e.to_string()))?;
            d.set_item("config", to_py(py, &config)?)?;
            out.append(d)?;
        }
        Ok(out)
    }

    /// Self-contained text of each run in `ids`, for a worker (see `run_payloads`).
    fn payloads(&self, ids: Vec<usize>) -> PyResult<Vec<String>> {
        ids.iter()
            .map(|&id| {
                self.spec
                    .run(id)
                    .map(|r| r.to_payload())
                    .ok_or_else(|| PyValueError::new_err(format!("run id {id} beyond 0..{}", self.spec.run_count())))
            })
            .collect()
    }

    /// Run every run here, on `threads` threads (0 = all cores), GIL released. With `out`, into that
    /// directory exactly like `fosmc sweep --no-maps` (resuming it); returns the text of `runs.csv`.
    #[pyo3(signature = (out=None, threads=0))]
    fn run_local(&self, py: Python<'_>, out: Option<PathBuf>, threads: usize) -> PyResult<String> {
        py.detach(|| match &out {
            Some(dir) => {
                sw::run_sweep(&self.spec, dir, SweepOptions { threads, maps: false }, &|_, _| {})?;
                Ok(std::fs::read_to_string(dir.join(sw::RUNS_FILE))?)
            }
            None => sw::run_in_memory(&self.spec, threads),
        })
        .map_err(value_error)
    }

    /// The rows of a complete `runs.csv` text as dicts (keys: the header's columns; empty cells are None).
    fn rows<'py>(&self, py: Python<'py>, text: &str) -> PyResult<Bound<'py, PyList>> {
        let blocks = sw::read_blocks(&self.spec, text).map_err(value_error)?;
        let out = PyList::empty(py);
        for b in &blocks {
            rows_of(py, &self.spec, &b.outcome, &out)?;
        }
        Ok(out)
    }
}

/// Compute runs from their payloads (sequentially, GIL released); returns each run's block of
/// `runs.csv` lines. This is what a Dask task calls on a worker.
#[pyfunction]
pub fn run_payloads(py: Python<'_>, payloads: Vec<String>) -> PyResult<Vec<String>> {
    py.detach(|| {
        payloads
            .iter()
            .map(|p| {
                let run = sw::Run::from_payload(p)?;
                sw::run_one(&run).map(|o| sw::format_block(&run, &o))
            })
            .collect::<Result<Vec<_>, Error>>()
    })
    .map_err(value_error)
}

/// An output directory's `runs.csv`, opened for resuming: finished runs are kept, a torn tail cut off.
#[pyclass(module = "fosmc._native")]
pub struct Store {
    dir: PathBuf,
    store: Option<RunsStore>,
    done: Vec<usize>,
}

#[pymethods]
impl Store {
    /// Open (or start) the sweep of `sweep` in directory `out`; refuses a directory of another sweep.
    #[new]
    fn new(sweep: &Sweep, out: PathBuf) -> PyResult<Self> {
        let (store, done) = RunsStore::open(&out, &sweep.spec).map_err(value_error)?;
        Ok(Store { dir: out, store: Some(store), done: done.iter().map(|o| o.run).collect() })
    }

    /// Ids of the runs already finished in the directory.
    fn finished(&self) -> Vec<usize> {
        self.done.clone()
    }

    /// Append one run's block (one write, flushed).
    fn append(&self, block: &str) -> PyResult<()> {
        self.store
            .as_ref()
            .ok_or_else(|| PyValueError::new_err("store already finished"))?
            .append(block)
            .map_err(value_error)
    }

    /// Sort the file by run id, check it holds every run once, write `summary.md`; returns the text of
    /// `runs.csv`.
    fn finish(&mut self, sweep: &Sweep) -> PyResult<String> {
        let store = self.store.take().ok_or_else(|| PyValueError::new_err("store already finished"))?;
        sw::finish(&sweep.spec, store, &self.dir, false).map_err(value_error)?;
        std::fs::read_to_string(self.dir.join(sw::RUNS_FILE)).map_err(|e| value_error(e.into()))
    }
}
