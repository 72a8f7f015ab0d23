//! Source lines kept for replay: the bodies of defined subroutines (append-only) and the
//! window of main-program lines that a loop, a forward search or a restart may come back to.

use alloc::vec::Vec;

/// Which file a line comes from: 0 is the program, `n` the `n`-th subroutine file loaded.
pub type FileId = u16;

/// The program's own file.
pub const MAIN_FILE: FileId = 0;

/// A kept line: where it was in its file and where its text is in the arena.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct StoredLine {
    /// 1-based line number in its file.
    pub number: u32,
    /// Byte offset of the line's first byte in its file.
    pub start: u64,
    /// The file.
    pub file: FileId,
    from: u32,
    to: u32,
}

/// An arena of lines: their text back to back and one record per line.
#[derive(Debug, Default)]
pub struct Lines {
    text: Vec<u8>,
    lines: Vec<StoredLine>,
}

impl Lines {
    /// Appends a line and returns its index.
    pub fn push(&mut self, number: u32, start: u64, file: FileId, text: &[u8]) -> u32 {
        let from = self.text.len() as u32;
        self.text.extend_from_slice(text);
        self.lines.push(StoredLine {
            number,
            start,
            file,
            from,
            to: self.text.len() as u32,
        });
        (self.lines.len() - 1) as u32
    }

    /// The line at `index` and its text.
    pub fn get(&self, index: usize) -> Option<(StoredLine, &[u8])> {
        let l = *self.lines.get(index)?;
        Some((l, &self.text[l.from as usize..l.to as usize]))
    }

    /// Number of lines.
    pub fn len(&self) -> usize {
        self.lines.len()
    }

    /// Memory the lines take, bytes (text and records).
    pub fn bytes(&self) -> usize {
        self.text.len() + self.lines.len() * core::mem::size_of::<StoredLine>()
    }

    /// Drops the lines from `len` on (an abandoned definition).
    pub fn truncate(&mut self, len: usize) {
        if let Some(l) = self.lines.get(len) {
            self.text.truncate(l.from as usize);
            self.lines.truncate(len);
        }
    }

    /// Drops every line, keeping the capacity.
    pub fn clear(&mut self) {
        self.text.clear();
        self.lines.clear();
    }
}

/// The main program's kept lines: a contiguous run of its main-stream lines (lines outside
/// subroutine definitions) numbered by sequence from `base`.
#[derive(Debug, Default)]
pub struct Window {
    /// Sequence number of the first kept line.
    pub base: u64,
    /// The lines; `lines[i]` has sequence number `base + i`.
    pub lines: Lines,
}

impl Window {
    /// The kept line with sequence number `seq`.
    pub fn get(&self, seq: u64) -> Option<(StoredLine, &[u8])> {
        let i = usize::try_from(seq.checked_sub(self.base)?).ok()?;
        self.lines.get(i)
    }

    /// True when the line with sequence number `seq` is kept.
    pub fn holds(&self, seq: u64) -> bool {
        seq >= self.base && seq - self.base < self.lines.len() as u64
    }

    /// Forgets every line; the next one kept gets sequence number `next`.
    pub fn reset(&mut self, next: u64) {
        self.lines.clear();
        self.base = next;
    }
}
