use super::families::{self, CORNER_TURN_DEG};
use super::path::{dist, segment_distance};
use super::*;

/// A small program (about 300 path blocks) of `family`.
fn small(family: Family, seed: u64) -> CamSpec {
    CamSpec {
        blocks_hint: 300,
        ..CamSpec::new(family, seed)
    }
}

/// The position after every `G1` block (program units), carrying omitted words over.
fn feed_positions(text: &str) -> Vec<[f64; 3]> {
    let mut pos = [f64::NAN; 3];
    let mut out = Vec::new();
    for line in text.lines() {
        let g1 = line.starts_with("G1 ");
        if !g1 && !line.starts_with("G0 ") {
            continue;
        }
        for word in line.split(' ').skip(1) {
            let (letter, number) = word.split_at(1);
            let axis = match letter {
                "X" => 0,
                "Y" => 1,
                "Z" => 2,
                _ => continue,
            };
            pos[axis] = number.parse().unwrap();
        }
        if g1 {
            assert!(pos.iter().all(|v| v.is_finite()), "{line}");
            out.push(pos);
        }
    }
    out
}

fn turn_deg(a: [f64; 3], b: [f64; 3], c: [f64; 3]) -> f64 {
    let u: [f64; 3] = std::array::from_fn(|i| b[i] - a[i]);
    let v: [f64; 3] = std::array::from_fn(|i| c[i] - b[i]);
    let dot = u[0] * v[0] + u[1] * v[1] + u[2] * v[2];
    (dot / (dist(u, [0.0; 3]) * dist(v, [0.0; 3])))
        .clamp(-1.0, 1.0)
        .acos()
        .to_degrees()
}

#[test]
fn names_round_trip() {
    for f in Family::ALL {
        assert_eq!(Family::from_name(f.name()), Some(f));
    }
    assert_eq!(
        Family::from_name("Constant_Step"),
        Some(Family::ConstantStep)
    );
    for d in CamDialect::ALL {
        assert_eq!(CamDialect::from_name(d.name()), Some(d));
    }
    assert_eq!(Family::from_name("spiral"), None);
}

#[test]
fn same_spec_gives_the_same_bytes() {
    for family in Family::ALL {
        let spec = small(family, 11);
        let a = cam_program(&spec);
        assert_eq!(a, cam_program(&spec), "{family:?}");
        assert_ne!(a, cam_program(&small(family, 12)), "{family:?}");
        let mut out = Vec::new();
        let summary = write_cam(&spec, &mut out).unwrap();
        assert_eq!(out, a.as_bytes());
        assert_eq!(summary.bytes, a.len() as u64);
        assert_eq!(summary.lines, a.lines().count());
    }
}

#[test]
fn twins_have_the_same_blocks_and_round_within_half_a_unit() {
    for family in Family::ALL {
        for inch in [false, true] {
            let rounded = CamSpec {
                inch,
                ..small(family, 3)
            };
            let exact = rounded.twin();
            let (r, e) = (cam_program(&rounded), cam_program(&exact));
            assert_eq!(r.lines().count(), e.lines().count(), "{family:?}");
            let points = cam_points_mm(&rounded);
            assert_eq!(points, cam_points_mm(&exact));
            let (pr, pe) = (feed_positions(&r), feed_positions(&e));
            assert_eq!(pr.len(), points.len(), "{family:?} inch {inch}");
            assert_eq!(pe.len(), points.len(), "{family:?} inch {inch}");
            let unit = rounded.mm_per_unit();
            let half = |spec: &CamSpec| 0.5 * 10f64.powi(-(spec.decimals() as i32));
            for ((a, b), p) in pr.iter().zip(&pe).zip(&points) {
                for k in 0..3 {
                    assert!(
                        (a[k] - b[k]).abs() <= half(&rounded) + half(&exact),
                        "{a:?} {b:?}"
                    );
                    assert!(
                        (b[k] - p[k] / unit).abs() <= half(&exact) * 1.001,
                        "{b:?} {p:?}"
                    );
                }
            }
            for text in [&r, &e] {
                for word in text.split([' ', '\n']) {
                    let number = word.get(1..).unwrap_or("");
                    let zero = number.bytes().all(|b| matches!(b, b'-' | b'0' | b'.'));
                    assert!(!(number.starts_with('-') && zero), "{word}");
                }
            }
        }
    }
}

#[test]
fn rounded_programs_have_the_posts_decimals() {
    let spec = small(Family::Curve3d, 5);
    for (inch, rounded, decimals) in [
        (false, true, 3),
        (true, true, 4),
        (false, false, 9),
        (true, false, 10),
    ] {
        let spec = CamSpec {
            inch,
            rounded,
            ..spec
        };
        assert_eq!(spec.decimals(), decimals);
        let text = cam_program(&spec);
        let block = text.lines().find(|l| l.starts_with("G1 X")).unwrap();
        for word in block.split(' ').skip(1).filter(|w| !w.starts_with('F')) {
            let (_, frac) = word.split_once('.').unwrap();
            assert_eq!(frac.len(), decimals, "{block}");
        }
    }
}

#[test]
fn chords_stay_within_the_tolerance() {
    for family in Family::ALL {
        for (seed, tol) in [(1, 0.002), (2, 0.001), (3, 0.01)] {
            let spec = CamSpec {
                chord_tolerance_mm: tol,
                ..small(family, seed)
            };
            let path = families::build(&spec);
            let mut worst = 0.0f64;
            for pair in path.points.windows(2) {
                let piece = &path.pieces[pair[1].piece];
                let ta = if pair[0].piece == pair[1].piece {
                    pair[0].t
                } else {
                    assert!(dist((piece.at)(piece.t0), pair[0].p) < 1e-9);
                    piece.t0
                };
                for k in 1..200 {
                    let t = ta + (pair[1].t - ta) * k as f64 / 200.0;
                    worst = worst.max(segment_distance((piece.at)(t), pair[0].p, pair[1].p));
                }
            }
            assert!(worst <= tol, "{family:?} seed {seed}: {worst} > {tol}");
            if family != Family::ConstantStep {
                // The sampler uses the tolerance, not a fraction of it.
                assert!(
                    worst > 0.8 * tol,
                    "{family:?} seed {seed}: {worst} << {tol}"
                );
            }
        }
    }
}

#[test]
fn segments_are_between_a_hundredth_and_the_longest() {
    for family in Family::ALL {
        for max_segment_mm in [2.0, 0.5] {
            let spec = CamSpec {
                max_segment_mm,
                ..small(family, 4)
            };
            let s = write_cam(&spec, &mut io::sink()).unwrap();
            assert!(
                s.max_segment_mm <= max_segment_mm + 1e-12,
                "{family:?} {s:?}"
            );
            assert!(s.min_segment_mm >= 0.01, "{family:?} {s:?}");
            let points = cam_points_mm(&spec);
            assert_eq!(s.feed_blocks, points.len());
            let length: f64 = points.windows(2).map(|p| dist(p[0], p[1])).sum();
            assert!((length - s.path_length_mm).abs() < 1e-9);
        }
    }
}

#[test]
fn block_counts_follow_the_hint() {
    for family in Family::ALL {
        let points = cam_points_mm(&small(family, 8)).len();
        if family == Family::Raster {
            assert!((301..700).contains(&points), "{points}");
        } else {
            assert_eq!(points, 301, "{family:?}");
        }
        let default = cam_points_mm(&CamSpec::new(family, 8)).len();
        assert!((2000..=20_000).contains(&default), "{family:?}: {default}");
    }
}

#[test]
fn inch_programs_are_the_mm_ones_over_25_4() {
    for family in Family::ALL {
        for rounded in [true, false] {
            let mm = CamSpec {
                rounded,
                ..small(family, 6)
            };
            let inch = CamSpec { inch: true, ..mm };
            let (a, b) = (
                feed_positions(&cam_program(&mm)),
                feed_positions(&cam_program(&inch)),
            );
            assert_eq!(a.len(), b.len());
            let slack = 0.5 * 10f64.powi(-(mm.decimals() as i32))
                + 0.5 * 10f64.powi(-(inch.decimals() as i32)) * 25.4
                + 1e-9;
            for (p, q) in a.iter().zip(&b) {
                for k in 0..3 {
                    assert!(
                        (p[k] - q[k] * 25.4).abs() <= slack,
                        "{family:?}: {p:?} {q:?}"
                    );
                }
            }
        }
    }
}

#[test]
fn each_dialect_selects_smoothing_as_posts_do() {
    let spec = small(Family::Contour, 2);
    let linuxcnc = cam_program(&spec);
    assert!(
        linuxcnc.contains("\nG21 G90 G17 G94\nG64 P0.01\n"),
        "{linuxcnc}"
    );
    assert!(linuxcnc.starts_with("(contour-samples cam:"));
    assert!(linuxcnc.ends_with("G0 Z5.000\nM5\nM30\n"));

    let fanuc = cam_program(&CamSpec {
        dialect: CamDialect::Fanuc,
        ..spec
    });
    let lines: Vec<&str> = fanuc.lines().collect();
    assert_eq!(lines[0], "%");
    assert!(lines[1].starts_with("O1000 ("));
    let at = |text: &str| lines.iter().position(|l| l.starts_with(text)).unwrap();
    assert!(at("G0 X") < at("G05.1 Q1") && at("G05.1 Q1") < at("G1 Z"));
    assert_eq!(lines[lines.len() - 5], "G05.1 Q0");
    assert!(lines[lines.len() - 6].starts_with("G1 "));
    assert!(fanuc.ends_with("M5\nM30\n%\n"));
    assert!(!fanuc.contains("G64"));

    let siemens = cam_program(&CamSpec {
        dialect: CamDialect::Siemens,
        ..spec
    });
    assert!(siemens.starts_with("%_N_CAM_CONTOUR_MPF\n;$PATH=/_N_MPF_DIR\n; contour-samples cam:"));
    assert!(siemens.contains("\nG710 G90 G17 G94\nCYCLE832(0.01,_FINISH,1)\n"));
    assert!(siemens.ends_with("\nCYCLE832()\nG0 Z5.000\nM5\nM30\n"));
    assert!(siemens.lines().all(|l| !l.starts_with('(')));

    let inch = |dialect| {
        cam_program(&CamSpec {
            dialect,
            inch: true,
            ..spec
        })
    };
    let l = inch(CamDialect::LinuxCnc);
    assert!(l.contains("\nG20 G90 G17 G94\nG64 P0.000394\n"), "{l}");
    assert!(l.contains(" F118.11\n") && l.contains(" F39.37\n"));
    assert!(inch(CamDialect::Fanuc).contains("\nG20 G90 G17 G94\n"));
    let s = inch(CamDialect::Siemens);
    assert!(s.contains("\nG700 G90 G17 G94\nCYCLE832(0.000394,_FINISH,1)\n"));
}

#[test]
fn feed_on_the_plunge_and_the_first_path_block_only() {
    let text = cam_program(&small(Family::Raster, 9));
    let with_f: Vec<&str> = text.lines().filter(|l| l.contains(" F")).collect();
    assert_eq!(with_f.len(), 2, "{with_f:?}");
    assert!(with_f[0].starts_with("G1 Z") && with_f[0].ends_with(" F1000"));
    assert!(with_f[1].starts_with("G1 X") && with_f[1].ends_with(" F3000"));
    // Raster passes run along X: Y is left out of the pass blocks.
    let without_y = text
        .lines()
        .filter(|l| l.starts_with("G1 X") && !l.contains(" Y"))
        .count();
    assert!(without_y > 200, "{without_y}");
}

#[test]
fn cornered_turns_at_every_joint_and_nowhere_else() {
    for seed in 1..=4 {
        let spec = CamSpec {
            blocks_hint: 1500,
            ..CamSpec::new(Family::Cornered, seed)
        };
        let path = families::build(&spec);
        let mut joints = 0;
        for (j, w) in path.points.windows(3).enumerate() {
            let turn = turn_deg(w[0].p, w[1].p, w[2].p);
            let joint = w[2].piece != w[1].piece && j > 0;
            if joint {
                joints += 1;
                assert!(
                    turn > 30.0 && turn < CORNER_TURN_DEG[1] + 5.0,
                    "seed {seed}: {turn}"
                );
            } else {
                assert!(turn < 15.0, "seed {seed}: {turn} inside a lobe");
            }
        }
        assert!(joints >= 20, "seed {seed}: {joints} corners");
        // The lobes stay near the origin.
        assert!(path.points.iter().all(|p| p.p[0].hypot(p.p[1]) < 80.0));
    }
}

#[test]
fn smooth_families_have_no_corners() {
    for family in [Family::Contour, Family::Curve3d, Family::ConstantStep] {
        let points = cam_points_mm(&CamSpec {
            blocks_hint: 2000,
            ..CamSpec::new(family, 5)
        });
        for w in points[1..].windows(3) {
            assert!(turn_deg(w[0], w[1], w[2]) < 15.0, "{family:?}");
        }
    }
}

#[test]
fn segment_lengths_span_a_factor_of_five() {
    for family in [Family::Raster, Family::Contour] {
        for seed in 1..=6 {
            let spec = CamSpec {
                blocks_hint: 1000,
                ..CamSpec::new(family, seed)
            };
            let s = write_cam(&spec, &mut io::sink()).unwrap();
            let span = s.max_segment_mm / s.min_segment_mm;
            assert!(span >= 5.0, "{family:?} seed {seed}: {s:?}");
        }
    }
}

#[test]
fn constant_step_steps_evenly_in_x() {
    let points = cam_points_mm(&small(Family::ConstantStep, 1));
    for w in points.windows(2) {
        assert!((w[1][0] - w[0][0] - 0.05).abs() < 1e-9);
    }
}

#[test]
fn raster_passes_are_similar() {
    // Z along the first two passes (the second runs backwards) at the same X.
    for seed in 1..=8 {
        let path = families::build(&small(Family::Raster, seed));
        let pass = |piece: usize| -> Vec<[f64; 3]> {
            let p = &path.pieces[piece];
            (0..=100).map(|k| (p.at)(k as f64 / 100.0)).collect()
        };
        let (a, mut b) = (pass(0), pass(2));
        b.reverse();
        let stepover = b[0][1] - a[0][1];
        assert!((0.2..=1.0).contains(&stepover), "{stepover}");
        for (p, q) in a.iter().zip(&b) {
            assert!((p[0] - q[0]).abs() < 1e-9);
            // The surface is no steeper than 45 degrees across the passes.
            assert!((p[2] - q[2]).abs() < stepover, "seed {seed}: {p:?} {q:?}");
        }
    }
}

#[test]
fn invalid_specs_are_refused() {
    let ok = small(Family::Raster, 1);
    assert!(ok.validate().is_ok());
    for bad in [
        CamSpec {
            chord_tolerance_mm: 0.0,
            ..ok
        },
        CamSpec {
            feed_mm_per_min: f64::NAN,
            ..ok
        },
        CamSpec {
            max_segment_mm: -1.0,
            ..ok
        },
        CamSpec {
            blocks_hint: 0,
            ..ok
        },
    ] {
        let e = write_cam(&bad, &mut Vec::new()).unwrap_err();
        assert_eq!(e.kind(), io::ErrorKind::InvalidInput);
    }
}

/// The curvature of the circle through three points, 1/mm.
fn circle_curvature(a: [f64; 3], b: [f64; 3], c: [f64; 3]) -> f64 {
    let (ab, bc, ca) = (dist(a, b), dist(b, c), dist(c, a));
    let u = [b[0] - a[0], b[1] - a[1], b[2] - a[2]];
    let v = [c[0] - a[0], c[1] - a[1], c[2] - a[2]];
    let cross = [
        u[1] * v[2] - u[2] * v[1],
        u[2] * v[0] - u[0] * v[2],
        u[0] * v[1] - u[1] * v[0],
    ];
    2.0 * dist(cross, [0.0; 3]) / (ab * bc * ca)
}

/// The true curve of every family passes through the programmed points, keeps within the
/// chord tolerance of each block's chord, and carries its own curvature: the curvature of the
/// circle through a point and its neighbours agrees within 1 % (+ 0.0001 /mm).
#[test]
fn the_true_curve_runs_through_the_points_within_the_chords_with_its_curvature() {
    let per_block = 16;
    for family in Family::ALL {
        for seed in 1..=2 {
            let spec = small(family, seed);
            let points = cam_points_mm(&spec);
            let curve = cam_curve_mm(&spec, per_block);
            assert_eq!(curve.len(), 1 + per_block * (points.len() - 1));
            let mut worst_curvature = 0.0f64;
            for (i, c) in curve.iter().enumerate() {
                let block = i.div_ceil(per_block);
                assert_eq!(c.block, block, "{family:?} seed {seed}");
                if i % per_block == 0 {
                    assert!(dist(c.p, points[block]) < 1e-9, "{family:?} seed {seed}");
                    continue;
                }
                let chord = segment_distance(c.p, points[block - 1], points[block]);
                assert!(
                    chord <= spec.chord_tolerance_mm,
                    "{family:?} seed {seed}: {chord}"
                );
                let neighbours_on_one_piece = !c.piece_start && !curve[i + 1].piece_start;
                if neighbours_on_one_piece {
                    let three = circle_curvature(curve[i - 1].p, c.p, curve[i + 1].p);
                    let error = (three - c.curvature_per_mm).abs();
                    worst_curvature = worst_curvature.max(error / (c.curvature_per_mm + 0.01));
                }
            }
            assert!(
                worst_curvature < 0.01,
                "{family:?} seed {seed}: {worst_curvature}"
            );
        }
    }
}
