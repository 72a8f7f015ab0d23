//! The campaign's known failures.

/// Seeds that fail today (all the failures of seeds `0..30_000`), with the failure and its
/// kind; skipped by the campaign runs. "(with controls)": the plan without the case's
/// overrides and holds passes. The planner is being fixed: remove a seed when
/// `known_failures_still_fail` reports it passing. Each kind is kept shrunk as a regression
/// test in `campaign.rs`.
pub const KNOWN_FAILURES: &[(u64, &str)] = &[
    (598, "jerk Y 150 x: recovery braking overruns a stop"),
    (1484, "jerk Y 1.020 x: jerk over the limit on a NURBS"),
    (
        1631,
        "jerk X 8388 x: override change braking for a corner, passed at speed (with controls)",
    ),
    (
        2130,
        "jerk Z 874 x: override change braking for a corner, passed at speed (with controls)",
    ),
    (
        2612,
        "jerk Z 845 x: override change braking for a corner, passed at speed (with controls)",
    ),
    (
        2666,
        "jerk Z 790 x: override change braking for a corner, passed at speed (with controls)",
    ),
    (
        2778,
        "jerk Y 6608 x: override change braking for a corner, passed at speed (with controls)",
    ),
    (3017, "jerk Y 311 x: recovery braking overruns a stop"),
    (
        3132,
        "jerk Z 2112 x: override change braking for a corner, passed at speed (with controls)",
    ),
    (
        3626,
        "jerk Y 2336 x: override change braking for a corner, passed at speed (with controls)",
    ),
    (
        3633,
        "jerk Y under Pos 1.048 x: jerk over the limit on a NURBS",
    ),
    (
        3685,
        "jerk Y 1.573 x: override change or hold on short lines (with controls)",
    ),
    (3735, "never ends: resume during a hold's braking"),
    (
        3968,
        "jerk X 5178 x: override change braking for a corner, passed at speed (with controls)",
    ),
    (4045, "jerk X 1.115 x: jerk over the limit on a NURBS"),
    (
        4231,
        "jerk Y 914 x: override change braking for a corner, passed at speed (with controls)",
    ),
    (
        4390,
        "jerk X 1580 x: override change braking for a corner, passed at speed (with controls)",
    ),
    (4508, "jerk Y 1.051 x: jerk over the limit on a NURBS"),
    (
        4646,
        "jerk Y 557 x: override change braking for a corner, passed at speed (with controls)",
    ),
    (
        5267,
        "jerk X 595 x: override change braking for a corner, passed at speed (with controls)",
    ),
    (
        5465,
        "jerk Z 456 x: recovery braking overruns a stop (with controls)",
    ),
    (
        5615,
        "acceleration Y 4.998 x: BRISK: recovery braking overruns a stop",
    ),
    (
        5691,
        "jerk Z 1707 x: override change braking for a corner, passed at speed (with controls)",
    ),
    (
        6451,
        "jerk X 8620 x: override change braking for a corner, passed at speed (with controls)",
    ),
    (
        6517,
        "jerk X 18755 x: override change braking for a corner, passed at speed (with controls)",
    ),
    (
        6578,
        "jerk Y 908 x: override change braking for a corner, passed at speed (with controls)",
    ),
    (6939, "jerk Y 690 x: recovery braking overruns a stop"),
    (
        6983,
        "jerk X under Rough 1.161 x: jerk over the limit on a NURBS",
    ),
    (
        7324,
        "jerk Y 11994 x: recovery braking overruns a stop (with controls)",
    ),
    (
        7346,
        "jerk X 10792 x: override change braking for a corner, passed at speed (with controls)",
    ),
    (
        8027,
        "jerk Z 1323 x: override change braking for a corner, passed at speed (with controls)",
    ),
    (
        8576,
        "jerk Y 1402 x: override change braking for a corner, passed at speed (with controls)",
    ),
    (
        8882,
        "jerk X 920 x: recovery braking overruns a stop (with controls)",
    ),
    (
        9309,
        "jerk Y 1.135 x: override change or hold on short lines (with controls)",
    ),
    (
        9797,
        "jerk Y under Finish 1.056 x: jerk over the limit on a NURBS",
    ),
    (
        9883,
        "jerk Y 173 x: override change or hold on short lines (with controls)",
    ),
    (
        10418,
        "jerk Y 1792 x: override change braking for a corner, passed at speed (with controls)",
    ),
    (
        10660,
        "jerk Z 3615 x: override change braking for a corner, passed at speed (with controls)",
    ),
    (
        10671,
        "acceleration X 2.328 x: BRISK: recovery braking overruns a stop",
    ),
    (10962, "jerk X 1.035 x: jerk over the limit on a NURBS"),
    (
        11048,
        "jerk Z 1070 x: override change braking for a corner, passed at speed (with controls)",
    ),
    (
        11482,
        "jerk Z 1030 x: override change braking for a corner, passed at speed (with controls)",
    ),
    (
        11483,
        "jerk X 7086 x: override change braking for a corner, passed at speed (with controls)",
    ),
    (
        11715,
        "jerk X 12876 x: recovery braking overruns a stop (with controls)",
    ),
    (12373, "jerk X 92 x: recovery braking overruns a stop"),
    (
        12453,
        "jerk X under Finish 1.018 x: jerk over the limit on a NURBS",
    ),
    (
        12735,
        "jerk X 1889 x: override change braking for a corner, passed at speed (with controls)",
    ),
    (
        12782,
        "jerk X 16555 x: override change braking for a corner, passed at speed (with controls)",
    ),
    (
        13221,
        "jerk Y 3178 x: override change braking for a corner, passed at speed (with controls)",
    ),
    (
        13258,
        "jerk Y 5402 x: recovery braking overruns a stop (with controls)",
    ),
    (
        13287,
        "jerk Y 4207 x: override change braking for a corner, passed at speed (with controls)",
    ),
    (13508, "jerk X 2.130 x: jerk over the limit on a NURBS"),
    (
        14166,
        "jerk Y 2667 x: override change braking for a corner, passed at speed (with controls)",
    ),
    (
        14460,
        "jerk Z 1597 x: override change braking for a corner, passed at speed (with controls)",
    ),
    (
        14633,
        "jerk X 2658 x: override change braking for a corner, passed at speed (with controls)",
    ),
    (
        14901,
        "jerk X 4819 x: override change braking for a corner, passed at speed (with controls)",
    ),
    (
        15382,
        "jerk X 6811 x: recovery braking overruns a stop (with controls)",
    ),
    (
        15435,
        "jerk X 532 x: override change braking for a corner, passed at speed (with controls)",
    ),
    (15615, "jerk X 1.096 x: jerk over the limit on a NURBS"),
    (
        15719,
        "jerk Z 2754 x: recovery braking overruns a stop (with controls)",
    ),
    (15990, "jerk Y 881 x: recovery braking overruns a stop"),
    (
        16090,
        "jerk Z 2716 x: override change braking for a corner, passed at speed (with controls)",
    ),
    (
        16530,
        "jerk X 24116 x: override change braking for a corner, passed at speed (with controls)",
    ),
    (16851, "jerk X 39 x: corner after a curve passed at speed"),
    (
        16919,
        "jerk Y 392 x: override change or hold on short lines (with controls)",
    ),
    (17561, "jerk X 1.043 x: jerk over the limit on a NURBS"),
    (17908, "jerk Y 5631 x: recovery braking overruns a stop"),
    (
        18766,
        "jerk Y 356 x: override change braking for a corner, passed at speed (with controls)",
    ),
    (18950, "jerk X 4612 x: corner after a curve passed at speed"),
    (
        19200,
        "jerk X 572 x: override change braking for a corner, passed at speed (with controls)",
    ),
    (
        20323,
        "jerk Z 2730 x: override change braking for a corner, passed at speed (with controls)",
    ),
    (
        20344,
        "jerk Y 4211 x: override change braking for a corner, passed at speed (with controls)",
    ),
    (
        21058,
        "acceleration Z 3.142 x: BRISK: recovery braking overruns a stop",
    ),
    (21627, "jerk Y 1913 x: recovery braking overruns a stop"),
    (
        21774,
        "jerk Y 200 x: override change braking for a corner, passed at speed (with controls)",
    ),
    (
        21994,
        "jerk X 2484 x: recovery braking overruns a stop (with controls)",
    ),
    (
        22197,
        "jerk Z 704 x: override change braking for a corner, passed at speed (with controls)",
    ),
    (
        22802,
        "jerk X 3895 x: override change braking for a corner, passed at speed (with controls)",
    ),
    (22938, "jerk Y 1.099 x: jerk over the limit on a NURBS"),
    (
        23439,
        "jerk X 5740 x: override change braking for a corner, passed at speed (with controls)",
    ),
    (24067, "jerk Y 1.036 x: jerk over the limit on lines"),
    (24299, "jerk Y 43 x: recovery braking overruns a stop"),
    (
        24345,
        "jerk Z 39 x: recovery braking overruns a stop (with controls)",
    ),
    (
        24608,
        "acceleration Y 1.179 x: BRISK: recovery braking overruns a stop",
    ),
    (25107, "jerk X 1.012 x: jerk over the limit on a NURBS"),
    (25147, "jerk Y 1.025 x: jerk over the limit on a NURBS"),
    (
        25183,
        "jerk Z 1732 x: override change braking for a corner, passed at speed (with controls)",
    ),
    (25476, "jerk Z 285 x: recovery braking overruns a stop"),
    (
        25668,
        "acceleration X 1.025 x: BRISK: acceleration over the limit",
    ),
    (
        25900,
        "jerk X 4634 x: override change braking for a corner, passed at speed (with controls)",
    ),
    (
        26129,
        "jerk Z 15 x: override change or hold on short lines (with controls)",
    ),
    (
        26542,
        "jerk Y 9151 x: override change braking for a corner, passed at speed (with controls)",
    ),
    (
        26908,
        "jerk Z 4862 x: recovery braking overruns a stop (with controls)",
    ),
    (
        26931,
        "jerk Z 1395 x: recovery braking overruns a stop (with controls)",
    ),
    (
        27023,
        "jerk X 420 x: override change braking for a corner, passed at speed (with controls)",
    ),
    (
        27662,
        "jerk X 1529 x: override change braking for a corner, passed at speed (with controls)",
    ),
    (
        27677,
        "jerk Z 218 x: override change braking for a corner, passed at speed (with controls)",
    ),
    (
        27847,
        "jerk Y 1233 x: override change braking for a corner, passed at speed (with controls)",
    ),
    (28155, "jerk X 155 x: recovery braking overruns a stop"),
    (
        28281,
        "jerk Z 2140 x: override change braking for a corner, passed at speed (with controls)",
    ),
    (
        28346,
        "jerk X 4055 x: override change braking for a corner, passed at speed (with controls)",
    ),
    (28661, "jerk X 1.017 x: jerk over the limit on a NURBS"),
    (28784, "jerk X 125 x: recovery braking overruns a stop"),
    (
        29443,
        "jerk Y 2288 x: override change braking for a corner, passed at speed (with controls)",
    ),
];
