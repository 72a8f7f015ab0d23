//! Panel 1: the toolpath as executed (the sampled positions, so blended corners and NURBS
//! appear as planned) in an XY projection and an isometric view, coloured by path speed, over
//! the programmed path in grey, with the colour scale beside them.

use super::colour::{BINS, Scale, colour};
use super::decimate::runs;
use super::{DrawResult, Plot, font};
use plotters::coord::Shift;
use plotters::prelude::*;

/// The drawn path stays within this of the samples, px.
const TOLERANCE_PX: f64 = 0.4;
/// A stretch of one colour is at least this long, px.
const MIN_RUN_PX: f64 = 4.0;
/// The colour index of rapid (G0) moves, past the speed steps.
const RAPID: usize = BINS;
/// How rapids are drawn.
const RAPID_COLOUR: RGBColor = RGBColor(225, 70, 70);
/// How the programmed path is drawn.
const PROGRAMMED_COLOUR: RGBColor = RGBColor(170, 170, 170);
/// Room for the tick labels of a view, px (x axis, y axis) and its margin and caption.
const X_LABELS_PX: u32 = 35;
const Y_LABELS_PX: u32 = 60;
const MARGIN_PX: u32 = 10;
const CAPTION_PX: u32 = 30;
/// Width of the colour scale, px.
const SCALE_PX: u32 = 140;

/// A view: how 3-D points become plot coordinates.
#[derive(Clone, Copy)]
enum View {
    /// X right, Y up.
    Xy,
    /// Isometric: X to the lower right, Y to the upper right, Z up.
    Isometric,
}

impl View {
    fn project(self, p: [f64; 3]) -> (f64, f64) {
        match self {
            View::Xy => (p[0], p[1]),
            View::Isometric => {
                let (c, s) = (30f64.to_radians().cos(), 30f64.to_radians().sin());
                ((p[0] - p[1]) * c, (p[0] + p[1]) * s + p[2])
            }
        }
    }
}

/// Draws panel 1 on `area`.
pub fn draw<DB: DrawingBackend>(area: &DrawingArea<DB, Shift>, plot: &Plot) -> DrawResult
where
    DB::ErrorType: 'static,
{
    let (w, _) = area.dim_in_pixel();
    let (views, scale_area) = area.split_horizontally(w.saturating_sub(SCALE_PX));
    let halves = views.split_evenly((1, 2));
    draw_view(&halves[0], plot, View::Xy)?;
    draw_view(&halves[1], plot, View::Isometric)?;
    let mut keys = Vec::new();
    if !plot.info.programmed.is_empty() {
        keys.push(("programmed", PROGRAMMED_COLOUR));
    }
    if plot.info.rapid.contains(&true) {
        keys.push(("rapid (G0)", RAPID_COLOUR));
    }
    draw_scale(&scale_area, &plot.scale, &keys)
}

/// Ranges of `points` padded by 4 % and widened so one mm is as long across as up on a
/// plotting area of `w` × `h` px.
fn equal_aspect(points: &[(f64, f64)], w: f64, h: f64) -> ((f64, f64), (f64, f64)) {
    let (mut x0, mut x1, mut y0, mut y1) = (f64::MAX, f64::MIN, f64::MAX, f64::MIN);
    for &(x, y) in points {
        x0 = x0.min(x);
        x1 = x1.max(x);
        y0 = y0.min(y);
        y1 = y1.max(y);
    }
    if points.is_empty() {
        (x0, x1, y0, y1) = (-1.0, 1.0, -1.0, 1.0);
    }
    let span = ((x1 - x0) / w).max((y1 - y0) / h).max(1e-6 / w.min(h)) * 1.08;
    let (cx, cy) = (0.5 * (x0 + x1), 0.5 * (y0 + y1));
    (
        (cx - 0.5 * span * w, cx + 0.5 * span * w),
        (cy - 0.5 * span * h, cy + 0.5 * span * h),
    )
}

/// Draws one view of the path.
fn draw_view<DB: DrawingBackend>(
    area: &DrawingArea<DB, Shift>,
    plot: &Plot,
    view: View,
) -> DrawResult
where
    DB::ErrorType: 'static,
{
    let trace = &plot.trace;
    let xyz = |p: &[f64; 6]| [p[0], p[1], p[2]];
    let executed: Vec<(f64, f64)> = trace
        .position
        .iter()
        .map(|p| view.project(xyz(p)))
        .collect();
    let programmed: Vec<(f64, f64)> = plot
        .info
        .programmed
        .iter()
        .map(|p| view.project(*p))
        .collect();
    let (w, h) = area.dim_in_pixel();
    let plot_w = f64::from(w.saturating_sub(Y_LABELS_PX + 2 * MARGIN_PX).max(10));
    let plot_h = f64::from(
        h.saturating_sub(X_LABELS_PX + CAPTION_PX + 2 * MARGIN_PX)
            .max(10),
    );
    let all: Vec<(f64, f64)> = executed.iter().chain(&programmed).copied().collect();
    let ((x0, x1), (y0, y1)) = equal_aspect(&all, plot_w, plot_h);
    let caption = match view {
        View::Xy => "XY projection",
        View::Isometric => "isometric view",
    };
    let mut chart = ChartBuilder::on(area)
        .caption(caption, font(18))
        .margin(MARGIN_PX)
        .x_label_area_size(X_LABELS_PX)
        .y_label_area_size(Y_LABELS_PX)
        .build_cartesian_2d(x0..x1, y0..y1)?;
    let mut mesh = chart.configure_mesh();
    mesh.label_style(font(13))
        .light_line_style(RGBColor(242, 242, 242));
    match view {
        View::Xy => mesh.x_desc("X, mm").y_desc("Y, mm").draw()?,
        View::Isometric => mesh.disable_mesh().disable_axes().draw()?,
    }
    let tol = TOLERANCE_PX * (x1 - x0) / plot_w;
    for run in runs(&programmed, |_| 0, tol, 0.0) {
        chart.draw_series(std::iter::once(PathElement::new(
            run.points,
            PROGRAMMED_COLOUR.stroke_width(1),
        )))?;
    }
    let mut previous = RAPID;
    let speed = |k: usize| {
        previous = match plot.info.rapid.get(k) {
            Some(true) => RAPID,
            _ => plot.scale.bin_after(trace.speed_mm_s[k], previous),
        };
        previous
    };
    let min_len = MIN_RUN_PX * (x1 - x0) / plot_w;
    for run in runs(&executed, speed, tol, min_len) {
        let style = match run.colour {
            RAPID => RAPID_COLOUR.stroke_width(1),
            c => colour(c).stroke_width(2),
        };
        chart.draw_series(std::iter::once(PathElement::new(run.points, style)))?;
    }
    if let Some(&start) = executed.first() {
        chart.draw_series(std::iter::once(Circle::new(start, 4, BLACK.filled())))?;
    }
    if let View::Isometric = view {
        draw_triad(&mut chart, plot, (x1 - x0).min(y1 - y0) * 0.12)?;
    }
    Ok(())
}

/// The X, Y and Z directions of the isometric view, from the lowest corner of the path.
fn draw_triad<DB: DrawingBackend>(
    chart: &mut ChartContext<
        '_,
        DB,
        Cartesian2d<plotters::coord::types::RangedCoordf64, plotters::coord::types::RangedCoordf64>,
    >,
    plot: &Plot,
    length: f64,
) -> DrawResult
where
    DB::ErrorType: 'static,
{
    let mut lo = [f64::MAX; 3];
    for p in &plot.trace.position {
        for i in 0..3 {
            lo[i] = lo[i].min(p[i]);
        }
    }
    let origin = View::Isometric.project(lo);
    for (i, name) in ["X", "Y", "Z"].iter().enumerate() {
        let mut tip = lo;
        tip[i] += length
            / if i == 2 {
                1.0
            } else {
                30f64.to_radians().cos()
            };
        let tip = View::Isometric.project(tip);
        chart.draw_series(std::iter::once(PathElement::new(
            vec![origin, tip],
            BLACK.stroke_width(1),
        )))?;
        chart.draw_series(std::iter::once(Text::new(name.to_string(), tip, font(14))))?;
    }
    Ok(())
}

/// The colour scale: one box per step, slow at the bottom, with speeds in mm/s; below it the
/// `keys`: the other lines of the views (name, colour).
fn draw_scale<DB: DrawingBackend>(
    area: &DrawingArea<DB, Shift>,
    scale: &Scale,
    keys: &[(&str, RGBColor)],
) -> DrawResult
where
    DB::ErrorType: 'static,
{
    let (_, h) = area.dim_in_pixel();
    let (top, bottom) = (60i32, h as i32 - 90);
    let step = f64::from(bottom - top) / BINS as f64;
    let (x0, x1) = (20i32, 50i32);
    area.draw(&Text::new("path speed", (10, top - 40), font(15)))?;
    area.draw(&Text::new("mm/s", (10, top - 22), font(15)))?;
    for b in 0..BINS {
        let y1 = bottom - (b as f64 * step).round() as i32;
        let y0 = bottom - ((b + 1) as f64 * step).round() as i32;
        area.draw(&Rectangle::new([(x0, y0), (x1, y1)], colour(b).filled()))?;
    }
    area.draw(&Rectangle::new(
        [(x0, top), (x1, bottom)],
        BLACK.stroke_width(1),
    ))?;
    for q in 0..=4 {
        let f = f64::from(q) / 4.0;
        let y = bottom - (f * f64::from(bottom - top)).round() as i32;
        area.draw(&PathElement::new(vec![(x1, y), (x1 + 5, y)], BLACK))?;
        let v = f * scale.max_mm_s;
        let label = if scale.max_mm_s < 20.0 {
            format!("{v:.1}")
        } else {
            format!("{v:.0}")
        };
        area.draw(&Text::new(label, (x1 + 8, y - 7), font(13)))?;
    }
    for (i, (name, c)) in keys.iter().enumerate() {
        let y = bottom + 30 + 22 * i as i32;
        area.draw(&PathElement::new(
            vec![(x0 - 10, y), (x0 + 15, y)],
            c.stroke_width(2),
        ))?;
        area.draw(&Text::new(*name, (x0 + 20, y - 7), font(13)))?;
    }
    Ok(())
}
