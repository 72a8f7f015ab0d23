//! Streaming line reader: lines of any `BufRead` with their numbers and byte offsets, in
//! constant memory. Lines longer than the limit are cut at the limit and flagged, and the
//! rest of such a line is skipped without being stored.

use std::io::{self, BufRead};
use std::vec::Vec;

/// Longest line kept, in bytes (LinuxCNC allows 255; CAM output stays far below this).
pub const MAX_LINE: usize = 64 * 1024;

/// One line of input.
#[derive(Debug)]
pub struct Line<'a> {
    /// The bytes, without `\n` (a trailing `\r` is kept; the parser treats it as a blank).
    pub text: &'a [u8],
    /// 1-based line number.
    pub number: u32,
    /// Byte offset of the line's start in the input.
    pub start: u64,
    /// Full length of the line in bytes when it exceeded [`MAX_LINE`].
    pub too_long: Option<u64>,
}

/// Reads lines from a `BufRead`, reusing one buffer.
#[derive(Debug)]
pub struct LineReader<R> {
    input: R,
    buf: Vec<u8>,
    number: u32,
    offset: u64,
    limit: usize,
    /// Bytes of the input buffer that the last line occupies; consumed on the next call, so
    /// that a line lying wholly in the input's buffer is handed out without a copy.
    pending: usize,
}

impl<R: BufRead> LineReader<R> {
    /// A reader with the default line limit.
    pub fn new(input: R) -> Self {
        Self::with_limit(input, MAX_LINE)
    }

    /// A reader that keeps at most `limit` bytes of a line.
    pub fn with_limit(input: R, limit: usize) -> Self {
        LineReader {
            input,
            buf: Vec::with_capacity(256),
            number: 0,
            offset: 0,
            limit,
            pending: 0,
        }
    }

    /// The next line, or `None` at the end of the input.
    pub fn next_line(&mut self) -> io::Result<Option<Line<'_>>> {
        self.input.consume(self.pending);
        self.pending = 0;
        let start = self.offset;
        // Fast path: the whole line is in the input's buffer.
        let chunk = loop {
            match self.input.fill_buf() {
                Ok(c) => break c,
                Err(e) if e.kind() == io::ErrorKind::Interrupted => continue,
                Err(e) => return Err(e),
            }
        };
        if chunk.is_empty() {
            return Ok(None);
        }
        if let Some(i) = memchr::memchr(b'\n', chunk).filter(|&i| i <= self.limit) {
            self.pending = i + 1;
            self.offset += (i + 1) as u64;
            self.number = self.number.saturating_add(1);
            // Re-borrow: `fill_buf` returns the same unconsumed bytes again.
            let chunk = self.input.fill_buf()?;
            return Ok(Some(Line {
                text: &chunk[..i],
                number: self.number,
                start,
                too_long: None,
            }));
        }
        self.buf.clear();
        let mut total: u64 = 0;
        let mut seen_any = false;
        loop {
            let chunk = match self.input.fill_buf() {
                Ok(c) => c,
                Err(e) if e.kind() == io::ErrorKind::Interrupted => continue,
                Err(e) => return Err(e),
            };
            if chunk.is_empty() {
                break;
            }
            seen_any = true;
            let (used, done) = match memchr::memchr(b'\n', chunk) {
                Some(i) => (i + 1, true),
                None => (chunk.len(), false),
            };
            let content = if done {
                &chunk[..used - 1]
            } else {
                &chunk[..used]
            };
            let room = self.limit.saturating_sub(self.buf.len());
            self.buf
                .extend_from_slice(&content[..content.len().min(room)]);
            total += content.len() as u64;
            self.input.consume(used);
            self.offset += used as u64;
            if done {
                break;
            }
        }
        if !seen_any {
            return Ok(None);
        }
        self.number = self.number.saturating_add(1);
        Ok(Some(Line {
            text: &self.buf,
            number: self.number,
            start,
            too_long: (total > self.limit as u64).then_some(total),
        }))
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::vec;

    #[test]
    fn lines_numbers_and_offsets() {
        let mut r = LineReader::new(&b"G1 X1\r\n\nG0 X2"[..]);
        let l = r.next_line().unwrap().unwrap();
        assert_eq!((l.text, l.number, l.start), (&b"G1 X1\r"[..], 1, 0));
        let l = r.next_line().unwrap().unwrap();
        assert_eq!((l.text, l.number, l.start), (&b""[..], 2, 7));
        let l = r.next_line().unwrap().unwrap();
        assert_eq!((l.text, l.number, l.start), (&b"G0 X2"[..], 3, 8));
        assert!(r.next_line().unwrap().is_none());
    }

    #[test]
    fn long_lines_are_cut_not_stored() {
        let mut data = vec![b'X'; 10_000_000];
        data.extend_from_slice(b"\nG1\n");
        let mut r = LineReader::with_limit(std::io::BufReader::new(&data[..]), 100);
        let l = r.next_line().unwrap().unwrap();
        assert_eq!(l.text.len(), 100);
        assert_eq!(l.too_long, Some(10_000_000));
        let l = r.next_line().unwrap().unwrap();
        assert_eq!((l.text, l.number, l.start), (&b"G1"[..], 2, 10_000_001));
    }
}
