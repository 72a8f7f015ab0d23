//! Calling and returning: `o<n> call [args]`, `o<n> return [value]`, `o<n> endsub [value]`,
//! subroutine files, and M73's modal state.
//!
//! A call evaluates its arguments, clears `#<_value>` and `#<_value_returned>`, puts `#1`..`#30`
//! and the caller's local named parameters aside and sets `#1`..`#n` from the arguments
//! (`#n+1`..`#30` keep the caller's values). A return restores them, then a value sets
//! `#<_value>` and `#<_value_returned>` = 1, and the modal state saved by an M73 in the
//! subroutine is restored (not the motion mode). `#31` and up and `#<_global>` names are shared.
//! A subroutine must be defined before it is called; otherwise `name.ngc` is looked up on the
//! subroutine path. Calls nest at most [`MAX_CALL_DEPTH`] deep.

use super::define::SubFile;
use super::*;
use crate::parse::LineParser;

impl Flow {
    /// `o<label> call [args]`.
    pub(super) fn call(
        &mut self,
        label: String,
        block: &Block,
        info: &LineInfo,
        site: Span,
        interp: &mut Interpreter,
    ) -> Result<(), Diagnostic> {
        let mut args = Vec::with_capacity(block.oargs.len());
        for i in 0..block.oargs.len() {
            args.push(self.arg(block, i, interp)?.unwrap_or(0.0));
        }
        let origin = self.origin_for(info, site);
        match self.subs.get(&label) {
            Some(s) if s.style == Style::Numbered => Err(Diagnostic::error(
                Code::ControlFlow,
                site,
                format!(
                    "o{label} is a numbered program (O{label} ... M99, line {}); call it with \
                     M98 P{label}",
                    s.line
                ),
            )),
            Some(_) => self.enter(label, Style::OSub, &args, 1, origin, interp),
            None if self.missing.contains(&label) => Err(Diagnostic::error(
                Code::UndefinedSub,
                site,
                format!("o{label} is not defined, and no subroutine file defines it"),
            )),
            None => {
                self.pending = Some(Pending {
                    style: Style::OSub,
                    name: label,
                    args,
                    runs: 1,
                    site,
                    origin,
                });
                Ok(())
            }
        }
    }

    /// Where a subroutine file called from this line is reported: at this line when it is in
    /// the program's file, else where the running file subroutine is reported.
    pub(super) fn origin_for(&self, info: &LineInfo, site: Span) -> Option<Origin> {
        if info.file == MAIN_FILE {
            Some(Origin {
                line: info.number,
                span: site,
            })
        } else {
            self.origin()
        }
    }

    /// Starts running the defined subroutine `name` (`runs` times for `M98 ... L<runs>`).
    pub(super) fn enter(
        &mut self,
        name: String,
        style: Style,
        args: &[f64],
        runs: u32,
        origin: Option<Origin>,
        interp: &mut Interpreter,
    ) -> Result<(), Diagnostic> {
        let site = origin.map_or(Span::default(), |o| o.span);
        if self.frames.len() > MAX_CALL_DEPTH {
            return Err(Diagnostic::error(
                Code::FlowLimit,
                site,
                format!(
                    "calling {} would nest subroutine calls deeper than {MAX_CALL_DEPTH} levels",
                    style.shown(&name)
                ),
            ));
        }
        let Some(lines) = self.subs.get(&name).map(|s| s.body.clone()) else {
            return Ok(());
        };
        let scope = match style {
            Style::OSub => {
                interp.params.set_named("_value", 0.0);
                interp.params.set_named("_value_returned", 0.0);
                Some(interp.params.enter_call(args))
            }
            Style::Numbered => None,
            // DEF variables are the subprogram's own.
            Style::Proc => Some(interp.params.enter_call(&[])),
        };
        self.frames.push(Frame {
            body: Some(Body {
                next: lines.start,
                lines,
                name,
                style,
                scope,
                runs_left: runs.saturating_sub(1),
                saved_modes: None,
                origin,
            }),
            ..Frame::default()
        });
        interp.set_in_subprogram(style == Style::Proc);
        Ok(())
    }

    /// Answers [`Flow::wants_file`]: the subroutine file found on the path (`Ok(None)`: none,
    /// `Err`: it could not be read). The waiting call then runs, or is reported.
    #[allow(clippy::too_many_arguments)]
    pub fn provide(
        &mut self,
        found: Result<Option<SubFile>, String>,
        parser: &LineParser,
        scratch: &mut Block,
        interp: &mut Interpreter,
        out: &mut Vec<Diagnostic>,
    ) {
        let Some(p) = self.pending.take() else { return };
        if p.style == Style::Proc {
            self.provide_proc(p, found, parser, scratch, interp, out);
            return;
        }
        let undefined = |msg: String| Diagnostic::error(Code::UndefinedSub, p.site, msg);
        let defined = match found {
            Ok(Some(file)) => {
                self.define_file(&p.name, &file, p.site, parser, scratch, interp, out)
            }
            Ok(None) => {
                out.push(undefined(format!(
                    "o{} is not defined before this call, and no {}.ngc is on the \
                     subroutine path",
                    p.name,
                    file_stem(&p.name)
                )));
                false
            }
            Err(e) => {
                out.push(undefined(format!("o{}: {e}", p.name)));
                false
            }
        };
        if !defined {
            self.missing.insert(p.name);
            return;
        }
        if let Err(mut e) = self.enter(p.name, Style::OSub, &p.args, 1, p.origin, interp) {
            e.span = p.site;
            out.push(e);
        }
    }

    /// `o<label> return [value]` or `o<label> endsub [value]`.
    pub(super) fn ret(
        &mut self,
        label: &str,
        kw: OKeyword,
        block: &Block,
        site: Span,
        interp: &mut Interpreter,
        out: &mut Vec<Diagnostic>,
    ) -> Result<(), Diagnostic> {
        let value = self.arg(block, 0, interp)?;
        let err = |msg: String| Err(Diagnostic::error(Code::ControlFlow, site, msg));
        match self.frames.last().and_then(|f| f.body.as_ref()) {
            None => return err(format!("o{label} {} outside a subroutine", kw.name())),
            Some(b) if b.style == Style::Numbered => {
                return err(format!(
                    "o{label} {} inside the numbered program O{}, which returns with M99",
                    kw.name(),
                    b.name
                ));
            }
            Some(b) if b.name != label => {
                return err(format!(
                    "o{label} {} inside o{}: the label names another subroutine",
                    kw.name(),
                    b.name
                ));
            }
            Some(_) => {}
        }
        if kw == OKeyword::EndSub {
            for o in &self.top().open {
                out.push(unclosed(o, &format!("o{label} endsub")));
            }
        }
        self.leave(value, site, interp);
        Ok(())
    }

    /// Returns from the running subroutine: restores what its call put aside, sets the return
    /// value, restores M73's modal state (events at `site`).
    pub(super) fn leave(&mut self, value: Option<f64>, site: Span, interp: &mut Interpreter) {
        if self.frames.len() < 2 {
            return;
        }
        let Some(body) = self.frames.pop().and_then(|f| f.body) else {
            return;
        };
        let in_proc = self.top().body.as_ref().map(|b| b.style) == Some(Style::Proc);
        interp.set_in_subprogram(in_proc);
        if let Some(scope) = body.scope {
            interp.params.leave_call(scope);
        }
        if let Some(v) = value {
            interp.params.set_named("_value", v);
            interp.params.set_named("_value_returned", 1.0);
        }
        if let Some(saved) = body.saved_modes {
            interp.restore_modes(&saved, site);
        }
    }

    /// M73: saves the modal state, restored when the running subroutine returns (no effect in
    /// the main program).
    pub(super) fn save_modes(&mut self, state: Box<State>) {
        if let Some(b) = self.top_mut().body.as_mut() {
            b.saved_modes = Some(state);
        }
    }
}
