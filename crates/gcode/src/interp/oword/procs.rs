//! Siemens subprograms: `NAME [P n]` or `L100 [P n]` on a block of its own calls the
//! subprogram `n` times (once without P, not at all with P0).
//!
//! The body is found, in this order: a `PROC NAME` of the program's file read before the
//! call; the file `NAME.SPF` (or `NAME.MPF`, any case) on the subroutine path, whose lines
//! after its `PROC` line (if any) are the body; a `PROC NAME` further on in the file (read
//! ahead as for `M98`, usually after the main program's `M30`). In the program's file a body
//! runs from its `PROC` line to the next `PROC` or the end of the file. `M17` and `RET`
//! return, and so does the end of the body. R parameters are shared with the caller; `DEF`
//! variables are the subprogram's own. `M17` in the main program ends it, as `M30` does
//! (as on the control); `RET` there is an error. Calls nest [`MAX_CALL_DEPTH`] deep.

use super::define::SubFile;
use super::*;
use crate::block::Value;
use crate::parse::LineParser;
use crate::statement::Flow as S;

/// The subroutine file a call waits for.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Wanted<'a> {
    /// `name.ngc` (LinuxCNC; `name` lower case).
    Ngc(&'a str),
    /// `NAME.SPF` or `NAME.MPF`, any case (Siemens; `NAME` upper case).
    Siemens(&'a str),
}

/// The message for a Siemens call of a subprogram found nowhere.
pub(super) fn undefined(name: &str) -> String {
    format!(
        "{name} is neither a Siemens keyword contour supports nor a subprogram: no PROC {name} \
         in the file and no {name}.SPF on the subroutine path"
    )
}

/// The code for a call found nowhere: `undefined-sub` for numbered programs (`L100`, `M98`),
/// `unsupported` for a name (most likely a keyword contour does not know).
pub(super) fn undefined_code(scan: &Scan) -> Code {
    let numbered = scan
        .program
        .strip_prefix('L')
        .is_some_and(|d| !d.is_empty() && d.bytes().all(|b| b.is_ascii_digit()));
    if scan.style == Style::Proc && !numbered {
        Code::Unsupported
    } else {
        Code::UndefinedSub
    }
}

impl Flow {
    /// `NAME [P n]`: calls the subprogram, or asks for its file.
    #[allow(clippy::too_many_arguments)]
    pub(super) fn call_proc(
        &mut self,
        name: &str,
        repeats: Option<Value>,
        block: &Block,
        info: &LineInfo,
        site: Span,
        interp: &mut Interpreter,
    ) -> Result<(), Diagnostic> {
        let runs = match repeats {
            None => 1,
            Some(v) => {
                let ctx = Ctx { block };
                let p = interp.params.eval(block, v).map_err(|e| {
                    let mut d = ctx.eval_error(At { offset: 0, len: 1 }, e);
                    d.span = site;
                    d
                })?;
                whole_number(p).ok_or_else(|| {
                    Diagnostic::error(
                        Code::ControlFlow,
                        site,
                        format!("{name} P{p}: the repeat count must be a whole number"),
                    )
                })?
            }
        };
        if runs == 0 {
            return Ok(());
        }
        let origin = self.origin_for(info, site);
        let name = String::from(name);
        match self.subs.get(&name).map(|s| s.style) {
            Some(Style::Proc) => self.enter(name, Style::Proc, &[], runs, origin, interp),
            Some(_) | None if self.missing.contains(&name) => Err(self.nowhere(&name, site)),
            _ => {
                self.pending = Some(Pending {
                    style: Style::Proc,
                    name,
                    args: Vec::new(),
                    runs,
                    site,
                    origin,
                });
                Ok(())
            }
        }
    }

    /// The error for a call of a subprogram found nowhere.
    fn nowhere(&self, name: &str, site: Span) -> Diagnostic {
        let scan = Scan {
            style: Style::Proc,
            program: String::from(name),
            runs: 0,
            site,
            origin: None,
        };
        Diagnostic::error(undefined_code(&scan), site, undefined(name))
    }

    /// Answers a Siemens call's file request: the file's body runs, or the rest of the
    /// program's file is searched for `PROC NAME`.
    pub(super) fn provide_proc(
        &mut self,
        p: Pending,
        found: Result<Option<SubFile>, String>,
        parser: &LineParser,
        scratch: &mut Block,
        interp: &mut Interpreter,
        out: &mut Vec<Diagnostic>,
    ) {
        let file = match found {
            Ok(Some(file)) => file,
            Ok(None) if !self.eof => {
                self.scan = Some(Scan {
                    style: Style::Proc,
                    program: p.name,
                    runs: p.runs,
                    site: p.site,
                    origin: p.origin,
                });
                return;
            }
            Ok(None) => {
                out.push(self.nowhere(&p.name, p.site));
                self.missing.insert(p.name);
                return;
            }
            Err(e) => {
                out.push(Diagnostic::error(
                    Code::UndefinedSub,
                    p.site,
                    format!("{}: {e}", p.name),
                ));
                self.missing.insert(p.name);
                return;
            }
        };
        if !self.define_spf(&p.name, &file, p.site, parser, scratch, out) {
            return;
        }
        if let Err(mut e) = self.enter(p.name, Style::Proc, &[], p.runs, p.origin, interp) {
            e.span = p.site;
            out.push(e);
        }
    }

    /// Reads a subprogram file: its lines after a first `PROC` line, up to a second one.
    fn define_spf(
        &mut self,
        name: &str,
        file: &SubFile,
        site: Span,
        parser: &LineParser,
        scratch: &mut Block,
        out: &mut Vec<Diagnostic>,
    ) -> bool {
        let Some(id) = self.register_file(file, site, out) else {
            return false;
        };
        let first = self.store.len() as u32;
        let mut started = false;
        let mut start = 0usize;
        for (i, text) in file.text.split(|&b| b == b'\n').enumerate() {
            let text = text.strip_suffix(b"\r").unwrap_or(text);
            let number = u32::try_from(i + 1).unwrap_or(u32::MAX);
            let line_start = start as u64;
            start += text.len() + 1;
            let proc = parser.parse(text, scratch).is_ok()
                && matches!(
                    scratch.statement.as_ref().map(|s| &s.flow),
                    Some(S::Proc(_))
                );
            if proc && started {
                break;
            }
            started |= proc || !scratch.is_empty();
            if !proc {
                self.store.push(number, line_start, id, text);
            }
        }
        self.subs.insert(
            String::from(name),
            Sub {
                style: Style::Proc,
                body: first..self.store.len() as u32,
                line: 1,
            },
        );
        let info = LineInfo {
            number: site.line,
            start: site.start,
            file: MAIN_FILE,
        };
        self.check_kept(&info, out);
        true
    }

    /// Starts reading `PROC NAME` of the program's file.
    pub(super) fn begin_proc(&mut self, info: &LineInfo, block: &Block, out: &mut Vec<Diagnostic>) {
        let Some(s) = &block.statement else { return };
        let S::Proc(name) = &s.flow else { return };
        let span = line_span(info, s.offset, s.len);
        let mut drop = false;
        if let Some(sub) = self.subs.get(name) {
            out.push(Diagnostic::error(
                Code::ControlFlow,
                span,
                format!("PROC {name} is already defined at line {}", sub.line),
            ));
            drop = true;
        }
        self.def = Some(Def {
            name: name.clone(),
            style: Style::Proc,
            first: self.store.len() as u32,
            line: info.number,
            span,
            nest: Vec::new(),
            drop,
        });
    }

    /// A line of a `PROC` body in the program's file: kept, or the next `PROC`.
    pub(super) fn proc_line(
        &mut self,
        info: &LineInfo,
        text: &[u8],
        block: &Block,
        parsed: bool,
        interp: &mut Interpreter,
        out: &mut Vec<Diagnostic>,
    ) {
        let next = parsed && matches!(block.statement.as_ref().map(|s| &s.flow), Some(S::Proc(_)));
        if next {
            self.finish_def(interp, out);
            self.begin_proc(info, block, out);
            return;
        }
        if self.def.as_ref().is_some_and(|d| !d.drop) {
            self.store.push(info.number, info.start, info.file, text);
            self.check_kept(info, out);
        }
    }

    /// `RET`, and `M17` in a subprogram: returns (or runs the body again while P repeats are
    /// left).
    pub(super) fn ret_proc(
        &mut self,
        site: Span,
        interp: &mut Interpreter,
    ) -> Result<(), Diagnostic> {
        let n = self.frames.len() - 1;
        match self.frames[n].body.as_mut() {
            None => Err(Diagnostic::error(
                Code::ControlFlow,
                site,
                "RET outside a subprogram (the main program ends with M30)",
            )),
            Some(b) if b.runs_left > 0 => {
                b.runs_left -= 1;
                b.next = b.lines.start;
                self.frames[n].open.clear();
                Ok(())
            }
            Some(_) => {
                self.leave(None, site, interp);
                Ok(())
            }
        }
    }
}
