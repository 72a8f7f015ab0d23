//! From a squared-speed profile on the grid to time.
//!
//! [`node_times`] takes `b` linear on every cell (constant acceleration), which covers a cell
//! of `Δs` in `2Δs / (v_i + v_{i+1})`, and the cells next to rest by their law
//! ([`RestCells`]): the time the cone programs minimise and the reserves are placed with.
//!
//! [`Motion`] is the profile the constraints describe ([`crate::rows`]): the first and last
//! cells follow their rest law, every other cell the cubic Hermite interpolant of the node
//! values and slopes of `b`. Its cell times are the integrals of `ds / sqrt(b(s))`
//! (Gauss–Legendre), and [`Motion::position`] inverts them, so that the motion can be sampled
//! at any time.

/// How long the two cells next to rest take: `factor · Δs / v`, `v` the speed at the cell's
/// moving end. A start at constant acceleration (`b ∝ s`, BRISK) takes [`RestCells::BRISK`],
/// as any cell with `b` linear; a jerk-limited start from zero acceleration
/// (`s = J t³/6`, `b ∝ s^(4/3)`, SOFT) takes [`RestCells::SOFT`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RestCells {
    /// Factor of the first cell.
    pub first: f64,
    /// Factor of the last cell.
    pub last: f64,
}

impl RestCells {
    /// Constant acceleration from rest.
    pub const BRISK: f64 = 2.0;
    /// Constant jerk from rest and zero acceleration.
    pub const SOFT: f64 = 3.0;

    /// The factor of cell `i` of `cells`, if it is next to rest (else 2, the mean speed).
    pub fn factor(&self, i: usize, cells: usize) -> f64 {
        if i == 0 {
            self.first
        } else if i + 1 == cells {
            self.last
        } else {
            2.0
        }
    }
}

/// Node times (s) of the profile `b` (mm²/s²) on nodes at `s_mm` with the cells next to rest
/// crossed as `rest` says: `t_0 = 0`. `None` when a cell cannot be crossed (both its ends at
/// rest).
pub fn node_times(s_mm: &[f64], b: &[f64], rest: &RestCells) -> Option<Vec<f64>> {
    let cells = s_mm.len().saturating_sub(1);
    let mut t = Vec::with_capacity(s_mm.len());
    let mut now = 0.0;
    t.push(now);
    for i in 1..s_mm.len() {
        let v = b[i - 1].max(0.0).sqrt() + b[i].max(0.0).sqrt();
        let ds = s_mm[i] - s_mm[i - 1];
        if ds > 0.0 {
            if v <= 0.0 {
                return None;
            }
            now += rest.factor(i - 1, cells) * ds / v;
        }
        t.push(now);
    }
    Some(t)
}

/// Gauss–Legendre nodes and weights on `[0, 1]` (8 points).
const GAUSS: [(f64, f64); 8] = [
    (0.019_855_071_751_231_856, 0.050_614_268_145_188_13),
    (0.101_666_761_293_186_63, 0.111_190_517_226_687_24),
    (0.237_233_795_041_835_5, 0.156_853_322_938_943_64),
    (0.408_282_678_752_175, 0.181_341_891_689_181),
    (0.591_717_321_247_825, 0.181_341_891_689_181),
    (0.762_766_204_958_164_5, 0.156_853_322_938_943_64),
    (0.898_333_238_706_813_4, 0.111_190_517_226_687_24),
    (0.980_144_928_248_768_1, 0.050_614_268_145_188_13),
];

/// The motion along a section: `s(t)` of the profile between the nodes.
#[derive(Debug, Clone)]
pub struct Motion {
    s: Vec<f64>,
    b: Vec<f64>,
    /// Node slopes `b'`, (mm²/s²)/mm.
    d: Vec<f64>,
    rest: RestCells,
    /// Node times, s.
    t: Vec<f64>,
}

impl Motion {
    /// The motion through nodes at `s_mm` with squared speeds `b` and slopes `d` (at least
    /// three nodes, at rest at both ends only). `None` when a cell's `b` does not stay
    /// positive inside.
    pub fn new(s_mm: &[f64], b: &[f64], d: &[f64], rest: RestCells) -> Option<Motion> {
        let n = s_mm.len();
        if n < 3 || b.len() != n || d.len() != n {
            return None;
        }
        let mut m = Motion {
            s: s_mm.to_vec(),
            b: b.to_vec(),
            d: d.to_vec(),
            rest,
            t: Vec::with_capacity(n),
        };
        let mut now = 0.0;
        m.t.push(now);
        for i in 0..n - 1 {
            let dt = m.cell_time(i, m.s[i + 1] - m.s[i])?;
            now += dt;
            m.t.push(now);
        }
        Some(m)
    }

    /// Node times, s.
    pub fn node_times(&self) -> &[f64] {
        &self.t
    }

    /// The duration, s.
    pub fn duration_s(&self) -> f64 {
        self.t[self.t.len() - 1]
    }

    /// `b` at `x` mm into interior cell `i` (Hermite).
    fn b_in(&self, i: usize, x: f64) -> f64 {
        let h = self.s[i + 1] - self.s[i];
        let u = x / h;
        let (u2, u3) = (u * u, u * u * u);
        (2.0 * u3 - 3.0 * u2 + 1.0) * self.b[i]
            + (u3 - 2.0 * u2 + u) * h * self.d[i]
            + (-2.0 * u3 + 3.0 * u2) * self.b[i + 1]
            + (u3 - u2) * h * self.d[i + 1]
    }

    /// Time (s) from the start of cell `i` to `x` mm into it; `None` where `b` is not
    /// positive.
    fn cell_time(&self, i: usize, x: f64) -> Option<f64> {
        let cells = self.s.len() - 1;
        let h = self.s[i + 1] - self.s[i];
        if x <= 0.0 {
            return Some(0.0);
        }
        if i == 0 || i + 1 == cells {
            // The rest law: b = b_end (d/h)^p with d the distance from rest.
            let (b_end, factor) = if i == 0 {
                (self.b[1], self.rest.first)
            } else {
                (self.b[i], self.rest.last)
            };
            if b_end <= 0.0 {
                return None;
            }
            let whole = factor * h / b_end.sqrt();
            return Some(if i == 0 {
                whole * frac_pow(x / h, factor)
            } else {
                whole * (1.0 - frac_pow((h - x) / h, factor))
            });
        }
        let mut sum = 0.0;
        for (u, w) in GAUSS {
            let b = self.b_in(i, u * x);
            if b <= 0.0 {
                return None;
            }
            sum += w / b.sqrt();
        }
        Some(sum * x)
    }

    /// Arc length (mm) at time `t_s`, held at the ends outside the motion; `cell` is a cursor
    /// (start at 0) for increasing times.
    pub fn position(&self, t_s: f64, cell: &mut usize) -> f64 {
        let n = self.s.len();
        if t_s <= 0.0 {
            return self.s[0];
        }
        if t_s >= self.t[n - 1] {
            return self.s[n - 1];
        }
        if *cell >= n - 1 || self.t[*cell] > t_s {
            *cell = 0;
        }
        while self.t[*cell + 1] < t_s {
            *cell += 1;
        }
        let i = *cell;
        let h = self.s[i + 1] - self.s[i];
        let tau = t_s - self.t[i];
        let dt = self.t[i + 1] - self.t[i];
        let cells = n - 1;
        if i == 0 || i + 1 == cells {
            let factor = if i == 0 {
                self.rest.first
            } else {
                self.rest.last
            };
            let x = if i == 0 {
                h * inverse_pow(tau / dt, factor)
            } else {
                h * (1.0 - inverse_pow(1.0 - tau / dt, factor))
            };
            return self.s[i] + x;
        }
        // Newton on T(x) = tau with T' = 1/sqrt(b), safeguarded by bisection.
        let (mut lo, mut hi) = (0.0, h);
        let mut x = h * tau / dt;
        for _ in 0..60 {
            let Some(tx) = self.cell_time(i, x) else {
                break;
            };
            let f = tx - tau;
            if f > 0.0 {
                hi = x;
            } else {
                lo = x;
            }
            let step = f * self.b_in(i, x).max(0.0).sqrt();
            if step.abs() <= 1e-15 * h || hi - lo <= 1e-15 * h {
                x -= step;
                break;
            }
            let next = x - step;
            x = if next >= lo && next <= hi {
                next
            } else {
                0.5 * (lo + hi)
            };
        }
        self.s[i] + x
    }
}

/// `(d/h)^(1/q)`, the share of a rest cell's time spent within `d` of rest, for the law of
/// `factor` ([`RestCells`]): `q = 3` under SOFT, `q = 2` under BRISK.
fn frac_pow(share: f64, factor: f64) -> f64 {
    share.clamp(0.0, 1.0).powf(1.0 / factor)
}

/// Inverse of [`frac_pow`]: the distance share reached at a time share.
fn inverse_pow(share: f64, factor: f64) -> f64 {
    share.clamp(0.0, 1.0).powf(factor)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn constant_acceleration_cells_take_the_mean_speed() {
        // b = 2 a s with a = 1000: s = a t²/2.
        let s: Vec<f64> = (0..=10).map(|i| i as f64).collect();
        let b: Vec<f64> = s.iter().map(|x| 2000.0 * x).collect();
        let brisk = RestCells {
            first: RestCells::BRISK,
            last: RestCells::BRISK,
        };
        let t = node_times(&s, &b, &brisk).unwrap();
        assert!((t[10] - (2.0 * 10.0 / 1000.0f64).sqrt()).abs() < 1e-12);
        assert!(node_times(&[0.0, 1.0, 2.0], &[0.0, 0.0, 1.0], &brisk).is_none());
        // From rest at constant jerk: s = J t³/6, v = J t²/2, so t = 3 s / v.
        let soft = RestCells {
            first: RestCells::SOFT,
            last: RestCells::SOFT,
        };
        let (j, t1) = (5e4, 1e-3);
        let (s1, v1) = (j * t1 * t1 * t1 / 6.0, j * t1 * t1 / 2.0);
        let t = node_times(&[0.0, s1, 2.0 * s1], &[0.0, v1 * v1, 0.0], &soft).unwrap();
        assert!((t[1] - t1).abs() < 1e-15, "{}", t[1]);
    }

    #[test]
    fn motion_is_exact_on_a_constant_acceleration_profile_and_inverts_its_times() {
        // Accelerate at 1000 mm/s² from rest over 4 mm, brake over 4 mm: b = 2000 s, then
        // b = 2000 (8 − s); slopes ±2000, the corner node's slope 0 (its difference).
        let s: Vec<f64> = (0..=8).map(|i| i as f64).collect();
        let b: Vec<f64> = s.iter().map(|&x| 2000.0 * x.min(8.0 - x)).collect();
        let mut d: Vec<f64> = s
            .iter()
            .map(|&x| if x < 4.0 { 2000.0 } else { -2000.0 })
            .collect();
        d[4] = 0.0;
        let brisk = RestCells {
            first: RestCells::BRISK,
            last: RestCells::BRISK,
        };
        let m = Motion::new(&s, &b, &d, brisk).unwrap();
        // Linear cells integrate exactly: 1 mm from rest takes sqrt(2/1000) s.
        assert!((m.node_times()[1] - (2.0f64 / 1000.0).sqrt()).abs() < 1e-12);
        let mut cur = 0;
        for (k, (&t, &x)) in m.node_times().iter().zip(&s).enumerate() {
            assert!((m.position(t, &mut cur) - x).abs() < 1e-9, "node {k}");
        }
        let mid = 0.5 * (m.node_times()[2] + m.node_times()[3]);
        let x = m.position(mid, &mut 0);
        assert!(x > 2.0 && x < 3.0);
        assert_eq!(m.position(m.duration_s() + 1.0, &mut 0), 8.0);
    }
}
