//! Multi-block curves in progress (G5.2/G5.3, G6.2, BSPLINE) and single-block Béziers
//! (G5, G5.1), all assembled into validated NURBS moves.

use super::nurbs::{bspline_knots, uniform_knots, validate, weight_ok};
use super::state::State;
use super::words::Words;
use super::{AXIS_LETTERS, Ctx};
use crate::block::NamedAddress;
use crate::command::{Axes, Feed, Geometry, Modes, Move};
use crate::config::InterpConfig;
use crate::diag::{Code, Diagnostic};
use alloc::boxed::Box;
use alloc::format;
use alloc::string::String;
use alloc::vec;
use alloc::vec::Vec;
use contour_geom::nurbs_rules::{check_knot, check_weight};

/// Largest NURBS weight accepted (Fanuc's 9-digit range).
const MAX_WEIGHT: f64 = 1e9;
/// Largest Siemens PW.
const MAX_PW: f64 = 3.0;
/// How far the first Fanuc control point may be from the current position, mm.
const START_TOLERANCE_MM: f64 = 1e-6;

/// What a block says about curves: its explicit motion code, G5.3, a BSPLINE keyword.
pub struct Cue {
    /// The group-1 code written on the block, if any.
    pub explicit: Option<u16>,
    /// G5.3 is on the block.
    pub g5_3: bool,
    /// BSPLINE is on the block.
    pub bspline_kw: bool,
}

/// What a block does to a broken curve.
pub enum Skip {
    /// It belongs to the curve and is skipped.
    Inside,
    /// It was the curve's last block and is skipped.
    Ended,
    /// The curve ended before it; the block executes normally.
    EndedBefore,
}

/// What a block did to an open curve.
pub enum Step {
    /// The block was a control point or knot of the curve.
    Consumed,
    /// The block completed the curve.
    Finished(Box<Move>),
    /// The curve ended before this block (BSPLINE); the block still has to execute.
    Closed(Option<Box<Move>>),
}

#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum Kind {
    /// LinuxCNC G5.2 ... G5.3, uniform knots.
    G52 { order: usize },
    /// G6.2 with explicit knots and `order` trailing knot-only blocks.
    G62 { order: usize, knot_only: usize },
    /// Siemens BSPLINE with SD degree, PW weights, PL intervals.
    Bspline { degree: usize },
}

/// A curve being assembled.
#[derive(Debug, Clone)]
pub struct Curve {
    kind: Kind,
    line: u32,
    start: Axes,
    last: Axes,
    feed: Feed,
    modes: Modes,
    points: Vec<Axes>,
    weights: Vec<f64>,
    knots: Vec<f64>,
    pl: Vec<Option<f64>>,
    poisoned: bool,
}

fn err(ctx: &Ctx<'_>, code: Code, msg: impl Into<String>) -> Diagnostic {
    ctx.err(code, ctx.whole(), msg)
}

/// The point of the axis words, taking unspecified axes from `last` and incremental
/// values relative to it.
fn point(w: &mut Words, st: &State, config: &InterpConfig, last: Axes) -> Axes {
    let mut p = last;
    for (i, &l) in AXIS_LETTERS.iter().enumerate() {
        if let Some(v) = w.take(l) {
            p[i] = if st.absolute {
                v * st.scale(i) + st.offset(i, config)
            } else {
                last[i] + v * st.scale(i)
            };
        }
    }
    p
}

impl Curve {
    /// Opens a curve in the block that selects its mode.
    pub fn start(
        ctx: &Ctx<'_>,
        w: &mut Words,
        st: &State,
        config: &InterpConfig,
        feed: Feed,
    ) -> Result<Curve, Diagnostic> {
        let mut c = Curve {
            kind: Kind::G52 { order: 3 },
            line: ctx.block.line,
            start: st.pos,
            last: st.pos,
            feed,
            modes: st.move_modes(config, false),
            points: Vec::new(),
            weights: Vec::new(),
            knots: Vec::new(),
            pl: Vec::new(),
            poisoned: false,
        };
        match st.motion {
            super::Motion::Nurbs52 => {
                // L is honoured only above 3 (LinuxCNC).
                let l = w.take(b'L').map_or(3.0, libm::round);
                c.kind = Kind::G52 {
                    order: if l > 3.0 { l as usize } else { 3 },
                };
                let w0 = if w.has_axes() {
                    1.0
                } else {
                    w.take(b'P').unwrap_or(1.0)
                };
                if check_weight(0, w0).is_err() {
                    return Err(err(
                        ctx,
                        Code::NurbsWeight,
                        "Must specify positive weight P for every Control Point",
                    ));
                }
                c.points.push(st.pos);
                c.weights.push(w0);
            }
            super::Motion::Nurbs62 => {
                let p = w.take(b'P').unwrap_or(4.0);
                let order = libm::round(p);
                if (p - order).abs() > 1e-9 || !(2.0..=8.0).contains(&order) {
                    return Err(err(
                        ctx,
                        Code::NurbsOrder,
                        format!("NURBS order P{p} must be an integer from 2 to 8"),
                    ));
                }
                w.take(b'Q');
                if !w.has_axes() {
                    return Err(err(
                        ctx,
                        Code::MissingWord,
                        "G6.2 needs the first control point and its knot K on its first block",
                    ));
                }
                c.kind = Kind::G62 {
                    order: order as usize,
                    knot_only: 0,
                };
            }
            _ => {
                let sd = w.take_named(NamedAddress::Sd).unwrap_or(3.0);
                if sd != 2.0 && sd != 3.0 {
                    return Err(err(
                        ctx,
                        Code::NurbsOrder,
                        format!("SD={sd}: the spline degree must be 2 or 3"),
                    ));
                }
                c.kind = Kind::Bspline {
                    degree: sd as usize,
                };
                c.points.push(st.pos);
                c.weights.push(1.0);
                c.pl.push(None);
            }
        }
        Ok(c)
    }

    /// Marks the curve broken: its remaining blocks are skipped and it is never emitted.
    pub fn poison(&mut self) {
        self.poisoned = true;
    }

    /// True when an error broke the curve.
    pub fn is_poisoned(&self) -> bool {
        self.poisoned
    }

    /// True when a block ends a Siemens BSPLINE before executing (it is not a control point).
    pub fn is_ended_by(&self, w: &Words, explicit_motion: Option<u16>) -> bool {
        matches!(self.kind, Kind::Bspline { .. }) && (explicit_motion.is_some() || !w.has_axes())
    }

    /// Consumes a block of a broken curve.
    pub fn skip_poisoned(&mut self, cue: &Cue, w: &Words) -> Skip {
        let own = match self.kind {
            Kind::G52 { .. } => 52,
            Kind::G62 { .. } => 62,
            Kind::Bspline { .. } => 0,
        };
        if cue.explicit.is_some_and(|g| g != own)
            || self.is_ended_by(w, cue.explicit) && !cue.bspline_kw
        {
            return Skip::EndedBefore;
        }
        match self.kind {
            Kind::G52 { .. } if cue.g5_3 => Skip::Ended,
            Kind::G62 {
                order,
                ref mut knot_only,
            } => {
                if w.has(b'K') && !w.has_axes() {
                    *knot_only += 1;
                }
                if *knot_only >= order {
                    Skip::Ended
                } else {
                    Skip::Inside
                }
            }
            _ => Skip::Inside,
        }
    }

    /// Feeds one block to the curve.
    pub fn accept(
        &mut self,
        ctx: &Ctx<'_>,
        w: &mut Words,
        st: &State,
        config: &InterpConfig,
        cue: &Cue,
    ) -> Result<Step, Diagnostic> {
        let (explicit, g5_3, bspline_kw) = (cue.explicit, cue.g5_3, cue.bspline_kw);
        let events = !w.m.is_empty() || w.has(b'S') || w.has(b'T') || w.has_g(40);
        match self.kind {
            Kind::G52 { .. } => {
                if explicit.is_some_and(|g| g != 52) {
                    return Err(err(
                        ctx,
                        Code::NurbsInterrupted,
                        "Between G5.2 and G5.3 codes, only additional G5.2 codes are allowed.",
                    ));
                }
                if events {
                    return Err(err(
                        ctx,
                        Code::NurbsInterrupted,
                        "no other commands may be given inside a G5.2 curve",
                    ));
                }
                if g5_3 {
                    return self
                        .finish()
                        .map(Step::Finished)
                        .map_err(|(c, m)| err(ctx, c, m));
                }
                if !w.has_axes() {
                    if w.has(b'P') && ctx.block.line != self.line {
                        return Err(err(
                            ctx,
                            Code::MissingWord,
                            "Can specify P without X and Y only for the first control point",
                        ));
                    }
                    return Ok(Step::Consumed);
                }
                let (a, b, _) = st.plane.axes();
                if !(w.has(AXIS_LETTERS[a]) && w.has(AXIS_LETTERS[b])) {
                    return Err(err(
                        ctx,
                        Code::MissingWord,
                        format!(
                            "a G5.2 control point needs both {} and {}",
                            AXIS_LETTERS[a] as char, AXIS_LETTERS[b] as char
                        ),
                    ));
                }
                let weight = w.take(b'P').unwrap_or(0.0);
                if check_weight(self.points.len(), weight).is_err() {
                    return Err(err(
                        ctx,
                        Code::NurbsWeight,
                        "Must specify positive weight P for every Control Point",
                    ));
                }
                w.take(b'L');
                let p = point(w, st, config, self.last);
                self.push(p, weight);
                Ok(Step::Consumed)
            }
            Kind::G62 { order, knot_only } => {
                if explicit.is_some_and(|g| g != 62) {
                    let msg = if knot_only > 0 {
                        format!(
                            "INSUFFICIENT SIMPLE KNOT BLOCKS: order {order} needs {order} knot-only blocks, got {knot_only}"
                        )
                    } else {
                        String::from(
                            "NURBS INTERPOLATION MODE TURNED OFF BEFORE NURBS INTERPOLATION ENDS",
                        )
                    };
                    return Err(err(ctx, Code::NurbsInterrupted, msg));
                }
                if events {
                    return Err(err(
                        ctx,
                        Code::NurbsInterrupted,
                        "no other commands may be given inside a G6.2 curve",
                    ));
                }
                let Some(k) = w.take(b'K') else {
                    if w.has_axes() {
                        return Err(err(
                            ctx,
                            Code::MissingWord,
                            "every G6.2 control point needs its knot K",
                        ));
                    }
                    return Ok(Step::Consumed);
                };
                // A knot is checked against the one before it where it is written.
                let previous = self.knots.last().copied();
                if check_knot(self.knots.len(), k, previous).is_err() {
                    let prev = previous.unwrap_or(f64::NEG_INFINITY);
                    return Err(err(
                        ctx,
                        Code::NurbsKnotDecreasing,
                        format!(
                            "knot K{k} is smaller than the knot before it ({prev}) or not finite"
                        ),
                    ));
                }
                if !w.has_axes() {
                    self.knots.push(k);
                    let done = knot_only + 1;
                    self.kind = Kind::G62 {
                        order,
                        knot_only: done,
                    };
                    if done == order {
                        return self
                            .finish()
                            .map(Step::Finished)
                            .map_err(|(c, m)| err(ctx, c, m));
                    }
                    return Ok(Step::Consumed);
                }
                if knot_only > 0 {
                    return Err(err(
                        ctx,
                        Code::NurbsKnotCount,
                        "a control point after the knot-only blocks: the curve has too many knots",
                    ));
                }
                let weight = w.take(b'R').unwrap_or(1.0);
                if !weight_ok(weight, MAX_WEIGHT) {
                    return Err(err(
                        ctx,
                        Code::NurbsWeight,
                        format!("weight R{weight} must be positive and at most {MAX_WEIGHT}"),
                    ));
                }
                let p = point(w, st, config, self.last);
                if self.points.is_empty() {
                    let off = (0..6).map(|i| (p[i] - st.pos[i]).abs()).fold(0.0, f64::max);
                    if off > START_TOLERANCE_MM {
                        return Err(err(
                            ctx,
                            Code::NurbsStart,
                            format!(
                                "the first NURBS control point must be the current position (it is {off:.6} mm away; Fanuc PS1009)"
                            ),
                        ));
                    }
                }
                self.knots.push(k);
                self.push(p, weight);
                Ok(Step::Consumed)
            }
            Kind::Bspline { .. } => {
                if explicit.is_some() || !(w.has_axes() || bspline_kw) {
                    return Ok(Step::Closed(self.close().map_err(|(c, m)| err(ctx, c, m))?));
                }
                w.take_named(NamedAddress::Sd);
                let weight = w.take_named(NamedAddress::Pw).unwrap_or(1.0);
                if check_weight(self.points.len(), weight).is_err() || weight > MAX_PW {
                    return Err(err(
                        ctx,
                        Code::NurbsWeight,
                        format!("PW={weight} must be above 0 and at most {MAX_PW}"),
                    ));
                }
                let pl = w.take_named(NamedAddress::Pl);
                if w.has_axes() {
                    let p = point(w, st, config, self.last);
                    self.push(p, weight);
                    self.pl.push(pl);
                }
                Ok(Step::Consumed)
            }
        }
    }

    fn push(&mut self, p: Axes, weight: f64) {
        self.points.push(p);
        self.weights.push(weight);
        self.last = p;
    }

    /// The curve at the end of the program (or before a block that ends a BSPLINE).
    pub fn close_at_end(self) -> Result<Option<Box<Move>>, (Code, String)> {
        if self.poisoned {
            return Ok(None);
        }
        match self.kind {
            Kind::Bspline { .. } => self.close(),
            Kind::G52 { .. } => Err((
                Code::NurbsInterrupted,
                String::from("G5.2 curve not closed with G5.3 before the end of the program"),
            )),
            Kind::G62 { order, knot_only } => Err((
                Code::NurbsInterrupted,
                format!(
                    "INSUFFICIENT SIMPLE KNOT BLOCKS: the program ended with {knot_only} of {order} knot-only blocks"
                ),
            )),
        }
    }

    fn close(&self) -> Result<Option<Box<Move>>, (Code, String)> {
        if self.poisoned || self.points.len() <= 1 && matches!(self.kind, Kind::Bspline { .. }) {
            return Ok(None);
        }
        self.finish().map(Some)
    }

    fn finish(&self) -> Result<Box<Move>, (Code, String)> {
        let (degree, knots) = match self.kind {
            Kind::G52 { order } => (order - 1, uniform_knots(self.points.len(), order)),
            Kind::G62 { order, .. } => (order - 1, self.knots.clone()),
            Kind::Bspline { degree } => {
                if self.points.len() < degree + 1 {
                    return Err((
                        Code::NurbsTooFewPoints,
                        format!(
                            "BSPLINE SD={degree} needs at least {} points including the start, got {}",
                            degree + 1,
                            self.points.len()
                        ),
                    ));
                }
                (degree, bspline_knots(&self.pl, degree)?)
            }
        };
        let nurbs = validate(
            degree,
            knots,
            self.points.clone(),
            self.weights.clone(),
            MAX_WEIGHT,
        )?;
        Ok(Box::new(Move {
            line: self.line,
            start: self.start,
            end: self.last,
            geometry: Geometry::Nurbs(nurbs),
            feed: self.feed,
            modes: self.modes,
            programmed: None,
        }))
    }
}

/// G5 cubic or G5.1 quadratic Bézier in the active plane, as a NURBS move (feed filled in by
/// the caller).
pub fn bezier(
    ctx: &Ctx<'_>,
    w: &mut Words,
    st: &mut State,
    config: &InterpConfig,
    cubic: bool,
) -> Result<Move, Diagnostic> {
    let (a, b, _) = st.plane.axes();
    for l in [b'A', b'B', b'C'] {
        if w.has(l) {
            return Err(err(
                ctx,
                Code::MissingWord,
                "Splines may not have motion in A, B, or C",
            ));
        }
    }
    let scale = st.lin_scale();
    let start = st.pos;
    let end = point(w, st, config, start);
    let (i, j) = (w.take(b'I'), w.take(b'J'));
    let lerp = |t: f64| -> Axes { core::array::from_fn(|k| start[k] + (end[k] - start[k]) * t) };
    let points = if cubic {
        let (Some(p), Some(q)) = (w.take(b'P'), w.take(b'Q')) else {
            return Err(err(ctx, Code::MissingWord, "G5 needs both P and Q"));
        };
        let (i, j) = match (i, j, st.last_g5_pq) {
            (Some(i), Some(j), _) => (i, j),
            (None, None, Some([pp, qq])) => (-pp, -qq),
            (None, None, None) => {
                return Err(err(
                    ctx,
                    Code::MissingWord,
                    "Must specify both I and J on the first G5 of a series",
                ));
            }
            _ => {
                return Err(err(
                    ctx,
                    Code::MissingWord,
                    "Must specify both I and J, or neither, with G5",
                ));
            }
        };
        st.last_g5_pq = Some([p, q]);
        let mut p1 = lerp(1.0 / 3.0);
        let mut p2 = lerp(2.0 / 3.0);
        p1[a] = start[a] + i * scale;
        p1[b] = start[b] + j * scale;
        p2[a] = end[a] + p * scale;
        p2[b] = end[b] + q * scale;
        vec![start, p1, p2, end]
    } else {
        let (Some(i), Some(j)) = (i, j) else {
            return Err(err(
                ctx,
                Code::MissingWord,
                "Must specify both I and J with G5.1",
            ));
        };
        st.last_g5_pq = None;
        let mut p1 = lerp(0.5);
        p1[a] = start[a] + i * scale;
        p1[b] = start[b] + j * scale;
        vec![start, p1, end]
    };
    let degree = points.len() - 1;
    let knots: Vec<f64> = (0..2 * (degree + 1))
        .map(|k| if k <= degree { 0.0 } else { 1.0 })
        .collect();
    let weights = vec![1.0; degree + 1];
    let nurbs =
        validate(degree, knots, points, weights, MAX_WEIGHT).map_err(|(c, m)| err(ctx, c, m))?;
    Ok(Move {
        line: ctx.block.line,
        start,
        end,
        geometry: Geometry::Nurbs(nurbs),
        feed: Feed::Rapid,
        modes: st.move_modes(config, false),
        programmed: None,
    })
}
