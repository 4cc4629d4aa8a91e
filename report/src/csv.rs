//! CSV output, streamed through the `csv` crate into a `BufWriter` (no file is built in memory first).
//! Floats are written in the shortest form that reads back to the same f64 (ryu), so the files are exact
//! and byte-identical from run to run.

use std::fs::File;
use std::io::BufWriter;
use std::path::Path;

use super::Comparison;
use fosmc::experiment::arm::ArmTrial;
use fosmc::experiment::TrialRecord;

/// Columns of `metrics.csv`: one row per method, trial and joint (both 1-based).
pub const METRICS_HEADER: &str = "method,trial,joint,max_abs_e,max_abs_de,rmse_e,tv_u,hf_rms_u";
/// Columns of `step_metrics.csv`: one row per method and joint; an empty cell where a time is undefined.
pub const STEP_METRICS_HEADER: &str = "method,joint,overshoot_pct,rise_time_s,settling_time_s,rmse";
/// Columns of a trajectory file: one row per trial and sample.
pub const TRAJECTORY_HEADER: &str = "trial,t,q1,q2,dq1,dq2,qd1,qd2,e1,e2,de1,de2,s1,s2,u1,u2,f_hat1,f_hat2";

/// Bytes of the buffer between the CSV writer and the file.
const BUFFER: usize = 1 << 17;

/// A CSV writer whose records are written field by field; floats in shortest round-trip form.
struct Rows {
    csv: ::csv::Writer<BufWriter<File>>,
    ryu: ryu::Buffer,
}

impl Rows {
    /// Create `path` and write the header line.
    fn create(path: &Path, header: &str) -> std::io::Result<Rows> {
        Rows::create_with(path, header.split(','))
    }

    /// Create `path` and write a header line of these column names.
    fn create_with<I: IntoIterator<Item = T>, T: AsRef<[u8]>>(path: &Path, header: I) -> std::io::Result<Rows> {
        let file = BufWriter::with_capacity(BUFFER, File::create(path)?);
        // No field ever needs quoting (numbers and method names), so the writer skips the check.
        let mut csv = ::csv::WriterBuilder::new().has_headers(false).quote_style(::csv::QuoteStyle::Never).from_writer(file);
        csv.write_record(header)?;
        Ok(Rows { csv, ryu: ryu::Buffer::new() })
    }

    fn text(&mut self, s: &str) -> std::io::Result<()> {
        Ok(self.csv.write_field(s)?)
    }

    fn float(&mut self, v: f64) -> std::io::Result<()> {
        Ok(self.csv.write_field(self.ryu.format(v))?)
    }

    /// An empty cell for `None`.
    fn optional(&mut self, v: Option<f64>) -> std::io::Result<()> {
        match v {
            Some(v) => self.float(v),
            None => self.text(""),
        }
    }

    fn end_row(&mut self) -> std::io::Result<()> {
        Ok(self.csv.write_record(None::<&[u8]>)?)
    }

    fn finish(self) -> std::io::Result<()> {
        let file = self.csv.into_inner().map_err(|e| std::io::Error::other(e.to_string()))?;
        file.into_inner().map_err(|e| e.into_error())?;
        Ok(())
    }
}

/// `metrics.csv`.
pub fn write_metrics(path: &Path, cmp: &Comparison) -> std::io::Result<()> {
    let mut rows = Rows::create(path, METRICS_HEADER)?;
    for r in &cmp.results {
        for (k, trial) in r.metrics.iter().enumerate() {
            for (j, m) in trial.iter().enumerate() {
                rows.text(r.method.name())?;
                rows.text(&(k + 1).to_string())?;
                rows.text(&(j + 1).to_string())?;
                for v in [m.max_abs_e, m.max_abs_de, m.rmse_e, m.tv_u, m.hf_rms_u] {
                    rows.float(v)?;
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
            rows.text(r.method.name())?;
            rows.text(&(j + 1).to_string())?;
            rows.float(m.overshoot_pct)?;
            rows.optional(m.rise_time)?;
            rows.optional(m.settling_time)?;
            rows.float(m.rmse)?;
            rows.end_row()?;
        }
    }
    rows.finish()
}

/// A trajectory file: every sample of every trial (columns [`TRAJECTORY_HEADER`]).
pub fn write_trajectories(path: &Path, trials: &[TrialRecord]) -> std::io::Result<()> {
    write_trajectories_every(path, trials, 1)
}

/// A trajectory file with every `every`-th sample of each trial (samples 0, every, 2·every, ... of the
/// trial; `every` ≥ 1, 1 = all). The caller checks `every`; 0 is taken as 1.
pub fn write_trajectories_every(path: &Path, trials: &[TrialRecord], every: usize) -> std::io::Result<()> {
    let mut rows = Rows::create(path, TRAJECTORY_HEADER)?;
    for tr in trials {
        let trial = tr.trial.to_string();
        for s in tr.samples.iter().step_by(every.max(1)) {
            rows.text(&trial)?;
            for v in [
                s.t, s.q[0], s.q[1], s.dq[0], s.dq[1], s.qd[0], s.qd[1], s.e[0], s.e[1], s.de[0], s.de[1], s.s[0], s.s[1],
                s.u[0], s.u[1], s.f_hat[0], s.f_hat[1],
            ] {
                rows.float(v)?;
            }
            rows.end_row()?;
        }
    }
    rows.finish()
}

/// An n-joint arm's trajectory file: every sample of every trial, columns `header`
/// ([`crate::arm::trajectory_header`]: trial, t, then each quantity over the joints). The trials' sizes
/// are the ones [`crate::arm::ArmRuns::new`] checked.
pub fn write_arm_trajectories(path: &Path, header: &[String], trials: &[ArmTrial]) -> std::io::Result<()> {
    let mut rows = Rows::create_with(path, header)?;
    for tr in trials {
        let trial = tr.trial.to_string();
        for (i, &t) in tr.t.iter().enumerate() {
            rows.text(&trial)?;
            rows.float(t)?;
            for group in [&tr.q, &tr.dq, &tr.qd, &tr.e, &tr.de, &tr.s, &tr.u, &tr.f_hat] {
                for joint in group {
                    rows.float(joint[i])?;
                }
            }
            rows.end_row()?;
        }
    }
    rows.finish()
}
