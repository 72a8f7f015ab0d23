#![allow(missing_docs, dead_code, unused)]
#[path = "campaign/run.rs"]
mod run;
use contour_samples::campaign::case;
#[test]
#[ignore]
fn dbg() {
    for seed in [
        1209u64, 1275, 2604, 2627, 3685, 4045, 4508, 5250, 5297, 5615, 8882, 9309,
    ] {
        let c = case(seed);
        println!(
            "{seed}: {:?}",
            run::check_caught(&c.program, &c.machine, &c.controls).map(|p| p.duration_s)
        );
    }
}
