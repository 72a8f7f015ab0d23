//! Differential geometry: derivatives with respect to arc length, curvature,
//! its arc-length derivative and torsion, valid in any number of axes.

use crate::param::Derivs;
use crate::vector::{AXES, Point, dot, norm, scale};

/// Converts derivatives with respect to `u` into derivatives with respect to
/// arc length `s` (unit tangent `dC/ds`, curvature vector `d²C/ds²`, and
/// `d³C/ds³`). With `σ = |C'|` and `a = C'·C''`:
///
/// * `dC/ds = C'/σ`
/// * `d²C/ds² = C''/σ² - a C'/σ⁴`
/// * `d³C/ds³ = (C'''/σ² - 3a C''/σ⁴ - (|C''|² + C'·C''') C'/σ⁴ + 4a² C'/σ⁶) / σ`
///
/// At a point of zero parametric speed the derivatives are undefined; they
/// are returned as zero.
#[inline]
pub fn s_derivs(d: &Derivs) -> Derivs {
    let sig2 = dot(&d.d1, &d.d1);
    if sig2.is_nan() || sig2 <= 0.0 {
        return Derivs {
            p: d.p,
            ..Derivs::default()
        };
    }
    let sig = libm::sqrt(sig2);
    let inv = 1.0 / sig;
    let inv2 = inv * inv;
    let inv4 = inv2 * inv2;
    let a = dot(&d.d1, &d.d2);
    let b = dot(&d.d2, &d.d2) + dot(&d.d1, &d.d3);
    let k1 = -3.0 * a * inv4;
    let k0 = (-b + 4.0 * a * a * inv2) * inv4;
    let mut out = Derivs {
        p: d.p,
        ..Derivs::default()
    };
    for i in 0..AXES {
        out.d1[i] = d.d1[i] * inv;
        out.d2[i] = d.d2[i] * inv2 - a * d.d1[i] * inv4;
        out.d3[i] = (d.d3[i] * inv2 + k1 * d.d2[i] + k0 * d.d1[i]) * inv;
    }
    out
}

/// Frenet quantities at one point.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct Frame {
    /// Unit tangent `T = dC/ds`.
    pub tangent: Point,
    /// Curvature vector `κN = d²C/ds²` (1/mm).
    pub curvature_vector: Point,
    /// Curvature `κ = |d²C/ds²|` (1/mm).
    pub curvature: f64,
    /// `dκ/ds` (1/mm²).
    pub curvature_rate: f64,
    /// Torsion `τ` (1/mm): the second curvature `|J⊥|/κ`, with `J⊥` the part
    /// of `d³C/ds³` normal to `T` and `N`; signed by the XYZ triple product
    /// `(T × N)·J` (equal to the classical signed torsion for XYZ curves).
    /// Zero where `κ = 0`.
    pub torsion: f64,
}

/// Curvature below which the normal is undefined (1/mm).
const FLAT: f64 = 1e-300;

/// Frenet quantities from derivatives with respect to arc length
/// (see [`s_derivs`]).
///
/// `dκ/ds = (d²C/ds² · d³C/ds³) / κ`; at `κ = 0` (inflection, straight line)
/// its one-sided magnitude `|J − (J·T)T|` is returned.
pub fn frame(ds: &Derivs) -> Frame {
    let t = ds.d1;
    let k = ds.d2;
    let j = ds.d3;
    let kappa = norm(&k);
    let jt = dot(&j, &t);
    let mut jn: Point = core::array::from_fn(|i| j[i] - jt * t[i]);
    if kappa.is_nan() || kappa <= FLAT {
        return Frame {
            tangent: t,
            curvature_vector: k,
            curvature: kappa,
            curvature_rate: norm(&jn),
            torsion: 0.0,
        };
    }
    let n = scale(1.0 / kappa, &k);
    let jnn = dot(&jn, &n);
    for i in 0..AXES {
        jn[i] -= jnn * n[i];
    }
    let mag = norm(&jn) / kappa;
    let b = [
        t[1] * n[2] - t[2] * n[1],
        t[2] * n[0] - t[0] * n[2],
        t[0] * n[1] - t[1] * n[0],
    ];
    let triple = b[0] * j[0] + b[1] * j[1] + b[2] * j[2];
    Frame {
        tangent: t,
        curvature_vector: k,
        curvature: kappa,
        curvature_rate: dot(&k, &j) / kappa,
        torsion: if triple < 0.0 { -mag } else { mag },
    }
}
