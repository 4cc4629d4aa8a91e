//! Drawing helpers for the figures (plotters on an in-memory RGB canvas): panels of line series that stay
//! inside their plot area, whatever the data.
//!
//! - A series is clipped to the panel's ranges in data coordinates (Liang–Barsky), so a value far outside (or
//!   1e300) never reaches the pixel mapping; non-finite points are dropped and break the line there.
//! - A dense series is reduced per pixel column to first, min, max, last (the M4 envelope): at most four
//!   vertices per column, and the rasterised line is the one the full series would give, with no polygon
//!   joins (every segment is drawn on its own, 1 px wide when the series has more points than half the
//!   columns, else 2 px inside a 1 px inset).
//! - Axis ticks are "nice" multiples (1, 2, 5 × 10^k) labelled with exactly the decimals the step needs: an
//!   integer axis reads `1 2 … 10`, zero reads `0` (never `-0.0`), `25000` has no `.0`.
//! - A logarithmic y axis ([`Axes::y_log`]) is for metrics that differ by orders of magnitude between the
//!   methods (an MJCF arm's max|e| spans 1e-4 to 1 rad): the series are drawn as log10 of the values (values
//!   ≤ 0 break the line like non-finite ones) with ticks at 1, 2, 5 × 10^k (or decades only) labelled as
//!   values (`0.01`, `2e-4`).
//! - [`render_grid`] lays panels out in rows × columns (one panel per joint of an n-joint arm), optionally
//!   under one legend for all panels in a strip at the top (the panels then draw none: six methods' legend
//!   would cover a fifth of a 330 px panel).
//!
//! [`render`] and [`render_grid`] render into memory and report every panel's plot rectangle, so a test can check where the
//! pixels went; [`Figure::save_png`] writes the file.

use std::path::Path;

use plotters::coord::Shift;
use plotters::prelude::*;

use fosmc::error::{Error, Result};

/// One panel's drawing area on a [`render`] canvas.
pub type Area<'a> = DrawingArea<BitMapBackend<'a>, Shift>;

/// A pixel rectangle in canvas coordinates: x in `x0..x1`, y in `y0..y1` (end exclusive).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct PlotRect {
    pub x0: i32,
    pub y0: i32,
    pub x1: i32,
    pub y1: i32,
}

impl PlotRect {
    pub fn contains(&self, x: i32, y: i32) -> bool {
        x >= self.x0 && x < self.x1 && y >= self.y0 && y < self.y1
    }
}

/// How a series is stroked.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Stroke {
    Solid,
    /// Dashes of 6 px with 4 px gaps (a reference or target line).
    Dashed,
}

/// One curve: legend label, points (x, y), colour, stroke.
#[derive(Debug, Clone)]
pub struct Series {
    pub label: String,
    pub points: Vec<(f64, f64)>,
    pub color: RGBColor,
    pub stroke: Stroke,
}

/// A panel's title, axis labels and ranges. `y_range: None` fits the finite data inside `x_range` (5 % pad).
/// An integer axis has ticks at integers only, labelled without decimals.
#[derive(Debug, Clone)]
pub struct Axes<'a> {
    pub title: &'a str,
    pub x_label: &'a str,
    pub y_label: &'a str,
    pub x_range: (f64, f64),
    pub y_range: Option<(f64, f64)>,
    pub x_integer: bool,
    pub y_integer: bool,
    /// A log10 y axis (`y_range` then in data units, > 0; `y_integer` ignored).
    pub y_log: bool,
    /// The legend in the plot area's upper right (off where the figure has one for all panels).
    pub legend: bool,
}

impl<'a> Axes<'a> {
    pub fn new(title: &'a str, x_label: &'a str, y_label: &'a str, x_range: (f64, f64)) -> Self {
        Axes {
            title,
            x_label,
            y_label,
            x_range,
            y_range: None,
            x_integer: false,
            y_integer: false,
            y_log: false,
            legend: true,
        }
    }
}

/// A rendered figure: RGB pixels, the plot rectangle of every panel drawn on it, and the strip of the
/// figure's legend if it has one.
pub struct Figure {
    pub width: u32,
    pub height: u32,
    pub rgb: Vec<u8>,
    pub plot_rects: Vec<PlotRect>,
    pub legend_rect: Option<PlotRect>,
}

/// One entry of a figure's legend: label, colour, stroke (as the series it names).
pub type LegendEntry = (String, RGBColor, Stroke);

/// Height of the legend strip of [`render_grid`] \[px\].
pub const LEGEND_STRIP: u32 = 36;

impl Figure {
    /// The colour of pixel (x, y).
    pub fn pixel(&self, x: u32, y: u32) -> RGBColor {
        let i = 3 * (y as usize * self.width as usize + x as usize);
        RGBColor(self.rgb[i], self.rgb[i + 1], self.rgb[i + 2])
    }

    /// Pixels of exactly `color` outside every plot rectangle (and outside the legend strip).
    pub fn pixels_outside_plots(&self, color: RGBColor) -> usize {
        let mut n = 0;
        for y in 0..self.height {
            for x in 0..self.width {
                let (xi, yi) = (x as i32, y as i32);
                if self.pixel(x, y) == color
                    && !self.plot_rects.iter().chain(&self.legend_rect).any(|r| r.contains(xi, yi))
                {
                    n += 1;
                }
            }
        }
        n
    }

    /// Pixels of exactly `color` anywhere.
    pub fn pixels_of(&self, color: RGBColor) -> usize {
        self.rgb.chunks_exact(3).filter(|p| p[0] == color.0 && p[1] == color.1 && p[2] == color.2).count()
    }

    /// Write the figure as an 8-bit RGB PNG.
    pub fn save_png(&self, path: &Path) -> Result<()> {
        image::save_buffer_with_format(
            path,
            &self.rgb,
            self.width,
            self.height,
            image::ColorType::Rgb8,
            image::ImageFormat::Png,
        )
        .map_err(plot_err)
    }
}

/// A white canvas split into `rows` panels stacked vertically; `draw` fills them and returns their plot
/// rectangles (from [`panel`]).
pub fn render(size: (u32, u32), rows: usize, draw: impl FnOnce(&[Area]) -> Result<Vec<PlotRect>>) -> Result<Figure> {
    render_grid(size, (rows, 1), &[], draw)
}

/// A white canvas split into `rows × cols` panels, row by row (`areas[r * cols + c]`), under a strip of
/// [`LEGEND_STRIP`] px with `legend`'s entries side by side, centred (no strip if `legend` is empty); `draw`
/// fills the panels (or leaves some blank) and returns their plot rectangles.
pub fn render_grid(
    size: (u32, u32),
    (rows, cols): (usize, usize),
    legend: &[LegendEntry],
    draw: impl FnOnce(&[Area]) -> Result<Vec<PlotRect>>,
) -> Result<Figure> {
    let mut rgb = vec![255u8; 3 * size.0 as usize * size.1 as usize];
    let legend_rect =
        (!legend.is_empty()).then_some(PlotRect { x0: 0, y0: 0, x1: size.0 as i32, y1: LEGEND_STRIP as i32 });
    let plot_rects = {
        let root = BitMapBackend::with_buffer(&mut rgb, size).into_drawing_area();
        let panels = if legend.is_empty() {
            root.clone()
        } else {
            let (strip, panels) = root.split_vertically(LEGEND_STRIP);
            legend_strip(&strip, legend)?;
            panels
        };
        let areas = panels.split_evenly((rows, cols));
        let rects = draw(&areas)?;
        root.present().map_err(plot_err)?;
        rects
    };
    Ok(Figure { width: size.0, height: size.1, rgb, plot_rects, legend_rect })
}

/// The entries side by side, centred in `strip`: a 24 px sample of the stroke, the label, 24 px of space.
fn legend_strip(strip: &Area, legend: &[LegendEntry]) -> Result<()> {
    let text = ("sans-serif", 18).into_font().color(&BLACK).pos(plotters::style::text_anchor::Pos::new(
        plotters::style::text_anchor::HPos::Left,
        plotters::style::text_anchor::VPos::Center,
    ));
    let widths: Vec<i32> = legend
        .iter()
        .map(|(label, _, _)| strip.estimate_text_size(label, &text).map(|(w, _)| 30 + w as i32 + 24).map_err(plot_err))
        .collect::<Result<_>>()?;
    let (w, h) = strip.dim_in_pixel();
    let mut x = ((w as i32 - widths.iter().sum::<i32>()) / 2).max(4);
    let y = h as i32 / 2;
    for ((label, color, stroke), width) in legend.iter().zip(widths) {
        let sample = vec![(x, y), (x + 24, y)];
        match stroke {
            Stroke::Solid => strip.draw(&PathElement::new(sample, color.stroke_width(3))).map_err(plot_err)?,
            Stroke::Dashed => {
                for d in dashes(&sample, 6.0, 4.0) {
                    strip.draw(&PathElement::new(d, color.stroke_width(2))).map_err(plot_err)?;
                }
            }
        }
        strip.draw(&Text::new(label.as_str(), (x + 30, y), text.clone())).map_err(plot_err)?;
        x += width;
    }
    Ok(())
}

pub fn plot_err<E: std::fmt::Debug>(e: E) -> Error {
    Error::Io(format!("plotting: {e:?}"))
}

/// A linear f64 axis whose tick marks (and mesh lines) are exactly the given values.
pub(crate) struct Ticked {
    pub(crate) lo: f64,
    pub(crate) hi: f64,
    pub(crate) ticks: Vec<f64>,
}

impl Ranged for Ticked {
    type FormatOption = plotters::coord::ranged1d::DefaultFormatting;
    type ValueType = f64;
    fn map(&self, v: &f64, limit: (i32, i32)) -> i32 {
        plotters::coord::types::RangedCoordf64::from(self.lo..self.hi).map(v, limit)
    }
    fn key_points<H: plotters::coord::ranged1d::KeyPointHint>(&self, hint: H) -> Vec<f64> {
        if hint.weight().allow_light_points() {
            Vec::new()
        } else {
            self.ticks.clone()
        }
    }
    fn range(&self) -> std::ops::Range<f64> {
        self.lo..self.hi
    }
}

/// Tick positions for `[lo, hi]`: multiples `k · step` with step 1, 2 or 5 × 10^n chosen for about `target`
/// ticks (at least 1 on an integer axis), and the decimals the step needs.
pub fn ticks(lo: f64, hi: f64, target: usize, integer: bool) -> (Vec<f64>, usize) {
    if !(lo.is_finite() && hi.is_finite()) || hi <= lo {
        return (vec![lo], 0);
    }
    let raw = (hi - lo) / target.max(1) as f64;
    let mag = 10f64.powf(raw.log10().floor());
    let mut step =
        [1.0, 2.0, 5.0, 10.0].iter().map(|m| m * mag).find(|s| *s >= raw * (1.0 - 1e-12)).unwrap_or(10.0 * mag);
    if integer {
        step = step.max(1.0).round();
    }
    let decimals = if step >= 1.0 { 0 } else { (-step.log10().floor()) as usize };
    let (k0, k1) = ((lo / step - 1e-9).ceil() as i64, (hi / step + 1e-9).floor() as i64);
    let ticks = (k0..=k1).map(|k| if k == 0 { 0.0 } else { k as f64 * step }).collect();
    (ticks, decimals)
}

/// Tick positions (log10 of the values) for a log axis over the exponents `[lo, hi]`: m · 10^k with m in
/// {1} when the axis spans 4 decades or more (every j-th decade beyond 10), {1, 2, 5} from 1 decade, 1…9
/// below; where that gives fewer than two ticks, two or more linear ticks of the values.
pub fn log_ticks(lo: f64, hi: f64) -> Vec<f64> {
    if !(lo.is_finite() && hi.is_finite()) || hi <= lo {
        return vec![lo];
    }
    let span = hi - lo;
    let mantissas: &[f64] = if span >= 4.0 {
        &[1.0]
    } else if span >= 1.0 {
        &[1.0, 2.0, 5.0]
    } else {
        &[1.0, 2.0, 3.0, 4.0, 5.0, 6.0, 7.0, 8.0, 9.0]
    };
    let every = (span / 10.0).ceil().max(1.0) as i64;
    let mut out = Vec::new();
    for k in (lo.floor() as i64)..=(hi.ceil() as i64) {
        if k.rem_euclid(every) != 0 {
            continue;
        }
        for m in mantissas {
            let v = m.log10() + k as f64;
            if v >= lo - 1e-9 && v <= hi + 1e-9 {
                out.push(v);
            }
        }
    }
    if out.len() < 2 {
        let (values, _) = ticks(10f64.powf(lo), 10f64.powf(hi), 4, false);
        out = values.into_iter().filter(|v| *v > 0.0).map(f64::log10).collect();
    }
    out
}

/// The label of a log-axis tick at exponent `v`: the value 10^v, plain from 0.001 to 1000 (`0.05`, `200`),
/// else `m·e·k` (`2e-4`); three significant digits where the value is no m · 10^k.
pub fn log_label(v: f64) -> String {
    let k = (v + 1e-9).floor();
    let m = 10f64.powf(v - k);
    if (m - m.round()).abs() > 1e-6 {
        return format!("{:.2e}", 10f64.powf(v));
    }
    let (m, k) = (m.round(), k as i32);
    if (-3..=3).contains(&k) {
        tick_label(m * 10f64.powi(k), (-k).max(0) as usize)
    } else {
        format!("{m}e{k}")
    }
}

/// A tick label with `decimals` decimals; never `-0`.
pub fn tick_label(v: f64, decimals: usize) -> String {
    let s = format!("{v:.decimals$}");
    if s.trim_start_matches('-').chars().all(|c| c == '0' || c == '.') {
        s.trim_start_matches('-').to_string()
    } else {
        s
    }
}

/// The y range that fits the finite points of `series` with x inside `x_range`, padded by 5 %.
pub fn fit_y(series: &[Series], x_range: (f64, f64)) -> (f64, f64) {
    let (mut lo, mut hi) = (f64::INFINITY, f64::NEG_INFINITY);
    for &(x, y) in series.iter().flat_map(|s| &s.points) {
        if x >= x_range.0 && x <= x_range.1 && y.is_finite() {
            lo = lo.min(y);
            hi = hi.max(y);
        }
    }
    if !(lo.is_finite() && hi.is_finite()) {
        return (-1.0, 1.0);
    }
    let pad = ((hi - lo) * 0.05).max(1e-9 * lo.abs().max(hi.abs()).max(1.0));
    (lo - pad, hi + pad)
}

/// Draw `series` on `area` with `axes`; returns the plot rectangle (canvas pixels).
pub fn panel(area: &Area, axes: &Axes, series: &[Series]) -> Result<PlotRect> {
    let logged: Vec<Series>;
    let series = if axes.y_log {
        let log = |y: f64| if y > 0.0 { y.log10() } else { f64::NAN };
        logged = series
            .iter()
            .map(|s| Series {
                label: s.label.clone(),
                points: s.points.iter().map(|&(x, y)| (x, log(y))).collect(),
                color: s.color,
                stroke: s.stroke,
            })
            .collect();
        &logged[..]
    } else {
        series
    };
    let (x0, x1) = axes.x_range;
    let y_range = if axes.y_log { axes.y_range.map(|(a, b)| (a.log10(), b.log10())) } else { axes.y_range };
    let (y0, y1) = y_range.unwrap_or_else(|| fit_y(series, axes.x_range));
    let (xt, xd) = ticks(x0, x1, 10, axes.x_integer);
    let (yt, yd) = if axes.y_log { (log_ticks(y0, y1), 0) } else { ticks(y0, y1, 10, axes.y_integer) };
    let y_label = |v: &f64| if axes.y_log { log_label(*v) } else { tick_label(*v, yd) };
    let mut chart = ChartBuilder::on(area)
        .caption(axes.title, ("sans-serif", 20))
        .margin(8)
        .x_label_area_size(40)
        .y_label_area_size(70)
        .build_cartesian_2d(Ticked { lo: x0, hi: x1, ticks: xt }, Ticked { lo: y0, hi: y1, ticks: yt })
        .map_err(plot_err)?;
    chart
        .configure_mesh()
        .x_desc(axes.x_label)
        .y_desc(axes.y_label)
        .x_label_formatter(&|v| tick_label(*v, xd))
        .y_label_formatter(&y_label)
        .bold_line_style(BLACK.mix(0.15))
        .draw()
        .map_err(plot_err)?;
    let plot = chart.plotting_area();
    let (px, py) = plot.get_pixel_range();
    let rect = PlotRect { x0: px.start, y0: py.start, x1: px.end, y1: py.end };
    let screen = plot.use_screen_coord();
    for s in series {
        let width: u32 =
            if s.stroke == Stroke::Solid && s.points.len() * 2 <= (rect.x1 - rect.x0) as usize { 2 } else { 1 };
        for run in pixel_runs(&s.points, (x0, x1, y0, y1), rect, width as i32 - 1) {
            match s.stroke {
                Stroke::Solid => {
                    let hidden = if width == 1 { hidden_steps(&run) } else { vec![false; run.len()] };
                    for (w, &hidden) in run.windows(2).zip(&hidden) {
                        if !hidden {
                            screen
                                .draw(&PathElement::new(vec![w[0], w[1]], s.color.stroke_width(width)))
                                .map_err(plot_err)?;
                        }
                    }
                }
                Stroke::Dashed => {
                    for d in dashes(&run, 6.0, 4.0) {
                        screen.draw(&PathElement::new(d, s.color.stroke_width(1))).map_err(plot_err)?;
                    }
                }
            }
        }
        if axes.legend {
            let color = s.color;
            chart
                .draw_series(std::iter::empty::<PathElement<(f64, f64)>>())
                .map_err(plot_err)?
                .label(&s.label)
                .legend(move |(x, y)| PathElement::new(vec![(x, y), (x + 18, y)], color.stroke_width(2)));
        }
    }
    if axes.legend {
        chart
            .configure_series_labels()
            .background_style(WHITE.mix(0.85))
            .border_style(BLACK)
            .position(SeriesLabelPosition::UpperRight)
            .draw()
            .map_err(plot_err)?;
    }
    Ok(rect)
}

/// Clip the segment (a, b) to the box; None if nothing of it is inside (Liang–Barsky).
fn clip(a: (f64, f64), b: (f64, f64), (x0, x1, y0, y1): (f64, f64, f64, f64)) -> Option<((f64, f64), (f64, f64))> {
    let (dx, dy) = (b.0 - a.0, b.1 - a.1);
    let (mut t0, mut t1) = (0.0f64, 1.0f64);
    for (p, q) in [(-dx, a.0 - x0), (dx, x1 - a.0), (-dy, a.1 - y0), (dy, y1 - a.1)] {
        if p == 0.0 {
            if q < 0.0 {
                return None;
            }
        } else {
            let r = q / p;
            if p < 0.0 {
                t0 = t0.max(r);
            } else {
                t1 = t1.min(r);
            }
        }
    }
    if t0.is_nan() || t1.is_nan() || t0 > t1 {
        return None;
    }
    Some(((a.0 + t0 * dx, a.1 + t0 * dy), (a.0 + t1 * dx, a.1 + t1 * dy)))
}

/// The visible polylines of `points` in canvas pixels: non-finite points dropped (the line breaks there),
/// segments clipped to the data box shrunk by `inset` pixels, each run reduced to first/min/max/last per
/// pixel column.
fn pixel_runs(
    points: &[(f64, f64)],
    (x0, x1, y0, y1): (f64, f64, f64, f64),
    rect: PlotRect,
    inset: i32,
) -> Vec<Vec<(i32, i32)>> {
    let (w, h) = (f64::from((rect.x1 - rect.x0 - 1).max(1)), f64::from((rect.y1 - rect.y0 - 1).max(1)));
    let (sx, sy) = ((x1 - x0) / w, (y1 - y0) / h);
    let inset = f64::from(inset);
    let bounds = (x0 + inset * sx, x1 - inset * sx, y0 + inset * sy, y1 - inset * sy);
    let to_px =
        |(x, y): (f64, f64)| (rect.x0 + ((x - x0) / sx).round() as i32, rect.y1 - 1 - ((y - y0) / sy).round() as i32);
    let mut runs: Vec<Vec<(i32, i32)>> = Vec::new();
    let mut current: Vec<(i32, i32)> = Vec::new();
    let finish = |current: &mut Vec<(i32, i32)>, runs: &mut Vec<Vec<(i32, i32)>>| {
        if !current.is_empty() {
            runs.push(m4(std::mem::take(current)));
        }
    };
    let mut prev: Option<(f64, f64)> = None;
    for &p in points {
        if !(p.0.is_finite() && p.1.is_finite()) {
            finish(&mut current, &mut runs);
            prev = None;
            continue;
        }
        if let Some(a) = prev {
            match clip(a, p, bounds) {
                Some((ca, cb)) => {
                    let (pa, pb) = (to_px(ca), to_px(cb));
                    if current.last() != Some(&pa) {
                        finish(&mut current, &mut runs);
                        current.push(pa);
                    }
                    current.push(pb);
                    if cb != p {
                        finish(&mut current, &mut runs);
                    }
                }
                None => finish(&mut current, &mut runs),
            }
        }
        prev = Some(p);
    }
    finish(&mut current, &mut runs);
    runs
}

/// Per pixel column, keep the first, lowest, highest and last vertex (in drawing order).
fn m4(run: Vec<(i32, i32)>) -> Vec<(i32, i32)> {
    let mut out: Vec<(i32, i32)> = Vec::with_capacity(run.len().min(4 * 2048));
    let mut i = 0;
    while i < run.len() {
        let col = run[i].0;
        let mut j = i;
        let (mut lo, mut hi) = (i, i);
        while j < run.len() && run[j].0 == col {
            if run[j].1 < run[lo].1 {
                lo = j;
            }
            if run[j].1 > run[hi].1 {
                hi = j;
            }
            j += 1;
        }
        let mut keep = [i, lo, hi, j - 1];
        keep.sort_unstable();
        for k in keep {
            if out.last() != Some(&run[k]) {
                out.push(run[k]);
            }
        }
        i = j;
    }
    out
}

/// For each segment `run[k] → run[k + 1]` of a one-pixel polyline: whether drawing it changes no pixel.
/// That holds for a step to the next pixel column when both columns hold two or more consecutive vertices
/// (so their vertical segments paint every row between their lowest and highest vertex) and the step's
/// rows lie inside both of those extents: a line of one column's step paints only pixels of those two
/// columns, in those rows, which the vertical segments paint in the same opaque colour. It is what a chattering
/// signal looks like after [`m4`] (full-height columns joined by full-height diagonals, which the
/// rasteriser draws pixel by pixel, anti-aliased): skipping them draws the chattering torque figure in
/// 0.7× the time and every `reproduce` figure pixel for pixel the same (checked on all eleven; the unit
/// test `hidden_steps_change_no_pixel`).
fn hidden_steps(run: &[(i32, i32)]) -> Vec<bool> {
    // The rows painted by each vertex's column group (consecutive vertices of one x): all between its
    // lowest and highest vertex if it has two or more, none (an empty range) if it has one.
    let mut extent = vec![(0, 0); run.len()];
    let mut i = 0;
    while i < run.len() {
        let mut j = i;
        let (mut lo, mut hi) = (run[i].1, run[i].1);
        while j < run.len() && run[j].0 == run[i].0 {
            (lo, hi) = (lo.min(run[j].1), hi.max(run[j].1));
            j += 1;
        }
        extent[i..j].fill(if j - i >= 2 { (lo, hi) } else { (i32::MAX, i32::MIN) });
        i = j;
    }
    run.windows(2)
        .zip(extent.windows(2))
        .map(|(w, e)| {
            let (lo, hi) = (w[0].1.min(w[1].1), w[0].1.max(w[1].1));
            (w[1].0 - w[0].0).abs() == 1 && e.iter().all(|&(a, b)| a <= lo && hi <= b)
        })
        .collect()
}

/// The "on" pieces of a dash pattern along a pixel polyline.
fn dashes(run: &[(i32, i32)], on: f64, off: f64) -> Vec<Vec<(i32, i32)>> {
    let mut out = Vec::new();
    let mut piece: Vec<(i32, i32)> = Vec::new();
    let (mut drawing, mut left) = (true, on);
    for w in run.windows(2) {
        let (a, b) = ((f64::from(w[0].0), f64::from(w[0].1)), (f64::from(w[1].0), f64::from(w[1].1)));
        let len = (b.0 - a.0).hypot(b.1 - a.1);
        let mut at = 0.0;
        while at < len {
            let step = left.min(len - at);
            let p =
                |t: f64| ((a.0 + (b.0 - a.0) * t / len).round() as i32, (a.1 + (b.1 - a.1) * t / len).round() as i32);
            if drawing {
                if piece.is_empty() {
                    piece.push(p(at));
                }
                piece.push(p(at + step));
            }
            at += step;
            left -= step;
            if left <= 0.0 {
                if drawing && piece.len() > 1 {
                    out.push(std::mem::take(&mut piece));
                }
                piece.clear();
                drawing = !drawing;
                left = if drawing { on } else { off };
            }
        }
    }
    if piece.len() > 1 {
        out.push(piece);
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The pixels of a one-pixel polyline drawn segment by segment, all of them or only those
    /// [`hidden_steps`] does not hide.
    fn draw_run(run: &[(i32, i32)], skip_hidden: bool) -> Vec<u8> {
        let (w, h) = (200u32, 120u32);
        let mut rgb = vec![255u8; 3 * (w * h) as usize];
        {
            let root = BitMapBackend::with_buffer(&mut rgb, (w, h)).into_drawing_area();
            let hidden = hidden_steps(run);
            for (seg, &hide) in run.windows(2).zip(&hidden) {
                if !(skip_hidden && hide) {
                    root.draw(&PathElement::new(vec![seg[0], seg[1]], RGBColor(214, 39, 40).stroke_width(1))).unwrap();
                }
            }
            root.present().unwrap();
        }
        rgb
    }

    /// Hiding the steps changes no pixel: on chattering runs (full-height columns, as `m4` leaves a
    /// signal that switches every sample), smooth steep and shallow runs, single-vertex columns and
    /// random mixtures; and it does hide most steps of the chattering run.
    #[test]
    fn hidden_steps_change_no_pixel() {
        let mut rng = 0x2545_F491_4F6C_DD1Du64;
        let mut next = |m: i32| {
            rng ^= rng << 13;
            rng ^= rng >> 7;
            rng ^= rng << 17;
            (rng % m as u64) as i32
        };
        let chatter: Vec<(i32, i32)> =
            m4((0..1600).map(|k| (10 + k / 9, if k % 2 == 0 { 10 + k % 7 } else { 100 - k % 5 })).collect());
        let steep: Vec<(i32, i32)> = m4((0..400).map(|k| (20 + k / 5, 110 - k / 4)).collect());
        let shallow: Vec<(i32, i32)> = (0..150).map(|k| (20 + k, 60 + k / 30)).collect();
        let random: Vec<(i32, i32)> = m4((0..3000).map(|k| (5 + k / 17, 5 + next(110))).collect());
        let mixed: Vec<(i32, i32)> =
            m4((0..900).map(|k| (5 + k / (1 + next(4)), if next(3) == 0 { 5 + next(110) } else { 50 })).collect());
        for (name, run) in
            [("chatter", &chatter), ("steep", &steep), ("shallow", &shallow), ("random", &random), ("mixed", &mixed)]
        {
            assert_eq!(draw_run(run, true), draw_run(run, false), "{name}: hiding changed pixels");
        }
        let hidden = hidden_steps(&chatter).iter().filter(|&&h| h).count();
        let steps = chatter.windows(2).filter(|w| w[1].0 != w[0].0).count();
        assert!(hidden * 2 > steps, "only {hidden} of {steps} steps hidden");
    }

    #[test]
    fn tick_labels_are_integers_on_integer_axes_and_never_negative_zero() {
        let (t, d) = ticks(1.0, 10.0, 10, true);
        let labels: Vec<String> = t.iter().map(|v| tick_label(*v, d)).collect();
        assert_eq!(labels, ["1", "2", "3", "4", "5", "6", "7", "8", "9", "10"]);
        let (t, d) = ticks(-1_000.0, 26_000.0, 10, false);
        let labels: Vec<String> = t.iter().map(|v| tick_label(*v, d)).collect();
        assert!(labels.contains(&"0".to_string()) && labels.contains(&"25000".to_string()), "{labels:?}");
        assert!(labels.iter().all(|l| !l.contains('.')), "{labels:?}");
        let (t, d) = ticks(-1.1, 1.1, 10, false);
        let labels: Vec<String> = t.iter().map(|v| tick_label(*v, d)).collect();
        assert_eq!(labels, ["-1.0", "-0.5", "0.0", "0.5", "1.0"]);
        assert!(!labels.iter().any(|l| l == "-0.0" || l == "-0" || l.contains("0000000")), "{labels:?}");
        assert_eq!(tick_label(-0.0004, 3), "0.000");
    }

    #[test]
    fn log_ticks_are_values_of_one_two_five_times_a_power_of_ten() {
        let labels =
            |lo: f64, hi: f64| log_ticks(lo.log10(), hi.log10()).iter().map(|v| log_label(*v)).collect::<Vec<_>>();
        assert_eq!(labels(1e-5, 2.0), ["1e-5", "1e-4", "0.001", "0.01", "0.1", "1"]);
        assert_eq!(labels(1.5e-4, 3e-2), ["2e-4", "5e-4", "0.001", "0.002", "0.005", "0.01", "0.02"]);
        assert_eq!(labels(4.5e-5, 9.5e-5), ["5e-5", "6e-5", "7e-5", "8e-5", "9e-5"]);
        // Less than one tick of the 1…9 pattern: linear ticks of the values.
        let narrow = labels(2.02e-4, 2.09e-4);
        assert!(narrow.len() >= 2 && narrow.iter().all(|l| l.contains("e-4")), "{narrow:?}");
        // 30 decades: every third decade only.
        assert_eq!(log_ticks(-30.0, 0.0).len(), 11);
        assert_eq!(log_label(0.0), "1");
        assert_eq!(log_label(2.0f64.log10() + 3.0), "2000");
    }

    #[test]
    fn clipping_keeps_segments_inside_the_box() {
        let b = (0.0, 1.0, 0.0, 1.0);
        assert_eq!(clip((-1.0, 0.5), (2.0, 0.5), b), Some(((0.0, 0.5), (1.0, 0.5))));
        assert_eq!(clip((0.0, 2.0), (1.0, 3.0), b), None);
        let ((ax, ay), (bx, by)) = clip((0.5, 0.5), (0.5, 1e300), b).unwrap();
        assert_eq!((ax, ay, bx, by), (0.5, 0.5, 0.5, 1.0));
    }

    #[test]
    fn m4_keeps_the_column_extremes_in_order() {
        let run = vec![(0, 5), (0, 1), (0, 9), (0, 4), (1, 3), (2, 2), (2, 8)];
        assert_eq!(m4(run), vec![(0, 5), (0, 1), (0, 9), (0, 4), (1, 3), (2, 2), (2, 8)]);
        let run: Vec<(i32, i32)> = (0..1000).map(|i| (i / 100, if i % 2 == 0 { 0 } else { 50 + i % 7 })).collect();
        let out = m4(run);
        assert!(out.len() <= 40, "{}", out.len());
        assert!(out.contains(&(3, 56)));
    }

    /// A failure seen before: a series that reverses every sample, with values far outside, 1e300 and NaN,
    /// on two stacked panels. Every pixel of the series colours stays inside the plot rectangles, and the
    /// series is drawn.
    #[test]
    fn hostile_series_stay_inside_their_plot_area() {
        let colors = [RGBColor(44, 160, 44), RGBColor(214, 39, 40)];
        let mk = |c: RGBColor, sign: f64| Series {
            label: "s".into(),
            points: (0..5000)
                .map(|i| {
                    let t = i as f64 * 1e-3;
                    let y = match i {
                        1234 => f64::NAN,
                        2000 => 1e300,
                        2001 => f64::INFINITY,
                        _ => sign * if i % 2 == 0 { 2.5e4 } else { -2.5e4 } * (1.0 + t.sin()),
                    };
                    (t, y)
                })
                .collect(),
            color: c,
            stroke: Stroke::Solid,
        };
        let series = [mk(colors[0], 1.0), mk(colors[1], -1.0)];
        let fig = render((1000, 700), 2, |a| {
            let mut axes = Axes::new("hostile", "t (s)", "u", (0.0, 5.0));
            let r0 = panel(&a[0], &axes, &series)?;
            axes.y_range = Some((-1e4, 1e4)); // most of the data outside
            let r1 = panel(&a[1], &axes, &series)?;
            Ok(vec![r0, r1])
        })
        .unwrap();
        for c in colors {
            assert_eq!(fig.pixels_outside_plots(c), 0, "pixels of {c:?} outside the plot areas");
        }
        // The second series, drawn last, fills most columns of both panels (two panels of ~900 columns × a
        // few hundred rows); the first shows at least in the legend and where the second leaves it.
        assert!(fig.pixels_of(colors[1]) > 100_000, "second series barely drawn: {} px", fig.pixels_of(colors[1]));
        assert!(fig.pixels_of(colors[0]) > 50, "first series not drawn: {} px", fig.pixels_of(colors[0]));
    }
}
