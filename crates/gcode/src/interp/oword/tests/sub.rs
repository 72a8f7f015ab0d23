//! Subroutines: calls, arguments, return values, scopes, recursion, files, M73.

use super::*;
use crate::command::{Event, SpindleDir};
use std::format;
use std::vec;

#[test]
fn call_sets_arguments_and_restores_them() {
    let r = ok(
        "G21 F600\n#1=7 #2=8 #3=9\no100 sub\nG1 X#1 Y#2 Z#3\n#1=100 #31=5\no100 endsub\n\
                o100 call [1] [2]\nG1 X#1 Y#2 Z#31\nM2\n",
    );
    let ends: Vec<[f64; 3]> = r
        .moves()
        .iter()
        .map(|m| [m.end[0], m.end[1], m.end[2]])
        .collect();
    // #3 keeps the caller's value inside; #1..#30 come back; #31 is shared.
    assert_eq!(ends, [[1.0, 2.0, 9.0], [7.0, 8.0, 5.0]]);
    // The moves carry the lines inside the subroutine.
    assert_eq!(r.lines(), [4, 8]);
}

#[test]
fn return_values() {
    let r = ok(
        "F600\no1 sub\no2 if [#1 GT 5]\no1 return [#1*2]\no2 endif\no1 endsub [3*4]\n\
                o1 call [10]\nG1 X#<_value> Y#<_value_returned>\no1 call [1]\nG1 X#<_value>\n\
                o3 sub\no3 endsub\no3 call\nG1 Y#<_value_returned>\nM2\n",
    );
    let ends: Vec<[f64; 2]> = r.moves().iter().map(|m| [m.end[0], m.end[1]]).collect();
    assert_eq!(ends, [[20.0, 1.0], [12.0, 1.0], [12.0, 0.0]]);
}

#[test]
fn local_names_are_local_and_underscore_names_global() {
    let r = ok(
        "F600\n#<x>=1 #<_g>=0\no1 sub\n#<x>=5 #<_g>=[#<_g>+1]\nG1 X#<x>\no1 endsub\n\
                o1 call\nG1 X#<x> Y#<_g>\nM2\n",
    );
    let ends: Vec<[f64; 2]> = r.moves().iter().map(|m| [m.end[0], m.end[1]]).collect();
    assert_eq!(ends, [[5.0, 0.0], [1.0, 1.0]]);
    // The caller's local names are not visible inside.
    let (line, code, _) = first_error("#<x>=1\no1 sub\nG0 X#<x>\no1 endsub\no1 call\nM2\n");
    assert_eq!((line, code), (3, Code::ParamUndefined));
}

#[test]
fn recursion_to_the_depth_limit() {
    // A countdown: each level moves once.
    let r = ok(
        "G21 F600\no<down> sub\no1 if [#1 GT 0]\nG1 X#1\no<down> call [#1-1]\no1 endif\n\
                o<down> endsub\no<down> call [9]\nM2\n",
    );
    assert_eq!(r.xs(), [9.0, 8.0, 7.0, 6.0, 5.0, 4.0, 3.0, 2.0, 1.0]);
    // One more level is an error at the call, and the program goes on.
    let r = run(
        "G21 F600\no<down> sub\no1 if [#1 GT 0]\nG1 X#1\no<down> call [#1-1]\n\
                 o1 endif\no<down> endsub\no<down> call [10]\nG1 X99\nM2\n",
    );
    assert_eq!(r.errors(), [(5, Code::FlowLimit)]);
    assert!(r.diags[0].message.contains("o<down>"), "{}", r.diags[0]);
    assert_eq!(r.xs().len(), 11);
    assert_eq!(r.xs().last(), Some(&99.0));
}

#[test]
fn loops_inside_subroutines_and_calls_inside_loops() {
    let r = ok(
        "G91 F600\no100 sub\no101 repeat [#1]\nG1 X1\no101 endrepeat\no100 endsub\n\
                o1 repeat [2]\no100 call [2]\nG1 Y1\no1 endrepeat\nM2\n",
    );
    assert_eq!(r.moves().len(), 6);
    assert_eq!(r.lines(), [4, 4, 9, 4, 4, 9]);
}

#[test]
fn same_control_labels_in_different_subroutines() {
    let r = ok(
        "F600\no1 sub\no10 if [1]\nG1 X1\no10 endif\no1 endsub\no2 sub\no10 if [1]\n\
                G1 X2\no10 endif\no2 endsub\no1 call\no2 call\nM2\n",
    );
    assert_eq!(r.xs(), [1.0, 2.0]);
}

#[test]
fn m73_restores_modal_state_on_return() {
    let r = ok(
        "G21 G90 F600 S1000 M3\no1 sub\nM73\nG20 G91 F10 S500 M4 M8\nG1 X1\no1 endsub\n\
                o1 call\nG1 X1\nM2\n",
    );
    let m = r.moves();
    // Inside: G20 G91 one inch at 10 in/min; after: mm, absolute, 600 mm/min.
    assert!((m[0].end[0] - 25.4).abs() < 1e-9);
    assert_eq!(m[1].end[0], 1.0);
    assert_eq!(m[1].feed, crate::command::Feed::Velocity(10.0));
    let events: Vec<&Event> = r
        .commands
        .iter()
        .filter_map(|c| match c {
            Command::Event { event, line: 6, .. } => Some(event),
            _ => None,
        })
        .collect();
    assert_eq!(
        events,
        [
            &Event::SpindleSpeed(1000.0),
            &Event::Spindle(SpindleDir::Clockwise),
            &Event::Coolant {
                mist: false,
                flood: false
            }
        ]
    );
    // Without M73 the changes stay.
    let r = ok("G21 G90 F600\no1 sub\nG91\no1 endsub\no1 call\nG1 X1\nG1 X1\nM2\n");
    assert_eq!(r.xs(), [1.0, 2.0]);
}

#[test]
fn subroutine_files_are_found_on_the_path() {
    let dir = std::env::temp_dir().join(format!("contour-oword-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    std::fs::write(
        dir.join("square.ngc"),
        "(a square of side #1)\no<square> sub\nG91 G1 X#1\nY#1\nX-#1\nY-#1\nG90\n\
         o<square> endsub\nM2\n",
    )
    .unwrap();
    std::fs::write(dir.join("broken.ngc"), "o<broken> sub\nG1 X1\n").unwrap();
    std::fs::write(dir.join("123.ngc"), "o123 sub\nG0 Z#1\no123 endsub\n").unwrap();
    std::fs::write(dir.join("other.ngc"), "o<else> sub\no<else> endsub\n").unwrap();
    let config = InterpConfig {
        subroutine_path: vec![
            String::from("/nonexistent"),
            dir.to_string_lossy().into_owned(),
        ],
        ..InterpConfig::default()
    };
    let r = run_with(
        Dialect::LinuxCnc,
        "F600\no<Square> call [2]\nG1 X5\no<square> call [1]\nM2\n",
        config.clone(),
    );
    assert!(r.diags.is_empty(), "{:?}", r.diags);
    assert_eq!(r.xs(), [2.0, 2.0, 0.0, 0.0, 5.0, 6.0, 6.0, 5.0, 5.0]);
    // Moves of a file subroutine carry the line of the call in the program.
    assert_eq!(r.lines(), [2, 2, 2, 2, 3, 4, 4, 4, 4]);
    let r = run_with(Dialect::LinuxCnc, "o123 call [4]\nM2\n", config.clone());
    assert!(r.diags.is_empty(), "{:?}", r.diags);
    assert_eq!(r.moves()[0].end[2], 4.0);
    let r = run_with(
        Dialect::LinuxCnc,
        "o<broken> call\no<missing> call\no<other> call\no<a.b> call\nM2\n",
        config,
    );
    assert_eq!(
        r.errors(),
        [
            (1, Code::ControlFlow),
            (2, Code::UndefinedSub),
            (3, Code::UndefinedSub),
            (4, Code::UndefinedSub)
        ],
        "{:?}",
        r.diags
    );
    assert!(
        r.diags[0].message.contains("broken.ngc:1:1:"),
        "{}",
        r.diags[0]
    );
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn a_missing_subroutine_is_looked_up_once() {
    // Called in a loop: one error (given once), the program goes on.
    let r = run("G91 F600\no1 repeat [3]\no<nope> call\nG1 X1\no1 endrepeat\nM2\n");
    assert_eq!(r.errors(), [(3, Code::UndefinedSub)]);
    assert_eq!(r.xs(), [1.0, 2.0, 3.0]);
}
