//! CSV output. Floats are written in the shortest form that reads back to the same f64 (ryu), so the
//! files are exact and byte-identical from run to run.

use std::fs::File;
use std::io::{BufWriter, Write};
use std::path::Path;

use super::Comparison;
use fosmc::experiment::TrialRecord;

/// Columns of `metrics.csv`: one row per method, trial and joint (both 1-based).
pub const METRICS_HEADER: &str = "method,trial,joint,max_abs_e,max_abs_de,rmse_e,tv_u,hf_rms_u";
/// Columns of `step_metrics.csv`: one row per method and joint; an empty cell where a time is undefined.
pub const STEP_METRICS_HEADER: &str = "method,joint,overshoot_pct,rise_time_s,settling_time_s,rmse";
/// Columns of a trajectory file: one row per trial and sample.
pub const TRAJECTORY_HEADER: &str = "trial,t,q1,q2,dq1,dq2,qd1,qd2,e1,e2,de1,de2,s1,s2,u1,u2,f_hat1,f_hat2";

/// Append `v` in shortest round-trip form.
fn push_f64(line: &mut String, buf: &mut ryu::Buffer, v: f64) {
    line.push_str(buf.format(v));
}

fn push_opt(line: &mut String, buf: &mut ryu::Buffer, v: Option<f64>) {
    if let Some(v) = v {
        push_f64(line, buf, v);
    }
}

fn write_lines(path: &Path, header: &str, body: &str) -> std::io::Result<()> {
    let mut w = BufWriter::new(File::create(path)?);
    writeln!(w, "{header}")?;
    w.write_all(body.as_bytes())?;
    w.flush()
}

/// `metrics.csv`.
pub fn write_metrics(path: &Path, cmp: &Comparison) -> std::io::Result<()> {
    let mut body = String::new();
    let mut buf = ryu::Buffer::new();
    for r in &cmp.results {
        for (k, trial) in r.metrics.iter().enumerate() {
            for (j, m) in trial.iter().enumerate() {
                body.push_str(&format!("{},{},{}", r.method, k + 1, j + 1));
                for v in [m.max_abs_e, m.max_abs_de, m.rmse_e, m.tv_u, m.hf_rms_u] {
                    body.push(',');
                    push_f64(&mut body, &mut buf, v);
                }
                body.push('\n');
            }
        }
    }
    write_lines(path, METRICS_HEADER, &body)
}

/// `step_metrics.csv`.
pub fn write_step_metrics(path: &Path, cmp: &Comparison) -> std::io::Result<()> {
    let mut body = String::new();
    let mut buf = ryu::Buffer::new();
    for r in &cmp.results {
        for (j, m) in r.step_metrics.iter().enumerate() {
            body.push_str(&format!("{},{},", r.method, j + 1));
            push_f64(&mut body, &mut buf, m.overshoot_pct);
            body.push(',');
            push_opt(&mut body, &mut buf, m.rise_time);
            body.push(',');
            push_opt(&mut body, &mut buf, m.settling_time);
            body.push(',');
            push_f64(&mut body, &mut buf, m.rmse);
            body.push('\n');
        }
    }
    write_lines(path, STEP_METRICS_HEADER, &body)
}

/// A trajectory file: every sample of every trial (columns [`TRAJECTORY_HEADER`]).
pub fn write_trajectories(path: &Path, trials: &[TrialRecord]) -> std::io::Result<()> {
    let rows: usize = trials.iter().map(|t| t.samples.len()).sum();
    let mut body = String::with_capacity(rows * 300);
    let mut buf = ryu::Buffer::new();
    for tr in trials {
        let trial = tr.trial.to_string();
        for s in &tr.samples {
            body.push_str(&trial);
            for v in [
                s.t, s.q[0], s.q[1], s.dq[0], s.dq[1], s.qd[0], s.qd[1], s.e[0], s.e[1], s.de[0], s.de[1], s.s[0], s.s[1],
                s.u[0], s.u[1], s.f_hat[0], s.f_hat[1],
            ] {
                body.push(',');
                push_f64(&mut body, &mut buf, v);
            }
            body.push('\n');
        }
    }
    write_lines(path, TRAJECTORY_HEADER, &body)
}
