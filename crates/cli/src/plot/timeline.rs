//! Panel 2: against time, the path speed with the programmed feed and the per-axis velocity,
//! then acceleration, jerk and (for axis-sim traces) following error, each with the machine's
//! limit lines and a marker wherever an axis reaches its limit or the lookahead window limited
//! the feed.

use super::decimate::{envelope, flatten};
use super::kinematics::{Marker, Quantity, Series};
use super::{DrawResult, Plot, font};
use contour_kernel::trace::AXIS_NAMES;
use plotters::coord::Shift;
use plotters::coord::types::RangedCoordf64;
use plotters::prelude::*;

/// Axis colours, X Y Z A B C.
const AXIS_COLOURS: [RGBColor; 6] = [
    RGBColor(214, 39, 40),
    RGBColor(44, 160, 44),
    RGBColor(31, 119, 180),
    RGBColor(255, 127, 14),
    RGBColor(148, 103, 189),
    RGBColor(140, 86, 75),
];
/// Limit lines drawn for more than one axis.
const SHARED_LIMIT: RGBColor = RGBColor(90, 90, 90);
/// Lookahead-window markers.
const WINDOW_COLOUR: RGBColor = RGBColor(230, 120, 0);
/// The value axis ends this far above the larger of the data and the limit.
const HEADROOM: f64 = 1.1;
/// Values beyond this many times the limit are clipped (BRISK and rapid jerk spikes).
const CLIP_LIMITS: f64 = 3.0;
/// Below this share of the limit the value axis follows the data and leaves the limit out.
const ZOOM_BELOW: f64 = 0.5;
/// Room right of each chart for its key, px.
const LEGEND_PX: u32 = 215;
/// Points per drawn series: two per this many pixels.
const PX_PER_BIN: u32 = 2;
/// Markers of one axis closer than this are drawn once, px.
const MARKER_GAP_PX: f64 = 3.0;

type Chart<'a, DB> = ChartContext<'a, DB, Cartesian2d<RangedCoordf64, RangedCoordf64>>;

/// How an entry of a row's key is drawn.
enum Swatch {
    /// A short line.
    Line(ShapeStyle),
    /// A limit marker.
    Triangle,
    /// A lookahead-window marker.
    Cross,
}

/// The entries of a row's key, in drawing order.
type Keys = Vec<(String, Swatch)>;

/// One chart of the panel.
struct Row<'a> {
    title: &'a str,
    unit: &'a str,
    series: &'a Series,
    /// Per-axis limits (none for following error).
    limits: Option<&'a [f64; 6]>,
    quantity: Option<Quantity>,
}

/// Draws panel 2 on `area`.
pub fn draw<DB: DrawingBackend>(area: &DrawingArea<DB, Shift>, plot: &Plot) -> DrawResult
where
    DB::ErrorType: 'static,
{
    let k = &plot.kinematics;
    let error = plot.trace.following_error.as_ref().map(|e| Series {
        t_s: plot.trace.t_s.clone(),
        value: e.clone(),
    });
    let mut rows = vec![
        Row {
            title: "path speed and axis velocity",
            unit: "mm/s",
            series: &k.velocity,
            limits: Some(&plot.limits.velocity),
            quantity: Some(Quantity::Velocity),
        },
        Row {
            title: "axis acceleration",
            unit: "mm/s²",
            series: &k.acceleration,
            limits: Some(&plot.limits.acceleration),
            quantity: Some(Quantity::Acceleration),
        },
        Row {
            title: "axis jerk",
            unit: "mm/s³",
            series: &k.jerk,
            limits: Some(&plot.limits.jerk),
            quantity: Some(Quantity::Jerk),
        },
    ];
    if let Some(e) = &error {
        rows.push(Row {
            title: "following error",
            unit: "mm",
            series: e,
            limits: None,
            quantity: None,
        });
    }
    let areas = area.split_evenly((rows.len(), 1));
    for (i, (row, a)) in rows.iter().zip(&areas).enumerate() {
        draw_row(a, plot, row, i + 1 == rows.len())?;
    }
    Ok(())
}

/// How the value axis of a row relates to its limit.
enum Range {
    /// Data and limit lines both shown.
    Full,
    /// The data go past [`CLIP_LIMITS`] times the limit and are clipped there.
    Clipped,
    /// The data stay below [`ZOOM_BELOW`] of the limit (this one), which is left out.
    BelowLimit(f64),
    /// Velocities on rapids are left out of the range (and clipped).
    RapidsClipped,
}

/// The value range of a row: symmetric, from the data and the limits. Returns the half
/// range and how it relates to the limit.
///
/// On the velocity row of a program, samples on rapids (`rapid`) count only when the
/// program has nothing else: the feed moves are what the row is read for.
fn value_range(row: &Row, axes: usize, speed: &[f64], rapid: &[bool]) -> (f64, Range) {
    let velocity = row.quantity == Some(Quantity::Velocity);
    let skip_rapids = velocity && rapid.contains(&true) && rapid.contains(&false);
    // Velocity k lies between samples k and k + 1.
    let counts =
        |k: usize| !skip_rapids || !rapid[k] && !rapid.get(k + 1).copied().unwrap_or(false);
    let largest = |values: &mut dyn Iterator<Item = f64>| {
        values
            .map(f64::abs)
            .filter(|v| v.is_finite())
            .fold(0.0, f64::max)
    };
    let mut axis_values = (0..row.series.value.len())
        .filter(|&k| counts(k))
        .flat_map(|k| row.series.value[k][..axes].iter().copied());
    let mut data = largest(&mut axis_values);
    if velocity {
        let mut speeds = (0..speed.len()).filter(|&k| counts(k)).map(|k| speed[k]);
        data = data.max(largest(&mut speeds));
    }
    let limit = row
        .limits
        .map_or(0.0, |l| l[..axes].iter().copied().fold(0.0, f64::max));
    if skip_rapids && data < ZOOM_BELOW * limit {
        (data.max(1e-9) * HEADROOM, Range::RapidsClipped)
    } else if limit > 0.0 && data > CLIP_LIMITS * limit {
        (CLIP_LIMITS * limit * HEADROOM, Range::Clipped)
    } else if limit > 0.0 && data < ZOOM_BELOW * limit {
        (data.max(1e-9) * HEADROOM, Range::BelowLimit(limit))
    } else {
        (data.max(limit).max(1e-9) * HEADROOM, Range::Full)
    }
}

/// Draws one chart.
fn draw_row<DB: DrawingBackend>(
    area: &DrawingArea<DB, Shift>,
    plot: &Plot,
    row: &Row,
    last: bool,
) -> DrawResult
where
    DB::ErrorType: 'static,
{
    let trace = &plot.trace;
    let axes = trace.axes;
    let (t0, t1) = (trace.t_s[0], *trace.t_s.last().unwrap_or(&1.0));
    let t1 = if t1 > t0 { t1 } else { t0 + 1.0 };
    let (m, range) = value_range(row, axes, &trace.speed_mm_s, &plot.info.rapid);
    let caption = match range {
        Range::Full => row.title.to_owned(),
        Range::Clipped => format!("{} (clipped at {CLIP_LIMITS} × the limit)", row.title),
        Range::BelowLimit(l) => format!(
            "{} (the limit, {} {}, is above the scale)",
            row.title,
            tick(l),
            row.unit
        ),
        Range::RapidsClipped => format!("{} (scaled to the feed moves, rapids clipped)", row.title),
    };
    let (full_w, _) = area.dim_in_pixel();
    let (chart_area, key_area) = area.split_horizontally(full_w.saturating_sub(LEGEND_PX));
    let mut keys = Keys::new();
    let mut chart = ChartBuilder::on(&chart_area)
        .caption(caption, font(16))
        .margin(8)
        .x_label_area_size(if last { 35 } else { 20 })
        .y_label_area_size(75)
        .build_cartesian_2d(t0..t1, -m..m)?;
    let mut mesh = chart.configure_mesh();
    mesh.label_style(font(12))
        .max_light_lines(0)
        .y_desc(row.unit)
        .y_label_formatter(&|v| tick(*v));
    if last {
        mesh.x_desc("t, s");
    }
    mesh.draw()?;
    let (w, h) = chart.plotting_area().dim_in_pixel();
    let bins = (w / PX_PER_BIN) as usize;
    let clip = |v: f64| v.clamp(-m, m);
    let half_px = m / f64::from(h.max(1));
    if row.quantity == Some(Quantity::Velocity) {
        draw_speed(&mut chart, plot, bins, &clip, half_px, &mut keys)?;
    }
    for axis in 0..axes {
        let pts = envelope(&row.series.t_s, |k| clip(row.series.value[k][axis]), bins);
        let pts = flatten(&pts, half_px);
        chart.draw_series(std::iter::once(PathElement::new(pts, AXIS_COLOURS[axis])))?;
        keys.push((
            AXIS_NAMES[axis].to_uppercase(),
            Swatch::Line(AXIS_COLOURS[axis].into()),
        ));
    }
    if let Some(limits) = row.limits {
        draw_limits(&mut chart, limits, axes, (t0, t1), m, &mut keys)?;
    }
    if let Some(q) = row.quantity {
        let markers: Vec<&Marker> = plot.markers.iter().filter(|k| k.quantity == q).collect();
        draw_markers(
            &mut chart,
            &markers,
            (t1 - t0) / f64::from(w.max(1)),
            m,
            &mut keys,
        )?;
    }
    if row.quantity == Some(Quantity::Velocity) && !plot.info.window_limited_s.is_empty() {
        chart.draw_series(
            plot.info
                .window_limited_s
                .iter()
                .map(|t| Cross::new((*t, -0.9 * m), 5, WINDOW_COLOUR.stroke_width(2))),
        )?;
        keys.push(("lookahead window limited".to_owned(), Swatch::Cross));
    }
    draw_keys(&key_area, &keys)
}

/// The key of a row, one entry a line.
fn draw_keys<DB: DrawingBackend>(area: &DrawingArea<DB, Shift>, keys: &Keys) -> DrawResult
where
    DB::ErrorType: 'static,
{
    for (i, (name, swatch)) in keys.iter().enumerate() {
        let y = 40 + 17 * i as i32;
        match swatch {
            Swatch::Line(style) => area.draw(&PathElement::new(vec![(4, y), (24, y)], *style))?,
            Swatch::Triangle => area.draw(&TriangleMarker::new((14, y), 5, BLACK.filled()))?,
            Swatch::Cross => area.draw(&Cross::new((14, y), 5, WINDOW_COLOUR.stroke_width(2)))?,
        }
        area.draw(&Text::new(name.as_str(), (30, y - 7), font(13)))?;
    }
    Ok(())
}

/// The path speed and, for programs, the programmed feed.
fn draw_speed<DB: DrawingBackend>(
    chart: &mut Chart<'_, DB>,
    plot: &Plot,
    bins: usize,
    clip: &dyn Fn(f64) -> f64,
    tol: f64,
    keys: &mut Keys,
) -> DrawResult
where
    DB::ErrorType: 'static,
{
    let trace = &plot.trace;
    if !plot.info.feed_mm_s.is_empty() {
        // Stretches of one programmed feed, broken at rapids.
        let mut stretches: Vec<Vec<(f64, f64)>> = Vec::new();
        let mut previous = f64::NAN;
        for (t, f) in trace.t_s.iter().zip(&plot.info.feed_mm_s) {
            if f.is_nan() {
                previous = f64::NAN;
                continue;
            }
            match stretches.last_mut() {
                Some(s) if previous.to_bits() == f.to_bits() => {
                    let end = s.len() - 1;
                    s[end].0 = *t;
                }
                _ => stretches.push(vec![(*t, clip(*f)), (*t, clip(*f))]),
            }
            previous = *f;
        }
        let style = RGBColor(150, 150, 150).stroke_width(3);
        if !stretches.is_empty() {
            keys.push(("programmed feed".to_owned(), Swatch::Line(style)));
        }
        chart.draw_series(stretches.into_iter().map(|s| PathElement::new(s, style)))?;
    }
    let pts = flatten(
        &envelope(&trace.t_s, |k| clip(trace.speed_mm_s[k]), bins),
        tol,
    );
    chart.draw_series(std::iter::once(PathElement::new(
        pts,
        BLACK.stroke_width(1),
    )))?;
    keys.push(("path speed".to_owned(), Swatch::Line(BLACK.into())));
    Ok(())
}

/// Lines at ± each axis limit: in the axis colour when only one axis has that limit,
/// grey when several share it.
fn draw_limits<DB: DrawingBackend>(
    chart: &mut Chart<'_, DB>,
    limits: &[f64; 6],
    axes: usize,
    (t0, t1): (f64, f64),
    m: f64,
    keys: &mut Keys,
) -> DrawResult
where
    DB::ErrorType: 'static,
{
    for axis in 0..axes {
        let l = limits[axis];
        if l <= 0.0 || l > m || limits[..axis].contains(&l) {
            continue;
        }
        let sharing = limits[..axes].iter().filter(|x| **x == l).count();
        let c = if sharing > 1 {
            SHARED_LIMIT
        } else {
            AXIS_COLOURS[axis]
        };
        let style = c.mix(0.6).stroke_width(2);
        chart.draw_series(
            [l, -l]
                .into_iter()
                .map(|y| PathElement::new(vec![(t0, y), (t1, y)], style)),
        )?;
        let whose = if sharing > 1 {
            String::new()
        } else {
            format!(" {}", AXIS_NAMES[axis].to_uppercase())
        };
        keys.push((format!("limit{whose} ±{}", tick(l)), Swatch::Line(style)));
    }
    Ok(())
}

/// A triangle near the top of the chart at the start of each stretch at a limit.
fn draw_markers<DB: DrawingBackend>(
    chart: &mut Chart<'_, DB>,
    markers: &[&Marker],
    s_per_px: f64,
    m: f64,
    keys: &mut Keys,
) -> DrawResult
where
    DB::ErrorType: 'static,
{
    let mut last = [f64::NEG_INFINITY; 6];
    let mut shown = Vec::new();
    for mk in markers {
        if mk.t_s - last[mk.axis] >= MARKER_GAP_PX * s_per_px {
            last[mk.axis] = mk.t_s;
            shown.push(**mk);
        }
    }
    if shown.is_empty() {
        return Ok(());
    }
    chart.draw_series(
        shown
            .iter()
            .map(|mk| TriangleMarker::new((mk.t_s, 0.9 * m), 5, AXIS_COLOURS[mk.axis].filled())),
    )?;
    keys.push(("at the limit (≥ 99 %)".to_owned(), Swatch::Triangle));
    Ok(())
}

/// A tick label: plain for moderate values, with an exponent for large and small ones.
fn tick(v: f64) -> String {
    let a = v.abs();
    if a == 0.0 {
        "0".to_owned()
    } else if !(1e-2..1e5).contains(&a) {
        format!("{v:.1e}")
    } else if a >= 100.0 {
        format!("{v:.0}")
    } else {
        format!("{v:.2}")
    }
}
