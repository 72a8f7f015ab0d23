//! LinuxCNC's polar words: `@` the radius and `^` the angle (degrees, counter-clockwise from
//! +X) of the XY end point about the program origin.
//!
//! G90: `@` and `^` give the point; `@` alone keeps the current point's angle, `^` alone its
//! radius. G91: `@` adds to the current point's radius, `^` to its angle (still about the
//! program origin, as LinuxCNC's `find_ends` does). Errors are LinuxCNC's.

use super::Ctx;
use super::state::State;
use super::words::{At, Words};
use crate::block::Address;
use crate::command::Axes;
use crate::diag::{Code, Diagnostic};

/// Applies the block's polar words to the program point `p` (program mm; `p` holds the
/// current point in X and Y). Does nothing without polar words.
pub fn apply(ctx: &Ctx<'_>, w: &mut Words, st: &State, p: &mut Axes) -> Result<(), Diagnostic> {
    if !w.has_polar() {
        return Ok(());
    }
    let at = w
        .at(Address::Letter(b'@'))
        .or(w.at(Address::Letter(b'^')))
        .unwrap_or(ctx.whole());
    let err = |at: At, msg: &str| Err(ctx.err(Code::MissingWord, at, msg));
    if w.has(b'X') || w.has(b'Y') {
        return err(at, "Cannot specify X or Y words with polar coordinate");
    }
    let radius = w.take(b'@').map(|r| r * st.lin_scale());
    let angle = w.take(b'^').map(f64::to_radians);
    let at_origin = |p: &Axes| p[0] == 0.0 && p[1] == 0.0;
    let place = |p: &mut Axes, r: f64, theta: f64| {
        let (s, c) = libm::sincos(theta);
        p[0] = r * c;
        p[1] = r * s;
    };
    if st.absolute {
        match (radius, angle) {
            (Some(r), Some(theta)) => place(p, r, theta),
            (Some(r), None) => {
                if at_origin(p) {
                    return err(
                        at,
                        "Must specify angle in polar coordinate if at the origin",
                    );
                }
                place(p, r, libm::atan2(p[1], p[0]));
            }
            (None, Some(theta)) => place(p, libm::hypot(p[0], p[1]), theta),
            (None, None) => {}
        }
        return Ok(());
    }
    if let Some(r) = radius {
        if at_origin(p) {
            return err(
                at,
                "Incremental motion with polar coordinates is indeterminate when at the origin",
            );
        }
        place(p, libm::hypot(p[0], p[1]) + r, libm::atan2(p[1], p[0]));
    }
    if let Some(theta) = angle {
        if at_origin(p) {
            return err(
                at,
                "G91 motion with polar coordinates is indeterminate when at the origin",
            );
        }
        place(p, libm::hypot(p[0], p[1]), libm::atan2(p[1], p[0]) + theta);
    }
    Ok(())
}
