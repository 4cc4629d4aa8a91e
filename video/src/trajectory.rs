//! The trajectory CSV files the project writes, read for an MJCF arm's joints:
//!
//! - `fosmc reproduce`'s and `fosmc simulate`'s `trajectories/<method>.csv` (`trial,t,q1,q2,…,qd1,qd2,…,e1,e2,…`),
//! - `arm-experiment`'s `trajectories/<method>.csv` (`trial,t,q_<joint>,…,qd_<joint>,…,e_<joint>,…`),
//! - fmpy's result of the FMU pair (`"time","q1",…`, quoted names; `trial` and `e1…` when the controller's
//!   outputs were recorded).
//!
//! Joint i (1-based, MJCF name `j`) is column `q_j` or `qi`; the same for `qd` and `e`. The time column is
//! `t` or `time`. A file with a `trial` column is split into its trials (each timed from its first sample);
//! without one, the whole file is one run.

use std::path::{Path, PathBuf};

/// Why a trajectory file cannot be read: the file, line, column and value at fault.
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum TrajectoryError {
    #[error("cannot read the trajectory {}: {source}", path.display())]
    Read { path: PathBuf, source: std::io::Error },
    /// An error of the file's text ([`parse_csv`]), with the file it is in.
    #[error("{}: {source}", path.display())]
    InFile { path: PathBuf, source: Box<TrajectoryError> },
    #[error("the file is empty: expected a header line (trial,t,q1,…)")]
    Empty,
    #[error("no time column: expected `t` or `time` in the header `{header}`")]
    NoTime { header: String },
    /// No `q_<name>` nor `q<joint>` column for the (1-based) joint `joint`.
    #[error(
        "no position column for joint {joint} `{name}`: expected `q_{name}` or `q{joint}` in the header `{header}`"
    )]
    NoPosition { joint: usize, name: String, header: String },
    #[error("line {line}: column `{column}` is `{cell}`, expected a number")]
    NotANumber { line: usize, column: String, cell: String },
    #[error("line {line}: {cells} cells, expected {expected} (as in the header)")]
    CellCount { line: usize, cells: usize, expected: usize },
    #[error("line {line}: column `{column}` is {value}, expected a finite number")]
    NotFinite { line: usize, column: String, value: f64 },
    #[error("line {line}: the time `{column}` is {value}, expected a finite number")]
    TimeNotFinite { line: usize, column: String, value: f64 },
    #[error("line {line}: trial is {value}, expected an integer")]
    TrialNotInteger { line: usize, value: f64 },
    #[error("line {line}: the time {t} goes back (the sample before is at {previous})")]
    TimeGoesBack { line: usize, t: f64, previous: f64 },
    #[error("the file has a header and no sample")]
    NoSample,
}

/// One trial (or the whole run of a file without a `trial` column): its samples, in file order.
#[derive(Debug, Clone)]
pub struct Segment {
    /// The trial number of the file's `trial` column; `None` for a file without one.
    pub trial: Option<i64>,
    /// 0-based data row (after the header) of each sample.
    pub rows: Vec<usize>,
    /// Time since the segment's first sample \[s\].
    pub t: Vec<f64>,
    /// Joint positions, one `Vec` per sample, in the MJCF arm's joint order.
    pub q: Vec<Vec<f64>>,
    /// The reference q_d per sample: the `qd` columns, or q + e when only `e` was recorded.
    pub qd: Option<Vec<Vec<f64>>>,
    /// The tracking error e = q_d − q per sample: the `e` columns, or q_d − q.
    pub e: Option<Vec<Vec<f64>>>,
}

impl Segment {
    /// The segment's length \[s\]: from its first sample to one sample time past its last (a trial of
    /// N samples at dt lasts N·dt, SPEC §1), 0 for a single sample.
    pub fn duration(&self) -> f64 {
        match self.t.len() {
            0 | 1 => 0.0,
            n => self.t[n - 1] + (self.t[n - 1] - self.t[0]) / (n - 1) as f64,
        }
    }

    /// The sample shown at time `tau` since the segment's start: the last one at or before it (the
    /// samples are a zero-order hold of the run, as the controller's are).
    pub fn sample_at(&self, tau: f64) -> usize {
        // A frame's time k/fps may land a rounding error short of a sample's time k·dt.
        let slack = 1e-9 * (1.0 + tau.abs());
        self.t.partition_point(|&t| t <= tau + slack).saturating_sub(1)
    }
}

/// A trajectory file read for an arm.
#[derive(Debug, Clone)]
pub struct Trajectory {
    pub segments: Vec<Segment>,
}

/// A cell's text without the quotes a CSV writer may put around a name.
fn unquote(cell: &str) -> &str {
    let c = cell.trim();
    c.strip_prefix('"').and_then(|c| c.strip_suffix('"')).unwrap_or(c)
}

/// Read `path` for the joints `joints` (MJCF names, in the arm's order).
pub fn read_csv(path: &Path, joints: &[String]) -> Result<Trajectory, TrajectoryError> {
    let text =
        std::fs::read_to_string(path).map_err(|source| TrajectoryError::Read { path: path.to_path_buf(), source })?;
    parse_csv(&text, joints).map_err(|e| TrajectoryError::InFile { path: path.to_path_buf(), source: Box::new(e) })
}

/// [`read_csv`] on the file's text.
pub fn parse_csv(text: &str, joints: &[String]) -> Result<Trajectory, TrajectoryError> {
    let mut lines = text.lines().enumerate().filter(|(_, l)| !l.trim().is_empty());
    let (_, header) = lines.next().ok_or(TrajectoryError::Empty)?;
    let names: Vec<&str> = header.split(',').map(unquote).collect();
    let find = |candidates: &[String]| candidates.iter().find_map(|c| names.iter().position(|n| n == c));
    let time = find(&["t".to_string(), "time".to_string()])
        .ok_or_else(|| TrajectoryError::NoTime { header: header.to_owned() })?;
    let trial = find(&["trial".to_string()]);
    let group = |g: &str| -> Vec<Option<usize>> {
        joints.iter().enumerate().map(|(i, j)| find(&[format!("{g}_{j}"), format!("{g}{}", i + 1)])).collect()
    };
    let q: Vec<usize> = group("q")
        .into_iter()
        .zip(joints)
        .enumerate()
        .map(|(i, (c, j))| {
            c.ok_or_else(|| TrajectoryError::NoPosition { joint: i + 1, name: j.clone(), header: header.to_owned() })
        })
        .collect::<Result<_, _>>()?;
    // A group counts only when every joint has its column.
    let all = |cols: Vec<Option<usize>>| cols.into_iter().collect::<Option<Vec<usize>>>();
    let qd = all(group("qd"));
    let e = all(group("e"));

    let mut segments: Vec<Segment> = Vec::new();
    let mut cells: Vec<f64> = Vec::with_capacity(names.len());
    // The time of each segment's first sample: its zero.
    let mut starts: Vec<f64> = Vec::new();
    for (row, (line_index, line)) in lines.enumerate() {
        cells.clear();
        for (c, cell) in line.split(',').enumerate() {
            let v: f64 = unquote(cell).parse().map_err(|_| TrajectoryError::NotANumber {
                line: line_index + 1,
                column: names.get(c).copied().unwrap_or("?").to_owned(),
                cell: cell.to_owned(),
            })?;
            cells.push(v);
        }
        if cells.len() != names.len() {
            return Err(TrajectoryError::CellCount { line: line_index + 1, cells: cells.len(), expected: names.len() });
        }
        let pick = |cols: &[usize]| -> Result<Vec<f64>, TrajectoryError> {
            cols.iter()
                .map(|&c| {
                    let v = cells[c];
                    if v.is_finite() {
                        Ok(v)
                    } else {
                        Err(TrajectoryError::NotFinite { line: line_index + 1, column: names[c].to_owned(), value: v })
                    }
                })
                .collect()
        };
        let t = cells[time];
        if !t.is_finite() {
            return Err(TrajectoryError::TimeNotFinite {
                line: line_index + 1,
                column: names[time].to_owned(),
                value: t,
            });
        }
        let trial_value = match trial {
            Some(c) if cells[c].fract() == 0.0 => Some(cells[c] as i64),
            Some(c) => return Err(TrajectoryError::TrialNotInteger { line: line_index + 1, value: cells[c] }),
            None => None,
        };
        if segments.last().is_none_or(|s| s.trial != trial_value) {
            segments.push(Segment {
                trial: trial_value,
                rows: Vec::new(),
                t: Vec::new(),
                q: Vec::new(),
                qd: qd.as_ref().map(|_| Vec::new()),
                e: e.as_ref().map(|_| Vec::new()),
            });
        }
        let s = segments.last_mut().expect("pushed above");
        if s.rows.is_empty() {
            starts.push(t);
        }
        let t_rel = t - starts[starts.len() - 1];
        if let Some(&prev) = s.t.last() {
            if t_rel < prev {
                return Err(TrajectoryError::TimeGoesBack {
                    line: line_index + 1,
                    t,
                    previous: prev + starts[starts.len() - 1],
                });
            }
        }
        s.t.push(t_rel);
        s.rows.push(row);
        s.q.push(pick(&q)?);
        if let (Some(cols), Some(v)) = (&qd, s.qd.as_mut()) {
            v.push(pick(cols)?);
        }
        if let (Some(cols), Some(v)) = (&e, s.e.as_mut()) {
            v.push(pick(cols)?);
        }
    }
    if segments.is_empty() {
        return Err(TrajectoryError::NoSample);
    }
    for s in &mut segments {
        // Whichever of q_d and e is missing follows from the other: e = q_d − q.
        let diff = |a: &[f64], b: &[f64], sign: f64| a.iter().zip(b).map(|(x, y)| x + sign * y).collect::<Vec<f64>>();
        match (&s.qd, &s.e) {
            (Some(qd), None) => s.e = Some(qd.iter().zip(&s.q).map(|(d, q)| diff(d, q, -1.0)).collect()),
            (None, Some(e)) => s.qd = Some(s.q.iter().zip(e).map(|(q, e)| diff(q, e, 1.0)).collect()),
            _ => {}
        }
    }
    Ok(Trajectory { segments })
}
