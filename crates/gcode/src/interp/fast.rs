//! The fast path for the block that dense CAM output is made of: `[G0|G1] X.. Y.. Z.. [F..]`
//! with literal values and nothing else. It gives exactly what the general path gives
//! (a property test runs both), without evaluating, rule-checking and dispatching every code.

use super::Interpreter;
use super::state::{FeedMode, Motion};
use crate::block::{Address, Block, Coord, Value};
use crate::command::{Command, Feed, Geometry, Move};

impl Interpreter {
    /// Executes `block` if it is a plain straight move; false when it needs the general path.
    pub(super) fn try_fast(&mut self, block: &Block) -> bool {
        if !self.fast_path
            || self.curve.is_some()
            || self.state.comp.is_some()
            || !self.comp.is_idle()
            || self.state.cycle.modal_call.is_some()
            || self.state.rotation_deg() != 0.0
            || self.state.diameter_mode
            || self.state.synced
            || !block.assigns.is_empty()
            || !block.keywords.is_empty()
            || !block.calls.is_empty()
            || block.comment.is_some()
        {
            return false;
        }
        let st = &self.state;
        let mut motion = st.motion;
        let mut feed = st.feed;
        let mut end = st.pos;
        let mut seen = 0u8;
        for w in &block.words {
            let (Address::Letter(letter), Value::Number(v), Coord::Modal) =
                (w.addr, w.value, w.coord)
            else {
                return false;
            };
            let bit = match letter {
                b'X' => 0,
                b'Y' => 1,
                b'Z' => 2,
                b'A' => 3,
                b'B' => 4,
                b'C' => 5,
                b'F' => 6,
                b'G' => 7,
                _ => return false,
            };
            if seen & (1 << bit) != 0 || v.abs() > super::MAX_VALUE {
                return false;
            }
            seen |= 1 << bit;
            match bit {
                7 if v == 0.0 => motion = Motion::Rapid,
                7 if v == 1.0 => motion = Motion::Linear,
                6 if v >= 0.0 => feed = v,
                6 | 7 => return false,
                i => {
                    let i = i as usize;
                    end[i] = if st.absolute {
                        v * st.scale(i) + st.offset(i, &self.config)
                    } else {
                        st.pos[i] + v * st.scale(i)
                    };
                }
            }
        }
        if seen & 0x3f == 0 || end.iter().any(|p| p.abs() > super::MAX_POSITION) {
            return false;
        }
        let feed_of_move = match motion {
            Motion::Rapid => Feed::Rapid,
            Motion::Linear if st.feed_mode == FeedMode::PerMinute && feed > 0.0 => {
                Feed::Velocity(feed * st.lin_scale() / 60.0)
            }
            _ => return false,
        };
        let mv = Move {
            line: block.line,
            start: st.pos,
            end,
            geometry: Geometry::Line,
            feed: feed_of_move,
            modes: st.move_modes(&self.config, matches!(feed_of_move, Feed::Rapid)),
            programmed: None,
        };
        self.state.motion = motion;
        self.state.feed = feed;
        self.state.pos = end;
        self.out.push_back(Command::Move(mv));
        true
    }
}
