//! Running a sweep on all cores into an output directory.

use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicBool, Ordering};

use fosmc::error::Result;

use super::rows::{format_block, header, run_one, RunOutcome};
use super::spec::SweepSpec;
use super::store::{write_atomically, RunsStore, RUNS_FILE};
use super::summary;
use crate::pool::run_parallel_on;

/// How to run a sweep.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct SweepOptions {
    /// Worker threads (each run is sequential on one of them); 0 = as many as the machine has.
    pub threads: usize,
    /// Draw the robustness maps (needs the `figures` feature; ignored without it).
    pub maps: bool,
}

impl Default for SweepOptions {
    fn default() -> Self {
        SweepOptions { threads: 0, maps: true }
    }
}

/// What a finished sweep did.
#[derive(Debug, Clone)]
pub struct SweepResult {
    /// Every run's outcome, in run order.
    pub outcomes: Vec<RunOutcome>,
    /// Runs computed by this call (the others were found finished in the directory).
    pub computed: usize,
    /// Files written: `runs.csv`, `summary.md`, the maps.
    pub written: Vec<PathBuf>,
}

/// Resolve a thread count: 0 means all cores.
pub fn thread_count(threads: usize) -> usize {
    if threads > 0 {
        threads
    } else {
        std::thread::available_parallelism().map_or(1, |n| n.get())
    }
}

/// Run every run of `spec` not yet finished in `out`, appending each to `out/runs.csv` as it finishes,
/// then sort the file and write `summary.md` (and the maps). `progress(done, total)` is called at the
/// start and after every run.
pub fn run_sweep(
    spec: &SweepSpec,
    out: &Path,
    options: SweepOptions,
    progress: &(dyn Fn(usize, usize) + Sync),
) -> Result<SweepResult> {
    let (store, done) = RunsStore::open(out, spec)?;
    let finished: std::collections::HashSet<usize> = done.iter().map(|o| o.run).collect();
    let pending: Vec<usize> = (0..spec.run_count()).filter(|id| !finished.contains(id)).collect();
    let total = spec.run_count();
    let counter = std::sync::atomic::AtomicUsize::new(finished.len());
    progress(finished.len(), total);
    let failed = AtomicBool::new(false);
    let results = run_parallel_on(thread_count(options.threads), pending.len(), |i| {
        if failed.load(Ordering::Relaxed) {
            return Ok(());
        }
        let run = spec.run(pending[i]).expect("pending ids are runs of the spec");
        let outcome = run_one(&run).and_then(|o| store.append(&format_block(&run, &o)));
        if outcome.is_err() {
            failed.store(true, Ordering::Relaxed);
        }
        progress(counter.fetch_add(1, Ordering::Relaxed) + 1, total);
        outcome
    });
    results.into_iter().collect::<Result<Vec<()>>>()?;
    let (outcomes, written) = finish(spec, store, out, options.maps)?;
    Ok(SweepResult { outcomes, computed: pending.len(), written })
}

/// Close a sweep whose runs are all in `store` (see [`RunsStore::finish`]), write `summary.md` and,
/// with `maps` and the `figures` feature, the maps. Returns the outcomes in run order and the files.
pub fn finish(spec: &SweepSpec, store: RunsStore, out: &Path, maps: bool) -> Result<(Vec<RunOutcome>, Vec<PathBuf>)> {
    let outcomes = store.finish(spec)?;
    let mut written = vec![out.join(RUNS_FILE)];
    let summary_path = out.join("summary.md");
    write_atomically(&summary_path, summary::render(spec, &outcomes).as_bytes())?;
    written.push(summary_path);
    #[cfg(feature = "figures")]
    if maps {
        written.extend(super::maps::draw_all(spec, &outcomes, &out.join("maps"))?);
    }
    #[cfg(not(feature = "figures"))]
    let _ = maps;
    Ok((outcomes, written))
}

/// Run every run of `spec` on `threads` threads (0 = all cores) without a directory: the text
/// `runs.csv` would have, byte for byte.
pub fn run_in_memory(spec: &SweepSpec, threads: usize) -> Result<String> {
    let blocks = run_parallel_on(thread_count(threads), spec.run_count(), |id| {
        let run = spec.run(id).expect("ids below run_count are runs");
        run_one(&run).map(|o| format_block(&run, &o))
    });
    let mut text = header(spec) + "\n";
    for b in blocks {
        text.push_str(&b?);
    }
    Ok(text)
}
