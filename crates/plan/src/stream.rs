//! Incremental path building for streamed programs: interpreter commands in, planner inputs
//! out as soon as they are final, in constant memory.
//!
//! [`Builder`](crate::offline::Builder) collects every run of moves between stops and
//! blends it at once. A corner blend needs the move after the corner, and what becomes of a
//! move depends only on the corners at its two ends, so the output of move `i` is final as
//! soon as move `i + 1` is known (or the run ends). [`StreamBuilder`] keeps the previous and
//! the current move, blends the window `previous, current, next` with
//! [`blend::blend_corners`], keeps what belongs to the current move, and cuts long NURBS with
//! [`blend::split_curves`], as the builder does. The inputs are the builder's, segment for
//! segment and bit for bit (tested below), so a streamed program plans exactly as
//! `contour simulate` plans it. "Known" is as the smoothing gives moves out
//! ([`Compressor`]): a run of dense lines when it ends, a long feed line when what follows it
//! is emitted (a run after it may move their shared vertex).

use crate::blend;
use crate::ceiling::MachineLimits;
use crate::compress::{Compressor, SmoothingStats};
use crate::io::{IoCommand, IoEvent, io_command};
use crate::io_order::IoOrder;
use crate::offline::Input;
use crate::path::{Path, PathError, Segment};
use alloc::collections::VecDeque;
use alloc::vec::Vec;
use contour_gcode::command::{Command, Event};
use contour_geom::Geometry;

/// Turns interpreter commands into planner inputs one move behind what the smoothing gives out
/// (see the module docs). Holds at most two moves plus the inputs not yet taken.
#[derive(Debug, Default)]
pub struct StreamBuilder {
    compressor: Compressor,
    /// The move before `current` in the same run, when it is a line (only a line can share
    /// a blended corner with `current`).
    previous: Option<Segment>,
    /// The move whose output waits for the next move.
    current: Option<Segment>,
    ready: VecDeque<Input>,
    programmed_mm: f64,
    moves: usize,
    /// The machine, when corners are only blended where that is faster than stopping.
    machine: Option<MachineLimits>,
    /// I/O events whose place is after the output of `current`: event, sync.
    after_current: Vec<(IoEvent, bool)>,
    io: IoOrder,
}

impl StreamBuilder {
    /// A builder with nothing received.
    pub fn new() -> StreamBuilder {
        StreamBuilder::default()
    }

    /// A builder that blends corners as [`crate::offline::Builder::for_machine`] does.
    pub fn for_machine(m: MachineLimits) -> StreamBuilder {
        StreamBuilder {
            machine: Some(m),
            ..StreamBuilder::default()
        }
    }

    /// Takes one command. Moves that go nowhere are skipped.
    pub fn command(&mut self, c: &Command, arc_radius_tolerance_mm: f64) -> Result<(), PathError> {
        match c {
            Command::Move(m) => {
                let mut one = Path::default();
                if one.push(m, arc_radius_tolerance_mm)?
                    && let Some(seg) = one.segments.pop()
                {
                    self.programmed_mm += seg.curve.length();
                    self.moves += 1;
                    self.compressor.push(seg);
                    while let Some(s) = self.compressor.pop() {
                        self.next_move(s);
                    }
                }
            }
            Command::Event { event, line, .. } => match event {
                Event::Stop | Event::OptionalStop | Event::End | Event::ToolChange(_) => {
                    self.end_run();
                    self.ready.push_back(Input::Stop);
                }
                Event::Dwell(s) => {
                    self.end_run();
                    self.ready.push_back(Input::Dwell(*s));
                }
                e => {
                    // Smoothing never reaches across an event.
                    self.compressor.flush();
                    while let Some(s) = self.compressor.pop() {
                        self.next_move(s);
                    }
                    match io_command(e, *line) {
                        Some(IoCommand::Event { event, sync }) if self.current.is_some() => {
                            self.after_current.push((event, sync));
                        }
                        Some(IoCommand::Event { event, sync }) => {
                            self.io.place(event, sync, &mut self.ready);
                        }
                        Some(IoCommand::Wait(w)) => {
                            self.end_run();
                            self.ready.push_back(Input::Wait(w));
                        }
                        None => {}
                    }
                }
            },
        }
        Ok(())
    }

    /// No more commands: the last move is final.
    pub fn finish(&mut self) {
        self.end_run();
        self.io.flush(&mut self.ready);
    }

    /// The next final input, in order.
    pub fn pop(&mut self) -> Option<Input> {
        self.ready.pop_front()
    }

    /// Length of the path as programmed so far, mm (summed in program order, as
    /// [`Path::length`] sums it).
    pub fn programmed_length_mm(&self) -> f64 {
        self.programmed_mm
    }

    /// What the smoothing of dense lines did so far.
    pub fn smoothing(&self) -> SmoothingStats {
        self.compressor.stats()
    }

    /// Moves received that go somewhere.
    pub fn moves(&self) -> usize {
        self.moves
    }

    fn next_move(&mut self, next: Segment) {
        if let Some(current) = self.current.take() {
            self.emit(&current, Some(&next));
            self.previous = is_line(&current).then_some(current);
        }
        self.place_after_current();
        self.current = Some(next);
    }

    fn end_run(&mut self) {
        self.compressor.flush();
        while let Some(s) = self.compressor.pop() {
            self.next_move(s);
        }
        if let Some(current) = self.current.take() {
            self.emit(&current, None);
        }
        self.place_after_current();
        self.previous = None;
    }

    /// The events held behind `current` take their place (its output has gone out).
    fn place_after_current(&mut self) {
        for (e, sync) in self.after_current.drain(..) {
            self.io.place(e, sync, &mut self.ready);
        }
    }

    /// Queues what `current` becomes between `self.previous` and `next`.
    fn emit(&mut self, current: &Segment, next: Option<&Segment>) {
        let executed = if is_line(current) {
            blended(
                self.previous.as_ref(),
                current,
                next.filter(|n| is_line(n)),
                self.machine.as_ref(),
            )
        } else {
            // Only line-line corners are blended: a curve is left as it is.
            Path {
                segments: alloc::vec![current.clone()],
            }
        };
        let split = blend::split_curves(&executed);
        for seg in split.segments {
            self.io.segment(seg, &mut self.ready);
        }
    }
}

/// What `blend_corners` makes of `current` in the window `previous, current, next`. The
/// window's segments are tagged through their `line` (every output segment copies the line
/// of the move it comes from; geometry never depends on it), and the lines are restored.
fn blended(
    previous: Option<&Segment>,
    current: &Segment,
    next: Option<&Segment>,
    machine: Option<&MachineLimits>,
) -> Path {
    const CURRENT: u32 = 1;
    let tagged = |s: &Segment, tag: u32| Segment {
        line: tag,
        ..s.clone()
    };
    let mut window = Path::default();
    window.segments.extend(previous.map(|p| tagged(p, 0)));
    window.segments.push(tagged(current, CURRENT));
    window.segments.extend(next.map(|n| tagged(n, 2)));
    let segments: Vec<Segment> = blend::blend_corners(&window, machine)
        .segments
        .into_iter()
        .filter(|s| s.line == CURRENT)
        .map(|s| Segment {
            line: current.line,
            ..s
        })
        .collect();
    Path { segments }
}

fn is_line(s: &Segment) -> bool {
    matches!(s.curve.geometry(), Geometry::Line(_))
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::offline::Builder;
    use contour_gcode::Dialect;
    use contour_gcode::config::InterpConfig;
    use contour_gcode::program::{Output, Program};

    fn commands(text: &str) -> Vec<Command> {
        Program::new(text.as_bytes(), Dialect::LinuxCnc, InterpConfig::default())
            .filter_map(|o| match o {
                Output::Command(c) => Some(c),
                Output::Diagnostic(d) => {
                    assert!(d.severity < contour_gcode::Severity::Error, "{d}");
                    None
                }
            })
            .collect()
    }

    /// Kind, line, length, end and a few points, all as bits.
    fn key(input: &Input) -> Vec<u64> {
        match input {
            Input::Stop => alloc::vec![1],
            Input::Dwell(s) => alloc::vec![2, s.to_bits()],
            Input::Io(e) => {
                let (kind, code, channel, value, q, line) = e.key();
                alloc::vec![
                    4,
                    kind.into(),
                    code.into(),
                    channel.into(),
                    value,
                    q,
                    line.into()
                ]
            }
            Input::Wait(w) => alloc::vec![5, w.timeout_s.to_bits(), w.line.into()],
            Input::Segment(s) => {
                let len = s.curve.length();
                let mut k = alloc::vec![3, u64::from(s.line), len.to_bits()];
                k.extend(s.end.iter().map(|x| x.to_bits()));
                for f in [0.0, 0.25, 0.5, 0.75, 1.0] {
                    k.extend(s.curve.point_at_s(f * len).iter().map(|x| x.to_bits()));
                }
                k
            }
        }
    }

    #[test]
    fn streamed_inputs_equal_the_builders_bit_for_bit() {
        let text = "G21 G90 G64 P0.05 F3000\n\
            G1 X10\nG1 X10 Y10\nG1 X10 Y10\nG1 X20 Y12\nG2 X30 Y12 I5 J0\nG1 X30 Y20\n\
            G1 X40 Y25\nG4 P0.5\nG1 X45\nG1 X45 Y30\nM0\nG1 X50 Y35\n\
            G5.2 P1 L4\nX52 Y36 P1\nX54 Y40 P1\nX56 Y36 P1\nX58 Y34 P1\nX60 Y40 P1\nG5.3\n\
            G1 X70 Y40\nG1 X70 Y50 G9\nG1 X80 Y55\nG1 X90 Y50\n\
            X90.05 Y50.001\nX90.1 Y50.003\nX90.15 Y50.006\nX90.2 Y50.01\nX90.25 Y50.015\n\
            X90.3 Y50.021\nX90.35 Y50.028\nG0 Z5\nM2\n";
        let mut builder = Builder::default();
        let mut stream = StreamBuilder::new();
        let mut streamed = Vec::new();
        for c in commands(text) {
            builder.command(&c, 0.01).unwrap();
            stream.command(&c, 0.01).unwrap();
            streamed.extend(core::iter::from_fn(|| stream.pop()).map(|i| key(&i)));
        }
        stream.finish();
        streamed.extend(core::iter::from_fn(|| stream.pop()).map(|i| key(&i)));
        let (programmed, inputs) = builder.finish();
        let built: Vec<Vec<u64>> = inputs.iter().map(key).collect();
        assert!(built.len() > 20, "{}", built.len());
        let fitted = |i: &Input| {
            matches!(i, Input::Segment(s)
                if matches!(s.curve.geometry(), Geometry::Nurbs(_)) && s.end[0] > 90.0)
        };
        assert!(
            inputs.iter().any(fitted),
            "the dense tail is fitted with a spline"
        );
        assert_eq!(streamed, built);
        assert_eq!(
            stream.programmed_length_mm().to_bits(),
            programmed.length().to_bits()
        );
        assert_eq!(stream.moves(), programmed.segments.len());
    }

    /// A move is given out once the segment after it is known. A feed line under blending
    /// is known once the segment after it is, too: a run of dense lines after it may move
    /// their shared vertex (`compress`).
    #[test]
    fn a_move_is_given_out_once_the_next_one_is_known() {
        let mut stream = StreamBuilder::new();
        for c in commands("G21 G90 G64 P0.1 F600\nG1 X10\nG1 X10 Y10\nG1 X20 Y10\n") {
            stream.command(&c, 0.01).unwrap();
        }
        // X10 is final (trimmed, then its corner blend); X10 Y10 waits for X20 Y10, which
        // waits for what follows it.
        assert!(matches!(stream.pop(), Some(Input::Segment(_))));
        assert!(matches!(stream.pop(), Some(Input::Segment(_))));
        assert!(stream.pop().is_none());
        stream.finish();
        for _ in 0..3 {
            assert!(matches!(stream.pop(), Some(Input::Segment(_))));
        }
        assert!(stream.pop().is_none());
    }
}
