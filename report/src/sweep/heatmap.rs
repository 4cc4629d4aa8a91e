//! One robustness heatmap (a method's score over two grid axes), laid out by hand so that the place of
//! every label is known before it is drawn: each text's box comes from the font's own metrics
//! (plotters' `estimate_text_size`, widened to the glyph raster the font draws into), titles shrink or
//! wrap to fit the width, tick labels are thinned until they do not touch, and the colour bar's title
//! and ticks get the width they need. [`render`] returns the pixels with every box, so the tests check
//! that each box lies inside the image, that none overlaps another, and that every inked pixel lies in
//! one of them.
//!
//! - The colour scale is the map's own: log10 of its smallest to its largest finite score (viridis), so
//!   a method whose scores span 1.8–2.3e-2 rad uses the whole colour range, whatever the other methods do.
//! - Every cell prints its score (three significant digits) in black or in white, whichever contrasts
//!   more with the cell's colour (WCAG 2 contrast ratio; the worse of the two choices is never below 4.5
//!   on viridis). A grid too fine for the digits at 9 px prints none (the colours remain).
//! - A diverged point is a grey cell reading "diverged" (or "×" where the word does not fit).

use plotters::prelude::*;
use plotters::style::colors::colormaps::ViridisRGB;
use plotters::style::text_anchor::{HPos, Pos, VPos};
use plotters::style::FontTransform;

use fosmc::error::Result;

use crate::plot::{log_ticks, plot_err, Area, Figure, PlotRect};

/// Image size \[px\].
pub const SIZE: (u32, u32) = (900, 700);
/// Fill of a diverged cell.
pub const DIVERGED: RGBColor = RGBColor(120, 120, 120);
const MARGIN: i32 = 14;
const FONT: &str = "sans-serif";
/// Gap between neighbouring elements \[px\].
const GAP: i32 = 8;
/// Width of the colour bar and length of its tick marks \[px\].
const BAR_WIDTH: i32 = 24;
const TICK: i32 = 5;

/// What a heatmap shows: titles, axis names, the axis values as tick labels, and per cell (column = index
/// into `x_labels`, row = index into `y_labels`, drawn bottom-up) the score, `None` where the run diverged.
#[derive(Debug, Clone)]
pub struct Heatmap {
    pub title: String,
    /// A second title line (the values the other axes are fixed at); empty for none.
    pub subtitle: String,
    pub x_desc: String,
    pub y_desc: String,
    pub x_labels: Vec<String>,
    pub y_labels: Vec<String>,
    pub cells: Vec<(usize, usize, Option<f64>)>,
}

impl Heatmap {
    /// The colour range, log10 of the score: this map's own smallest and largest finite score (half a
    /// decade either side of a single value; (-1, 0) when every run diverged).
    pub fn range(&self) -> (f64, f64) {
        log_range(self.cells.iter().filter_map(|c| c.2).filter(|s| *s > 0.0 && s.is_finite()), 1e-9)
    }
}

/// log10 of the smallest and largest of `values` (> 0); half a decade either side where they span less
/// than `min_span` decades, (-1, 0) without values.
pub fn log_range(values: impl Iterator<Item = f64>, min_span: f64) -> (f64, f64) {
    let (lo, hi) =
        values.fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), v| (lo.min(v.log10()), hi.max(v.log10())));
    if !lo.is_finite() {
        (-1.0, 0.0)
    } else if hi - lo < min_span {
        (lo - 0.5, hi + 0.5)
    } else {
        (lo, hi)
    }
}

/// One text drawn on a heatmap: the string, the box its glyphs are drawn in, its colour, and for a cell's
/// value the index of the cell (into [`Rendered::cells`]).
#[derive(Debug, Clone)]
#[cfg_attr(not(test), allow(dead_code))] // the boxes are for the tests; drawing needs only the pixels
pub struct Label {
    pub text: String,
    pub rect: PlotRect,
    pub color: RGBColor,
    pub cell: Option<usize>,
}

/// A rendered heatmap: the pixels, the colour range, every cell's rectangle and fill, the colour bar's
/// rectangle (ticks included) and every label.
#[cfg_attr(not(test), allow(dead_code))]
pub struct Rendered {
    pub figure: Figure,
    pub range: (f64, f64),
    pub cells: Vec<(PlotRect, RGBColor)>,
    pub grid: PlotRect,
    pub bar: PlotRect,
    pub labels: Vec<Label>,
}

/// Relative luminance of an sRGB colour (WCAG 2).
fn luminance(c: RGBColor) -> f64 {
    let lin = |v: u8| {
        let v = v as f64 / 255.0;
        if v <= 0.04045 {
            v / 12.92
        } else {
            ((v + 0.055) / 1.055).powf(2.4)
        }
    };
    0.2126 * lin(c.0) + 0.7152 * lin(c.1) + 0.0722 * lin(c.2)
}

/// WCAG 2 contrast ratio of two colours, 1 to 21.
pub fn contrast(a: RGBColor, b: RGBColor) -> f64 {
    let (la, lb) = (luminance(a), luminance(b));
    (la.max(lb) + 0.05) / (la.min(lb) + 0.05)
}

/// Black or white, whichever contrasts more with `fill`.
pub fn text_color(fill: RGBColor) -> RGBColor {
    if contrast(BLACK, fill) >= contrast(WHITE, fill) {
        BLACK
    } else {
        WHITE
    }
}

/// The colour of a log10 score `v` on the range `(lo, hi)`.
pub fn fill(v: f64, (lo, hi): (f64, f64)) -> RGBColor {
    ViridisRGB::get_color_normalized(v.clamp(lo, hi), lo, hi)
}

/// A score in `digits` significant digits: plain from 1e-3 to below 1e4 (`0.0183`, `0.152`, `12.3`),
/// else in exponent form (`1.50e-4`).
pub fn value_text(v: f64, digits: usize) -> String {
    if v == 0.0 || !v.is_finite() {
        return format!("{v}");
    }
    let d = digits.max(1) - 1;
    // The exponent after rounding to `digits` (0.09999 in three digits is 0.100, not 0.1000).
    let exponent = format!("{v:.d$e}");
    let e: i32 = exponent.split_once('e').and_then(|(_, e)| e.parse().ok()).unwrap_or(0);
    if (-3..4).contains(&e) {
        let decimals = (d as i32 - e).max(0) as usize;
        format!("{v:.decimals$}")
    } else {
        exponent
    }
}

/// The significant digits a map's cells print: three, or as many more (up to six) as it takes for the
/// last digit to resolve a tenth of the spread between the smallest and the largest score, so that a
/// map whose colours span 0.23680–0.23751 does not read 0.237 in every cell.
pub fn value_digits((lo, hi): (f64, f64)) -> usize {
    let (lo, hi) = (10f64.powf(lo), 10f64.powf(hi));
    let spread = hi - lo;
    if spread.is_nan() || spread <= 0.0 {
        return 3;
    }
    let lead = hi.log10().floor();
    let last = (spread / 10.0).log10().floor();
    ((lead - last) as i64 + 1).clamp(3, 6) as usize
}

/// Labels of a score axis's ticks: the decimals (or exponent-form digits) the spacing of the ticks needs,
/// trailing zeros trimmed (`0.02`, `0.0185`, `2e-4`, `0.002368`).
pub fn tick_labels(values: &[f64]) -> Vec<String> {
    let step = values.windows(2).map(|w| (w[1] - w[0]).abs()).filter(|d| *d > 0.0).fold(f64::INFINITY, f64::min);
    values
        .iter()
        .map(|&v| {
            if v == 0.0 || !v.is_finite() {
                return format!("{v}");
            }
            let e = v.abs().log10().floor() as i32;
            let step_e = if step.is_finite() { step.log10().floor() as i32 } else { e - 2 };
            let s = if (-3..5).contains(&e) {
                let decimals = (-step_e).max(0) as usize;
                format!("{v:.decimals$}")
            } else {
                let digits = (e - step_e).max(0) as usize;
                format!("{v:.digits$e}")
            };
            let (mantissa, exponent) = s.split_once('e').map_or((s.as_str(), None), |(m, e)| (m, Some(e)));
            let mantissa =
                if mantissa.contains('.') { mantissa.trim_end_matches('0').trim_end_matches('.') } else { mantissa };
            match exponent {
                Some(e) => format!("{mantissa}e{e}"),
                None => mantissa.to_string(),
            }
        })
        .collect()
}

/// Draws texts on the canvas and records their boxes.
struct Writer<'a, 'b> {
    area: &'a Area<'b>,
    labels: Vec<Label>,
}

/// A text style of `size` px anchored at (h, v); `rotated` turns it a quarter left (reading bottom-up).
fn style(size: u32, (h, v): (HPos, VPos), color: RGBColor, rotated: bool) -> TextStyle<'static> {
    let font = (FONT, size).into_font();
    let font = if rotated { font.transform(FontTransform::Rotate270) } else { font };
    font.color(&color).pos(Pos::new(h, v))
}

impl Writer<'_, '_> {
    /// Width and height of `text` at `size` px, unrotated (the font's advance widths and its em).
    fn measure(&self, text: &str, size: u32) -> Result<(i32, i32)> {
        let (w, h) = self
            .area
            .estimate_text_size(text, &style(size, (HPos::Left, VPos::Top), BLACK, false))
            .map_err(plot_err)?;
        Ok((w as i32, h as i32))
    }

    /// The box the glyphs of `text` are drawn in when anchored at `at`: plotters places the em box of the
    /// given height by the anchor, and the font rasterises each glyph into a square of 1.24 em starting
    /// 0.24 em above it (accents and tall glyphs reach there); 2 px either side for overhanging glyphs.
    fn rect(&self, text: &str, size: u32, at: (i32, i32), anchor: (HPos, VPos), rotated: bool) -> Result<PlotRect> {
        let (w, h) = self.measure(text, size)?;
        let dx = match anchor.0 {
            HPos::Left => 0,
            HPos::Center => -w / 2,
            HPos::Right => -w,
        };
        let dy = match anchor.1 {
            VPos::Top => 0,
            VPos::Center => -h / 2,
            VPos::Bottom => -h,
        };
        let above = (0.24 * size as f64 / 1.24).ceil() as i32;
        let (x0, x1, y0, y1) = (dx - 2, dx + w + 2, dy - above, dy + h + 1);
        Ok(if rotated {
            // Rotate270 maps (x, y) to (y, -x) about the anchor.
            PlotRect { x0: at.0 + y0, y0: at.1 - x1, x1: at.0 + y1, y1: at.1 - x0 }
        } else {
            PlotRect { x0: at.0 + x0, y0: at.1 + y0, x1: at.0 + x1, y1: at.1 + y1 }
        })
    }

    /// Where the next line of `size` px goes below a label's box, its box touching none.
    fn below(rect: PlotRect, size: u32) -> i32 {
        rect.y1 + (0.24 * size as f64 / 1.24).ceil() as i32 + 1
    }

    // Every text is placed by all of these; a struct of them would only be built anew at each call.
    #[allow(clippy::too_many_arguments)]
    fn draw(
        &mut self,
        text: &str,
        size: u32,
        at: (i32, i32),
        anchor: (HPos, VPos),
        color: RGBColor,
        rotated: bool,
        cell: Option<usize>,
    ) -> Result<PlotRect> {
        let rect = self.rect(text, size, at, anchor, rotated)?;
        self.area.draw(&Text::new(text.to_string(), at, style(size, anchor, color, rotated))).map_err(plot_err)?;
        self.labels.push(Label { text: text.to_string(), rect, color, cell });
        Ok(rect)
    }

    /// The largest size in `sizes` (descending) at which `text` is at most `width` wide.
    fn fit(&self, text: &str, width: i32, sizes: std::ops::RangeInclusive<u32>) -> Result<Option<u32>> {
        for size in sizes.rev() {
            if self.measure(text, size)?.0 + 4 <= width {
                return Ok(Some(size));
            }
        }
        Ok(None)
    }

    /// `text` as lines that fit `width`: one line at the largest size from 20 down to 12, else broken
    /// after its commas at 12 px (a single part wider than that is drawn as it is).
    fn lines(&self, text: &str, width: i32, top: u32) -> Result<(Vec<String>, u32)> {
        if let Some(size) = self.fit(text, width, 12..=top)? {
            return Ok((vec![text.to_string()], size));
        }
        let mut lines: Vec<String> = Vec::new();
        for part in text.split_inclusive(", ") {
            match lines.last_mut() {
                Some(line) if self.measure(format!("{line}{part}").trim_end(), 12)?.0 + 4 <= width => {
                    line.push_str(part)
                }
                _ => lines.push(part.to_string()),
            }
        }
        Ok((lines.into_iter().map(|l| l.trim_end().to_string()).collect(), 12))
    }
}

/// Title lines centred across `area` from `top` down: each `(text, size)` at the largest size up to `size`
/// that fits the width (down to 12 px), else broken after its commas; an empty text is skipped. Returns
/// the y below the last line and the labels drawn.
pub fn titles(area: &Area, lines: &[(&str, u32)], top: i32) -> Result<(i32, Vec<Label>)> {
    let mut w = Writer { area, labels: Vec::new() };
    let width = area.dim_in_pixel().0 as i32;
    let mut y = top;
    for &(text, size) in lines {
        if text.is_empty() {
            continue;
        }
        let (lines, size) = w.lines(text, width - 2 * MARGIN, size)?;
        for line in lines {
            let r = w.draw(&line, size, (width / 2, y), (HPos::Center, VPos::Top), BLACK, false, None)?;
            y = Writer::below(r, size);
        }
    }
    Ok((y, w.labels))
}

/// Every `k`-th of `n` labels (from the first) such that labels `extent` px long, at `pitch` px from one
/// to the next, keep `GAP` px apart.
fn thinning(extent: i32, pitch: f64) -> usize {
    ((extent + GAP) as f64 / pitch.max(1e-9)).ceil().max(1.0) as usize
}

/// Render `map` into memory.
pub fn render(map: &Heatmap) -> Result<Rendered> {
    let (width, height) = (SIZE.0 as i32, SIZE.1 as i32);
    let mut rgb = vec![255u8; 3 * SIZE.0 as usize * SIZE.1 as usize];
    let range = map.range();
    let (lo, hi) = range;
    let (na, nb) = (map.x_labels.len(), map.y_labels.len());
    let (cells, grid, bar, labels) = {
        let root = BitMapBackend::with_buffer(&mut rgb, SIZE).into_drawing_area();
        let mut w = Writer { area: &root, labels: Vec::new() };
        let center = (HPos::Center, VPos::Center);

        // Titles, top down.
        let (y, title_labels) = titles(&root, &[(&map.title, 20), (&map.subtitle, 15)], MARGIN + 4)?;
        w.labels.extend(title_labels);
        let grid_top = y + GAP;

        // The colour bar's panel on the right: its title above the bar, the tick labels right of it.
        // Its title says how wide the map's own range is, since the colours span it whatever its width.
        let scores: Vec<f64> = map.cells.iter().filter_map(|c| c.2).collect();
        let spread = if scores.is_empty() {
            "every run diverged".to_string()
        } else if scores.iter().all(|s| *s == scores[0]) {
            "one value throughout".to_string()
        } else {
            let ratio = 10f64.powf(hi - lo);
            // Two significant digits of the excess over 1 when the range is narrow (1.0034), else three.
            let decimals = ((-(ratio - 1.0).log10()).ceil() as usize + 1).min(9);
            if ratio < 1.1 {
                format!("max / min = {ratio:.decimals$}")
            } else {
                format!("max / min = {}", value_text(ratio, 3))
            }
        };
        let bar_title = ["max(|e1|, |e2|) [rad]", "log scale", spread.as_str()];
        let bar_size = 15;
        // No bar without a score to scale.
        let ticks: Vec<f64> = if scores.is_empty() { Vec::new() } else { log_ticks(lo, hi) };
        let tick_labels = tick_labels(&ticks.iter().map(|t| 10f64.powf(*t)).collect::<Vec<_>>());
        // The bar's ends are labelled with the smallest and the largest score (in the cells' digits), unless
        // the range is the half decade around a single value.
        let digits = value_digits(range);
        let ends: Vec<(f64, String)> = if scores.iter().any(|s| *s != scores[0]) {
            vec![(lo, value_text(10f64.powf(lo), digits)), (hi, value_text(10f64.powf(hi), digits))]
        } else {
            Vec::new()
        };
        let mut label_w = 0;
        for t in tick_labels.iter().chain(ends.iter().map(|e| &e.1)) {
            label_w = label_w.max(w.measure(t, bar_size)?.0);
        }
        let mut title_w = 0;
        for t in bar_title {
            title_w = title_w.max(w.measure(t, bar_size)?.0 + 4);
        }
        let panel_w = (BAR_WIDTH + TICK + 4 + label_w + 2).max(title_w);
        let panel_x0 = width - MARGIN - panel_w;
        let mut by = grid_top;
        for t in bar_title {
            let r = w.draw(t, bar_size, (panel_x0, by), (HPos::Left, VPos::Top), BLACK, false, None)?;
            by = Writer::below(r, bar_size);
        }
        let bar_top = by + GAP;

        // Axis names and tick labels: the y name turned, left; the x name at the bottom.
        let tick_size = 16;
        let desc_size = 17;
        let (_, desc_h) = w.measure("Xg", desc_size)?;
        let (_, tick_h) = w.measure("0", tick_size)?;
        let mut y_label_w = 0;
        for t in &map.y_labels {
            y_label_w = y_label_w.max(w.measure(t, tick_size)?.0);
        }
        let grid_x0 = MARGIN + desc_h + 2 * GAP + y_label_w + 4;
        let grid_x1 = panel_x0 - 3 * GAP;
        let grid_y1 = height - MARGIN - desc_h - 2 * GAP - tick_h - 2;
        let grid = PlotRect { x0: grid_x0, y0: grid_top, x1: grid_x1, y1: grid_y1 };
        let (cw, rh) = ((grid_x1 - grid_x0) as f64 / na as f64, (grid_y1 - grid_top) as f64 / nb as f64);
        let col = |i: usize| grid_x0 + (i as f64 * cw).round() as i32;
        let row = |j: usize| grid_y1 - (j as f64 * rh).round() as i32;

        // Cells: fill, then the score in the contrasting colour, at one size for the whole map.
        let texts: Vec<Option<String>> = map.cells.iter().map(|c| c.2.map(|v| value_text(v, digits))).collect();
        let mut widest = 0;
        for t in texts.iter().flatten() {
            widest = widest.max(w.measure(t, 18)?.0);
        }
        let (_, digit_h) = w.measure("0", 18)?;
        // Text scales with its size, so the size that fits is 18 px times the smaller room ratio.
        let room =
            (((cw - 8.0) / (widest + 4) as f64).min((rh - 6.0) / (1.3 * digit_h as f64)) * 18.0).floor().min(18.0);
        let value_size = (room >= 9.0).then_some(room as u32);
        let mut cells = Vec::new();
        for (k, &(i, j, s)) in map.cells.iter().enumerate() {
            // A 1 px white seam between neighbours.
            let rect = PlotRect { x0: col(i), y0: row(j + 1), x1: col(i + 1) - 1, y1: row(j) - 1 };
            let color = s.map_or(DIVERGED, |s| fill(s.log10(), range));
            root.draw(&Rectangle::new([(rect.x0, rect.y0), (rect.x1 - 1, rect.y1 - 1)], color.filled()))
                .map_err(plot_err)?;
            let mid = ((rect.x0 + rect.x1) / 2, (rect.y0 + rect.y1) / 2);
            let text = match (&texts[k], value_size) {
                (Some(t), Some(_)) => Some(t.clone()),
                (None, Some(size)) if w.measure("diverged", size)?.0 + 8 <= rect.x1 - rect.x0 => {
                    Some("diverged".to_string())
                }
                (None, _) => Some("×".to_string()),
                (Some(_), None) => None,
            };
            if let Some(text) = text {
                let size = if text == "×" { (rh * 0.5).clamp(9.0, 22.0) as u32 } else { value_size.unwrap_or(9) };
                w.draw(&text, size, mid, center, text_color(color), false, Some(cells.len()))?;
            }
            cells.push((rect, color));
        }

        // Tick labels, thinned so that neighbours keep apart.
        let mut x_label_w = 0;
        for t in &map.x_labels {
            x_label_w = x_label_w.max(w.measure(t, tick_size)?.0 + 4);
        }
        let (x_every, y_every) = (thinning(x_label_w, cw), thinning(tick_h + 8, rh));
        for (i, t) in map.x_labels.iter().enumerate().filter(|(i, _)| i % x_every == 0) {
            w.draw(
                t,
                tick_size,
                ((col(i) + col(i + 1)) / 2, grid_y1 + GAP),
                (HPos::Center, VPos::Top),
                BLACK,
                false,
                None,
            )?;
        }
        for (j, t) in map.y_labels.iter().enumerate().filter(|(j, _)| j % y_every == 0) {
            w.draw(
                t,
                tick_size,
                (grid_x0 - GAP, (row(j) + row(j + 1)) / 2),
                (HPos::Right, VPos::Center),
                BLACK,
                false,
                None,
            )?;
        }
        // Axis names, shrunk to the grid's extent if need be.
        let x_desc_size = w.fit(&map.x_desc, grid_x1 - grid_x0, 10..=desc_size)?.unwrap_or(10);
        w.draw(
            &map.x_desc,
            x_desc_size,
            ((grid_x0 + grid_x1) / 2, height - MARGIN - desc_h / 2 - 1),
            center,
            BLACK,
            false,
            None,
        )?;
        let y_desc_size = w.fit(&map.y_desc, grid_y1 - grid_top, 10..=desc_size)?.unwrap_or(10);
        w.draw(
            &map.y_desc,
            y_desc_size,
            (MARGIN + desc_h / 2 + 3, (grid_top + grid_y1) / 2),
            center,
            BLACK,
            true,
            None,
        )?;

        // The colour bar, bottom (lo) to top (hi), one pixel row at a time, with its ticks.
        let (bar_x0, bar_x1) = (panel_x0, panel_x0 + BAR_WIDTH);
        let bar_y = |v: f64| grid_y1 - ((v - lo) / (hi - lo) * (grid_y1 - bar_top) as f64).round() as i32;
        for py in (bar_top..=grid_y1).filter(|_| !scores.is_empty()) {
            let v = lo + (grid_y1 - py) as f64 / (grid_y1 - bar_top) as f64 * (hi - lo);
            let color = fill(v, range);
            for px in bar_x0..bar_x1 {
                root.draw_pixel((px, py), &color).map_err(plot_err)?;
            }
        }
        // Log ticks are not evenly spaced: thin by the closest pair.
        let pitch = ticks.windows(2).map(|p| (bar_y(p[0]) - bar_y(p[1])).abs() as f64).fold(f64::INFINITY, f64::min);
        let bar_every = thinning(tick_h + 4, pitch);
        let clear = |py: i32| ends.iter().all(|(e, _)| (bar_y(*e) - py).abs() >= tick_h + 6);
        let end_ticks = ends.iter().map(|(e, l)| (*e, l));
        for (t, label) in end_ticks
            .chain(ticks.iter().copied().zip(&tick_labels).step_by(bar_every).filter(|(t, _)| clear(bar_y(*t))))
        {
            let py = bar_y(t);
            root.draw(&PathElement::new(vec![(bar_x1, py), (bar_x1 + TICK, py)], BLACK.stroke_width(1)))
                .map_err(plot_err)?;
            w.draw(label, bar_size, (bar_x1 + TICK + 4, py), (HPos::Left, VPos::Center), BLACK, false, None)?;
        }
        let bar = if scores.is_empty() {
            PlotRect { x0: bar_x0, y0: bar_top, x1: bar_x0, y1: bar_top }
        } else {
            PlotRect { x0: bar_x0, y0: bar_top, x1: bar_x1 + TICK + 1, y1: grid_y1 + 1 }
        };
        root.present().map_err(plot_err)?;
        (cells, grid, bar, w.labels)
    };
    let figure = Figure { width: SIZE.0, height: SIZE.1, rgb, plot_rects: vec![grid, bar], legend_rect: None };
    Ok(Rendered { figure, range, cells, grid, bar, labels })
}

#[cfg(test)]
mod tests {
    use super::*;

    fn overlap(a: &PlotRect, b: &PlotRect) -> bool {
        a.x0 < b.x1 && b.x0 < a.x1 && a.y0 < b.y1 && b.y0 < a.y1
    }

    fn inside(inner: &PlotRect, outer: &PlotRect) -> bool {
        inner.x0 >= outer.x0 && inner.y0 >= outer.y0 && inner.x1 <= outer.x1 && inner.y1 <= outer.y1
    }

    /// A map of `na` × `nb` cells with scores from `lo` to `hi` (geometric, row-major) and the cells listed
    /// in `diverged` diverged.
    fn map(na: usize, nb: usize, (lo, hi): (f64, f64), diverged: &[(usize, usize)], long: bool) -> Heatmap {
        let n = (na * nb).max(2) - 1;
        let cells = (0..na)
            .flat_map(|i| (0..nb).map(move |j| (i, j)))
            .map(|(i, j)| {
                let k = (i * nb + j) as f64 / n as f64;
                (i, j, (!diverged.contains(&(i, j))).then(|| lo * (hi / lo).powf(k)))
            })
            .collect();
        let path = |p: &str| if long { format!("plant.disturbance.{p}_of_a_rather_long_name") } else { p.to_string() };
        Heatmap {
            title: "rfismsc: max(|e1|, |e2|) in the last trial [rad]".into(),
            subtitle: if long {
                "other axes at their middle value: controller.beta = 0.7, controller.model_scale = 0.8, controller.adaptation_gain = 100.0, controller.fractional.memory_length = 1000".into()
            } else {
                String::new()
            },
            x_desc: path("controller.beta"),
            y_desc: path("controller.model_scale"),
            x_labels: (0..na)
                .map(|i| if long { format!("{:.6e}", 1e-3 * (i + 1) as f64) } else { format!("0.{}", i + 1) })
                .collect(),
            y_labels: (0..nb).map(|j| format!("{}.5", j)).collect(),
            cells,
        }
    }

    fn maps() -> Vec<Heatmap> {
        vec![
            map(3, 4, (1.8e-2, 2.3e-2), &[(0, 3)], false),
            map(3, 3, (2.3673e-3, 2.3753e-3), &[(2, 0), (2, 1), (2, 2)], false),
            map(14, 11, (1e-5, 10.0), &[(0, 0), (13, 10), (5, 5)], true),
            map(2, 2, (0.05, 0.05), &[], false),
            map(2, 3, (0.05, 0.05), &[(0, 0), (0, 1), (0, 2), (1, 0), (1, 1), (1, 2)], true),
            map(40, 30, (1e-3, 2e-3), &[], true),
        ]
    }

    /// Every label lies inside the image, apart from every other label and off the grid and the colour bar
    /// (a cell's value inside its own cell); and every pixel that is not white was drawn inside a cell, the
    /// colour bar or a label's box, so the boxes are where the glyphs went. This is what a title or colour
    /// bar caption cut off at the image's edge, or tick labels running into each other, would fail.
    #[test]
    fn labels_lie_inside_the_image_apart_and_cover_every_drawn_pixel() {
        let image = PlotRect { x0: 0, y0: 0, x1: SIZE.0 as i32, y1: SIZE.1 as i32 };
        for m in maps() {
            let r = render(&m).unwrap();
            let (free, in_cells): (Vec<&Label>, Vec<&Label>) = r.labels.iter().partition(|l| l.cell.is_none());
            for l in &r.labels {
                assert!(inside(&l.rect, &image), "{:?} outside the image", l);
            }
            for (k, a) in free.iter().enumerate() {
                assert!(!overlap(&a.rect, &r.grid) && !overlap(&a.rect, &r.bar), "{a:?} on the grid or the bar");
                for b in &free[k + 1..] {
                    assert!(!overlap(&a.rect, &b.rect), "{a:?} overlaps {b:?}");
                }
            }
            for l in &in_cells {
                assert!(
                    inside(&l.rect, &r.cells[l.cell.unwrap()].0),
                    "{l:?} outside its cell {:?}",
                    r.cells[l.cell.unwrap()]
                );
            }
            let mut stray = Vec::new();
            for y in 0..r.figure.height {
                for x in 0..r.figure.width {
                    let (xi, yi) = (x as i32, y as i32);
                    let drawn = r.cells.iter().map(|c| &c.0).chain([&r.bar]).chain(r.labels.iter().map(|l| &l.rect));
                    if r.figure.pixel(x, y) != WHITE && !drawn.into_iter().any(|b| b.contains(xi, yi)) {
                        stray.push((x, y));
                    }
                }
            }
            assert!(
                stray.is_empty(),
                "{} pixels drawn outside every box, e.g. {:?} ({})",
                stray.len(),
                &stray[..stray.len().min(5)],
                m.x_desc
            );
        }
    }

    /// The colour range is the map's own smallest and largest score, and those two cells are drawn in the
    /// two ends of the colour map (checked on a pixel in the cell's corner, away from its text).
    #[test]
    fn each_map_spans_the_colour_map_over_its_own_scores() {
        for (lo, hi) in [(1.8e-2, 2.3e-2), (2e-2, 8e-2), (1e-5, 10.0)] {
            let m = map(3, 4, (lo, hi), &[(1, 1)], false);
            let r = render(&m).unwrap();
            assert!(
                (r.range.0 - lo.log10()).abs() < 1e-12 && (r.range.1 - hi.log10()).abs() < 1e-12,
                "{:?} for {lo}–{hi}",
                r.range
            );
            let corner = |k: usize| r.figure.pixel(r.cells[k].0.x0 as u32 + 2, r.cells[k].0.y0 as u32 + 2);
            let first = m.cells.iter().position(|c| c.2 == Some(lo)).unwrap();
            let last = m.cells.iter().rposition(|c| c.2.is_some()).unwrap();
            assert_eq!(corner(first), ViridisRGB::get_color_normalized(0.0, 0.0, 1.0));
            assert_eq!(corner(last), ViridisRGB::get_color_normalized(1.0, 0.0, 1.0));
            assert_eq!(corner(m.cells.iter().position(|c| c.2.is_none()).unwrap()), DIVERGED);
        }
    }

    /// Each cell's value is drawn, in a colour of contrast ratio ≥ 4.5 (WCAG AA for text) with its cell;
    /// black-or-white reaches that on every colour of viridis and on the diverged grey.
    #[test]
    fn every_cell_prints_its_value_in_a_contrasting_colour() {
        for k in 0..=255 {
            let c = ViridisRGB::get_color_normalized(k as f64, 0.0, 255.0);
            assert!(contrast(text_color(c), c) >= 4.5, "{c:?}: {}", contrast(text_color(c), c));
        }
        assert!(contrast(text_color(DIVERGED), DIVERGED) >= 4.5);
        for m in &maps()[..5] {
            let r = render(m).unwrap();
            let digits = value_digits(r.range);
            for (k, &(_, _, s)) in m.cells.iter().enumerate() {
                let label =
                    r.labels.iter().find(|l| l.cell == Some(k)).unwrap_or_else(|| panic!("cell {k} has no text"));
                match s {
                    Some(s) => assert_eq!(label.text, value_text(s, digits)),
                    None => assert!(label.text == "diverged" || label.text == "×", "{label:?}"),
                }
                assert!(contrast(label.color, r.cells[k].1) >= 4.5, "{label:?} on {:?}", r.cells[k].1);
            }
        }
        // 40 × 30 cells of ~16 px: no room for digits, but the map still draws.
        assert!(render(&maps()[5]).unwrap().labels.iter().all(|l| l.cell.is_none()));
    }

    #[test]
    fn values_and_ticks_read_as_numbers_with_the_digits_they_need() {
        assert_eq!(value_text(0.018346, 3), "0.0183");
        assert_eq!(value_text(0.152, 3), "0.152");
        assert_eq!(value_text(12.34, 3), "12.3");
        assert_eq!(value_text(0.099996, 3), "0.100");
        assert_eq!(value_text(9999.7, 3), "1.00e4");
        assert_eq!(value_text(1.5e-4, 3), "1.50e-4");
        assert_eq!(value_text(215.44346900318845, 4), "215.4");
        assert_eq!(value_digits((1.8e-2f64.log10(), 2.3e-2f64.log10())), 3);
        assert_eq!(value_digits((2.3673e-3f64.log10(), 2.3753e-3f64.log10())), 5);
        assert_eq!(tick_labels(&[0.018, 0.02, 0.022]), ["0.018", "0.02", "0.022"]);
        assert_eq!(tick_labels(&[1e-4, 1e-3, 1e-2]), ["1e-4", "0.001", "0.01"]);
        assert_eq!(tick_labels(&[2e-5, 5e-5, 1e-4]), ["2e-5", "5e-5", "1e-4"]);
        let narrow = tick_labels(&[0.002368, 0.00237, 0.002372, 0.002374]);
        assert_eq!(narrow, ["0.002368", "0.00237", "0.002372", "0.002374"]);
    }
}
