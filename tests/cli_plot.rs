//! `contour plot` end to end: a program and a recorded trace become a well-formed SVG and a
//! valid PNG of the asked size, the JSON summary agrees with the data, and bad input gives
//! the documented exit codes. Diagnostics piped to a file stay free of colour codes.

mod common;

use common::{Ran, contour, json, temp};
use contour::trace::TraceLayout;

/// A program with NURBS, blends and a closing rapid that plans in well under a second.
const SAMPLE: &str = "gcode-samples/linuxcnc-nurbs.ngc";

/// Checks that `path` is a well-formed SVG picture of `w` × `h` px with drawn paths inside
/// it; returns its text.
fn assert_svg(path: &str, (w, h): (u32, u32)) -> String {
    let text = std::fs::read_to_string(path).unwrap();
    let size = text.len();
    assert!(
        (10_000..=400_000).contains(&size),
        "{path}: {size} bytes (a few hundred kB at most)"
    );
    assert!(
        text.starts_with("<svg"),
        "{path} starts with {:?}",
        &text[..20]
    );
    assert!(text.trim_end().ends_with("</svg>"), "{path} is closed");
    assert!(
        text.contains(&format!(r#"width="{w}" height="{h}""#)),
        "{path}: size {w}x{h}"
    );
    for tag in ["text", "svg"] {
        let open = text.matches(&format!("<{tag}")).count();
        let close = text.matches(&format!("</{tag}>")).count();
        assert_eq!(
            open, close,
            "{path}: <{tag}> opened {open} times, closed {close}"
        );
    }
    let polylines: Vec<&str> = text.split("<polyline").skip(1).collect();
    assert!(polylines.len() >= 10, "{path}: {} paths", polylines.len());
    // Every drawn point lies on the picture.
    for p in &polylines {
        let end = p.find("/>").expect("a closed polyline");
        let points = p[..end].split("points=\"").nth(1).expect("points");
        for xy in points.trim_end_matches('"').split_whitespace() {
            let (x, y) = xy.split_once(',').expect("x,y");
            let (x, y): (f64, f64) = (x.parse().unwrap(), y.parse().unwrap());
            assert!(
                (0.0..=f64::from(w)).contains(&x) && (0.0..=f64::from(h)).contains(&y),
                "{path}: point {x},{y} off the picture"
            );
        }
    }
    text
}

/// The stroke colours of the thick (toolpath) polylines.
fn toolpath_colours(svg: &str) -> std::collections::BTreeSet<String> {
    svg.split("<polyline")
        .skip(1)
        .filter(|p| p.contains(r#"stroke-width="2""#))
        .filter_map(|p| p.split("stroke=\"").nth(1)?.get(..7).map(str::to_owned))
        .collect()
}

/// Checks that `path` is a PNG of `w` × `h` px of plausible size.
fn assert_png(path: &str, (w, h): (u32, u32)) {
    let bytes = std::fs::read(path).unwrap();
    assert_eq!(&bytes[..8], b"\x89PNG\r\n\x1a\n", "{path}: PNG signature");
    assert_eq!(&bytes[12..16], b"IHDR", "{path}: IHDR first");
    let be = |i: usize| u32::from_be_bytes(bytes[i..i + 4].try_into().unwrap());
    assert_eq!((be(16), be(20)), (w, h), "{path}: IHDR size");
    assert_eq!(
        &bytes[bytes.len() - 8..bytes.len() - 4],
        b"IEND",
        "{path}: IEND last"
    );
    // A white picture of this size compresses to a few kB; a drawn one is far larger, and
    // an uncompressed one larger still.
    let raw = (w * h * 3) as usize;
    assert!(
        (20_000..raw / 2).contains(&bytes.len()),
        "{path}: {} bytes for {w}x{h}",
        bytes.len()
    );
}

#[test]
fn a_program_becomes_an_svg_with_the_toolpath_coloured_by_speed() {
    let out = temp("program.svg");
    let Ran {
        code,
        stdout,
        stderr,
    } = contour(&["plot", SAMPLE, "-o", &out, "--json"]);
    assert_eq!(code, 0, "{stderr}");
    let j = json(&stdout);
    assert_eq!(j["output"], out.as_str());
    assert_eq!(
        (j["width"].as_u64(), j["height"].as_u64()),
        (Some(1600), Some(1400))
    );
    assert_eq!(j["format"], "svg");
    assert_eq!(j["blocks"], 11);
    assert!(j["samples"].as_u64().unwrap() > 1000, "{j}");
    assert!(j["duration_s"].as_f64().unwrap() > 1.0, "{j}");
    assert!(j["path_length_mm"].as_f64().unwrap() > 100.0, "{j}");
    assert_eq!(j["following_error"], false);
    let svg = assert_svg(&out, (1600, 1400));
    let colours = toolpath_colours(&svg);
    assert!(colours.len() >= 3, "toolpath colours: {colours:?}");
    for caption in [
        "XY projection",
        "isometric view",
        "axis jerk",
        "path speed",
        "limit",
    ] {
        assert!(svg.contains(caption), "no '{caption}'");
    }
    assert!(
        !svg.contains("following error"),
        "no following-error chart for a plan"
    );
}

#[test]
fn cutter_compensation_draws_the_contour_beside_the_offset_path() {
    let contour_line = |svg: &str| svg.contains("before cutter comp") && svg.contains("#283CAA");
    let out = temp("comp.svg");
    let Ran { code, stderr, .. } = contour(&["plot", "gcode-samples/cutter-comp.ngc", "-o", &out]);
    assert_eq!(code, 0, "{stderr}");
    let svg = assert_svg(&out, (1600, 1400));
    assert!(contour_line(&svg), "no contour before cutter compensation");
    // Without compensation there is none.
    let out = temp("no-comp.svg");
    let Ran { code, stderr, .. } = contour(&["plot", SAMPLE, "-o", &out]);
    assert_eq!(code, 0, "{stderr}");
    assert!(!contour_line(&assert_svg(&out, (1600, 1400))));
}

#[test]
fn a_program_becomes_a_png_of_the_asked_size() {
    let out = temp("program.png");
    let Ran {
        code,
        stdout,
        stderr,
    } = contour(&[
        "plot", SAMPLE, "-o", &out, "--width", "900", "--height", "700",
    ]);
    assert_eq!(code, 0, "{stderr}");
    assert!(stdout.contains("900×700 px"), "{stdout}");
    assert_png(&out, (900, 700));
}

/// `simulate --trace` writes a trace; plot draws it as SVG and PNG with every row a sample.
#[test]
fn a_simulated_trace_becomes_an_svg_and_a_png() {
    let trace = temp("simulated.csv");
    let Ran { code, stderr, .. } = contour(&["simulate", SAMPLE, "--trace", &trace, "--quiet"]);
    assert_eq!(code, 0, "{stderr}");
    let rows = common::trace(&trace).rows.len();
    let svg = temp("trace.svg");
    let Ran {
        code,
        stdout,
        stderr,
    } = contour(&["plot", "--trace", &trace, "-o", &svg, "--json"]);
    assert_eq!(code, 0, "{stderr}");
    let j = json(&stdout);
    assert_eq!(j["samples"].as_u64(), Some(rows as u64));
    assert_eq!(j["blocks"], serde_json::Value::Null);
    assert_svg(&svg, (1600, 1400));
    let png = temp("trace.png");
    let Ran { code, stderr, .. } = contour(&["plot", "--trace", &trace, "-o", &png, "--quiet"]);
    assert_eq!(code, 0, "{stderr}");
    assert_png(&png, (1600, 1400));
}

/// A trace with axis-sim's following-error columns gets the following-error chart.
#[test]
fn an_axis_sim_trace_adds_the_following_error_chart() {
    let trace = temp("for-axis-sim.csv");
    let Ran { code, stderr, .. } = contour(&["simulate", SAMPLE, "--trace", &trace, "-q"]);
    assert_eq!(code, 0, "{stderr}");
    let layout = TraceLayout::new(false, true);
    let mut with_errors = String::from(layout.header());
    for (k, mut row) in common::trace(&trace).rows.into_iter().enumerate() {
        let e = 1e-3 * ((k as f64 + 1.0) * 1e-3).sin();
        row.following_error = [e, -e, 0.0, 0.0, 0.0, 0.0];
        row.write(&mut with_errors, layout).unwrap();
    }
    let axis_sim = temp("axis-sim.csv");
    std::fs::write(&axis_sim, with_errors).unwrap();
    let svg = temp("axis-sim.svg");
    let Ran {
        code,
        stdout,
        stderr,
    } = contour(&["plot", "--trace", &axis_sim, "-o", &svg, "--json"]);
    assert_eq!(code, 0, "{stderr}");
    assert_eq!(json(&stdout)["following_error"], true);
    assert!(assert_svg(&svg, (1600, 1400)).contains("following error"));
}

#[test]
fn quiet_prints_nothing() {
    let out = temp("quiet.svg");
    let Ran {
        code,
        stdout,
        stderr,
    } = contour(&["plot", SAMPLE, "-o", &out, "--quiet"]);
    assert_eq!((code, stdout.as_str(), stderr.as_str()), (0, "", ""));
    let Ran {
        code,
        stdout,
        stderr,
    } = contour(&["plan", SAMPLE, "--quiet"]);
    assert_eq!((code, stdout.as_str(), stderr.as_str()), (0, "", ""));
}

#[test]
fn bad_input_gives_the_documented_exit_codes() {
    let Ran { code, stderr, .. } = contour(&["plot", SAMPLE, "-o", &temp("x.jpg")]);
    assert_eq!(code, 2, "unknown format: {stderr}");
    let Ran { code, stderr, .. } = contour(&["plot", "-o", &temp("x.svg")]);
    assert_eq!(code, 2, "no program: {stderr}");
    let Ran { code, .. } = contour(&[
        "plot",
        "--trace",
        &temp("missing.csv"),
        "-o",
        &temp("x.svg"),
    ]);
    assert_eq!(code, 2, "missing trace");
    let broken = temp("broken.csv");
    std::fs::write(&broken, "t,x,y,z,v,line\n0,0,0,0,0,1\n0.001,1,zero,0,1,1\n").unwrap();
    let Ran { code, stderr, .. } = contour(&["plot", "--trace", &broken, "-o", &temp("x.svg")]);
    assert_eq!(code, 2);
    assert!(
        stderr.contains("broken.csv:3: 'zero' is not a number"),
        "{stderr}"
    );
    let Ran { code, stderr, .. } = contour(&[
        "plot",
        "gcode-samples/bad/arc-geometry.ngc",
        "-o",
        &temp("x.svg"),
    ]);
    assert_eq!(code, 1, "a program with errors: {stderr}");
    assert!(stderr.contains("error[arc-geometry]"), "{stderr}");
}

/// Colour is for terminals only: diagnostics read by tools carry no escape codes.
#[test]
fn diagnostics_piped_to_a_file_stay_plain() {
    let Ran { code, stderr, .. } = contour(&["check", "gcode-samples/bad/arc-geometry.ngc"]);
    assert_eq!(code, 1);
    assert!(stderr.contains("4:1: error[arc-geometry]"), "{stderr}");
    assert!(!stderr.contains('\x1b'), "escape codes in {stderr:?}");
}

/// A dense CAM-style program: G1 lines 0.05 mm apart in X along a gentle sine, coordinates
/// rounded to 3 decimals as posts write them, smoothed within `G64 P0.005`. Returns its path
/// and its programmed XY points.
fn dense_sine_program() -> (String, Vec<(f64, f64)>) {
    let mut text = String::from("G21 G90 G17\nG64 P0.005\nG0 X0 Y0 Z1\nG1 Z0 F3000\n");
    let mut points = vec![(0.0, 0.0), (0.0, 0.0)];
    for i in 1..=200 {
        let x = f64::from(i) * 0.05;
        let y = 2.0 * (x / 10.0 * std::f64::consts::TAU).sin();
        let line = format!("G1 X{x:.3} Y{y:.3}\n");
        let (xr, yr) = (format!("{x:.3}"), format!("{y:.3}"));
        points.push((xr.parse().unwrap(), yr.parse().unwrap()));
        text.push_str(&line);
    }
    text.push_str("M2\n");
    let path = temp("dense-sine.ngc");
    std::fs::write(&path, text).unwrap();
    (path, points)
}

/// The centres and stroke widths of the programmed points' crosses (two lines each).
fn point_crosses(svg: &str) -> Vec<((f64, f64), u32)> {
    let attr = |tag: &str, name: &str| -> f64 {
        let v = tag.split(&format!(" {name}=\"")).nth(1).expect(name);
        v[..v.find('"').unwrap()].parse().unwrap()
    };
    let lines: Vec<&str> = svg
        .split("<line")
        .skip(1)
        .map(|l| &l[..l.find("/>").unwrap()])
        .filter(|l| l.contains(r##"stroke="#DC0096""##))
        .collect();
    assert_eq!(lines.len() % 2, 0, "a cross is two lines");
    lines
        .chunks(2)
        .map(|pair| {
            let l = pair[0];
            let centre = (
                0.5 * (attr(l, "x1") + attr(l, "x2")),
                0.5 * (attr(l, "y1") + attr(l, "y2")),
            );
            (centre, attr(l, "stroke-width") as u32)
        })
        .collect()
}

/// Whether `text` is a scale bar's label: 1, 2 or 5 times a power of ten, in µm or mm.
fn is_bar_label(text: &str) -> bool {
    let Some((number, unit)) = text.split_once(' ') else {
        return false;
    };
    let Ok(v) = number.parse::<f64>() else {
        return false;
    };
    let mantissa = v / 10f64.powf(v.log10().floor());
    ["µm", "mm"].contains(&unit) && [1.0, 2.0, 5.0].iter().any(|m| (mantissa - m).abs() < 1e-9)
}

/// `--points --zoom`: the XY view shows the window's programmed points as crosses over the
/// executed path, with a scale bar, and the summary gives the farthest point's distance.
#[test]
fn points_in_a_zoom_window_are_drawn_with_a_scale_bar() {
    let (program, points) = dense_sine_program();
    let (x0, y0, x1, y1) = (3.0, 1.0, 4.0, 2.1);
    let inside = points
        .iter()
        .filter(|&&(x, y)| (x0..=x1).contains(&x) && (y0..=y1).contains(&y))
        .count();
    assert_eq!(inside, 21, "the window holds X 3.00 to 4.00");
    let out = temp("zoomed.svg");
    let zoom = format!("{x0},{y0},{x1},{y1}");
    let Ran {
        code,
        stdout,
        stderr,
    } = contour(&[
        "plot", &program, "-o", &out, "--points", "--zoom", &zoom, "--json",
    ]);
    assert_eq!(code, 0, "{stderr}");
    let j = json(&stdout);
    assert_eq!(j["zoom"], serde_json::json!([x0, y0, x1, y1]));
    let p = &j["points"];
    assert_eq!(p["programmed"].as_u64(), Some(points.len() as u64), "{p}");
    assert_eq!(p["measured"].as_u64(), Some(inside as u64), "{p}");
    assert_eq!(p["drawn"]["xy"].as_u64(), Some(inside as u64), "{p}");
    let d = p["max_distance_mm"].as_f64().expect("a distance");
    assert!(
        (0.0..0.006).contains(&d),
        "{d} mm: the smoothing keeps within its 5 µm band"
    );
    let svg = assert_svg(&out, (1600, 1400));
    let crosses = point_crosses(&svg);
    // The XY view's crosses (2 px strokes) lie in its half; one more is the key's.
    let xy_view: Vec<_> = crosses
        .iter()
        .filter(|(c, w)| *w == 2 && c.0 < 800.0)
        .collect();
    assert_eq!(xy_view.len(), inside, "crosses in the XY view");
    let key = crosses.iter().filter(|(c, w)| *w == 2 && c.0 > 1400.0);
    assert_eq!(key.count(), 1, "the key's cross");
    let isometric = crosses.iter().filter(|(_, w)| *w == 1).count();
    assert_eq!(Some(isometric as u64), p["drawn"]["isometric"].as_u64());
    assert!(svg.contains("programmed point"), "no key for the points");
    assert!(
        svg.contains("off the path"),
        "no farthest distance in the key"
    );
    assert!(
        svg.lines().any(|l| is_bar_label(l.trim())),
        "no scale bar label"
    );
    assert!(
        svg.contains(r##"stroke="#000000" stroke-width="3""##),
        "no scale bar"
    );
    let Ran {
        code,
        stdout,
        stderr,
    } = contour(&["plot", &program, "-o", &out, "--points", "--zoom", &zoom]);
    assert_eq!(code, 0, "{stderr}");
    assert!(
        stdout.contains(&format!(
            "{} programmed points, {inside} in the window; the farthest is",
            points.len()
        )),
        "{stdout}"
    );
}

/// A trace has no programmed points: `--points` and `--zoom` with `--trace` are refused.
#[test]
fn points_and_zoom_need_a_program() {
    let svg = temp("refused.svg");
    for (args, message) in [
        (&["--points"][..], "--points needs a program, not --trace"),
        (
            &["--zoom", "0,0,1,1"][..],
            "--zoom needs a program, not --trace",
        ),
        (
            &["--points", "--zoom", "0,0,1,1"][..],
            "--points and --zoom need a program, not --trace",
        ),
    ] {
        let mut all = vec!["plot", "--trace", "any.csv", "-o", &svg];
        all.extend_from_slice(args);
        let Ran { code, stderr, .. } = contour(&all);
        assert_eq!(code, 2, "{args:?}: {stderr}");
        assert!(stderr.contains(message), "{args:?}: {stderr}");
    }
    let Ran { code, stderr, .. } = contour(&["plot", SAMPLE, "-o", &svg, "--zoom", "1,2,3"]);
    assert_eq!(code, 2, "{stderr}");
    assert!(stderr.contains("four numbers"), "{stderr}");
}
