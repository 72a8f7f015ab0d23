//! Motion-synchronised I/O (LinuxCNC M62-M68) and user M codes (M100-M199): their words,
//! their errors, and the events they give. Only the LinuxCNC dialect knows these codes.

use super::*;
use crate::command::{Input, WaitMode};

/// Highest input or output number, P or E.
const MAX_CHANNEL: u32 = 65_535;

impl Interpreter {
    /// M62-M68 (at most one: they share a modal group), after T and before M6 as LinuxCNC
    /// executes them.
    pub(super) fn io_codes(&mut self, ctx: &Ctx<'_>, w: &mut Words) -> BlockResult {
        let Some(&(m, at)) = w.m.iter().find(|(m, _)| (62..=68).contains(m)) else {
            return Ok(());
        };
        let event = match m {
            62..=65 => Event::DigitalOut {
                channel: channel(ctx, w, m, at, b'P', "output")?,
                on: m == 62 || m == 64,
                sync: m <= 63,
            },
            66 => m66(ctx, w, at)?,
            _ => {
                let channel = channel(ctx, w, m, at, b'E', "output")?;
                let value = w.take(b'Q').ok_or_else(|| {
                    ctx.err(
                        Code::MissingWord,
                        at,
                        format!("M{m} needs a Q word: the output value"),
                    )
                })?;
                Event::AnalogOut {
                    channel,
                    value,
                    sync: m == 67,
                }
            }
        };
        self.event(ctx, event);
        Ok(())
    }

    /// M100-M199: an event with the block's P and Q words.
    pub(super) fn user_codes(&mut self, ctx: &Ctx<'_>, w: &mut Words) {
        if let Some(&(code, _)) = w.m.iter().find(|(m, _)| (100..=199).contains(m)) {
            let (p, q) = (w.take(b'P'), w.take(b'Q'));
            self.event(ctx, Event::UserM { code, p, q });
        }
    }
}

/// The input or output number in `letter`, required.
fn channel(
    ctx: &Ctx<'_>,
    w: &mut Words,
    m: u16,
    at: At,
    letter: u8,
    what: &str,
) -> Result<u32, Diagnostic> {
    let l = letter as char;
    let v = w.take(letter).ok_or_else(|| {
        ctx.err(
            Code::MissingWord,
            at,
            format!("M{m} needs a{} {l} word: the {what} number", an(l)),
        )
    })?;
    let word = w.at(Address::Letter(letter)).unwrap_or(at);
    whole_number(v).filter(|&n| n <= MAX_CHANNEL).ok_or_else(|| {
        ctx.err(
            Code::MissingWord,
            word,
            format!("the {l} word ({what} number) of M{m} must be an integer from 0 to {MAX_CHANNEL}"),
        )
    })
}

/// "an E", "a P".
fn an(letter: char) -> &'static str {
    if letter == 'E' { "n" } else { "" }
}

/// `M66 P<n>|E<n> [L<mode>] [Q<timeout s>]`.
fn m66(ctx: &Ctx<'_>, w: &mut Words, at: At) -> Result<Event, Diagnostic> {
    let input = match (w.has(b'P'), w.has(b'E')) {
        (true, true) => {
            return Err(ctx.err(
                Code::MissingWord,
                w.at(Address::Letter(b'E')).unwrap_or(at),
                "M66 takes a P word (digital input) or an E word (analog input), not both",
            ));
        }
        (false, false) => {
            return Err(ctx.err(
                Code::MissingWord,
                at,
                "M66 needs a P word (digital input) or an E word (analog input)",
            ));
        }
        (true, false) => Input::Digital(channel(ctx, w, 66, at, b'P', "input")?),
        (false, true) => Input::Analog(channel(ctx, w, 66, at, b'E', "input")?),
    };
    let l_at = w.at(Address::Letter(b'L')).unwrap_or(at);
    let mode = match w.take(b'L').map(whole_number) {
        None | Some(Some(0)) => WaitMode::Immediate,
        Some(Some(1)) => WaitMode::Rise,
        Some(Some(2)) => WaitMode::Fall,
        Some(Some(3)) => WaitMode::High,
        Some(Some(4)) => WaitMode::Low,
        Some(_) => {
            return Err(ctx.err(
                Code::MissingWord,
                l_at,
                "the L word of M66 must be 0 (immediate), 1 (rise), 2 (fall), 3 (high) or 4 (low)",
            ));
        }
    };
    if matches!(input, Input::Analog(_)) && mode != WaitMode::Immediate {
        return Err(ctx.err(
            Code::MissingWord,
            l_at,
            "M66 on an analog input (E) reads it at once: only L0 is allowed",
        ));
    }
    let q_at = w.at(Address::Letter(b'Q')).unwrap_or(at);
    let timeout_s = match w.take(b'Q') {
        Some(q) if q < 0.0 => {
            return Err(ctx.err(
                Code::MissingWord,
                q_at,
                "the Q word (timeout, s) of M66 must not be negative",
            ));
        }
        _ if mode == WaitMode::Immediate => 0.0,
        Some(q) if q > 0.0 => q,
        Some(_) => {
            return Err(ctx.err(
                Code::MissingWord,
                q_at,
                "M66 with L1-L4 needs a positive Q word: the timeout, s",
            ));
        }
        None => {
            return Err(ctx.err(
                Code::MissingWord,
                at,
                "M66 with L1-L4 needs a Q word: the timeout, s",
            ));
        }
    };
    Ok(Event::WaitInput {
        input,
        mode,
        timeout_s,
    })
}

#[cfg(test)]
#[path = "sync_io_tests.rs"]
mod tests;
