//! # fosmc-report — the paper's comparison on top of the `fosmc` control library
//!
//! The `reproduce` command: run the paper's comparison and write `tables.md`, the CSV files and the
//! figures (SPEC §4). The library API is [`Comparison::run`] plus the writers; [`reproduce`] does both.
//! The `fosmc` binary of this crate is the command line. Everything that reads or writes files, or draws,
//! lives here, so that the control library (and the FMUs built on it) depend on neither TOML, CSV nor a
//! font stack.

pub mod arm;
#[cfg(feature = "figures")]
pub mod arm_figures;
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
/// The sweep engine's work pool: independent jobs on all cores, results in job order.
pub use pool::run_parallel_on;
pub use run::{Comparison, MethodResult};

use fosmc::error::Result;

/// One output file: its path, its cost (about its row count in two-link trajectory rows; a figure costs
/// [`FIGURE_COST`]) and how to write it.
type FileJob<'a> = (PathBuf, usize, Box<dyn Fn(&Path) -> Result<()> + Send + Sync + 'a>);

/// What a figure costs to draw and write, in trajectory rows (measured).
#[cfg_attr(not(feature = "figures"), allow(dead_code))]
const FIGURE_COST: usize = 20_000;

/// What `tables.md` (with the verdicts), `metrics.csv` or `step_metrics.csv` costs, in trajectory rows.
const SUMMARY_COST: usize = 2_000;

/// Write every job's file on the pool, the largest first (so that the pool does not end on one long file
/// while the other threads idle); returns the paths in job order.
fn write_files(jobs: Vec<FileJob<'_>>) -> Result<Vec<PathBuf>> {
    let mut order: Vec<usize> = (0..jobs.len()).collect();
    order.sort_by_key(|&i| std::cmp::Reverse(jobs[i].1));
    let outcomes = pool::run_parallel(jobs.len(), |k| {
        let (path, _, write) = &jobs[order[k]];
        remove_previous(path)?;
        write(path)
    });
    outcomes.into_iter().collect::<Result<Vec<()>>>()?;
    Ok(jobs.into_iter().map(|(path, _, _)| path).collect())
}

/// Remove the file a previous run left at `path`, if any. Writing a new file costs less than truncating
/// the old one: ext4 flushes a file that was truncated and rewritten when it is closed (its guard against
/// losing a replaced file's data), which made overwriting `reproduce`'s outputs cost about 5 % more CPU.
fn remove_previous(path: &Path) -> std::io::Result<()> {
    match std::fs::remove_file(path) {
        Err(e) if e.kind() != std::io::ErrorKind::NotFound => Err(e),
        _ => Ok(()),
    }
}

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
    let mut trajectories: Vec<FileJob<'_>> = Vec::new();
    if options.trajectories {
        std::fs::create_dir_all(out.join("trajectories"))?;
        for r in &cmp.results {
            let (tracking, step) = trajectory_paths(out, r.method);
            for (path, trials) in [(tracking, &r.tracking.trials), (step, &r.step.trials)] {
                let cost = trials.iter().map(|t| t.len()).sum();
                trajectories.push((
                    path,
                    cost,
                    Box::new(move |path: &Path| Ok(csv::write_trajectories(path, trials)?)),
                ));
            }
        }
    }
    write_summary_and_figures(out, cmp, options.figures, trajectories)
}

/// `trajectories/<method>.csv` and `trajectories/step_<method>.csv` under `out`.
fn trajectory_paths(out: &Path, method: fosmc::Method) -> (PathBuf, PathBuf) {
    let dir = out.join("trajectories");
    (dir.join(format!("{method}.csv")), dir.join(format!("step_{method}.csv")))
}

/// `tables.md`, `metrics.csv`, `step_metrics.csv`, the figures (if `figures`) and the `more` files as
/// independent jobs of one pool; returns the files written (in that order).
fn write_summary_and_figures(
    out: &Path,
    cmp: &Comparison,
    figures: bool,
    more: Vec<FileJob<'_>>,
) -> Result<Vec<PathBuf>> {
    std::fs::create_dir_all(out)?;
    let mut jobs: Vec<FileJob<'_>> = vec![
        (
            out.join("tables.md"),
            SUMMARY_COST,
            Box::new(|path: &Path| Ok(std::fs::write(path, tables::render(cmp, &verdict::all(cmp)))?)),
        ),
        (out.join("metrics.csv"), SUMMARY_COST, Box::new(|path: &Path| Ok(csv::write_metrics(path, cmp)?))),
        (out.join("step_metrics.csv"), SUMMARY_COST, Box::new(|path: &Path| Ok(csv::write_step_metrics(path, cmp)?))),
    ];
    if figures {
        #[cfg(not(feature = "figures"))]
        return Err(fosmc::error::Error::invalid("figures", "true", "false: this build has no `figures` feature"));
        #[cfg(feature = "figures")]
        {
            let dir = out.join("figures");
            std::fs::create_dir_all(&dir)?;
            for (name, draw) in figures::jobs(cmp) {
                jobs.push((dir.join(name), FIGURE_COST, draw));
            }
        }
    }
    jobs.extend(more);
    write_files(jobs)
}

/// Run the comparison and write its outputs into `out` (the files of [`write_outputs`]).
///
/// First every experiment (the longest first, on every core), then every file — trajectories, figures,
/// tables — as one pool of jobs, the longest first: with all the output in one pool, neither phase ends
/// with one thread busy and the others idle (writing each trajectory file as its experiment ended left a
/// thread idle at the end of the experiments, and the tables a serial step before the figures).
pub fn reproduce(
    config: &ReproduceConfig,
    out: &Path,
    options: OutputOptions,
    progress: &(dyn Fn() + Sync),
) -> Result<Comparison> {
    let cmp = Comparison::run(config, progress)?;
    write_outputs(out, &cmp, options)?;
    Ok(cmp)
}

/// The files of an n-joint arm's report ([`arm::ArmRuns`]): write the figures (`figures/*.png`, see
/// `arm_figures`) and trajectory files (`trajectories/<method>.csv`, every sample of every trial) that
/// `options` asks for into `out`; returns the files written. A joint name the CSV cannot carry unquoted (`,`, `"`, a line break) is refused.
pub fn write_arm_files(out: &Path, runs: &arm::ArmRuns, options: OutputOptions) -> Result<Vec<PathBuf>> {
    let mut jobs: Vec<FileJob<'_>> = Vec::new();
    if options.figures {
        #[cfg(not(feature = "figures"))]
        return Err(fosmc::error::Error::invalid("figures", "true", "false: this build has no `figures` feature"));
        #[cfg(feature = "figures")]
        {
            let dir = out.join("figures");
            std::fs::create_dir_all(&dir)?;
            for (name, draw) in crate::arm_figures::figures(runs) {
                jobs.push((dir.join(name), FIGURE_COST, Box::new(move |path: &Path| draw()?.save_png(path))));
            }
        }
    }
    if options.trajectories {
        if let Some((i, j)) = runs.joints().iter().enumerate().find(|(_, j)| j.contains([',', '"', '\n', '\r'])) {
            return Err(fosmc::error::Error::invalid(
                format!("joints[{i}]"),
                j,
                "a joint name without `,`, `\"` or line breaks (it names CSV columns)",
            ));
        }
        let dir = out.join("trajectories");
        std::fs::create_dir_all(&dir)?;
        let header = arm::trajectory_header(runs.joints());
        for r in runs.runs() {
            let header = header.clone();
            let trials = r.trials;
            // In rows of the two-link file (17 values), the unit of the pool's costs.
            let cost = trials.iter().map(|t| t.t.len() * (2 + 9 * runs.joints().len()) / 17).sum();
            jobs.push((
                dir.join(format!("{}.csv", r.method)),
                cost,
                Box::new(move |path: &Path| Ok(csv::write_arm_trajectories(path, &header, trials)?)),
            ));
        }
    }
    write_files(jobs)
}
