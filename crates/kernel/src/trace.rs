//! The trace CSV of `contour simulate --trace`: `t,x,y,z,v,line` (with `a,b,c` after `z` on
//! machines with rotary axes), numbers in Rust's shortest round-trip form.

use contour_plan::Sample;
use std::fmt;

/// The header line, with its `\n`.
pub fn trace_header(rotary: bool) -> &'static str {
    if rotary {
        "t,x,y,z,a,b,c,v,line\n"
    } else {
        "t,x,y,z,v,line\n"
    }
}

/// Writes the row of the setpoint `sample` at `t_s`, with its `\n`, exactly as
/// `contour simulate --trace` writes it. Writing into a fixed buffer allocates nothing.
pub fn write_trace_row<W: fmt::Write>(
    w: &mut W,
    t_s: f64,
    sample: &Sample,
    rotary: bool,
) -> fmt::Result {
    let axes = if rotary { 6 } else { 3 };
    write!(w, "{t_s}")?;
    for x in &sample.position[..axes] {
        write!(w, ",{x}")?;
    }
    writeln!(w, ",{},{}", sample.speed_mm_s, sample.line)
}
