//! The paper's figures as PNG (plotters): tracking and zoom (Fig. 2, 3), torques (Fig. 4–6), max|e| and
//! max|ė| over the iterations (Fig. 7–10), step responses (Fig. 11, 12).

use std::path::Path;

use plotters::coord::Shift;
use plotters::prelude::*;

use super::{Comparison, MethodResult};
use fosmc::controller::Method;
use fosmc::error::{Error, Result};
use fosmc::experiment::TrialRecord;

const SIZE: (u32, u32) = (1000, 700);

/// One curve: label, points, colour, whether dashed (the reference).
struct Series {
    label: String,
    points: Vec<(f64, f64)>,
    color: RGBColor,
    dashed: bool,
}

pub(crate) fn method_color(m: Method) -> RGBColor {
    match m {
        Method::Ismc => RGBColor(31, 119, 180),
        Method::Rism => RGBColor(255, 127, 14),
        Method::Fism => RGBColor(44, 160, 44),
        Method::Rfism => RGBColor(214, 39, 40),
        Method::Fismsc => RGBColor(148, 103, 189),
        Method::Rfismsc => RGBColor(140, 86, 75),
    }
}

fn plot_err<E: std::fmt::Debug>(e: E) -> Error {
    Error::Io(format!("plotting: {e:?}"))
}

/// Draw `series` on `area` over `x_range`; the y range fits the data inside it.
fn panel(area: &DrawingArea<BitMapBackend, Shift>, title: &str, x_label: &str, y_label: &str, x_range: (f64, f64), series: &[Series]) -> Result<()> {
    let (mut lo, mut hi) = (f64::INFINITY, f64::NEG_INFINITY);
    for s in series {
        for &(x, y) in &s.points {
            if x >= x_range.0 && x <= x_range.1 && y.is_finite() {
                lo = lo.min(y);
                hi = hi.max(y);
            }
        }
    }
    if !lo.is_finite() {
        (lo, hi) = (-1.0, 1.0);
    }
    let pad = ((hi - lo) * 0.05).max(1e-9);
    let mut chart = ChartBuilder::on(area)
        .caption(title, ("sans-serif", 20))
        .margin(8)
        .x_label_area_size(40)
        .y_label_area_size(70)
        .build_cartesian_2d(x_range.0..x_range.1, (lo - pad)..(hi + pad))
        .map_err(plot_err)?;
    chart.configure_mesh().x_desc(x_label).y_desc(y_label).draw().map_err(plot_err)?;
    for s in series {
        let pts = s.points.iter().copied().filter(|(x, _)| *x >= x_range.0 && *x <= x_range.1);
        let style = ShapeStyle::from(&s.color).stroke_width(if s.dashed { 1 } else { 2 });
        let color = s.color;
        if s.dashed {
            chart
                .draw_series(DashedLineSeries::new(pts, 6, 4, style))
                .map_err(plot_err)?
                .label(&s.label)
                .legend(move |(x, y)| PathElement::new(vec![(x, y), (x + 18, y)], color));
        } else {
            chart
                .draw_series(LineSeries::new(pts, style))
                .map_err(plot_err)?
                .label(&s.label)
                .legend(move |(x, y)| PathElement::new(vec![(x, y), (x + 18, y)], color.stroke_width(2)));
        }
    }
    chart
        .configure_series_labels()
        .background_style(WHITE.mix(0.85))
        .border_style(BLACK)
        .position(SeriesLabelPosition::UpperRight)
        .draw()
        .map_err(plot_err)?;
    Ok(())
}

fn series_of(r: &MethodResult, trial: &TrialRecord, f: impl Fn(&fosmc::experiment::TrialSample) -> f64) -> Series {
    Series {
        label: r.method.paper_name().to_string(),
        points: trial.samples.iter().map(|s| (s.t, f(s))).collect(),
        color: method_color(r.method),
        dashed: false,
    }
}

fn last_trial(r: &MethodResult) -> &TrialRecord {
    r.tracking.trials.last().expect("at least one trial")
}

fn with_canvas(path: &Path, rows: usize, draw: impl FnOnce(&[DrawingArea<BitMapBackend, Shift>]) -> Result<()>) -> Result<()> {
    let size = (SIZE.0, SIZE.1.max(350 * rows as u32));
    let root = BitMapBackend::new(path, size).into_drawing_area();
    root.fill(&WHITE).map_err(plot_err)?;
    let areas = root.split_evenly((rows, 1));
    draw(&areas)?;
    root.present().map_err(plot_err)
}

/// Fig. 2/3: q_j and q_dj over the last trial, with a zoom around the disturbance pulse.
fn tracking(path: &Path, cmp: &Comparison, joint: usize) -> Result<()> {
    let first = &cmp.results[0];
    let trial = last_trial(first);
    let mut series: Vec<Series> = vec![Series {
        label: format!("q{}d", joint + 1),
        points: trial.samples.iter().map(|s| (s.t, s.qd[joint])).collect(),
        color: BLACK,
        dashed: true,
    }];
    series.extend(cmp.results.iter().map(|r| series_of(r, last_trial(r), |s| s.q[joint])));
    let t_end = cmp.config.controller.trial_length;
    let centre = cmp.config.plant.disturbance.centre;
    // The paper's local amplification: a short window after the disturbance peak, where the methods differ.
    let zoom = ((centre - 0.05).max(0.0), (centre + 0.15).min(t_end));
    let errors: Vec<Series> = cmp.results.iter().map(|r| series_of(r, last_trial(r), |s| s.e[joint])).collect();
    let k = trial.trial;
    with_canvas(path, 3, |a| {
        panel(&a[0], &format!("Joint {} position tracking, trial {k}", joint + 1), "t (s)", "q (rad)", (0.0, t_end), &series)?;
        panel(&a[1], &format!("Zoom, t in [{:.2}, {:.2}] s", zoom.0, zoom.1), "t (s)", "q (rad)", zoom, &series)?;
        panel(&a[2], &format!("Joint {} position error e = qd - q, trial {k}", joint + 1), "t (s)", "e (rad)", (0.0, t_end), &errors)
    })
}

/// Fig. 4–6: torques of a method pair over the last trial, both joints.
fn torques(path: &Path, cmp: &Comparison, pair: [Method; 2]) -> Result<()> {
    let rs: Vec<&MethodResult> = pair.iter().filter_map(|m| cmp.get(*m)).collect();
    if rs.is_empty() {
        return Ok(());
    }
    let t_end = cmp.config.controller.trial_length;
    let names: Vec<&str> = rs.iter().map(|r| r.method.paper_name()).collect();
    with_canvas(path, 2, |a| {
        for (j, area) in a.iter().enumerate() {
            let series: Vec<Series> = rs.iter().map(|r| series_of(r, last_trial(r), |s| s.u[j])).collect();
            let title = format!("Control torque u{} under {}, last trial", j + 1, names.join(" and "));
            panel(area, &title, "t (s)", "u (N·m)", (0.0, t_end), &series)?;
        }
        Ok(())
    })
}

/// Fig. 7–10: a per-trial metric over the iterations, every method.
fn convergence(path: &Path, cmp: &Comparison, joint: usize, what: &str, unit: &str, f: fn(&fosmc::metrics::TrialMetrics) -> f64) -> Result<()> {
    let series: Vec<Series> = cmp
        .results
        .iter()
        .map(|r| Series {
            label: r.method.paper_name().to_string(),
            points: r.metrics.iter().enumerate().map(|(k, m)| ((k + 1) as f64, f(&m[joint]))).collect(),
            color: method_color(r.method),
            dashed: false,
        })
        .collect();
    let n = cmp.config.trials as f64;
    with_canvas(path, 1, |a| {
        panel(&a[0], &format!("Joint {} {what} over the iterations", joint + 1), "iteration", unit, (1.0, n.max(2.0)), &series)
    })
}

/// Fig. 11/12: step responses of every method, one joint.
fn step(path: &Path, cmp: &Comparison, joint: usize) -> Result<()> {
    let mut series: Vec<Series> = cmp.results.iter().map(|r| series_of(r, &r.step.trials[0], |s| s.q[joint])).collect();
    let t_end = cmp.config.step.duration;
    series.push(Series { label: "target".into(), points: vec![(0.0, 1.0), (t_end, 1.0)], color: BLACK, dashed: true });
    with_canvas(path, 1, |a| {
        panel(&a[0], &format!("Unit step response of joint {}", joint + 1), "t (s)", "q (rad)", (0.0, t_end), &series)
    })
}

/// One figure: its file name and how to draw it into a path.
pub type FigureJob<'a> = (&'static str, Box<dyn Fn(&Path) -> Result<()> + Send + Sync + 'a>);

/// Every figure of the paper (Fig. 2–12) for `cmp`, as independent jobs.
pub fn jobs(cmp: &Comparison) -> Vec<FigureJob<'_>> {
    vec![
        ("fig02_joint1_tracking.png", Box::new(|p: &Path| tracking(p, cmp, 0))),
        ("fig03_joint2_tracking.png", Box::new(|p: &Path| tracking(p, cmp, 1))),
        ("fig04_torque_ismc_rism.png", Box::new(|p: &Path| torques(p, cmp, [Method::Ismc, Method::Rism]))),
        ("fig05_torque_fism_rfism.png", Box::new(|p: &Path| torques(p, cmp, [Method::Fism, Method::Rfism]))),
        ("fig06_torque_fismsc_rfismsc.png", Box::new(|p: &Path| torques(p, cmp, [Method::Fismsc, Method::Rfismsc]))),
        ("fig07_joint1_max_abs_e.png", Box::new(|p: &Path| convergence(p, cmp, 0, "max|e|", "max|e| (rad)", |m| m.max_abs_e))),
        ("fig08_joint2_max_abs_e.png", Box::new(|p: &Path| convergence(p, cmp, 1, "max|e|", "max|e| (rad)", |m| m.max_abs_e))),
        ("fig09_joint1_max_abs_de.png", Box::new(|p: &Path| convergence(p, cmp, 0, "max|ė|", "max|ė| (rad/s)", |m| m.max_abs_de))),
        ("fig10_joint2_max_abs_de.png", Box::new(|p: &Path| convergence(p, cmp, 1, "max|ė|", "max|ė| (rad/s)", |m| m.max_abs_de))),
        ("fig11_step_joint1.png", Box::new(|p: &Path| step(p, cmp, 0))),
        ("fig12_step_joint2.png", Box::new(|p: &Path| step(p, cmp, 1))),
    ]
}
