//! `runs.csv` on disk, resumable and loss-free.
//!
//! Each finished run's lines are appended as one block with a single write and flushed, so after a kill
//! (even `kill -9` in the middle of a write) the file is a header, whole blocks, and at most one torn
//! block at the end. Opening the directory again truncates that tail and reports the finished runs, so a
//! rerun computes only the rest. [`RunsStore::finish`] leaves the blocks sorted by run id (rewriting the
//! file through a temporary and a rename when they were appended out of order), which makes the final
//! file byte-identical however often the sweep was interrupted and however many threads wrote it.
//! `sweep.toml` beside it holds the canonical spec; a rerun with a different spec is refused.

use std::fs::{File, OpenOptions};
use std::io::Write;
use std::path::{Path, PathBuf};
use std::sync::Mutex;

use fosmc::error::{Error, Result};

use super::rows::{header, parse_blocks, Block, RunOutcome};
use super::spec::SweepSpec;

/// Name of the results file inside the output directory.
pub const RUNS_FILE: &str = "runs.csv";
/// Name of the canonical spec kept beside it.
pub const SPEC_FILE: &str = "sweep.toml";

/// An open `runs.csv` that finished runs are appended to.
pub struct RunsStore {
    path: PathBuf,
    file: Mutex<File>,
}

/// Write `text` to `path` through a temporary file and a rename, so that `path` is never half-written.
pub fn write_atomically(path: &Path, text: &[u8]) -> Result<()> {
    let tmp = path.with_extension("tmp");
    let mut f = File::create(&tmp)?;
    f.write_all(text)?;
    f.sync_all()?;
    std::fs::rename(&tmp, path)?;
    Ok(())
}

/// Parse a whole `runs.csv` text (header and blocks) of `spec`.
pub fn read_blocks(spec: &SweepSpec, text: &str) -> Result<Vec<Block>> {
    let head = header(spec);
    let body = text.strip_prefix(&head).and_then(|t| t.strip_prefix('\n')).ok_or_else(|| {
        Error::Config(format!("{RUNS_FILE}: the header differs from this sweep's: expected `{head}`"))
    })?;
    parse_blocks(spec, body, head.len() + 1)
}

impl RunsStore {
    /// Open (or start) the sweep in `dir`. Returns the store and the outcomes of the runs already
    /// finished there; a torn tail is cut off. Refuses a directory that holds another sweep.
    pub fn open(dir: &Path, spec: &SweepSpec) -> Result<(RunsStore, Vec<RunOutcome>)> {
        std::fs::create_dir_all(dir)?;
        let canonical = spec.canonical_toml();
        let spec_path = dir.join(SPEC_FILE);
        match std::fs::read_to_string(&spec_path) {
            Ok(old) if old != canonical => {
                return Err(Error::Config(format!(
                    "{} holds a different sweep (see {}): use another output directory, or remove it to start over",
                    dir.display(),
                    spec_path.display()
                )))
            }
            Ok(_) => {}
            Err(_) => write_atomically(&spec_path, canonical.as_bytes())?,
        }
        let path = dir.join(RUNS_FILE);
        let head = header(spec);
        let text = std::fs::read_to_string(&path).unwrap_or_default();
        let mut done = Vec::new();
        if text.len() <= head.len() {
            // Missing, empty, or torn inside the header: start the file.
            write_atomically(&path, format!("{head}\n").as_bytes())?;
        } else {
            let blocks = read_blocks(spec, &text)?;
            let mut keep = head.len() + 1;
            let count = blocks.len();
            for (i, b) in blocks.into_iter().enumerate() {
                if !b.complete {
                    if i + 1 != count {
                        return Err(Error::Config(format!(
                            "{RUNS_FILE}: run {} is incomplete before the end of the file",
                            b.outcome.run
                        )));
                    }
                    break;
                }
                keep = b.end;
                done.push(b.outcome);
            }
            if keep < text.len() {
                OpenOptions::new().write(true).open(&path)?.set_len(keep as u64)?;
            }
        }
        let file = OpenOptions::new().append(true).open(&path)?;
        Ok((RunsStore { path, file: Mutex::new(file) }, done))
    }

    /// Append one run's block with a single write and flush it.
    pub fn append(&self, block: &str) -> Result<()> {
        let mut f = self.file.lock().map_err(|_| Error::Io("runs.csv writer poisoned".into()))?;
        f.write_all(block.as_bytes())?;
        f.flush()?;
        Ok(())
    }

    /// Check that every run of `spec` is in the file exactly once, sort the blocks by run id (atomic
    /// rewrite, only if needed) and return the outcomes in run order.
    pub fn finish(self, spec: &SweepSpec) -> Result<Vec<RunOutcome>> {
        drop(self.file);
        let text = std::fs::read_to_string(&self.path)?;
        let mut blocks = read_blocks(spec, &text)?;
        if blocks.len() != spec.run_count() || blocks.iter().any(|b| !b.complete) {
            return Err(Error::Config(format!(
                "{RUNS_FILE}: {} complete runs of {}",
                blocks.iter().filter(|b| b.complete).count(),
                spec.run_count()
            )));
        }
        if blocks.windows(2).any(|w| w[0].outcome.run > w[1].outcome.run) {
            blocks.sort_by_key(|b| b.outcome.run);
            let mut sorted = String::with_capacity(text.len());
            sorted.push_str(&text[..header(spec).len() + 1]);
            for b in &blocks {
                sorted.push_str(&text[b.start..b.end]);
            }
            write_atomically(&self.path, sorted.as_bytes())?;
        }
        Ok(blocks.into_iter().map(|b| b.outcome).collect())
    }
}
