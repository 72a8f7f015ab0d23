//! Runs the real-time loop for a few seconds on a standing-still program and prints what the
//! thread setup got and the timing statistics: a quick look at what a machine permits.
//!
//! `cargo run --release -p contour-interp --example rt_probe -- [SECONDS] [PERIOD_US]`

use contour_gcode::command::{Dynamics, Feed, Geometry, Modes, Move, PathControl};
use contour_interp::{RtConfig, Runner, Sample, Sink, channel};
use contour_plan::{Path, Piece};
use std::sync::Arc;
use std::sync::atomic::AtomicBool;

/// Keeps only the last setpoint.
struct Last(Sample);

impl Sink for Last {
    fn publish(&mut self, _k: u64, sample: &Sample, _flags: u32) {
        self.0 = *sample;
    }
}

fn main() {
    let mut args = std::env::args().skip(1);
    let seconds: f64 = args.next().map_or(3.0, |s| s.parse().expect("SECONDS"));
    let period_us: f64 = args.next().map_or(125.0, |s| s.parse().expect("PERIOD_US"));
    let period_s = period_us * 1e-6;

    let mut path = Path::default();
    let m = Move {
        line: 1,
        start: [0.0; 6],
        end: [100.0, 0.0, 0.0, 0.0, 0.0, 0.0],
        geometry: Geometry::Line,
        feed: Feed::Velocity(10.0),
        modes: Modes {
            path: PathControl::ExactStop,
            exact_stop_here: false,
            soft: true,
            dynamics: Dynamics::Norm,
            feed_forward: false,
            smoothing_mm: 0.0,
        },
        programmed: None,
    };
    path.push(&m, 1e-6).expect("line");
    let segment = Arc::new(path.segments.pop().expect("segment"));
    let piece = Piece {
        segment: segment.clone(),
        t0_s: 0.0,
        t1_s: seconds,
        s0_mm: 0.0,
        v0_mm_s: segment.curve.length() / seconds,
        a0_mm_s2: 0.0,
        jerk_mm_s3: 0.0,
        stops_at_end: true,
        io: None,
    };
    let (mut feeder, mut sampler) = channel(4, period_s, [0.0; 6]);
    feeder.push(piece).expect("ring");
    feeder.end().expect("ring");

    let config = RtConfig {
        cpu: Some(1),
        ..RtConfig::default()
    };
    let mut sink = Last(Sample::default());
    let stats = Runner::new(config).run(&mut sampler, &mut sink, &AtomicBool::new(false));
    println!("{stats:#?}");
    println!("end position {:?}", sink.0.position);
}
