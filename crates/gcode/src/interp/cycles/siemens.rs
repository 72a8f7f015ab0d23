//! Siemens CYCLE81, CYCLE82 and CYCLE83 as NX and Fusion 360 posts emit them: called once at
//! the current point, or with `MCALL CYCLE8x(...)` after every later block with axis words
//! until `MCALL` alone ends the modal call.
//!
//! Arguments (absolute levels on the drilling axis, the plane's normal; G90/G91 do not apply):
//! RTP retraction plane, RFP reference plane, SDIS safety distance (R = RFP + SDIS), DP final
//! depth or DPR depth below RFP (DPR wins when both are given). CYCLE82: DTB dwell at the
//! bottom. CYCLE83: FDEP first depth or FDPR first depth below RFP (every later peck is as deep
//! as the first: DAM must be 0), DTB dwell at every depth, DTS dwell at the safety plane
//! (chip removal), FRF feed factor of the first infeed, VARI 0 chip breaking (feed back by
//! `_VRT`, 1 mm when 0) or 1 chip removal (rapid out to R and back to `_DIS1` above the last
//! depth; when 0, 0.6 mm for holes up to 30 mm deep, else depth / 50 up to 7 mm), `_AXN` the
//! plane's normal only, `_MDEP` unused (it bounds a degression), `_DTD` dwell at the final
//! depth (DTB when 0). Dwells are seconds, or spindle turns when negative.

use super::super::*;
use super::hole::{Back, Body, Hole, Pause, Pecks};
use crate::block::Call;
use alloc::rc::Rc;

/// A Siemens drilling cycle call: which cycle and its numeric arguments (`None` = omitted).
#[derive(Debug, Clone, PartialEq)]
pub struct SiemensCycle {
    procedure: Procedure,
    args: [Option<f64>; 17],
}

const RTP: usize = 0;
const RFP: usize = 1;
const SDIS: usize = 2;
const DP: usize = 3;
const DPR: usize = 4;
const DTB82: usize = 5;
const FDEP: usize = 5;
const FDPR: usize = 6;
const DAM: usize = 7;
const DTB: usize = 8;
const DTS: usize = 9;
const FRF: usize = 10;
const VARI: usize = 11;
const AXN: usize = 12;
const VRT: usize = 14;
const DTD: usize = 15;
const DIS1: usize = 16;

impl SiemensCycle {
    /// The cycle of `call`, or the place and text of what is wrong with its arguments.
    fn from_call(call: &Call) -> Result<SiemensCycle, (Code, String)> {
        let (name, most) = match call.procedure {
            Procedure::Cycle81 => ("CYCLE81", 5),
            Procedure::Cycle82 => ("CYCLE82", 6),
            _ => ("CYCLE83", 17),
        };
        if call.args.len() > most {
            return Err((
                Code::MissingWord,
                format!("{name} takes at most {most} arguments"),
            ));
        }
        let mut args = [None; 17];
        for (i, arg) in call.args.iter().enumerate() {
            args[i] = match arg {
                Arg::Number(v) => Some(*v),
                Arg::Empty => None,
                Arg::Str(_) | Arg::Symbol(_) => {
                    return Err((
                        Code::Unsupported,
                        format!(
                            "{name} argument {}: only numbers are supported (no variables)",
                            i + 1
                        ),
                    ));
                }
            };
        }
        Ok(SiemensCycle {
            procedure: call.procedure,
            args,
        })
    }

    fn name(&self) -> &'static str {
        match self.procedure {
            Procedure::Cycle81 => "CYCLE81",
            Procedure::Cycle82 => "CYCLE82",
            _ => "CYCLE83",
        }
    }

    /// An argument given as a non-zero number.
    fn nonzero(&self, i: usize) -> Option<f64> {
        self.args[i].filter(|v| *v != 0.0)
    }
}

impl Interpreter {
    /// The block's drilling cycle call and `MCALL`, and the modal call after a block with
    /// axis words (`axes`), run at the point the block's motion reached.
    pub(in super::super) fn siemens_cycles(
        &mut self,
        ctx: &Ctx<'_>,
        w: &Words,
        st: &mut State,
        axes: bool,
    ) -> BlockResult {
        if self.dialect != Dialect::Siemens {
            return Ok(());
        }
        let block = ctx.block;
        let mut calls = block.calls.iter().filter(|c| {
            matches!(
                c.procedure,
                Procedure::Cycle81 | Procedure::Cycle82 | Procedure::Cycle83
            )
        });
        let call = calls.next();
        if let Some(second) = calls.next() {
            return Err(ctx.err(
                Code::CannedCycle,
                At {
                    offset: second.offset,
                    len: 7,
                },
                "only one drilling cycle may be called in a block",
            ));
        }
        let cycle = match call {
            Some(c) => Some(Rc::new(SiemensCycle::from_call(c).map_err(
                |(code, m)| {
                    ctx.err(
                        code,
                        At {
                            offset: c.offset,
                            len: 7,
                        },
                        m,
                    )
                },
            )?)),
            None => None,
        };
        if block.keywords.iter().any(|k| k.0 == Keyword::Mcall) {
            st.cycle.modal_call = cycle;
            return Ok(());
        }
        match cycle.or_else(|| st.cycle.modal_call.clone().filter(|_| axes)) {
            Some(c) => self.siemens_cycle(ctx, w, st, &c),
            None => Ok(()),
        }
    }

    fn siemens_cycle(
        &mut self,
        ctx: &Ctx<'_>,
        w: &Words,
        st: &mut State,
        c: &SiemensCycle,
    ) -> BlockResult {
        let name = c.name();
        let err = |code: Code, msg: String| ctx.err(code, ctx.whole(), msg);
        if st.feed_mode == FeedMode::InverseTime {
            return Err(err(
                Code::CannedCycle,
                format!("{name} cannot run under inverse-time feed (G93)"),
            ));
        }
        let no_feed = format!("{name} needs a feed: F is not set");
        let feed = self.feed(ctx, w, st, &no_feed, &no_feed)?;
        let need = |i: usize, what: &str| {
            c.args[i].ok_or_else(|| err(Code::MissingWord, format!("{name} needs {what}")))
        };
        let rtp = need(RTP, "RTP (the retraction plane)")?;
        let rfp = need(RFP, "RFP (the reference plane)")?;
        let sdis = c.args[SDIS].unwrap_or(0.0).abs();
        let depth = match (c.args[DPR], c.args[DP]) {
            (Some(dpr), _) => rfp - dpr.abs(),
            (None, Some(dp)) => dp,
            (None, None) => {
                return Err(err(
                    Code::MissingWord,
                    format!("{name} needs DP or DPR (the final depth)"),
                ));
            }
        };
        if rtp < rfp {
            return Err(err(
                Code::CannedCycle,
                format!(
                    "{name}: the retraction plane RTP {rtp} lies below the reference plane RFP {rfp}"
                ),
            ));
        }
        if depth >= rfp + sdis {
            return Err(err(
                Code::CannedCycle,
                format!(
                    "{name}: the final depth {depth} does not lie below the reference plane plus the safety distance"
                ),
            ));
        }
        let (a, b, n) = st.plane.axes();
        let scale = st.lin_scale();
        let level = |v: f64| v * scale + st.offset(n, &self.config);
        let (r, bottom) = (level(rfp + sdis), level(depth));
        let dwell = |v: Option<f64>| -> Result<Option<f64>, Diagnostic> {
            match v {
                None => Ok(None),
                Some(s) if s >= 0.0 => Ok(Some(s)),
                Some(_) if st.spindle_rpm <= 0.0 => Err(err(
                    Code::CannedCycle,
                    format!("{name}: a dwell in spindle turns needs a spindle speed"),
                )),
                Some(turns) => Ok(Some(-turns * 60.0 / st.spindle_rpm)),
            }
        };
        let mut body = Body {
            pecks: None,
            bottom,
            at_bottom: [None, None],
            feed_out: false,
            restore: None,
        };
        match c.procedure {
            Procedure::Cycle81 => {}
            Procedure::Cycle82 => body.at_bottom[0] = dwell(c.args[DTB82])?.map(Pause::Dwell),
            _ => {
                let (pecks, final_dwell) =
                    self.cycle83_pecks(c, st, feed, rfp, depth, r, &dwell, &err)?;
                body.pecks = Some(pecks);
                body.at_bottom[0] = final_dwell.map(Pause::Dwell);
            }
        }
        let hole = Hole {
            axes: (a, b, n),
            base: [st.pos[a], st.pos[b]],
            step: [0.0, 0.0],
            repeats: 1,
            r,
            clear: level(rtp),
            feed,
            body,
        };
        self.start_expansion(ctx, st, hole)
    }

    /// CYCLE83's pecks and its dwell at the final depth.
    #[allow(clippy::too_many_arguments)]
    fn cycle83_pecks(
        &self,
        c: &SiemensCycle,
        st: &State,
        feed: Feed,
        rfp: f64,
        depth: f64,
        r: f64,
        dwell: &dyn Fn(Option<f64>) -> Result<Option<f64>, Diagnostic>,
        err: &dyn Fn(Code, String) -> Diagnostic,
    ) -> Result<(Pecks, Option<f64>), Diagnostic> {
        let scale = st.lin_scale();
        let n = st.plane.axes().2;
        let first = match (c.args[FDPR], c.args[FDEP]) {
            (Some(fdpr), _) => rfp - fdpr.abs(),
            (None, Some(fdep)) => fdep,
            (None, None) => {
                return Err(err(
                    Code::MissingWord,
                    String::from("CYCLE83 needs FDEP or FDPR (the first drilling depth)"),
                ));
            }
        };
        if first >= rfp {
            return Err(err(
                Code::CannedCycle,
                format!("CYCLE83: the first drilling depth {first} does not lie below RFP {rfp}"),
            ));
        }
        if c.nonzero(DAM).is_some() {
            return Err(err(
                Code::Unsupported,
                String::from("CYCLE83 degression (DAM other than 0) is not supported yet"),
            ));
        }
        if let Some(axn) = c.args[AXN].filter(|&v| v != (n + 1) as f64) {
            return Err(err(
                Code::Unsupported,
                format!("CYCLE83 tool axis _AXN={axn}: only the plane's normal is supported"),
            ));
        }
        let frf = c.nonzero(FRF).unwrap_or(1.0);
        if !(0.001..=1.0).contains(&frf) {
            return Err(err(
                Code::CannedCycle,
                format!("CYCLE83: the feed factor FRF={frf} must lie in 0.001..1"),
            ));
        }
        let first_feed = match feed {
            Feed::Velocity(v) => Feed::Velocity(v * frf),
            other => other,
        };
        let each = dwell(c.args[DTB])?;
        let back = match c.args[VARI].unwrap_or(0.0) {
            0.0 => Back::Feed(c.nonzero(VRT).map_or(1.0, |v| v.abs() * scale)),
            1.0 => {
                let hole_mm = (rfp - depth) * scale;
                let auto = if hole_mm <= 30.0 {
                    0.6
                } else {
                    (hole_mm / 50.0).min(7.0)
                };
                Back::Out {
                    level: r,
                    dwell_s: dwell(c.args[DTS])?,
                    above: c.nonzero(DIS1).map_or(auto, |v| v.abs() * scale),
                }
            }
            v => {
                return Err(err(
                    Code::Unsupported,
                    format!(
                        "CYCLE83 VARI={v}: only 0 (chip breaking) and 1 (chip removal) are supported"
                    ),
                ));
            }
        };
        let final_dwell = match c.nonzero(DTD) {
            Some(v) => dwell(Some(v))?,
            None => each,
        };
        let level = |v: f64| v * scale + st.offset(n, &self.config);
        let pecks = Pecks {
            first_depth: level(first),
            stroke: (rfp - first) * scale,
            first_feed,
            dwell_s: each,
            back,
        };
        Ok((pecks, final_dwell))
    }
}
