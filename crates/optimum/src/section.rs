//! The program cut into rest-to-rest sections, with the conventions of
//! [`contour_plan::program_lower_bound`]: the motion is at rest at the start and the end of
//! the program, at corners ([`Junction::Corner`]: a non-tangent junction cannot be passed at
//! speed with bounded acceleration), at exact stops ([`Input::Stop`], G9, G61.1, G60) and at
//! dwells ([`Input::Dwell`], whose positive, finite seconds add to the time).

use contour_gcode::command::PathControl;
use contour_plan::offline::Input;
use contour_plan::{Junction, Segment};

/// Consecutive segments traversed without stopping, at rest at both ends.
#[derive(Debug, Clone)]
pub struct Section<'a> {
    /// The segments in path order.
    pub segments: Vec<&'a Segment>,
}

impl Section<'_> {
    /// Total length, mm.
    pub fn length_mm(&self) -> f64 {
        self.segments.iter().map(|s| s.curve.length()).sum()
    }

    /// Source line of the first segment.
    pub fn line(&self) -> u32 {
        self.segments.first().map_or(0, |s| s.line)
    }
}

/// The sections of a program and its dwell time.
#[derive(Debug, Clone, Default)]
pub struct Split<'a> {
    /// Sections in program order.
    pub sections: Vec<Section<'a>>,
    /// Total dwell time, s.
    pub dwell_s: f64,
}

/// True when a segment with these modes ends in an exact stop (G9, G61.1, G60).
fn stops_at_end(seg: &Segment) -> bool {
    seg.modes.exact_stop_here || matches!(seg.modes.path, PathControl::ExactStop)
}

/// Ends the section under construction, if any.
fn close<'a>(current: &mut Vec<&'a Segment>, out: &mut Split<'a>) {
    if !current.is_empty() {
        out.sections.push(Section {
            segments: core::mem::take(current),
        });
    }
}

/// Cuts `inputs` into sections at every stop, dwell, corner and exact-stop mode.
pub fn split(inputs: &[Input]) -> Split<'_> {
    let mut out = Split::default();
    let mut current: Vec<&Segment> = Vec::new();
    for input in inputs {
        match input {
            Input::Segment(seg) => {
                let corner = current.last().is_some_and(|prev| {
                    matches!(Junction::between(prev, seg), Junction::Corner(_))
                });
                if corner {
                    close(&mut current, &mut out);
                }
                current.push(seg);
                if stops_at_end(seg) {
                    close(&mut current, &mut out);
                }
            }
            // A wait lasts at least nothing.
            Input::Stop | Input::Wait(_) => close(&mut current, &mut out),
            Input::Io(_) => {}
            Input::Dwell(seconds) => {
                close(&mut current, &mut out);
                if *seconds > 0.0 && seconds.is_finite() {
                    out.dwell_s += seconds;
                }
            }
        }
    }
    close(&mut current, &mut out);
    out
}
