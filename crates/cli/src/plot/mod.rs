//! `contour plot`: a program's plan, or a recorded trace, as a picture (SVG or PNG).
//!
//! Panel 1 ([`toolpath`]) shows where the tool goes and how fast, panel 2 ([`timeline`]) what
//! that asks of each axis against the machine's limits. The data come from [`data`] (a
//! planned program sampled at the machine period, or a trace CSV), the derivatives from
//! [`kinematics`]; [`decimate`] keeps the picture small without losing peaks. Text is drawn
//! with an embedded DejaVu Sans, so no system font or fontconfig is needed.
//!
//! For a program, `--points` adds the programmed points and their largest distance from the
//! executed path ([`points`]), and `--zoom` restricts the XY view to a window ([`zoom`]);
//! a recorded trace has neither the programmed points nor the plan to resample, so both
//! are refused with `--trace`.

mod colour;
mod data;
mod decimate;
mod kinematics;
mod points;
mod timeline;
mod toolpath;
mod zoom;

use crate::EXIT_USAGE;
use crate::planned::plan_file;
use crate::program::ProgramArgs;
use colour::Scale;
use contour_plan::Limits;
use data::{PlanInfo, Trace};
use kinematics::{Kinematics, Marker, Quantity};
use plotters::coord::Shift;
use plotters::prelude::*;
use plotters::style::{FontStyle, register_font};
use points::Points;
use serde_json::json;
use std::path::{Path, PathBuf};
use toolpath::Drawn;
use zoom::{Window, Zoom};

/// `contour plot` options.
#[derive(clap::Args)]
pub struct PlotArgs {
    /// The program (leave out with --trace).
    #[arg(required_unless_present = "trace", conflicts_with = "trace")]
    pub file: Option<PathBuf>,
    #[command(flatten)]
    pub program: ProgramArgs,
    /// Plot a recorded trace CSV (`contour simulate --trace` or `contour axis-sim --trace`)
    /// instead of planning a program; --machine gives the limits drawn.
    #[arg(long)]
    pub trace: Option<PathBuf>,
    /// The picture to write: OUT.svg or OUT.png.
    #[arg(long, short)]
    pub output: PathBuf,
    /// Width, px.
    #[arg(long, default_value_t = 1600, value_parser = clap::value_parser!(u32).range(400..=8000))]
    pub width: u32,
    /// Height, px.
    #[arg(long, default_value_t = 1400, value_parser = clap::value_parser!(u32).range(400..=8000))]
    pub height: u32,
    /// Draw the programmed points (the end point of every move) as crosses over the executed
    /// path, and report the largest distance of one (in the --zoom window) from that path.
    /// Needs a program, not --trace.
    #[arg(long)]
    pub points: bool,
    /// Show only this window of the XY view, mm, at 1:1 with a scale bar, the executed path
    /// resampled finely inside it. Needs a program, not --trace.
    #[arg(long, value_name = "X0,Y0,X1,Y1", value_parser = Window::parse, allow_hyphen_values = true)]
    pub zoom: Option<Window>,
    /// Print one JSON object on stdout.
    #[arg(long)]
    pub json: bool,
    /// Print nothing but errors (no summary, no progress).
    #[arg(long, short)]
    pub quiet: bool,
}

/// What a picture shows.
pub struct Plot {
    /// The line above the panels.
    title: String,
    /// The samples.
    trace: Trace,
    /// What the plan adds (empty for a recorded trace).
    info: PlanInfo,
    /// The machine's axis limits drawn.
    limits: Limits,
    /// Velocity, acceleration and jerk of the trace.
    kinematics: Kinematics,
    /// Where an axis reaches a limit.
    markers: Vec<Marker>,
    /// The toolpath's colour scale.
    scale: Scale,
    /// The programmed points and the farthest from the executed path (`--points`).
    points: Option<Points>,
    /// The XY window and the executed path resampled in it (`--zoom`).
    zoom: Option<Zoom>,
}

/// What drawing returns.
type DrawResult = Result<(), Box<dyn std::error::Error>>;

/// Family name the embedded font is registered under.
const FONT: &str = "sans-serif";

/// The embedded font at `size_px`.
fn font(size_px: u32) -> FontDesc<'static> {
    (FONT, size_px).into_font()
}

/// The picture formats.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum Format {
    Svg,
    Png,
}

impl Format {
    /// The format named by `path`'s extension.
    fn of(path: &Path) -> Option<Format> {
        match path.extension()?.to_str()?.to_ascii_lowercase().as_str() {
            "svg" => Some(Format::Svg),
            "png" => Some(Format::Png),
            _ => None,
        }
    }
}

/// Runs `contour plot` and returns the exit code.
pub fn run(args: &PlotArgs) -> u8 {
    if args.trace.is_some() {
        let needs_program: Vec<&str> = [(args.points, "--points"), (args.zoom.is_some(), "--zoom")]
            .into_iter()
            .filter_map(|(given, name)| given.then_some(name))
            .collect();
        if !needs_program.is_empty() {
            eprintln!(
                "contour: {} {} a program, not --trace: a recorded trace has no programmed points and no plan to resample",
                needs_program.join(" and "),
                if needs_program.len() > 1 {
                    "need"
                } else {
                    "needs"
                }
            );
            return EXIT_USAGE;
        }
    }
    let Some(format) = Format::of(&args.output) else {
        eprintln!(
            "contour: {}: the picture must end in .svg or .png",
            args.output.display()
        );
        return EXIT_USAGE;
    };
    let plot = match gather(args) {
        Ok(p) => p,
        Err(code) => return code,
    };
    let drawn = match render(&plot, &args.output, format, (args.width, args.height)) {
        Ok(d) => d,
        Err(e) => {
            eprintln!("contour: {}: {e}", args.output.display());
            return EXIT_USAGE;
        }
    };
    let count = |q: Quantity| plot.markers.iter().filter(|m| m.quantity == q).count();
    let summary = json!({
        "output": args.output.display().to_string(),
        "format": match format { Format::Svg => "svg", Format::Png => "png" },
        "width": args.width,
        "height": args.height,
        "samples": plot.trace.t_s.len(),
        "blocks": plot.info.blocks,
        "path_length_mm": plot.info.programmed_length_mm.unwrap_or_else(|| plot.trace.length_mm()),
        "duration_s": plot.trace.duration_s(),
        "max_speed_mm_s": plot.scale.max_mm_s,
        "markers": {
            "velocity": count(Quantity::Velocity),
            "acceleration": count(Quantity::Acceleration),
            "jerk": count(Quantity::Jerk),
            "lookahead_window": plot.info.window_limited_s.len(),
        },
        "following_error": plot.trace.following_error.is_some(),
        "zoom": plot.zoom.as_ref().map(|z| [z.window.x0, z.window.y0, z.window.x1, z.window.y1]),
        "points": plot.points.as_ref().map(|p| points_json(p, drawn)),
    });
    if args.json {
        println!("{summary}");
    } else if !args.quiet {
        println!(
            "{}: {}×{} px, {} samples over {:.3} s, {} places at a limit, {} where the window limited the feed",
            args.output.display(),
            args.width,
            args.height,
            plot.trace.t_s.len(),
            plot.trace.duration_s(),
            plot.markers.len(),
            plot.info.window_limited_s.len()
        );
        if let Some(p) = &plot.points {
            println!("  {}", points_summary(p, plot.zoom.is_some()));
        }
    }
    0
}

/// The `points` member of the JSON summary.
fn points_json(p: &Points, drawn: Drawn) -> serde_json::Value {
    json!({
        "programmed": p.xyz.len(),
        "measured": p.measured,
        "drawn": { "xy": drawn.points[0], "isometric": drawn.points[1] },
        "max_distance_mm": p.farthest.map(|f| f.distance_mm),
        "farthest": p.farthest.map(|f| json!({
            "line": p.line[f.index],
            "x": p.xyz[f.index][0],
            "y": p.xyz[f.index][1],
            "z": p.xyz[f.index][2],
        })),
        "sample_step_mm": points::STEP_MM,
    })
}

/// The line of the text summary on the programmed points.
fn points_summary(p: &Points, zoomed: bool) -> String {
    let counted = if zoomed {
        format!(
            "{} programmed points, {} in the window",
            p.xyz.len(),
            p.measured
        )
    } else {
        format!("{} programmed points", p.xyz.len())
    };
    match p.farthest {
        Some(f) => {
            let q = p.xyz[f.index];
            format!(
                "{counted}; the farthest is {} from the executed path (line {}, X{:.4} Y{:.4} Z{:.4}; path sampled every {} µm)",
                toolpath::deviation_label(f.distance_mm),
                p.line[f.index],
                q[0],
                q[1],
                q[2],
                points::STEP_MM * 1e3
            )
        }
        None => format!("{counted}: none to measure"),
    }
}

/// Plans the program or reads the trace; `Err` carries the exit code.
fn gather(args: &PlotArgs) -> Result<Plot, u8> {
    let (title, trace, info, limits, points, zoom) = match (&args.trace, &args.file) {
        (Some(path), _) => {
            let machine = args.program.machine().map_err(|e| {
                eprintln!("contour: {e}");
                EXIT_USAGE
            })?;
            let trace = Trace::from_csv(path).map_err(|e| {
                eprintln!("contour: {e}");
                EXIT_USAGE
            })?;
            let title = format!(
                "trace {}, limits of machine '{}'",
                path.display(),
                machine.name
            );
            (
                title,
                trace,
                PlanInfo::default(),
                machine.axis_limits(),
                None,
                None,
            )
        }
        (None, Some(file)) => {
            let planned = plan_file(file, &args.program)?;
            let trace = Trace::from_planned(&planned);
            let info = PlanInfo::of(&planned, &trace);
            let title = format!(
                "{}: {} blocks, {:.1} mm, {:.3} s planned",
                file.display(),
                planned.moves,
                planned.programmed.length(),
                planned.plan.duration_s
            );
            let points = args.points.then(|| match args.zoom {
                Some(w) => Points::of(&planned, |p| w.contains(p)),
                None => Points::of(&planned, |_| true),
            });
            let zoom = args.zoom.map(|w| Zoom::of(&planned, &trace, w));
            (title, trace, info, planned.limits, points, zoom)
        }
        (None, None) => {
            eprintln!("contour: plot needs a program or --trace");
            return Err(EXIT_USAGE);
        }
    };
    let kinematics = Kinematics::of(&trace.t_s, &trace.position);
    let markers = kinematics.binding(&limits, trace.axes);
    // Rapids (known for programs) are drawn apart and do not stretch the scale.
    let cutting = (0..trace.t_s.len()).filter(|&k| !info.rapid.get(k).copied().unwrap_or(false));
    let scale = Scale::of(cutting.map(|k| trace.speed_mm_s[k]));
    Ok(Plot {
        title,
        trace,
        info,
        limits,
        kinematics,
        markers,
        scale,
        points,
        zoom,
    })
}

/// Registers the embedded font (once per process; later calls do nothing).
fn register_embedded_font() -> Result<(), String> {
    static DONE: std::sync::OnceLock<bool> = std::sync::OnceLock::new();
    let ok = *DONE.get_or_init(|| {
        register_font(FONT, FontStyle::Normal, dejavu::sans::regular()).is_ok()
            && register_font(FONT, FontStyle::Bold, dejavu::sans::bold()).is_ok()
    });
    ok.then_some(())
        .ok_or_else(|| "cannot load the embedded font".to_owned())
}

/// Writes `plot` to `path` as `format` at `size` px; returns what panel 1 drew.
fn render(plot: &Plot, path: &Path, format: Format, size: (u32, u32)) -> Result<Drawn, String> {
    register_embedded_font()?;
    let _drawing = crate::progress::busy("drawing");
    let result = match format {
        Format::Svg => {
            let root = SVGBackend::new(path, size).into_drawing_area();
            draw(&root, plot).and_then(|d| root.present().map(|()| d).map_err(Into::into))
        }
        Format::Png => {
            let root = BitMapBackend::new(path, size).into_drawing_area();
            draw(&root, plot).and_then(|d| root.present().map(|()| d).map_err(Into::into))
        }
    };
    result.map_err(|e| e.to_string())
}

/// Draws both panels under the title; returns what panel 1 drew.
fn draw<DB: DrawingBackend>(
    root: &DrawingArea<DB, Shift>,
    plot: &Plot,
) -> Result<Drawn, Box<dyn std::error::Error>>
where
    DB::ErrorType: 'static,
{
    root.fill(&WHITE)?;
    let body = root.titled(&plot.title, font(20))?;
    let (_, h) = body.dim_in_pixel();
    let (top, bottom) = body.split_vertically(h * 2 / 5);
    let drawn = toolpath::draw(&top, plot)?;
    timeline::draw(&bottom, plot)?;
    Ok(drawn)
}
