//! Paths built from interpreter moves: curve end points equal the moves' end points, lengths
//! are right, junctions are classified.

mod common;

use contour_gcode::command::{Command, Move};
use contour_gcode::config::InterpConfig;
use contour_gcode::{Dialect, Output, Program};
use contour_plan::{Junction, Path};

fn moves(src: &str, dialect: Dialect) -> Vec<Move> {
    Program::new(src.as_bytes(), dialect, InterpConfig::default())
        .filter_map(|o| match o {
            Output::Command(Command::Move(m)) => Some(m),
            Output::Command(_) => None,
            Output::Diagnostic(d) => {
                assert!(!d.is_error(), "{d}");
                None
            }
        })
        .collect()
}

fn path(src: &str, dialect: Dialect) -> (Path, Vec<Move>) {
    let ms = moves(src, dialect);
    let mut p = Path::default();
    for m in &ms {
        p.push(m, 0.028).unwrap();
    }
    (p, ms)
}

fn close(a: &[f64; 6], b: &[f64; 6], tol: f64) -> bool {
    a.iter().zip(b).all(|(x, y)| (x - y).abs() <= tol)
}

#[test]
fn square_has_right_angle_corners_and_exact_length() {
    let (p, _) = path("G1 X10 F600\nY10\nX0\nY0\nM2\n", Dialect::LinuxCnc);
    assert_eq!(p.segments.len(), 4);
    assert!((p.length() - 40.0).abs() < 1e-12);
    for i in 0..3 {
        let Some(Junction::Corner(a)) = p.junction(i) else {
            panic!()
        };
        assert!((a - core::f64::consts::FRAC_PI_2).abs() < 1e-12);
    }
    assert_eq!(p.junction(3), None);
}

#[test]
fn tangent_arc_after_a_line_is_a_tangent_junction() {
    let (p, _) = path(
        "G1 X10 Y0 F600\nG3 X20 Y10 I0 J10\nG1 Y20\nM2\n",
        Dialect::LinuxCnc,
    );
    assert_eq!(p.junction(0), Some(Junction::Tangent));
    assert_eq!(p.junction(1), Some(Junction::Tangent));
    let quarter = core::f64::consts::PI * 10.0 / 2.0;
    assert!((p.segments[1].curve.length() - quarter).abs() < 1e-9);
}

#[test]
fn zero_length_moves_are_left_out() {
    let (p, ms) = path("G1 X1 F600\nX1\nG0 X1\nX2\nM2\n", Dialect::LinuxCnc);
    assert_eq!(ms.len(), 4);
    assert_eq!(p.segments.len(), 2);
}

#[test]
fn every_sample_becomes_a_path_ending_where_its_moves_end() {
    for file in common::sample_programs() {
        let text = std::fs::read(&file).unwrap();
        let dialect = contour_gcode::dialect::detect(&text);
        let ms = moves(std::str::from_utf8(&text).unwrap(), dialect);
        let mut p = Path::default();
        for m in &ms {
            let before = p.segments.len();
            if p.push(m, 0.028).unwrap() {
                let c = &p.segments[before].curve;
                let start = c.point_at_s(0.0);
                let end = c.point_at_s(c.length());
                assert!(
                    close(&start, &m.start, 1e-9),
                    "{}: line {} start {start:?} vs {:?}",
                    file.display(),
                    m.line,
                    m.start
                );
                assert!(
                    close(&end, &m.end, 1e-9),
                    "{}: line {} end {end:?} vs {:?}",
                    file.display(),
                    m.line,
                    m.end
                );
            }
        }
        assert!(!p.segments.is_empty(), "{}", file.display());
    }
}

#[test]
fn g641_starts_the_blend_at_the_rounding_distance() {
    let (p, _) = path("G641 ADIS=0.5 G1 X10 F1000\nG1 Y10\nM30", Dialect::Siemens);
    let blended = contour_plan::blend::blend_corners(&p, None);
    assert_eq!(blended.segments.len(), 3, "line, blend, line");
    let first = blended.segments[0].curve.length();
    assert!(
        (first - 9.5).abs() < 1e-9,
        "the blend starts 0.5 mm before the corner: {first}"
    );
    // The quintic's apex: 23/48 of the distance times sin(45°) off the corner.
    let apex = blended.segments[1]
        .curve
        .point_at_s(0.5 * blended.segments[1].curve.length());
    let off = ((apex[0] - 10.0).powi(2) + apex[1].powi(2)).sqrt();
    let expected = 23.0 / 48.0 * 0.5 * core::f64::consts::FRAC_1_SQRT_2;
    assert!((off - expected).abs() < 1e-3, "{off} vs {expected}");
}

#[test]
fn near_reversals_are_not_blended() {
    // Out and back at 175° and at 170°: the first stops exactly, the second is blended.
    let (p, _) = path(
        "G21 G90 G64 P0.01 G1 X10 F1000\nX0 Y0.8749\nM2\n",
        Dialect::LinuxCnc,
    );
    assert_eq!(
        contour_plan::blend::blend_corners(&p, None).segments.len(),
        2
    );
    let (p, _) = path(
        "G21 G90 G64 P0.01 G1 X10 F1000\nX0 Y1.7633\nM2\n",
        Dialect::LinuxCnc,
    );
    assert_eq!(
        contour_plan::blend::blend_corners(&p, None).segments.len(),
        3
    );
}
