//! Siemens parameter settings (`R1=10 R2=R1*2`, `DEF REAL A=1`): made in order as the line
//! is read, so that later settings and the words see them, and undone when the block fails
//! (a block executes completely or not at all). A setting of a name that is neither an
//! address nor a variable defined with `DEF` is an `unsupported` error.

use super::*;

/// Where an assignment goes.
#[derive(Debug, Clone)]
pub(super) enum ParamTarget {
    /// `#n`.
    Numbered(usize),
    /// `#<name>` or a Siemens `DEF` variable.
    Named(String),
    /// Siemens `R<n>`.
    R(usize),
}

/// What a setting overwrote.
#[derive(Debug, Clone)]
pub(super) struct Undo {
    target: ParamTarget,
    before: Option<f64>,
}

impl Interpreter {
    /// Makes the block's settings in order.
    pub(super) fn siemens_settings(&mut self, block: &Block, ctx: &Ctx<'_>) -> BlockResult {
        for a in &block.assigns {
            let (target, value) = self.assignment(block, ctx, a)?;
            let before = match &target {
                ParamTarget::Named(name) => {
                    let before = self.params.get_named(name);
                    if before.is_none() && !block.defines {
                        let shown = name.to_ascii_uppercase();
                        return Err(ctx.err(
                            Code::Unsupported,
                            At {
                                offset: a.offset,
                                len: name.len() as u32,
                            },
                            format!(
                                "{shown}= : {shown} is neither an address contour supports nor \
                                 a variable defined with DEF"
                            ),
                        ));
                    }
                    before
                }
                ParamTarget::R(n) => self.params.get_r(*n),
                ParamTarget::Numbered(n) => self.params.get(*n),
            };
            self.set_param(&target, value);
            self.undo.push(Undo { target, before });
        }
        Ok(())
    }

    /// Sets a parameter.
    pub(super) fn set_param(&mut self, target: &ParamTarget, value: f64) {
        match target {
            ParamTarget::Numbered(n) => self.params.set(*n, value),
            ParamTarget::Named(name) => self.params.set_named(name, value),
            ParamTarget::R(n) => self.params.set_r(*n, value),
        }
    }

    /// Undoes the settings of a failed block, last first.
    pub(super) fn undo_settings(&mut self) {
        while let Some(u) = self.undo.pop() {
            match (u.before, &u.target) {
                (Some(v), t) => self.set_param(t, v),
                (None, ParamTarget::Named(name)) => self.params.remove_named(name),
                (None, _) => {}
            }
        }
    }

    /// Tells the interpreter whether a Siemens subprogram is running.
    pub(crate) fn set_in_subprogram(&mut self, on: bool) {
        self.in_subprogram = on;
    }

    /// The parameters, to change (the control flow's `FOR` counters).
    pub(crate) fn params_mut(&mut self) -> &mut Params {
        &mut self.params
    }
}
