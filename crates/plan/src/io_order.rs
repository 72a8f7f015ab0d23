//! Where I/O events go in the planner's input, one rule for [`crate::offline::Builder`] and
//! [`crate::stream::StreamBuilder`], so both give the same inputs.
//!
//! An event's place is after the segments of the moves programmed before it. There an
//! immediate event goes out; a synchronised one (M62/M63/M67) waits and goes out right before
//! the next segment, past any stop, dwell or wait (or at the end when no segment follows).

use crate::io::IoEvent;
use crate::offline::Input;
use crate::path::Segment;
use alloc::vec::Vec;

/// The synchronised events waiting for the next segment.
#[derive(Debug, Default, Clone)]
pub(crate) struct IoOrder {
    waiting: Vec<IoEvent>,
}

impl IoOrder {
    /// An event whose place has come.
    pub(crate) fn place(&mut self, event: IoEvent, sync: bool, out: &mut impl Extend<Input>) {
        if sync {
            self.waiting.push(event);
        } else {
            out.extend([Input::Io(event)]);
        }
    }

    /// A segment: the waiting events go out before it.
    pub(crate) fn segment(&mut self, seg: Segment, out: &mut impl Extend<Input>) {
        self.flush(out);
        out.extend([Input::Segment(seg)]);
    }

    /// The waiting events go out (the end of the program).
    pub(crate) fn flush(&mut self, out: &mut impl Extend<Input>) {
        if !self.waiting.is_empty() {
            out.extend(self.waiting.drain(..).map(Input::Io));
        }
    }
}
