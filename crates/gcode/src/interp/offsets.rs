//! Where axis words point: targets in machine coordinates, G28/G30, G10 L2/L20 (with the
//! rotation R), G92.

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

    /// G10 L2 (set a work offset, `R` its rotation about Z in degrees) and G10 L20 (set it so
    /// that the current point gets the given coordinates); P0 is the active system, P1..P6 =
    /// G54..G59. G10 L1/L10 set the tool table (`tools`).
    pub(super) fn g10(
        &mut self,
        ctx: &Ctx<'_>,
        w: &mut Words,
        st: &mut State,
        at: At,
    ) -> BlockResult {
        let l = w.take(b'L').unwrap_or(-1.0);
        if l == 1.0 || l == 10.0 {
            return self.g10_tool(ctx, w, st, at, l == 10.0);
        }
        if l != 2.0 && l != 20.0 {
            return Err(ctx.err(
                Code::Unsupported,
                at,
                format!("G10 L{l}: only G10 L1, L2, L10 and L20 are supported"),
            ));
        }
        let r_at = w.at(Address::Letter(b'R')).unwrap_or(at);
        let r = w.take(b'R');
        if r.is_some_and(|r| r != 0.0) && self.dialect != Dialect::LinuxCnc {
            return Err(ctx.err(
                Code::Unsupported,
                r_at,
                "G10 R: coordinate system rotation is LinuxCNC's (G10 L2 R)",
            ));
        }
        if l == 20.0 && r.is_some() {
            return Err(ctx.err(Code::MissingWord, r_at, "R not allowed in G10 L20"));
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
        let rotation = st.rotations[index];
        let xy = [w.take(b'X'), w.take(b'Y')];
        if l == 20.0 && rotation != 0.0 && xy.iter().any(Option::is_some) {
            // The point's coordinates in that system, turned: the new origin puts it at `xy`.
            let work = st.work_offsets[index];
            let shifted = [st.pos[0] - work[0], st.pos[1] - work[1]];
            let current = frame::rotate(shifted, -rotation);
            let wanted: [f64; 2] =
                core::array::from_fn(|k| xy[k].map_or(current[k], |v| v * st.scale(k) + st.g92[k]));
            let turned = frame::rotate(wanted, rotation);
            let offsets = alloc::rc::Rc::make_mut(&mut st.work_offsets);
            offsets[index][0] = st.pos[0] - turned[0];
            offsets[index][1] = st.pos[1] - turned[1];
        }
        for (i, &letter) in AXIS_LETTERS.iter().enumerate() {
            let given = if i < 2 { xy[i] } else { w.take(letter) };
            if let Some(v) = given {
                if l == 20.0 && rotation != 0.0 && i < 2 {
                    continue;
                }
                alloc::rc::Rc::make_mut(&mut st.work_offsets)[index][i] = if l == 2.0 {
                    v * st.scale(i)
                } else {
                    let tool = if i == 2 { st.tool_length_mm } else { 0.0 };
                    st.pos[i] - st.g92[i] - tool - v * st.scale(i)
                };
            }
        }
        if let Some(r) = r {
            st.rotations[index] = r;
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
        let rotation = st.rotation_deg();
        let turned = frame::rotate(
            [
                st.pos[0] - st.fixed_offset(0, &self.config),
                st.pos[1] - st.fixed_offset(1, &self.config),
            ],
            -rotation,
        );
        for (i, &letter) in AXIS_LETTERS.iter().enumerate() {
            if let Some(v) = w.take(letter) {
                let base = if i < 2 && rotation != 0.0 {
                    turned[i]
                } else {
                    st.pos[i] - st.fixed_offset(i, &self.config)
                };
                st.g92[i] = base - v * st.scale(i);
            }
        }
        Ok(())
    }

    /// Target of the axis words in machine coordinates; unspecified axes stay. In a rotated
    /// system, or with polar words, X and Y are placed in program coordinates and turned into
    /// the machine together (see `frame`).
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
        if g53 && w.has_polar() {
            return Err(ctx.err(
                Code::MissingWord,
                ctx.whole(),
                "Cannot use polar coordinates with G53",
            ));
        }
        if !g53 && (st.rotation_deg() != 0.0 || w.has_polar()) {
            let xy_given = w.has(b'X') || w.has(b'Y') || w.has_polar();
            let current = st.to_program_mm(&self.config, &st.pos);
            let mut p = current;
            let mut given = [false; 6];
            for (i, &letter) in AXIS_LETTERS.iter().enumerate() {
                if let Some(v) = w.take(letter) {
                    given[i] = true;
                    let base = if st.absolute { 0.0 } else { current[i] };
                    p[i] = base + v * st.scale(i);
                }
            }
            polar::apply(ctx, w, st, &mut p)?;
            let m = st.to_machine(&self.config, &p);
            for i in 0..6 {
                if given[i] || (i < 2 && xy_given) {
                    t[i] = m[i];
                }
            }
            return Ok(t);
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
