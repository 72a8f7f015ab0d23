//! The I/O events file (`simulate --events`, `axis-sim --events`): one row per event, in order,
//! with the cycle whose setpoint it takes effect at.
//!
//! `k,t_s,line,code,kind,channel,value,q`: `k` the cycle, `t_s = k·T`, `line` the source
//! line, `code` the M code (`M62`...), `kind` one of `dout`, `aout`, `din`, `ain`, `user`,
//! `channel` the output or input number, `value` the level or value set, the wait's result
//! (-1 on timeout) or a user M code's P, `q` a user M code's Q. An absent P or Q is empty.

use contour_plan::io::IoEvent;
use std::io::{self, Write};

/// The header row.
pub(crate) const HEADER: &str = "k,t_s,line,code,kind,channel,value,q\n";

/// A number, empty when absent (NaN).
fn num(v: f64) -> String {
    if v.is_nan() {
        String::new()
    } else {
        format!("{v}")
    }
}

/// One row for event `e` at cycle `k` of period `period_s`.
pub(crate) fn row(k: u64, period_s: f64, e: &IoEvent) -> String {
    let t = k as f64 * period_s;
    format!(
        "{k},{t},{},M{},{},{},{},{}\n",
        e.line,
        e.code,
        e.kind.name(),
        e.channel,
        num(e.value),
        num(e.q)
    )
}

/// Writes the header and every event.
pub(crate) fn write_all(
    out: &mut impl Write,
    events: &[(u64, IoEvent)],
    period_s: f64,
) -> io::Result<()> {
    out.write_all(HEADER.as_bytes())?;
    for (k, e) in events {
        out.write_all(row(*k, period_s, e).as_bytes())?;
    }
    out.flush()
}
