//! The `reproduce` command: run the paper's comparison and write `tables.md`, the CSV files and the
//! figures (SPEC §4). The library API is [`Comparison::run`] plus the writers; [`reproduce`] does both.

mod config;
pub mod csv;
pub mod figures;
pub mod paper;
mod run;
pub mod tables;
pub mod verdict;

use std::path::{Path, PathBuf};

pub use config::{ReproduceConfig, StepTestConfig};
pub use run::{Comparison, MethodResult};

use crate::error::Result;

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
    std::thread::scope(|s| -> Result<()> {
        let trajectories = s.spawn(|| -> Result<Vec<PathBuf>> {
            if !options.trajectories {
                return Ok(Vec::new());
            }
            let dir = out.join("trajectories");
            std::fs::create_dir_all(&dir)?;
            let mut files = Vec::new();
            for r in &cmp.results {
                let p = dir.join(format!("{}.csv", r.method));
                csv::write_trajectories(&p, &r.tracking.trials)?;
                files.push(p);
                let p = dir.join(format!("step_{}.csv", r.method));
                csv::write_trajectories(&p, &r.step.trials)?;
                files.push(p);
            }
            Ok(files)
        });
        if options.figures {
            let dir = out.join("figures");
            std::fs::create_dir_all(&dir)?;
            written.extend(figures::write_all(&dir, cmp)?);
        }
        written.extend(trajectories.join().expect("trajectory writer does not panic")?);
        Ok(())
    })?;
    Ok(written)
}

/// Run the comparison and write its outputs.
pub fn reproduce(config: &ReproduceConfig, out: &Path, options: OutputOptions, progress: &(dyn Fn() + Sync)) -> Result<Comparison> {
    let cmp = Comparison::run(config, progress)?;
    write_outputs(out, &cmp, options)?;
    Ok(cmp)
}
