//! # fosmc-arm — the paper's comparison on your own MJCF arm, with its report
//!
//! The `arm-experiment` command runs the six methods on an n-joint MJCF arm natively
//! ([`fosmc_mujoco::experiment::run`]: the n-joint controller with `ρ · mj_inverse` as its nominal
//! model, against MuJoCo's `mj_step` of the arm with the disturbance) and writes the same kind of report as
//! `fosmc reproduce` for the paper's arm: `metrics.csv` and `tables.md` ([`tables`]), the figures and the
//! trajectory files (made by fosmc-report from the library's `Trial`s). The command lives in a crate of
//! its own so that fosmc-report, which the `fosmc` command and the Python module build on, never links
//! MuJoCo, and the MuJoCo crates, whose code is packaged into FMUs, never link the plotting and font stack.

pub mod flags;
pub mod tables;
pub mod tune;

use std::path::{Path, PathBuf};

use fosmc_mujoco::experiment::ArmComparison;
use fosmc_report::arm::{ArmMethodRun, ArmRuns};
use tables::{metrics_csv, tables_md};

pub use fosmc_report::OutputOptions;

/// Why a report could not be written, with the file and the cause (the messages the commands print).
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum ReportError {
    #[error("cannot create {}: {message}", path.display())]
    Create { path: PathBuf, message: String },
    #[error("cannot write {}: {message}", path.display())]
    Write { path: PathBuf, message: String },
    /// A configuration that does not serialise as TOML.
    #[error("{}: {message}", path.display())]
    Toml { path: PathBuf, message: String },
    /// The figures and trajectory files (fosmc-report's text), or the runs they are made from.
    #[error("{}", match path { Some(p) => format!("{}: {message}", p.display()), None => message.clone() })]
    Figures { path: Option<PathBuf>, message: String },
    #[error(transparent)]
    Mujoco(#[from] fosmc_mujoco::MujocoError),
}

impl From<ReportError> for String {
    fn from(e: ReportError) -> String {
        e.to_string()
    }
}

fn create(path: &Path) -> Result<(), ReportError> {
    std::fs::create_dir_all(path).map_err(|e| ReportError::Create { path: path.to_path_buf(), message: e.to_string() })
}

fn write(path: &Path, text: impl AsRef<[u8]>) -> Result<(), ReportError> {
    std::fs::write(path, text).map_err(|e| ReportError::Write { path: path.to_path_buf(), message: e.to_string() })
}

/// The report's view of a finished comparison: every method's trials named by the MJCF joints.
pub fn runs(cmp: &ArmComparison) -> Result<ArmRuns<'_>, ReportError> {
    // A method that diverged before finishing a trial has nothing to plot.
    let runs = cmp
        .runs
        .iter()
        .filter(|r| !r.trials.is_empty())
        .map(|r| ArmMethodRun { method: r.method, trials: &r.trials, metrics: &r.metrics })
        .collect();
    ArmRuns::new(&cmp.arm.model_name, cmp.arm.names(), cmp.config.controller.trial_length, runs)
        .map_err(|e| ReportError::Figures { path: None, message: e.to_string() })
}

/// Write the report of `cmp` into `out`: `metrics.csv`, `tables.md`, and as `options` asks the figures
/// (`figures/*.png`) and the trajectory files (`trajectories/<method>.csv`); returns the files written.
pub fn write_outputs(cmp: &ArmComparison, out: &Path, options: OutputOptions) -> Result<Vec<PathBuf>, ReportError> {
    create(out)?;
    let mut written = Vec::new();
    for (name, text) in [("metrics.csv", metrics_csv(cmp)), ("tables.md", tables_md(cmp))] {
        let path = out.join(name);
        write(&path, text)?;
        written.push(path);
    }
    // Per method, the configuration it ran with, every value written out: edit and pass back.
    let configs = out.join("configs");
    create(&configs)?;
    for r in &cmp.runs {
        let path = configs.join(format!("{}.toml", r.method));
        let body = toml::to_string(&r.rerun_config(&cmp.config))
            .map_err(|e| ReportError::Toml { path: path.clone(), message: e.to_string() })?;
        let text = format!(
            "# {} as `arm-experiment` ran it on `{}`: the gains sized to the arm, the reference and the pulse per joint written\n\
             # out, `size_gains = false` so they run as they are. `arm-experiment --config THIS.toml` runs it again.\n{body}",
            r.method, cmp.arm.model_name
        );
        write(&path, text)?;
        written.push(path);
    }
    // Nothing to plot when every method diverged in its first trial: the tables say so.
    if cmp.runs.iter().all(|r| r.trials.is_empty()) {
        return Ok(written);
    }
    written.extend(
        fosmc_report::write_arm_files(out, &runs(cmp)?, options)
            .map_err(|e| ReportError::Figures { path: Some(out.to_path_buf()), message: e.to_string() })?,
    );
    Ok(written)
}
