//! The holes of one cycle block in machine millimetres: where they are, the levels along the
//! drilling axis, and what happens in each.

use crate::command::{Axes, Feed, SpindleDir};

/// One cycle block: `repeats` holes, each at the previous point plus `step`.
#[derive(Debug, Clone, PartialEq)]
pub(crate) struct Hole {
    /// Indices of the plane's first and second axis and of the drilling axis, its normal.
    pub axes: (usize, usize, usize),
    /// The point in the plane before the first step, mm.
    pub base: [f64; 2],
    /// Added to the point before every hole (G91: the in-plane words; else 0), mm.
    pub step: [f64; 2],
    /// Number of holes (0: Fanuc `K0`, nothing moves).
    pub repeats: u64,
    /// Approach level R: holes start here, mm.
    pub r: f64,
    /// Level the tool leaves every hole to and moves between holes at, mm.
    pub clear: f64,
    /// Feed of the feed moves.
    pub feed: Feed,
    /// What happens in a hole.
    pub body: Body,
}

/// One hole, from R down to the bottom and out.
#[derive(Debug, Clone, PartialEq)]
pub(crate) struct Body {
    /// Pecks before the last feed to the bottom.
    pub pecks: Option<Pecks>,
    /// Level of the bottom, mm.
    pub bottom: f64,
    /// What happens at the bottom, in order.
    pub at_bottom: [Option<Pause>; 2],
    /// Leave the hole at the feed to R, then rapid to the clear level (tapping, boring);
    /// otherwise at rapid to the clear level.
    pub feed_out: bool,
    /// Spindle direction restored once the tool is out (tapping, G86).
    pub restore: Option<SpindleDir>,
}

/// Something at the bottom of a hole.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) enum Pause {
    /// Wait, seconds.
    Dwell(f64),
    /// Turn the spindle (tapping reverses it, G86 stops it).
    Spindle(SpindleDir),
}

/// Peck drilling: feed to `first_depth`, back off, and on by `stroke` while above the bottom.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct Pecks {
    /// Level of the first peck's depth, mm.
    pub first_depth: f64,
    /// Depth of every further peck, mm (positive).
    pub stroke: f64,
    /// Feed of the first infeed (Siemens FRF × F; else the cycle's feed).
    pub first_feed: Feed,
    /// Wait at every peck's depth, seconds (Siemens DTB).
    pub dwell_s: Option<f64>,
    /// How the tool backs off between pecks.
    pub back: Back,
}

/// The move between two pecks.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) enum Back {
    /// Rapid up by this much, mm (G73: chip breaking).
    Rapid(f64),
    /// Feed up by this much, mm (Siemens CYCLE83 chip breaking, `_VRT`).
    Feed(f64),
    /// Rapid out to `level`, wait, and rapid back to `above` mm above the last depth (G83,
    /// Siemens CYCLE83 chip removal).
    Out {
        /// Level to leave the hole to, mm.
        level: f64,
        /// Wait there, seconds (Siemens DTS).
        dwell_s: Option<f64>,
        /// Distance above the last depth to return to, mm.
        above: f64,
    },
}

impl Hole {
    /// Where the tool stands after the block, starting at `start`: over the last hole at the
    /// clear level (the same additions as the expansion makes, so the same numbers).
    pub fn end(&self, start: Axes) -> Axes {
        if self.repeats == 0 {
            return start;
        }
        let (a, b, n) = self.axes;
        let mut point = self.base;
        if self.step != [0.0, 0.0] {
            for _ in 0..self.repeats {
                point = [point[0] + self.step[0], point[1] + self.step[1]];
            }
        }
        let mut end = start;
        end[a] = point[0];
        end[b] = point[1];
        end[n] = self.clear;
        end
    }

    /// An upper bound of the commands the block makes.
    pub fn commands_bound(&self) -> f64 {
        let pecks = self.body.pecks.map_or(0.0, |p| {
            if p.first_depth > self.body.bottom {
                libm::ceil((p.first_depth - self.body.bottom) / p.stroke) + 1.0
            } else {
                0.0
            }
        });
        (self.repeats as f64) * (10.0 + 5.0 * pecks)
    }
}
