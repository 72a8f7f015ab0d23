//! The campaign's known failures.

/// Seeds of `0..10_000` that fail today, with the failure and its kind; skipped by the
/// campaign runs. "(with controls)": the plan without the case's overrides and holds passes.
/// Remove a seed when `known_failures_still_fail` reports it passing; each kind is kept shrunk
/// as a regression test in `campaign.rs`.
pub const KNOWN_FAILURES: &[(u64, &str)] = &[];
