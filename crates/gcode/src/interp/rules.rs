//! Reading a block: evaluating its words and parameter settings, and the RS274 block rules.

use super::*;

impl Interpreter {
    /// Evaluates all words and parameter settings; checks G/M numbers and repeated letters.
    pub(super) fn collect(
        &mut self,
        block: &Block,
        ctx: &Ctx<'_>,
        w: &mut Words,
    ) -> Result<Vec<(ParamTarget, f64)>, Diagnostic> {
        w.clear();
        if self.dialect == Dialect::Siemens && !block.assigns.is_empty() {
            // Siemens settings are made in order, before the words read them.
            self.siemens_settings(block, ctx)?;
        }
        for word in &block.words {
            let at = At {
                offset: word.offset,
                len: word.len,
            };
            let value = self
                .params
                .eval(block, word.value)
                .map_err(|e| ctx.eval_error(at, e))?;
            if value.abs() > MAX_VALUE {
                return Err(ctx.err(
                    Code::NumberRange,
                    at,
                    format!("value {value} is out of range (at most {MAX_VALUE:e} in magnitude)"),
                ));
            }
            match word.addr {
                Address::Letter(b'G') => {
                    let g = g_key(value).map_err(|m| ctx.err(Code::BadCode, at, m))?;
                    if g_group(self.dialect, g).is_none() {
                        return Err(ctx.err(
                            Code::UnknownCode,
                            at,
                            format!("Unknown g code used: G{}", fmt_code(g)),
                        ));
                    }
                    w.g.push((g, at));
                }
                Address::Letter(b'M') => {
                    let m = m_key(value).map_err(|msg| ctx.err(Code::BadCode, at, msg))?;
                    if m_group(self.dialect, m).is_none() {
                        return Err(ctx.err(
                            Code::Unsupported,
                            at,
                            format!("M{m} is not supported"),
                        ));
                    }
                    w.m.push((m, at));
                }
                Address::Letter(l @ (b'U' | b'V' | b'W')) => {
                    return Err(ctx.err(
                        Code::Unsupported,
                        at,
                        format!(
                            "axis {} is not supported (contour drives X Y Z A B C)",
                            l as char
                        ),
                    ));
                }
                addr => {
                    let slot = Slot {
                        value,
                        coord: word.coord,
                        offset: word.offset,
                        len: word.len,
                    };
                    if w.insert(addr, slot).is_some() {
                        let name = match addr {
                            Address::Letter(l) => String::from(l as char),
                            Address::Named(n) => String::from(n.name()),
                        };
                        return Err(ctx.err(
                            Code::RepeatedWord,
                            at,
                            format!("Multiple {name} words on one line"),
                        ));
                    }
                }
            }
        }
        // G7: every X word is a diameter, from the block that selects it (LinuxCNC).
        if w.has_g(70) || (self.state.diameter_mode && !w.has_g(80)) {
            w.scale_value(b'X', 0.5);
        }
        let mut assigns = Vec::with_capacity(block.assigns.len());
        for a in block
            .assigns
            .iter()
            .filter(|_| self.dialect != Dialect::Siemens)
        {
            let (target, value) = self.assignment(block, ctx, a)?;
            assigns.push((target, value));
        }
        Ok(assigns)
    }

    /// Evaluates one parameter setting: where it goes and the value.
    pub(super) fn assignment(
        &self,
        block: &Block,
        ctx: &Ctx<'_>,
        a: &crate::block::Assign,
    ) -> Result<(ParamTarget, f64), Diagnostic> {
        let at = At {
            offset: a.offset,
            len: 1,
        };
        let value = self
            .params
            .eval(block, a.value)
            .map_err(|e| ctx.eval_error(at, e))?;
        let target = match &a.target {
            ParamRef::Numbered(v) => {
                let n = self
                    .params
                    .eval(block, *v)
                    .map_err(|e| ctx.eval_error(at, e))?;
                ParamTarget::Numbered(Params::index(n).map_err(|e| ctx.eval_error(at, e))?)
            }
            ParamRef::Named(name) => ParamTarget::Named(name.clone()),
            ParamRef::R(n) => ParamTarget::R(usize::from(*n)),
        };
        Ok((target, value))
    }

    /// RS274 block rules: one G per modal group, at most four M words, one M per group,
    /// no axis words claimed by both group 0 and group 1.
    pub(super) fn check_rules(&self, ctx: &Ctx<'_>, w: &Words) -> BlockResult {
        for (i, &(g, at)) in w.g.iter().enumerate() {
            let group = g_group(self.dialect, g);
            if group == Some(Group::NonModal) {
                continue;
            }
            for &(h, _) in &w.g[..i] {
                let same = g_group(self.dialect, h) == group;
                // LinuxCNC lets G80 share the line with another motion code.
                let g80 = group == Some(Group::Motion) && (g == 800 || h == 800);
                if same && !g80 {
                    return Err(ctx.err(
                        Code::ModalConflict,
                        at,
                        format!(
                            "Two G codes used from same modal group: G{} and G{}",
                            fmt_code(h),
                            fmt_code(g)
                        ),
                    ));
                }
            }
        }
        // E belongs to G76 and M66-M68: with an unsupported code on the line, that code's
        // error is given (M codes fail while reading).
        if let Some(at) = w.at(Address::Letter(b'E'))
            && !w.m.iter().any(|&(m, _)| (66..=68).contains(&m))
            && !w
                .g
                .iter()
                .any(|&(g, _)| g_unsupported(self.dialect, g).is_some())
        {
            return Err(ctx.err(
                Code::UnknownWord,
                at,
                "E word without a code that takes it (only G76 and M66-M68 take E)",
            ));
        }
        if w.m.len() > 4 {
            return Err(ctx.err(
                Code::TooManyM,
                w.m[4].1,
                "Too many m codes on line (at most 4)",
            ));
        }
        for (i, &(m, at)) in w.m.iter().enumerate() {
            for &(n, _) in &w.m[..i] {
                let gm = m_group(self.dialect, m);
                let coolant_pair = gm == Some(MGroup::Coolant) && m != 9 && n != 9 && m != n;
                if gm == m_group(self.dialect, n) && !coolant_pair {
                    return Err(ctx.err(
                        Code::ModalConflict,
                        at,
                        format!("Two M codes used from same modal group: M{n} and M{m}"),
                    ));
                }
            }
        }
        let axis_group0 =
            w.g.iter()
                .find(|(g, _)| matches!(g, 100 | 280 | 300 | 520 | 920));
        let motion =
            w.g.iter()
                .find(|(g, _)| g_group(self.dialect, *g) == Some(Group::Motion) && *g != 800);
        if let (Some(&(g0, at)), Some(&(g1, _))) = (axis_group0, motion)
            && w.has_axes()
        {
            return Err(ctx.err(
                Code::AxisConflict,
                at,
                format!(
                    "Cannot use axis values with G{} and G{} on one line: both use them",
                    fmt_code(g0),
                    fmt_code(g1)
                ),
            ));
        }
        Ok(())
    }
}
