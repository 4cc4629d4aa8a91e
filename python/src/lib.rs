//! The Python module `fosmc` (native part `fosmc._native`): one run of the tracking experiment, and
//! the sweeps of `fosmc sweep`, computed by the same Rust code with the GIL released. The pure-Python
//! package around it (`python/pysrc/fosmc`) adds numpy arrays and the Dask path.

mod convert;
mod run;
mod sweep;

use pyo3::exceptions::PyValueError;
use pyo3::prelude::*;

/// A library error as the `ValueError` a Python caller expects, with the message the CLI prints.
pub(crate) fn value_error(e: fosmc::Error) -> PyErr {
    PyValueError::new_err(e.to_string())
}

/// Native part of the `fosmc` package: use the functions of `fosmc` itself.
#[pymodule]
fn _native(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_function(wrap_pyfunction!(run::run, m)?)?;
    m.add_function(wrap_pyfunction!(sweep::run_payloads, m)?)?;
    m.add_class::<sweep::Sweep>()?;
    m.add_class::<sweep::Store>()?;
    m.add("TRAJECTORY_COLUMNS", fosmc_report::csv::TRAJECTORY_HEADER.split(',').collect::<Vec<_>>())?;
    Ok(())
}
