//! The program being written: its lines, the modal state the generator tracks (position,
//! units, distance mode, plane, motion code, feed), and the motion-time estimate that sizes
//! the moves.

use super::controls::TimedControl;
use super::{Feature, PROGRAM_LINES};
use crate::cam::CamDialect;
use crate::rng::Span;
use crate::words::{Plane, coordinate_decimals, mm_per_unit, num};
use contour_machine::Machine;
use std::fmt::Write as _;

/// Shortest and longest segment, mm.
pub(super) const SEGMENT_MM: Span = Span { lo: 0.01, hi: 50.0 };
/// Longest estimated time of one move, s.
const LONGEST_MOVE_S: f64 = 0.25;
/// Shortest time per move the budget shrinks the moves to, s.
const SHORTEST_MOVE_S: f64 = 0.002;
/// Half-size of the box the moves stay in around the origin, mm.
pub(super) const BOX_MM: f64 = 150.0;

/// The slowest axis's limits: what the time estimate assumes along any direction.
#[derive(Debug, Clone, Copy)]
pub(super) struct Slowest {
    /// Feed velocity, mm/s.
    pub(super) velocity_mm_s: f64,
    /// Rapid velocity, mm/s.
    pub(super) rapid_mm_s: f64,
    /// Acceleration, mm/s².
    pub(super) acceleration_mm_s2: f64,
    /// Jerk, mm/s³.
    pub(super) jerk_mm_s3: f64,
}

/// Euclidean distance, mm.
pub(crate) fn dist(a: [f64; 3], b: [f64; 3]) -> f64 {
    ((a[0] - b[0]).powi(2) + (a[1] - b[1]).powi(2) + (a[2] - b[2]).powi(2)).sqrt()
}

/// A finished program.
pub(super) struct Written {
    /// The text.
    pub(super) text: String,
    /// Its code lines (not comments, not the dialect's start and end markers).
    pub(super) code_lines: usize,
}

/// The program being written.
pub(super) struct Writer {
    /// The dialect.
    pub(super) dialect: CamDialect,
    /// The code lines written so far (header included).
    lines: Vec<String>,
    /// Position after the last move, machine mm (what the interpreter computes).
    pub(super) pos_mm: [f64; 3],
    /// Unit direction at the end of the last move (zero before the first).
    pub(super) dir: [f64; 3],
    /// G20 (or inch) active.
    pub(super) inch: bool,
    /// G91 active.
    pub(super) incremental: bool,
    /// The active plane.
    pub(super) plane: Plane,
    /// The motion code in force ("G0", "G1", "G2", "G3", "BSPLINE"), `None` after other curves.
    pub(super) motion: Option<&'static str>,
    /// The programmed feed, mm/s (0 before the first F).
    pub(super) feed_mm_s: f64,
    /// Inverse-time feed (G93) active.
    pub(super) inverse_time: bool,
    /// The slowest axis.
    pub(super) slowest: Slowest,
    /// Estimated motion time so far, s.
    pub(super) estimate_s: f64,
    /// Motion-time budget of the program, s.
    budget_s: f64,
    /// Code lines the program aims at.
    pub(super) target_lines: usize,
    /// What the program contains so far.
    pub(super) features: Vec<Feature>,
    /// Header comment lines.
    comments: Vec<String>,
    /// The seed (names the Siemens program).
    seed: u64,
    /// The next feed move states the feed (F).
    pub(super) feed_pending: bool,
    /// The line that selects the path-control mode in force (restored after exact stops).
    pub(super) path_line: String,
    /// BRISK active (Siemens).
    pub(super) brisk: bool,
}

impl Writer {
    /// A program for `machine` in `dialect` aiming at `target_lines` code lines and
    /// `budget_s` of motion; the header (dialect start, units, modes, spindle) is written.
    pub(super) fn new(
        dialect: CamDialect,
        machine: &Machine,
        seed: u64,
        budget_s: f64,
        target_lines: usize,
    ) -> Writer {
        let axes = [machine.axes.x, machine.axes.y, machine.axes.z];
        let least = |f: fn(&contour_machine::AxisLimits) -> f64| {
            axes.iter().map(f).fold(f64::INFINITY, f64::min)
        };
        let slowest = Slowest {
            velocity_mm_s: least(|a| a.max_velocity_mm_s),
            rapid_mm_s: least(|a| a.max_rapid_mm_s),
            acceleration_mm_s2: least(|a| a.max_acceleration_mm_s2),
            jerk_mm_s3: least(|a| a.max_jerk_mm_s3),
        };
        let mut w = Writer {
            dialect,
            lines: Vec::new(),
            pos_mm: [0.0; 3],
            dir: [0.0; 3],
            inch: false,
            incremental: false,
            plane: Plane::Xy,
            motion: None,
            feed_mm_s: 0.0,
            inverse_time: false,
            slowest,
            estimate_s: 0.0,
            budget_s,
            target_lines,
            features: Vec::new(),
            comments: vec![format!(
                "contour-samples campaign --seed {seed}: {} program, machine {}",
                dialect.name(),
                machine.name
            )],
            seed,
            feed_pending: false,
            path_line: String::from("G64"),
            brisk: false,
        };
        match dialect {
            CamDialect::LinuxCnc => w.line("G21 G90 G17 G94 G40 G49"),
            CamDialect::Fanuc => w.line("G21 G90 G17 G94 G40 G49 G80"),
            CamDialect::Siemens => w.line("G71 G90 G17 G94 SOFT DYNNORM"),
        }
        w.line("S12000 M3");
        w
    }

    /// Appends a code line.
    pub(super) fn line(&mut self, text: &str) {
        self.lines.push(text.to_owned());
    }

    /// Code lines left before the target (at least 1 while below it).
    pub(super) fn lines_left(&self) -> usize {
        self.target_lines.saturating_sub(self.lines.len())
    }

    /// Records a feature.
    pub(super) fn has(&mut self, f: Feature) {
        self.features.push(f);
    }

    /// Decimals of a coordinate in the active units.
    pub(super) fn decimals(&self) -> usize {
        coordinate_decimals(self.inch)
    }

    /// Millimetres per program unit.
    pub(super) fn unit_mm(&self) -> f64 {
        mm_per_unit(self.inch)
    }

    /// A length in program units, as written.
    pub(super) fn len_word(&self, mm: f64) -> String {
        num(mm / self.unit_mm(), self.decimals())
    }

    /// A feed in program units per minute, as written (F words).
    pub(super) fn feed_word(&self, mm_s: f64) -> String {
        num(mm_s * 60.0 / self.unit_mm(), 2)
    }

    /// The value written for axis `i` to reach `target_mm` (absolute or incremental, rounded)
    /// and the machine position that results.
    fn axis_word(&self, i: usize, target_mm: f64) -> (String, f64) {
        let unit = self.unit_mm();
        let scale = 10f64.powi(self.decimals() as i32);
        let base = if self.incremental {
            self.pos_mm[i]
        } else {
            0.0
        };
        let value = ((target_mm - base) / unit * scale).round() / scale;
        (num(value, self.decimals()), base + value * unit)
    }

    /// Axis words reaching `target_mm` (every axis when `all`, else those that change) and
    /// the position reached; empty words when nothing would move.
    pub(super) fn axis_words(&self, target_mm: [f64; 3], all: bool) -> (String, [f64; 3]) {
        let mut words = String::new();
        let mut reached = self.pos_mm;
        for (i, letter) in ["X", "Y", "Z"].iter().enumerate() {
            let (word, at) = self.axis_word(i, target_mm[i]);
            let moves = (at - self.pos_mm[i]).abs() > 1e-12;
            if all || moves {
                let _ = write!(words, " {letter}{word}");
                reached[i] = if moves { at } else { self.pos_mm[i] };
            }
        }
        (words.trim_start().to_owned(), reached)
    }

    /// Absolute axis words of a point (for curves, which are written under G90), and the
    /// point the interpreter reads.
    pub(super) fn absolute_words(&self, p_mm: [f64; 3]) -> (String, [f64; 3]) {
        let unit = self.unit_mm();
        let scale = 10f64.powi(self.decimals() as i32);
        let mut words = String::new();
        let mut at = [0.0; 3];
        for (i, letter) in ["X", "Y", "Z"].iter().enumerate() {
            let value = (p_mm[i] / unit * scale).round() / scale;
            let _ = write!(words, " {letter}{}", num(value, self.decimals()));
            at[i] = value * unit;
        }
        (words.trim_start().to_owned(), at)
    }

    /// The motion code to write for `code`: empty when it is in force.
    pub(super) fn motion_code(&mut self, code: &'static str) -> String {
        if self.motion == Some(code) {
            String::new()
        } else {
            self.motion = Some(code);
            format!("{code} ")
        }
    }

    /// Moves the tracked position to `to_mm` along `dir_end` (unit tangent at the end).
    pub(super) fn moved(&mut self, to_mm: [f64; 3], dir_end: [f64; 3]) {
        self.pos_mm = to_mm;
        self.dir = dir_end;
    }

    /// The path speed the estimate assumes on a move at the programmed feed, mm/s.
    pub(super) fn speed_mm_s(&self, rapid: bool) -> f64 {
        if rapid {
            self.slowest.rapid_mm_s
        } else {
            self.feed_mm_s.min(self.slowest.velocity_mm_s).max(1e-3)
        }
    }

    /// The speed reachable within `len_mm` from rest (jerk- and acceleration-limited).
    fn reachable_mm_s(&self, len_mm: f64) -> f64 {
        let s = &self.slowest;
        (s.acceleration_mm_s2 * len_mm)
            .sqrt()
            .min((s.jerk_mm_s3 * len_mm * len_mm / 4.0).cbrt())
    }

    /// Time to ramp from rest to `v_mm_s` on the slowest axis, s.
    fn ramp_s(&self, v_mm_s: f64) -> f64 {
        let s = &self.slowest;
        if v_mm_s >= s.acceleration_mm_s2.powi(2) / s.jerk_mm_s3 {
            v_mm_s / s.acceleration_mm_s2 + s.acceleration_mm_s2 / s.jerk_mm_s3
        } else {
            2.0 * (v_mm_s / s.jerk_mm_s3).sqrt()
        }
    }

    /// Adds a move of `len_mm` at up to `speed_mm_s` after a turn of `turn_rad` (a stop costs
    /// a ramp down and up, a straight junction nothing) to the estimate.
    pub(super) fn estimate(&mut self, len_mm: f64, speed_mm_s: f64, turn_rad: f64) {
        let v = speed_mm_s.min(self.reachable_mm_s(len_mm)).max(1e-3);
        let share = (turn_rad / std::f64::consts::FRAC_PI_2).clamp(0.0, 1.0);
        self.estimate_s += len_mm / v + share * self.ramp_s(v);
    }

    /// Adds a curve of `len_mm` whose tightest radius is about `radius_mm` to the estimate:
    /// the centripetal acceleration and jerk hold the speed to half of `sqrt(a·r)` and
    /// `cbrt(j·r²)` (the planner shares the limits between the tangential and the normal
    /// terms).
    pub(super) fn estimate_curve(&mut self, len_mm: f64, radius_mm: f64, turn_rad: f64) {
        let s = self.slowest;
        let speed = self
            .speed_mm_s(false)
            .min(0.5 * (s.acceleration_mm_s2 * radius_mm).sqrt())
            .min(0.5 * (s.jerk_mm_s3 * radius_mm * radius_mm).cbrt());
        self.estimate(len_mm, speed, turn_rad);
    }

    /// Adds a stop (exact stop, dwell, event) at the current speed to the estimate.
    pub(super) fn estimate_stop(&mut self) {
        let v = self.speed_mm_s(false);
        self.estimate_s += self.ramp_s(v);
    }

    /// The longest move the budget leaves at `speed_mm_s`, within [`SEGMENT_MM`].
    pub(super) fn longest_mm(&self, speed_mm_s: f64) -> f64 {
        let left_s = (self.budget_s - self.estimate_s) / self.lines_left().max(1) as f64;
        let t = left_s.clamp(SHORTEST_MOVE_S, LONGEST_MOVE_S);
        (speed_mm_s * t).clamp(SEGMENT_MM.lo, SEGMENT_MM.hi)
    }

    /// The finished program: dialect start, comments, code lines, end.
    pub(super) fn finish(mut self, controls: &[TimedControl]) -> Written {
        if !controls.is_empty() {
            let list: Vec<String> = controls.iter().map(ToString::to_string).collect();
            self.comments.push(format!(
                "controls the campaign test applies: {}",
                list.join(", ")
            ));
        }
        self.line("M5");
        match self.dialect {
            CamDialect::LinuxCnc => self.line("M2"),
            CamDialect::Fanuc | CamDialect::Siemens => self.line("M30"),
        }
        let mut out = String::new();
        match self.dialect {
            CamDialect::Fanuc => {
                out.push_str("%\nO1000\n");
            }
            CamDialect::Siemens => {
                let _ = writeln!(out, "%_N_CAMPAIGN_{}_MPF\n;$PATH=/_N_MPF_DIR", self.seed);
            }
            CamDialect::LinuxCnc => {}
        }
        for c in &self.comments {
            let c = match self.dialect {
                CamDialect::Siemens => format!("; {c}"),
                _ => format!("({})", c.replace(['(', ')'], "")),
            };
            out.push_str(&c);
            out.push('\n');
        }
        for l in &self.lines {
            out.push_str(l);
            out.push('\n');
        }
        if self.dialect == CamDialect::Fanuc {
            out.push_str("%\n");
        }
        Written {
            text: out,
            code_lines: self.lines.len(),
        }
    }

    /// True when the lines written reach the target, or the estimate the budget (once the
    /// program has its fewest lines).
    pub(super) fn full(&self) -> bool {
        let lines = self.lines.len() + 2;
        lines >= self.target_lines.max(*PROGRAM_LINES.start())
            || lines >= *PROGRAM_LINES.start() && self.estimate_s >= self.budget_s
    }
}
