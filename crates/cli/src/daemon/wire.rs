//! Reading a connection: request lines with a length limit, and a program body as a
//! `BufRead` that ends at its `END` line, in constant memory.
//!
//! [`Wire`] owns one buffer of [`MAX_LINE_BYTES`] + 1 bytes. A request line longer than the
//! limit is skipped to its newline without being stored and reported as [`Line::TooLong`].
//! A [`Body`] hands the program's bytes to the G-code reader one complete line at a time,
//! with the leading `.` of stuffed lines removed; a line longer than the buffer is handed
//! on in pieces (the G-code reader cuts it and reports it). When the connection ends before
//! the `END` line, the incomplete last line is dropped and the body reports
//! [`BodyEnd::Disconnected`]: only complete lines ever reach the interpreter.

use super::protocol::{END, MAX_LINE_BYTES};
use std::cell::Cell;
use std::io::{self, BufRead, Read};
use std::rc::Rc;

/// One request line.
#[derive(Debug, Clone, PartialEq)]
pub enum Line {
    /// The text, without the newline and a trailing `\r`.
    Text(String),
    /// A line over [`MAX_LINE_BYTES`], of this many bytes; it was skipped.
    TooLong(u64),
    /// A line that is not UTF-8.
    NotUtf8,
}

/// How a program body ended.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum BodyEnd {
    /// Still being read.
    Open,
    /// Its `END` line arrived.
    Ended,
    /// The connection ended (or failed) before `END`.
    Disconnected,
}

/// The reading side of a connection.
#[derive(Debug)]
pub struct Wire<R> {
    inner: R,
    buf: Vec<u8>,
    start: usize,
    end: usize,
    eof: bool,
    /// How the current body ended, shared with whoever watches it while a reader owns the
    /// body.
    body: Rc<Cell<BodyEnd>>,
    /// The body's reading position is at the start of a line.
    at_line_start: bool,
    /// Body bytes handed out by the last `fill_buf` and not consumed yet.
    handed: usize,
    /// Whether those bytes end with the line's newline.
    handed_newline: bool,
}

fn find_newline(bytes: &[u8]) -> Option<usize> {
    bytes.iter().position(|&b| b == b'\n')
}

impl<R: Read> Wire<R> {
    /// Reads from `inner`.
    pub fn new(inner: R) -> Wire<R> {
        Wire {
            inner,
            buf: vec![0; MAX_LINE_BYTES + 1],
            start: 0,
            end: 0,
            eof: false,
            body: Rc::new(Cell::new(BodyEnd::Open)),
            at_line_start: true,
            handed: 0,
            handed_newline: false,
        }
    }

    fn pending(&self) -> &[u8] {
        &self.buf[self.start..self.end]
    }

    /// Moves the pending bytes to the front and reads more; false at the end of the input
    /// (or when the buffer is full).
    fn fill(&mut self) -> io::Result<bool> {
        if self.eof {
            return Ok(false);
        }
        if self.start > 0 {
            self.buf.copy_within(self.start..self.end, 0);
            self.end -= self.start;
            self.start = 0;
        }
        if self.end == self.buf.len() {
            return Ok(false);
        }
        loop {
            match self.inner.read(&mut self.buf[self.end..]) {
                Ok(0) => {
                    self.eof = true;
                    return Ok(false);
                }
                Ok(n) => {
                    self.end += n;
                    return Ok(true);
                }
                Err(e) if e.kind() == io::ErrorKind::Interrupted => {}
                Err(e) => return Err(e),
            }
        }
    }

    /// The next request line; `None` at the end of the input.
    pub fn read_line(&mut self) -> io::Result<Option<Line>> {
        let mut scanned = 0;
        loop {
            if let Some(i) = find_newline(&self.pending()[scanned..]) {
                let i = scanned + i;
                let line = text(&self.pending()[..i]);
                self.start += i + 1;
                return Ok(Some(line));
            }
            scanned = self.pending().len();
            if scanned == self.buf.len() {
                return self.skip_line().map(Some);
            }
            if !self.fill()? {
                if self.pending().is_empty() {
                    return Ok(None);
                }
                let line = text(self.pending());
                self.start = self.end;
                return Ok(Some(line));
            }
        }
    }

    /// Skips the rest of a line that filled the buffer.
    fn skip_line(&mut self) -> io::Result<Line> {
        let mut total = 0u64;
        loop {
            if let Some(i) = find_newline(self.pending()) {
                total += i as u64;
                self.start += i + 1;
                return Ok(Line::TooLong(total));
            }
            total += self.pending().len() as u64;
            self.start = self.end;
            if !self.fill()? {
                return Ok(Line::TooLong(total));
            }
        }
    }

    /// The first bytes of a program body, for dialect detection: up to a full buffer, less
    /// when the `END` line or the end of the input comes first. Nothing is consumed.
    pub fn peek_body(&mut self) -> io::Result<&[u8]> {
        loop {
            if end_line_at(self.pending()).is_some() || !self.fill()? {
                break;
            }
        }
        let p = self.pending();
        Ok(&p[..end_line_at(p).unwrap_or(p.len())])
    }

    /// The program body that starts here.
    pub fn body(&mut self) -> Body<'_, R> {
        self.body.set(BodyEnd::Open);
        (self.at_line_start, self.handed) = (true, 0);
        Body { wire: self }
    }

    /// How the last body ended.
    pub fn body_end(&self) -> BodyEnd {
        self.body.get()
    }

    /// A handle on [`Wire::body_end`] that stays readable while a reader owns the body.
    pub fn body_end_handle(&self) -> Rc<Cell<BodyEnd>> {
        self.body.clone()
    }

    /// Reads and drops the rest of the current body (after a program error or an abort).
    pub fn drain_body(&mut self) -> io::Result<()> {
        if self.body.get() != BodyEnd::Open {
            return Ok(());
        }
        let mut body = Body { wire: self };
        loop {
            let n = body.fill_buf()?.len();
            if n == 0 {
                return Ok(());
            }
            body.consume(n);
        }
    }
}

/// Offset of the first `END` line in `bytes`, when one starts there.
fn end_line_at(bytes: &[u8]) -> Option<usize> {
    let is_end = |rest: &[u8]| rest.starts_with(b"END\n") || rest.starts_with(b"END\r\n");
    if is_end(bytes) {
        return Some(0);
    }
    bytes
        .iter()
        .enumerate()
        .filter(|&(_, &b)| b == b'\n')
        .map(|(i, _)| i + 1)
        .find(|&i| is_end(&bytes[i..]))
}

fn text(bytes: &[u8]) -> Line {
    let bytes = bytes.strip_suffix(b"\r").unwrap_or(bytes);
    match std::str::from_utf8(bytes) {
        Ok(s) => Line::Text(s.to_owned()),
        Err(_) => Line::NotUtf8,
    }
}

/// A program body: the lines up to `END`, as a `BufRead` (see the module docs). Its
/// reading position lives in the [`Wire`], so that a body dropped half-way (after a program
/// error) is drained from exactly where it stopped.
#[derive(Debug)]
pub struct Body<'a, R> {
    wire: &'a mut Wire<R>,
}

impl<R: Read> Body<'_, R> {
    /// At the start of a line: recognises `END` and removes a stuffed `.`.
    fn line_start(&mut self) -> io::Result<()> {
        let w = &mut *self.wire;
        loop {
            let p = w.pending();
            let maybe_end = b"END\r".starts_with(&p[..p.len().min(4)]);
            if p.len() >= 5 || find_newline(p).is_some() || (!p.is_empty() && !maybe_end) {
                break;
            }
            if !w.fill()? {
                break;
            }
        }
        let p = w.pending();
        if p.is_empty() {
            w.body.set(BodyEnd::Disconnected);
        } else if let Some(n) = [b"END\n".as_slice(), b"END\r\n"]
            .iter()
            .find(|e| p.starts_with(e))
            .map(|e| e.len())
        {
            w.start += n;
            w.body.set(BodyEnd::Ended);
        } else if w.eof && p == END.as_bytes() {
            w.start = w.end;
            w.body.set(BodyEnd::Ended);
        } else if p[0] == b'.' {
            w.start += 1;
        }
        w.at_line_start = false;
        Ok(())
    }
}

impl<R: Read> BufRead for Body<'_, R> {
    fn fill_buf(&mut self) -> io::Result<&[u8]> {
        if self.wire.body.get() != BodyEnd::Open {
            return Ok(&[]);
        }
        if self.wire.handed == 0 {
            if self.wire.at_line_start {
                if let Err(e) = self.line_start() {
                    self.wire.body.set(BodyEnd::Disconnected);
                    return Err(e);
                }
                if self.wire.body.get() != BodyEnd::Open {
                    return Ok(&[]);
                }
            }
            loop {
                let p = self.wire.pending();
                if let Some(i) = find_newline(p) {
                    (self.wire.handed, self.wire.handed_newline) = (i + 1, true);
                    break;
                }
                if p.len() == self.wire.buf.len() {
                    (self.wire.handed, self.wire.handed_newline) = (p.len(), false);
                    break;
                }
                match self.wire.fill() {
                    Ok(true) => {}
                    Ok(false) => {
                        // The connection ended inside a line: drop the incomplete line.
                        self.wire.start = self.wire.end;
                        self.wire.body.set(BodyEnd::Disconnected);
                        return Ok(&[]);
                    }
                    Err(e) => {
                        self.wire.body.set(BodyEnd::Disconnected);
                        return Err(e);
                    }
                }
            }
        }
        let w = &*self.wire;
        Ok(&w.buf[w.start..w.start + w.handed])
    }

    fn consume(&mut self, amt: usize) {
        let w = &mut *self.wire;
        let amt = amt.min(w.handed);
        w.start += amt;
        w.handed -= amt;
        if w.handed == 0 && w.handed_newline {
            w.at_line_start = true;
        }
    }
}

impl<R: Read> Read for Body<'_, R> {
    fn read(&mut self, out: &mut [u8]) -> io::Result<usize> {
        let avail = self.fill_buf()?;
        let n = avail.len().min(out.len());
        out[..n].copy_from_slice(&avail[..n]);
        self.consume(n);
        Ok(n)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn body_of(input: &[u8]) -> (Vec<u8>, BodyEnd, Option<Line>) {
        let mut wire = Wire::new(input);
        let mut got = Vec::new();
        wire.body().read_to_end(&mut got).unwrap();
        let end = wire.body_end();
        let next = wire.read_line().unwrap();
        (got, end, next)
    }

    #[test]
    fn a_body_ends_at_its_end_line_and_unstuffs_dots() {
        let (got, end, next) = body_of(b"G1 X1\n..5\r\n.END\nENDX\nEND\r\nSTATUS\n");
        assert_eq!(got, b"G1 X1\n.5\r\nEND\nENDX\n");
        assert_eq!(end, BodyEnd::Ended);
        assert_eq!(next, Some(Line::Text("STATUS".into())));
    }

    #[test]
    fn a_cut_connection_drops_the_incomplete_line() {
        let (got, end, next) = body_of(b"G1 X1\nG1 X2\nG1 X1");
        assert_eq!(got, b"G1 X1\nG1 X2\n");
        assert_eq!(end, BodyEnd::Disconnected);
        assert_eq!(next, None);
        assert_eq!(body_of(b"").1, BodyEnd::Disconnected);
        assert_eq!(body_of(b"EN").1, BodyEnd::Disconnected);
        assert_eq!(body_of(b"END").1, BodyEnd::Ended);
    }

    #[test]
    fn long_lines_are_skipped_or_handed_on() {
        let mut input = b"HOLD\n".to_vec();
        input.extend(std::iter::repeat_n(b'x', 3 * MAX_LINE_BYTES));
        input.extend(b"\nSTATUS\r\nX\xff\n");
        let mut wire = Wire::new(input.as_slice());
        assert_eq!(wire.read_line().unwrap(), Some(Line::Text("HOLD".into())));
        assert_eq!(
            wire.read_line().unwrap(),
            Some(Line::TooLong(3 * MAX_LINE_BYTES as u64))
        );
        assert_eq!(wire.read_line().unwrap(), Some(Line::Text("STATUS".into())));
        assert_eq!(wire.read_line().unwrap(), Some(Line::NotUtf8));
        assert_eq!(wire.read_line().unwrap(), None);

        let mut program = vec![b'G'; 2 * MAX_LINE_BYTES];
        program.extend(b"\nG1 X1\nEND\n");
        let (got, end, _) = body_of(&program);
        assert_eq!(got.len(), 2 * MAX_LINE_BYTES + 7);
        assert_eq!(end, BodyEnd::Ended);
    }

    #[test]
    fn the_head_stops_at_the_end_line() {
        let mut wire = Wire::new(b"G1 X1\nEND\nSTATUS\n".as_slice());
        assert_eq!(wire.peek_body().unwrap(), b"G1 X1\n");
        let mut got = Vec::new();
        wire.body().read_to_end(&mut got).unwrap();
        assert_eq!(got, b"G1 X1\n");
    }
}
