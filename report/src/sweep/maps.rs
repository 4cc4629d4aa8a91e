//! Robustness maps (PNG, plotters): for every pair of grid axes and every method a heatmap of the score
//! (last trial's max|e|, the larger joint) with the other axes at their middle value, and for every grid
//! axis a line plot of the score of every method. Cells and points are in axis order, labelled with
//! their values; the colour scale is logarithmic and shared by the methods of a pair; diverged points are
//! grey cells marked ×, and gaps in the lines.

use std::path::{Path, PathBuf};

use plotters::coord::ranged1d::{IntoSegmentedCoord, SegmentValue, SegmentedCoord};
use plotters::coord::types::RangedCoordi32;
use plotters::prelude::*;
use plotters::style::colors::colormaps::ViridisRGB;

use fosmc::controller::Method;
use fosmc::error::{Error, Result};

use super::path::cell;
use super::rows::RunOutcome;
use super::spec::SweepSpec;
use crate::figures::method_color;

const HEATMAP_SIZE: (u32, u32) = (900, 700);
const LINE_SIZE: (u32, u32) = (1000, 650);
const DIVERGED: RGBColor = RGBColor(120, 120, 120);

/// A caption font size that fits `text` into `width` pixels (about 0.52 em per character), 11 to 18 px.
fn caption_size(text: &str, width: u32) -> u32 {
    let fit = (width.saturating_sub(20)) as f64 / (0.52 * text.chars().count().max(1) as f64);
    fit.clamp(11.0, 18.0) as u32
}

fn plot_err<E: std::fmt::Debug>(e: E) -> Error {
    Error::Io(format!("plotting: {e:?}"))
}

/// A file-name-safe form of a path.
fn slug(path: &str) -> String {
    path.chars().map(|c| if c.is_ascii_alphanumeric() || "._-".contains(c) { c } else { '_' }).collect()
}

/// The axis values as tick labels (at most ~12 shown, evenly thinned).
fn labels(spec: &SweepSpec, axis: usize) -> Vec<String> {
    spec.axes[axis].values.iter().map(|v| {
        let text = cell(v);
        match v.as_float() {
            Some(f) if text.len() > 8 => format!("{f:.3e}"),
            _ => text,
        }
    }).collect()
}

fn tick(labels: &[String], v: &SegmentValue<i32>) -> String {
    let every = labels.len().div_ceil(12).max(1);
    match v {
        SegmentValue::CenterOf(i) if (*i as usize) < labels.len() && (*i as usize).is_multiple_of(every) => labels[*i as usize].clone(),
        _ => String::new(),
    }
}

/// `n` categorical cells 0..n (plotters' integer ranges include their end).
fn segments(n: usize) -> SegmentedCoord<RangedCoordi32> {
    (0..n as i32 - 1).into_segmented()
}

/// The grid point with `fixed` axes at the given indices and every other axis at its middle index ⌊n/2⌋.
fn grid_point(spec: &SweepSpec, fixed: &[(usize, usize)]) -> usize {
    spec.axes.iter().enumerate().fold(0, |g, (a, axis)| {
        let i = fixed.iter().find(|(fa, _)| *fa == a).map_or(axis.values.len() / 2, |(_, i)| *i);
        g * axis.values.len() + i
    })
}

/// Score of `method` at grid point `g` (no random axes: point = grid point).
fn score(spec: &SweepSpec, outcomes: &[RunOutcome], m: usize, g: usize) -> Option<f64> {
    outcomes[m * spec.points() + g].last_max_abs_e().filter(|s| *s > 0.0)
}

fn log_range(values: impl Iterator<Item = f64>) -> (f64, f64) {
    let (lo, hi) = values.fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), v| (lo.min(v.log10()), hi.max(v.log10())));
    if !lo.is_finite() {
        (-1.0, 0.0)
    } else if hi - lo < 1e-3 {
        (lo - 0.5, hi + 0.5)
    } else {
        (lo, hi)
    }
}

/// Draw every map of a finished sweep into `dir`; returns the files. No maps with random axes (their
/// points are not on a grid) or without grid axes of two or more values.
pub fn draw_all(spec: &SweepSpec, outcomes: &[RunOutcome], dir: &Path) -> Result<Vec<PathBuf>> {
    if spec.random.is_some() || spec.axes.is_empty() {
        return Ok(Vec::new());
    }
    // An axis with one value is a constant: it gets no map of its own and no row or column in one.
    let varied: Vec<usize> = (0..spec.axes.len()).filter(|&a| spec.axes[a].values.len() > 1).collect();
    if varied.is_empty() {
        return Ok(Vec::new());
    }
    std::fs::create_dir_all(dir)?;
    let mut written = Vec::new();
    for &a in &varied {
        let file = dir.join(format!("line_{}.png", slug(&spec.axes[a].path)));
        line_plot(spec, outcomes, a, &file)?;
        written.push(file);
    }
    for (k, &a) in varied.iter().enumerate() {
        for &b in &varied[k + 1..] {
            let cells = |m: usize| {
                let (na, nb) = (spec.axes[a].values.len(), spec.axes[b].values.len());
                (0..na).flat_map(move |i| (0..nb).map(move |j| (i, j))).map(move |(i, j)| (i, j, score(spec, outcomes, m, grid_point(spec, &[(a, i), (b, j)]))))
            };
            let range = log_range((0..spec.methods.len()).flat_map(|m| cells(m).filter_map(|c| c.2)));
            for (m, method) in spec.methods.iter().enumerate() {
                let file = dir.join(format!("heatmap_{method}_{}_vs_{}.png", slug(&spec.axes[a].path), slug(&spec.axes[b].path)));
                heatmap(spec, *method, (a, b), &cells(m).collect::<Vec<_>>(), range, &file)?;
                written.push(file);
            }
        }
    }
    Ok(written)
}

/// What the other axes are fixed at, for a caption.
fn others_text(spec: &SweepSpec, shown: &[usize]) -> String {
    let others: Vec<String> = (0..spec.axes.len())
        .filter(|i| !shown.contains(i))
        .map(|i| format!("{} = {}", spec.axes[i].path, cell(&spec.axes[i].values[spec.axes[i].values.len() / 2])))
        .collect();
    if others.is_empty() {
        String::new()
    } else {
        format!(" ({})", others.join(", "))
    }
}

fn heatmap(spec: &SweepSpec, method: Method, (a, b): (usize, usize), cells: &[(usize, usize, Option<f64>)], (lo, hi): (f64, f64), file: &Path) -> Result<()> {
    let root = BitMapBackend::new(file, HEATMAP_SIZE).into_drawing_area();
    root.fill(&WHITE).map_err(plot_err)?;
    let (main, bar) = root.split_horizontally(HEATMAP_SIZE.0 - 170);
    let (la, lb) = (labels(spec, a), labels(spec, b));
    let title = format!("{method}: last-trial max|e| [rad]{}", others_text(spec, &[a, b]));
    let size = caption_size(&title, main.dim_in_pixel().0);
    let mut chart = ChartBuilder::on(&main)
        .caption(title, ("sans-serif", size))
        .margin(12)
        .x_label_area_size(55)
        .y_label_area_size(90)
        .build_cartesian_2d(segments(la.len()), segments(lb.len()))
        .map_err(plot_err)?;
    chart
        .configure_mesh()
        .disable_mesh()
        .x_desc(spec.axes[a].path.as_str())
        .y_desc(spec.axes[b].path.as_str())
        .x_labels(la.len() + 1)
        .y_labels(lb.len() + 1)
        .x_label_formatter(&|v| tick(&la, v))
        .y_label_formatter(&|v| tick(&lb, v))
        .label_style(("sans-serif", 15))
        .axis_desc_style(("sans-serif", 17))
        .draw()
        .map_err(plot_err)?;
    let rect = |i: usize, j: usize| [(SegmentValue::Exact(i as i32), SegmentValue::Exact(j as i32)), (SegmentValue::Exact(i as i32 + 1), SegmentValue::Exact(j as i32 + 1))];
    chart
        .draw_series(cells.iter().map(|&(i, j, s)| {
            let color = s.map_or(DIVERGED, |s| ViridisRGB::get_color_normalized(s.log10().clamp(lo, hi), lo, hi));
            Rectangle::new(rect(i, j), color.filled())
        }))
        .map_err(plot_err)?;
    chart.draw_series(cells.iter().map(|&(i, j, _)| Rectangle::new(rect(i, j), WHITE.stroke_width(1)))).map_err(plot_err)?;
    chart
        .draw_series(cells.iter().filter(|c| c.2.is_none()).map(|&(i, j, _)| {
            Text::new("×", (SegmentValue::CenterOf(i as i32), SegmentValue::CenterOf(j as i32)), ("sans-serif", 22).into_font().color(&WHITE))
        }))
        .map_err(plot_err)?;
    colour_bar(&bar, (lo, hi), cells.iter().any(|c| c.2.is_none()))?;
    root.present().map_err(plot_err)
}

/// A vertical colour bar labelled in log10(max|e| / rad).
fn colour_bar(area: &DrawingArea<BitMapBackend, plotters::coord::Shift>, (lo, hi): (f64, f64), diverged: bool) -> Result<()> {
    let caption = if diverged { "max|e| [rad], log scale; grey × = diverged" } else { "max|e| [rad], log scale" };
    let mut bar = ChartBuilder::on(area)
        .caption(caption, ("sans-serif", 13))
        .margin_top(40)
        .margin_bottom(67)
        .margin_right(10)
        .y_label_area_size(70)
        .build_cartesian_2d(0.0..1.0, lo..hi)
        .map_err(plot_err)?;
    bar.configure_mesh().disable_mesh().disable_x_axis().y_labels(8).y_label_formatter(&|v| format!("{:.2e}", 10f64.powf(*v))).label_style(("sans-serif", 14)).draw().map_err(plot_err)?;
    let steps = 100;
    bar.draw_series((0..steps).map(|k| {
        let (y0, y1) = (lo + (hi - lo) * k as f64 / steps as f64, lo + (hi - lo) * (k + 1) as f64 / steps as f64);
        Rectangle::new([(0.0, y0), (1.0, y1)], ViridisRGB::get_color_normalized((y0 + y1) / 2.0, lo, hi).filled())
    }))
    .map_err(plot_err)?;
    Ok(())
}

fn line_plot(spec: &SweepSpec, outcomes: &[RunOutcome], a: usize, file: &Path) -> Result<()> {
    let la = labels(spec, a);
    let series: Vec<(Method, Vec<Option<f64>>)> = spec
        .methods
        .iter()
        .enumerate()
        .map(|(m, method)| (*method, (0..la.len()).map(|i| score(spec, outcomes, m, grid_point(spec, &[(a, i)]))).collect()))
        .collect();
    let (lo, hi) = log_range(series.iter().flat_map(|(_, s)| s.iter().flatten().copied()));
    let root = BitMapBackend::new(file, LINE_SIZE).into_drawing_area();
    root.fill(&WHITE).map_err(plot_err)?;
    let (root, legend) = root.split_horizontally(LINE_SIZE.0 - 190);
    let title = format!("last-trial max|e| over {}{}", spec.axes[a].path, others_text(spec, &[a]));
    let size = caption_size(&title, root.dim_in_pixel().0);
    // log10 of the score on a linear axis, labelled with the score itself: evenly spaced ticks at any range.
    let pad = (hi - lo) * 0.08;
    let y_range = (lo - pad)..(hi + pad);
    let mut chart = ChartBuilder::on(&root)
        .caption(title, ("sans-serif", size))
        .margin(14)
        .x_label_area_size(55)
        .y_label_area_size(85)
        .build_cartesian_2d(segments(la.len()), y_range)
        .map_err(plot_err)?;
    chart
        .configure_mesh()
        .x_desc(spec.axes[a].path.as_str())
        .disable_x_mesh()
        .y_desc("max|e| of the last trial [rad] (log)")
        .x_labels(la.len() + 1)
        .x_label_formatter(&|v| tick(&la, v))
        .y_labels(10)
        .y_label_formatter(&|v| format!("{:.2e}", 10f64.powf(*v)))
        .label_style(("sans-serif", 15))
        .axis_desc_style(("sans-serif", 17))
        .draw()
        .map_err(plot_err)?;
    let x = |i: usize| SegmentValue::CenterOf(i as i32);
    for (legend_row, (method, scores)) in series.iter().enumerate() {
        let color = method_color(*method);
        let diverged = scores.iter().filter(|s| s.is_none()).count();
        let label = if diverged > 0 { format!("{method} ({diverged} diverged)") } else { method.to_string() };
        // One line per run of consecutive finite points, so a diverged point leaves a gap.
        for run in scores.iter().enumerate().collect::<Vec<_>>().split(|(_, s)| s.is_none()) {
            let pts: Vec<(SegmentValue<i32>, f64)> = run.iter().map(|(i, s)| (x(*i), s.expect("split at None").log10())).collect();
            chart.draw_series(LineSeries::new(pts.clone(), color.stroke_width(2))).map_err(plot_err)?;
            chart.draw_series(pts.into_iter().map(|p| Circle::new(p, 4, color.filled()))).map_err(plot_err)?;
        }
        // The legend in its own panel beside the plot: it never covers a curve.
        let y = 60 + 26 * legend_row as i32;
        legend.draw(&PathElement::new(vec![(10, y), (36, y)], color.stroke_width(3))).map_err(plot_err)?;
        legend.draw(&Text::new(label, (44, y - 8), ("sans-serif", 15))).map_err(plot_err)?;
    }
    root.present().map_err(plot_err)
}

