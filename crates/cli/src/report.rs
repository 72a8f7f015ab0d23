//! Printing diagnostics the way compilers do: location, code, message, source line, caret.

use contour_gcode::Diagnostic;
use std::fs::File;
use std::io::{BufRead, BufReader, Seek, SeekFrom};
use std::path::Path;

/// Longest piece of a source line shown under a diagnostic.
const SHOWN_BYTES: usize = 160;

/// Reads the source line of a diagnostic back from the file (diagnostics are rare, so the
/// program itself never has to be kept in memory).
fn source_line(path: &Path, d: &Diagnostic) -> Option<String> {
    let line_start = d
        .span
        .start
        .checked_sub(u64::from(d.span.col.saturating_sub(1)))?;
    let mut f = BufReader::new(File::open(path).ok()?);
    f.seek(SeekFrom::Start(line_start)).ok()?;
    let mut buf = Vec::new();
    let mut limited = (&mut f).take(SHOWN_BYTES as u64 + (d.span.col as u64));
    limited.read_until(b'\n', &mut buf).ok()?;
    while buf.last().is_some_and(|b| *b == b'\n' || *b == b'\r') {
        buf.pop();
    }
    Some(
        buf.iter()
            .map(|&b| {
                if b.is_ascii_graphic() || b == b' ' {
                    b as char
                } else {
                    '?'
                }
            })
            .collect(),
    )
}

/// Formats `PATH:LINE:COL: error[CODE]: message`, the line and a caret under the column.
pub fn render(path: &Path, d: &Diagnostic) -> String {
    let mut out = crate::style::severity_label(&format!("{}:{}", path.display(), d), d.severity);
    if d.span.start == 0 && d.span.line > 1 {
        return out;
    }
    if let Some(text) = source_line(path, d) {
        let col = (d.span.col as usize).saturating_sub(1);
        let shown: String = text.chars().take(SHOWN_BYTES.max(col + 1)).collect();
        let pad: String = shown
            .chars()
            .take(col)
            .map(|c| if c == '\t' { '\t' } else { ' ' })
            .collect();
        out.push_str(&format!(
            "\n    {shown}\n    {pad}{}",
            crate::style::caret()
        ));
    }
    out
}

use std::io::Read as _;
