//! Per-axis velocity, acceleration and jerk of a trace by finite differences (the stencils of
//! `contour_plan::verify`, as divided differences so that a gap in a recorded trace does not
//! fake a spike), and the places where they reach the machine's limits.

use contour_plan::Limits;

/// One derivative of every axis at a series of times.
#[derive(Default)]
pub struct Series {
    /// Times, s.
    pub t_s: Vec<f64>,
    /// Values per axis (mm/s, mm/s², mm/s³; degrees for A B C).
    pub value: Vec<[f64; 6]>,
}

/// Velocity, acceleration and jerk of a trace.
pub struct Kinematics {
    /// `(x[k] − x[k−1]) / Δt`, at the midpoints of the samples.
    pub velocity: Series,
    /// Differences of the velocity, at the inner samples.
    pub acceleration: Series,
    /// Differences of the acceleration, at the midpoints again.
    pub jerk: Series,
}

/// Divided differences of `value` at times `t_s`: the derivative at the midpoints.
fn differences(t_s: &[f64], value: &[[f64; 6]]) -> Series {
    let mut out = Series::default();
    for k in 1..t_s.len().min(value.len()) {
        let dt = t_s[k] - t_s[k - 1];
        if dt <= 0.0 {
            continue;
        }
        let mut d = [0.0; 6];
        for (i, d) in d.iter_mut().enumerate() {
            *d = (value[k][i] - value[k - 1][i]) / dt;
        }
        out.t_s.push(0.5 * (t_s[k] + t_s[k - 1]));
        out.value.push(d);
    }
    out
}

impl Kinematics {
    /// Differences of the positions `position` sampled at `t_s`.
    pub fn of(t_s: &[f64], position: &[[f64; 6]]) -> Kinematics {
        let velocity = differences(t_s, position);
        let acceleration = differences(&velocity.t_s, &velocity.value);
        let jerk = differences(&acceleration.t_s, &acceleration.value);
        Kinematics {
            velocity,
            acceleration,
            jerk,
        }
    }
}

/// Which limit a [`Marker`] shows.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Quantity {
    /// Axis velocity.
    Velocity,
    /// Axis acceleration.
    Acceleration,
    /// Axis jerk.
    Jerk,
}

/// A place where an axis reaches its limit.
#[derive(Debug, Clone, Copy)]
pub struct Marker {
    /// Start of the stretch at the limit, s.
    pub t_s: f64,
    /// The axis (0..6 = X Y Z A B C).
    pub axis: usize,
    /// The limit.
    pub quantity: Quantity,
}

/// A derivative counts as at its limit from this share of the limit on.
pub const BINDING_SHARE: f64 = 0.99;

/// One marker at the start of every stretch where `|value| ≥ share · limit` on an axis of
/// `axes`.
fn at_limit(
    s: &Series,
    limit: &[f64; 6],
    axes: usize,
    quantity: Quantity,
    share: f64,
) -> Vec<Marker> {
    let mut out = Vec::new();
    for (axis, &limit) in limit.iter().enumerate().take(axes) {
        if limit <= 0.0 {
            continue;
        }
        let mut inside = false;
        for (t, v) in s.t_s.iter().zip(&s.value) {
            let now = v[axis].abs() >= share * limit;
            if now && !inside {
                out.push(Marker {
                    t_s: *t,
                    axis,
                    quantity,
                });
            }
            inside = now;
        }
    }
    out.sort_by(|a, b| a.t_s.total_cmp(&b.t_s));
    out
}

impl Kinematics {
    /// Where velocity, acceleration or jerk of an axis of `axes` reaches [`BINDING_SHARE`]
    /// of its limit in `limits`, in time order per quantity.
    pub fn binding(&self, limits: &Limits, axes: usize) -> Vec<Marker> {
        let mut out = at_limit(
            &self.velocity,
            &limits.velocity,
            axes,
            Quantity::Velocity,
            BINDING_SHARE,
        );
        out.extend(at_limit(
            &self.acceleration,
            &limits.acceleration,
            axes,
            Quantity::Acceleration,
            BINDING_SHARE,
        ));
        out.extend(at_limit(
            &self.jerk,
            &limits.jerk,
            axes,
            Quantity::Jerk,
            BINDING_SHARE,
        ));
        out
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// x = t³ at T = 1 ms: velocity 3t² at midpoints (to rounding), acceleration 6t, jerk 6.
    #[test]
    fn differences_of_a_cubic() {
        let t: Vec<f64> = (0..50).map(|k| k as f64 * 1e-3).collect();
        let x: Vec<[f64; 6]> = t
            .iter()
            .map(|t| [t * t * t, 0.0, 0.0, 0.0, 0.0, 0.0])
            .collect();
        let k = Kinematics::of(&t, &x);
        assert_eq!(k.velocity.t_s.len(), 49);
        assert_eq!(k.jerk.t_s.len(), 47);
        for j in &k.jerk.value {
            assert!((j[0] - 6.0).abs() < 1e-3, "jerk {}", j[0]);
        }
        let (ta, a) = (k.acceleration.t_s[10], k.acceleration.value[10][0]);
        assert!((a - 6.0 * ta).abs() < 1e-6, "acceleration {a} at {ta}");
    }

    /// A ramp to 100 mm/s with a limit of 100 mm/s binds once, where it reaches 99 mm/s.
    #[test]
    fn one_marker_per_stretch_at_the_limit() {
        let s = Series {
            t_s: (0..=10).map(f64::from).collect(),
            value: [
                0.0, 50.0, 99.5, 100.0, 100.0, 60.0, 0.0, -99.9, -10.0, 0.0, 0.0,
            ]
            .iter()
            .map(|v| [*v, 0.0, 0.0, 0.0, 0.0, 0.0])
            .collect(),
        };
        let m = at_limit(&s, &[100.0; 6], 3, Quantity::Velocity, BINDING_SHARE);
        let times: Vec<f64> = m.iter().map(|m| m.t_s).collect();
        assert_eq!(times, vec![2.0, 7.0]);
        assert!(m.iter().all(|m| m.axis == 0));
    }
}
