//! Reading a trace CSV back: the header names the layout, every row is checked against it,
//! and an error names the line (1 is the header).

use super::{TraceLayout, TraceRow};
use std::fmt;
use std::io::{BufRead, Lines};

/// What is wrong with a trace, and on which line (1 is the header).
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct TraceError {
    /// The line, counted from 1 (the header).
    pub line: usize,
    /// What is wrong there.
    pub message: String,
}

impl fmt::Display for TraceError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "line {}: {}", self.line, self.message)
    }
}

impl std::error::Error for TraceError {}

/// A trace read whole.
#[derive(Debug, Clone, PartialEq)]
pub struct Trace {
    /// Its columns.
    pub layout: TraceLayout,
    /// Its rows, one per cycle.
    pub rows: Vec<TraceRow>,
}

/// Reads a whole trace (see [`TraceReader`]).
pub fn read_trace(input: impl BufRead) -> Result<Trace, TraceError> {
    let reader = TraceReader::new(input)?;
    let layout = reader.layout();
    let rows = reader.collect::<Result<_, _>>()?;
    Ok(Trace { layout, rows })
}

/// The rows of a trace one at a time, after its header. Empty lines are skipped.
pub struct TraceReader<R> {
    lines: Lines<R>,
    layout: TraceLayout,
    /// The line last read, counted from 1.
    line: usize,
}

impl<R: BufRead> TraceReader<R> {
    /// Reads the header; an error when it is missing or names no layout.
    pub fn new(input: R) -> Result<TraceReader<R>, TraceError> {
        let mut lines = input.lines();
        let at_header = |message: String| TraceError { line: 1, message };
        let header = match lines.next() {
            Some(h) => h.map_err(|e| at_header(e.to_string()))?,
            None => return Err(at_header("empty trace".into())),
        };
        let layout = TraceLayout::of_header(&header).ok_or_else(|| {
            at_header(format!(
                "'{}' is not a trace header (t,x,y,z[,a,b,c],v,line[,ex,ey,ez[,ea,eb,ec]])",
                header.trim()
            ))
        })?;
        Ok(TraceReader {
            lines,
            layout,
            line: 1,
        })
    }

    /// The columns the header names.
    pub fn layout(&self) -> TraceLayout {
        self.layout
    }
}

impl<R: BufRead> Iterator for TraceReader<R> {
    type Item = Result<TraceRow, TraceError>;

    fn next(&mut self) -> Option<Self::Item> {
        loop {
            let text = self.lines.next()?;
            self.line += 1;
            let error = |message: String| TraceError {
                line: self.line,
                message,
            };
            let text = match text {
                Ok(t) => t,
                Err(e) => return Some(Err(error(e.to_string()))),
            };
            if text.trim().is_empty() {
                continue;
            }
            return Some(parse_row(&text, self.layout).map_err(error));
        }
    }
}

/// One row in `layout`.
fn parse_row(text: &str, layout: TraceLayout) -> Result<TraceRow, String> {
    let cells: Vec<&str> = text.split(',').map(str::trim).collect();
    if cells.len() != layout.columns() {
        return Err(format!(
            "{} columns where the header has {}",
            cells.len(),
            layout.columns()
        ));
    }
    let number = |cell: &str| {
        cell.parse::<f64>()
            .map_err(|_| format!("'{cell}' is not a number"))
    };
    let axes = layout.axes();
    let mut position = [0.0; 6];
    for (p, cell) in position.iter_mut().zip(&cells[1..=axes]) {
        *p = number(cell)?;
    }
    let line_cell = cells[axes + 2];
    let line = line_cell
        .parse::<u32>()
        .map_err(|_| format!("'{line_cell}' is not a line number"))?;
    let mut following_error = [0.0; 6];
    for (e, cell) in following_error.iter_mut().zip(&cells[axes + 3..]) {
        *e = number(cell)?;
    }
    Ok(TraceRow {
        t_s: number(cells[0])?,
        position,
        speed_mm_s: number(cells[axes + 1])?,
        line,
        following_error,
    })
}
