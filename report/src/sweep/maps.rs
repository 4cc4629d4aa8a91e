//! Robustness maps (PNG, plotters): for every pair of grid axes and every method a heatmap of the score
//! (last trial's max|e|, the larger joint) with the other axes at their middle value, and for every grid
//! axis a line plot of the score of every method. Cells and points are in axis order, labelled with
//! their values; each heatmap has its own logarithmic colour scale and prints every cell's score
//! ([`super::heatmap`]); diverged points are grey cells reading "diverged", and gaps in the lines.

use std::path::{Path, PathBuf};

use plotters::coord::ranged1d::{IntoSegmentedCoord, SegmentValue, SegmentedCoord};
use plotters::coord::types::RangedCoordi32;
use plotters::prelude::*;
use plotters::style::text_anchor::{HPos, Pos, VPos};

use fosmc::controller::Method;
use fosmc::error::Result;

use super::heatmap::{self, Heatmap};
use super::path::cell;
use super::rows::RunOutcome;
use super::spec::SweepSpec;
use crate::figures::method_color;
use crate::plot::{log_ticks, plot_err, Figure, Ticked};

const LINE_SIZE: (u32, u32) = (1000, 650);

/// A file-name-safe form of a path.
fn slug(path: &str) -> String {
    path.chars().map(|c| if c.is_ascii_alphanumeric() || "._-".contains(c) { c } else { '_' }).collect()
}

/// The axis values as tick labels: as in `runs.csv`, or in four significant digits where that is longer
/// than 8 characters (`215.4` for 215.44346900318845). The line plots show at most ~12, evenly thinned.
fn labels(spec: &SweepSpec, axis: usize) -> Vec<String> {
    spec.axes[axis].values.iter().map(short).collect()
}

/// An axis value as `runs.csv` writes it, or in four significant digits where that is longer than 8
/// characters.
fn short(v: &toml::Value) -> String {
    let text = cell(v);
    match v.as_float() {
        Some(f) if text.len() > 8 => heatmap::value_text(f, 4),
        _ => text,
    }
}

fn tick(labels: &[String], v: &SegmentValue<i32>) -> String {
    let every = labels.len().div_ceil(12).max(1);
    match v {
        SegmentValue::CenterOf(i) if (*i as usize) < labels.len() && (*i as usize).is_multiple_of(every) => {
            labels[*i as usize].clone()
        }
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
        line_plot(spec, outcomes, a)?.save_png(&file)?;
        written.push(file);
    }
    for (name, map) in heatmaps(spec, outcomes, &varied) {
        let file = dir.join(name);
        heatmap::render(&map)?.figure.save_png(&file)?;
        written.push(file);
    }
    Ok(written)
}

/// Every heatmap of the `varied` axes, pair by pair and method by method, with its file name.
fn heatmaps(spec: &SweepSpec, outcomes: &[RunOutcome], varied: &[usize]) -> Vec<(String, Heatmap)> {
    let mut maps = Vec::new();
    for (k, &a) in varied.iter().enumerate() {
        for &b in &varied[k + 1..] {
            let (na, nb) = (spec.axes[a].values.len(), spec.axes[b].values.len());
            for (m, method) in spec.methods.iter().enumerate() {
                let cells = (0..na)
                    .flat_map(|i| (0..nb).map(move |j| (i, j)))
                    .map(|(i, j)| (i, j, score(spec, outcomes, m, grid_point(spec, &[(a, i), (b, j)]))))
                    .collect();
                let name = format!("heatmap_{method}_{}_vs_{}.png", slug(&spec.axes[a].path), slug(&spec.axes[b].path));
                maps.push((name, heatmap_of(spec, *method, (a, b), cells)));
            }
        }
    }
    maps
}

/// What the other axes are fixed at (`path = value, …`; empty when none is).
fn fixed_text(spec: &SweepSpec, shown: &[usize]) -> String {
    let others: Vec<String> = (0..spec.axes.len())
        .filter(|i| !shown.contains(i))
        .map(|i| format!("{} = {}", spec.axes[i].path, short(&spec.axes[i].values[spec.axes[i].values.len() / 2])))
        .collect();
    others.join(", ")
}

/// The heatmap of `method` over the axes `a` (columns) and `b` (rows), the other axes at their middle.
fn heatmap_of(
    spec: &SweepSpec,
    method: Method,
    (a, b): (usize, usize),
    cells: Vec<(usize, usize, Option<f64>)>,
) -> Heatmap {
    Heatmap {
        title: format!("{method}: max(|e1|, |e2|) in the last trial [rad]"),
        subtitle: match fixed_text(spec, &[a, b]) {
            f if f.is_empty() => f,
            f => format!("other axes at their middle value: {f}"),
        },
        x_desc: spec.axes[a].path.clone(),
        y_desc: spec.axes[b].path.clone(),
        x_labels: labels(spec, a),
        y_labels: labels(spec, b),
        cells,
    }
}

/// The line plot of every method's score over axis `a` (the others at their middle value), in memory.
fn line_plot(spec: &SweepSpec, outcomes: &[RunOutcome], a: usize) -> Result<Figure> {
    let la = labels(spec, a);
    let series: Vec<(Method, Vec<Option<f64>>)> = spec
        .methods
        .iter()
        .enumerate()
        .map(|(m, method)| {
            (*method, (0..la.len()).map(|i| score(spec, outcomes, m, grid_point(spec, &[(a, i)]))).collect())
        })
        .collect();
    // A flat line (within 1e-3 decades) keeps a decade of room instead of filling the height.
    let (lo, hi) = heatmap::log_range(series.iter().flat_map(|(_, s)| s.iter().flatten().copied()), 1e-3);
    let legend_labels: Vec<String> = series
        .iter()
        .map(|(method, scores)| match scores.iter().filter(|s| s.is_none()).count() {
            0 => method.to_string(),
            n => format!("{method} ({n} diverged)"),
        })
        .collect();
    let mut rgb = vec![255u8; 3 * LINE_SIZE.0 as usize * LINE_SIZE.1 as usize];
    {
        let canvas = BitMapBackend::with_buffer(&mut rgb, LINE_SIZE).into_drawing_area();
        // The legend in its own panel beside the plot (it never covers a curve), as wide as its longest
        // label needs: a 26 px sample, 8 px, the label, 14 px to the edge.
        let legend_font = ("sans-serif", 15).into_font();
        let mut legend_w = 0;
        for l in &legend_labels {
            legend_w = legend_w.max(canvas.estimate_text_size(l, &legend_font.color(&BLACK)).map_err(plot_err)?.0);
        }
        let (left, legend) = canvas.split_horizontally(LINE_SIZE.0 - (10 + 26 + 8 + legend_w + 14).max(150));
        let fixed = fixed_text(spec, &[a]);
        let subtitle = if fixed.is_empty() { fixed } else { format!("other axes at their middle value: {fixed}") };
        let title = format!("max(|e1|, |e2|) in the last trial over {}", spec.axes[a].path);
        let (below, _) = heatmap::titles(&left, &[(&title, 18), (&subtitle, 15)], 14)?;
        // log10 of the score on a linear axis with ticks at 1, 2, 5 × 10^k (or nice values of a narrow
        // range), labelled with the score itself.
        let pad = (hi - lo) * 0.08;
        let (y0, y1) = (lo - pad, hi + pad);
        let ticks = log_ticks(y0, y1);
        let tick_text: Vec<(f64, String)> = ticks
            .iter()
            .copied()
            .zip(heatmap::tick_labels(&ticks.iter().map(|t| 10f64.powf(*t)).collect::<Vec<_>>()))
            .collect();
        let y_axis = Ticked { lo: y0, hi: y1, ticks };
        let mut chart = ChartBuilder::on(&left.margin(below, 0, 0, 0))
            .margin(14)
            .x_label_area_size(55)
            .y_label_area_size(85)
            .build_cartesian_2d(segments(la.len()), y_axis)
            .map_err(plot_err)?;
        chart
            .configure_mesh()
            .x_desc(spec.axes[a].path.as_str())
            .disable_x_mesh()
            .y_desc("max(|e1|, |e2|) of the last trial [rad], log scale")
            .x_labels(la.len() + 1)
            .x_label_formatter(&|v| tick(&la, v))
            .y_label_formatter(&|v| tick_text.iter().find(|(t, _)| t == v).map_or_else(String::new, |(_, l)| l.clone()))
            .label_style(("sans-serif", 15))
            .axis_desc_style(("sans-serif", 17))
            .draw()
            .map_err(plot_err)?;
        let x = |i: usize| SegmentValue::CenterOf(i as i32);
        for (row, ((method, scores), label)) in series.iter().zip(&legend_labels).enumerate() {
            let color = method_color(*method);
            // One line per run of consecutive finite points, so a diverged point leaves a gap.
            for run in scores.iter().enumerate().collect::<Vec<_>>().split(|(_, s)| s.is_none()) {
                let pts: Vec<(SegmentValue<i32>, f64)> =
                    run.iter().map(|(i, s)| (x(*i), s.expect("split at None").log10())).collect();
                chart.draw_series(LineSeries::new(pts.clone(), color.stroke_width(2))).map_err(plot_err)?;
                chart.draw_series(pts.into_iter().map(|p| Circle::new(p, 4, color.filled()))).map_err(plot_err)?;
            }
            let y = below + 30 + 26 * row as i32;
            legend.draw(&PathElement::new(vec![(10, y), (36, y)], color.stroke_width(3))).map_err(plot_err)?;
            legend
                .draw(&Text::new(
                    label.as_str(),
                    (44, y),
                    legend_font.color(&BLACK).pos(Pos::new(HPos::Left, VPos::Center)),
                ))
                .map_err(plot_err)?;
        }
        canvas.present().map_err(plot_err)?;
    }
    Ok(Figure { width: LINE_SIZE.0, height: LINE_SIZE.1, rgb, plot_rects: Vec::new(), legend_rect: None })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::sweep::rows::Divergence;
    use fosmc::metrics::TrialMetrics;

    /// Two methods over a 3 × 4 grid with a third axis of 3 values; method 0 scores 0.02–0.08 rad, method 1
    /// 0.018–0.023 rad (as fismsc and rfismsc do), each with one diverged run.
    fn sweep() -> (SweepSpec, Vec<RunOutcome>) {
        let spec = SweepSpec::from_toml_str(
            "methods = [\"fismsc\", \"rfismsc\"]\n[axes]\n\"controller.beta\" = [0.5, 0.7, 0.9]\n\"controller.model_scale\" = [0.6, 0.8, 1.0, 1.2]\n\"controller.k\" = [20, 50, 80]\n",
        )
        .unwrap();
        let points = spec.points();
        let outcomes = (0..2 * points)
            .map(|run| {
                let (m, g) = (run / points, run % points);
                let (lo, hi): (f64, f64) = if m == 0 { (0.02, 0.08) } else { (0.018, 0.023) };
                let score = lo * (hi / lo).powf(g as f64 / (points - 1) as f64);
                let metrics = [
                    TrialMetrics { max_abs_e: score, ..TrialMetrics::default() },
                    TrialMetrics { max_abs_e: score / 2.0, ..TrialMetrics::default() },
                ];
                let diverged = (g == 7 + m).then_some(Divergence { trial: 1, time: 0.1 });
                RunOutcome { run, trials: vec![metrics], diverged }
            })
            .collect();
        (spec, outcomes)
    }

    /// Each method's map is coloured over its own smallest to largest score, not over the pair's: the
    /// colour range of every map is log10 of the min and max of exactly its own cells.
    #[test]
    fn every_heatmap_has_the_colour_range_of_its_own_scores() {
        let (spec, outcomes) = sweep();
        let maps = heatmaps(&spec, &outcomes, &[0, 1, 2]);
        assert_eq!(maps.len(), 3 * 2);
        for (name, map) in &maps {
            let scores: Vec<f64> = map.cells.iter().filter_map(|c| c.2).collect();
            assert!(scores.len() + 1 >= map.cells.len() && !scores.is_empty(), "{name}");
            let (lo, hi) = scores.iter().fold((f64::INFINITY, 0f64), |(lo, hi), s| (lo.min(*s), hi.max(*s)));
            assert_eq!(map.range(), (lo.log10(), hi.log10()), "{name}");
            // rfismsc's own range lies inside 0.018–0.023, far narrower than fismsc's.
            if name.contains("rfismsc") {
                assert!(lo >= 0.018 && hi <= 0.023 + 1e-12, "{name}: {lo}–{hi}");
            }
        }
    }

    /// A line plot keeps every text inside the image: its outermost 3 px stay white (a title, axis name or
    /// legend entry cut off at an edge leaves ink there), with six methods' legend entries counting
    /// divergences and a long list of fixed axes.
    #[test]
    fn line_plots_keep_their_texts_inside_the_image() {
        let text = "methods = [\"ismc\", \"rism\", \"fism\", \"rfism\", \"fismsc\", \"rfismsc\"]\n[axes]\n\"controller.beta\" = [0.5, 0.7, 0.9]\n\"plant.disturbance.amplitude\" = { logspace = [1, 3, 12] }\n\"controller.adaptation_gain\" = [10, 100]\n\"controller.fractional.memory_length\" = [100, 1000]\n";
        let spec = SweepSpec::from_toml_str(text).unwrap();
        let points = spec.points();
        let outcomes: Vec<RunOutcome> = (0..6 * points)
            .map(|run| {
                let score = 1e-4 * (1.0 + (run % 17) as f64);
                let metrics = [TrialMetrics { max_abs_e: score, ..TrialMetrics::default() }; 2];
                RunOutcome {
                    run,
                    trials: vec![metrics],
                    diverged: (run % 5 == 0).then_some(Divergence { trial: 1, time: 0.1 }),
                }
            })
            .collect();
        for a in 0..spec.axes.len() {
            let f = line_plot(&spec, &outcomes, a).unwrap();
            let (w, h) = (f.width, f.height);
            for y in 0..h {
                for x in (0..w).filter(|&x| x < 3 || x >= w - 3 || y < 3 || y >= h - 3) {
                    assert_eq!(f.pixel(x, y), WHITE, "axis {a}: ink at ({x}, {y}), on the image's edge");
                }
            }
        }
    }
}
