//! The G2/G3 move: words to an arc in machine coordinates.

use super::*;

impl Interpreter {
    pub(super) fn arc(
        &mut self,
        ctx: &Ctx<'_>,
        w: &mut Words,
        st: &mut State,
        clockwise: bool,
        at: At,
    ) -> BlockResult {
        let (a, b, n) = st.plane.axes();
        let letters = (AXIS_LETTERS[a] as char, AXIS_LETTERS[b] as char);
        let off_letter = |axis: usize| b"IJK"[axis];
        let wrong = [b"IJK"[n]];
        if w.has(wrong[0]) {
            let plane = match st.plane {
                Plane::Xy => "xy",
                Plane::Zx => "xz",
                Plane::Yz => "yz",
            };
            return Err(ctx.err(
                Code::ArcGeometry,
                w.at(Address::Letter(wrong[0])).unwrap_or(at),
                format!("{} word given for arc in {plane} plane", wrong[0] as char),
            ));
        }
        // Siemens writes the radius CR= (negative: more than half a circle, as R).
        let has_r = w.has(b'R') || w.peek(Address::Named(NamedAddress::Cr)).is_some();
        let has_offsets = w.has(off_letter(a)) || w.has(off_letter(b));
        if has_r && has_offsets {
            return Err(ctx.err(Code::ArcGeometry, at, "Mixed radius ijk format for arc"));
        }
        if !has_r && !has_offsets {
            return Err(ctx.err(Code::ArcGeometry, at, "R i j k words all missing for arc"));
        }
        let turns = match w.take(b'P') {
            None => 1,
            Some(p) => {
                let r = libm::round(p);
                if (p - r).abs() > 0.001 {
                    return Err(ctx.err(
                        Code::ArcGeometry,
                        at,
                        "P value not an integer with G2 or G3",
                    ));
                }
                if r < 1.0 {
                    return Err(ctx.err(
                        Code::ArcGeometry,
                        at,
                        "P value should be 1 or greater with G2 or G3",
                    ));
                }
                r as u32
            }
        };
        let start = st.pos;
        let in_plane_given = w.has(AXIS_LETTERS[a])
            || w.has(AXIS_LETTERS[b])
            || (st.plane == Plane::Xy && w.has_polar());
        let end = self.target(ctx, w, st, false)?;
        let feed = self.feed(
            ctx,
            w,
            st,
            "Cannot make arc with zero feed rate",
            "F word missing with inverse time arc move",
        )?;
        // Geometry in program units of the plane (before a G10 L2 R rotation).
        let scale = st.lin_scale();
        let start_mm = st.to_program_mm(&self.config, &start);
        let end_mm = st.to_program_mm(&self.config, &end);
        let s2 = [start_mm[a] / scale, start_mm[b] / scale];
        let e2 = [end_mm[a] / scale, end_mm[b] / scale];
        let tol = arc::ArcTolerances::new(st.inch, self.config.arc_radius_tolerance_mm);
        let geometry = if has_r {
            if !in_plane_given {
                return Err(ctx.err(
                    Code::ArcGeometry,
                    at,
                    format!(
                        "{} and {} words missing for arc in the plane",
                        letters.0, letters.1
                    ),
                ));
            }
            let r = w
                .take(b'R')
                .or_else(|| w.take_named(NamedAddress::Cr))
                .unwrap_or(0.0);
            arc::radius_format(s2, e2, r, clockwise, tol)
        } else {
            let (ia, ib) = (w.take(off_letter(a)), w.take(off_letter(b)));
            let center = if st.arc_absolute {
                match (ia, ib) {
                    (Some(i), Some(j)) => [i, j],
                    (None, _) => {
                        return Err(ctx.err(
                            Code::ArcGeometry,
                            at,
                            format!(
                                "{} word missing in absolute center arc",
                                off_letter(a) as char
                            ),
                        ));
                    }
                    (_, None) => {
                        return Err(ctx.err(
                            Code::ArcGeometry,
                            at,
                            format!(
                                "{} word missing in absolute center arc",
                                off_letter(b) as char
                            ),
                        ));
                    }
                }
            } else {
                [s2[0] + ia.unwrap_or(0.0), s2[1] + ib.unwrap_or(0.0)]
            };
            arc::center_format(s2, e2, center, tol, letters)
        }
        .map_err(|(code, msg)| ctx.err(code, at, msg))?;
        let rotation = st.rotation_deg();
        let mut center = start;
        if rotation == 0.0 {
            center[a] = geometry.center[0] * scale + st.offset(a, &self.config);
            center[b] = geometry.center[1] * scale + st.offset(b, &self.config);
        } else {
            // The centre turns with the system; so does the plane of a G18/G19 arc.
            let mut c = start_mm;
            c[a] = geometry.center[0] * scale;
            c[b] = geometry.center[1] * scale;
            center = st.to_machine(&self.config, &c);
        }
        let mv = Move {
            line: ctx.block.line,
            start,
            end,
            geometry: Geometry::Arc(Arc {
                plane: st.plane,
                center,
                clockwise,
                extra_turns: turns - 1,
                start_radius_mm: geometry.r1 * scale,
                end_radius_mm: geometry.r2 * scale,
                xy_rotation_deg: if st.plane == Plane::Xy { 0.0 } else { rotation },
            }),
            feed,
            modes: st.move_modes(&self.config, false),
            programmed: None,
        };
        self.push_move(ctx, st, mv)
    }
}
