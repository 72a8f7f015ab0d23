//! Reading subroutine definitions into the store.
//!
//! - `o<n> sub` ... `o<n> endsub`: the body ends at the `endsub` of the same label. A `sub` or
//!   a numbered program inside it is an error (subroutines do not nest), so is an `endsub` of
//!   another label.
//! - `O<n>` (a numbered program, Fanuc style): the body ends at its first `M99` that is not
//!   block-deleted and not inside an O-word construct of the body; without one, at the next
//!   numbered program or the end of the file (an error: every numbered program ends with M99).
//! - A subroutine file holds one `o<name> sub` ... `o<name> endsub`; other lines are ignored.
//!
//! A definition is read wherever it stands (also inside a skipped branch); defining a name
//! twice is an error and the second body is dropped. Lines of a definition are not run and
//! their parse errors are reported when they run.

use super::*;
use crate::parse::LineParser;

/// A subroutine file found for a call.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct SubFile {
    /// Its path, as shown in messages.
    pub path: String,
    /// Its bytes.
    pub text: Vec<u8>,
}

impl Flow {
    /// True when the block starts a definition: `o<n> sub`, or `O<n>` other than the main
    /// program's number (the first block of the program).
    pub(super) fn starts_def(&self, block: &Block) -> bool {
        if let Some(s) = &block.statement {
            return matches!(s.flow, crate::statement::Flow::Proc(_))
                && (self.started || self.scan.is_some());
        }
        match block.oword.as_ref().map(|o| o.keyword) {
            Some(OKeyword::Sub) => true,
            Some(OKeyword::Program) => self.started || self.scan.is_some(),
            _ => false,
        }
    }

    /// Starts reading the definition that `block` opens.
    pub(super) fn begin_def(
        &mut self,
        info: &LineInfo,
        block: &Block,
        interp: &Interpreter,
        out: &mut Vec<Diagnostic>,
    ) {
        if block.statement.is_some() {
            self.begin_proc(info, block, out);
            return;
        }
        let Some(o) = &block.oword else { return };
        let span = line_span(info, o.offset, o.len);
        let style = if o.keyword == OKeyword::Sub {
            Style::OSub
        } else {
            Style::Numbered
        };
        let (name, mut drop) = match self.label(o, block, interp) {
            Ok(n) => (n, false),
            Err(e) => {
                out.push(e);
                (String::new(), true)
            }
        };
        if let Some(s) = self.subs.get(&name) {
            out.push(Diagnostic::error(
                Code::ControlFlow,
                span,
                format!("o{name} is already defined at line {}", s.line),
            ));
            drop = true;
        }
        self.def = Some(Def {
            name,
            style,
            first: self.store.len() as u32,
            line: info.number,
            span,
            nest: Vec::new(),
            drop,
        });
    }

    /// A line inside the definition being read.
    #[allow(clippy::too_many_arguments)]
    pub(super) fn def_line(
        &mut self,
        info: &LineInfo,
        text: &[u8],
        block: &Block,
        parsed: bool,
        skip_deleted: bool,
        interp: &mut Interpreter,
        out: &mut Vec<Diagnostic>,
    ) {
        let Some(def) = &self.def else { return };
        if def.style == Style::Proc {
            self.proc_line(info, text, block, parsed, interp, out);
            return;
        }
        let deleted = block.delete_level.is_some();
        let word = block
            .oword
            .as_ref()
            .filter(|_| parsed && !(deleted && skip_deleted));
        let label = word.map(|o| self.label(o, block, interp).unwrap_or_default());
        let site = word.map_or(Span::default(), |o| line_span(info, o.offset, o.len));
        let mut ends = false;
        match (def.style, word.map(|o| o.keyword), label) {
            (Style::Numbered, Some(OKeyword::Program), _) => {
                out.push(Diagnostic::error(
                    Code::ControlFlow,
                    def.span,
                    format!(
                        "O{} has no M99 before the next program (line {})",
                        def.name, info.number
                    ),
                ));
                self.finish_def(interp, out);
                self.begin_def(info, block, interp, out);
                return;
            }
            (_, Some(OKeyword::Sub | OKeyword::Program), Some(l)) => {
                out.push(Diagnostic::error(
                    Code::ControlFlow,
                    site,
                    format!(
                        "o{l} cannot be defined inside the definition of o{} (line {}): \
                         subroutines do not nest",
                        def.name, def.line
                    ),
                ));
                return;
            }
            (Style::OSub, Some(OKeyword::EndSub), Some(l)) if l == def.name || def.drop => {
                ends = true;
            }
            (Style::OSub, Some(OKeyword::EndSub), Some(l)) => {
                out.push(Diagnostic::error(
                    Code::ControlFlow,
                    site,
                    format!(
                        "o{l} endsub inside the definition of o{} (line {})",
                        def.name, def.line
                    ),
                ));
                return;
            }
            (Style::Numbered, Some(kw), Some(l)) => self.nest(kw, l),
            (Style::Numbered, None, _) => {
                let nest = self.def.as_ref().is_some_and(|d| d.nest.is_empty());
                ends = parsed && !deleted && nest && has_m99(block);
            }
            _ => {}
        }
        if self.def.as_ref().is_some_and(|d| !d.drop) {
            self.store.push(info.number, info.start, info.file, text);
            self.check_kept(info, out);
        }
        if ends {
            self.finish_def(interp, out);
        }
    }

    /// Follows O-word constructs inside a numbered program (an `M99` inside one does not end
    /// the body).
    fn nest(&mut self, kw: OKeyword, label: String) {
        let Some(def) = self.def.as_mut() else { return };
        let top = def.nest.last() == Some(&label);
        match kw {
            OKeyword::If | OKeyword::Do | OKeyword::Repeat => def.nest.push(label),
            OKeyword::While if !top => def.nest.push(label),
            OKeyword::While | OKeyword::EndIf | OKeyword::EndWhile | OKeyword::EndRepeat if top => {
                def.nest.pop();
            }
            _ => {}
        }
    }

    /// Completes the definition being read; an `M98` searching for it calls it now.
    pub(super) fn finish_def(&mut self, interp: &mut Interpreter, out: &mut Vec<Diagnostic>) {
        let Some(def) = self.def.take() else { return };
        if def.drop {
            self.store.truncate(def.first as usize);
            return;
        }
        let body = def.first..self.store.len() as u32;
        self.subs.insert(
            def.name.clone(),
            Sub {
                style: def.style,
                body,
                line: def.line,
            },
        );
        if self.scan.as_ref().is_some_and(|s| s.program == def.name) {
            let Some(scan) = self.scan.take() else { return };
            let r = match (def.style, scan.style) {
                (Style::Numbered, Style::Numbered) | (Style::Proc, Style::Proc) => {
                    self.enter(def.name, def.style, &[], scan.runs, scan.origin, interp)
                }
                _ => Err(mixed_m98(&scan.program, scan.site)),
            };
            if let Err(mut e) = r {
                e.span = scan.site;
                out.push(e);
            }
        }
    }

    /// The input ended inside a definition.
    pub(super) fn end_def(&mut self, interp: &mut Interpreter, out: &mut Vec<Diagnostic>) {
        let Some(def) = &self.def else { return };
        if def.style == Style::Proc {
            // A subprogram in the file ends at the next PROC or the end of the file.
            self.finish_def(interp, out);
            return;
        }
        let (msg, keep) = match def.style {
            Style::OSub => (
                format!(
                    "o{0} sub has no o{0} endsub before the end of the file",
                    def.name
                ),
                false,
            ),
            Style::Numbered | Style::Proc => (
                format!("O{} has no M99 before the end of the file", def.name),
                true,
            ),
        };
        out.push(Diagnostic::error(Code::ControlFlow, def.span, msg));
        if keep {
            self.finish_def(interp, out);
        } else if let Some(def) = self.def.take() {
            self.store.truncate(def.first as usize);
        }
    }

    /// The id of subroutine file `file`, now counted among the files read; `None`, with a
    /// `flow-limit` error at `site`, when there are more files than ids.
    pub(super) fn register_file(
        &mut self,
        file: &SubFile,
        site: Span,
        out: &mut Vec<Diagnostic>,
    ) -> Option<FileId> {
        let Ok(id) = FileId::try_from(self.files.len() + 1) else {
            out.push(Diagnostic::error(
                Code::FlowLimit,
                site,
                format!("{}: more subroutine files than contour reads", file.path),
            ));
            return None;
        };
        self.files.push(file.path.clone());
        Some(id)
    }

    /// Reads the definition of `name` from a subroutine file; true when it is now defined.
    /// Problems are reported at `site` (the call), naming the file's line.
    #[allow(clippy::too_many_arguments)]
    pub(super) fn define_file(
        &mut self,
        name: &str,
        file: &SubFile,
        site: Span,
        parser: &LineParser,
        scratch: &mut Block,
        interp: &mut Interpreter,
        out: &mut Vec<Diagnostic>,
    ) -> bool {
        let Some(id) = self.register_file(file, site, out) else {
            return false;
        };
        let mut found = Vec::new();
        let mut start = 0usize;
        for (i, text) in file.text.split(|&b| b == b'\n').enumerate() {
            let info = LineInfo {
                number: u32::try_from(i + 1).unwrap_or(u32::MAX),
                start: start as u64,
                file: id,
            };
            start += text.len() + 1;
            let parsed = parser.parse(text, scratch).is_ok();
            if self.def.is_some() {
                self.def_line(&info, text, scratch, parsed, false, interp, &mut found);
                if self.def.is_none() {
                    break;
                }
            } else if parsed
                && let Some(o) = &scratch.oword
                && o.keyword == OKeyword::Sub
                && self.label(o, scratch, interp).ok().as_deref() == Some(name)
            {
                self.begin_def(&info, scratch, interp, &mut found);
            }
        }
        let opened = self.def.is_some();
        self.end_def(interp, &mut found);
        if !opened && !self.subs.contains_key(name) && found.is_empty() {
            found.push(Diagnostic::error(
                Code::UndefinedSub,
                Span {
                    line: 1,
                    col: 1,
                    start: 0,
                    end: 1,
                },
                format!("the file does not define o{name} sub"),
            ));
        }
        for d in found {
            out.push(Diagnostic {
                message: format!(
                    "{}:{}:{}: {}",
                    file.path, d.span.line, d.span.col, d.message
                ),
                span: site,
                ..d
            });
        }
        self.subs.contains_key(name)
    }
}

/// The error for `M98` of an `o-sub` subroutine.
pub(super) fn mixed_m98(name: &str, site: Span) -> Diagnostic {
    Diagnostic::error(
        Code::ControlFlow,
        site,
        format!(
            "M98 P{name}: o{name} is an o-word subroutine (o{name} sub); call it with o{name} call"
        ),
    )
}
