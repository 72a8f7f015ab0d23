//! The simulated axis consumer of contour: what a drive would do with the setpoints.
//!
//! The interpolator publishes one [`Setpoint`] per cycle over iceoryx2 (`contour-ipc`); the
//! `contour axis-sim` process receives them and feeds them to an [`AxisSim`], which
//!
//! - drives one [`ServoAxis`] per axis at the machine period: a cascaded P position loop and
//!   PI velocity loop with velocity and acceleration feed-forward, on an inertia with viscous
//!   and Coulomb friction ([`ServoParams`] documents the model and its defaults);
//! - records the following error per axis (commanded minus actual position, max and RMS);
//! - checks the stream: sequence continuity (gaps, duplicates or backward steps), the
//!   commanded per-axis velocity and acceleration (the setpoint's `vel` and `acc` fields)
//!   against the machine limits, and setpoints that arrive late.
//!
//! The crate does no I/O: the transport loop and the printing live in the CLI.
#![forbid(unsafe_code)]

use contour_ipc::{AXES, FLAG_END_OF_PROGRAM, Setpoint};

/// A limit ratio above `1 + LIMIT_SLACK` counts as a violation (rounding of the planner's
/// exact landings stays far below it).
pub const LIMIT_SLACK: f64 = 1e-6;

/// Parameters of one servo axis: the machine file's `[servo]` section (its doc lists the
/// keys, units and defaults).
pub use contour_machine::ServoParams;

/// One simulated servo axis (state in SI units).
///
/// Units are SI on the plant side (kg, N, s); positions arrive in mm (degrees for rotary
/// axes, taken numerically as mm) and are converted to m inside the model. The controller:
///
/// ```text
/// v_cmd = v_ref + kp · (p_ref − p)                                   position loop (P)
/// e_v   = v_cmd − v
/// F     = m · (kv · e_v + kv / ti · ∫e_v dt + a_ref)                  velocity loop (PI) + acc FF
/// m · dv/dt = clamp(F, ±force_limit) − b · v − fc · sign(v)           plant
/// ```
///
/// with sticking at rest while the drive force stays within the Coulomb friction. The
/// integrator stops while the force saturates (anti-windup). The plant is integrated once per
/// period with semi-implicit Euler (velocity first, then position).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ServoAxis {
    params: ServoParams,
    /// Actual position, m.
    pos_m: f64,
    /// Actual velocity, m/s.
    vel_m_s: f64,
    /// Integral of the velocity error, m.
    integral_m: f64,
}

impl ServoAxis {
    /// An axis at rest at `pos_mm`.
    pub fn new(params: ServoParams, pos_mm: f64) -> ServoAxis {
        ServoAxis {
            params,
            pos_m: pos_mm * 1e-3,
            vel_m_s: 0.0,
            integral_m: 0.0,
        }
    }

    /// The actual position, mm.
    pub fn position_mm(&self) -> f64 {
        self.pos_m * 1e3
    }

    /// The actual velocity, mm/s.
    pub fn velocity_mm_s(&self) -> f64 {
        self.vel_m_s * 1e3
    }

    /// Applies the reference (`pos_mm`, `vel_mm_s`, `acc_mm_s2`) of one cycle, returns the
    /// following error at the start of the cycle (reference minus actual position, mm) and
    /// advances the plant by `dt_s`.
    pub fn step(&mut self, pos_mm: f64, vel_mm_s: f64, acc_mm_s2: f64, dt_s: f64) -> f64 {
        let p = &self.params;
        let (p_ref, v_ref, a_ref) = (pos_mm * 1e-3, vel_mm_s * 1e-3, acc_mm_s2 * 1e-3);
        let error_m = p_ref - self.pos_m;
        let v_cmd = v_ref + p.kp_per_s * error_m;
        let e_v = v_cmd - self.vel_m_s;
        let unclamped = p.inertia_kg * (p.kv_rad_s * (e_v + self.integral_m / p.ti_s) + a_ref);
        let force = unclamped.clamp(-p.force_limit_n, p.force_limit_n);
        if force == unclamped {
            self.integral_m += e_v * dt_s;
        }
        let drive = force - p.viscous_n_s_per_m * self.vel_m_s;
        let v = self.vel_m_s;
        let v_new = if v == 0.0 {
            if drive.abs() <= p.coulomb_n {
                0.0 // sticking
            } else {
                v + (drive - p.coulomb_n * drive.signum()) / p.inertia_kg * dt_s
            }
        } else {
            let next = v + (drive - p.coulomb_n * v.signum()) / p.inertia_kg * dt_s;
            // Friction stops the axis; it never reverses it within one step.
            if next * v < 0.0 && drive.abs() <= p.coulomb_n {
                0.0
            } else {
                next
            }
        };
        self.vel_m_s = v_new;
        self.pos_m += v_new * dt_s;
        error_m * 1e3
    }
}

/// Setup of an [`AxisSim`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SimConfig {
    /// The machine period T, s (the servo runs once per setpoint at this step).
    pub period_s: f64,
    /// Axes that exist: 3 (X Y Z) or 6 (X Y Z A B C).
    pub axes: usize,
    /// Servo parameters per axis slot (X, Y, Z, A, B, C).
    pub servo: [ServoParams; AXES],
    /// Largest commanded velocity per axis (the larger of feed and rapid limits), mm/s.
    pub max_velocity: [f64; AXES],
    /// Largest commanded acceleration per axis, mm/s².
    pub max_acceleration: [f64; AXES],
    /// A setpoint counts as late when it arrives more than this after the earliest arrival
    /// seen so far relative to its commanded time, ns. Default in the CLI: 2 ms.
    pub late_after_ns: u64,
}

/// Statistics of one axis.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct AxisReport {
    /// Largest |following error|, mm.
    pub following_error_max_mm: f64,
    /// RMS following error, mm.
    pub following_error_rms_mm: f64,
    /// Largest |commanded velocity| / velocity limit.
    pub velocity_ratio: f64,
    /// Largest |commanded acceleration| / acceleration limit.
    pub acceleration_ratio: f64,
}

/// Everything an [`AxisSim`] found.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct Report {
    /// Setpoints received (duplicates included).
    pub received: u64,
    /// First and last sequence number seen.
    pub first_seq: Option<u64>,
    /// Last sequence number seen.
    pub last_seq: Option<u64>,
    /// Gaps: times the sequence number jumped forward by more than one.
    pub gaps: u64,
    /// Setpoints missing in those gaps.
    pub missing: u64,
    /// Setpoints whose sequence number did not increase (duplicates, backward steps).
    pub duplicates: u64,
    /// Setpoints that arrived late (see [`SimConfig::late_after_ns`]).
    pub late: u64,
    /// Largest lateness seen, ns.
    pub max_late_ns: u64,
    /// The end-of-program setpoint arrived.
    pub end_of_program: bool,
    /// Per-axis statistics (the first [`SimConfig::axes`] are meaningful).
    pub axes: Vec<AxisReport>,
}

impl Report {
    /// Whether some commanded velocity or acceleration exceeds its limit.
    pub fn limit_violation(&self) -> bool {
        self.axes.iter().any(|a| {
            a.velocity_ratio > 1.0 + LIMIT_SLACK || a.acceleration_ratio > 1.0 + LIMIT_SLACK
        })
    }

    /// Whether the stream had gaps or duplicates.
    pub fn discontinuous(&self) -> bool {
        self.gaps > 0 || self.duplicates > 0
    }
}

/// The simulated axes and the stream checks.
#[derive(Debug, Clone)]
pub struct AxisSim {
    config: SimConfig,
    servos: Option<[ServoAxis; AXES]>,
    sum_sq: [f64; AXES],
    stepped: u64,
    min_offset_ns: Option<i128>,
    report: Report,
}

/// Ratio of `|x|` to `limit`; a zero limit (no such axis) gives 0 at rest, infinity otherwise.
fn ratio(x: f64, limit: f64) -> f64 {
    if limit > 0.0 {
        x.abs() / limit
    } else if x == 0.0 {
        0.0
    } else {
        f64::INFINITY
    }
}

impl AxisSim {
    /// A simulation that has received nothing yet.
    pub fn new(config: SimConfig) -> AxisSim {
        AxisSim {
            config,
            servos: None,
            sum_sq: [0.0; AXES],
            stepped: 0,
            min_offset_ns: None,
            report: Report {
                axes: vec![AxisReport::default(); config.axes.min(AXES)],
                ..Report::default()
            },
        }
    }

    /// Takes one setpoint that arrived at `arrival_ns` (any monotonic clock), runs the servos
    /// one period (or, after a gap, one period per missing setpoint) and returns the following
    /// error of each axis, mm. Duplicates and backward steps are counted and do not move the
    /// servos (the error returned is then zero).
    pub fn receive(&mut self, sp: &Setpoint, arrival_ns: u64) -> [f64; AXES] {
        let r = &mut self.report;
        r.received += 1;
        r.end_of_program |= sp.flags & FLAG_END_OF_PROGRAM != 0;
        let offset = i128::from(arrival_ns) - i128::from(sp.t_ns);
        let min = self.min_offset_ns.map_or(offset, |m| m.min(offset));
        self.min_offset_ns = Some(min);
        let late = u64::try_from(offset - min).unwrap_or(u64::MAX);
        r.max_late_ns = r.max_late_ns.max(late);
        if late > self.config.late_after_ns {
            r.late += 1;
        }
        let steps = match r.last_seq {
            None => {
                r.first_seq = Some(sp.seq);
                1
            }
            Some(last) if sp.seq > last => {
                if sp.seq - last > 1 {
                    r.gaps += 1;
                    r.missing += sp.seq - last - 1;
                }
                sp.seq - last
            }
            Some(_) => {
                r.duplicates += 1;
                return [0.0; AXES];
            }
        };
        r.last_seq = Some(sp.seq);
        let params = self.config.servo;
        let servos = self.servos.get_or_insert_with(|| {
            core::array::from_fn(|ax| ServoAxis::new(params[ax], sp.pos[ax]))
        });
        let mut errors = [0.0; AXES];
        let n = self.config.axes.min(AXES);
        for _ in 0..steps {
            for ax in 0..n {
                errors[ax] =
                    servos[ax].step(sp.pos[ax], sp.vel[ax], sp.acc[ax], self.config.period_s);
            }
        }
        self.stepped += 1;
        for (ax, (a, &e)) in self.report.axes.iter_mut().zip(&errors).enumerate() {
            a.following_error_max_mm = a.following_error_max_mm.max(e.abs());
            self.sum_sq[ax] += e * e;
            a.velocity_ratio = a
                .velocity_ratio
                .max(ratio(sp.vel[ax], self.config.max_velocity[ax]));
            a.acceleration_ratio = a
                .acceleration_ratio
                .max(ratio(sp.acc[ax], self.config.max_acceleration[ax]));
        }
        errors
    }

    /// What was found so far.
    pub fn report(&self) -> Report {
        let mut r = self.report.clone();
        if self.stepped > 0 {
            for (a, s) in r.axes.iter_mut().zip(self.sum_sq) {
                a.following_error_rms_mm = (s / self.stepped as f64).sqrt();
            }
        }
        r
    }

    /// The simulated axes (after the first setpoint).
    pub fn servos(&self) -> Option<&[ServoAxis; AXES]> {
        self.servos.as_ref()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    const T: f64 = 125e-6;

    fn config() -> SimConfig {
        SimConfig {
            period_s: T,
            axes: 3,
            servo: [ServoParams::default(); AXES],
            max_velocity: [500.0; AXES],
            max_acceleration: [5000.0; AXES],
            late_after_ns: 2_000_000,
        }
    }

    fn setpoint(k: u64, pos: f64, vel: f64, acc: f64) -> Setpoint {
        Setpoint {
            seq: k,
            t_ns: k * 125_000,
            pos: [pos, 0.0, 0.0, 0.0, 0.0, 0.0],
            vel: [vel, 0.0, 0.0, 0.0, 0.0, 0.0],
            acc: [acc, 0.0, 0.0, 0.0, 0.0, 0.0],
            ..Setpoint::default()
        }
    }

    /// A rest-to-rest move with a bounded acceleration profile is tracked within microns and
    /// settles at the end.
    #[test]
    fn servo_tracks_a_move_with_feed_forward() {
        let mut sim = AxisSim::new(config());
        // Constant acceleration 2000 mm/s² for 0.1 s, then deceleration, then rest.
        let n = 800u64;
        let (mut p, mut v) = (0.0f64, 0.0f64);
        for k in 0..4 * n {
            let a = if k < n {
                2000.0
            } else if k < 2 * n {
                -2000.0
            } else {
                0.0
            };
            sim.receive(&setpoint(k, p, v, a), k * 125_000);
            p += v * T + a * T * T / 2.0;
            v += a * T;
            if k >= 2 * n {
                v = 0.0;
            }
        }
        let r = sim.report();
        assert_eq!((r.gaps, r.duplicates, r.late), (0, 0, 0));
        let x = r.axes[0];
        assert!(x.following_error_max_mm < 0.05, "{x:?}");
        assert!(x.following_error_rms_mm < x.following_error_max_mm);
        assert!((x.acceleration_ratio - 0.4).abs() < 1e-12);
        let servo = sim.servos().unwrap()[0];
        assert!(
            (servo.position_mm() - p).abs() < 1e-3,
            "{}",
            servo.position_mm()
        );
        assert!(!r.limit_violation());
    }

    /// Each axis runs with its own parameters: the same move on X and Y, Y with a ten times
    /// lower position gain and no feed-forward help from a stiff velocity loop, lags more.
    #[test]
    fn each_axis_uses_its_own_parameters() {
        let mut c = config();
        c.servo[1] = ServoParams {
            kp_per_s: 6.0,
            kv_rad_s: 60.0,
            ..ServoParams::default()
        };
        let mut sim = AxisSim::new(c);
        let (mut p, mut v) = (0.0f64, 0.0f64);
        for k in 0..1600u64 {
            let a = if k < 800 { 2000.0 } else { -2000.0 };
            let mut sp = setpoint(k, p, v, a);
            (sp.pos[1], sp.vel[1], sp.acc[1]) = (p, v, a);
            sim.receive(&sp, k * 125_000);
            p += v * T + a * T * T / 2.0;
            v += a * T;
        }
        let r = sim.report();
        let (x, y) = (r.axes[0], r.axes[1]);
        assert!(
            y.following_error_max_mm > 2.0 * x.following_error_max_mm,
            "{x:?} {y:?}"
        );
    }

    #[test]
    fn axis_at_rest_sticks() {
        let mut s = ServoAxis::new(ServoParams::default(), 5.0);
        for _ in 0..1000 {
            assert_eq!(s.step(5.0, 0.0, 0.0, T), 0.0);
        }
        assert_eq!(s.position_mm(), 5.0);
        assert_eq!(s.velocity_mm_s(), 0.0);
    }

    #[test]
    fn gaps_duplicates_and_limits_are_reported() {
        let mut sim = AxisSim::new(config());
        for k in [0u64, 1, 2, 5, 5, 6, 4, 7] {
            sim.receive(&setpoint(k, 0.0, 0.0, 0.0), k * 125_000);
        }
        sim.receive(&setpoint(8, 0.0, 600.0, 0.0), 8 * 125_000);
        let mut end = setpoint(9, 0.0, 0.0, 0.0);
        end.flags = FLAG_END_OF_PROGRAM;
        // 3 ms late.
        sim.receive(&end, 9 * 125_000 + 3_000_000);
        let r = sim.report();
        assert_eq!((r.gaps, r.missing, r.duplicates), (1, 2, 2));
        assert_eq!((r.late, r.max_late_ns), (1, 3_000_000));
        assert!(r.end_of_program && r.discontinuous() && r.limit_violation());
        assert!((r.axes[0].velocity_ratio - 1.2).abs() < 1e-12);
        assert_eq!(
            (r.first_seq, r.last_seq, r.received),
            (Some(0), Some(9), 10)
        );
    }
}
