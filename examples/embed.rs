//! Embedding contour in a controller: G-code text in, axis setpoints at `t = k·T` out.
//!
//! The program is interpreted block by block, the streaming path builder blends its corners,
//! the lookahead planner turns the path into time-parameterised pieces, and each piece is
//! sampled at the interpolation period as the real-time loop of `contour run` samples it.
//! One second in, the feed override drops to 50 %.
//!
//! Run with `cargo run --example embed`.

use std::error::Error;

use contour::gcode::{Dialect, Output, Program, Severity};
use contour::machine::{DynamicsMode, Machine};
use contour::plan::ceiling::{DynamicsTable, MachineLimits};
use contour::plan::lookahead::Planner;
use contour::plan::offline::Input;
use contour::plan::stream::StreamBuilder;
use contour::plan::{Limits, Piece};

/// A 40 mm square with one rounded corner, at F3000 (mm/min), corners blended within 0.01 mm.
const PROGRAM: &str = "\
G21 G90 G17 G64 P0.01 F3000
G1 X40
G1 X40 Y20
G3 X20 Y40 I-20 J0
G1 X0 Y40
G1 X0 Y0
M2
";

fn main() -> Result<(), Box<dyn Error>> {
    let machine = Machine::builtin(); // or Machine::load("machine.toml")?
    let limits = machine_limits(&machine);
    let period_s = limits.period_s;
    let window = machine.interpolator.lookahead_blocks as usize;
    let mut planner = Planner::new(limits, window);

    let config = machine.interp_config();
    let mut program = Program::new(PROGRAM.as_bytes(), Dialect::LinuxCnc, config);
    let mut builder = StreamBuilder::new();
    let mut read_all = false;
    // The next planner input: reads blocks until the builder has a final one.
    let mut next_input = move || -> Result<Option<Input>, Box<dyn Error>> {
        loop {
            if let Some(input) = builder.pop() {
                return Ok(Some(input));
            }
            if read_all {
                return Ok(None);
            }
            match program.next() {
                Some(Output::Command(c)) => builder
                    .command(&c, machine.gcode.arc_radius_tolerance_mm)
                    .map_err(|e| format!("line {}: {:?}", e.line, e.error))?,
                Some(Output::Diagnostic(d)) if d.severity == Severity::Error => {
                    return Err(d.to_string().into());
                }
                Some(Output::Diagnostic(warning)) => eprintln!("{warning}"),
                None => {
                    builder.finish();
                    read_all = true;
                }
            }
        }
    };

    println!("     t s      x mm      y mm    v mm/s  line");
    let mut k: u64 = 0; // the cycle: t = k·T, never accumulated
    let mut last: Option<Piece> = None;
    loop {
        // Keep the lookahead window full, then take the next piece of the feed profile.
        while planner.wants_input() {
            match next_input()? {
                Some(Input::Segment(s)) => planner.push_segment(s).map_err(|e| format!("{e:?}"))?,
                Some(Input::Stop) => planner.push_stop(),
                Some(Input::Dwell(seconds)) => planner.push_dwell(seconds),
                None => planner.finish(),
            }
        }
        let Some(piece) = planner.next_piece() else {
            break; // the program has ended and the machine is at rest
        };
        // Every cycle inside the piece. A controller hands the pieces to its real-time loop
        // instead (`contour-interp`'s `Feeder` and `Sampler` do this with a wait-free ring).
        while (k as f64) * period_s < piece.t1_s {
            let t = k as f64 * period_s;
            let s = piece.sample(t);
            if k.is_multiple_of(2000) {
                let [x, y, ..] = s.position;
                println!("{t:8.3} {x:9.4} {y:9.4} {:9.3} {:5}", s.speed_mm_s, s.line);
            }
            if k == 8000 {
                // Acts on what is not planned yet (here: once the piece being sampled, a
                // cruise up the Y side, ends); the speed then falls within the jerk limit.
                planner.set_override(0.5);
                println!("   -- feed override 50 % --");
            }
            k += 1;
        }
        last = Some(piece);
    }
    if let Some(piece) = last {
        // The first cycle after the end lands exactly on the programmed end point.
        let t = k as f64 * period_s;
        println!("end at {t:.4} s: {:?}", &piece.sample(t).position[..3]);
    }
    Ok(())
}

/// The planner's view of a machine: per-axis limits in X Y Z A B C order (zero for an axis
/// the machine lacks), dynamics factors, period and chord tolerance.
fn machine_limits(m: &Machine) -> MachineLimits {
    let (x, y, z) = (Some(m.axes.x), Some(m.axes.y), Some(m.axes.z));
    let axes = [x, y, z, m.axes.a, m.axes.b, m.axes.c];
    let mut l = Limits {
        velocity: [0.0; 6],
        rapid: [0.0; 6],
        acceleration: [0.0; 6],
        jerk: [0.0; 6],
    };
    for (i, axis) in axes.into_iter().enumerate() {
        let Some(axis) = axis else { continue };
        l.velocity[i] = axis.max_velocity_mm_s;
        l.rapid[i] = axis.max_rapid_mm_s;
        l.acceleration[i] = axis.max_acceleration_mm_s2;
        l.jerk[i] = axis.max_jerk_mm_s3;
    }
    let mut dynamics = DynamicsTable::default();
    for (slot, mode) in dynamics.factors.iter_mut().zip(DynamicsMode::ALL) {
        let f = m.dynamics.factors(mode);
        *slot = (f.acceleration, f.jerk);
    }
    MachineLimits {
        limits: l,
        dynamics,
        period_s: f64::from(m.interpolator.period_us) * 1e-6,
        chord_mm: m.tolerance.chord_mm,
    }
}
