//! CAM-style G-code programs, seeded and byte-deterministic, in a rounded or an exact twin.
//!
//! Each [`Family`] is a typical CAM finishing toolpath (raster over a freeform surface, 2D
//! contour, 3D space curve, lobes with corners, constant-step sampling). The geometry depends
//! only on the family, the seed, the sampling settings and the size
//! ([`CamSpec::blocks_hint`]); the output settings (units, dialect, rounding) only change how
//! the same points are written. So a program whose coordinates are rounded as CAM posts round
//! them (3 decimals in mm, 4 in inch) has an *exact twin* (9 decimals in mm, 10 in inch) with
//! the same blocks, and [`cam_points_mm`] gives the unrounded points of both.
//!
//! ```
//! use contour_samples::cam::{CamSpec, Family, cam_points_mm, cam_program};
//!
//! let mut spec = CamSpec::new(Family::Contour, 7);
//! spec.blocks_hint = 300;
//! let rounded = cam_program(&spec);
//! let exact = cam_program(&spec.twin());
//! assert!(rounded.contains("G64 P0.01"));
//! assert_eq!(rounded.lines().count(), exact.lines().count());
//! // The plunge target and the 300 path blocks.
//! assert_eq!(cam_points_mm(&spec).len(), 301);
//! ```
//!
//! Determinism: the points come from `f64` arithmetic and the standard library's `sin`,
//! `cos`, `exp` and `powf`; the same build on the same platform always writes the same bytes.

mod families;
mod path;
#[cfg(test)]
mod tests;
mod truth;

pub use truth::CurvePoint;

use std::fmt::Write as _;
use std::io::{self, Write};

/// Default number of path blocks of a generated program ([`CamSpec::blocks_hint`]).
pub const DEFAULT_CAM_BLOCKS: usize = 6000;
/// Height of the safe rapid plane above Z0 or, when the path rises above Z0, above its top
/// rounded up to whole mm, mm.
const SAFE_CLEARANCE_MM: f64 = 5.0;
/// Spindle speed of the header, rpm.
const SPINDLE_RPM: u32 = 18_000;
/// The plunge runs at this share of the feed.
const PLUNGE_SHARE: f64 = 1.0 / 3.0;

/// A kind of CAM toolpath.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum Family {
    /// Zig-zag finishing raster along X over a freeform surface (2-3 seeded bumps and a swell),
    /// passes 0.2-1 mm apart in Y joined by step-over moves that follow the surface; whole
    /// passes, so the program has at least [`CamSpec::blocks_hint`] path blocks.
    Raster,
    /// An open 2D contour at constant Z: laps of a wobbled superellipse (18-32 mm) that breathes
    /// in size from lap to lap, radius of curvature at least 3 mm.
    Contour,
    /// A smooth 3D space curve: a helix of varying radius (10-22 mm, ±15-35 %) and pitch,
    /// descending and rising again over some 10 turns.
    Curve3d,
    /// Smooth lobes (bulged or straight, 5-16 mm long) joined at corners that turn 35-115°.
    Cornered,
    /// `y = 4·sin(0.05·x) + 0.3·sin(0.2·x)`, `z = −0.5·(1 − cos(0.05·x))` with seeded ±20 %
    /// amplitudes and frequencies and seeded phases, sampled every [`CamSpec::step_mm`] in X.
    ConstantStep,
}

impl Family {
    /// Every family, in declaration order.
    pub const ALL: [Family; 5] = [
        Family::Raster,
        Family::Contour,
        Family::Curve3d,
        Family::Cornered,
        Family::ConstantStep,
    ];

    /// The command-line name: `raster`, `contour`, `curve3d`, `cornered`, `constant-step`.
    pub fn name(self) -> &'static str {
        match self {
            Family::Raster => "raster",
            Family::Contour => "contour",
            Family::Curve3d => "curve3d",
            Family::Cornered => "cornered",
            Family::ConstantStep => "constant-step",
        }
    }

    /// Parses a [`Family::name`] (case-insensitive; `_` may stand for `-`).
    pub fn from_name(name: &str) -> Option<Family> {
        let name = name.to_ascii_lowercase().replace('_', "-");
        Family::ALL.into_iter().find(|f| f.name() == name)
    }

    /// A one-line description for the program header.
    fn describe(self) -> &'static str {
        match self {
            Family::Raster => "zig-zag finishing raster over a freeform surface",
            Family::Contour => "2D contour of varying curvature at constant Z",
            Family::Curve3d => "3D helix of varying radius and pitch",
            Family::Cornered => "smooth lobes joined at corners of 35-115 degrees",
            Family::ConstantStep => "smooth curve sampled at a constant step in X",
        }
    }
}

/// The controller dialect of the program; decides the header, the smoothing selection and
/// the comment syntax.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum CamDialect {
    /// LinuxCNC: `( )` comments, `G21`/`G20`, `G64 P<tolerance>` in the header, ends `M30`.
    LinuxCnc,
    /// Fanuc: `%` and `O1000` on the first lines, `( )` comments, `G21`/`G20`, `G05.1 Q1`
    /// (AI contour control) after the safe moves and `G05.1 Q0` after the path (no tolerance
    /// word: the machine's tolerance applies), ends `M30` and `%`.
    Fanuc,
    /// Siemens SINUMERIK: `%_N_..._MPF` header, `;` comments, `G710`/`G700` (metric/inch for
    /// lengths and feed), `CYCLE832(<tolerance>,_FINISH,1)` in the header (COMPCAD and the
    /// tolerance) and `CYCLE832()` after the path, ends `M30`.
    Siemens,
}

impl CamDialect {
    /// Every dialect.
    pub const ALL: [CamDialect; 3] = [CamDialect::LinuxCnc, CamDialect::Fanuc, CamDialect::Siemens];

    /// The command-line name: `linuxcnc`, `fanuc`, `siemens`.
    pub fn name(self) -> &'static str {
        match self {
            CamDialect::LinuxCnc => "linuxcnc",
            CamDialect::Fanuc => "fanuc",
            CamDialect::Siemens => "siemens",
        }
    }

    /// Parses a [`CamDialect::name`] (case-insensitive).
    pub fn from_name(name: &str) -> Option<CamDialect> {
        let name = name.to_ascii_lowercase();
        CamDialect::ALL.into_iter().find(|d| d.name() == name)
    }

    /// The usual file extension, without the dot: `ngc`, `nc`, `mpf`.
    pub fn extension(self) -> &'static str {
        match self {
            CamDialect::LinuxCnc => "ngc",
            CamDialect::Fanuc => "nc",
            CamDialect::Siemens => "mpf",
        }
    }

    /// The comment `text` in this dialect's syntax.
    fn comment(self, text: &str) -> String {
        match self {
            CamDialect::Siemens => format!("; {text}"),
            CamDialect::LinuxCnc | CamDialect::Fanuc => format!("({text})"),
        }
    }
}

/// What to generate: the geometry (family, seed, sampling, size) and how to write it (units,
/// rounding, dialect, tolerance, feed).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct CamSpec {
    /// The toolpath family.
    pub family: Family,
    /// Seed of the family's geometry (surface, curve, lobes).
    pub seed: u64,
    /// Write inch (`G20`, Siemens `G700`): coordinates in inch, F in inch/min.
    pub inch: bool,
    /// Round coordinates as CAM posts do ([`CamSpec::decimals`]); `false` writes the exact twin.
    pub rounded: bool,
    /// The dialect of the header and the smoothing selection.
    pub dialect: CamDialect,
    /// Largest distance between the chord of a path block and the curve, mm (CAM: 0.001-0.01).
    /// Not used by [`Family::ConstantStep`].
    pub chord_tolerance_mm: f64,
    /// Longest path block, mm (flat or straight stretches get blocks this long).
    pub max_segment_mm: f64,
    /// Step in X of [`Family::ConstantStep`], mm.
    pub step_mm: f64,
    /// Blend (contour) tolerance written in the header (LinuxCNC `G64 P`, Siemens
    /// `CYCLE832`; Fanuc has none, the machine's applies), mm.
    pub blend_tolerance_mm: f64,
    /// Cutting feed, mm/min (written in inch/min in inch programs); the plunge runs at a third.
    pub feed_mm_per_min: f64,
    /// Number of path blocks after the plunge: exact for the open-ended families, rounded up
    /// to whole passes for [`Family::Raster`]. About 300 keeps tests fast.
    pub blocks_hint: usize,
}

impl CamSpec {
    /// The defaults: mm, rounded, LinuxCNC, 0.002 mm chord tolerance, 2 mm longest block,
    /// 0.05 mm constant step, 0.01 mm blend tolerance, F3000, [`DEFAULT_CAM_BLOCKS`] blocks.
    pub fn new(family: Family, seed: u64) -> CamSpec {
        CamSpec {
            family,
            seed,
            inch: false,
            rounded: true,
            dialect: CamDialect::LinuxCnc,
            chord_tolerance_mm: 0.002,
            max_segment_mm: 2.0,
            step_mm: 0.05,
            blend_tolerance_mm: 0.01,
            feed_mm_per_min: 3000.0,
            blocks_hint: DEFAULT_CAM_BLOCKS,
        }
    }

    /// The same spec with [`CamSpec::rounded`] flipped: the exact twin of a rounded program
    /// and the other way round.
    pub fn twin(&self) -> CamSpec {
        CamSpec {
            rounded: !self.rounded,
            ..*self
        }
    }

    /// Decimals of the coordinates: 3 (mm) or 4 (inch) when rounded, 9 or 10 for the exact twin.
    pub fn decimals(&self) -> usize {
        match (self.rounded, self.inch) {
            (true, false) => 3,
            (true, true) => 4,
            (false, false) => 9,
            (false, true) => 10,
        }
    }

    /// Millimetres per program unit: 1 or 25.4.
    pub fn mm_per_unit(&self) -> f64 {
        crate::words::mm_per_unit(self.inch)
    }

    /// Checks the numbers: tolerances, lengths and feed finite and in range, at least one block.
    pub fn validate(&self) -> Result<(), String> {
        let check = |name: &str, v: f64, lo: f64, hi: f64| {
            if v.is_finite() && (lo..=hi).contains(&v) {
                Ok(())
            } else {
                Err(format!("{name} must be within {lo}..={hi}, got {v}"))
            }
        };
        check("chord_tolerance_mm", self.chord_tolerance_mm, 1e-5, 0.5)?;
        check("max_segment_mm", self.max_segment_mm, 0.05, 100.0)?;
        check("step_mm", self.step_mm, 0.005, 10.0)?;
        check("blend_tolerance_mm", self.blend_tolerance_mm, 0.0, 10.0)?;
        check("feed_mm_per_min", self.feed_mm_per_min, 1.0, 1e6)?;
        if !(1..=10_000_000).contains(&self.blocks_hint) {
            return Err(format!(
                "blocks_hint must be within 1..=10000000, got {}",
                self.blocks_hint
            ));
        }
        Ok(())
    }
}

/// What [`write_cam`] wrote.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct CamSummary {
    /// Lines (blocks, comments included) written.
    pub lines: usize,
    /// `G1` blocks: the plunge and the path blocks ([`cam_points_mm`] has one point for each).
    pub feed_blocks: usize,
    /// Bytes written.
    pub bytes: u64,
    /// Length of the exact path from the plunge target on, mm.
    pub path_length_mm: f64,
    /// Shortest path block (exact geometry), mm.
    pub min_segment_mm: f64,
    /// Longest path block (exact geometry), mm.
    pub max_segment_mm: f64,
}

/// Writes the program of `spec` to `out` (pass a buffered writer for files).
///
/// Layout: header comments, units/`G90 G17 G94`, the dialect's smoothing selection, `S M3`,
/// a rapid to the safe height and over the start, the plunge `G1 Z F`, the path as `G1`
/// blocks with only the words whose written value changed (F on the first one), the
/// deselection, a rapid retract, `M5`, `M30`. An invalid spec gives
/// [`io::ErrorKind::InvalidInput`].
pub fn write_cam(spec: &CamSpec, out: &mut impl Write) -> io::Result<CamSummary> {
    spec.validate()
        .map_err(|e| io::Error::new(io::ErrorKind::InvalidInput, e))?;
    let path = families::build(spec);
    let points: Vec<[f64; 3]> = path.points.iter().map(|p| p.p).collect();
    write_program(spec, &points, out)
}

/// The program of `spec` as a string.
///
/// # Panics
/// When `spec` is invalid ([`CamSpec::validate`]).
pub fn cam_program(spec: &CamSpec) -> String {
    let mut out = Vec::new();
    if let Err(e) = write_cam(spec, &mut out) {
        panic!("cam_program: {e}");
    }
    String::from_utf8(out).expect("the generator writes ASCII")
}

/// The exact (unrounded) feed-path points in machine mm, in program order: the plunge target,
/// then the end point of every path block. The same for the rounded program and its twin,
/// for mm and inch and for every dialect.
///
/// # Panics
/// When `spec` is invalid ([`CamSpec::validate`]).
pub fn cam_points_mm(spec: &CamSpec) -> Vec<[f64; 3]> {
    if let Err(e) = spec.validate() {
        panic!("cam_points_mm: {e}");
    }
    families::build(spec).points.iter().map(|p| p.p).collect()
}

/// The true (unsampled) curve of the feed path of `spec` in machine mm, with its curvature:
/// the plunge target, then `per_block` points along each path block's stretch of the curve,
/// ending on the block's end point ([`cam_points_mm`]). What the rounded program and its twin
/// were sampled from.
///
/// # Panics
/// When `spec` is invalid ([`CamSpec::validate`]).
pub fn cam_curve_mm(spec: &CamSpec, per_block: usize) -> Vec<CurvePoint> {
    if let Err(e) = spec.validate() {
        panic!("cam_curve_mm: {e}");
    }
    truth::sample(&families::build(spec), per_block)
}

/// Writes `v` with `decimals` decimals; never `-0.000`.
fn fmt_fixed(buf: &mut String, v: f64, decimals: usize) {
    let start = buf.len();
    let _ = write!(buf, "{v:.decimals$}");
    if buf[start..].starts_with('-') && buf[start + 1..].bytes().all(|b| b == b'0' || b == b'.') {
        buf.remove(start);
    }
}

/// `v` with at most `decimals` decimals, trailing zeros (and a trailing point) dropped.
fn fmt_trimmed(v: f64, decimals: usize) -> String {
    let mut s = String::new();
    fmt_fixed(&mut s, v, decimals);
    if s.contains('.') {
        let kept = s.trim_end_matches('0').trim_end_matches('.').len();
        s.truncate(kept);
    }
    s
}

/// Counts lines and bytes on the way to the writer.
struct Lines<'a, W: Write> {
    out: &'a mut W,
    lines: usize,
    bytes: u64,
}

impl<W: Write> Lines<'_, W> {
    fn line(&mut self, text: &str) -> io::Result<()> {
        self.out.write_all(text.as_bytes())?;
        self.out.write_all(b"\n")?;
        self.lines += 1;
        self.bytes += text.len() as u64 + 1;
        Ok(())
    }
}

/// Writes the program for `points` (plunge target first, mm).
fn write_program(
    spec: &CamSpec,
    points: &[[f64; 3]],
    out: &mut impl Write,
) -> io::Result<CamSummary> {
    let d = spec.decimals();
    let unit = spec.mm_per_unit();
    let (len_decimals, feed_decimals) = if spec.inch { (6, 2) } else { (4, 1) };
    let units = if spec.inch { "inch" } else { "mm" };
    let dialect = spec.dialect;
    let mut w = Lines {
        out,
        lines: 0,
        bytes: 0,
    };

    let segments = points.windows(2).map(|s| path::dist(s[0], s[1]));
    let (mut length_mm, mut min_mm, mut max_mm) = (0.0, f64::INFINITY, 0.0f64);
    for len in segments {
        length_mm += len;
        min_mm = min_mm.min(len);
        max_mm = max_mm.max(len);
    }
    let top_mm = points
        .iter()
        .map(|p| p[2])
        .fold(f64::NEG_INFINITY, f64::max);
    let safe = (top_mm.ceil().max(0.0) + SAFE_CLEARANCE_MM) / unit;
    let tolerance = fmt_trimmed(spec.blend_tolerance_mm / unit, len_decimals);
    let feed = fmt_trimmed(spec.feed_mm_per_min / unit, feed_decimals);
    let plunge = fmt_trimmed(spec.feed_mm_per_min * PLUNGE_SHARE / unit, feed_decimals);
    let coord = |v_mm: f64| {
        let mut s = String::new();
        fmt_fixed(&mut s, v_mm / unit, d);
        s
    };

    match dialect {
        CamDialect::Fanuc => {
            w.line("%")?;
            w.line(&format!(
                "O1000 (CONTOUR-SAMPLES CAM {})",
                spec.family.name().to_ascii_uppercase()
            ))?;
        }
        CamDialect::Siemens => {
            w.line(&format!(
                "%_N_CAM_{}_MPF",
                spec.family.name().to_ascii_uppercase().replace('-', "_")
            ))?;
            w.line(";$PATH=/_N_MPF_DIR")?;
        }
        CamDialect::LinuxCnc => {}
    }
    let kind = if spec.rounded {
        "rounded"
    } else {
        "exact twin"
    };
    let header = [
        format!(
            "contour-samples cam: {}, seed {}",
            spec.family.describe(),
            spec.seed
        ),
        format!(
            "{kind}: coordinates with {d} decimals in {units}; {} path blocks, {length_mm:.1} mm",
            points.len().saturating_sub(1)
        ),
        format!(
            "chord tolerance {} mm, blocks {}-{} mm long, blend tolerance {} mm",
            spec.chord_tolerance_mm,
            fmt_trimmed(min_mm.min(max_mm), 3),
            fmt_trimmed(max_mm, 3),
            spec.blend_tolerance_mm
        ),
        format!(
            "generated by: contour-samples cam OUT --family {} --seed {}{}{} --dialect {} --chord {} --tolerance {} --max-segment {} --step {} --feed {} --blocks {}",
            spec.family.name(),
            spec.seed,
            if spec.rounded { "" } else { " --exact" },
            if spec.inch { " --inch" } else { "" },
            dialect.name(),
            spec.chord_tolerance_mm,
            spec.blend_tolerance_mm,
            spec.max_segment_mm,
            spec.step_mm,
            spec.feed_mm_per_min,
            spec.blocks_hint
        ),
    ];
    for text in &header {
        w.line(&dialect.comment(text))?;
    }
    let units_word = match (dialect, spec.inch) {
        (CamDialect::Siemens, false) => "G710",
        (CamDialect::Siemens, true) => "G700",
        (_, false) => "G21",
        (_, true) => "G20",
    };
    w.line(&format!("{units_word} G90 G17 G94"))?;
    match dialect {
        CamDialect::LinuxCnc => w.line(&format!("G64 P{tolerance}"))?,
        CamDialect::Siemens => w.line(&format!("CYCLE832({tolerance},_FINISH,1)"))?,
        CamDialect::Fanuc => w.line(&dialect.comment("blend tolerance: the machine setting"))?,
    }
    w.line(&format!("S{SPINDLE_RPM} M3"))?;

    let start = points[0];
    let mut safe_word = String::new();
    fmt_fixed(&mut safe_word, safe, d);
    let mut last = [coord(start[0]), coord(start[1]), coord(start[2])];
    w.line(&format!("G0 Z{safe_word}"))?;
    w.line(&format!("G0 X{} Y{}", last[0], last[1]))?;
    if dialect == CamDialect::Fanuc {
        w.line("G05.1 Q1")?;
    }
    w.line(&format!("G1 Z{} F{plunge}", last[2]))?;
    let mut block = String::new();
    for (i, p) in points.iter().enumerate().skip(1) {
        let words = [coord(p[0]), coord(p[1]), coord(p[2])];
        let changed: [bool; 3] = std::array::from_fn(|k| words[k] != last[k]);
        let any = changed.iter().any(|&c| c);
        block.clear();
        block.push_str("G1");
        for (k, word) in words.iter().enumerate() {
            if changed[k] || !any {
                block.push(' ');
                block.push(['X', 'Y', 'Z'][k]);
                block.push_str(word);
            }
        }
        if i == 1 {
            block.push_str(" F");
            block.push_str(&feed);
        }
        w.line(&block)?;
        last = words;
    }
    match dialect {
        CamDialect::Fanuc => w.line("G05.1 Q0")?,
        CamDialect::Siemens => w.line("CYCLE832()")?,
        CamDialect::LinuxCnc => {}
    }
    w.line(&format!("G0 Z{safe_word}"))?;
    w.line("M5")?;
    w.line("M30")?;
    if dialect == CamDialect::Fanuc {
        w.line("%")?;
    }
    w.out.flush()?;
    Ok(CamSummary {
        lines: w.lines,
        feed_blocks: points.len(),
        bytes: w.bytes,
        path_length_mm: length_mm,
        min_segment_mm: if min_mm.is_finite() { min_mm } else { 0.0 },
        max_segment_mm: max_mm,
    })
}
