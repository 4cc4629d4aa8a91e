//! CSV output, streamed row by row into a `BufWriter` (no file is built in memory first). Floats are
//! written in the shortest form that reads back to the same f64 (zmij: the same digits as ryu, ~1.5×
//! faster on the trajectory files), so the files are exact and byte-identical from run to run.
//!
//! No field ever needs quoting (numbers and method names), so the rows are written directly rather
//! than through a general CSV writer: on `reproduce`'s 5.1 M trajectory cells the `csv` crate's
//! per-field checks cost about a fifth of the formatting.

use std::fs::File;
use std::io::{BufWriter, Write};
use std::path::Path;

use super::Comparison;
use fosmc::experiment::Trial;

/// Columns of `metrics.csv`: one row per method, trial and joint (both 1-based).
pub const METRICS_HEADER: &str = "method,trial,joint,max_abs_e,max_abs_de,rmse_e,tv_u,hf_rms_u";
/// Columns of `step_metrics.csv`: one row per method and joint; an empty cell where a time is undefined.
pub const STEP_METRICS_HEADER: &str = "method,joint,overshoot_pct,rise_time_s,settling_time_s,rmse";
/// Columns of a trajectory file: one row per trial and sample.
pub const TRAJECTORY_HEADER: &str = "trial,t,q1,q2,dq1,dq2,qd1,qd2,e1,e2,de1,de2,s1,s2,u1,u2,f_hat1,f_hat2";

/// Bytes of the buffer between the rows and the file.
const BUFFER: usize = 1 << 17;

/// A CSV file written row by row: cells separated by commas, rows ended by `\n`; floats in shortest
/// round-trip form. Cells must not contain commas, quotes or line breaks (none of ours do). A row is
/// gathered in a small buffer and handed to the file's buffer whole (a `write_all` per cell made the
/// copying cost as much as the formatting).
struct Rows {
    file: BufWriter<File>,
    row: Vec<u8>,
    /// Cells in `row` so far (an empty first cell leaves `row` empty, so the count is kept apart).
    cells: usize,
    floats: zmij::Buffer,
}

impl Rows {
    /// Create `path` and write the header line.
    fn create(path: &Path, header: &str) -> std::io::Result<Rows> {
        Rows::create_with(path, header.split(','))
    }

    /// Create `path` and write a header line of these column names.
    fn create_with<I: IntoIterator<Item = T>, T: AsRef<str>>(path: &Path, header: I) -> std::io::Result<Rows> {
        let mut rows = Rows {
            file: BufWriter::with_capacity(BUFFER, File::create(path)?),
            row: Vec::with_capacity(512),
            cells: 0,
            floats: zmij::Buffer::new(),
        };
        for cell in header {
            rows.text(cell.as_ref());
        }
        rows.end_row()?;
        Ok(rows)
    }

    #[inline]
    fn separate(&mut self) {
        if self.cells > 0 {
            self.row.push(b',');
        }
        self.cells += 1;
    }

    #[inline]
    fn text(&mut self, s: &str) {
        self.separate();
        self.row.extend_from_slice(s.as_bytes());
    }

    #[inline]
    fn float(&mut self, v: f64) {
        self.separate();
        self.row.extend_from_slice(self.floats.format(v).as_bytes());
    }

    /// A float cell through `cell`: the cached digits if `v` has the bits `cell` last formatted, else the
    /// formatted digits, then cached. Byte for byte what [`Rows::float`] writes.
    #[inline]
    fn float_cached(&mut self, v: f64, cell: &mut CachedCell) {
        let bits = v.to_bits();
        if cell.len == 0 || cell.bits != bits {
            let digits = self.floats.format(v).as_bytes();
            match cell.text.get_mut(..digits.len()) {
                Some(text) => {
                    text.copy_from_slice(digits);
                    (cell.bits, cell.len) = (bits, digits.len() as u8);
                }
                None => {
                    cell.len = 0;
                    return self.float(v);
                }
            }
        }
        self.separate();
        self.row.extend_from_slice(&cell.text[..cell.len as usize]);
    }

    /// An empty cell for `None`.
    fn optional(&mut self, v: Option<f64>) {
        match v {
            Some(v) => self.float(v),
            None => self.separate(),
        }
    }

    fn end_row(&mut self) -> std::io::Result<()> {
        self.row.push(b'\n');
        self.file.write_all(&self.row)?;
        self.row.clear();
        self.cells = 0;
        Ok(())
    }

    fn finish(self) -> std::io::Result<()> {
        self.file.into_inner().map_err(|e| e.into_error())?;
        Ok(())
    }
}

/// The digits of the float a column last held at one sample (`len == 0`: none yet): the trials of an
/// experiment share their time and reference columns bit for bit, so those are formatted once per sample,
/// not once per trial (3 of the 17 floats of a row; a file of ten trials then takes 0.86× the time).
#[derive(Clone, Copy, Default)]
struct CachedCell {
    bits: u64,
    len: u8,
    text: [u8; 32],
}

/// `metrics.csv`.
pub fn write_metrics(path: &Path, cmp: &Comparison) -> std::io::Result<()> {
    let mut rows = Rows::create(path, METRICS_HEADER)?;
    for r in &cmp.results {
        for (k, trial) in r.metrics.iter().enumerate() {
            for (j, m) in trial.iter().enumerate() {
                rows.text(r.method.name());
                rows.text(&(k + 1).to_string());
                rows.text(&(j + 1).to_string());
                for v in [m.max_abs_e, m.max_abs_de, m.rmse_e, m.tv_u, m.hf_rms_u] {
                    rows.float(v);
                }
                rows.end_row()?;
            }
        }
    }
    rows.finish()
}

/// `step_metrics.csv`.
pub fn write_step_metrics(path: &Path, cmp: &Comparison) -> std::io::Result<()> {
    let mut rows = Rows::create(path, STEP_METRICS_HEADER)?;
    for r in &cmp.results {
        for (j, m) in r.step_metrics.iter().enumerate() {
            rows.text(r.method.name());
            rows.text(&(j + 1).to_string());
            rows.float(m.overshoot_pct);
            rows.optional(m.rise_time);
            rows.optional(m.settling_time);
            rows.float(m.rmse);
            rows.end_row()?;
        }
    }
    rows.finish()
}

/// A trajectory file: every sample of every trial (columns [`TRAJECTORY_HEADER`]).
pub fn write_trajectories(path: &Path, trials: &[Trial]) -> std::io::Result<()> {
    write_trajectories_every(path, trials, 1)
}

/// A trajectory file with every `every`-th sample of each trial (samples 0, every, 2·every, ... of the
/// trial; `every` ≥ 1, 1 = all). The caller checks `every`; 0 is taken as 1.
pub fn write_trajectories_every(path: &Path, trials: &[Trial], every: usize) -> std::io::Result<()> {
    write_trials(Rows::create(path, TRAJECTORY_HEADER)?, trials, every, false)
}

/// An n-joint arm's trajectory file: every sample of every trial, columns `header`
/// ([`crate::arm::trajectory_header`]: trial, t, then each quantity over the joints). The trials' sizes
/// are the ones [`crate::arm::ArmRuns::new`] checked.
pub fn write_arm_trajectories(path: &Path, header: &[String], trials: &[Trial]) -> std::io::Result<()> {
    write_trials(Rows::create_with(path, header)?, trials, 1, true)
}

/// The rows of a trajectory file: per sample the trial, t, then q, q̇, q_d, e, ė, s, u, f̂, and with
/// `demanded` the demanded torque, each over the joints.
fn write_trials(mut rows: Rows, trials: &[Trial], every: usize, demanded: bool) -> std::io::Result<()> {
    let every = every.max(1);
    // The time and reference cells of each sample index (t, then q_d of each joint), reused while their
    // bits repeat from trial to trial.
    let joints = trials.first().map_or(0, |t| t.qd.len());
    let longest = trials.iter().map(Trial::len).max().unwrap_or(0);
    let mut cached = vec![vec![CachedCell::default(); 1 + joints]; longest.div_ceil(every)];
    for tr in trials {
        let trial = tr.trial.to_string();
        for (i, cells) in (0..tr.len()).step_by(every).zip(cached.iter_mut()) {
            rows.text(&trial);
            rows.float_cached(tr.t[i], &mut cells[0]);
            for group in [&tr.q, &tr.dq] {
                for joint in group {
                    rows.float(joint[i]);
                }
            }
            for (joint, cell) in tr.qd.iter().zip(&mut cells[1..]) {
                rows.float_cached(joint[i], cell);
            }
            for group in [&tr.e, &tr.de, &tr.s, &tr.u, &tr.f_hat] {
                for joint in group {
                    rows.float(joint[i]);
                }
            }
            if demanded {
                for joint in &tr.u_demanded {
                    rows.float(joint[i]);
                }
            }
            rows.end_row()?;
        }
    }
    rows.finish()
}

#[cfg(test)]
mod tests {
    use super::{CachedCell, Rows};

    /// Cells keep their columns whatever they hold: an empty first cell, text, floats (shortest
    /// round-trip form, the special values as std prints them), a row per line.
    #[test]
    fn rows_keep_their_columns() {
        let dir = tempfile::tempdir().unwrap();
        let path = dir.path().join("t.csv");
        let mut rows = Rows::create(&path, "a,b,c,d").unwrap();
        rows.optional(None);
        rows.text("x");
        rows.float(0.1);
        rows.float(-1e-7);
        rows.end_row().unwrap();
        rows.float(f64::NAN);
        rows.float(f64::NEG_INFINITY);
        rows.optional(Some(2.5));
        rows.optional(None);
        rows.end_row().unwrap();
        rows.finish().unwrap();
        assert_eq!(std::fs::read_to_string(&path).unwrap(), "a,b,c,d\n,x,0.1,-1e-7\nNaN,-inf,2.5,\n");
    }

    /// A cached cell writes what `float` writes: again for the same bits, anew for other bits (0.0 and
    /// -0.0 differ only in the sign bit), NaN included.
    #[test]
    fn cached_cells_write_what_float_writes() {
        let dir = tempfile::tempdir().unwrap();
        let (cached, plain) = (dir.path().join("c.csv"), dir.path().join("p.csv"));
        let values = [0.1, 0.1, 0.0, -0.0, -0.0, f64::NAN, f64::NAN, -2.2250738585072014e-308, 1.0, 1.0];
        let mut a = Rows::create(&cached, "x").unwrap();
        let mut b = Rows::create(&plain, "x").unwrap();
        let mut cell = CachedCell::default();
        for v in values {
            a.text("k");
            a.float_cached(v, &mut cell);
            a.end_row().unwrap();
            b.text("k");
            b.float(v);
            b.end_row().unwrap();
        }
        a.finish().unwrap();
        b.finish().unwrap();
        let text = std::fs::read_to_string(&cached).unwrap();
        assert_eq!(text, std::fs::read_to_string(&plain).unwrap());
        assert!(
            text.contains("k,-0.0\n") && text.contains("k,0.0\n") && text.contains("k,-2.2250738585072014e-308\n"),
            "{text}"
        );
    }
}
