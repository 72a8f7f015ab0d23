//! The contour as programmed behind the moves that cutter radius compensation offset: the
//! planner gets the offset path (the tool centre), the plot draws this beside it as a thin
//! line, one polyline per stretch of compensated moves.

use contour_gcode::command::Move;
use contour_plan::Path;

/// Chords per programmed arc when drawing the contour.
const ARC_CHORDS: usize = 64;

/// The programmed contour behind compensated moves, in X Y Z, mm.
#[derive(Debug, Default)]
pub struct Contour {
    /// Polylines, one per stretch of compensated moves.
    pub stretches: Vec<Vec<[f64; 3]>>,
    /// The last move was compensated (its stretch is open).
    open: bool,
}

impl Contour {
    /// Takes a move of the program: a compensated one adds its programmed move.
    pub fn push(&mut self, m: &Move, arc_radius_tolerance_mm: f64) {
        let Some(p) = &m.programmed else {
            self.open = false;
            return;
        };
        if !self.open {
            self.stretches.push(Vec::new());
            self.open = true;
        }
        let stretch = self.stretches.last_mut().expect("opened");
        let programmed = Move {
            start: p.start,
            end: p.end,
            geometry: p.geometry.clone(),
            programmed: None,
            ..m.clone()
        };
        let mut path = Path::default();
        match path.push(&programmed, arc_radius_tolerance_mm) {
            Ok(true) => {
                let curve = &path.segments[0].curve;
                let chords = match curve.geometry() {
                    contour_geom::Geometry::Line(_) => 1,
                    _ => ARC_CHORDS,
                };
                let len = curve.length();
                for k in 0..=chords {
                    let q = curve.point_at_s(len * k as f64 / chords as f64);
                    stretch.push([q[0], q[1], q[2]]);
                }
            }
            // A rounded corner (or a move that goes nowhere): its programmed point.
            _ => stretch.push([p.end[0], p.end[1], p.end[2]]),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use contour_gcode::{Dialect, Output, Program, command::Command, config::InterpConfig};

    fn contour_of(src: &str) -> Contour {
        let mut c = Contour::default();
        for o in Program::new(src.as_bytes(), Dialect::LinuxCnc, InterpConfig::default()) {
            if let Output::Command(Command::Move(m)) = o {
                c.push(&m, 0.01);
            }
        }
        c
    }

    #[test]
    fn the_contour_is_the_programmed_path_of_compensated_stretches() {
        let c = contour_of(
            "G0 X-5 Y-5\nG42.1 D2\nG1 X0 Y0 F600\nX10\nY10\nG40 G1 X20 Y20\nG0 X30\nM2\n",
        );
        // One stretch: the entry and the sides as programmed, the rounded corner's point,
        // the exit; the rapid after it is not compensated.
        assert_eq!(c.stretches.len(), 1);
        let s = &c.stretches[0];
        assert_eq!(s.first(), Some(&[-5.0, -5.0, 0.0]));
        assert!(s.contains(&[10.0, 0.0, 0.0]) && s.contains(&[10.0, 10.0, 0.0]));
        assert_eq!(s.last(), Some(&[20.0, 20.0, 0.0]));
        assert!(contour_of("G1 X10 F600\nM2\n").stretches.is_empty());
    }
}
