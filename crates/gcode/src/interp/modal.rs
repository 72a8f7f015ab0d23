//! Modal settings of a block (plane, units, offsets selection, path control...), dwell, and
//! the feed of a move.

use super::*;

impl Interpreter {
    pub(super) fn apply_modal_codes(
        &mut self,
        ctx: &Ctx<'_>,
        w: &mut Words,
        st: &mut State,
    ) -> BlockResult {
        for i in 0..w.g.len() {
            let (g, at) = w.g[i];
            match g {
                70 => st.diameter_mode = true,
                80 => st.diameter_mode = false,
                170 => st.plane = Plane::Xy,
                180 => st.plane = Plane::Zx,
                190 => st.plane = Plane::Yz,
                200 | 700 | 7000 => st.inch = true,
                210 | 710 | 7100 => st.inch = false,
                400 | 410 | 420 | 411 | 421 => {}
                430 => {
                    let h = match w.take(b'H') {
                        Some(h) => whole_number(h).ok_or_else(|| {
                            ctx.err(
                                Code::MissingWord,
                                w.at(Address::Letter(b'H')).unwrap_or(at),
                                "H word must be a non-negative integer",
                            )
                        })?,
                        None => st.tool_loaded,
                    };
                    let tool = st.tools.iter().find(|t| t.number == h);
                    st.tool_length_mm = match tool {
                        _ if h == 0 => 0.0,
                        Some(t) => t.length_mm,
                        None if self.config.tools.is_empty() => {
                            self.warnings.push(Diagnostic::warning(
                                Code::MissingWord,
                                ctx.span(at),
                                format!("the machine has no tool table: tool {h} gets length 0"),
                            ));
                            0.0
                        }
                        None => {
                            return Err(ctx.err(
                                Code::MissingWord,
                                at,
                                format!("tool {h} is not in the machine's tool table"),
                            ));
                        }
                    };
                }
                490 => st.tool_length_mm = 0.0,
                540..=590 => st.coord = usize::from((g - 540) / 10),
                5000 => st.coord = usize::MAX,
                610 => st.path = PathMode::ExactPath,
                611 | 600 => st.path = PathMode::ExactStop,
                640 => {
                    if self.dialect == Dialect::LinuxCnc {
                        let scale = st.lin_scale();
                        st.p_tolerance_mm = w.take(b'P').map(|p| p * scale);
                        st.naive_cam_mm = w.take(b'Q').map(|q| q * scale);
                    }
                    st.path = PathMode::Blend(BlendKind::G64);
                }
                6410 => st.path = PathMode::Blend(BlendKind::G641),
                6420 => st.path = PathMode::Blend(BlendKind::G642),
                6450 => st.path = PathMode::Blend(BlendKind::G645),
                900 => st.absolute = true,
                910 => st.absolute = false,
                901 => st.arc_absolute = true,
                911 => st.arc_absolute = false,
                980 => st.cycle.retract_to_r = false,
                990 => st.cycle.retract_to_r = true,
                960 | 970 | 6010 | 6020 | 6030 | 690 => {}
                50 if self.dialect == Dialect::Fanuc => {
                    let p = w.take(b'P').unwrap_or(0.0);
                    st.high_precision = p != 0.0;
                }
                51 if self.dialect == Dialect::Fanuc => {
                    let q = w.take(b'Q').unwrap_or(0.0);
                    st.high_precision = q != 0.0;
                }
                _ => {}
            }
        }
        if let Some(adis) = w.take_named(NamedAddress::Adis) {
            st.adis_mm = adis * st.lin_scale();
        }
        if let Some(adispos) = w.take_named(NamedAddress::AdisPos) {
            st.adispos_mm = adispos * st.lin_scale();
        }
        if let Some(ctol) = w.take_named(NamedAddress::Ctol) {
            st.ctol_mm = (ctol >= 0.0).then(|| ctol * st.lin_scale());
        }
        w.take_named(NamedAddress::Otol);
        w.take_named(NamedAddress::Atol);
        // Group 7 after the plane and the units, as in LinuxCNC's order of execution.
        self.cutter_comp_code(ctx, w, st)
    }

    pub(super) fn dwell_seconds(
        &self,
        ctx: &Ctx<'_>,
        w: &mut Words,
        st: &State,
    ) -> Result<f64, Diagnostic> {
        let missing = |m: &str| ctx.err(Code::MissingWord, ctx.whole(), String::from(m));
        let s = match self.dialect {
            Dialect::LinuxCnc => w
                .take(b'P')
                .ok_or_else(|| missing("Dwell time P word missing with G4"))?,
            Dialect::Fanuc => match (w.take(b'X'), w.take(b'P')) {
                (Some(x), _) => x,
                (None, Some(p)) => p / 1000.0,
                (None, None) => {
                    return Err(missing(
                        "Dwell needs X (seconds) or P (milliseconds) with G04",
                    ));
                }
            },
            Dialect::Siemens => match (w.take(b'F'), w.take(b'S')) {
                (Some(f), _) => f,
                (None, Some(rev)) if st.spindle_rpm > 0.0 => rev * 60.0 / st.spindle_rpm,
                _ => {
                    return Err(missing(
                        "Dwell needs F (seconds) or S (spindle revolutions) with G4",
                    ));
                }
            },
        };
        if !(s >= 0.0 && s.is_finite()) {
            return Err(ctx.err(
                Code::MissingWord,
                ctx.whole(),
                "Dwell time must not be negative",
            ));
        }
        Ok(s)
    }

    pub(super) fn feed(
        &self,
        ctx: &Ctx<'_>,
        w: &Words,
        st: &State,
        zero: &str,
        inverse: &str,
    ) -> Result<Feed, Diagnostic> {
        let scale = st.lin_scale();
        match st.feed_mode {
            FeedMode::PerMinute if st.feed > 0.0 => Ok(Feed::Velocity(st.feed * scale / 60.0)),
            FeedMode::PerMinute => Err(ctx.err(Code::NoFeed, ctx.whole(), String::from(zero))),
            FeedMode::InverseTime if w.has(b'F') && st.feed > 0.0 => {
                Ok(Feed::Duration(60.0 / st.feed))
            }
            FeedMode::InverseTime => Err(ctx.err(Code::NoFeed, ctx.whole(), String::from(inverse))),
            FeedMode::PerRevolution if st.feed > 0.0 && st.spindle_rpm > 0.0 => {
                Ok(Feed::Velocity(st.feed * scale * st.spindle_rpm / 60.0))
            }
            FeedMode::PerRevolution => Err(ctx.err(
                Code::NoFeed,
                ctx.whole(),
                "Feed per revolution (G95) needs a non-zero F and spindle speed S",
            )),
        }
    }

    /// Restores the modal state that M73 saved, as LinuxCNC does on return: units, plane,
    /// distance and arc distance modes, feed mode, coordinate system, tool length offset, path
    /// control, F, S, spindle and coolant; not the motion mode, position or offsets. Spindle
    /// and coolant changes are events at `site`.
    pub(crate) fn restore_modes(&mut self, saved: &State, site: Span) {
        let st = &mut self.state;
        st.inch = saved.inch;
        st.plane = saved.plane;
        st.absolute = saved.absolute;
        st.arc_absolute = saved.arc_absolute;
        st.feed_mode = saved.feed_mode;
        st.coord = saved.coord;
        st.tool_length_mm = saved.tool_length_mm;
        st.path = saved.path;
        st.p_tolerance_mm = saved.p_tolerance_mm;
        st.naive_cam_mm = saved.naive_cam_mm;
        st.feed = saved.feed;
        let mut events = Vec::new();
        if st.spindle_rpm != saved.spindle_rpm {
            st.spindle_rpm = saved.spindle_rpm;
            events.push(Event::SpindleSpeed(saved.spindle_rpm));
        }
        if st.spindle != saved.spindle {
            st.spindle = saved.spindle;
            events.push(Event::Spindle(saved.spindle));
        }
        if (st.mist, st.flood) != (saved.mist, saved.flood) {
            (st.mist, st.flood) = (saved.mist, saved.flood);
            events.push(Event::Coolant {
                mist: saved.mist,
                flood: saved.flood,
            });
        }
        for event in events {
            self.push_event(Command::Event {
                line: site.line,
                span: site,
                event,
            });
        }
    }
}
