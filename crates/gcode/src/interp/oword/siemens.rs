//! Siemens structured control flow: `IF`/`ELSE`/`ENDIF`, `WHILE`/`ENDWHILE`,
//! `FOR var=a TO b`/`ENDFOR` (steps of 1, the last value evaluated once, no run when a > b),
//! `REPEAT`/`UNTIL`, `LOOP`/`ENDLOOP` (left only by a jump, else stopped by
//! `max_replayed_blocks`).
//!
//! Structures nest by position, not by label: a closer closes the innermost open structure
//! of its call level and must match it. A condition is true when it is not zero; one that
//! cannot be evaluated is reported and counts as false.

use super::jumps::SkipTo;
use super::*;
use crate::block::{ParamRef, Value};
use crate::statement::Flow as S;

/// A `FOR` loop's counter and the value it runs to.
#[derive(Debug, Clone, PartialEq)]
pub(super) struct Counter {
    var: ParamRef,
    to: f64,
}

impl Flow {
    /// Runs a Siemens statement (the line is not skipped).
    pub fn statement(
        &mut self,
        block: &Block,
        info: &LineInfo,
        live_text: Option<&[u8]>,
        interp: &mut Interpreter,
        out: &mut Vec<Diagnostic>,
    ) {
        let Some(s) = &block.statement else { return };
        let site = line_span(info, s.offset, s.len);
        let r = match &s.flow {
            S::If(c) => {
                let taken = self.cond(block, *c, site, interp, out);
                self.open_siemens(Construct::SiemensIf, None, info, site, live_text);
                self.branch_siemens(taken);
                Ok(())
            }
            S::IfGoto(c, jump) => {
                if self.cond(block, *c, site, interp, out) {
                    self.goto(jump, site, out);
                }
                Ok(())
            }
            S::Else => self.innermost(Construct::SiemensIf, "ELSE", site).map(|i| {
                if self.top().open[i].taken {
                    self.skip_jump(SkipTo::EndIf);
                } else {
                    self.branch_siemens(true);
                }
            }),
            S::EndIf => self
                .innermost(Construct::SiemensIf, "ENDIF", site)
                .map(|i| self.top_mut().open.truncate(i)),
            S::While(c) => {
                let here = self.here;
                let retest =
                    self.top().open.last().is_some_and(|o| {
                        o.construct == Construct::SiemensWhile && o.opened == here
                    });
                if !retest {
                    self.open_siemens(Construct::SiemensWhile, None, info, site, live_text);
                }
                if !self.cond(block, *c, site, interp, out) {
                    self.skip_jump(SkipTo::Exit);
                }
                Ok(())
            }
            S::EndWhile => self
                .innermost(Construct::SiemensWhile, "ENDWHILE", site)
                .map(|i| {
                    let start = self.top().open[i].restart();
                    self.jump(start);
                }),
            S::For { var, from, to } => {
                self.for_head(block, var, *from, *to, info, site, live_text, interp)
            }
            S::EndFor => self.end_for(site, interp),
            S::Repeat | S::Loop => {
                let construct = if s.flow == S::Repeat {
                    Construct::SiemensRepeat
                } else {
                    Construct::SiemensLoop
                };
                self.open_siemens(construct, None, info, site, live_text);
                Ok(())
            }
            S::Until(c) => self
                .innermost(Construct::SiemensRepeat, "UNTIL", site)
                .map(|i| {
                    if self.cond(block, *c, site, interp, out) {
                        self.top_mut().open.truncate(i);
                    } else {
                        let start = self.top().open[i].restart();
                        self.jump(start);
                    }
                }),
            S::EndLoop => self
                .innermost(Construct::SiemensLoop, "ENDLOOP", site)
                .map(|i| {
                    let start = self.top().open[i].restart();
                    self.jump(start);
                }),
            S::Goto(jump) => {
                self.goto(jump, site, out);
                Ok(())
            }
            // The main program's own header (a definition further on is read, not run).
            S::Proc(_) => Ok(()),
            S::Ret => self.ret_proc(site, interp),
            S::Call { name, repeats } => self.call_proc(name, *repeats, block, info, site, interp),
        };
        if let Err(e) = r {
            out.push(e);
        }
    }

    /// Evaluates a condition; an error is reported and counts as false.
    fn cond(
        &self,
        block: &Block,
        v: Value,
        site: Span,
        interp: &Interpreter,
        out: &mut Vec<Diagnostic>,
    ) -> bool {
        match interp.params.eval(block, v) {
            Ok(v) => v != 0.0,
            Err(e) => {
                let mut d = Ctx { block }.eval_error(At { offset: 0, len: 1 }, e);
                d.span = site;
                out.push(d);
                false
            }
        }
    }

    /// Opens a Siemens structure at the current line.
    fn open_siemens(
        &mut self,
        construct: Construct,
        counter: Option<Counter>,
        info: &LineInfo,
        site: Span,
        live_text: Option<&[u8]>,
    ) {
        let here = self.here;
        self.top_mut().open.push(Open {
            label: String::new(),
            construct,
            taken: false,
            left: 0,
            opened: here,
            span: site,
            counter,
        });
        // A main-program WHILE is come back to: keep its line.
        if self.frames.len() == 1
            && construct == Construct::SiemensWhile
            && !self.window.holds(here)
            && let Some(text) = live_text
        {
            self.window.reset(here);
            self.window
                .lines
                .push(info.number, info.start, info.file, text);
        }
    }

    /// After `IF` or `ELSE`: runs the branch when `taken`, else skips to the next branch.
    fn branch_siemens(&mut self, taken: bool) {
        if let Some(o) = self.top_mut().open.last_mut() {
            o.taken = taken;
        }
        if !taken {
            self.skip_jump(SkipTo::Branch);
        }
    }

    /// Index of the innermost open structure, which `kw` must close or continue.
    fn innermost(&self, construct: Construct, kw: &str, site: Span) -> Result<usize, Diagnostic> {
        let open = &self.top().open;
        match open.last() {
            Some(o) if o.construct == construct => Ok(open.len() - 1),
            Some(o) => Err(Diagnostic::error(
                Code::ControlFlow,
                site,
                format!(
                    "{kw} does not match the open {} (line {}), which {} closes",
                    o.construct.name(),
                    o.span.line,
                    o.construct.closer()
                ),
            )),
            None => Err(Diagnostic::error(
                Code::ControlFlow,
                site,
                format!("{kw} without an open {}", construct.name()),
            )),
        }
    }

    /// `FOR var=from TO to`: sets the counter, runs the body when from <= to.
    #[allow(clippy::too_many_arguments)]
    fn for_head(
        &mut self,
        block: &Block,
        var: &ParamRef,
        from: Value,
        to: Value,
        info: &LineInfo,
        site: Span,
        live_text: Option<&[u8]>,
        interp: &mut Interpreter,
    ) -> Result<(), Diagnostic> {
        let ctx = Ctx { block };
        let eval = |v| {
            interp.params.eval(block, v).map_err(|e| {
                let mut d = ctx.eval_error(At { offset: 0, len: 1 }, e);
                d.span = site;
                d
            })
        };
        let (from, to) = match (eval(from), eval(to)) {
            (Ok(a), Ok(b)) => (a, b),
            (Err(e), _) | (_, Err(e)) => {
                // The body is skipped, its ENDFOR still matches.
                self.open_siemens(Construct::SiemensFor, None, info, site, live_text);
                self.skip_jump(SkipTo::Exit);
                return Err(e);
            }
        };
        if let ParamRef::Named(name) = var
            && interp.params.get_named(name).is_none()
        {
            self.open_siemens(Construct::SiemensFor, None, info, site, live_text);
            self.skip_jump(SkipTo::Exit);
            return Err(Diagnostic::error(
                Code::ControlFlow,
                site,
                format!(
                    "FOR counter {} is not defined (DEF INT {0} defines it)",
                    name.to_ascii_uppercase()
                ),
            ));
        }
        set_counter(interp, var, from);
        let counter = Counter {
            var: var.clone(),
            to,
        };
        self.open_siemens(Construct::SiemensFor, Some(counter), info, site, live_text);
        if from > to {
            self.skip_jump(SkipTo::Exit);
        }
        Ok(())
    }

    /// `ENDFOR`: the counter goes up by 1; the body runs again while it is at most the last
    /// value.
    fn end_for(&mut self, site: Span, interp: &mut Interpreter) -> Result<(), Diagnostic> {
        let i = self.innermost(Construct::SiemensFor, "ENDFOR", site)?;
        let Some(counter) = self.top().open[i].counter.clone() else {
            self.top_mut().open.truncate(i);
            return Ok(());
        };
        let now = match &counter.var {
            ParamRef::R(n) => interp.params.get_r(usize::from(*n)),
            ParamRef::Named(name) => interp.params.get_named(name),
            ParamRef::Numbered(_) => None,
        }
        .unwrap_or(f64::INFINITY)
            + 1.0;
        set_counter(interp, &counter.var, now);
        if now <= counter.to {
            let start = self.top().open[i].restart();
            self.jump(start);
        } else {
            self.top_mut().open.truncate(i);
        }
        Ok(())
    }
}

/// Sets a `FOR` counter.
fn set_counter(interp: &mut Interpreter, var: &ParamRef, v: f64) {
    match var {
        ParamRef::R(n) => interp.params_mut().set_r(usize::from(*n), v),
        ParamRef::Named(name) => interp.params_mut().set_named(name, v),
        ParamRef::Numbered(_) => {}
    }
}
