//! The paper's kind of figures for an n-joint arm ([`ArmRuns`]), one panel per joint in a grid (1 column
//! up to 3 joints, 2 up to 6, 3 up to 9, …) under one legend for all panels, with the paper's method
//! colours ([`method_color`]):
//!
//! - `position.png`: q and q_d of every joint, last trial, every method (Fig. 2/3);
//! - `error.png`: e = q_d − q of every joint, last trial, every method (the methods compared);
//! - `error_<method>.png`: e of every joint, first and last trial, one method (the learning at work);
//! - `torque_<a>_<b>.png`: u of every joint under a method pair, last trial (Fig. 4–6);
//! - `max_abs_e.png`, `max_abs_de.png`: max|e| and max|ė| of every joint over the iterations, every method
//!   (Fig. 7–10), on a log axis: on an MJCF arm the methods' errors differ by orders of magnitude (e.g.
//!   2e-4 rad for RISM against 3 rad for FISM at the six-joint arm's flange), so a linear axis shows only
//!   the largest.
//!
//! Where several methods share a panel over time, the roughest series is drawn first and the smoothest on
//! top.

use plotters::style::{RGBColor, BLACK};

use super::arm::{ArmMethodRun, ArmRuns};
use super::figures::{method_color, method_series, over_iterations, over_time, FigureDraw};
use super::plot::{self, panel, Axes, Figure, LegendEntry, Series, Stroke, LEGEND_STRIP};
use fosmc::controller::Method;
use fosmc::error::Result;

use fosmc::metrics::TrialMetrics;

/// The colour of the first trial where it is drawn beside the last (which has the method's colour).
/// A blue-tinged grey: pure greys also occur in the anti-aliased text.
pub const FIRST_TRIAL_COLOR: RGBColor = RGBColor(150, 150, 170);

/// Pixels of one panel: wide enough for a 60-character title and 10 ticks, tall enough for the legend of
/// six methods and a reference beside the data.
const PANEL: (u32, u32) = (800, 330);

/// Rows and columns of the panel grid for `n` joints: at most 3 rows per column until 3 columns, then
/// more rows.
pub fn grid(n: usize) -> (usize, usize) {
    let cols = n.div_ceil(3).clamp(1, 3);
    (n.div_ceil(cols).max(1), cols)
}

/// The canvas size for `n` joints: the paper's 1000 × 700 for one panel, else the grid of `PANEL`s, under
/// the legend strip.
pub fn size(n: usize) -> (u32, u32) {
    let (rows, cols) = grid(n);
    let width = if cols == 1 { 1000 } else { PANEL.0 * cols as u32 };
    (width, (PANEL.1 * rows as u32).max(700) + LEGEND_STRIP)
}

/// One panel per joint, `draw(joint, area)`, under the figure's `legend`.
fn per_joint(
    runs: &ArmRuns,
    legend: &[LegendEntry],
    draw: impl Fn(usize, &plot::Area) -> Result<plot::PlotRect>,
) -> Result<Figure> {
    let n = runs.joints().len();
    plot::render_grid(size(n), grid(n), legend, |areas| (0..n).map(|j| draw(j, &areas[j])).collect())
}

/// The legend of these methods' series.
fn method_legend<'r>(methods: impl IntoIterator<Item = &'r ArmMethodRun<'r>>) -> Vec<LegendEntry> {
    methods.into_iter().map(|r| (r.method.paper_name().to_string(), method_color(r.method), Stroke::Solid)).collect()
}

/// The axes of a panel over a trial's time (the figure has the legend).
fn over_trial<'a>(title: &'a str, y_label: &'a str, runs: &ArmRuns) -> Axes<'a> {
    Axes { legend: false, ..Axes::new(title, "t (s)", y_label, (0.0, runs.trial_length())) }
}

fn joint_title(runs: &ArmRuns, j: usize, what: &str) -> String {
    format!("{} (joint {}): {what}", runs.joints()[j], j + 1)
}

/// The methods' series of one panel in drawing order: the roughest (largest total variation) first, so
/// that a smooth series is not buried under a chattering one (RISM's torque band covers ISMC's curve).
fn smoothest_on_top(mut series: Vec<Series>) -> Vec<Series> {
    let variation =
        |s: &Series| s.points.windows(2).map(|w| (w[1].1 - w[0].1).abs()).filter(|d| d.is_finite()).sum::<f64>();
    series.sort_by(|a, b| variation(b).total_cmp(&variation(a)));
    series
}

/// q and q_d per joint, last trial, every method.
fn position(runs: &ArmRuns) -> Result<Figure> {
    let mut legend = vec![("qd".to_string(), BLACK, Stroke::Dashed)];
    legend.extend(method_legend(runs.runs()));
    per_joint(runs, &legend, |j, area| {
        let first = runs.runs()[0].last();
        let mut series = vec![Series { stroke: Stroke::Dashed, ..over_time("qd".into(), BLACK, first, &first.qd[j]) }];
        series.extend(smoothest_on_top(
            runs.runs().iter().map(|r| method_series(r.method, r.last(), &r.last().q[j])).collect(),
        ));
        let title = joint_title(runs, j, &format!("q and qd, trial {}", first.trial));
        panel(area, &over_trial(&title, "q (rad)", runs), &series)
    })
}

/// e per joint, last trial, every method.
fn error(runs: &ArmRuns) -> Result<Figure> {
    per_joint(runs, &method_legend(runs.runs()), |j, area| {
        let series =
            smoothest_on_top(runs.runs().iter().map(|r| method_series(r.method, r.last(), &r.last().e[j])).collect());
        let title = joint_title(runs, j, &format!("e = qd - q, trial {}", runs.runs()[0].last().trial));
        panel(area, &over_trial(&title, "e (rad)", runs), &series)
    })
}

/// e per joint of one method, first trial (grey) and last trial (the method's colour, drawn on top).
fn error_first_last(runs: &ArmRuns, r: &ArmMethodRun) -> Result<Figure> {
    let (first, last) = (r.first(), r.last());
    let mut legend =
        vec![(format!("{} trial {}", r.method.paper_name(), first.trial), FIRST_TRIAL_COLOR, Stroke::Solid)];
    if r.trials.len() > 1 {
        legend.push((format!("{} trial {}", r.method.paper_name(), last.trial), method_color(r.method), Stroke::Solid));
    }
    per_joint(runs, &legend, |j, area| {
        let mut series = vec![over_time(legend[0].0.clone(), FIRST_TRIAL_COLOR, first, &first.e[j])];
        if r.trials.len() > 1 {
            series.push(over_time(legend[1].0.clone(), method_color(r.method), last, &last.e[j]));
        }
        let title =
            joint_title(runs, j, &format!("{} e, trial {} and {}", r.method.paper_name(), first.trial, last.trial));
        panel(area, &over_trial(&title, "e (rad)", runs), &series)
    })
}

/// u per joint under the methods of `pair` that were run, last trial.
fn torques(runs: &ArmRuns, pair: [Method; 2]) -> Result<Figure> {
    let rs: Vec<&ArmMethodRun> = pair.iter().filter_map(|m| runs.get(*m)).collect();
    let names: Vec<&str> = rs.iter().map(|r| r.method.paper_name()).collect();
    per_joint(runs, &method_legend(rs.iter().copied()), |j, area| {
        let series = smoothest_on_top(rs.iter().map(|r| method_series(r.method, r.last(), &r.last().u[j])).collect());
        let title = joint_title(runs, j, &format!("u under {}, last trial", names.join(" and ")));
        panel(area, &over_trial(&title, "u (N·m)", runs), &series)
    })
}

/// A per-trial metric per joint over the iterations, every method, log axis.
fn convergence(runs: &ArmRuns, what: &str, unit: &str, f: fn(&TrialMetrics) -> f64) -> Result<Figure> {
    let trials = runs.runs().iter().map(|r| r.trials.len()).max().unwrap_or(1);
    per_joint(runs, &method_legend(runs.runs()), |j, area| {
        let series: Vec<Series> =
            runs.runs().iter().map(|r| over_iterations(r.method, r.metrics.iter().map(|m| f(&m[j])))).collect();
        let title = joint_title(runs, j, &format!("{what} over the iterations"));
        let axes = Axes {
            x_integer: true,
            y_log: true,
            legend: false,
            ..Axes::new(&title, "iteration", unit, (1.0, (trials as f64).max(2.0)))
        };
        panel(area, &axes, &series)
    })
}

/// The torque pairs of the paper's Fig. 4–6, by file name.
const TORQUE_PAIRS: [(&str, [Method; 2]); 3] = [
    ("torque_ismc_rism.png", [Method::Ismc, Method::Rism]),
    ("torque_fism_rfism.png", [Method::Fism, Method::Rfism]),
    ("torque_fismsc_rfismsc.png", [Method::Fismsc, Method::Rfismsc]),
];

/// The file name of a method's first-and-last-trial error figure.
fn error_file(m: Method) -> &'static str {
    match m {
        Method::Ismc => "error_ismc.png",
        Method::Rism => "error_rism.png",
        Method::Fism => "error_fism.png",
        Method::Rfism => "error_rfism.png",
        Method::Fismsc => "error_fismsc.png",
        Method::Rfismsc => "error_rfismsc.png",
    }
}

/// Every figure of `runs`, drawn in memory (the module's list, in that order; one `error_<method>.png` per
/// method run; a torque pair with neither method run is left out).
pub fn figures<'a>(runs: &'a ArmRuns<'a>) -> Vec<FigureDraw<'a>> {
    let mut out: Vec<FigureDraw<'a>> =
        vec![("position.png", Box::new(|| position(runs))), ("error.png", Box::new(|| error(runs)))];
    for r in runs.runs() {
        out.push((error_file(r.method), Box::new(move || error_first_last(runs, r))));
    }
    for (name, pair) in TORQUE_PAIRS {
        if pair.iter().any(|m| runs.get(*m).is_some()) {
            out.push((name, Box::new(move || torques(runs, pair))));
        }
    }
    out.push(("max_abs_e.png", Box::new(|| convergence(runs, "max|e|", "max|e| (rad)", |m| m.max_abs_e))));
    out.push(("max_abs_de.png", Box::new(|| convergence(runs, "max|ė|", "max|ė| (rad/s)", |m| m.max_abs_de))));
    out
}
