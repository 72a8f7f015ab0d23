//! Evaluation never allocates: a counting global allocator (this test binary
//! only) sees no allocation while curves are evaluated.

mod common;

use std::alloc::{GlobalAlloc, Layout, System};
use std::sync::atomic::{AtomicUsize, Ordering};

use common::{Rng, random_nurbs};
use contour_geom::{Arc, Cursor, Curve, Line, Parametric, frame, s_derivs};

struct Counting;

static ALLOCATIONS: AtomicUsize = AtomicUsize::new(0);

// SAFETY: every call forwards to the system allocator unchanged; the count is an atomic.
unsafe impl GlobalAlloc for Counting {
    unsafe fn alloc(&self, layout: Layout) -> *mut u8 {
        ALLOCATIONS.fetch_add(1, Ordering::SeqCst);
        // SAFETY: forwarded unchanged to the system allocator.
        unsafe { System.alloc(layout) }
    }
    unsafe fn dealloc(&self, ptr: *mut u8, layout: Layout) {
        // SAFETY: forwarded unchanged to the system allocator.
        unsafe { System.dealloc(ptr, layout) }
    }
    unsafe fn realloc(&self, ptr: *mut u8, layout: Layout, new_size: usize) -> *mut u8 {
        ALLOCATIONS.fetch_add(1, Ordering::SeqCst);
        // SAFETY: forwarded unchanged to the system allocator.
        unsafe { System.realloc(ptr, layout, new_size) }
    }
}

#[global_allocator]
static GLOBAL: Counting = Counting;

#[test]
fn evaluation_does_not_allocate() {
    // Building allocates (and must: it is counted, proving the counter works).
    let before = ALLOCATIONS.load(Ordering::SeqCst);
    let mut rng = Rng::new(9);
    let mut curves: Vec<Curve> = (0..8)
        .map(|_| Curve::from(random_nurbs(&mut rng, (1, 7), 6, true)))
        .collect();
    curves.push(Curve::from(
        Line::new([0.0; 6], [1.0, 2.0, 3.0, 4.0, 5.0, 6.0]).unwrap(),
    ));
    let start = [5.0, 0.0, 0.0, 0.0, 0.0, 0.0];
    let end = [0.0, 5.01, 2.0, 0.0, 0.0, 0.0];
    curves.push(Curve::from(
        Arc::new(start, end, [0.0; 3], [0.0, 0.0, 1.0], 2, 0.1).unwrap(),
    ));
    assert!(ALLOCATIONS.load(Ordering::SeqCst) > before);

    let mut acc = 0.0;
    let before = ALLOCATIONS.load(Ordering::SeqCst);
    for c in &curves {
        let g = c.geometry();
        let (a, b) = g.domain();
        let mut cursor = Cursor::default();
        for k in 0..=500 {
            let t = k as f64 / 500.0;
            let u = a + (b - a) * t;
            let s = c.length() * t;
            acc += g.point(u)[0] + g.derivs(u).d3[1];
            acc += c.point_at_s(s)[2] + c.point_at_s_cursor(s, &mut cursor)[0];
            let d = c.derivs_at_s_cursor(s, &mut cursor);
            acc += d.d2[0] + c.derivs_at_s(s).d1[1] + s_derivs(&g.derivs(u)).d2[0];
            let f = frame(&d);
            acc += f.curvature + f.torsion + f.curvature_rate + c.curvature_at_s(s);
            acc += c.u_at_s(s) + c.s_at_u(u) + c.table().u_at_s(s).u;
            if let contour_geom::Geometry::Nurbs(n) = g {
                acc += n.eval(u)[0] + n.eval_derivs(u).d1[0];
            }
        }
        let bounds = c.axis_bounds(0.0, c.length());
        acc += bounds.d1[0] + bounds.d2[1];
        let cp = c.closest_point(&[1.0, 2.0, 3.0, 0.0, 0.0, 0.0]);
        acc += cp.distance;
    }
    let after = ALLOCATIONS.load(Ordering::SeqCst);
    assert!(acc.is_finite());
    assert_eq!(
        after - before,
        0,
        "evaluation allocated {} times",
        after - before
    );
}
