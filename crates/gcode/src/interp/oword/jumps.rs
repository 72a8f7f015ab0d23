//! Siemens skips and jumps.
//!
//! A skip reads lines without running them, following the nesting of structures, until the
//! end of a branch (`ELSE` or `ENDIF`), the closer of a loop, or a jump's target: the line
//! with the label (`NAME:`) or block number (`N100`) that `GOTOF`, `GOTO` or `GOTOC` names.
//! A jump may leave structures (they are closed as their closers pass) but not enter one: a
//! target inside a structure the jump is outside of is an error, and the search goes on.
//!
//! `GOTOB` (and `GOTO`, `GOTOC` when the forward search reaches the end) look backward from
//! the jump's line through the kept lines: the whole of a subprogram; in the main program its
//! first [`RESTART_BYTES`] and the lines of open loops. Structures opened at or after the
//! target are closed. A target not found is a `control-flow` error (not for `GOTOC`), and the
//! program goes on after the jump (after a forward search, where the kept lines allow).

use super::*;
use crate::parse::line_head;
use crate::statement::{Jump, Search, Target};

/// Where a skip ends.
#[derive(Debug, Clone, PartialEq)]
pub(super) enum SkipTo {
    /// `ELSE` or `ENDIF` of the innermost `IF` (no branch taken yet): run it.
    Branch,
    /// `ENDIF` of the innermost `IF`: run it.
    EndIf,
    /// The closer of the innermost loop: leave the loop after it.
    Exit,
    /// A jump's target: run it.
    Target {
        jump: Jump,
        /// The jump's statement.
        site: Span,
        /// Position of the jump's line in its frame.
        from: u64,
    },
}

/// A skip in progress.
#[derive(Debug)]
pub(super) struct JumpSkip {
    to: SkipTo,
    /// Structures opened inside the skipped lines and not closed yet.
    depth: u32,
}

impl Flow {
    /// Starts a skip in the top frame.
    pub(super) fn skip_jump(&mut self, to: SkipTo) {
        self.jump_skip = Some(JumpSkip { to, depth: 0 });
    }

    /// Carries out a jump.
    pub(super) fn goto(&mut self, jump: &Jump, site: Span, out: &mut Vec<Diagnostic>) {
        let from = self.here;
        if jump.search == Search::Backward {
            if !self.jump_back(&jump.target, from) {
                out.push(not_found(jump, site, "before it"));
            }
            return;
        }
        self.skip_jump(SkipTo::Target {
            jump: jump.clone(),
            site,
            from,
        });
    }

    /// A line read during a Siemens skip; true when the skip ends and the line runs now.
    pub(super) fn jump_skip_line(
        &mut self,
        block: &Block,
        info: &LineInfo,
        out: &mut Vec<Diagnostic>,
    ) -> bool {
        let Some(skip) = self.jump_skip.as_mut() else {
            return false;
        };
        if let SkipTo::Target { jump, site, .. } = &skip.to
            && is_target(&jump.target, block.number, block.label.as_deref())
        {
            if skip.depth == 0 {
                self.jump_skip = None;
                return true;
            }
            out.push(Diagnostic::error(
                Code::ControlFlow,
                *site,
                format!(
                    "{} {}: the target (line {}) is inside a structure the jump is outside of",
                    jump.search.name(),
                    jump.target,
                    info.number
                ),
            ));
        }
        let Some(s) = &block.statement else {
            return false;
        };
        let nesting = s.flow.nesting();
        if nesting > 0 || skip.depth > 0 {
            // Inside a skipped structure only its nesting counts.
            skip.depth = skip.depth.saturating_add_signed(nesting);
            return false;
        }
        if nesting < 0 {
            let open = self.top().open.last().map(|o| (o.construct, o.span.line));
            if let Some((construct, line)) = open
                && closes(&s.flow) != Some(construct)
            {
                // A closer of another structure: reported, and the skip goes on.
                out.push(Diagnostic::error(
                    Code::ControlFlow,
                    line_span(info, s.offset, s.len),
                    format!(
                        "{} does not match the open {} (line {line}), which {} closes",
                        s.flow.keyword(),
                        construct.name(),
                        construct.closer()
                    ),
                ));
                return false;
            }
        }
        let Some(skip) = self.jump_skip.as_mut() else {
            return false;
        };
        let is_else = s.flow == crate::statement::Flow::Else;
        let ends = match skip.to {
            SkipTo::Branch => nesting < 0 || is_else,
            SkipTo::EndIf | SkipTo::Exit => nesting < 0,
            SkipTo::Target { .. } => {
                if nesting < 0 {
                    // The jump leaves the structure this closer ends.
                    self.top_mut().open.pop();
                }
                return false;
            }
        };
        if !ends {
            return false;
        }
        let exit = matches!(skip.to, SkipTo::Exit);
        self.jump_skip = None;
        if exit {
            self.top_mut().open.pop();
        }
        !exit
    }

    /// The skip reached the end of the program or subprogram (`when`); true when a `GOTO`
    /// found its target backward instead.
    pub(super) fn jump_skip_ended(&mut self, when: &str, out: &mut Vec<Diagnostic>) -> bool {
        let Some(skip) = self.jump_skip.take() else {
            return false;
        };
        match skip.to {
            SkipTo::Target { jump, site, from } => {
                if matches!(jump.search, Search::Both | Search::Quiet)
                    && self.jump_back(&jump.target, from)
                {
                    return true;
                }
                let where_ = if jump.search == Search::Forward {
                    "after it"
                } else {
                    "before or after it"
                };
                if jump.search != Search::Quiet {
                    out.push(not_found(&jump, site, where_));
                }
                // The program goes on after the jump.
                self.jump(from + 1);
                true
            }
            _ => {
                if let Some(o) = self.top_mut().open.pop() {
                    out.push(unclosed(&o, when));
                }
                false
            }
        }
    }

    /// Jumps to the last kept line at or before position `from` of the top frame that carries
    /// `target`; false when there is none.
    fn jump_back(&mut self, target: &Target, from: u64) -> bool {
        let found = match self.top().body.as_ref() {
            Some(b) => (u64::from(b.lines.start)..=from).rev().find(|&i| {
                self.store
                    .get(i as usize)
                    .is_some_and(|(_, text)| carries(target, text))
            }),
            None => (self.window.base..=from).rev().find(|&seq| {
                self.window
                    .get(seq)
                    .is_some_and(|(_, text)| carries(target, text))
            }),
        };
        let Some(pos) = found else {
            return false;
        };
        self.top_mut().open.retain(|o| o.opened < pos);
        self.jump(pos);
        true
    }
}

/// The structure a closing statement closes.
fn closes(flow: &crate::statement::Flow) -> Option<Construct> {
    use crate::statement::Flow as S;
    Some(match flow {
        S::EndIf => Construct::SiemensIf,
        S::EndWhile => Construct::SiemensWhile,
        S::EndFor => Construct::SiemensFor,
        S::Until(_) => Construct::SiemensRepeat,
        S::EndLoop => Construct::SiemensLoop,
        _ => return None,
    })
}

/// True when a line's number or label is the target.
fn is_target(target: &Target, number: Option<u32>, label: Option<&str>) -> bool {
    match target {
        Target::Number(n) => number == Some(*n),
        Target::Label(l) => label.is_some_and(|x| x.eq_ignore_ascii_case(l)),
    }
}

/// True when the text of a kept line carries the target.
fn carries(target: &Target, text: &[u8]) -> bool {
    let head = line_head(text);
    let label = head.label.and_then(|l| core::str::from_utf8(l).ok());
    is_target(target, head.number, label)
}

/// The error of a jump whose target is not found `where_`.
fn not_found(jump: &Jump, site: Span, where_: &str) -> Diagnostic {
    let what = match &jump.target {
        Target::Label(l) => format!("no label {l}:"),
        Target::Number(n) => format!("no block N{n}"),
    };
    Diagnostic::error(
        Code::ControlFlow,
        site,
        format!(
            "{} {}: {what} {where_} (backward jumps reach the whole of a subprogram, and of the \
             main program its first MiB and the lines of open loops)",
            jump.search.name(),
            jump.target,
        ),
    )
}
