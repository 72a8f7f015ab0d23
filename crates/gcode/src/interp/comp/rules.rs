//! The codes of group 7 (G40, G41, G42, G41.1, G42.1) and LinuxCNC's rules for the codes a
//! block may not use while compensation is on.

use super::moves::SPLINE;
use super::{Mode, Side};
use crate::block::{Address, Keyword};
use crate::command::Plane;
use crate::diag::Code;
use crate::dialect::Dialect;
use crate::interp::state::State;
use crate::interp::words::{At, Words};
use crate::interp::{BlockResult, Ctx, Interpreter, fmt_code, whole_number};
use alloc::format;
use alloc::string::String;

impl Interpreter {
    /// Rejects the codes a block may not use while compensation is on (the state `st` at
    /// the block's start), at the code.
    pub(in crate::interp) fn comp_rules(
        &self,
        ctx: &Ctx<'_>,
        w: &Words,
        st: &State,
    ) -> BlockResult {
        if st.comp.is_none() {
            return Ok(());
        }
        let linuxcnc = self.dialect == Dialect::LinuxCnc;
        let fail = |at: At, msg: String| Err(ctx.err(Code::CutterComp, at, msg));
        for &(g, at) in &w.g {
            let msg = match g {
                170 | 180 | 190 => {
                    let plane = match g {
                        170 => Plane::Xy,
                        180 => Plane::Zx,
                        _ => Plane::Yz,
                    };
                    if plane == st.plane {
                        continue;
                    }
                    "Cannot change planes with cutter radius compensation on"
                }
                530 => "Cannot use G53 with cutter radius comp",
                280 | 300 => "Cannot use G28 or G30 with cutter radius comp",
                520 | 920..=923 => "Cannot change axis offsets with cutter radius comp",
                540..=590 | 591..=593 | 5000 => {
                    "Cannot change coordinate systems with cutter radius compensation on"
                }
                100 if self.g10_sets_active_system(w, st) => {
                    "Cannot change the active coordinate system with cutter radius compensation on"
                }
                610 | 611 | 640 if linuxcnc => {
                    "Cannot change control mode with cutter radius compensation on"
                }
                980 | 990 if linuxcnc => {
                    "Cannot change retract mode with cutter radius compensation on"
                }
                730 | 810..=890 => "Cannot use canned cycles with cutter radius compensation on",
                382..=385 => "Cannot probe with cutter radius comp on",
                50 | 51 if self.dialect == Dialect::Fanuc => continue,
                50 | 51 | 52 | 62 => SPLINE,
                _ => continue,
            };
            return fail(at, String::from(msg));
        }
        if let Some(&(_, at)) = ctx.block.keywords.iter().find(|k| k.0 == Keyword::Bspline) {
            return fail(At { offset: at, len: 7 }, String::from(SPLINE));
        }
        for &(m, at) in &w.m {
            match m {
                6 => {
                    return fail(
                        at,
                        String::from("Cannot change tools with cutter radius compensation on"),
                    );
                }
                48..=53 => {
                    return fail(
                        at,
                        format!(
                            "Cannot change overrides (M{m}) with cutter radius compensation on"
                        ),
                    );
                }
                _ => {}
            }
        }
        Ok(())
    }

    /// `G10 L2`/`L20` of the active work offset (P0 or its own P).
    fn g10_sets_active_system(&self, w: &Words, st: &State) -> bool {
        let l = w.peek(Address::Letter(b'L')).map(|s| s.value);
        let p = w
            .peek(Address::Letter(b'P'))
            .and_then(|s| whole_number(s.value));
        matches!(l, Some(2.0 | 20.0))
            && p.is_some_and(|p| p == 0 || (st.coord < 6 && p as usize == st.coord + 1))
    }

    /// G40, G41, G42, G41.1, G42.1 of the block, after its plane and units are set.
    pub(in crate::interp) fn cutter_comp_code(
        &mut self,
        ctx: &Ctx<'_>,
        w: &mut Words,
        st: &mut State,
    ) -> BlockResult {
        let Some(&(g, at)) =
            w.g.iter()
                .find(|(g, _)| matches!(g, 400 | 410 | 420 | 411 | 421))
        else {
            return Ok(());
        };
        let err = |msg: String| Err(ctx.err(Code::CutterComp, at, msg));
        if g == 400 {
            self.comp.off(&mut self.out);
            st.comp = None;
            return Ok(());
        }
        if st.comp.is_some() {
            return err(String::from("Cannot turn cutter radius comp on when on"));
        }
        if st.plane == Plane::Yz {
            return err(String::from(
                "Cutter radius compensation allowed only in XY, XZ planes",
            ));
        }
        let mut side = if matches!(g, 410 | 411) {
            Side::Left
        } else {
            Side::Right
        };
        let d_at = w.at(Address::Letter(b'D')).unwrap_or(at);
        let mut radius_mm = if matches!(g, 411 | 421) {
            let Some(d) = w.take(b'D') else {
                return err(format!("G{} with no D word", fmt_code(g)));
            };
            if w.has(b'L') {
                if st.plane != Plane::Zx {
                    return err(format!(
                        "G{} with L word, but plane is not G18",
                        fmt_code(g)
                    ));
                }
                // The orientation of a lathe tool: a mill's cutter is round, so it is not used.
                w.take(b'L');
            }
            d * st.lin_scale() / 2.0
        } else {
            let tool = match w.take(b'D') {
                Some(d) if d < 0.0 => {
                    return Err(ctx.err(
                        Code::CutterComp,
                        d_at,
                        "Negative D word tool radius index used",
                    ));
                }
                Some(d) => whole_number(d).ok_or_else(|| {
                    ctx.err(
                        Code::CutterComp,
                        d_at,
                        format!("G{} requires D word to be a whole number", fmt_code(g)),
                    )
                })?,
                None if self.dialect == Dialect::Siemens && st.tool_loaded == 0 => st.tool_selected,
                None => st.tool_loaded,
            };
            tool_radius_mm(&st.tools, tool).ok_or_else(|| {
                ctx.err(
                    Code::CutterComp,
                    d_at,
                    format!(
                        "tool {tool} is not in the machine's tool table: G{} takes the cutter \
                         diameter from its diameter_mm",
                        fmt_code(g)
                    ),
                )
            })?
        };
        if radius_mm < 0.0 {
            radius_mm = -radius_mm;
            side = match side {
                Side::Left => Side::Right,
                Side::Right => Side::Left,
            };
        }
        st.comp = Some(Mode { side, radius_mm });
        self.comp.on();
        Ok(())
    }
}

/// Half the diameter of tool `n` from the running tool table, mm; tool 0 (none) has radius 0.
fn tool_radius_mm(tools: &[crate::config::Tool], n: u32) -> Option<f64> {
    if n == 0 {
        return Some(0.0);
    }
    let tool = tools.iter().find(|t| t.number == n)?;
    Some(tool.diameter_mm / 2.0)
}
