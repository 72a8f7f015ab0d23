//! `contour plot` end to end: a program and a recorded trace become a well-formed SVG and a
//! valid PNG of the asked size, the JSON summary agrees with the data, and bad input gives
//! the documented exit codes. Diagnostics piped to a file stay free of colour codes.

use std::process::Command;

/// A program with NURBS, blends and a closing rapid that plans in well under a second.
const SAMPLE: &str = "gcode-samples/linuxcnc-nurbs.ngc";

fn contour(args: &[&str]) -> (i32, String, String) {
    let out = Command::new(env!("CARGO_BIN_EXE_contour"))
        .args(args)
        .current_dir(env!("CARGO_MANIFEST_DIR"))
        .output()
        .expect("run contour");
    (
        out.status.code().unwrap_or(-1),
        String::from_utf8_lossy(&out.stdout).into_owned(),
        String::from_utf8_lossy(&out.stderr).into_owned(),
    )
}

fn temp(name: &str) -> String {
    let dir = std::env::temp_dir().join(format!("contour-cli-plot-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    dir.join(name).to_string_lossy().into_owned()
}

fn json(stdout: &str) -> serde_json::Value {
    serde_json::from_str(stdout.trim()).unwrap_or_else(|e| panic!("{e}: {stdout}"))
}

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
    let (code, stdout, stderr) = contour(&["plot", SAMPLE, "-o", &out, "--json"]);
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
fn a_program_becomes_a_png_of_the_asked_size() {
    let out = temp("program.png");
    let (code, stdout, stderr) = contour(&[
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
    let (code, _, stderr) = contour(&["simulate", SAMPLE, "--trace", &trace, "--quiet"]);
    assert_eq!(code, 0, "{stderr}");
    let rows = std::fs::read_to_string(&trace).unwrap().lines().count() - 1;
    let svg = temp("trace.svg");
    let (code, stdout, stderr) = contour(&["plot", "--trace", &trace, "-o", &svg, "--json"]);
    assert_eq!(code, 0, "{stderr}");
    let j = json(&stdout);
    assert_eq!(j["samples"].as_u64(), Some(rows as u64));
    assert_eq!(j["blocks"], serde_json::Value::Null);
    assert_svg(&svg, (1600, 1400));
    let png = temp("trace.png");
    let (code, _, stderr) = contour(&["plot", "--trace", &trace, "-o", &png, "--quiet"]);
    assert_eq!(code, 0, "{stderr}");
    assert_png(&png, (1600, 1400));
}

/// A trace with axis-sim's following-error columns gets the following-error chart.
#[test]
fn an_axis_sim_trace_adds_the_following_error_chart() {
    let trace = temp("for-axis-sim.csv");
    let (code, _, stderr) = contour(&["simulate", SAMPLE, "--trace", &trace, "-q"]);
    assert_eq!(code, 0, "{stderr}");
    let text = std::fs::read_to_string(&trace).unwrap();
    let mut with_errors = String::new();
    for (k, line) in text.lines().enumerate() {
        if k == 0 {
            with_errors.push_str(&format!("{line},ex,ey,ez\n"));
        } else {
            let e = 1e-3 * ((k as f64) * 1e-3).sin();
            with_errors.push_str(&format!("{line},{e},{},0\n", -e));
        }
    }
    let axis_sim = temp("axis-sim.csv");
    std::fs::write(&axis_sim, with_errors).unwrap();
    let svg = temp("axis-sim.svg");
    let (code, stdout, stderr) = contour(&["plot", "--trace", &axis_sim, "-o", &svg, "--json"]);
    assert_eq!(code, 0, "{stderr}");
    assert_eq!(json(&stdout)["following_error"], true);
    assert!(assert_svg(&svg, (1600, 1400)).contains("following error"));
}

#[test]
fn quiet_prints_nothing() {
    let out = temp("quiet.svg");
    let (code, stdout, stderr) = contour(&["plot", SAMPLE, "-o", &out, "--quiet"]);
    assert_eq!((code, stdout.as_str(), stderr.as_str()), (0, "", ""));
    let (code, stdout, stderr) = contour(&["plan", SAMPLE, "--quiet"]);
    assert_eq!((code, stdout.as_str(), stderr.as_str()), (0, "", ""));
}

#[test]
fn bad_input_gives_the_documented_exit_codes() {
    let (code, _, stderr) = contour(&["plot", SAMPLE, "-o", &temp("x.jpg")]);
    assert_eq!(code, 2, "unknown format: {stderr}");
    let (code, _, stderr) = contour(&["plot", "-o", &temp("x.svg")]);
    assert_eq!(code, 2, "no program: {stderr}");
    let (code, _, _) = contour(&[
        "plot",
        "--trace",
        &temp("missing.csv"),
        "-o",
        &temp("x.svg"),
    ]);
    assert_eq!(code, 2, "missing trace");
    let broken = temp("broken.csv");
    std::fs::write(&broken, "t,x,y,z,v,line\n0,0,0,0,0,1\n0.001,1,zero,0,1,1\n").unwrap();
    let (code, _, stderr) = contour(&["plot", "--trace", &broken, "-o", &temp("x.svg")]);
    assert_eq!(code, 2);
    assert!(
        stderr.contains("broken.csv:3: 'zero' is not a number"),
        "{stderr}"
    );
    let (code, _, stderr) = contour(&[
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
    let (code, _, stderr) = contour(&["check", "gcode-samples/bad/arc-geometry.ngc"]);
    assert_eq!(code, 1);
    assert!(stderr.contains("4:1: error[arc-geometry]"), "{stderr}");
    assert!(!stderr.contains('\x1b'), "escape codes in {stderr:?}");
}
