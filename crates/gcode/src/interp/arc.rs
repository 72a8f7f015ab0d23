//! G2/G3 arc geometry in the plane of the arc, with LinuxCNC's acceptance rules.

use super::cfmt::{f4, g4};
use crate::diag::Code;
use alloc::format;
use alloc::string::String;

/// Tolerances in the program's units (mm or inch).
#[derive(Debug, Clone, Copy)]
pub struct ArcTolerances {
    /// `T_abs` of the centre-format radius check.
    pub center_abs: f64,
    /// `RADIUS_TOLERANCE`: smallest radius, and how far R may fall short of the half chord.
    pub radius: f64,
}

impl ArcTolerances {
    /// LinuxCNC's values for mm (`T_abs` from the machine) or inch programs.
    pub fn new(inch: bool, center_abs_mm: f64) -> Self {
        let default_mm = crate::config::DEFAULT_ARC_RADIUS_TOLERANCE_MM;
        if inch {
            ArcTolerances {
                center_abs: 0.002_828_427_124_746_19 * center_abs_mm / default_mm,
                radius: 0.00005,
            }
        } else {
            ArcTolerances {
                center_abs: center_abs_mm,
                radius: 0.00127,
            }
        }
    }
}

/// An arc in its plane, in program units.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PlaneArc {
    /// Centre (first, second).
    pub center: [f64; 2],
    /// Radius to the start.
    pub r1: f64,
    /// Radius to the end.
    pub r2: f64,
}

/// Letters of the plane's axes, for messages.
pub type AxisLetters = (char, char);

/// Centre format: `center` absolute in the plane; checks the radius rule of LinuxCNC
/// (`abs_err > 100·T_abs` or (`rel_err > 0.001` and `abs_err > T_abs`) is an error).
pub fn center_format(
    start: [f64; 2],
    end: [f64; 2],
    center: [f64; 2],
    tol: ArcTolerances,
    letters: AxisLetters,
) -> Result<PlaneArc, (Code, String)> {
    let r1 = libm::hypot(start[0] - center[0], start[1] - center[1]);
    let r2 = libm::hypot(end[0] - center[0], end[1] - center[1]);
    let (a, b) = letters;
    let pt = |p: [f64; 2]| format!("({a}{},{b}{})", f4(p[0]), f4(p[1]));
    if r1 < tol.radius || r2 < tol.radius {
        return Err((
            Code::ArcGeometry,
            format!(
                "Zero-radius arc: start={} center={} end={} r1={} r2={}",
                pt(start),
                pt(center),
                pt(end),
                f4(r1),
                f4(r2)
            ),
        ));
    }
    let abs_err = (r1 - r2).abs();
    let rel_err = abs_err / r1.max(r2);
    if abs_err > 100.0 * tol.center_abs || (rel_err > 0.001 && abs_err > tol.center_abs) {
        return Err((
            Code::ArcRadius,
            format!(
                "Radius to end of arc differs from radius to start: start={} center={} end={} r1={} r2={} abs_err={} rel_err={}%",
                pt(start),
                pt(center),
                pt(end),
                f4(r1),
                f4(r2),
                g4(abs_err),
                f4(rel_err * 100.0)
            ),
        ));
    }
    Ok(PlaneArc { center, r1, r2 })
}

/// Radius format: R > 0 for arcs up to 180°, R < 0 beyond.
pub fn radius_format(
    start: [f64; 2],
    end: [f64; 2],
    radius: f64,
    clockwise: bool,
    tol: ArcTolerances,
) -> Result<PlaneArc, (Code, String)> {
    let dx = end[0] - start[0];
    let dy = end[1] - start[1];
    let chord = libm::hypot(dx, dy);
    if chord == 0.0 {
        return Err((
            Code::ArcGeometry,
            String::from("Current point same as end point of arc"),
        ));
    }
    let r = radius.abs();
    let half = chord / 2.0;
    if half - r > tol.radius {
        return Err((
            Code::ArcGeometry,
            format!(
                "Arc radius too small to reach end point: R={} but half the chord is {}",
                f4(r),
                f4(half)
            ),
        ));
    }
    let mid = [(start[0] + end[0]) / 2.0, (start[1] + end[1]) / 2.0];
    let h = if half / r > 1.0 - 1e-12 {
        0.0
    } else {
        libm::sqrt(r * r - half * half)
    };
    // Left normal of the chord; counter-clockwise short arcs have their centre on the left.
    let n = [-dy / chord, dx / chord];
    let side = if clockwise == (radius > 0.0) {
        -1.0
    } else {
        1.0
    };
    let center = [mid[0] + side * h * n[0], mid[1] + side * h * n[1]];
    let r = libm::hypot(start[0] - center[0], start[1] - center[1]);
    Ok(PlaneArc {
        center,
        r1: r,
        r2: r,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    const MM: ArcTolerances = ArcTolerances {
        center_abs: 0.028_284_271_247_461_9,
        radius: 0.00127,
    };

    #[test]
    fn linuxcnc_small_metric_case() {
        let bad = 25.0 - 0.0101 * core::f64::consts::SQRT_2;
        let err = center_format([0.0, 0.0], [50.0, 0.0], [bad, 0.0], MM, ('X', 'Y')).unwrap_err();
        assert_eq!(err.0, Code::ArcRadius);
        assert!(
            err.1
                .ends_with("r1=24.9857 r2=25.0143 abs_err=0.02857 rel_err=0.1142%"),
            "{}",
            err.1
        );
        let good = 25.0 - 0.0099 * core::f64::consts::SQRT_2;
        assert!(center_format([0.0, 0.0], [50.0, 0.0], [good, 0.0], MM, ('X', 'Y')).is_ok());
    }

    #[test]
    fn radius_format_picks_the_side() {
        // Quarter circle from (1,0) to (0,1): G3 R1 has its centre at the origin.
        let a = radius_format([1.0, 0.0], [0.0, 1.0], 1.0, false, MM).unwrap();
        assert!(a.center[0].abs() < 1e-12 && a.center[1].abs() < 1e-12);
        // G2 R1 between the same points: centre at (1,1).
        let a = radius_format([1.0, 0.0], [0.0, 1.0], 1.0, true, MM).unwrap();
        assert!((a.center[0] - 1.0).abs() < 1e-12 && (a.center[1] - 1.0).abs() < 1e-12);
        // Negative R: the long way, other side.
        let a = radius_format([1.0, 0.0], [0.0, 1.0], -1.0, false, MM).unwrap();
        assert!((a.center[0] - 1.0).abs() < 1e-12);
        assert_eq!(
            radius_format([0.0, 0.0], [3.0, 0.0], 1.0, true, MM)
                .unwrap_err()
                .0,
            Code::ArcGeometry
        );
    }
}
