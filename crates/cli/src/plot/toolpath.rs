//! Panel 1: the toolpath as executed (the sampled positions, so blended corners and NURBS
//! appear as planned) in an XY projection and an isometric view, coloured by path speed, over
//! the programmed path in grey, with the colour scale beside them. With `--points` the
//! programmed points are crosses over both views; with `--zoom` the XY view shows only the
//! window (drawn as a frame in the isometric view), both with a scale bar.

use super::colour::{BINS, Scale, colour};
use super::decimate::{Run, runs};
use super::zoom::{Window, clip, decimals, length_label, nice_length};
use super::{Plot, font};
use plotters::coord::Shift;
use plotters::coord::types::RangedCoordf64;
use plotters::prelude::*;
use std::collections::HashSet;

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
/// How the contour behind cutter-compensated moves is drawn (thin, dark blue).
const CONTOUR_COLOUR: RGBColor = RGBColor(40, 60, 170);
/// How the programmed points are drawn (magenta: in neither the speed scale nor the rapids).
pub const POINT_COLOUR: RGBColor = RGBColor(220, 0, 150);
/// Half the width of a point's cross, px.
const POINT_PX: i32 = 4;
/// Of the points falling in one square of this side, px, only the first is drawn (crosses
/// closer than about their width would only blot each other out).
const POINT_CELL_PX: i32 = 6;
/// Radius of the ring round the point farthest from the path, px.
const FARTHEST_PX: i32 = 10;
/// Room for the tick labels of a view, px (x axis, y axis) and its margin and caption.
const X_LABELS_PX: u32 = 35;
const Y_LABELS_PX: u32 = 60;
const MARGIN_PX: u32 = 10;
/// Width of the colour scale and its key, px (wider for the programmed points' key).
const SCALE_PX: u32 = 140;
const SCALE_WITH_POINTS_PX: u32 = 175;
/// The scale bar is the longest round length within this share of the view's width.
const BAR_SHARE: f64 = 0.25;

type Chart<'a, DB> = ChartContext<'a, DB, Cartesian2d<RangedCoordf64, RangedCoordf64>>;

/// What a drawing returns.
type Drawing<T> = Result<T, Box<dyn std::error::Error>>;

/// What panel 1 drew.
#[derive(Debug, Default, Clone, Copy)]
pub struct Drawn {
    /// Crosses of programmed points, in the XY and the isometric view.
    pub points: [usize; 2],
}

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

/// An entry of the key below the colour scale.
enum Key {
    /// A line of this colour.
    Line(&'static str, RGBColor),
    /// A cross of this colour.
    Cross(&'static str, RGBColor),
}

/// Draws panel 1 on `area`.
pub fn draw<DB: DrawingBackend>(area: &DrawingArea<DB, Shift>, plot: &Plot) -> Drawing<Drawn>
where
    DB::ErrorType: 'static,
{
    let (w, _) = area.dim_in_pixel();
    let scale_px = if plot.points.is_some() {
        SCALE_WITH_POINTS_PX
    } else {
        SCALE_PX
    };
    let (views, scale_area) = area.split_horizontally(w.saturating_sub(scale_px));
    let halves = views.split_evenly((1, 2));
    let xy = draw_view(&halves[0], plot, View::Xy)?;
    let isometric = draw_view(&halves[1], plot, View::Isometric)?;
    let mut keys = Vec::new();
    if !plot.info.programmed.is_empty() {
        keys.push(Key::Line("programmed", PROGRAMMED_COLOUR));
    }
    if !plot.info.contour.is_empty() {
        keys.push(Key::Line("before cutter comp", CONTOUR_COLOUR));
    }
    if plot.info.rapid.contains(&true) {
        keys.push(Key::Line("rapid (G0)", RAPID_COLOUR));
    }
    let mut notes = Vec::new();
    if let Some(points) = &plot.points {
        keys.push(Key::Cross("programmed point", POINT_COLOUR));
        let scope = if plot.zoom.is_some() {
            "in the window"
        } else {
            "in all"
        };
        notes.push(format!("{} {scope};", points.measured));
        if let Some(f) = points.farthest {
            notes.push("the farthest is".to_owned());
            notes.push(format!("{} off the path", deviation_label(f.distance_mm)));
        }
    }
    draw_scale(&scale_area, &plot.scale, &keys, &notes)?;
    Ok(Drawn {
        points: [xy, isometric],
    })
}

/// A distance from the path: micrometres to 0.01 below 1 mm, else mm to 0.001.
pub fn deviation_label(mm: f64) -> String {
    if mm < 1.0 {
        format!("{:.2} µm", mm * 1e3)
    } else {
        format!("{mm:.3} mm")
    }
}

/// Ranges of `points` padded by 4 % and widened so one mm is as long across as up on a
/// plotting area of `w` × `h` px.
fn equal_aspect(points: &[(f64, f64)], w: f64, h: f64) -> ((f64, f64), (f64, f64)) {
    let b = Window::around(points.iter().copied());
    let span = (b.width() / w).max(b.height() / h).max(1e-6 / w.min(h)) * 1.08;
    let (cx, cy) = (0.5 * (b.x0 + b.x1), 0.5 * (b.y0 + b.y1));
    (
        (cx - 0.5 * span * w, cx + 0.5 * span * w),
        (cy - 0.5 * span * h, cy + 0.5 * span * h),
    )
}

/// Margins (top, bottom, left, right), px, that shrink a plotting area of `w` × `h` px to
/// the shape of `window`, centred, so that one mm is as long across as up.
fn fit(window: &Window, w: u32, h: u32) -> (u32, u32, u32, u32) {
    let (wf, hf) = (f64::from(w), f64::from(h));
    if window.width() / window.height() > wf / hf {
        let extra = (hf - wf * window.height() / window.width())
            .round()
            .max(0.0) as u32;
        (extra / 2, extra - extra / 2, 0, 0)
    } else {
        let extra = (wf - hf * window.width() / window.height())
            .round()
            .max(0.0) as u32;
        (0, 0, extra / 2, extra - extra / 2)
    }
}

/// The speed-coloured runs of the executed path `xy` (speed and rapid flag of sample `k`).
fn path_runs(
    xy: &[(f64, f64)],
    scale: &Scale,
    speed: impl Fn(usize) -> f64,
    rapid: impl Fn(usize) -> bool,
    tol: f64,
    min_len: f64,
) -> Vec<Run> {
    let mut previous = RAPID;
    let colour_of = |k: usize| {
        previous = if rapid(k) {
            RAPID
        } else {
            scale.bin_after(speed(k), previous)
        };
        previous
    };
    runs(xy, colour_of, tol, min_len)
}

/// Draws one view of the path; returns the programmed points drawn.
fn draw_view<DB: DrawingBackend>(
    area: &DrawingArea<DB, Shift>,
    plot: &Plot,
    view: View,
) -> Drawing<usize>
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
    let caption = match view {
        View::Xy => "XY projection",
        View::Isometric => "isometric view",
    };
    let m = MARGIN_PX;
    let inner = area.margin(m, m, m, m).titled(caption, font(18))?;
    let (plot_w, plot_h) = ChartBuilder::on(&inner)
        .x_label_area_size(X_LABELS_PX)
        .y_label_area_size(Y_LABELS_PX)
        .build_cartesian_2d(0f64..1f64, 0f64..1f64)?
        .plotting_area()
        .dim_in_pixel();
    let zoom = match view {
        View::Xy => plot.zoom.as_ref(),
        View::Isometric => None,
    };
    let (shown, (top, bottom, left, right)) = match zoom {
        Some(z) => (z.window, fit(&z.window, plot_w, plot_h)),
        None => {
            let all: Vec<(f64, f64)> = executed.iter().chain(&programmed).copied().collect();
            let ((x0, x1), (y0, y1)) = equal_aspect(&all, f64::from(plot_w), f64::from(plot_h));
            (Window { x0, y0, x1, y1 }, (0, 0, 0, 0))
        }
    };
    let mut chart = ChartBuilder::on(&inner)
        .margin_top(top)
        .margin_bottom(bottom)
        .margin_left(left)
        .margin_right(right)
        .x_label_area_size(X_LABELS_PX)
        .y_label_area_size(Y_LABELS_PX)
        .build_cartesian_2d(shown.x0..shown.x1, shown.y0..shown.y1)?;
    let plot_w = f64::from(chart.plotting_area().dim_in_pixel().0.max(10));
    let places = decimals(shown.width().min(shown.height()));
    let label = |v: &f64| format!("{v:.places$}");
    let mut mesh = chart.configure_mesh();
    mesh.label_style(font(13))
        .light_line_style(RGBColor(242, 242, 242));
    if zoom.is_some() {
        mesh.x_labels(6).y_labels(6);
    }
    match view {
        View::Xy => mesh
            .x_desc("X, mm")
            .y_desc("Y, mm")
            .x_label_formatter(&label)
            .y_label_formatter(&label)
            .draw()?,
        View::Isometric => mesh.disable_mesh().disable_axes().draw()?,
    }
    let tol = TOLERANCE_PX * shown.width() / plot_w;
    let min_len = MIN_RUN_PX * shown.width() / plot_w;
    let draw_clipped = |chart: &mut Chart<DB>, points: &[(f64, f64)], style: ShapeStyle| {
        for part in clip(points, &shown) {
            chart.draw_series(std::iter::once(PathElement::new(part, style)))?;
        }
        Drawing::Ok(())
    };
    for run in runs(&programmed, |_| 0, tol, 0.0) {
        draw_clipped(&mut chart, &run.points, PROGRAMMED_COLOUR.stroke_width(1))?;
    }
    for stretch in &plot.info.contour {
        let points: Vec<(f64, f64)> = stretch.iter().map(|p| view.project(*p)).collect();
        for run in runs(&points, |_| 0, tol, 0.0) {
            draw_clipped(&mut chart, &run.points, CONTOUR_COLOUR.stroke_width(1))?;
        }
    }
    let scale = &plot.scale;
    let path = match zoom {
        Some(z) => z
            .detail
            .iter()
            .flat_map(|s| {
                let (speed, rapid) = (|k| s.speed_mm_s[k], |k| s.rapid[k]);
                path_runs(&s.xy, scale, speed, rapid, tol, min_len)
            })
            .collect(),
        None => {
            let speed = |k| trace.speed_mm_s[k];
            let rapid = |k| plot.info.rapid.get(k).copied().unwrap_or(false);
            path_runs(&executed, scale, speed, rapid, tol, min_len)
        }
    };
    for run in path {
        let style = match run.colour {
            RAPID => RAPID_COLOUR.stroke_width(1),
            c => colour(c).stroke_width(2),
        };
        draw_clipped(&mut chart, &run.points, style)?;
    }
    if let Some(&start) = executed.first().filter(|&&p| shown.contains(p)) {
        chart.draw_series(std::iter::once(Circle::new(start, 4, BLACK.filled())))?;
    }
    if let (View::Isometric, Some(z)) = (view, &plot.zoom) {
        draw_frame(&mut chart, plot, &z.window)?;
    }
    let drawn = draw_points(&mut chart, plot, view, &shown)?;
    match view {
        View::Isometric => draw_triad(&mut chart, plot, shown.width().min(shown.height()) * 0.12)?,
        View::Xy if zoom.is_some() || plot.points.is_some() => draw_scale_bar(&mut chart, &shown)?,
        View::Xy => {}
    }
    Ok(drawn)
}

/// Draws the programmed points inside `shown` (and, in the isometric view of a zoomed plot,
/// inside the zoom window) as crosses, one per [`POINT_CELL_PX`] square of the picture, and
/// in the XY view a ring round the farthest from the path; returns the crosses drawn.
fn draw_points<DB: DrawingBackend>(
    chart: &mut Chart<DB>,
    plot: &Plot,
    view: View,
    shown: &Window,
) -> Drawing<usize>
where
    DB::ErrorType: 'static,
{
    let Some(points) = &plot.points else {
        return Ok(0);
    };
    // Smaller and thinner in the isometric view, where the points are usually dense.
    let (size, stroke) = match view {
        View::Xy => (POINT_PX, 2),
        View::Isometric => (POINT_PX - 1, 1),
    };
    let mut taken = HashSet::new();
    let mut crosses = Vec::new();
    let window = plot.zoom.as_ref().map(|z| z.window);
    for q in &points.xyz {
        let p = view.project(*q);
        if !shown.contains(p) || window.is_some_and(|w| !w.contains((q[0], q[1]))) {
            continue;
        }
        let (px, py) = chart.backend_coord(&p);
        if taken.insert((px.div_euclid(POINT_CELL_PX), py.div_euclid(POINT_CELL_PX))) {
            crosses.push(Cross::new(p, size, POINT_COLOUR.stroke_width(stroke)));
        }
    }
    let drawn = crosses.len();
    chart.draw_series(crosses)?;
    if let (View::Xy, Some(f)) = (view, points.farthest) {
        let p = view.project(points.xyz[f.index]);
        if shown.contains(p) {
            chart.draw_series(std::iter::once(Circle::new(
                p,
                FARTHEST_PX,
                POINT_COLOUR.stroke_width(1),
            )))?;
        }
    }
    Ok(drawn)
}

/// Draws a scale bar in the lower left of the view `shown`: the longest round length within
/// [`BAR_SHARE`] of its width, with its length above it.
fn draw_scale_bar<DB: DrawingBackend>(chart: &mut Chart<DB>, shown: &Window) -> Drawing<()>
where
    DB::ErrorType: 'static,
{
    let length = nice_length(BAR_SHARE * shown.width());
    let (x0, y) = (
        shown.x0 + 0.04 * shown.width(),
        shown.y0 + 0.06 * shown.height(),
    );
    let (a, b) = (
        chart.backend_coord(&(x0, y)),
        chart.backend_coord(&(x0 + length, y)),
    );
    let bar_px = b.0 - a.0;
    let ends = |x: f64| {
        EmptyElement::at((x, y)) + PathElement::new(vec![(0, -6), (0, 6)], BLACK.stroke_width(1))
    };
    chart.draw_series(std::iter::once(
        EmptyElement::at((x0, y))
            + Rectangle::new([(-8, -28), (bar_px + 8, 12)], WHITE.mix(0.85).filled()),
    ))?;
    chart.draw_series(std::iter::once(PathElement::new(
        vec![(x0, y), (x0 + length, y)],
        BLACK.stroke_width(3),
    )))?;
    chart.draw_series([ends(x0), ends(x0 + length)])?;
    chart.draw_series(std::iter::once(
        EmptyElement::at((x0, y)) + Text::new(length_label(length), (0, -25), font(14)),
    ))?;
    Ok(())
}

/// Draws the zoom window in the isometric view, at the lowest Z of the path inside it.
fn draw_frame<DB: DrawingBackend>(chart: &mut Chart<DB>, plot: &Plot, w: &Window) -> Drawing<()>
where
    DB::ErrorType: 'static,
{
    let z = plot
        .trace
        .position
        .iter()
        .filter(|p| w.contains((p[0], p[1])))
        .map(|p| p[2])
        .fold(f64::INFINITY, f64::min);
    let z = if z.is_finite() { z } else { 0.0 };
    let mut corners: Vec<(f64, f64)> = w
        .corners()
        .iter()
        .map(|&(x, y)| View::Isometric.project([x, y, z]))
        .collect();
    corners.push(corners[0]);
    let label_at = corners[3];
    chart.draw_series(std::iter::once(PathElement::new(
        corners,
        BLACK.stroke_width(1),
    )))?;
    chart.draw_series(std::iter::once(
        EmptyElement::at(label_at) + Text::new("zoom", (4, -18), font(13)),
    ))?;
    Ok(())
}

/// The X, Y and Z directions of the isometric view, from the lowest corner of the path.
fn draw_triad<DB: DrawingBackend>(chart: &mut Chart<DB>, plot: &Plot, length: f64) -> Drawing<()>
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
/// `keys` (the other lines and marks of the views) and then the `notes`, one line each.
fn draw_scale<DB: DrawingBackend>(
    area: &DrawingArea<DB, Shift>,
    scale: &Scale,
    keys: &[Key],
    notes: &[String],
) -> Drawing<()>
where
    DB::ErrorType: 'static,
{
    let (_, h) = area.dim_in_pixel();
    let rows = (keys.len() + notes.len()).max(2) as i32;
    let (top, bottom) = (60i32, h as i32 - 46 - 22 * rows);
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
    let row_y = |i: usize| bottom + 30 + 22 * i as i32;
    for (i, key) in keys.iter().enumerate() {
        let y = row_y(i);
        let name = match key {
            Key::Line(name, c) => {
                area.draw(&PathElement::new(
                    vec![(x0 - 10, y), (x0 + 15, y)],
                    c.stroke_width(2),
                ))?;
                name
            }
            Key::Cross(name, c) => {
                area.draw(&Cross::new((x0 + 2, y), POINT_PX, c.stroke_width(2)))?;
                name
            }
        };
        area.draw(&Text::new(*name, (x0 + 20, y - 7), font(13)))?;
    }
    for (i, note) in notes.iter().enumerate() {
        let y = row_y(keys.len() + i);
        area.draw(&Text::new(note.as_str(), (x0 - 10, y - 7), font(13)))?;
    }
    Ok(())
}
