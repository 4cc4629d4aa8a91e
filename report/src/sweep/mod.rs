//! Parameter sweeps ("robustness maps"): many runs of the tracking experiment over a grid and/or seeded
//! random samples of configuration values, each method at each point.
//!
//! - [`SweepSpec`]: the TOML description (`methods`, `[base]`, `[axes]`, `[random]`), validated before
//!   anything runs with the library's own messages, and expanded into [`Run`]s with stable ids.
//! - [`run_one`]: one run, sequential, a non-finite state or torque recorded as a [`Divergence`].
//! - [`RunsStore`]: the resumable, loss-free `runs.csv`; [`run_sweep`] runs the pending runs on all
//!   cores into it and writes `summary.md` and the robustness maps (feature `figures`).
//!
//! `runs.csv` has one line per run, trial and joint, `run,method,<axis paths>,trial,joint,max_abs_e,
//! max_abs_de,rmse_e,tv_u,hf_rms_u,diverged_at` (metrics as in `metrics.csv`, shortest round-trip
//! floats), sorted by run id.

mod generators;
#[cfg(feature = "figures")]
mod heatmap;
#[cfg(feature = "figures")]
mod maps;
mod path;
mod random;
mod rows;
mod runner;
mod spec;
mod store;
mod summary;

pub use generators::{linspace, RandomAxis, RandomSpec};
pub use path::cell;
pub use random::{unit_samples, Sampling, SplitMix64};
pub use rows::{format_block, header, run_one, Block, Divergence, RunOutcome, METRIC_COLUMNS};
pub use runner::{finish, run_in_memory, run_sweep, thread_count, SweepOptions, SweepResult};
pub use spec::{Axis, Run, SweepSpec};
pub use store::{read_blocks, write_atomically, RunsStore, RUNS_FILE, SPEC_FILE};
pub use summary::render as render_summary;
