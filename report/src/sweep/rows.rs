//! One run's result and its rows of `runs.csv`: formatting (one block of lines per run) and parsing
//! back (to resume a sweep, to summarise it, and for the Python module).

use fosmc::controller::Method;
use fosmc::error::{Error, Result};
use fosmc::experiment::Experiment;
use fosmc::metrics::TrialMetrics;
use toml::Value;

use super::path::cell;
use super::spec::{Run, SweepSpec};

/// The prefix and trial count of the run whose lines are being read (computed once per run).
struct Expected {
    run: usize,
    prefix: String,
    trials: usize,
}

/// Metric columns, named and computed as in `metrics.csv`.
pub const METRIC_COLUMNS: [&str; 5] = ["max_abs_e", "max_abs_de", "rmse_e", "tv_u", "hf_rms_u"];

/// Where a run went non-finite.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Divergence {
    /// The trial (1-based) in which it happened.
    pub trial: usize,
    /// Trial-local time \[s\] of the sample where a state or torque became non-finite.
    pub time: f64,
}

/// What one run measured: per finished trial both joints' metrics, and the divergence if any.
#[derive(Debug, Clone, PartialEq)]
pub struct RunOutcome {
    /// Id of the run.
    pub run: usize,
    /// Metrics of every finished trial, per joint.
    pub trials: Vec<[TrialMetrics; 2]>,
    /// Set when the run stopped on a non-finite state or torque.
    pub diverged: Option<Divergence>,
}

impl RunOutcome {
    /// The score of the robustness maps and the summary: last finished trial's max|e|, the larger of the
    /// two joints; `None` for a diverged run.
    pub fn last_max_abs_e(&self) -> Option<f64> {
        match (self.diverged, self.trials.last()) {
            (None, Some(m)) => Some(m[0].max_abs_e.max(m[1].max_abs_e)),
            _ => None,
        }
    }
}

/// Run the tracking experiment of `run`, sequentially. A non-finite state or torque ends the run as a
/// [`Divergence`]; any other error (none can happen after the spec's validation) is returned.
pub fn run_one(run: &Run) -> Result<RunOutcome> {
    let experiment = run.config.tracking(run.method);
    let duration = experiment.controller.trial_length;
    let mut trials = Vec::with_capacity(experiment.trials);
    let result =
        Experiment::for_each_trial(&experiment, |t| trials.push([t.metrics(0, duration), t.metrics(1, duration)]));
    let diverged = match result {
        Ok(()) => None,
        Err(Error::NonFinite { time, .. }) => Some(Divergence { trial: trials.len() + 1, time }),
        Err(e) => return Err(e),
    };
    Ok(RunOutcome { run: run.id, trials, diverged })
}

/// The header line of `runs.csv` (without the line break).
pub fn header(spec: &SweepSpec) -> String {
    let mut cols = vec!["run".to_string(), "method".to_string()];
    cols.extend(spec.columns().iter().map(|c| cell(&toml::Value::String(c.clone()))));
    cols.extend(["trial", "joint"].map(String::from));
    cols.extend(METRIC_COLUMNS.map(String::from));
    cols.push("diverged_at".into());
    cols.join(",")
}

/// `run,method,<values>,` — the part of every line of a run that does not depend on its outcome.
pub fn prefix(id: usize, method: Method, values: &[Value]) -> String {
    let mut line = format!("{id},{method},");
    for v in values {
        line.push_str(&cell(v));
        line.push(',');
    }
    line
}

/// The block of lines of one run, each ending in a line break: one per finished trial and joint, then
/// for a diverged run one line with the diverging trial, an empty joint, empty metrics and `diverged_at`.
pub fn format_block(run: &Run, outcome: &RunOutcome) -> String {
    let prefix = prefix(run.id, run.method, &run.values);
    let mut buf = zmij::Buffer::new();
    let mut out = String::new();
    for (k, trial) in outcome.trials.iter().enumerate() {
        for (j, m) in trial.iter().enumerate() {
            out.push_str(&format!("{prefix}{},{}", k + 1, j + 1));
            for v in [m.max_abs_e, m.max_abs_de, m.rmse_e, m.tv_u, m.hf_rms_u] {
                out.push(',');
                out.push_str(buf.format(v));
            }
            out.push_str(",\n");
        }
    }
    if let Some(d) = outcome.diverged {
        out.push_str(&format!("{prefix}{},,,,,,,{}\n", d.trial, buf.format(d.time)));
    }
    out
}

fn parse_f64(s: &str, line: usize) -> Result<f64> {
    s.parse().map_err(|_| Error::Config(format!("runs.csv line {line}: `{s}` is not a number")))
}

/// One parsed line: run id, trial, joint (empty on a divergence line), metrics or divergence time.
struct Line {
    run: usize,
    trials: usize,
    trial: usize,
    joint: Option<usize>,
    metrics: Option<TrialMetrics>,
    diverged_at: Option<f64>,
}

fn parse_line(spec: &SweepSpec, text: &str, number: usize, expected: &mut Option<Expected>) -> Result<Line> {
    let bad = |why: &str| Error::Config(format!("runs.csv line {number}: {why}: {text}"));
    let run: usize = text.split(',').next().and_then(|r| r.parse().ok()).ok_or_else(|| bad("no run id"))?;
    if expected.as_ref().is_none_or(|e| e.run != run) {
        let (method, point) = spec.method_and_point(run).ok_or_else(|| bad("run id beyond the sweep"))?;
        let values = spec.point_values(point);
        *expected = Some(Expected { run, prefix: prefix(run, method, &values), trials: spec.trials_at(&values) });
    }
    let exp = expected.as_ref().expect("set above");
    let rest = text.strip_prefix(&exp.prefix).ok_or_else(|| bad("method or axis values differ from the spec"))?;
    let cells: Vec<&str> = rest.split(',').collect();
    let [trial, joint, metrics @ .., diverged] = cells.as_slice() else { return Err(bad("wrong number of cells")) };
    if metrics.len() != METRIC_COLUMNS.len() {
        return Err(bad("wrong number of cells"));
    }
    let trial = trial.parse().map_err(|_| bad("bad trial"))?;
    if joint.is_empty() {
        if metrics.iter().any(|m| !m.is_empty()) || diverged.is_empty() {
            return Err(bad("a divergence line has empty metrics and a diverged_at time"));
        }
        return Ok(Line {
            run,
            trials: exp.trials,
            trial,
            joint: None,
            metrics: None,
            diverged_at: Some(parse_f64(diverged, number)?),
        });
    }
    let v = metrics.iter().map(|m| parse_f64(m, number)).collect::<Result<Vec<_>>>()?;
    let m = TrialMetrics { max_abs_e: v[0], max_abs_de: v[1], rmse_e: v[2], tv_u: v[3], hf_rms_u: v[4] };
    let joint = joint.parse().map_err(|_| bad("bad joint"))?;
    Ok(Line { run, trials: exp.trials, trial, joint: Some(joint), metrics: Some(m), diverged_at: None })
}

/// A run's block found in a file: its outcome and the byte range of its lines.
pub struct Block {
    /// What the lines say.
    pub outcome: RunOutcome,
    /// Byte offset of the block's first line.
    pub start: usize,
    /// Byte offset just past its last line break.
    pub end: usize,
    /// Whether the block is a whole row set (every trial, or the trials up to a divergence line).
    pub complete: bool,
    awaiting_joint2: bool,
}

impl Block {
    /// Add one line; `false` if it does not continue the block in order.
    fn push(&mut self, line: &Line) -> bool {
        let done = self.outcome.trials.len();
        match (line.joint, line.metrics, line.diverged_at) {
            (Some(1), Some(m), None) if !self.complete && !self.awaiting_joint2 && line.trial == done + 1 => {
                self.outcome.trials.push([m, m]);
                self.awaiting_joint2 = true;
            }
            (Some(2), Some(m), None) if self.awaiting_joint2 && line.trial == done => {
                self.outcome.trials[done - 1][1] = m;
                self.awaiting_joint2 = false;
                self.complete = done == line.trials;
            }
            (None, None, Some(time)) if !self.complete && !self.awaiting_joint2 && line.trial == done + 1 => {
                self.outcome.diverged = Some(Divergence { trial: line.trial, time });
                self.complete = true;
            }
            _ => return false,
        }
        true
    }
}

/// Parse the body of `runs.csv` (the text after the header, which starts at byte `offset` of the file)
/// into blocks of consecutive lines of the same run. Every line is checked against the spec (run id,
/// method, axis values). A last line without its line break (a torn write) is ignored. A block is
/// complete when it holds trials 1..=T with joints 1, 2 in order, or the trials before a divergence line.
pub fn parse_blocks(spec: &SweepSpec, body: &str, offset: usize) -> Result<Vec<Block>> {
    let mut expected = None;
    let mut blocks: Vec<Block> = Vec::new();
    let mut pos = 0;
    let mut number = 2;
    while let Some(len) = body[pos..].find('\n') {
        let text = &body[pos..pos + len];
        let line = parse_line(spec, text, number, &mut expected)?;
        let (start, end) = (offset + pos, offset + pos + len + 1);
        if blocks.last().is_none_or(|b| b.outcome.run != line.run) {
            if blocks.iter().any(|b| b.outcome.run == line.run) {
                return Err(Error::Config(format!("runs.csv line {number}: run {} appears twice", line.run)));
            }
            let outcome = RunOutcome { run: line.run, trials: Vec::new(), diverged: None };
            blocks.push(Block { outcome, start, end, complete: false, awaiting_joint2: false });
        }
        let block = blocks.last_mut().expect("pushed above");
        if !block.push(&line) {
            return Err(Error::Config(format!("runs.csv line {number}: out of order in run {}: {text}", line.run)));
        }
        block.end = end;
        pos += len + 1;
        number += 1;
    }
    Ok(blocks)
}
