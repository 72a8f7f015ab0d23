//! What a plot shows: a sampled trace, taken from a planned program or read from a trace CSV
//! (`t,x,y,z[,a,b,c],v,line[,ex,ey,ez[,ea,eb,ec]]`), and what the plan adds to it.

use crate::planned::Planned;
use contour_gcode::command::Feed;
use contour_kernel::trace::{TraceError, TraceReader};
use std::collections::HashMap;
use std::fs::File;
use std::io::BufReader;
use std::path::Path;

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
        let steps = p.steps() as usize;
        let mut bar =
            crate::progress::Bar::new(p.steps(), "sampling", crate::progress::Unit::Samples);
        let mut trace = Trace {
            axes: if p.rotary { 6 } else { 3 },
            t_s: Vec::with_capacity(steps),
            position: Vec::with_capacity(steps),
            speed_mm_s: Vec::with_capacity(steps),
            line: Vec::with_capacity(steps),
            following_error: None,
        };
        for s in p.samples() {
            bar.inc(1);
            trace.t_s.push(s.t_s);
            trace.position.push(s.sample.position);
            trace.speed_mm_s.push(s.sample.speed_mm_s);
            trace.line.push(s.sample.line);
        }
        trace
    }

    /// Reads a trace CSV (`contour_kernel::trace`); the error names the file and the line.
    pub fn from_csv(path: &Path) -> Result<Trace, String> {
        let name = path.display();
        let file = File::open(path).map_err(|e| format!("{name}: {e}"))?;
        let read = TraceReader::new(BufReader::new(file));
        let at = |e: TraceError| format!("{name}:{}: {}", e.line, e.message);
        let reader = read.map_err(at)?;
        let layout = reader.layout();
        let mut trace = Trace {
            axes: layout.axes(),
            t_s: Vec::new(),
            position: Vec::new(),
            speed_mm_s: Vec::new(),
            line: Vec::new(),
            following_error: layout.following_error.then(Vec::new),
        };
        for row in reader {
            let row = row.map_err(at)?;
            trace.t_s.push(row.t_s);
            trace.position.push(row.position);
            trace.speed_mm_s.push(row.speed_mm_s);
            trace.line.push(row.line);
            if let Some(errors) = trace.following_error.as_mut() {
                errors.push(row.following_error);
            }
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
