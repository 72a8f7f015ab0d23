//! The campaign's known failures.

/// Seeds that fail today (every failure of seeds `0..10_000`; of `10_000..30_000`, those
/// that failed before the planner's last changes and still do), with the failure and its
/// kind; skipped by the campaign runs. "(with controls)": the plan without the case's
/// overrides and holds passes. The planner is being fixed: remove a seed when
/// `known_failures_still_fail` reports it passing. Each kind is kept shrunk as a regression
/// test in `campaign.rs`.
pub const KNOWN_FAILURES: &[(u64, &str)] = &[
    (
        5615,
        "acceleration Y 4.998 x: BRISK: recovery braking overruns a stop",
    ),
    (
        10671,
        "acceleration X 2.328 x: BRISK: recovery braking overruns a stop",
    ),
    (
        21058,
        "acceleration Z 3.142 x: BRISK: recovery braking overruns a stop",
    ),
    (
        24608,
        "acceleration Y 1.179 x: BRISK: recovery braking overruns a stop",
    ),
];
