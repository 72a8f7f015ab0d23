//! The colour scale of the toolpath: path speed, mm/s, from 0 to the fastest sample, in
//! [`BINS`] steps of the viridis map (dark blue slow, yellow fast; readable in grey too).

use plotters::style::RGBColor;

/// Steps of the scale (each step is drawn as its own polylines).
pub const BINS: usize = 24;

/// Share of a step the speed may stray past its step before the colour changes.
pub const HYSTERESIS: f64 = 0.3;

/// Viridis at 0, 1/8, ..., 1.
const STOPS: [(u8, u8, u8); 9] = [
    (68, 1, 84),
    (71, 44, 122),
    (59, 81, 139),
    (44, 113, 142),
    (33, 144, 141),
    (39, 173, 129),
    (92, 200, 99),
    (170, 220, 50),
    (253, 231, 37),
];

/// Maps a path speed to a colour step.
#[derive(Debug, Clone, Copy)]
pub struct Scale {
    /// Speed at the top of the scale, mm/s (> 0).
    pub max_mm_s: f64,
}

impl Scale {
    /// A scale from 0 to the largest of `speeds_mm_s` (1 mm/s when nothing moves).
    pub fn of(speeds_mm_s: impl IntoIterator<Item = f64>) -> Scale {
        let max = speeds_mm_s
            .into_iter()
            .filter(|v| v.is_finite())
            .fold(0.0, f64::max);
        Scale {
            max_mm_s: if max > 0.0 { max } else { 1.0 },
        }
    }

    /// The step of `v_mm_s` (0..BINS).
    pub fn bin(&self, v_mm_s: f64) -> usize {
        let f = (v_mm_s / self.max_mm_s).clamp(0.0, 1.0);
        ((f * BINS as f64) as usize).min(BINS - 1)
    }

    /// The step of `v_mm_s` seen right after step `previous`: `previous` while the speed
    /// stays within [`HYSTERESIS`] of a step of it, so a speed rippling on a step boundary
    /// does not cut the path into specks of alternating colour.
    pub fn bin_after(&self, v_mm_s: f64, previous: usize) -> usize {
        let level = v_mm_s / self.max_mm_s * BINS as f64;
        let p = previous as f64;
        if previous < BINS && level >= p - HYSTERESIS && level < p + 1.0 + HYSTERESIS {
            previous
        } else {
            self.bin(v_mm_s)
        }
    }
}

/// The colour of step `bin` (0..BINS).
pub fn colour(bin: usize) -> RGBColor {
    let f = (bin as f64 + 0.5) / BINS as f64 * (STOPS.len() - 1) as f64;
    let i = (f as usize).min(STOPS.len() - 2);
    let w = f - i as f64;
    let mix = |a: u8, b: u8| (f64::from(a) + w * (f64::from(b) - f64::from(a))).round() as u8;
    let (a, b) = (STOPS[i], STOPS[i + 1]);
    RGBColor(mix(a.0, b.0), mix(a.1, b.1), mix(a.2, b.2))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn bins_cover_the_scale() {
        let s = Scale { max_mm_s: 100.0 };
        assert_eq!(s.bin(0.0), 0);
        assert_eq!(s.bin(100.0), BINS - 1);
        assert_eq!(s.bin(1e9), BINS - 1);
        assert_eq!(s.bin(7.5 / BINS as f64 * 100.0), 7);
    }

    #[test]
    fn the_colour_holds_on_a_rippling_speed() {
        let s = Scale {
            max_mm_s: BINS as f64,
        };
        assert_eq!(s.bin_after(5.95, 6), 6);
        assert_eq!(s.bin_after(7.2, 6), 6);
        assert_eq!(s.bin_after(7.4, 6), 7);
        assert_eq!(s.bin_after(5.6, 6), 5);
        assert_eq!(
            s.bin_after(3.0, BINS),
            3,
            "a step past the scale (rapids) holds nothing"
        );
    }

    #[test]
    fn colours_run_from_dark_to_light() {
        let luma =
            |c: RGBColor| 0.3 * f64::from(c.0) + 0.59 * f64::from(c.1) + 0.11 * f64::from(c.2);
        for b in 1..BINS {
            assert!(luma(colour(b)) > luma(colour(b - 1)), "step {b}");
        }
    }
}
