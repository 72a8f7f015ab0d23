//! Skipping forward to the end of a branch or loop: lines are read (and kept where a loop
//! needs them) but not run, until the O word of the construct's label that ends the skip.
//! Other lines, parse errors included, pass unseen; the end of a subroutine body (`endsub`)
//! ends any skip inside it, reported as an unclosed construct.

use super::*;

/// What a skip waits for.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(super) enum Until {
    /// The next `elseif`, `else` or `endif` of the `if` (no branch taken yet): run it.
    Branch,
    /// The `endif` (a branch was taken): run it.
    EndIf,
    /// The loop's closing word: leave the loop after it.
    Exit,
    /// The loop's closing word (`continue` in `do` or `repeat`): run it.
    Test,
}

/// A skip in progress.
#[derive(Debug)]
pub(super) struct Skip {
    label: String,
    construct: Construct,
    until: Until,
}

impl Flow {
    /// Starts skipping in the top frame to the end named by `until` of construct `label`.
    pub(super) fn skip_to(&mut self, label: &str, construct: Construct, until: Until) {
        self.skip = Some(Skip {
            label: String::from(label),
            construct,
            until,
        });
    }

    /// A line read while skipping.
    #[allow(clippy::too_many_arguments)]
    pub fn skip_line(
        &mut self,
        block: &Block,
        parsed: bool,
        info: &LineInfo,
        live_text: Option<&[u8]>,
        skip_deleted: bool,
        interp: &mut Interpreter,
        out: &mut Vec<Diagnostic>,
    ) -> bool {
        if !parsed || (skip_deleted && block.delete_level.is_some()) {
            return false;
        }
        if self.jump_skip.is_some() {
            return self.jump_skip_line(block, info, out);
        }
        let (Some(o), Some(skip)) = (&block.oword, &self.skip) else {
            return false;
        };
        if o.keyword == OKeyword::EndSub && self.frames.len() > 1 {
            self.skip_ended("the end of the subroutine", out);
            self.oword(block, info, live_text, interp, out);
            return false;
        }
        if self.label(o, block, interp).ok().as_deref() != Some(skip.label.as_str()) {
            return false;
        }
        let closer = match skip.construct {
            Construct::If => OKeyword::EndIf,
            Construct::While => OKeyword::EndWhile,
            Construct::Do => OKeyword::While,
            Construct::Repeat => OKeyword::EndRepeat,
            _ => return false,
        };
        let stops = match skip.until {
            Until::Branch => matches!(
                o.keyword,
                OKeyword::ElseIf | OKeyword::Else | OKeyword::EndIf
            ),
            _ => o.keyword == closer,
        };
        if !stops {
            return false;
        }
        let until = skip.until;
        let label = core::mem::take(&mut self.skip)
            .map(|s| s.label)
            .unwrap_or_default();
        if until == Until::Exit {
            if let Some(i) = self.position(&label) {
                self.top_mut().open.truncate(i);
            }
        } else {
            self.oword(block, info, live_text, interp, out);
        }
        false
    }

    /// Ends a skip that cannot reach its end (end of a body or of the file, named by `when`):
    /// the construct is reported as open and closed. True when a Siemens `GOTO` found its
    /// target backward instead (the program goes on there).
    pub(super) fn skip_ended(&mut self, when: &str, out: &mut Vec<Diagnostic>) -> bool {
        if self.jump_skip.is_some() {
            return self.jump_skip_ended(when, out);
        }
        let Some(skip) = self.skip.take() else {
            return false;
        };
        if let Some(i) = self.position(&skip.label) {
            let frame = self.top_mut();
            for o in frame.open.split_off(i).iter().rev() {
                out.push(unclosed(o, when));
            }
        }
        false
    }

    /// The running subroutine's body ended without `endsub`, `return` or `M99`: it returns
    /// (or runs again while an `L` count is left).
    pub fn body_end(&mut self, interp: &mut Interpreter, out: &mut Vec<Diagnostic>) {
        let when = if self.frames.len() > 1 {
            "the end of the subroutine"
        } else {
            "the end of the file"
        };
        if self.skip_ended(when, out) {
            return;
        }
        let n = self.frames.len() - 1;
        let Some(body) = self.frames[n].body.as_mut() else {
            return;
        };
        if body.style == Style::Proc {
            let name = body.name.clone();
            for o in core::mem::take(&mut self.frames[n].open) {
                out.push(unclosed(&o, &format!("the end of {name}")));
            }
        }
        let Some(body) = self.frames[n].body.as_mut() else {
            return;
        };
        if body.runs_left > 0 {
            body.runs_left -= 1;
            body.next = body.lines.start;
            self.frames[n].open.clear();
            self.frames[n].labels.clear();
            return;
        }
        let last = body.lines.end.saturating_sub(1) as usize;
        let site = self.store.get(last).map_or(Span::default(), |(l, text)| {
            line_span(&info_of(l), 0, text.len() as u32)
        });
        self.leave(None, site, interp);
    }
}
