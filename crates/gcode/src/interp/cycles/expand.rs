//! The lazy expansion of a cycle block into moves and events.
//!
//! Per hole (LinuxCNC's `CYCLE_MACRO`): the point moves by the step, a rapid in the plane at
//! the current level, a rapid to R unless already there, the body, and the level becomes the
//! clear level. Before the first hole the tool rises to R if it is below. Moves of zero length
//! are left out.

use super::hole::{Back, Hole, Pause};
use crate::command::{Axes, Command, Event, Feed, Geometry, Modes, Move};
use crate::diag::Span;
use alloc::collections::VecDeque;

/// A cycle block being expanded; commands come out with [`Expansion::next_command`].
#[derive(Debug)]
pub(crate) struct Expansion {
    hole: Hole,
    line: u32,
    span: Span,
    rapid_modes: Modes,
    feed_modes: Modes,
    at: Axes,
    point: [f64; 2],
    level: f64,
    left: u64,
    stage: Stage,
    queue: VecDeque<Command>,
    /// Where the commands of the block after the cycle start in the interpreter's queue when
    /// the expansion is made; they are moved into `tail` when the block commits.
    pub mark: usize,
    tail: VecDeque<Command>,
}

/// What comes next.
#[derive(Debug, Clone, Copy, PartialEq)]
enum Stage {
    /// The rise to R before the first hole.
    Start,
    /// The next hole, or the tail when none is left.
    Hole,
    /// A peck at `depth`; `first` while no infeed was made in this hole.
    Peck { depth: f64, first: bool },
    /// The block's commands after the cycle.
    Tail,
}

/// The line, place and modes every command of the expansion carries.
#[derive(Debug, Clone, Copy)]
pub(crate) struct Tags {
    /// Source line of the cycle block.
    pub line: u32,
    /// Its place, for events.
    pub span: Span,
    /// Modes of the rapids.
    pub rapid: Modes,
    /// Modes of the feed moves.
    pub feed: Modes,
}

impl Expansion {
    /// The expansion of `hole` from `start`, its commands after the first `mark` of the
    /// interpreter's queue.
    pub fn new(hole: Hole, start: Axes, tags: Tags, mark: usize) -> Self {
        let (_, _, n) = hole.axes;
        Expansion {
            point: hole.base,
            level: start[n],
            left: hole.repeats,
            stage: if hole.repeats == 0 {
                Stage::Tail
            } else {
                Stage::Start
            },
            hole,
            line: tags.line,
            span: tags.span,
            rapid_modes: tags.rapid,
            feed_modes: tags.feed,
            at: start,
            queue: VecDeque::with_capacity(16),
            mark,
            tail: VecDeque::new(),
        }
    }

    /// Sets the commands that follow the cycle in its block.
    pub fn set_tail(&mut self, tail: VecDeque<Command>) {
        self.tail = tail;
    }

    /// Gives every command still to come `line` and `span` (a subroutine file's block is
    /// reported at its call).
    pub fn relabel(&mut self, line: u32, span: Span) {
        self.line = line;
        self.span = span;
        for c in self.queue.iter_mut().chain(self.tail.iter_mut()) {
            match c {
                Command::Move(m) => m.line = line,
                Command::Event {
                    line: l, span: s, ..
                } => {
                    *l = line;
                    *s = span;
                }
            }
        }
    }

    /// The next command, `None` when the block is done.
    pub fn next_command(&mut self) -> Option<Command> {
        loop {
            if let Some(c) = self.queue.pop_front() {
                return Some(c);
            }
            match self.stage {
                Stage::Start => self.start(),
                Stage::Hole => self.next_hole(),
                Stage::Peck { depth, first } => self.peck(depth, first),
                Stage::Tail => return self.tail.pop_front(),
            }
        }
    }

    fn start(&mut self) {
        if self.level < self.hole.r {
            self.level_to(self.hole.r, None);
            self.level = self.hole.r;
        }
        self.stage = Stage::Hole;
    }

    fn next_hole(&mut self) {
        if self.left == 0 {
            self.stage = Stage::Tail;
            return;
        }
        self.left -= 1;
        let step = self.hole.step;
        self.point = [self.point[0] + step[0], self.point[1] + step[1]];
        let (a, b, n) = self.hole.axes;
        let mut to = self.at;
        to[a] = self.point[0];
        to[b] = self.point[1];
        to[n] = self.level;
        self.go(to, None);
        self.level_to(self.hole.r, None);
        match self.hole.body.pecks {
            Some(p) => {
                self.stage = Stage::Peck {
                    depth: p.first_depth,
                    first: true,
                }
            }
            None => self.finish_hole(true),
        }
    }

    fn peck(&mut self, depth: f64, first: bool) {
        let Some(p) = self.hole.body.pecks else {
            return self.finish_hole(first);
        };
        if depth <= self.hole.body.bottom {
            return self.finish_hole(first);
        }
        let feed = if first { p.first_feed } else { self.hole.feed };
        self.level_to(depth, Some(feed));
        if let Some(s) = p.dwell_s {
            self.event(Event::Dwell(s));
        }
        match p.back {
            Back::Rapid(up) => self.level_to(depth + up, None),
            Back::Feed(up) => self.level_to(depth + up, Some(self.hole.feed)),
            Back::Out {
                level,
                dwell_s,
                above,
            } => {
                self.level_to(level, None);
                if let Some(s) = dwell_s {
                    self.event(Event::Dwell(s));
                }
                self.level_to(depth + above, None);
            }
        }
        self.stage = Stage::Peck {
            depth: depth - p.stroke,
            first: false,
        };
    }

    fn finish_hole(&mut self, first: bool) {
        let body = &self.hole.body;
        let feed = match body.pecks {
            Some(p) if first => p.first_feed,
            _ => self.hole.feed,
        };
        let (bottom, pauses, feed_out, restore) =
            (body.bottom, body.at_bottom, body.feed_out, body.restore);
        self.level_to(bottom, Some(feed));
        for pause in pauses.into_iter().flatten() {
            self.event(match pause {
                Pause::Dwell(s) => Event::Dwell(s),
                Pause::Spindle(dir) => Event::Spindle(dir),
            });
        }
        if feed_out {
            self.level_to(self.hole.r, Some(self.hole.feed));
        }
        self.level_to(self.hole.clear, None);
        if let Some(dir) = restore {
            self.event(Event::Spindle(dir));
        }
        self.level = self.hole.clear;
        self.stage = Stage::Hole;
    }

    fn level_to(&mut self, level: f64, feed: Option<Feed>) {
        let mut to = self.at;
        to[self.hole.axes.2] = level;
        self.go(to, feed);
    }

    /// A line to `to`: a rapid without `feed`; nothing when the tool is there.
    fn go(&mut self, to: Axes, feed: Option<Feed>) {
        if to == self.at {
            return;
        }
        let modes = if feed.is_some() {
            self.feed_modes
        } else {
            self.rapid_modes
        };
        self.queue.push_back(Command::Move(Move {
            line: self.line,
            start: self.at,
            end: to,
            geometry: Geometry::Line,
            feed: feed.unwrap_or(Feed::Rapid),
            modes,
            programmed: None,
        }));
        self.at = to;
    }

    fn event(&mut self, event: Event) {
        self.queue.push_back(Command::Event {
            line: self.line,
            span: self.span,
            event,
        });
    }
}
