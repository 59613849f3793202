//! The parts of a plot that are text — tick labels, axis titles, the
//! legend — with the grid and the axes, drawn straight on the canvas's 2D
//! context. plotters draws only the data.
//!
//! Why not plotters' own mesh and legend: on the web, plotters measures every
//! piece of text by adding a `<span>` to the page and reading its
//! `offsetHeight`, which forces a layout of the whole document, dozens of
//! times per redraw. At the live view's 10 Hz that was a quarter of the
//! main thread's work. The canvas measures text without touching the page.

use std::ops::Range;
use wasm_bindgen::JsCast;
use web_sys::{CanvasRenderingContext2d, HtmlCanvasElement};

/// Where the data goes on the canvas, in pixels, and what it spans.
#[derive(Clone, Debug, PartialEq)]
pub struct PlotArea {
    pub pixels_x: Range<f64>,
    pub pixels_y: Range<f64>,
    pub x: Range<f64>,
    pub y: Range<f64>,
}

impl PlotArea {
    /// The area plotters laid out (`ChartContext::plotting_area().get_pixel_range()`).
    pub fn from_pixels(pixels: (Range<i32>, Range<i32>), x: Range<f64>, y: Range<f64>) -> Self {
        let (px, py) = pixels;
        Self {
            pixels_x: f64::from(px.start)..f64::from(px.end),
            pixels_y: f64::from(py.start)..f64::from(py.end),
            x,
            y,
        }
    }

    pub fn px_x(&self, x: f64) -> f64 {
        let f = (x - self.x.start) / (self.x.end - self.x.start);
        self.pixels_x.start + f * (self.pixels_x.end - self.pixels_x.start)
    }

    pub fn px_y(&self, y: f64) -> f64 {
        let f = (y - self.y.start) / (self.y.end - self.y.start);
        self.pixels_y.end - f * (self.pixels_y.end - self.pixels_y.start)
    }
}

/// About `target` round tick values (steps of 1, 2 or 5 times a power of
/// ten) inside `range`.
pub fn nice_ticks(range: &Range<f64>, target: usize) -> Vec<f64> {
    let span = range.end - range.start;
    if !(span.is_finite() && span > 0.0) || target == 0 {
        return Vec::new();
    }
    let raw = span / target as f64;
    let magnitude = 10f64.powf(raw.log10().floor());
    let step = [1.0, 2.0, 5.0, 10.0]
        .into_iter()
        .map(|m| m * magnitude)
        .find(|s| *s >= raw)
        .unwrap_or(10.0 * magnitude);
    let first = (range.start / step).ceil() as i64;
    let last = (range.end / step).floor() as i64;
    (first..=last).map(|k| k as f64 * step).collect()
}

/// A tick's label: as many decimals as the step needs, no "-0".
pub fn tick_label(value: f64, ticks: &[f64]) -> String {
    let step = ticks.windows(2).map(|w| w[1] - w[0]).next().unwrap_or(1.0);
    let decimals = if step >= 1.0 {
        0
    } else {
        (-step.log10()).ceil() as usize
    };
    let text = format!("{value:.decimals$}");
    if text
        .trim_start_matches('-')
        .chars()
        .all(|c| c == '0' || c == '.')
    {
        text.trim_start_matches('-').to_owned()
    } else {
        text
    }
}

/// What the frame shows.
pub struct Frame<'a> {
    pub x_desc: &'a str,
    pub y_desc: &'a str,
    pub x_ticks: usize,
    pub y_ticks: usize,
    /// Grid lines across the plot at the x ticks too (the y ticks always have them).
    pub x_grid: bool,
}

const GRID: &str = "#e3e6ea";
const AXIS: &str = "#333";
const FONT: &str = "12px sans-serif";

pub fn context(canvas: &HtmlCanvasElement) -> Option<CanvasRenderingContext2d> {
    canvas.get_context("2d").ok()??.dyn_into().ok()
}

/// Setting a canvas font parses it as CSS each time; reading it back is cheap.
fn use_font(ctx: &CanvasRenderingContext2d) {
    if ctx.font() != FONT {
        ctx.set_font(FONT);
    }
}

/// The grid, under the data: call before drawing the series.
pub fn draw_grid(ctx: &CanvasRenderingContext2d, area: &PlotArea, frame: &Frame) {
    ctx.set_stroke_style_str(GRID);
    ctx.set_line_width(1.0);
    ctx.begin_path();
    for y in nice_ticks(&area.y, frame.y_ticks) {
        let py = area.px_y(y).round() + 0.5;
        ctx.move_to(area.pixels_x.start, py);
        ctx.line_to(area.pixels_x.end, py);
    }
    if frame.x_grid {
        for x in nice_ticks(&area.x, frame.x_ticks) {
            let px = area.px_x(x).round() + 0.5;
            ctx.move_to(px, area.pixels_y.start);
            ctx.line_to(px, area.pixels_y.end);
        }
    }
    ctx.stroke();
}

/// The axes, their tick labels and titles, over the data.
pub fn draw_axes(ctx: &CanvasRenderingContext2d, area: &PlotArea, frame: &Frame) {
    let (left, right) = (area.pixels_x.start, area.pixels_x.end);
    let (top, bottom) = (area.pixels_y.start, area.pixels_y.end);
    ctx.set_stroke_style_str(AXIS);
    ctx.set_fill_style_str(AXIS);
    ctx.set_line_width(1.0);
    ctx.begin_path();
    ctx.move_to(left + 0.5, top);
    ctx.line_to(left + 0.5, bottom + 0.5);
    ctx.line_to(right, bottom + 0.5);
    ctx.stroke();
    use_font(ctx);

    let x_ticks = nice_ticks(&area.x, frame.x_ticks);
    ctx.set_text_align("center");
    ctx.set_text_baseline("top");
    for &x in &x_ticks {
        let _ = ctx.fill_text(&tick_label(x, &x_ticks), area.px_x(x), bottom + 4.0);
    }
    let y_ticks = nice_ticks(&area.y, frame.y_ticks);
    ctx.set_text_align("right");
    ctx.set_text_baseline("middle");
    for &y in &y_ticks {
        let _ = ctx.fill_text(&tick_label(y, &y_ticks), left - 4.0, area.px_y(y));
    }
    if !frame.x_desc.is_empty() {
        ctx.set_text_align("right");
        ctx.set_text_baseline("bottom");
        let _ = ctx.fill_text(frame.x_desc, right, bottom - 3.0);
    }
    if !frame.y_desc.is_empty() {
        ctx.set_text_align("left");
        ctx.set_text_baseline("top");
        let _ = ctx.fill_text(frame.y_desc, left + 4.0, top + 3.0);
    }
}

/// A legend box in the top right corner of the plot: a short line in each
/// series' colour and its name.
pub fn draw_legend(
    ctx: &CanvasRenderingContext2d,
    area: &PlotArea,
    entries: &[(&str, (u8, u8, u8))],
) {
    if entries.is_empty() {
        return;
    }
    use_font(ctx);
    let widest = entries
        .iter()
        .filter_map(|(label, _)| ctx.measure_text(label).ok())
        .map(|m| m.width())
        .fold(0.0, f64::max);
    let (line_h, pad, swatch) = (16.0, 6.0, 18.0);
    let width = pad * 3.0 + swatch + widest;
    let height = pad * 2.0 + line_h * entries.len() as f64;
    let (x0, y0) = (area.pixels_x.end - width - 6.0, area.pixels_y.start + 6.0);
    ctx.set_fill_style_str("rgba(255, 255, 255, 0.85)");
    ctx.fill_rect(x0, y0, width, height);
    ctx.set_stroke_style_str(AXIS);
    ctx.set_line_width(1.0);
    ctx.stroke_rect(x0 + 0.5, y0 + 0.5, width, height);
    ctx.set_text_align("left");
    ctx.set_text_baseline("middle");
    for (k, (label, (r, g, b))) in entries.iter().enumerate() {
        let y = y0 + pad + line_h * (k as f64 + 0.5);
        let colour = format!("rgb({r}, {g}, {b})");
        ctx.set_stroke_style_str(&colour);
        ctx.set_line_width(2.0);
        ctx.begin_path();
        ctx.move_to(x0 + pad, y);
        ctx.line_to(x0 + pad + swatch, y);
        ctx.stroke();
        ctx.set_fill_style_str(AXIS);
        let _ = ctx.fill_text(label, x0 + pad * 2.0 + swatch, y);
    }
}

/// Each marker's label beside the top of its line, in three staggered rows
/// so neighbours do not overwrite each other.
pub fn draw_marker_labels(
    ctx: &CanvasRenderingContext2d,
    area: &PlotArea,
    markers: &[&(f64, String)],
) {
    ctx.set_fill_style_str("#8a5300");
    ctx.set_text_align("left");
    ctx.set_text_baseline("top");
    let top = area.px_y(area.y.end);
    for (k, (at_s, label)) in markers.iter().enumerate() {
        let row = (k % 3) as f64;
        let _ = ctx.fill_text(label, area.px_x(*at_s) + 3.0, top + 2.0 + row * 13.0);
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn close(a: &[f64], b: &[f64]) -> bool {
        a.len() == b.len() && a.iter().zip(b).all(|(x, y)| (x - y).abs() < 1e-12)
    }

    #[test]
    fn ticks_are_round_and_inside() {
        assert!(close(&nice_ticks(&(-95.0..95.0), 6), &[-50.0, 0.0, 50.0]));
        assert!(close(
            &nice_ticks(&(-95.0..95.0), 10),
            &[-80.0, -60.0, -40.0, -20.0, 0.0, 20.0, 40.0, 60.0, 80.0]
        ));
        assert!(close(
            &nice_ticks(&(12.3..32.3), 5),
            &[15.0, 20.0, 25.0, 30.0]
        ));
        assert!(close(&nice_ticks(&(0.0..0.033), 3), &[0.0, 0.02]));
        assert!(nice_ticks(&(1.0..1.0), 5).is_empty());
        assert!(nice_ticks(&(0.0..f64::NAN), 5).is_empty());
    }

    #[test]
    fn labels_show_the_decimals_the_step_needs() {
        let t = nice_ticks(&(0.0..0.033), 3);
        assert_eq!(tick_label(t[1], &t), "0.02");
        assert_eq!(tick_label(-0.0, &[0.0, 40.0]), "0");
        assert_eq!(tick_label(-40.0, &[-40.0, 0.0]), "-40");
    }

    #[test]
    fn maps_data_to_pixels_with_y_up() {
        let a = PlotArea::from_pixels((50..850, 10..290), 0.0..20.0, -90.0..90.0);
        assert_eq!(a.px_x(10.0), 450.0);
        assert_eq!(a.px_y(-90.0), 290.0);
        assert_eq!(a.px_y(90.0), 10.0);
    }
}
