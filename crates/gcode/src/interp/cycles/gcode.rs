//! G73, G74, G81-G86, G89 in the LinuxCNC and Fanuc forms: the block's words, the sticky
//! words of the blocks before, and LinuxCNC's error rules, made into a [`Hole`].
//!
//! - R (approach level) and the drilling-axis word (Z under G17, Y under G18, X under G19)
//!   are required when the cycle starts and sticky while the same cycle goes on; P (G82, G86,
//!   G89; optional for tapping) and Q (G73, G83) likewise. LinuxCNC's P is in seconds,
//!   Fanuc's in milliseconds.
//! - Repeats: `L` (LinuxCNC; `L0` is an error) or `K` (Fanuc; `K0` stores the words and
//!   moves nothing), never sticky.
//! - G90: all words are positions. G91: the in-plane words are a step from the current
//!   point, repeated with every hole; R is relative to the level the block starts at, and the
//!   bottom relative to R.

use super::super::*;
use super::PECK_CLEARANCE_MM;
use super::expand::{Expansion, Tags};
use super::hole::{Back, Body, Hole, Pause, Pecks};
use super::{CycleCode, Sticky};
use crate::command::PathControl;

impl Interpreter {
    /// Runs a block of G-code cycle `code`; `continues` when the cycle was in effect before.
    pub(in super::super) fn canned_cycle(
        &mut self,
        ctx: &Ctx<'_>,
        w: &mut Words,
        st: &mut State,
        code: CycleCode,
        continues: bool,
    ) -> BlockResult {
        let cycle_err = |at: At, msg: String| ctx.err(Code::CannedCycle, at, msg);
        for &l in b"ABC" {
            if let Some(at) = w.at(Address::Letter(l)) {
                // LinuxCNC's texts: "an a", "a b", "a c".
                let article = if l == b'A' { "an" } else { "a" };
                let name = (l as char).to_ascii_lowercase();
                return Err(cycle_err(
                    at,
                    format!("Cannot put {article} {name} in canned cycle"),
                ));
            }
        }
        if st.feed_mode == FeedMode::InverseTime {
            return Err(cycle_err(
                ctx.whole(),
                String::from("Cannot use inverse time feed with canned cycles"),
            ));
        }
        let feed = self.feed(
            ctx,
            w,
            st,
            "Cannot feed with zero feed rate",
            "Cannot feed with zero feed rate",
        )?;
        let fanuc = self.dialect == Dialect::Fanuc;
        let (a, b, n) = st.plane.axes();
        let plane = match st.plane {
            Plane::Xy => "XY",
            Plane::Zx => "XZ",
            Plane::Yz => "YZ",
        };
        let depth_letter = AXIS_LETTERS[n];
        let mut sticky = if continues {
            st.cycle.sticky
        } else {
            Sticky::default()
        };
        sticky.r = match (w.take(b'R'), continues) {
            (Some(r), _) => r,
            (None, true) => sticky.r,
            (None, false) => {
                return Err(ctx.err(
                    Code::MissingWord,
                    ctx.whole(),
                    "R clearance plane unspecified in canned cycle",
                ));
            }
        };
        sticky.depth = match (w.take(depth_letter), continues) {
            (Some(z), _) => z,
            (None, true) => sticky.depth,
            (None, false) => {
                return Err(ctx.err(
                    Code::MissingWord,
                    ctx.whole(),
                    format!(
                        "{} value unspecified in {plane} plane canned cycle",
                        depth_letter as char
                    ),
                ));
            }
        };
        let repeats = self.cycle_repeats(ctx, w, fanuc)?;
        // Levels and points, machine mm.
        let scale = st.lin_scale();
        let off = |i: usize| st.offset(i, &self.config);
        let (r, bottom) = if st.absolute {
            let r = sticky.r * scale + off(n);
            (r, sticky.depth * scale + off(n))
        } else {
            let r = st.pos[n] + sticky.r * scale;
            (r, r + sticky.depth * scale)
        };
        let mut base = [st.pos[a], st.pos[b]];
        let mut step = [0.0, 0.0];
        for (k, &i) in [a, b].iter().enumerate() {
            if let Some(v) = w.take(AXIS_LETTERS[i]) {
                if st.absolute {
                    base[k] = v * scale + off(i);
                } else {
                    step[k] = v * scale;
                }
            }
        }
        if r < bottom {
            return Err(cycle_err(
                w.at(Address::Letter(b'R')).unwrap_or(ctx.whole()),
                format!(
                    "R less than {} in cycle in {plane} plane",
                    depth_letter as char
                ),
            ));
        }
        let level = st.pos[n].max(r);
        let clear = if st.cycle.retract_to_r { r } else { level };
        let body = self.cycle_body(ctx, w, st, code, continues, &mut sticky, r, bottom, feed)?;
        st.cycle.sticky = sticky;
        let hole = Hole {
            axes: (a, b, n),
            base,
            step,
            repeats,
            r,
            clear,
            feed,
            body,
        };
        self.start_expansion(ctx, st, hole)
    }

    /// `L` (LinuxCNC) or `K`, else `L` (Fanuc): a whole number of holes, 1 when not given.
    fn cycle_repeats(&self, ctx: &Ctx<'_>, w: &mut Words, fanuc: bool) -> Result<u64, Diagnostic> {
        let letter = if fanuc && w.has(b'K') { b'K' } else { b'L' };
        let Some(at) = w.at(Address::Letter(letter)) else {
            return Ok(1);
        };
        let v = w.take(letter).unwrap_or(1.0);
        let n = whole_number(v).ok_or_else(|| {
            ctx.err(
                Code::CannedCycle,
                at,
                format!(
                    "{} (the number of repeats) must be a non-negative integer",
                    letter as char
                ),
            )
        })?;
        if n == 0 && !fanuc {
            return Err(ctx.err(Code::CannedCycle, at, "Cannot do zero repeats of cycle"));
        }
        Ok(u64::from(n))
    }

    /// The body of `code`'s holes: its P and Q words (sticky in `sticky`), spindle rules.
    #[allow(clippy::too_many_arguments)]
    fn cycle_body(
        &self,
        ctx: &Ctx<'_>,
        w: &mut Words,
        st: &State,
        code: CycleCode,
        continues: bool,
        sticky: &mut Sticky,
        r: f64,
        bottom: f64,
        feed: Feed,
    ) -> Result<Body, Diagnostic> {
        let name = code.name();
        let mut body = Body {
            pecks: None,
            bottom,
            at_bottom: [None, None],
            feed_out: false,
            restore: None,
        };
        let dwell = |w: &mut Words, sticky: &mut Sticky, required: bool| {
            let at = w.at(Address::Letter(b'P')).unwrap_or(ctx.whole());
            let p = match (w.take(b'P'), continues) {
                (Some(p), _) => p,
                (None, true) => sticky.p,
                (None, false) if required => {
                    return Err(ctx.err(
                        Code::MissingWord,
                        ctx.whole(),
                        format!("Dwell time P word missing with {name}"),
                    ));
                }
                (None, false) => return Ok(None),
            };
            sticky.p = p;
            let s = if self.dialect == Dialect::Fanuc {
                p / 1000.0
            } else {
                p
            };
            if s < 0.0 {
                return Err(ctx.err(Code::CannedCycle, at, "Dwell time must not be negative"));
            }
            Ok(Some(Pause::Dwell(s)))
        };
        let turning = |dir: Option<SpindleDir>, what: &str| {
            if dir.is_some_and(|d| d != st.spindle) || st.spindle == SpindleDir::Off {
                return Err(ctx.err(
                    Code::CannedCycle,
                    ctx.whole(),
                    format!("Spindle not turning {what}in {name}"),
                ));
            }
            Ok(st.spindle)
        };
        match code {
            CycleCode::G81 => {}
            CycleCode::G82 => body.at_bottom[0] = dwell(w, sticky, true)?,
            CycleCode::G73 | CycleCode::G83 => {
                let at = w.at(Address::Letter(b'Q')).unwrap_or(ctx.whole());
                let q = match (w.take(b'Q'), continues) {
                    (Some(q), _) => q,
                    (None, true) => sticky.q,
                    (None, false) => {
                        return Err(ctx.err(
                            Code::MissingWord,
                            ctx.whole(),
                            format!("Q word missing with {name}"),
                        ));
                    }
                };
                if q <= 0.0 {
                    return Err(ctx.err(Code::CannedCycle, at, "Negative or zero Q value used"));
                }
                sticky.q = q;
                let stroke = q * st.lin_scale();
                let back = if code == CycleCode::G73 {
                    Back::Rapid(PECK_CLEARANCE_MM)
                } else {
                    Back::Out {
                        level: r,
                        dwell_s: None,
                        above: PECK_CLEARANCE_MM,
                    }
                };
                body.pecks = Some(Pecks {
                    first_depth: r - stroke,
                    stroke,
                    first_feed: feed,
                    dwell_s: None,
                    back,
                });
            }
            CycleCode::G84 | CycleCode::G74 => {
                let (forward, reverse, what) = if code == CycleCode::G84 {
                    (
                        SpindleDir::Clockwise,
                        SpindleDir::CounterClockwise,
                        "clockwise ",
                    )
                } else {
                    (
                        SpindleDir::CounterClockwise,
                        SpindleDir::Clockwise,
                        "counterclockwise ",
                    )
                };
                turning(Some(forward), what)?;
                body.at_bottom = [Some(Pause::Spindle(reverse)), dwell(w, sticky, false)?];
                body.feed_out = true;
                body.restore = Some(forward);
            }
            CycleCode::G85 => body.feed_out = true,
            CycleCode::G86 => {
                let dir = turning(None, "")?;
                body.at_bottom = [
                    dwell(w, sticky, true)?,
                    Some(Pause::Spindle(SpindleDir::Off)),
                ];
                body.restore = Some(dir);
            }
            CycleCode::G89 => {
                body.at_bottom[0] = dwell(w, sticky, true)?;
                body.feed_out = true;
            }
        }
        Ok(body)
    }

    /// Checks the size of `hole`'s expansion, sets the position after it and queues it.
    pub(in super::super) fn start_expansion(
        &mut self,
        ctx: &Ctx<'_>,
        st: &mut State,
        hole: Hole,
    ) -> BlockResult {
        let limit = self.config.max_replayed_blocks;
        let bound = hole.commands_bound();
        if bound > limit as f64 {
            return Err(ctx.err(
                Code::FlowLimit,
                ctx.whole(),
                format!(
                    "this canned cycle would make about {bound:.0} moves, more than {limit} \
                     (max_replayed_blocks, [gcode] in the machine file)"
                ),
            ));
        }
        let mut rapid = st.move_modes(&self.config, true);
        let mut feed = st.move_modes(&self.config, false);
        for m in [&mut rapid, &mut feed] {
            m.path = PathControl::ExactPath;
            m.smoothing_mm = 0.0;
        }
        let tags = Tags {
            line: ctx.block.line,
            span: ctx.span(ctx.whole()),
            rapid,
            feed,
        };
        let start = st.pos;
        st.pos = hole.end(start);
        let expansion = Expansion::new(hole, start, tags, self.out.len());
        self.cycle = Some(Box::new(expansion));
        Ok(())
    }
}
