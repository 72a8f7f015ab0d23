//! Where axis words point: targets in machine coordinates, G28/G30, G10 L2/L20, G92.

use super::*;

impl Interpreter {
    /// G28/G30: rapid through the programmed point, then to the stored home position (parameters
    /// 5161-5166 or 5181-5186, machine coordinates) of the axes given, or of all axes when
    /// none is given. The motion mode does not change (group 0).
    pub(super) fn home(
        &mut self,
        ctx: &Ctx<'_>,
        w: &mut Words,
        st: &mut State,
        g: GCode,
    ) -> BlockResult {
        let base = if g == 280 { 5161 } else { 5181 };
        let given: Vec<usize> = (0..6).filter(|&i| w.has(AXIS_LETTERS[i])).collect();
        let via = self.target(ctx, w, st, false)?;
        let mut home = via;
        for (i, h) in home.iter_mut().enumerate() {
            if given.is_empty() || given.contains(&i) {
                *h = self.params.get(base + i).unwrap_or(0.0);
            }
        }
        self.straight(ctx, st, via, Feed::Rapid)?;
        self.straight(ctx, st, home, Feed::Rapid)
    }

    /// G10 L2 (set a work offset) and G10 L20 (set it so that the current point gets the
    /// given coordinates); P0 is the active system, P1..P6 = G54..G59.
    pub(super) fn g10(
        &mut self,
        ctx: &Ctx<'_>,
        w: &mut Words,
        st: &mut State,
        at: At,
    ) -> BlockResult {
        let l = w.take(b'L').unwrap_or(-1.0);
        if l != 2.0 && l != 20.0 {
            return Err(ctx.err(
                Code::Unsupported,
                at,
                format!("G10 L{l}: only G10 L2 and G10 L20 (work offsets) are supported"),
            ));
        }
        if w.take(b'R').is_some_and(|r| r != 0.0) {
            return Err(ctx.err(
                Code::Unsupported,
                at,
                "G10 R: coordinate system rotation is not supported",
            ));
        }
        let p = w.take(b'P').unwrap_or(-1.0);
        let index = match whole_number(p) {
            Some(0) if st.coord < 6 => st.coord,
            Some(n @ 1..=6) => n as usize - 1,
            _ => {
                return Err(ctx.err(
                    Code::MissingWord,
                    at,
                    "G10 needs P0..P6 (P0 = active system, P1..P6 = G54..G59)",
                ));
            }
        };
        for (i, &letter) in AXIS_LETTERS.iter().enumerate() {
            if let Some(v) = w.take(letter) {
                alloc::rc::Rc::make_mut(&mut st.work_offsets)[index][i] = if l == 2.0 {
                    v * st.scale(i)
                } else {
                    let tool = if i == 2 { st.tool_length_mm } else { 0.0 };
                    st.pos[i] - st.g92[i] - tool - v * st.scale(i)
                };
            }
        }
        Ok(())
    }

    pub(super) fn set_g92(
        &mut self,
        ctx: &Ctx<'_>,
        w: &mut Words,
        st: &mut State,
        g: GCode,
        at: At,
    ) -> BlockResult {
        if g != 920 {
            st.g92 = [0.0; 6];
            return Ok(());
        }
        if !w.has_axes() {
            return Err(ctx.err(Code::MissingWord, at, "All axes missing with G92"));
        }
        for (i, &letter) in AXIS_LETTERS.iter().enumerate() {
            if let Some(v) = w.take(letter) {
                let base = st.pos[i] - st.fixed_offset(i, &self.config);
                st.g92[i] = base - v * st.scale(i);
            }
        }
        Ok(())
    }

    /// Target of the axis words in machine coordinates; unspecified axes stay.
    pub(super) fn target(
        &self,
        ctx: &Ctx<'_>,
        w: &mut Words,
        st: &State,
        g53: bool,
    ) -> Result<Axes, Diagnostic> {
        let mut t = st.pos;
        if g53 && !st.absolute {
            return Err(ctx.err(Code::MissingWord, ctx.whole(), "Cannot use G53 incremental"));
        }
        for (i, &letter) in AXIS_LETTERS.iter().enumerate() {
            let absolute = w.absolute(letter, st.absolute);
            if let Some(v) = w.take(letter) {
                t[i] = if g53 {
                    v * st.scale(i)
                } else if absolute {
                    v * st.scale(i) + st.offset(i, &self.config)
                } else {
                    st.pos[i] + v * st.scale(i)
                };
            }
        }
        Ok(t)
    }
}
