//! The paper's figures as PNG (plotters): tracking and zoom (Fig. 2, 3), torques (Fig. 4–6), max|e| and
//! max|ė| over the iterations (Fig. 7–10), step responses (Fig. 11, 12).

use std::path::Path;

use plotters::style::{RGBColor, BLACK};

use super::plot::{self, panel, Axes, Figure, Series, Stroke};
use super::{Comparison, MethodResult};
use fosmc::controller::Method;
use fosmc::error::Result;
use fosmc::experiment::Trial;

const SIZE: (u32, u32) = (1000, 700);

/// The colour of a method's series in every figure.
pub fn method_color(m: Method) -> RGBColor {
    match m {
        Method::Ismc => RGBColor(31, 119, 180),
        Method::Rism => RGBColor(255, 127, 14),
        Method::Fism => RGBColor(44, 160, 44),
        Method::Rfism => RGBColor(214, 39, 40),
        Method::Fismsc => RGBColor(148, 103, 189),
        Method::Rfismsc => RGBColor(140, 86, 75),
    }
}

/// A series over the samples of `trial`: `values` (one joint's) against t.
pub(crate) fn over_time(label: String, color: RGBColor, trial: &Trial, values: &[f64]) -> Series {
    Series {
        label,
        points: trial.t.iter().copied().zip(values.iter().copied()).collect(),
        color,
        stroke: Stroke::Solid,
    }
}

/// Method `method`'s series `values` over the samples of `trial`, in its colour (every figure of both
/// reports draws a method so).
pub(crate) fn method_series(method: Method, trial: &Trial, values: &[f64]) -> Series {
    over_time(method.paper_name().to_string(), method_color(method), trial, values)
}

fn last_trial(r: &MethodResult) -> &Trial {
    r.tracking.trials.last().expect("at least one trial")
}

fn canvas(rows: usize, draw: impl FnOnce(&[plot::Area]) -> Result<Vec<plot::PlotRect>>) -> Result<Figure> {
    plot::render((SIZE.0, SIZE.1.max(350 * rows as u32)), rows, draw)
}

/// Fig. 2/3: q_j and q_dj over the last trial, with a zoom around the disturbance pulse.
fn tracking(cmp: &Comparison, joint: usize) -> Result<Figure> {
    let first = &cmp.results[0];
    let trial = last_trial(first);
    let mut series: Vec<Series> = vec![Series {
        label: format!("q{}d", joint + 1),
        points: trial.t.iter().copied().zip(trial.qd[joint].iter().copied()).collect(),
        color: BLACK,
        stroke: Stroke::Dashed,
    }];
    series.extend(cmp.results.iter().map(|r| method_series(r.method, last_trial(r), &last_trial(r).q[joint])));
    let t_end = cmp.config.controller.trial_length;
    let centre = cmp.config.plant.disturbance.centre;
    // The paper's local amplification: a short window after the disturbance peak, where the methods differ.
    let zoom = ((centre - 0.05).max(0.0), (centre + 0.15).min(t_end));
    let errors: Vec<Series> =
        cmp.results.iter().map(|r| method_series(r.method, last_trial(r), &last_trial(r).e[joint])).collect();
    let k = trial.trial;
    let (title, zoom_title, error_title) = (
        format!("Joint {} position tracking, trial {k}", joint + 1),
        format!("Zoom, t in [{:.2}, {:.2}] s", zoom.0, zoom.1),
        format!("Joint {} position error e = qd - q, trial {k}", joint + 1),
    );
    canvas(3, |a| {
        Ok(vec![
            panel(&a[0], &Axes::new(&title, "t (s)", "q (rad)", (0.0, t_end)), &series)?,
            panel(&a[1], &Axes::new(&zoom_title, "t (s)", "q (rad)", zoom), &series)?,
            panel(&a[2], &Axes::new(&error_title, "t (s)", "e (rad)", (0.0, t_end)), &errors)?,
        ])
    })
}

/// Fig. 4–6: torques of a method pair over the last trial, both joints.
fn torques(cmp: &Comparison, pair: [Method; 2]) -> Result<Figure> {
    let rs: Vec<&MethodResult> = pair.iter().filter_map(|m| cmp.get(*m)).collect();
    let t_end = cmp.config.controller.trial_length;
    let names: Vec<&str> = rs.iter().map(|r| r.method.paper_name()).collect();
    canvas(2, |a| {
        let mut rects = Vec::new();
        for (j, area) in a.iter().enumerate() {
            let series: Vec<Series> =
                rs.iter().map(|r| method_series(r.method, last_trial(r), &last_trial(r).u[j])).collect();
            let title = format!("Control torque u{} under {}, last trial", j + 1, names.join(" and "));
            rects.push(panel(area, &Axes::new(&title, "t (s)", "u (N·m)", (0.0, t_end)), &series)?);
        }
        Ok(rects)
    })
}

/// A method's per-trial values against the iteration 1, 2, … (Fig. 7–10, and the arm's convergence).
pub(crate) fn over_iterations(method: Method, values: impl Iterator<Item = f64>) -> Series {
    Series {
        label: method.paper_name().to_string(),
        points: values.enumerate().map(|(k, v)| ((k + 1) as f64, v)).collect(),
        color: method_color(method),
        stroke: Stroke::Solid,
    }
}

/// Fig. 7–10: a per-trial metric over the iterations, every method.
fn convergence(
    cmp: &Comparison,
    joint: usize,
    what: &str,
    unit: &str,
    f: fn(&fosmc::metrics::TrialMetrics) -> f64,
) -> Result<Figure> {
    let series: Vec<Series> =
        cmp.results.iter().map(|r| over_iterations(r.method, r.metrics.iter().map(|m| f(&m[joint])))).collect();
    let n = cmp.config.trials as f64;
    let title = format!("Joint {} {what} over the iterations", joint + 1);
    let axes = Axes { x_integer: true, ..Axes::new(&title, "iteration", unit, (1.0, n.max(2.0))) };
    canvas(1, |a| Ok(vec![panel(&a[0], &axes, &series)?]))
}

/// Fig. 11/12: step responses of every method, one joint.
fn step(cmp: &Comparison, joint: usize) -> Result<Figure> {
    let mut series: Vec<Series> =
        cmp.results.iter().map(|r| method_series(r.method, &r.step.trials[0], &r.step.trials[0].q[joint])).collect();
    let t_end = cmp.config.step.duration;
    series.push(Series {
        label: "target".into(),
        points: vec![(0.0, 1.0), (t_end, 1.0)],
        color: BLACK,
        stroke: Stroke::Dashed,
    });
    let title = format!("Unit step response of joint {}", joint + 1);
    canvas(1, |a| Ok(vec![panel(&a[0], &Axes::new(&title, "t (s)", "q (rad)", (0.0, t_end)), &series)?]))
}

/// One figure: its file name and how to draw it (in memory; [`Figure::save_png`] writes it).
pub type FigureDraw<'a> = (&'static str, Box<dyn Fn() -> Result<Figure> + Send + Sync + 'a>);

/// One figure: its file name and how to draw it into a path.
pub type FigureJob<'a> = (&'static str, Box<dyn Fn(&Path) -> Result<()> + Send + Sync + 'a>);

/// Every figure of the paper (Fig. 2–12) for `cmp`, drawn in memory. The torque figures of a pair with
/// neither method in `cmp` are left out.
pub fn figures(cmp: &Comparison) -> Vec<FigureDraw<'_>> {
    let has = |pair: [Method; 2]| pair.iter().any(|m| cmp.get(*m).is_some());
    let mut out: Vec<FigureDraw<'_>> = vec![
        ("fig02_joint1_tracking.png", Box::new(|| tracking(cmp, 0))),
        ("fig03_joint2_tracking.png", Box::new(|| tracking(cmp, 1))),
    ];
    for (name, pair) in [
        ("fig04_torque_ismc_rism.png", [Method::Ismc, Method::Rism]),
        ("fig05_torque_fism_rfism.png", [Method::Fism, Method::Rfism]),
        ("fig06_torque_fismsc_rfismsc.png", [Method::Fismsc, Method::Rfismsc]),
    ] {
        if has(pair) {
            out.push((name, Box::new(move || torques(cmp, pair))));
        }
    }
    out.extend::<[FigureDraw<'_>; 6]>([
        ("fig07_joint1_max_abs_e.png", Box::new(|| convergence(cmp, 0, "max|e|", "max|e| (rad)", |m| m.max_abs_e))),
        ("fig08_joint2_max_abs_e.png", Box::new(|| convergence(cmp, 1, "max|e|", "max|e| (rad)", |m| m.max_abs_e))),
        ("fig09_joint1_max_abs_de.png", Box::new(|| convergence(cmp, 0, "max|ė|", "max|ė| (rad/s)", |m| m.max_abs_de))),
        ("fig10_joint2_max_abs_de.png", Box::new(|| convergence(cmp, 1, "max|ė|", "max|ė| (rad/s)", |m| m.max_abs_de))),
        ("fig11_step_joint1.png", Box::new(|| step(cmp, 0))),
        ("fig12_step_joint2.png", Box::new(|| step(cmp, 1))),
    ]);
    out
}

/// Every figure of the paper (Fig. 2–12) for `cmp`, as independent jobs that write the PNG files.
pub fn jobs(cmp: &Comparison) -> Vec<FigureJob<'_>> {
    figures(cmp)
        .into_iter()
        .map(|(name, draw)| -> FigureJob<'_> { (name, Box::new(move |path: &Path| draw()?.save_png(path))) })
        .collect()
}
