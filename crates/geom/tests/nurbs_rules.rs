//! The NURBS rules: each broken rule is named with the offending index, `Nurbs::new` reports
//! what `nurbs_rules::check` reports, and the knot rules agree with a second statement of
//! them (runs of equal knots).

use contour_geom::nurbs_rules::{check, check_knots};
use contour_geom::{GeomError, Nurbs, NurbsError};
use proptest::prelude::*;

fn points(n: usize) -> Vec<[f64; 6]> {
    (0..n)
        .map(|i| [i as f64, (i * i) as f64, 0.0, 0.0, 0.0, 0.0])
        .collect()
}

/// Degree, knots, weights and the rule broken, for four control points.
struct Case {
    degree: usize,
    knots: Vec<f64>,
    weights: Vec<f64>,
    error: NurbsError,
}

fn case(degree: usize, knots: &[f64], weights: &[f64], error: NurbsError) -> Case {
    Case {
        degree,
        knots: knots.to_vec(),
        weights: weights.to_vec(),
        error,
    }
}

#[test]
fn each_broken_rule_is_named_with_its_index() {
    use NurbsError::*;
    let good = [0.0, 0.0, 0.0, 0.5, 1.0, 1.0, 1.0];
    let w = [1.0; 4];
    assert!(Nurbs::new(2, good.to_vec(), points(4), w.to_vec()).is_ok());
    let cases = [
        case(0, &good, &w, Degree { degree: 0 }),
        case(8, &good, &w, Degree { degree: 8 }),
        case(
            4,
            &[0.0; 9],
            &w,
            TooFewPoints {
                points: 4,
                needed: 5,
            },
        ),
        case(
            2,
            &good[1..],
            &w,
            KnotCount {
                knots: 6,
                needed: 7,
            },
        ),
        case(
            2,
            &[0., 0., 0., f64::NAN, 1., 1., 1.],
            &w,
            KnotNotFinite { index: 3 },
        ),
        case(
            2,
            &[0., 0., 0., 0.7, 0.5, 1., 1.],
            &w,
            KnotDecreasing { index: 4 },
        ),
        case(
            2,
            &[0., 0., 0.2, 0.5, 1., 1., 1.],
            &w,
            NotClamped { index: 2 },
        ),
        case(
            2,
            &[0., 0., 0., 0.5, 0.8, 1., 1.],
            &w,
            NotClamped { index: 4 },
        ),
        // An end knot once too often: the run of 0 is four long for order 3.
        case(
            2,
            &[0., 0., 0., 0., 1., 1., 1.],
            &w,
            NotClamped { index: 3 },
        ),
        case(
            2,
            &[0., 0., 0., 1., 1., 1., 1.],
            &w,
            NotClamped { index: 3 },
        ),
        case(3, &[0.0; 8], &w, EmptyDomain),
        case(
            1,
            &[0., 0., 0.5, 0.5, 1., 1.],
            &w,
            KnotMultiplicity { index: 2, count: 2 },
        ),
        case(
            2,
            &good,
            &[1.0; 3],
            WeightCount {
                weights: 3,
                points: 4,
            },
        ),
        case(2, &good, &[1.0, 1.0, 0.0, 1.0], Weight { index: 2 }),
        case(
            2,
            &good,
            &[1.0, f64::INFINITY, 1.0, 1.0],
            Weight { index: 1 },
        ),
    ];
    for c in cases {
        let what = format!(
            "degree {} knots {:?} weights {:?}",
            c.degree, c.knots, c.weights
        );
        assert_eq!(
            check(c.degree, &c.knots, &points(4), &c.weights),
            Err(c.error),
            "{what}"
        );
        assert_eq!(
            Nurbs::new(c.degree, c.knots, points(4), c.weights).unwrap_err(),
            GeomError::Nurbs(c.error),
            "{what}"
        );
    }
    let mut bad = points(4);
    bad[3][4] = f64::NAN;
    assert_eq!(
        Nurbs::new(2, good.to_vec(), bad, w.to_vec()).unwrap_err(),
        GeomError::Nurbs(PointNotFinite { index: 3 })
    );
    assert_eq!(
        Nurbs::bezier(points(1), vec![1.0]).unwrap_err(),
        GeomError::Nurbs(TooFewPoints {
            points: 1,
            needed: 2
        })
    );
}

#[test]
fn interior_multiplicity_up_to_the_degree_is_allowed() {
    let knots = [0., 0., 0., 0.5, 0.5, 1., 1., 1.];
    assert_eq!(check_knots(2, &knots, 5), Ok(()));
    assert!(Nurbs::new(2, knots.to_vec(), points(5), vec![1.0; 5]).is_ok());
}

/// The knot rules stated a second way: the lengths of the runs of equal knots.
fn knots_valid_by_runs(degree: usize, knots: &[f64], points: usize) -> bool {
    let order = degree + 1;
    if !(1..=7).contains(&degree) || points < order || knots.len() != points + order {
        return false;
    }
    if knots.iter().any(|k| !k.is_finite()) || knots.windows(2).any(|w| w[1] < w[0]) {
        return false;
    }
    let mut runs = Vec::new();
    let mut i = 0;
    while i < knots.len() {
        let j = i + knots[i..].iter().take_while(|&&k| k == knots[i]).count();
        runs.push(j - i);
        i = j;
    }
    runs.len() >= 2
        && runs[0] == order
        && runs[runs.len() - 1] == order
        && runs[1..runs.len() - 1].iter().all(|&r| r <= degree)
}

/// Run lengths of a knot vector of `degree`: the ends mostly `degree + 1` long, the interior
/// runs up to one more than the degree.
fn runs_near_valid(degree: usize) -> impl Strategy<Value = Vec<usize>> {
    let order = degree + 1;
    let end = prop::sample::select(vec![
        order.saturating_sub(1).max(1),
        order,
        order,
        order + 1,
    ]);
    (end.clone(), prop::collection::vec(1..=order + 1, 0..5), end).prop_map(
        |(first, interior, last)| {
            let mut runs = vec![first];
            runs.extend(interior);
            runs.push(last);
            runs
        },
    )
}

proptest! {
    #[test]
    fn knot_rules_agree_with_runs(
        (degree, runs) in (0usize..9).prop_flat_map(|d| (Just(d), runs_near_valid(d))),
        extra in prop::sample::select(vec![-1isize, 0, 0, 0, 1]),
        broken in prop::option::weighted(0.2, (0usize..60, prop::sample::select(vec![-1.0, f64::NAN]))),
    ) {
        // Runs of equal knots 0, 1, 2, ... of those lengths, the point count mostly the one
        // that fits, and now and then a knot out of order or not finite.
        let mut knots: Vec<f64> = runs
            .iter()
            .enumerate()
            .flat_map(|(value, &len)| std::iter::repeat_n(value as f64, len))
            .collect();
        if let Some((at, value)) = broken {
            let at = at % knots.len();
            knots[at] = value;
        }
        let points = (knots.len() as isize - degree as isize - 1 + extra).max(1) as usize;
        let by_rules = check_knots(degree, &knots, points);
        prop_assert_eq!(by_rules.is_ok(), knots_valid_by_runs(degree, &knots, points), "{:?}", by_rules);
        if let Err(NurbsError::KnotDecreasing { index }) = by_rules {
            prop_assert!(knots[index] < knots[index - 1]);
        }
        if let Err(NurbsError::KnotNotFinite { index }) = by_rules {
            prop_assert!(!knots[index].is_finite());
        }
        if let Err(NurbsError::KnotMultiplicity { index, count }) = by_rules {
            prop_assert!(count > degree);
            prop_assert!(knots[index..index + count].iter().all(|&v| v == knots[index]));
        }
    }
}
