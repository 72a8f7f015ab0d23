//! The program text of a smooth case: the dialect's header and end, units, axis words
//! rounded to the program's grid, and the feed.

use crate::cam::CamDialect;
use crate::words::{Plane, coordinate_decimals, mm_per_unit, num};
use std::fmt::Write as _;

/// The program being written.
pub(super) struct Program {
    /// The dialect.
    pub(super) dialect: CamDialect,
    /// Inch units (G20; Siemens G700, inch for geometry and feed).
    pub(super) inch: bool,
    /// Code lines after the header.
    lines: Vec<String>,
}

impl Program {
    /// An empty program in `dialect`, in inch when `inch`.
    pub(super) fn new(dialect: CamDialect, inch: bool) -> Program {
        Program {
            dialect,
            inch,
            lines: Vec::new(),
        }
    }

    /// Decimals of a coordinate in the program's units.
    pub(super) fn decimals(&self) -> usize {
        coordinate_decimals(self.inch)
    }

    /// Millimetres per program unit.
    pub(super) fn unit_mm(&self) -> f64 {
        mm_per_unit(self.inch)
    }

    /// The grid step of coordinates, mm.
    pub(super) fn grid_mm(&self) -> f64 {
        self.unit_mm() * 10f64.powi(-(self.decimals() as i32))
    }

    /// A length given in grid steps, as written.
    pub(super) fn steps_word(&self, steps: i64) -> String {
        num(
            steps as f64 * 10f64.powi(-(self.decimals() as i32)),
            self.decimals(),
        )
    }

    /// Absolute X, Y, Z words of a point and the point the interpreter reads, mm.
    pub(super) fn point_words(&self, p_mm: [f64; 3]) -> (String, [f64; 3]) {
        let unit = self.unit_mm();
        let scale = 10f64.powi(self.decimals() as i32);
        let mut words = String::new();
        let mut at = [0.0; 3];
        for (i, letter) in ["X", "Y", "Z"].iter().enumerate() {
            let value = (p_mm[i] / unit * scale).round() / scale;
            let _ = write!(words, " {letter}{}", num(value, self.decimals()));
            at[i] = value * unit;
        }
        (words.trim_start().to_owned(), at)
    }

    /// Appends a code line.
    pub(super) fn line(&mut self, text: &str) {
        self.lines.push(text.to_owned());
    }

    /// Appends the feed `F` (program units per minute) of `mm_s` on its own line.
    pub(super) fn feed(&mut self, mm_s: f64) {
        let f = num((mm_s * 60.0 / self.unit_mm()).max(0.01), 2);
        self.line(&format!("F{f}"));
    }

    /// The finished text: the dialect's start, `comment`, the modes (units, absolute, `plane`,
    /// feed per minute, path control without rounding, SOFT on Siemens), the lines, the end.
    pub(super) fn finish(self, name: &str, comment: &str, plane: Plane) -> String {
        let mut out = String::new();
        let plane = plane.code();
        match self.dialect {
            CamDialect::LinuxCnc => {
                let units = if self.inch { "G20" } else { "G21" };
                let _ = writeln!(out, "({})", comment.replace(['(', ')'], ""));
                let _ = writeln!(out, "{units} G90 {plane} G94 G40 G49 G61");
            }
            CamDialect::Fanuc => {
                let units = if self.inch { "G20" } else { "G21" };
                let _ = writeln!(out, "%\nO2000\n({})", comment.replace(['(', ')'], ""));
                let _ = writeln!(out, "{units} G90 {plane} G94 G40 G49 G80 G64");
            }
            CamDialect::Siemens => {
                let units = if self.inch { "G700" } else { "G710" };
                let _ = writeln!(out, "%_N_{}_MPF\n;$PATH=/_N_MPF_DIR\n; {comment}", name);
                let _ = writeln!(out, "{units} G90 {plane} G94 G64 SOFT DYNNORM");
            }
        }
        for l in &self.lines {
            out.push_str(l);
            out.push('\n');
        }
        match self.dialect {
            CamDialect::LinuxCnc => out.push_str("M2\n"),
            CamDialect::Fanuc => out.push_str("M30\n%\n"),
            CamDialect::Siemens => out.push_str("M30\n"),
        }
        out
    }
}
