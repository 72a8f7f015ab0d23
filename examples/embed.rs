//! Embedding contour in a controller: G-code text in, axis setpoints at `t = k·T` out.
//!
//! The [`Kernel`] reads the program, blends its corners and plans it exactly as
//! `contour simulate` does, into a ring of pieces; its [`contour::Cycle`] samples the ring
//! once per cycle. A controller calls `plan_ahead` on an ordinary thread and `step` in its
//! real-time loop; here both run in turn on one thread. One second in, the feed override
//! drops to 50 %.
//!
//! Run with `cargo run --example embed` (`tests/embed.rs` checks its output).

use contour::Kernel;
use contour::machine::Machine;
use std::error::Error;
use std::io::Write;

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
    run(&mut std::io::stdout().lock())
}

/// Runs [`PROGRAM`] and writes every 2000th setpoint (0.25 s) and the last one to `out`.
pub fn run(out: &mut dyn Write) -> Result<(), Box<dyn Error>> {
    let machine = Machine::builtin(); // or Machine::load("machine.toml")?
    let (mut kernel, mut cycle) = Kernel::new(&machine, 256)?;
    kernel.push_program(PROGRAM, None)?;
    kernel.finish();
    let controls = kernel.controls(); // for any thread: override, hold, resume, abort

    writeln!(out, "     t s      x mm      y mm    v mm/s  line")?;
    for k in 0.. {
        kernel.plan_ahead()?; // the planning thread's job: keep the ring filled
        let setpoint = cycle.step(k); // the real-time loop's job: one setpoint per cycle
        let t = k as f64 * cycle.period_s();
        if k % 2000 == 0 || setpoint.is_end() {
            let [x, y, ..] = setpoint.sample.position;
            let (v, line) = (setpoint.sample.speed_mm_s, setpoint.sample.line);
            writeln!(out, "{t:8.3} {x:9.4} {y:9.4} {v:9.3} {line:5}")?;
        }
        if k == 8000 {
            // Acts on what is not queued yet; the speed then falls within the jerk limit.
            controls.set_feed_override(0.5);
            writeln!(out, "   -- feed override 50 % --")?;
        }
        if setpoint.is_end() {
            writeln!(out, "end at {t:.4} s, line {}", controls.executing_line())?;
            break;
        }
    }
    Ok(())
}
