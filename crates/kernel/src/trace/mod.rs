//! The trace CSV of `contour simulate --trace` and `contour axis-sim --trace`, written and
//! read here and nowhere else.
//!
//! Header, then one row per interpolation cycle: `t,x,y,z[,a,b,c],v,line`, with `a,b,c`
//! after `z` on machines with rotary axes, and axis-sim's following errors
//! `ex,ey,ez[,ea,eb,ec]` appended. `t` = k·T, s; positions in machine coordinates, mm
//! (degrees for A B C); `v` the commanded path speed, mm/s; `line` the source line. Numbers
//! are in Rust's shortest round-trip form, so reading a row gives back the very `f64`s
//! written.

mod read;

pub use read::{Trace, TraceError, TraceReader, read_trace};

use contour_plan::Sample;
use std::fmt;

/// Axis names in column order (the following errors are `e` and the name).
pub const AXIS_NAMES: [&str; 6] = ["x", "y", "z", "a", "b", "c"];

/// Which columns a trace has.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct TraceLayout {
    /// Six positions (X Y Z A B C) instead of three.
    pub rotary: bool,
    /// The following error per axis follows `line` (`contour axis-sim --trace`).
    pub following_error: bool,
}

impl TraceLayout {
    /// Every layout, with its header line, at `rotary + 2 · following_error`.
    const HEADERS: [(TraceLayout, &'static str); 4] = [
        (TraceLayout::new(false, false), "t,x,y,z,v,line\n"),
        (TraceLayout::new(true, false), "t,x,y,z,a,b,c,v,line\n"),
        (TraceLayout::new(false, true), "t,x,y,z,v,line,ex,ey,ez\n"),
        (
            TraceLayout::new(true, true),
            "t,x,y,z,a,b,c,v,line,ex,ey,ez,ea,eb,ec\n",
        ),
    ];

    /// The layout with six positions when `rotary`, and following errors when
    /// `following_error`.
    pub const fn new(rotary: bool, following_error: bool) -> TraceLayout {
        TraceLayout {
            rotary,
            following_error,
        }
    }

    /// Position columns: 3 (X Y Z) or 6 (with A B C).
    pub fn axes(self) -> usize {
        if self.rotary { 6 } else { 3 }
    }

    /// Columns in a row.
    pub fn columns(self) -> usize {
        let axes = self.axes();
        3 + axes + if self.following_error { axes } else { 0 }
    }

    /// The header line, with its `\n`.
    pub fn header(self) -> &'static str {
        Self::HEADERS[usize::from(self.rotary) + 2 * usize::from(self.following_error)].1
    }

    /// The layout whose header is `line` (blanks around names ignored), if any.
    pub fn of_header(line: &str) -> Option<TraceLayout> {
        let names: Vec<&str> = line.trim().split(',').map(str::trim).collect();
        Self::HEADERS
            .iter()
            .find(|(_, h)| h.trim_end().split(',').eq(names.iter().copied()))
            .map(|(l, _)| *l)
    }
}

/// One row of a trace: the setpoint of one cycle.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct TraceRow {
    /// k·T, s.
    pub t_s: f64,
    /// X Y Z A B C, mm (degrees for A B C); the axes the layout leaves out are 0.
    pub position: [f64; 6],
    /// Commanded path speed, mm/s.
    pub speed_mm_s: f64,
    /// Source line of the block being executed.
    pub line: u32,
    /// Following error per axis, mm (degrees for A B C); 0 where the layout has none.
    pub following_error: [f64; 6],
}

impl TraceRow {
    /// The row of the setpoint `sample` at `t_s`, without following errors.
    pub fn of_sample(t_s: f64, sample: &Sample) -> TraceRow {
        TraceRow {
            t_s,
            position: sample.position,
            speed_mm_s: sample.speed_mm_s,
            line: sample.line,
            following_error: [0.0; 6],
        }
    }

    /// Writes the row in `layout`, with its `\n`. Writing into a fixed buffer allocates
    /// nothing.
    pub fn write<W: fmt::Write>(&self, w: &mut W, layout: TraceLayout) -> fmt::Result {
        let axes = layout.axes();
        write!(w, "{}", self.t_s)?;
        for x in &self.position[..axes] {
            write!(w, ",{x}")?;
        }
        write!(w, ",{},{}", self.speed_mm_s, self.line)?;
        if layout.following_error {
            for e in &self.following_error[..axes] {
                write!(w, ",{e}")?;
            }
        }
        w.write_char('\n')
    }
}

/// The header line of `contour simulate --trace`, with its `\n`.
pub fn trace_header(rotary: bool) -> &'static str {
    TraceLayout::new(rotary, false).header()
}

/// Writes the row of the setpoint `sample` at `t_s`, with its `\n`, exactly as
/// `contour simulate --trace` writes it. Writing into a fixed buffer allocates nothing.
pub fn write_trace_row<W: fmt::Write>(
    w: &mut W,
    t_s: f64,
    sample: &Sample,
    rotary: bool,
) -> fmt::Result {
    TraceRow::of_sample(t_s, sample).write(w, TraceLayout::new(rotary, false))
}

#[cfg(test)]
mod tests;
