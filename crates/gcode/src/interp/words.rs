//! The words of one block after evaluation, with use tracking for the unused-word rule.

use super::codes::GCode;
use crate::block::{Address, Coord, NamedAddress};
use alloc::string::String;

/// One evaluated letter or named address.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Slot {
    /// Value.
    pub value: f64,
    /// Absolute or incremental for this word only (Siemens `AC()`/`IC()`).
    pub coord: Coord,
    /// 0-based byte offset in the line.
    pub offset: u32,
    /// Length in bytes.
    pub len: u32,
}

/// Where a word sits, for diagnostics.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct At {
    /// 0-based byte offset.
    pub offset: u32,
    /// Length in bytes.
    pub len: u32,
}

const NAMED: [NamedAddress; 9] = [
    NamedAddress::Sd,
    NamedAddress::Pl,
    NamedAddress::Pw,
    NamedAddress::Adis,
    NamedAddress::AdisPos,
    NamedAddress::Ctol,
    NamedAddress::Otol,
    NamedAddress::Atol,
    NamedAddress::Cr,
];

fn named_index(n: NamedAddress) -> usize {
    NAMED.iter().position(|&x| x == n).unwrap_or(0)
}

/// The words that place a move's end: the axes and the polar words.
const AXIS_WORDS: &[u8; 8] = b"XYZABC@^";

/// Letters A-Z, then LinuxCNC's polar words `@` (radius) and `^` (angle).
const LETTERS: usize = 28;

fn letter_index(l: u8) -> usize {
    match l {
        b'@' => 26,
        b'^' => 27,
        _ => usize::from(l - b'A'),
    }
}

fn letter_at(index: usize) -> u8 {
    match index {
        26 => b'@',
        27 => b'^',
        _ => b'A' + index as u8,
    }
}

/// The evaluated words of a block; reused between blocks.
#[derive(Debug, Clone, Default)]
pub struct Words {
    /// G codes with their places.
    pub g: alloc::vec::Vec<(GCode, At)>,
    /// M codes with their places.
    pub m: alloc::vec::Vec<(u16, At)>,
    letters: [Option<Slot>; LETTERS],
    named: [Option<Slot>; 9],
    present: u64,
    used: u64,
}

impl Words {
    /// Empties the set for the next block.
    pub fn clear(&mut self) {
        self.g.clear();
        self.m.clear();
        self.letters = [None; LETTERS];
        self.named = [None; 9];
        self.present = 0;
        self.used = 0;
    }

    fn bit(addr: Address) -> u64 {
        match addr {
            Address::Letter(l) => 1 << letter_index(l),
            Address::Named(n) => 1 << (LETTERS + named_index(n)),
        }
    }

    /// Stores a value; returns the earlier slot when the address was already given.
    pub fn insert(&mut self, addr: Address, slot: Slot) -> Option<Slot> {
        self.present |= Self::bit(addr);
        let place = match addr {
            Address::Letter(l) => &mut self.letters[letter_index(l)],
            Address::Named(n) => &mut self.named[named_index(n)],
        };
        place.replace(slot)
    }

    /// The slot of an address without marking it used.
    pub fn peek(&self, addr: Address) -> Option<Slot> {
        match addr {
            Address::Letter(l) => self.letters[letter_index(l)],
            Address::Named(n) => self.named[named_index(n)],
        }
    }

    /// Whether the letter's value is absolute (Siemens `AC()`/`IC()`, else `modal`).
    pub fn absolute(&self, letter: u8, modal: bool) -> bool {
        match self.letters[usize::from(letter - b'A')].map(|s| s.coord) {
            Some(Coord::Absolute) => true,
            Some(Coord::Incremental) => false,
            _ => modal,
        }
    }

    /// True when the letter was given.
    pub fn has(&self, letter: u8) -> bool {
        self.letters[letter_index(letter)].is_some()
    }

    /// The value of a letter, marking it used.
    pub fn take(&mut self, letter: u8) -> Option<f64> {
        self.take_addr(Address::Letter(letter))
    }

    /// The value of any address, marking it used.
    pub fn take_addr(&mut self, addr: Address) -> Option<f64> {
        let v = self.peek(addr)?;
        self.used |= Self::bit(addr);
        Some(v.value)
    }

    /// The value of a named address, marking it used.
    pub fn take_named(&mut self, n: NamedAddress) -> Option<f64> {
        self.take_addr(Address::Named(n))
    }

    /// Multiplies the value of a letter, if given (G7: X words are diameters).
    pub fn scale_value(&mut self, letter: u8, factor: f64) {
        if let Some(slot) = &mut self.letters[letter_index(letter)] {
            slot.value *= factor;
        }
    }

    /// Place of an address, if given.
    pub fn at(&self, addr: Address) -> Option<At> {
        self.peek(addr).map(|s| At {
            offset: s.offset,
            len: s.len,
        })
    }

    /// Given but never used addresses.
    pub fn unused(&self) -> impl Iterator<Item = (Address, Slot)> + '_ {
        let mut left = self.present & !self.used;
        core::iter::from_fn(move || {
            if left == 0 {
                return None;
            }
            let bit = left.trailing_zeros() as usize;
            left &= left - 1;
            let addr = if bit < LETTERS {
                Address::Letter(letter_at(bit))
            } else {
                Address::Named(NAMED[bit - LETTERS])
            };
            self.peek(addr).map(|s| (addr, s))
        })
    }

    /// True when any axis word X Y Z A B C or polar word `@` `^` is present.
    pub fn has_axes(&self) -> bool {
        AXIS_WORDS.iter().any(|&l| self.has(l))
    }

    /// True when a polar word `@` or `^` is present.
    pub fn has_polar(&self) -> bool {
        self.has(b'@') || self.has(b'^')
    }

    /// True when an axis word is present that no code has used yet.
    pub fn has_unused_axes(&self) -> bool {
        AXIS_WORDS
            .iter()
            .any(|&l| self.has(l) && self.used & Self::bit(Address::Letter(l)) == 0)
    }

    /// True when the G code is on the line.
    pub fn has_g(&self, g: GCode) -> bool {
        self.g.iter().any(|&(x, _)| x == g)
    }

    /// True when the M code is on the line.
    pub fn has_m(&self, m: u16) -> bool {
        self.m.iter().any(|&(x, _)| x == m)
    }
}

/// A value that must be a non-negative integer (T, H), within LinuxCNC's 1e-4.
pub(crate) fn whole_number(v: f64) -> Option<u32> {
    let r = libm::round(v);
    ((v - r).abs() <= 1e-4 && (0.0..=u32::MAX as f64).contains(&r)).then_some(r as u32)
}

/// `MSG,text` comments (case-insensitive, blanks allowed before the comma).
pub(crate) fn message_of(comment: &str) -> Option<String> {
    let t = comment.trim_start();
    let head: String = t.chars().take(3).collect();
    if head.eq_ignore_ascii_case("msg") {
        let rest = t[3..].trim_start();
        if let Some(text) = rest.strip_prefix(',') {
            return Some(String::from(text.trim()));
        }
    }
    None
}
