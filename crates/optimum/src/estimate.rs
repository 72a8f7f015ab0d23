//! Rough speeds that only decide where the grid nodes go: an upper estimate of the optimal
//! speed at a point of the path and the speed reachable from rest within a distance.

use contour_geom::AXES;

use crate::limits::SegmentLimits;
use crate::node::{Side, TINY};

/// Upper estimate of the optimal path speed on `side`, mm/s: the smallest of `sqrt(b_cap)`
/// (feed, axis velocities, chord error; `b_cap` in mm²/s²), the centripetal caps
/// `sqrt(A_i / |K_i|)` and, under SOFT, the curvature-rate caps `cbrt(J_i / |K'_i|)`.
pub fn speed_estimate(side: &Side, b_cap: f64, lim: &SegmentLimits) -> f64 {
    let mut v = b_cap.sqrt();
    for i in 0..AXES {
        let (k, k3) = (side.d2[i].abs(), side.d3[i].abs());
        if k > TINY {
            v = v.min((lim.acceleration_mm_s2[i] / k).sqrt());
        }
        if lim.soft && k3 > TINY {
            v = v.min((lim.jerk_mm_s3[i] / k3).cbrt());
        }
    }
    v
}

/// Tangential acceleration (mm/s²) and jerk (mm/s³) limits along `side`'s tangent: the
/// smallest `A_i / |T_i|` and `J_i / |T_i|` (jerk infinite under BRISK).
pub fn tangential_limits(side: &Side, lim: &SegmentLimits) -> TangentialLimits {
    let mut out = TangentialLimits {
        acceleration_mm_s2: f64::INFINITY,
        jerk_mm_s3: f64::INFINITY,
    };
    for i in 0..AXES {
        let t = side.d1[i].abs();
        if t > TINY {
            out.acceleration_mm_s2 = out.acceleration_mm_s2.min(lim.acceleration_mm_s2[i] / t);
            if lim.soft {
                out.jerk_mm_s3 = out.jerk_mm_s3.min(lim.jerk_mm_s3[i] / t);
            }
        }
    }
    out
}

/// Path acceleration and jerk limits along a tangent.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct TangentialLimits {
    /// mm/s².
    pub acceleration_mm_s2: f64,
    /// mm/s³ (infinite under BRISK).
    pub jerk_mm_s3: f64,
}

/// Highest speed (mm/s) a straight jerk-limited motion reaches from rest within `d_mm`, with
/// zero acceleration at the end, under `lim`: `cbrt(d² J)` while that stays below `A²/J`,
/// the S-curve with a constant-acceleration phase beyond; `sqrt(2 A d)` without a jerk limit.
pub fn ramp_speed(d_mm: f64, lim: &TangentialLimits) -> f64 {
    let (a, j) = (lim.acceleration_mm_s2, lim.jerk_mm_s3);
    let d = d_mm.max(0.0);
    if !j.is_finite() {
        return (2.0 * a * d).sqrt();
    }
    let v = (d * d * j).cbrt();
    if v <= a * a / j {
        return v;
    }
    // d = v (v/A + A/J) / 2.
    let r = a / j;
    0.5 * a * (-r + (r * r + 8.0 * d / a).sqrt())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn ramp_is_continuous_at_the_knee_and_reaches_the_distance() {
        let lim = TangentialLimits {
            acceleration_mm_s2: 2000.0,
            jerk_mm_s3: 50_000.0,
        };
        let d_knee = 2000.0f64.powi(3) / 50_000.0f64.powi(2);
        let below = ramp_speed(d_knee * (1.0 - 1e-9), &lim);
        let above = ramp_speed(d_knee * (1.0 + 1e-9), &lim);
        assert!((below - above).abs() < 1e-5 * below, "{below} {above}");
        // The distance of the S-curve to v is v (v/A + A/J) / 2.
        let v = ramp_speed(50.0, &lim);
        let d = v * (v / 2000.0 + 2000.0 / 50_000.0) / 2.0;
        assert!((d - 50.0).abs() < 1e-9, "{d}");
    }
}
