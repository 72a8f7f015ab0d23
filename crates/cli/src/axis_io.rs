//! What `contour axis-sim` does with the I/O events it receives: a log with the setpoint
//! `seq` and time of each, and the state of every output at the end.

use contour_ipc::{IO_ANALOG_OUT, IO_ANALOG_READ, IO_DIGITAL_OUT, IO_DIGITAL_WAIT, IoEvent};
use serde_json::{Map, Value, json};
use std::collections::BTreeMap;

/// The events of one program.
#[derive(Debug, Default)]
pub(crate) struct IoLog {
    events: Vec<IoEvent>,
    /// Digital and analog outputs by channel: the last value set.
    digital: BTreeMap<u32, f64>,
    analog: BTreeMap<u32, f64>,
}

/// The name of a kind, as in `simulate --events`.
fn kind_name(kind: u8) -> &'static str {
    match kind {
        IO_DIGITAL_OUT => "dout",
        IO_ANALOG_OUT => "aout",
        IO_DIGITAL_WAIT => "din",
        IO_ANALOG_READ => "ain",
        _ => "user",
    }
}

/// A number, `null` when absent (NaN).
fn opt(v: f64) -> Value {
    if v.is_nan() { Value::Null } else { json!(v) }
}

impl IoLog {
    /// Takes one received event.
    pub(crate) fn receive(&mut self, e: IoEvent) {
        match e.kind {
            IO_DIGITAL_OUT => {
                self.digital.insert(e.channel, e.value);
            }
            IO_ANALOG_OUT => {
                self.analog.insert(e.channel, e.value);
            }
            _ => {}
        }
        self.events.push(e);
    }

    /// Events received.
    pub(crate) fn len(&self) -> usize {
        self.events.len()
    }

    /// The log as JSON: `io_events` (each with `seq`, `t_s`, `line`, `code`, `kind`,
    /// `channel`, `value`, `q`) and `outputs` (`digital` and `analog`: channel → value).
    pub(crate) fn to_json(&self) -> (Value, Value) {
        let events = self
            .events
            .iter()
            .map(|e| {
                json!({
                    "seq": e.seq,
                    "t_s": e.t_ns as f64 * 1e-9,
                    "line": e.line,
                    "code": format!("M{}", e.code),
                    "kind": kind_name(e.kind),
                    "channel": e.channel,
                    "value": opt(e.value),
                    "q": opt(e.q),
                })
            })
            .collect();
        let table = |m: &BTreeMap<u32, f64>| -> Map<String, Value> {
            m.iter().map(|(c, v)| (c.to_string(), json!(v))).collect()
        };
        let outputs = json!({ "digital": table(&self.digital), "analog": table(&self.analog) });
        (Value::Array(events), outputs)
    }
}
