//! Fanuc-style subprograms: `M98 P<n> [L<k>]` calls the numbered program `O<n>` of the same
//! file `k` times (once without L, not at all with L0); `M99` returns from it. In the Fanuc
//! dialect a P of more than four digits without L holds the count in its leading digits
//! (`M98 P30010` runs O10 three times), as on the Fanuc 0i/16i.
//!
//! The program may stand anywhere after the call (usually after the main program's M30): the
//! rest of the file is read ahead until it is found, keeping the main-program lines passed
//! over for later. `#1`..`#30` and every other parameter are shared with the caller. `M99` in
//! the main program restarts it from its first line, as on Fanuc (an endless program): a pass
//! that ends in the same state and with the same parameters as the pass before is reported as
//! repeating without end, other passes run until the executed-blocks limit stops them; a main
//! program longer than [`RESTART_BYTES`] cannot be restarted.

use super::define::mixed_m98;
use super::*;

/// What a block asked of the control flow with M98, M99 or M73, taken after it executed.
#[derive(Debug, Clone, Default)]
pub struct FlowRequest {
    /// `M98 P.. L..`.
    pub call: Option<FanucCall>,
    /// `M99`.
    pub ret: bool,
    /// `M73`: the modal state to restore on return.
    pub save: Option<Box<State>>,
    /// The M word that asked.
    pub site: Span,
}

/// What a pass of the main program leaves behind: the modal state (position included) and
/// the parameters. Two passes that end the same repeat without end.
#[derive(Debug, Clone, PartialEq)]
pub(super) struct Pass {
    state: State,
    params: crate::interp::Params,
}

/// An `M98` call.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct FanucCall {
    /// The program number.
    pub program: u32,
    /// How often it runs.
    pub runs: u32,
}

impl FanucCall {
    /// The call of `M98 P<p> [L<l>]` in `dialect`.
    pub fn new(dialect: Dialect, p: u32, l: Option<u32>) -> FanucCall {
        match l {
            None if dialect == Dialect::Fanuc && p > 9999 => FanucCall {
                program: p % 10_000,
                runs: p / 10_000,
            },
            _ => FanucCall {
                program: p,
                runs: l.unwrap_or(1),
            },
        }
    }
}

impl Flow {
    /// Carries out what a block asked with M73, M98 and M99.
    pub fn request(
        &mut self,
        req: FlowRequest,
        info: &LineInfo,
        interp: &mut Interpreter,
        out: &mut Vec<Diagnostic>,
    ) {
        if let Some(state) = req.save {
            self.save_modes(state);
        }
        if let Some(call) = req.call {
            self.m98(call, req.site, info, interp, out);
        }
        if req.ret {
            self.m99(req.site, interp, out);
        }
    }

    /// `M98`: calls the program, or searches the rest of the file for it.
    fn m98(
        &mut self,
        call: FanucCall,
        site: Span,
        info: &LineInfo,
        interp: &mut Interpreter,
        out: &mut Vec<Diagnostic>,
    ) {
        if call.runs == 0 {
            return;
        }
        let name = format!("{}", call.program);
        let origin = self.origin_for(info, site);
        let r = match self.subs.get(&name).map(|s| s.style) {
            Some(Style::OSub | Style::Proc) => Err(mixed_m98(&name, site)),
            Some(Style::Numbered) => {
                self.enter(name, Style::Numbered, &[], call.runs, origin, interp)
            }
            None if self.eof => Err(Diagnostic::error(
                Code::UndefinedSub,
                site,
                format!("M98 P{name}: the file has no program O{name}"),
            )),
            None => {
                self.scan = Some(Scan {
                    style: Style::Numbered,
                    program: name,
                    runs: call.runs,
                    site,
                    origin,
                });
                Ok(())
            }
        };
        if let Err(e) = r {
            out.push(e);
        }
    }

    /// `M99`: returns from a numbered program (or runs it again while an L count is left), or
    /// restarts the main program.
    fn m99(&mut self, site: Span, interp: &mut Interpreter, out: &mut Vec<Diagnostic>) {
        let n = self.frames.len() - 1;
        match self.frames[n].body.as_mut() {
            Some(b) if b.style == Style::OSub => out.push(Diagnostic::error(
                Code::ControlFlow,
                site,
                format!(
                    "M99 inside o{} sub: o-word subroutines return with endsub or return",
                    b.name
                ),
            )),
            Some(b) if b.runs_left > 0 => {
                b.runs_left -= 1;
                b.next = b.lines.start;
                self.frames[n].open.clear();
                self.frames[n].labels.clear();
            }
            Some(_) => self.leave(None, site, interp),
            None if self.tape => {
                let pass = Pass {
                    state: interp.state.clone(),
                    params: interp.params.clone(),
                };
                if self.restarted.as_deref() == Some(&pass) {
                    out.push(Diagnostic::error(
                        Code::FlowLimit,
                        site,
                        "M99 restarts the main program from its first line, and this pass \
                         ended as the one before it: the program repeats without end",
                    ));
                    self.halted = true;
                    return;
                }
                self.restarted = Some(Box::new(pass));
                self.main_pc = self.window.base;
                self.frames[0].open.clear();
            }
            None => {
                out.push(Diagnostic::error(
                    Code::FlowLimit,
                    site,
                    format!(
                        "M99 in the main program restarts it from its first line, but only a \
                         main program of at most {RESTART_BYTES} bytes is kept for that"
                    ),
                ));
                self.halted = true;
            }
        }
    }
}
