//! Motion-synchronised I/O end to end: `contour simulate --events`, the embedding kernel
//! (streamed planning and the real-time sampler) and `contour run` with `contour axis-sim`
//! over iceoryx2 give the same events at the same cycles.

mod common;

use common::{Ran, contour, temp};
use contour::machine::Machine;
use contour::{FLAG_IO, Kernel};

const PROGRAM: &str = "gcode-samples/sync-io.ngc";
const MACHINE: &str = "gcode-samples/machines/laser-io.toml";

/// `simulate --events` of the sample on `machine`: the rows, without the header.
fn simulated(machine: &str) -> Vec<Vec<String>> {
    let events = temp(&format!("{}.csv", machine.replace('/', "_")));
    let Ran {
        code,
        stdout: out,
        stderr: err,
    } = contour(&[
        "simulate",
        PROGRAM,
        "--machine",
        machine,
        "--verify",
        "--events",
        &events,
    ]);
    assert_eq!(code, 0, "{out}\n{err}");
    let text = std::fs::read_to_string(&events).unwrap();
    let mut lines = text.lines();
    assert_eq!(lines.next(), Some("k,t_s,line,code,kind,channel,value,q"));
    lines
        .map(|l| l.split(',').map(str::to_owned).collect())
        .collect()
}

#[test]
fn the_sample_switches_its_outputs_where_the_cuts_start_and_end() {
    let rows = simulated(MACHINE);
    let codes: Vec<&str> = rows.iter().map(|r| r[3].as_str()).collect();
    assert_eq!(
        codes,
        [
            "M66", "M67", "M62", "M65", "M101", "M67", "M62", "M65", "M101", "M68"
        ]
    );
    // The clamp closes at 0.5 s: the wait ends there with the level 0.
    let wait = &rows[0];
    assert_eq!((wait[4].as_str(), wait[6].as_str()), ("din", "0"));
    let k_wait: u64 = wait[0].parse().unwrap();
    assert_eq!(k_wait, 4000, "0.5 s at 125 us");
    // M67 rides on the next move, the rapid that leaves after the wait; M62 on the first
    // cut's first move, after the rapid; M65 and M101 where the cut ends.
    let k = |i: usize| rows[i][0].parse::<u64>().unwrap();
    assert_eq!(k(1), k_wait, "{rows:?}");
    assert!(k(2) > k(1) && k(3) > k(2) && k(3) == k(4), "{rows:?}");
    assert_eq!((rows[2][2].as_str(), rows[2][6].as_str()), ("12", "1"));
    assert_eq!((rows[3][2].as_str(), rows[3][6].as_str()), ("17", "0"));
    assert_eq!((rows[4][6].as_str(), rows[4][7].as_str()), ("1", "2.5"));
    // On the built-in machine every input reads 0: no wait, the same events 0.5 s earlier
    // (to a cycle: the times after the wait are shifted by 0.5 s in floating point).
    let plain = simulated("gcode-samples/machines/default.toml");
    assert_eq!(plain.len(), rows.len());
    assert_eq!(plain[0][0], "0");
    for (a, b) in rows.iter().zip(&plain).skip(1) {
        assert_eq!(a[2..], b[2..]);
        let (ka, kb): (i64, i64) = (a[0].parse().unwrap(), b[0].parse().unwrap());
        assert!((ka - kb - 4000).abs() <= 1, "{a:?} {b:?}");
    }
}

#[test]
fn the_kernel_reports_the_events_at_the_cycles_simulate_gives() {
    let machine = Machine::load(MACHINE).unwrap();
    let (mut kernel, mut cycle) = Kernel::new(&machine, 64).unwrap();
    kernel
        .push_program(std::fs::read(PROGRAM).unwrap(), None)
        .unwrap();
    kernel.finish();
    let mut got = Vec::new();
    let mut k = 0;
    loop {
        kernel.plan_ahead().unwrap();
        if kernel.motion_cycles().is_some_and(|n| k >= n) {
            break;
        }
        let out = cycle.step(k);
        assert_eq!(out.flags & FLAG_IO != 0, !cycle.io_events().is_empty());
        for e in cycle.io_events() {
            got.push(format!("{k},M{},{},{}", e.code, e.channel, e.line));
        }
        k += 1;
    }
    let want: Vec<String> = simulated(MACHINE)
        .iter()
        .map(|r| format!("{},{},{},{}", r[0], r[3], r[5], r[2]))
        .collect();
    assert_eq!(got, want);
}

#[test]
fn axis_sim_receives_the_events_over_iceoryx2_with_their_setpoints() {
    let Ran {
        code,
        stdout: out,
        stderr: err,
    } = contour(&["run", PROGRAM, "--machine", MACHINE, "--json"]);
    assert_eq!(code, 0, "{out}\n{err}");
    let v: serde_json::Value = serde_json::from_str(out.trim()).unwrap();
    let a = &v["axis_sim"];
    assert_eq!(a["ok"], true, "{a}");
    let received = a["io_events"].as_array().unwrap();
    let rows = simulated(MACHINE);
    assert_eq!(received.len(), rows.len(), "{a}");
    for (e, r) in received.iter().zip(&rows) {
        assert_eq!(e["seq"].as_u64().unwrap().to_string(), r[0], "{e}");
        assert_eq!(e["code"], r[3].as_str());
        assert_eq!(e["kind"], r[4].as_str());
        assert_eq!(e["channel"].as_u64().unwrap().to_string(), r[5]);
        assert_eq!(e["line"].as_u64().unwrap().to_string(), r[2]);
        let t: f64 = r[1].parse().unwrap();
        assert!((e["t_s"].as_f64().unwrap() - t).abs() < 1e-9, "{e}");
    }
    // Beam off, power 0 at the end.
    assert_eq!(a["outputs"]["digital"]["0"], 0.0, "{a}");
    assert_eq!(a["outputs"]["analog"]["0"], 0.0, "{a}");
    // Each event is one more loan on the real-time thread's pool, never the system's.
    let alloc = &v["alloc"];
    let cycles = v["cycles"].as_u64().unwrap();
    assert_eq!(
        alloc["pool_allocations"].as_u64(),
        Some(cycles + rows.len() as u64),
        "{alloc}"
    );
    assert_eq!(alloc["fallbacks"], 0, "{alloc}");
}
