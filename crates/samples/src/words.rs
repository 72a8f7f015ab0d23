//! G-code words and NURBS blocks shared by the seeded generators ([`crate::campaign`],
//! [`crate::smooth`]): number formatting, planes, and the block forms of LinuxCNC G5.2,
//! Fanuc G06.2 and Siemens BSPLINE from control points whose axis words are already written.

/// Decimals of the coordinates the generators write, in mm and in inch.
const MM_DECIMALS: usize = 4;
const INCH_DECIMALS: usize = 5;
/// Millimetres per inch.
pub(crate) const MM_PER_INCH: f64 = 25.4;

/// Decimals of a coordinate in inch (`inch`) or in mm.
pub(crate) fn coordinate_decimals(inch: bool) -> usize {
    if inch { INCH_DECIMALS } else { MM_DECIMALS }
}

/// Millimetres per program unit, in inch (`inch`) or in mm.
pub(crate) fn mm_per_unit(inch: bool) -> f64 {
    if inch { MM_PER_INCH } else { 1.0 }
}

/// A number with at most `decimals` decimals, trailing zeros dropped, never `-0`.
pub(crate) fn num(v: f64, decimals: usize) -> String {
    let mut s = format!("{v:.decimals$}");
    if s.contains('.') {
        let kept = s.trim_end_matches('0').trim_end_matches('.').len();
        s.truncate(kept);
    }
    if s == "-0" { String::from("0") } else { s }
}

/// A plane: G17 (XY), G18 (ZX), G19 (YZ).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(crate) enum Plane {
    Xy,
    Zx,
    Yz,
}

impl Plane {
    /// Every plane, in G17, G18, G19 order.
    pub(crate) const ALL: [Plane; 3] = [Plane::Xy, Plane::Zx, Plane::Yz];

    /// The G code.
    pub(crate) fn code(self) -> &'static str {
        match self {
            Plane::Xy => "G17",
            Plane::Zx => "G18",
            Plane::Yz => "G19",
        }
    }

    /// The axes `(first, second, normal)` with `first × second = normal` (G18: Z, X, Y).
    pub(crate) fn axes(self) -> (usize, usize, usize) {
        match self {
            Plane::Xy => (0, 1, 2),
            Plane::Zx => (2, 0, 1),
            Plane::Yz => (1, 2, 0),
        }
    }
}

/// A control point as written: its axis words (in program units) and its weight.
pub(crate) struct ControlPoint {
    /// Axis words, e.g. `X1.5 Y-2 Z0`.
    pub(crate) words: String,
    /// Weight (1 for a non-rational point).
    pub(crate) weight: f64,
}

/// The control points `points` (mm) with their `weights`, from index `first` on, their axis
/// words written by `words_of`.
pub(crate) fn control_points(
    points: &[[f64; 3]],
    weights: &[f64],
    first: usize,
    words_of: impl Fn([f64; 3]) -> String,
) -> Vec<ControlPoint> {
    points
        .iter()
        .zip(weights)
        .skip(first)
        .map(|(p, w)| ControlPoint {
            words: words_of(*p),
            weight: *w,
        })
        .collect()
}

/// LinuxCNC `G5.2 P<w0> L<order>`, one block per further point with its `P` weight, `G5.3`;
/// the current position is the first control point, of weight `first_weight`.
pub(crate) fn g5_2_blocks(order: usize, first_weight: f64, rest: &[ControlPoint]) -> Vec<String> {
    let mut out = vec![format!("G5.2 P{} L{order}", num(first_weight, 3))];
    for p in rest {
        out.push(format!("{} P{}", p.words, num(p.weight, 3)));
    }
    out.push(String::from("G5.3"));
    out
}

/// Fanuc `G06.2 P<order>`: every control point (the first is the current position) with its
/// knot `K` and, when not 1, its weight `R`, then the knots left as knot-only blocks.
pub(crate) fn g06_2_blocks(order: usize, points: &[ControlPoint], knots: &[f64]) -> Vec<String> {
    let weight_word = |wt: f64| {
        if wt == 1.0 {
            String::new()
        } else {
            format!(" R{}", num(wt, 3))
        }
    };
    let mut out = Vec::with_capacity(knots.len());
    for (i, p) in points.iter().enumerate() {
        let k = num(knots[i], 3);
        out.push(if i == 0 {
            format!("G06.2 P{order} K{k} {}{}", p.words, weight_word(p.weight))
        } else {
            format!("{} K{k}{}", p.words, weight_word(p.weight))
        });
    }
    for k in &knots[points.len()..] {
        out.push(format!("K{}", num(*k, 3)));
    }
    out
}

/// Siemens `BSPLINE SD=<degree>`: one block per point after the current position, with its
/// `PL` interval when given and its `PW` weight when not 1 (`pl` runs along `rest`).
pub(crate) fn bspline_blocks(
    degree: usize,
    rest: &[ControlPoint],
    pl: &[Option<f64>],
) -> Vec<String> {
    rest.iter()
        .zip(pl)
        .enumerate()
        .map(|(i, (p, pl))| {
            let mut text = if i == 0 {
                format!("BSPLINE SD={degree} {}", p.words)
            } else {
                p.words.clone()
            };
            if let Some(pl) = pl {
                text.push_str(&format!(" PL={}", num(*pl, 3)));
            }
            if p.weight != 1.0 {
                text.push_str(&format!(" PW={}", num(p.weight, 3)));
            }
            text
        })
        .collect()
}
