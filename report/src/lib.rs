//! # fosmc-report — the paper's comparison on top of the `fosmc` control library
//!
//! The `reproduce` command: run the paper's comparison and write `tables.md`, the CSV files and the
//! figures (SPEC §4). The library API is [`Comparison::run`] plus the writers; [`reproduce`] does both.
//! The `fosmc` binary of this crate is the command line. Everything that reads or writes files, or draws,
//! lives here, so that the control library (and the FMUs built on it) depend on neither TOML, CSV nor a
//! font stack.

mod config;
pub mod csv;
#[cfg(feature = "figures")]
pub mod figures;
pub mod paper;
#[cfg(feature = "figures")]
pub mod plot;
mod pool;
mod run;
pub mod sweep;
pub mod tables;
pub mod verdict;

use std::path::{Path, PathBuf};

pub use config::{ReproduceConfig, StepTestConfig};
pub use run::{Comparison, Job, MethodResult};

use fosmc::experiment::TrialRecord;

use fosmc::error::{Error, Result};

/// Without the `figures` feature there are no figure jobs; this is their (empty) type.
#[cfg(not(feature = "figures"))]
type NoFigure = (&'static str, Box<dyn Fn(&Path) -> Result<()> + Send + Sync>);

/// What to write besides `tables.md`, `metrics.csv` and `step_metrics.csv`.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct OutputOptions {
    /// The PNG figures.
    pub figures: bool,
    /// The per-sample trajectory CSV files.
    pub trajectories: bool,
}

impl Default for OutputOptions {
    fn default() -> Self {
        OutputOptions { figures: true, trajectories: true }
    }
}

/// Write every output of a finished comparison into `out`; returns the files written.
///
/// Layout: `tables.md`, `metrics.csv`, `step_metrics.csv`, `trajectories/<method>.csv` (every trial of the
/// tracking experiment), `trajectories/step_<method>.csv`, `figures/fig*.png`.
pub fn write_outputs(out: &Path, cmp: &Comparison, options: OutputOptions) -> Result<Vec<PathBuf>> {
    let mut written = Vec::new();
    if options.trajectories {
        std::fs::create_dir_all(out.join("trajectories"))?;
    }
    let mut trajectory_files = Vec::new();
    for r in &cmp.results {
        let (tracking, step) = trajectory_paths(out, r.method);
        trajectory_files.push((tracking, r.tracking.trials.as_slice()));
        trajectory_files.push((step, r.step.trials.as_slice()));
    }
    if !options.trajectories {
        trajectory_files.clear();
    }
    written.extend(write_summary_and_figures(out, cmp, options.figures, trajectory_files)?);
    Ok(written)
}

/// `trajectories/<method>.csv` and `trajectories/step_<method>.csv` under `out`.
fn trajectory_paths(out: &Path, method: fosmc::Method) -> (PathBuf, PathBuf) {
    let dir = out.join("trajectories");
    (dir.join(format!("{method}.csv")), dir.join(format!("step_{method}.csv")))
}

/// `tables.md`, `metrics.csv`, `step_metrics.csv`, then the figures (if `figures`) and the given
/// trajectory files as independent jobs of one pool; returns the files written.
fn write_summary_and_figures(
    out: &Path,
    cmp: &Comparison,
    figures: bool,
    trajectory_files: Vec<(PathBuf, &[TrialRecord])>,
) -> Result<Vec<PathBuf>> {
    std::fs::create_dir_all(out)?;
    let mut written = Vec::new();
    let verdicts = verdict::all(cmp);
    let tables = out.join("tables.md");
    std::fs::write(&tables, tables::render(cmp, &verdicts))?;
    written.push(tables);
    let metrics = out.join("metrics.csv");
    csv::write_metrics(&metrics, cmp)?;
    written.push(metrics);
    let step = out.join("step_metrics.csv");
    csv::write_step_metrics(&step, cmp)?;
    written.push(step);
    let figures_dir = out.join("figures");
    if figures {
        std::fs::create_dir_all(&figures_dir)?;
    }
    #[cfg(feature = "figures")]
    let figure_jobs = if figures { figures::jobs(cmp) } else { Vec::new() };
    #[cfg(not(feature = "figures"))]
    let figure_jobs: Vec<NoFigure> = if figures {
        return Err(Error::invalid("figures", "true", "false: this build has no `figures` feature"));
    } else {
        Vec::new()
    };
    let mut paths: Vec<PathBuf> = figure_jobs.iter().map(|(name, _)| figures_dir.join(name)).collect();
    paths.extend(trajectory_files.iter().map(|(path, _)| path.clone()));
    // Largest jobs first, so that the pool does not end on one long file while the other threads idle: a
    // trajectory file costs about its row count, a figure about as much as 20 000 rows (measured).
    let cost = |i: usize| match i.checked_sub(figure_jobs.len()) {
        None => 20_000,
        Some(t) => trajectory_files[t].1.iter().map(|r| r.samples.len()).sum(),
    };
    let mut order: Vec<usize> = (0..paths.len()).collect();
    order.sort_by_key(|&i| std::cmp::Reverse(cost(i)));
    let outcomes = pool::run_parallel(paths.len(), |k| {
        let i = order[k];
        match figure_jobs.get(i) {
            Some((_, draw)) => draw(&paths[i]),
            None => csv::write_trajectories(&paths[i], trajectory_files[i - figure_jobs.len()].1).map_err(Error::from),
        }
    });
    outcomes.into_iter().collect::<Result<Vec<()>>>()?;
    written.extend(paths);
    Ok(written)
}

/// Run the comparison and write its outputs into `out` (the files of [`write_outputs`], byte for byte).
///
/// Each trajectory file is written by the worker that finished its experiment, while the other
/// experiments still run (the CSV formatting is a third of `reproduce`'s CPU time: overlapping it with
/// the computation is most of what two cores can give); the tables and figures need every method, so
/// they follow.
pub fn reproduce(config: &ReproduceConfig, out: &Path, options: OutputOptions, progress: &(dyn Fn() + Sync)) -> Result<Comparison> {
    if options.trajectories {
        std::fs::create_dir_all(out.join("trajectories"))?;
    }
    let methods = config.methods.clone();
    let write_trajectory = |job: Job, experiment: &fosmc::experiment::Experiment| -> Result<()> {
        if !options.trajectories {
            return Ok(());
        }
        let path = match job {
            Job::Tracking(i) => trajectory_paths(out, methods[i]).0,
            Job::Step(i) => trajectory_paths(out, methods[i]).1,
        };
        csv::write_trajectories(&path, &experiment.trials).map_err(Error::from)
    };
    let cmp = Comparison::run_with(config, progress, &write_trajectory)?;
    write_summary_and_figures(out, &cmp, options.figures, Vec::new())?;
    Ok(cmp)
}
