//! Motion-synchronised I/O through the planner: events in the fixed-size form the real-time
//! side carries ([`IoEvent`]), M66 waits ([`Wait`]) and the simulated inputs they are
//! resolved against ([`Inputs`]).
//!
//! Timing rules (see the README): M64/M65/M68 and user M codes take effect at the first
//! setpoint after the motion programmed before them (at the start of the next move, or of the
//! dwell, wait or stop that follows); M62/M63/M67 at the first setpoint of the next move
//! (past any dwell, wait or stop), or at the end when no move follows. An M66 wait is an
//! exact stop and a rest until its input meets the condition or the timeout passes; its
//! result is an event at the first setpoint after the wait.

use alloc::vec::Vec;
use contour_gcode::command::{Event, Input, WaitMode};

/// What an [`IoEvent`] does.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
#[repr(u8)]
pub enum IoKind {
    /// M62-M65: digital output `channel` set to `value` (0 or 1).
    DigitalOut = 0,
    /// M67/M68: analog output `channel` set to `value`.
    AnalogOut = 1,
    /// M66 on a digital input: `value` is the result (the input's level, -1 on timeout).
    DigitalWait = 2,
    /// M66 on an analog input (L0): `value` is the value read.
    AnalogRead = 3,
    /// M100-M199: `value` is P, `q` is Q (NaN when absent).
    UserM = 4,
}

impl IoKind {
    /// The name written in event files and JSON.
    pub fn name(self) -> &'static str {
        match self {
            IoKind::DigitalOut => "dout",
            IoKind::AnalogOut => "aout",
            IoKind::DigitalWait => "din",
            IoKind::AnalogRead => "ain",
            IoKind::UserM => "user",
        }
    }
}

/// One I/O event in fixed-size form (no allocation to copy it).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct IoEvent {
    /// What it does.
    pub kind: IoKind,
    /// The M code, 62..=199.
    pub code: u16,
    /// Output or input number (0 for user M codes).
    pub channel: u32,
    /// Output level or value, wait result, or P (see [`IoKind`]).
    pub value: f64,
    /// Q of a user M code; NaN otherwise or when absent.
    pub q: f64,
    /// Source line.
    pub line: u32,
}

/// An [`IoEvent`] as bits: kind, code, channel, value, q, line.
pub type IoKey = (u8, u16, u32, u64, u64, u32);

impl IoEvent {
    /// The event's bits, for exact comparisons (NaN included).
    pub fn key(&self) -> IoKey {
        let e = self;
        let kind = e.kind as u8;
        (
            kind,
            e.code,
            e.channel,
            e.value.to_bits(),
            e.q.to_bits(),
            e.line,
        )
    }
}

/// An M66 wait.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Wait {
    /// The input.
    pub input: Input,
    /// What it waits for.
    pub mode: WaitMode,
    /// Longest wait, s.
    pub timeout_s: f64,
    /// Source line.
    pub line: u32,
}

impl Wait {
    /// The result event of the wait, with `value`.
    pub fn result(&self, value: f64) -> IoEvent {
        let (kind, channel) = match self.input {
            Input::Digital(n) => (IoKind::DigitalWait, n),
            Input::Analog(n) => (IoKind::AnalogRead, n),
        };
        IoEvent {
            kind,
            code: 66,
            channel,
            value,
            q: f64::NAN,
            line: self.line,
        }
    }
}

/// What an interpreter event means to the planner's I/O.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum IoCommand {
    /// An output or user M code; `sync` ones wait for the next move.
    Event {
        /// The event.
        event: IoEvent,
        /// M62/M63/M67.
        sync: bool,
    },
    /// M66.
    Wait(Wait),
}

/// The I/O meaning of `event` at `line`, if it has one.
pub fn io_command(event: &Event, line: u32) -> Option<IoCommand> {
    let out = |kind, code, channel, value, sync| IoCommand::Event {
        event: IoEvent {
            kind,
            code,
            channel,
            value,
            q: f64::NAN,
            line,
        },
        sync,
    };
    Some(match *event {
        Event::DigitalOut { channel, on, sync } => {
            let code = match (on, sync) {
                (true, true) => 62,
                (false, true) => 63,
                (true, false) => 64,
                (false, false) => 65,
            };
            out(
                IoKind::DigitalOut,
                code,
                channel,
                f64::from(u8::from(on)),
                sync,
            )
        }
        Event::AnalogOut {
            channel,
            value,
            sync,
        } => out(
            IoKind::AnalogOut,
            if sync { 67 } else { 68 },
            channel,
            value,
            sync,
        ),
        Event::UserM { code, p, q } => IoCommand::Event {
            event: IoEvent {
                kind: IoKind::UserM,
                code,
                channel: 0,
                value: p.unwrap_or(f64::NAN),
                q: q.unwrap_or(f64::NAN),
                line,
            },
            sync: false,
        },
        Event::WaitInput {
            input,
            mode,
            timeout_s,
        } => IoCommand::Wait(Wait {
            input,
            mode,
            timeout_s,
            line,
        }),
        _ => return None,
    })
}

/// A simulated input: its value from the start and the changes after it.
#[derive(Debug, Clone, PartialEq)]
pub struct SimInput {
    /// Which input.
    pub input: Input,
    /// Value at t = 0 (digital: 0 low, anything else high).
    pub value: f64,
    /// Changes `(t_s, value)`, in time order: from `t_s` on, the input has `value`.
    pub changes: Vec<(f64, f64)>,
}

impl SimInput {
    fn value_at(&self, t_s: f64) -> f64 {
        let later = self.changes.partition_point(|c| c.0 <= t_s);
        later
            .checked_sub(1)
            .map_or(self.value, |i| self.changes[i].1)
    }

    /// The first time at or after `t_s` where the level becomes `high`, when it changes.
    fn edge_after(&self, t_s: f64, high: bool) -> Option<f64> {
        let mut before = self.value_at(t_s) != 0.0;
        for &(at, v) in self.changes.iter().filter(|c| c.0 >= t_s) {
            let now = v != 0.0;
            if now != before && now == high {
                return Some(at);
            }
            before = now;
        }
        None
    }
}

/// The inputs M66 waits on, as functions of time (the machine file's `[io]`, the daemon's
/// `input` command). Inputs not listed read 0.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct Inputs {
    /// The inputs.
    pub list: Vec<SimInput>,
}

/// How a wait ends.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Resolved {
    /// Time at rest, s.
    pub seconds: f64,
    /// The result (#5399 in LinuxCNC): the input's level or value, -1 on timeout.
    pub value: f64,
}

impl Inputs {
    /// The value of `input` at `t_s`.
    pub fn value_at(&self, input: Input, t_s: f64) -> f64 {
        self.find(input).map_or(0.0, |s| s.value_at(t_s))
    }

    /// From `t_s` on, `input` has `value` (later changes are dropped).
    pub fn set(&mut self, input: Input, value: f64, t_s: f64) {
        let i = match self.list.iter().position(|s| s.input == input) {
            Some(i) => i,
            None => {
                self.list.push(SimInput {
                    input,
                    value: 0.0,
                    changes: Vec::new(),
                });
                self.list.len() - 1
            }
        };
        let s = &mut self.list[i];
        s.changes.retain(|c| c.0 < t_s);
        s.changes.push((t_s, value));
    }

    /// How a wait that starts at `t_s` ends.
    pub fn resolve(&self, wait: &Wait, t_s: f64) -> Resolved {
        let level = |t| f64::from(u8::from(self.value_at(wait.input, t) != 0.0));
        let edge = |high| self.find(wait.input).and_then(|s| s.edge_after(t_s, high));
        let met = match wait.mode {
            WaitMode::Immediate => {
                return Resolved {
                    seconds: 0.0,
                    value: match wait.input {
                        Input::Digital(_) => level(t_s),
                        Input::Analog(_) => self.value_at(wait.input, t_s),
                    },
                };
            }
            WaitMode::Rise => edge(true),
            WaitMode::Fall => edge(false),
            WaitMode::High if level(t_s) == 1.0 => Some(t_s),
            WaitMode::Low if level(t_s) == 0.0 => Some(t_s),
            WaitMode::High => edge(true),
            WaitMode::Low => edge(false),
        };
        match met.filter(|&at| at - t_s <= wait.timeout_s) {
            Some(at) => Resolved {
                seconds: at - t_s,
                value: level(at),
            },
            None => Resolved {
                seconds: wait.timeout_s,
                value: -1.0,
            },
        }
    }

    fn find(&self, input: Input) -> Option<&SimInput> {
        self.list.iter().find(|s| s.input == input)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn rising(at: f64) -> Inputs {
        Inputs {
            list: alloc::vec![SimInput {
                input: Input::Digital(0),
                value: 0.0,
                changes: alloc::vec![(at, 1.0)],
            }],
        }
    }

    fn wait(mode: WaitMode, timeout_s: f64) -> Wait {
        Wait {
            input: Input::Digital(0),
            mode,
            timeout_s,
            line: 1,
        }
    }

    #[test]
    fn a_wait_ends_at_the_edge_or_times_out() {
        let inputs = rising(0.5);
        let r = inputs.resolve(&wait(WaitMode::Rise, 2.0), 0.2);
        assert_eq!((r.seconds, r.value), (0.5 - 0.2, 1.0));
        let r = inputs.resolve(&wait(WaitMode::Rise, 0.1), 0.2);
        assert_eq!((r.seconds, r.value), (0.1, -1.0));
        // High already: no wait. Rise after the edge: none comes.
        let r = inputs.resolve(&wait(WaitMode::High, 1.0), 0.7);
        assert_eq!((r.seconds, r.value), (0.0, 1.0));
        let r = inputs.resolve(&wait(WaitMode::Rise, 1.0), 0.7);
        assert_eq!((r.seconds, r.value), (1.0, -1.0));
        let r = inputs.resolve(&wait(WaitMode::Low, 1.0), 0.7);
        assert_eq!((r.seconds, r.value), (1.0, -1.0));
        let r = inputs.resolve(&wait(WaitMode::Immediate, 0.0), 0.4);
        assert_eq!((r.seconds, r.value), (0.0, 0.0));
    }

    #[test]
    fn setting_an_input_replaces_its_later_changes() {
        let mut inputs = rising(0.5);
        inputs.set(Input::Digital(0), 0.0, 0.3);
        assert_eq!(inputs.value_at(Input::Digital(0), 0.6), 0.0);
        inputs.set(Input::Analog(2), 4.5, 1.0);
        assert_eq!(inputs.value_at(Input::Analog(2), 0.9), 0.0);
        assert_eq!(inputs.value_at(Input::Analog(2), 1.0), 4.5);
    }
}
