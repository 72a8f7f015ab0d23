//! What a plot shows: a sampled trace, taken from a planned program or read from a trace CSV
//! (`t,x,y,z[,a,b,c],v,line[,ex,ey,ez[,ea,eb,ec]]`), and what the plan adds to it.

use crate::simulate::Planned;
use contour_gcode::command::Feed;
use contour_plan::offline::{sample, sample_count};
use std::collections::HashMap;
use std::fs::File;
use std::io::{BufRead, BufReader};
use std::path::Path;

/// Axis names in trace column order.
pub const AXIS_NAMES: [&str; 6] = ["x", "y", "z", "a", "b", "c"];

/// A sampled trace.
pub struct Trace {
    /// Axes in the trace: 3 (X Y Z) or 6 (with A B C).
    pub axes: usize,
    /// Sample times, s.
    pub t_s: Vec<f64>,
    /// Positions X Y Z A B C, mm (degrees for A B C); unused axes 0.
    pub position: Vec<[f64; 6]>,
    /// Commanded path speed, mm/s.
    pub speed_mm_s: Vec<f64>,
    /// Source line of the block being executed.
    pub line: Vec<u32>,
    /// Following error per sample, mm (degrees for A B C), when the trace carries it
    /// (`contour axis-sim --trace`).
    pub following_error: Option<Vec<[f64; 6]>>,
}

/// What the plan knows beyond the trace (empty for a recorded trace).
#[derive(Default)]
pub struct PlanInfo {
    /// Move blocks of the program.
    pub blocks: Option<usize>,
    /// Length of the programmed path, mm.
    pub programmed_length_mm: Option<f64>,
    /// The programmed path as a polyline in X Y Z, mm (corners unblended; with cutter
    /// compensation the offset path, which the planner gets).
    pub programmed: Vec<[f64; 3]>,
    /// The contour as programmed behind cutter-compensated moves, polylines in X Y Z, mm.
    pub contour: Vec<Vec<[f64; 3]>>,
    /// Programmed feed at each sample of the trace, mm/s (NaN on rapids and inverse time).
    pub feed_mm_s: Vec<f64>,
    /// Whether each sample of the trace is on a rapid (G0) move.
    pub rapid: Vec<bool>,
    /// Times where the lookahead window limited the feed, s.
    pub window_limited_s: Vec<f64>,
}

/// Chords per programmed segment at most when drawing the programmed path.
const MAX_CHORDS: usize = 64;

impl Trace {
    /// Samples a planned program at its period, as `contour simulate --trace` does.
    pub fn from_planned(p: &Planned) -> Trace {
        let steps = sample_count(p.plan.duration_s, p.period_s);
        let mut bar = crate::progress::Bar::new(steps, "sampling", crate::progress::Unit::Samples);
        let mut trace = Trace {
            axes: if p.rotary { 6 } else { 3 },
            t_s: Vec::with_capacity(steps as usize),
            position: Vec::with_capacity(steps as usize),
            speed_mm_s: Vec::with_capacity(steps as usize),
            line: Vec::with_capacity(steps as usize),
            following_error: None,
        };
        let mut cursor = 0;
        for k in 0..steps {
            let Some(sp) = sample(&p.plan.pieces, k, p.period_s, &mut cursor) else {
                break;
            };
            bar.inc(1);
            trace.t_s.push(k as f64 * p.period_s);
            trace.position.push(sp.position);
            trace.speed_mm_s.push(sp.speed_mm_s);
            trace.line.push(sp.line);
        }
        trace
    }

    /// Reads a trace CSV; the error names the file and the line.
    pub fn from_csv(path: &Path) -> Result<Trace, String> {
        let name = path.display();
        let file = File::open(path).map_err(|e| format!("{name}: {e}"))?;
        let mut lines = BufReader::new(file).lines();
        let header = match lines.next() {
            Some(h) => h.map_err(|e| format!("{name}: {e}"))?,
            None => return Err(format!("{name}: empty trace")),
        };
        let columns = Columns::of(&header).map_err(|e| format!("{name}:1: {e}"))?;
        let mut trace = Trace {
            axes: columns.axes,
            t_s: Vec::new(),
            position: Vec::new(),
            speed_mm_s: Vec::new(),
            line: Vec::new(),
            following_error: columns.error.as_ref().map(|_| Vec::new()),
        };
        for (i, row) in lines.enumerate() {
            let row = row.map_err(|e| format!("{name}: {e}"))?;
            if row.is_empty() {
                continue;
            }
            columns
                .push(&row, &mut trace)
                .map_err(|e| format!("{name}:{}: {e}", i + 2))?;
        }
        if trace.t_s.len() < 2 {
            return Err(format!("{name}: a trace needs at least two samples"));
        }
        Ok(trace)
    }

    /// Duration, s.
    pub fn duration_s(&self) -> f64 {
        self.t_s.last().copied().unwrap_or(0.0) - self.t_s.first().copied().unwrap_or(0.0)
    }

    /// Length travelled in X Y Z, mm.
    pub fn length_mm(&self) -> f64 {
        self.position
            .windows(2)
            .map(|w| {
                (0..3)
                    .map(|i| (w[1][i] - w[0][i]).powi(2))
                    .sum::<f64>()
                    .sqrt()
            })
            .sum()
    }
}

/// Where the columns of a trace CSV are.
struct Columns {
    t: usize,
    axes: usize,
    position: [usize; 6],
    v: usize,
    line: usize,
    /// Following-error columns `ex ey ez [ea eb ec]`.
    error: Option<[usize; 6]>,
    width: usize,
}

impl Columns {
    /// Finds the columns by name in the header.
    fn of(header: &str) -> Result<Columns, String> {
        let names: Vec<&str> = header.trim().split(',').map(str::trim).collect();
        let find = |n: &str| names.iter().position(|c| *c == n);
        let need = |n: &str| find(n).ok_or_else(|| format!("trace header has no '{n}' column"));
        let axes = if find("a").is_some() { 6 } else { 3 };
        let mut position = [0; 6];
        for (i, n) in AXIS_NAMES.iter().enumerate().take(axes) {
            position[i] = need(n)?;
        }
        let error = match find("ex") {
            Some(_) => {
                let mut e = [0; 6];
                for (i, n) in AXIS_NAMES.iter().enumerate().take(axes) {
                    e[i] = need(&format!("e{n}"))?;
                }
                Some(e)
            }
            None => None,
        };
        Ok(Columns {
            t: need("t")?,
            axes,
            position,
            v: need("v")?,
            line: need("line")?,
            error,
            width: names.len(),
        })
    }

    /// Parses one row into `trace`.
    fn push(&self, row: &str, trace: &mut Trace) -> Result<(), String> {
        let cells: Vec<&str> = row.split(',').collect();
        if cells.len() != self.width {
            return Err(format!(
                "{} columns where the header has {}",
                cells.len(),
                self.width
            ));
        }
        let num = |c: usize| {
            cells[c]
                .trim()
                .parse::<f64>()
                .map_err(|_| format!("'{}' is not a number", cells[c]))
        };
        let mut position = [0.0; 6];
        for (p, &c) in position.iter_mut().zip(&self.position).take(self.axes) {
            *p = num(c)?;
        }
        let line = cells[self.line]
            .trim()
            .parse::<u32>()
            .map_err(|_| format!("'{}' is not a line number", cells[self.line]))?;
        if let (Some(cols), Some(errors)) = (&self.error, trace.following_error.as_mut()) {
            let mut e = [0.0; 6];
            for (e, &c) in e.iter_mut().zip(cols).take(self.axes) {
                *e = num(c)?;
            }
            errors.push(e);
        }
        trace.t_s.push(num(self.t)?);
        trace.position.push(position);
        trace.speed_mm_s.push(num(self.v)?);
        trace.line.push(line);
        Ok(())
    }
}

impl PlanInfo {
    /// What the plan `p` adds to its sampled `trace`.
    pub fn of(p: &Planned, trace: &Trace) -> PlanInfo {
        let feed_of_line: HashMap<u32, Feed> = p
            .programmed
            .segments
            .iter()
            .map(|s| (s.line, s.feed))
            .collect();
        let feed = |l: &u32| feed_of_line.get(l).copied();
        let feed_mm_s = trace
            .line
            .iter()
            .map(|l| match feed(l) {
                Some(Feed::Velocity(f)) => f,
                _ => f64::NAN,
            })
            .collect();
        let rapid = trace
            .line
            .iter()
            .map(|l| matches!(feed(l), Some(Feed::Rapid)))
            .collect();
        let mut programmed = Vec::new();
        for seg in &p.programmed.segments {
            let len = seg.curve.length();
            let chords = match seg.curve.geometry() {
                contour_geom::Geometry::Line(_) => 1,
                _ => MAX_CHORDS,
            };
            for k in 0..=chords {
                let q = seg.curve.point_at_s(len * k as f64 / chords as f64);
                programmed.push([q[0], q[1], q[2]]);
            }
        }
        // The first sample of each window-limited line.
        let mut first_sample: HashMap<u32, f64> = HashMap::new();
        for (l, t) in trace.line.iter().zip(&trace.t_s) {
            first_sample.entry(*l).or_insert(*t);
        }
        let window_limited_s = p
            .plan
            .stats
            .window_limited_lines
            .iter()
            .filter_map(|l| first_sample.get(l).copied())
            .collect();
        PlanInfo {
            blocks: Some(p.moves),
            programmed_length_mm: Some(p.programmed.length()),
            programmed,
            contour: p.contour.stretches.clone(),
            feed_mm_s,
            rapid,
            window_limited_s,
        }
    }
}
