//! Conditionals and loops: `if`/`elseif`/`else`/`endif`, `while`/`endwhile`, `do`/`while`,
//! `repeat`/`endrepeat`, `break` and `continue`.
//!
//! Labels are local to their call level. A construct's label may not be reused by another
//! construct of the same level. `break` and `continue` name the loop they leave or restart
//! (`while`, `do` or `repeat`), which may enclose other constructs. A condition is true when
//! it is not zero; a `repeat` count is rounded to the nearest integer (0 or less skips the
//! body). An expression that cannot be evaluated is reported and counts as false, so that the
//! construct's body is skipped and its closing word still matches.

use super::skip::Until;
use super::*;

impl Flow {
    /// Runs a control-flow O word.
    #[allow(clippy::too_many_arguments)]
    pub(super) fn control(
        &mut self,
        label: &str,
        kw: OKeyword,
        block: &Block,
        info: &LineInfo,
        site: Span,
        live_text: Option<&[u8]>,
        interp: &mut Interpreter,
        out: &mut Vec<Diagnostic>,
    ) -> Result<(), Diagnostic> {
        match kw {
            OKeyword::If => {
                let c = self.test(block, interp, out);
                self.open(label, Construct::If, 0, info, site, live_text)?;
                self.branch(label, c);
            }
            OKeyword::ElseIf | OKeyword::Else => {
                let i = self.find(label, Construct::If, kw, site)?;
                if self.top().open[i].taken {
                    self.skip_to(label, Construct::If, Until::EndIf);
                } else {
                    let c = kw == OKeyword::Else || self.test(block, interp, out);
                    self.branch(label, c);
                }
            }
            OKeyword::EndIf => {
                let i = self.find(label, Construct::If, kw, site)?;
                self.pop_to(i, kw, out);
            }
            OKeyword::While => self.while_word(label, block, info, site, live_text, interp, out)?,
            OKeyword::EndWhile => {
                let i = self.find(label, Construct::While, kw, site)?;
                self.pop_above(i, kw, out);
                let start = self.top().open[i].restart();
                self.jump(start);
            }
            OKeyword::Do => self.open(label, Construct::Do, 0, info, site, live_text)?,
            OKeyword::Repeat => {
                let n = match self.arg(block, 0, interp) {
                    Ok(n) => n.unwrap_or(0.0),
                    Err(e) => {
                        out.push(e);
                        0.0
                    }
                };
                let left = if n >= 0.5 {
                    libm::round(n.min(u64::MAX as f64)) as u64
                } else {
                    0
                };
                self.open(label, Construct::Repeat, left, info, site, live_text)?;
                if left == 0 {
                    self.skip_to(label, Construct::Repeat, Until::Exit);
                }
            }
            OKeyword::EndRepeat => {
                let i = self.find(label, Construct::Repeat, kw, site)?;
                self.pop_above(i, kw, out);
                let open = &mut self.top_mut().open[i];
                open.left = open.left.saturating_sub(1);
                if open.left > 0 {
                    let start = open.restart();
                    self.jump(start);
                } else {
                    self.top_mut().open.truncate(i);
                }
            }
            OKeyword::Break | OKeyword::Continue => {
                let i = self.find_loop(label, kw, site)?;
                // Leaving a loop leaves the constructs inside it: no error for them.
                self.top_mut().open.truncate(i + 1);
                let open = &self.top().open[i];
                let construct = open.construct;
                match (kw, construct) {
                    (OKeyword::Break, _) => self.skip_to(label, construct, Until::Exit),
                    (_, Construct::While) => {
                        let start = open.restart();
                        self.jump(start);
                    }
                    _ => self.skip_to(label, construct, Until::Test),
                }
            }
            _ => {}
        }
        Ok(())
    }

    /// `while`: the end of a `do` loop of this label, the test of an open `while` loop
    /// (reached again from its `endwhile` or a `continue`), or a new `while` loop.
    #[allow(clippy::too_many_arguments)]
    fn while_word(
        &mut self,
        label: &str,
        block: &Block,
        info: &LineInfo,
        site: Span,
        live_text: Option<&[u8]>,
        interp: &mut Interpreter,
        out: &mut Vec<Diagnostic>,
    ) -> Result<(), Diagnostic> {
        let here = self.here;
        let open = self.position(label);
        match open.map(|i| (i, &self.top().open[i])) {
            Some((i, o)) if o.construct == Construct::Do => {
                self.pop_above(i, OKeyword::While, out);
                if self.test(block, interp, out) {
                    let start = self.top().open[i].restart();
                    self.jump(start);
                } else {
                    self.top_mut().open.truncate(i);
                }
            }
            Some((i, o)) if o.construct == Construct::While && o.opened == here => {
                self.top_mut().open.truncate(i + 1);
                if !self.test(block, interp, out) {
                    self.skip_to(label, Construct::While, Until::Exit);
                }
            }
            _ => {
                let c = self.test(block, interp, out);
                self.open(label, Construct::While, 0, info, site, live_text)?;
                if !c {
                    self.skip_to(label, Construct::While, Until::Exit);
                }
            }
        }
        Ok(())
    }

    /// Evaluates the O word's condition; an error is reported and counts as false.
    fn test(&self, block: &Block, interp: &Interpreter, out: &mut Vec<Diagnostic>) -> bool {
        match self.arg(block, 0, interp) {
            Ok(v) => v.is_some_and(|v| v != 0.0),
            Err(e) => {
                out.push(e);
                false
            }
        }
    }

    /// After an `if`/`elseif`/`else` of the open `if` on top: runs the branch when `taken`,
    /// else skips to the next branch.
    fn branch(&mut self, label: &str, taken: bool) {
        if let Some(o) = self.top_mut().open.last_mut() {
            o.taken = taken;
        }
        if !taken {
            self.skip_to(label, Construct::If, Until::Branch);
        }
    }

    /// Opens a construct at the current line, claiming its label.
    fn open(
        &mut self,
        label: &str,
        construct: Construct,
        left: u64,
        info: &LineInfo,
        site: Span,
        live_text: Option<&[u8]>,
    ) -> Result<(), Diagnostic> {
        let here = self.here;
        if let Some(i) = self.position(label) {
            let o = &self.top().open[i];
            return Err(Diagnostic::error(
                Code::ControlFlow,
                site,
                format!(
                    "o{label} {} reuses the label of the o{label} {} still open at line {}",
                    construct.name(),
                    o.construct.name(),
                    o.span.line
                ),
            ));
        }
        let frame = self.top_mut();
        match frame.labels.get(label) {
            Some(u) if u.construct != construct || u.opened != here => {
                return Err(Diagnostic::error(
                    Code::ControlFlow,
                    site,
                    format!(
                        "o{label} {} reuses the label of the o{label} {} at line {}",
                        construct.name(),
                        u.construct.name(),
                        u.line
                    ),
                ));
            }
            Some(_) => {}
            None => {
                frame.labels.insert(
                    String::from(label),
                    LabelUse {
                        construct,
                        opened: here,
                        line: info.number,
                    },
                );
            }
        }
        frame.open.push(Open {
            label: String::from(label),
            construct,
            taken: false,
            left,
            opened: here,
            span: site,
            counter: None,
        });
        // A main-program `while` is come back to: keep its line.
        if self.frames.len() == 1
            && construct == Construct::While
            && !self.window.holds(here)
            && let Some(text) = live_text
        {
            self.window.reset(here);
            self.window
                .lines
                .push(info.number, info.start, info.file, text);
        }
        Ok(())
    }

    /// Index of the open construct `label` of the top frame.
    pub(super) fn position(&self, label: &str) -> Option<usize> {
        self.top().open.iter().rposition(|o| o.label == label)
    }

    /// Index of the open `construct` named by a closing or branch word `kw`.
    fn find(
        &self,
        label: &str,
        construct: Construct,
        kw: OKeyword,
        site: Span,
    ) -> Result<usize, Diagnostic> {
        match self.position(label) {
            Some(i) if self.top().open[i].construct == construct => Ok(i),
            Some(i) => Err(Diagnostic::error(
                Code::ControlFlow,
                site,
                format!(
                    "o{label} {} does not match the open o{label} {} (line {})",
                    kw.name(),
                    self.top().open[i].construct.name(),
                    self.top().open[i].span.line
                ),
            )),
            None => Err(Diagnostic::error(
                Code::ControlFlow,
                site,
                format!(
                    "o{label} {} without an open o{label} {}",
                    kw.name(),
                    construct.name()
                ),
            )),
        }
    }

    /// Index of the open loop named by `break` or `continue`.
    fn find_loop(&self, label: &str, kw: OKeyword, site: Span) -> Result<usize, Diagnostic> {
        match self.position(label) {
            Some(i) if self.top().open[i].is_loop() => Ok(i),
            _ => Err(Diagnostic::error(
                Code::ControlFlow,
                site,
                format!(
                    "o{label} {} outside an open o{label} while, do or repeat loop",
                    kw.name()
                ),
            )),
        }
    }

    /// Closes the constructs above index `i` (reported as left open at `kw`).
    fn pop_above(&mut self, i: usize, kw: OKeyword, out: &mut Vec<Diagnostic>) {
        let frame = self.top_mut();
        let inner = frame.open.split_off(i + 1);
        let at = frame.open[i].label.clone();
        for o in inner.iter().rev() {
            out.push(unclosed(o, &format!("o{at} {}", kw.name())));
        }
    }

    /// Closes the construct at index `i` and those above it.
    fn pop_to(&mut self, i: usize, kw: OKeyword, out: &mut Vec<Diagnostic>) {
        self.pop_above(i, kw, out);
        self.top_mut().open.truncate(i);
    }

    pub(super) fn top(&self) -> &Frame {
        self.frames.last().unwrap_or(&self.frames[0])
    }

    pub(super) fn top_mut(&mut self) -> &mut Frame {
        let n = self.frames.len() - 1;
        &mut self.frames[n]
    }
}
