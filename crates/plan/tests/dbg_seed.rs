//! temporary
#[allow(dead_code, missing_docs)]
#[path = "campaign/run.rs"]
mod campaign_run;
use contour_plan::offline::plan_all;

#[test]
#[ignore]
fn dump() {
    let prog = std::fs::read_to_string(std::env::var("P").unwrap()).unwrap();
    let machine = contour_machine::Machine::load(std::env::var("M").unwrap()).unwrap();
    let m = campaign_run::machine_limits(&machine);
    let (_, inputs) = campaign_run::read(&prog, &machine).unwrap();
    let o = plan_all(inputs, m, 1000).unwrap();
    println!("recoveries {:?}", o.stats.recovery_times_s);
}
