use super::*;
use proptest::prelude::*;

const LAYOUTS: [TraceLayout; 4] = [
    TraceLayout::new(false, false),
    TraceLayout::new(true, false),
    TraceLayout::new(false, true),
    TraceLayout::new(true, true),
];

/// `rows` written in `layout`, header first.
fn written(layout: TraceLayout, rows: &[TraceRow]) -> String {
    let mut text = String::from(layout.header());
    for r in rows {
        r.write(&mut text, layout).unwrap();
    }
    text
}

/// `r` with the columns `layout` leaves out set to 0.
fn in_layout(mut r: TraceRow, layout: TraceLayout) -> TraceRow {
    r.position[layout.axes()..].fill(0.0);
    if layout.following_error {
        r.following_error[layout.axes()..].fill(0.0);
    } else {
        r.following_error = [0.0; 6];
    }
    r
}

fn any_row() -> impl Strategy<Value = TraceRow> {
    let x = prop_oneof![
        any::<f64>().prop_filter("finite", |x| x.is_finite()),
        -1e3..1e3
    ];
    (
        0u64..100_000_000,
        prop::array::uniform6(x.clone()),
        x.clone(),
        any::<u32>(),
        prop::array::uniform6(x),
    )
        .prop_map(
            |(k, position, speed_mm_s, line, following_error)| TraceRow {
                t_s: k as f64 * 125e-6,
                position,
                speed_mm_s,
                line,
                following_error,
            },
        )
}

proptest! {
    /// Reading a written trace gives back every number bit for bit, in every layout.
    #[test]
    fn a_written_trace_reads_back_bit_for_bit(
        rows in prop::collection::vec(any_row(), 0..20),
        which in 0usize..4,
    ) {
        let layout = LAYOUTS[which];
        let want: Vec<TraceRow> = rows.iter().map(|r| in_layout(*r, layout)).collect();
        let trace = read_trace(written(layout, &rows).as_bytes()).unwrap();
        prop_assert_eq!(trace.layout, layout);
        prop_assert_eq!(trace.rows.len(), want.len());
        for (got, want) in trace.rows.iter().zip(&want) {
            let bits = |r: &TraceRow| {
                let mut b = vec![r.t_s.to_bits(), r.speed_mm_s.to_bits(), u64::from(r.line)];
                b.extend(r.position.iter().chain(&r.following_error).map(|x| x.to_bits()));
                b
            };
            prop_assert_eq!(bits(got), bits(want));
        }
    }
}

#[test]
fn the_simulate_row_is_the_contract() {
    let sample = Sample {
        position: [1.5, -0.0, 3.0, 90.0, 0.0, 0.0],
        velocity: [0.0; 6],
        acceleration: [0.0; 6],
        speed_mm_s: 0.1,
        line: 7,
    };
    let mut row = String::new();
    write_trace_row(&mut row, 0.000375, &sample, false).unwrap();
    assert_eq!(row, "0.000375,1.5,-0,3,0.1,7\n");
    row.clear();
    write_trace_row(&mut row, 0.0, &sample, true).unwrap();
    assert_eq!(row, "0,1.5,-0,3,90,0,0,0.1,7\n");
    assert_eq!(trace_header(false), "t,x,y,z,v,line\n");
    assert_eq!(trace_header(true), "t,x,y,z,a,b,c,v,line\n");
}

#[test]
fn each_header_names_its_layout_and_others_are_refused() {
    for layout in LAYOUTS {
        assert_eq!(TraceLayout::of_header(layout.header()), Some(layout));
        let n = layout.header().trim_end().split(',').count();
        assert_eq!(n, layout.columns());
    }
    assert_eq!(
        TraceLayout::of_header(" t, x,y,z ,v,line\r"),
        Some(LAYOUTS[0])
    );
    for bad in [
        "x,t,y,z,v,line",
        "t,x,y,z,v",
        "t,x,y,z,a,v,line",
        "",
        "t,x,y,z,v,line,ex",
    ] {
        assert_eq!(TraceLayout::of_header(bad), None, "{bad}");
        let e = TraceReader::new(format!("{bad}\n0,0,0,0,0,1\n").as_bytes())
            .err()
            .unwrap();
        assert_eq!(e.line, 1, "{bad}");
    }
    let e = TraceReader::new(&b""[..]).err().unwrap();
    assert_eq!(e.to_string(), "line 1: empty trace");
}

#[test]
fn a_malformed_row_is_an_error_at_its_line() {
    let read = |text: &str| read_trace(text.as_bytes()).unwrap_err();
    let e = read("t,x,y,z,v,line\n0,0,0,0,0,1\n0.001,1,zero,0,1,1\n");
    assert_eq!(e.to_string(), "line 3: 'zero' is not a number");
    let e = read("t,x,y,z,v,line\n0,0,0,0,0,1\n\n0.001,1,0,0,1\n");
    assert_eq!(e.to_string(), "line 4: 5 columns where the header has 6");
    let e = read("t,x,y,z,v,line\n0,0,0,0,0,-1\n");
    assert_eq!(e.to_string(), "line 2: '-1' is not a line number");
    let e = read("t,x,y,z,v,line,ex,ey,ez\n0,0,0,0,0,1,0,0,e\n");
    assert_eq!(e.to_string(), "line 2: 'e' is not a number");
}
