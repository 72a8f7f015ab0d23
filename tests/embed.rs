//! `examples/embed.rs` runs and its output shows what it claims: the square at 50 mm/s, the
//! override halving the speed, the end exactly at the start point on the last line.

#[path = "../examples/embed.rs"]
#[allow(dead_code)] // its `main`
mod embed;

/// One printed setpoint.
struct Row {
    t_s: f64,
    x_mm: f64,
    y_mm: f64,
    v_mm_s: f64,
    line: u32,
}

fn parse(text: &str) -> (Vec<Row>, usize) {
    let mut rows = Vec::new();
    let mut override_at = None;
    for l in text.lines().skip(1) {
        if l.contains("feed override 50 %") {
            override_at = Some(rows.len());
            continue;
        }
        if l.starts_with("end at") {
            continue;
        }
        let f: Vec<f64> = l.split_whitespace().map(|w| w.parse().unwrap()).collect();
        assert_eq!(f.len(), 5, "{l}");
        rows.push(Row {
            t_s: f[0],
            x_mm: f[1],
            y_mm: f[2],
            v_mm_s: f[3],
            line: f[4] as u32,
        });
    }
    (rows, override_at.expect("the override is announced"))
}

#[test]
fn the_embedding_example_runs_the_square_and_obeys_the_override() {
    let mut out = Vec::new();
    embed::run(&mut out).unwrap();
    let text = String::from_utf8(out).unwrap();
    let (rows, override_at) = parse(&text);
    assert!(text.starts_with("     t s      x mm      y mm    v mm/s  line\n"));
    // Every 0.25 s, then the end.
    for (i, r) in rows[..rows.len() - 1].iter().enumerate() {
        assert!(
            (r.t_s - 0.25 * i as f64).abs() < 1e-9,
            "row {i} at {}",
            r.t_s
        );
    }
    // F3000 = 50 mm/s before the override (at 1 s), never more than 25 mm/s a little after.
    assert!((rows[0].t_s, rows[0].v_mm_s) == (0.0, 0.0));
    assert_eq!(override_at, 5, "the override comes after the row at 1 s");
    assert!(rows[1..override_at].iter().all(|r| r.v_mm_s <= 50.0 + 1e-9));
    assert!(rows[1..4].iter().all(|r| (r.v_mm_s - 50.0).abs() < 1e-9));
    assert!(
        rows[override_at + 1..]
            .iter()
            .all(|r| r.v_mm_s <= 25.0 + 1e-9)
    );
    assert!(rows.iter().any(|r| (r.v_mm_s - 25.0).abs() < 1e-9));
    // Ends at rest exactly at the start, on the last move's line, after about 4.9 s
    // (160 mm, half of it at half the speed).
    let end = rows.last().unwrap();
    assert_eq!(
        (end.x_mm, end.y_mm, end.v_mm_s, end.line),
        (0.0, 0.0, 0.0, 6)
    );
    assert!(end.t_s > 4.7 && end.t_s < 5.1, "ends at {}", end.t_s);
    let last_line = text.lines().last().unwrap();
    assert!(last_line.starts_with("end at ") && last_line.ends_with(", line 6"));
}
