//! The geometry of the five families, drawn from the seed and sampled into a [`Path`].

use super::path::{Path, Piece, Rng, Sampler, min_radius_mm};
use super::{CamSpec, Family};
use std::f64::consts::{PI, TAU};

/// Smallest radius of curvature of the smooth parts of every family, mm.
pub(super) const MIN_RADIUS_MM: f64 = 3.0;

/// Samples the feed path of `spec` (which must be valid).
pub(super) fn build(spec: &CamSpec) -> Path {
    let mut rng = Rng::new(spec.seed, spec.family as u64 + 1);
    let limit = match spec.family {
        // Whole passes: the raster stops after the pass that reaches the hint.
        Family::Raster => usize::MAX,
        _ => spec.blocks_hint,
    };
    let mut s = Sampler::new(spec.chord_tolerance_mm, spec.max_segment_mm, limit);
    match spec.family {
        Family::Raster => raster(&mut rng, spec.blocks_hint, &mut s),
        Family::Contour => contour(&mut rng, &mut s),
        Family::Curve3d => curve3d(&mut rng, &mut s),
        Family::Cornered => cornered(&mut rng, &mut s),
        Family::ConstantStep => constant_step(&mut rng, spec.step_mm, &mut s),
    }
    s.finish()
}

/// One bump of the raster surface: Gaussian across X, repeating along Y with
/// `exp(roundness·(cos(2π(y − centre_y)/period) − 1))` (a ridge when `roundness` is small,
/// a row of round bumps when it is large).
#[derive(Clone, Copy, Default)]
struct Bump {
    height_mm: f64,
    centre_x_mm: f64,
    width_mm: f64,
    roundness: f64,
    period_y_mm: f64,
    centre_y_mm: f64,
}

/// The freeform surface of the raster family: 2-3 [`Bump`]s plus a swell along Y.
#[derive(Clone, Copy)]
struct Surface {
    bumps: [Bump; 3],
    count: usize,
    base_mm: f64,
    swell_mm: f64,
    swell_period_mm: f64,
    swell_phase: f64,
}

impl Surface {
    fn z(&self, x: f64, y: f64) -> f64 {
        let swell = (TAU * y / self.swell_period_mm + self.swell_phase).cos();
        let mut z = self.base_mm + self.swell_mm * swell;
        for b in &self.bumps[..self.count] {
            let u = (x - b.centre_x_mm) / b.width_mm;
            let along = (TAU * (y - b.centre_y_mm) / b.period_y_mm).cos() - 1.0;
            z += b.height_mm * (b.roundness * along - 0.5 * u * u).exp();
        }
        z
    }

    /// A straight line in XY from `a` to `b` draped on the surface, `t` in `[0, 1]`.
    fn line(self, a: [f64; 2], b: [f64; 2], dt0: f64) -> Piece {
        Piece {
            at: Box::new(move |t| {
                let x = a[0] + (b[0] - a[0]) * t;
                let y = a[1] + (b[1] - a[1]) * t;
                [x, y, self.z(x, y)]
            }),
            t0: 0.0,
            t1: 1.0,
            dt0,
        }
    }
}

/// Zig-zag finishing raster along X over a freeform [`Surface`], passes `stepover` apart in
/// Y joined by step-over moves that follow the surface, until `blocks_hint` is reached.
fn raster(rng: &mut Rng, blocks_hint: usize, s: &mut Sampler) {
    let width_mm = rng.range(50.0, 70.0);
    let stepover_mm = (rng.range(0.2, 1.0) * 20.0).round() / 20.0;
    let count = if rng.chance(0.5) { 2 } else { 3 };
    let mut bumps = [Bump::default(); 3];
    for (k, b) in bumps[..count].iter_mut().enumerate() {
        let slot = (k as f64 + rng.range(0.25, 0.75)) / count as f64;
        *b = Bump {
            height_mm: rng.sign() * rng.range(1.5, 3.5),
            centre_x_mm: width_mm * (0.25 + 0.5 * slot),
            width_mm: rng.range(4.0, 7.0),
            roundness: rng.range(0.3, 2.5),
            period_y_mm: rng.range(30.0, 70.0),
            centre_y_mm: rng.range(0.0, 30.0),
        };
    }
    let mut surface = Surface {
        bumps,
        count,
        base_mm: -3.0,
        swell_mm: rng.range(0.3, 1.0),
        swell_period_mm: rng.range(30.0, 80.0),
        swell_phase: rng.angle(),
    };
    // Flatten the bumps until no pass bends tighter than the minimum radius.
    for _ in 0..20 {
        let tightest = (0..24)
            .map(|j| {
                let line = surface.line([0.0, 4.0 * j as f64], [width_mm, 4.0 * j as f64], 0.0);
                min_radius_mm(&line.at, 0.0, 1.0, 600)
            })
            .fold(f64::INFINITY, f64::min);
        if tightest >= MIN_RADIUS_MM {
            break;
        }
        for b in &mut surface.bumps[..count] {
            b.height_mm *= 0.85;
        }
    }
    let dt0 = 0.5 / width_mm;
    let mut y = 0.0;
    for pass in 0usize.. {
        let (from, to) = if pass % 2 == 0 {
            (0.0, width_mm)
        } else {
            (width_mm, 0.0)
        };
        s.follow(surface.line([from, y], [to, y], dt0));
        if s.blocks() >= blocks_hint {
            break;
        }
        let next = (pass + 1) as f64 * stepover_mm;
        s.follow(surface.line([to, y], [to, next], 1.0));
        y = next;
    }
}

/// The closed curve of the contour family in polar form: a superellipse (exponent 4)
/// wobbled by a few harmonics, breathing slowly in size from lap to lap.
#[derive(Clone, Copy)]
struct Polar {
    a_mm: f64,
    b_mm: f64,
    harmonics: [[f64; 3]; 3],
    breathe: f64,
    breathe_period_rad: f64,
    z_mm: f64,
}

impl Polar {
    fn at(&self, theta: f64) -> [f64; 3] {
        let (sin, cos) = theta.sin_cos();
        let base = ((cos / self.a_mm).powi(4) + (sin / self.b_mm).powi(4)).powf(-0.25);
        let wobble: f64 = self
            .harmonics
            .iter()
            .map(|[k, amp, phase]| amp * (k * theta + phase).cos())
            .sum();
        let size = 1.0 - self.breathe * 0.5 * (1.0 - (TAU * theta / self.breathe_period_rad).cos());
        let r = base * (1.0 + wobble) * size;
        [r * cos, r * sin, self.z_mm]
    }
}

/// An open 2D contour at constant Z: laps of a [`Polar`] curve, as many as the blocks need.
fn contour(rng: &mut Rng, s: &mut Sampler) {
    let a_mm = rng.range(18.0, 32.0);
    let mut curve = Polar {
        a_mm,
        b_mm: a_mm * rng.range(0.55, 0.95),
        harmonics: std::array::from_fn(|_| {
            [
                (3 + rng.next_u64() % 5) as f64,
                rng.range(0.02, 0.07),
                rng.angle(),
            ]
        }),
        breathe: rng.range(0.15, 0.35),
        breathe_period_rad: TAU * rng.range(5.0, 9.0),
        z_mm: -rng.range(0.5, 3.0),
    };
    let theta0 = rng.angle();
    for _ in 0..30 {
        let c = curve;
        let rho = min_radius_mm(
            &move |t| c.at(t),
            theta0,
            theta0 + curve.breathe_period_rad,
            20_000,
        );
        if rho >= MIN_RADIUS_MM {
            break;
        }
        if curve.harmonics[0][1] > 0.005 {
            for h in &mut curve.harmonics {
                h[1] *= 0.8;
            }
        } else {
            curve.a_mm *= 1.1;
            curve.b_mm *= 1.1;
        }
    }
    s.follow(Piece {
        at: Box::new(move |t| curve.at(t)),
        t0: theta0,
        t1: f64::INFINITY,
        dt0: 0.02,
    });
}

/// The space curve of the curve3d family: a helix whose radius and pitch vary.
#[derive(Clone, Copy)]
struct Helix {
    radius_mm: f64,
    swing: f64,
    swing_rate: f64,
    swing_phase: f64,
    lobes: f64,
    lobe_rate: f64,
    lobe_phase: f64,
    depth_mm: f64,
    descent_rate: f64,
    wobble_mm: f64,
    wobble_rate: f64,
    wobble_phase: f64,
}

impl Helix {
    fn at(&self, t: f64) -> [f64; 3] {
        let r = self.radius_mm
            * (1.0
                + self.swing * (self.swing_rate * t + self.swing_phase).sin()
                + self.lobes * (self.lobe_rate * t + self.lobe_phase).sin());
        let z = -0.5 * self.depth_mm * (1.0 - (self.descent_rate * t).cos())
            + self.wobble_mm
                * ((self.wobble_rate * t + self.wobble_phase).sin() - self.wobble_phase.sin());
        let (sin, cos) = t.sin_cos();
        [r * cos, r * sin, z]
    }
}

/// A smooth 3D space curve (a [`Helix`] of varying radius and pitch).
fn curve3d(rng: &mut Rng, s: &mut Sampler) {
    let mut helix = Helix {
        radius_mm: rng.range(10.0, 22.0),
        swing: rng.range(0.15, 0.35),
        swing_rate: rng.range(0.08, 0.2),
        swing_phase: rng.angle(),
        lobes: rng.range(0.03, 0.12),
        lobe_rate: rng.range(1.5, 3.5),
        lobe_phase: rng.angle(),
        depth_mm: rng.range(4.0, 12.0),
        descent_rate: rng.range(0.04, 0.07),
        wobble_mm: rng.range(0.2, 0.8),
        wobble_rate: rng.range(1.3, 2.7),
        wobble_phase: rng.angle(),
    };
    for _ in 0..30 {
        let h = helix;
        if min_radius_mm(&move |t| h.at(t), 0.0, 300.0, 30_000) >= MIN_RADIUS_MM {
            break;
        }
        helix.lobes *= 0.8;
        helix.wobble_mm *= 0.8;
    }
    s.follow(Piece {
        at: Box::new(move |t| helix.at(t)),
        t0: 0.0,
        t1: f64::INFINITY,
        dt0: 0.02,
    });
}

/// A lobe of the cornered family: from `start` along the chord `heading`, bulged sideways
/// by `bulge·(sin πs + skew·sin 2πs)`, `s` in `[0, 1]`.
#[derive(Clone, Copy)]
struct Lobe {
    start: [f64; 2],
    heading: f64,
    length_mm: f64,
    bulge_mm: f64,
    skew: f64,
    z_mm: f64,
}

impl Lobe {
    fn at(&self, s: f64) -> [f64; 3] {
        let (sin, cos) = self.heading.sin_cos();
        let w = self.bulge_mm * ((PI * s).sin() + self.skew * (TAU * s).sin());
        [
            self.start[0] + s * self.length_mm * cos - w * sin,
            self.start[1] + s * self.length_mm * sin + w * cos,
            self.z_mm,
        ]
    }

    /// Angle from the chord to the tangent at the start, rad.
    fn entry_angle(&self) -> f64 {
        (self.bulge_mm * PI * (1.0 + 2.0 * self.skew)).atan2(self.length_mm)
    }

    /// Angle from the chord to the tangent at the end, rad.
    fn exit_angle(&self) -> f64 {
        (self.bulge_mm * PI * (2.0 * self.skew - 1.0)).atan2(self.length_mm)
    }

    /// A random shape (straight or bulged) with its curvature within the minimum radius.
    fn draw(rng: &mut Rng, z_mm: f64) -> Lobe {
        let length_mm = rng.range(5.0, 16.0);
        let straight = rng.chance(0.2);
        let mut lobe = Lobe {
            start: [0.0; 2],
            heading: 0.0,
            length_mm,
            bulge_mm: rng.sign() * rng.range(0.08, 0.25) * length_mm,
            skew: rng.range(-0.3, 0.3),
            z_mm,
        };
        if straight {
            lobe.bulge_mm = 0.0;
            lobe.skew = 0.0;
        }
        for _ in 0..30 {
            let l = lobe;
            if lobe.bulge_mm == 0.0
                || min_radius_mm(&move |t| l.at(t), 0.0, 1.0, 256) >= MIN_RADIUS_MM
            {
                break;
            }
            lobe.bulge_mm *= 0.8;
        }
        lobe
    }

    fn piece(self) -> Piece {
        Piece {
            at: Box::new(move |t| self.at(t)),
            t0: 0.0,
            t1: 1.0,
            dt0: 0.05,
        }
    }
}

/// Smallest and largest turn at a corner of the cornered family, degrees.
pub(super) const CORNER_TURN_DEG: [f64; 2] = [35.0, 115.0];
/// Beyond this distance from the origin the corners turn back towards it, mm.
const CORNERED_RANGE_MM: f64 = 30.0;

/// Smooth lobes joined at real corners (turns of 35-115°), steered to stay near the origin.
fn cornered(rng: &mut Rng, s: &mut Sampler) {
    let z_mm = -rng.range(0.5, 2.0);
    let mut lobe = Lobe::draw(rng, z_mm);
    lobe.heading = rng.angle();
    loop {
        s.follow(lobe.piece());
        if s.full() {
            break;
        }
        let end = lobe.at(1.0);
        let exit = lobe.heading + lobe.exit_angle();
        let mut next = Lobe::draw(rng, z_mm);
        let turn = rng
            .range(CORNER_TURN_DEG[0], CORNER_TURN_DEG[1])
            .to_radians();
        let random = rng.sign();
        let heading = |sign: f64| exit + sign * turn - next.entry_angle();
        let sign = if end[0].hypot(end[1]) > CORNERED_RANGE_MM {
            let towards = |h: f64| -(h.cos() * end[0] + h.sin() * end[1]);
            if towards(heading(1.0)) >= towards(heading(-1.0)) {
                1.0
            } else {
                -1.0
            }
        } else {
            random
        };
        next.heading = heading(sign).rem_euclid(TAU);
        next.start = [end[0], end[1]];
        lobe = next;
    }
}

/// y = a1·sin(w1·x + p1) + a2·sin(w2·x + p2), z = −dip·(1 − cos(w1·x)).
#[derive(Clone, Copy)]
struct Wave {
    a1_mm: f64,
    w1: f64,
    p1: f64,
    a2_mm: f64,
    w2: f64,
    p2: f64,
    dip_mm: f64,
}

/// A smooth curve sampled at a constant step in X (no chord tolerance).
fn constant_step(rng: &mut Rng, step_mm: f64, s: &mut Sampler) {
    let w = Wave {
        a1_mm: 4.0 * rng.range(0.8, 1.2),
        w1: 0.05 * rng.range(0.8, 1.2),
        p1: rng.angle(),
        a2_mm: 0.3 * rng.range(0.7, 1.3),
        w2: 0.2 * rng.range(0.8, 1.2),
        p2: rng.angle(),
        dip_mm: 0.5 * rng.range(0.8, 1.2),
    };
    let piece = Piece {
        at: Box::new(move |x| {
            [
                x,
                w.a1_mm * (w.w1 * x + w.p1).sin() + w.a2_mm * (w.w2 * x + w.p2).sin(),
                -w.dip_mm * (1.0 - (w.w1 * x).cos()),
            ]
        }),
        t0: 0.0,
        t1: f64::INFINITY,
        dt0: step_mm,
    };
    s.follow_steps(piece, step_mm);
}
