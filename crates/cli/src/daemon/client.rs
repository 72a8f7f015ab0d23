//! The daemon's clients: `contour send` streams a program and waits for its report,
//! `contour ctl` sends one control request.

use super::protocol::{END, MAX_LINE_BYTES, needs_dot};
use super::server::default_socket_path;
use crate::{EXIT_FAILED, EXIT_USAGE};
use contour_gcode::Diagnostic;
use contour_gcode::diag::{Code, Span};
use serde_json::Value;
use std::fs::File;
use std::io::{self, BufRead, BufReader, BufWriter, Read, Write};
use std::os::unix::net::UnixStream;
use std::path::{Path, PathBuf};

/// What `contour ctl` asks for.
#[derive(clap::Subcommand, Debug, Clone)]
pub enum CtlAction {
    /// Feed override in percent, 0 to 200.
    Override {
        /// The override, percent.
        #[arg(allow_hyphen_values = true)]
        percent: String,
    },
    /// Feed hold: stop along the path.
    Hold,
    /// Continue after a hold (also after a lost consumer is back).
    Resume,
    /// Controlled stop; the rest of the running program is dropped.
    Abort,
    /// Print the daemon's state as JSON.
    Status,
    /// Set a simulated input M66 waits on, from now on: `D<n>` (value 0 or 1) or `A<n>`.
    Input {
        /// `D<n>` or `A<n>`.
        input: String,
        /// The value.
        #[arg(allow_hyphen_values = true)]
        value: String,
    },
}

fn connect(socket: Option<&Path>) -> Result<UnixStream, String> {
    let path = socket.map_or_else(default_socket_path, PathBuf::from);
    UnixStream::connect(&path).map_err(|e| {
        format!(
            "cannot connect to {}: {e} (is `contour daemon` running?)",
            path.display()
        )
    })
}

/// Reads one reply line (without the newline); `None` when the daemon closed the socket.
fn reply(r: &mut impl BufRead) -> Option<String> {
    let mut line = String::new();
    match r.read_line(&mut line) {
        Ok(0) | Err(_) => None,
        Ok(_) => Some(line.trim_end_matches(['\n', '\r']).to_owned()),
    }
}

/// `contour ctl`: returns the exit code (0 done, 1 refused, 2 connection or usage error).
pub fn ctl(action: &CtlAction, socket: Option<&Path>) -> u8 {
    let request = match action {
        CtlAction::Override { percent } => format!("OVERRIDE {percent}"),
        CtlAction::Hold => "HOLD".into(),
        CtlAction::Resume => "RESUME".into(),
        CtlAction::Abort => "ABORT".into(),
        CtlAction::Status => "STATUS".into(),
        CtlAction::Input { input, value } => format!("INPUT {input} {value}"),
    };
    if request.contains('\n') {
        eprintln!("contour ctl: the value must be on one line");
        return EXIT_USAGE;
    }
    let stream = match connect(socket) {
        Ok(s) => s,
        Err(e) => {
            eprintln!("contour ctl: {e}");
            return EXIT_USAGE;
        }
    };
    let mut out = &stream;
    if out.write_all(format!("{request}\n").as_bytes()).is_err() {
        eprintln!("contour ctl: the daemon closed the connection");
        return EXIT_USAGE;
    }
    let answer = reply(&mut BufReader::new(&stream));
    match answer
        .as_deref()
        .map(|a| a.split_once(' ').unwrap_or((a, "")))
    {
        Some(("OK", rest)) => {
            println!("{rest}");
            0
        }
        Some(("ERR", rest)) => {
            let (code, message) = rest.split_once(' ').unwrap_or((rest, ""));
            eprintln!("contour ctl: {code}: {message}");
            EXIT_FAILED
        }
        _ => {
            eprintln!("contour ctl: no valid reply from the daemon");
            EXIT_USAGE
        }
    }
}

/// The name a file is sent under: its file name, printable ASCII only.
fn program_name(file: &Path) -> String {
    if file == Path::new("-") {
        return "stdin".into();
    }
    let name = file.file_name().map_or_else(
        || "program".to_owned(),
        |n| n.to_string_lossy().into_owned(),
    );
    name.chars()
        .map(|c| if c.is_ascii_graphic() { c } else { '_' })
        .take(super::protocol::MAX_NAME_BYTES)
        .collect()
}

/// Copies the program's lines, stuffing those that need it (see the protocol).
fn copy_program(input: &mut impl BufRead, out: &mut impl Write) -> io::Result<()> {
    let mut buf = Vec::with_capacity(256);
    let mut at_line_start = true;
    loop {
        buf.clear();
        let n = input
            .by_ref()
            .take(MAX_LINE_BYTES as u64)
            .read_until(b'\n', &mut buf)?;
        if n == 0 {
            break;
        }
        if at_line_start && needs_dot(&buf) {
            out.write_all(b".")?;
        }
        out.write_all(&buf)?;
        at_line_start = buf.ends_with(b"\n");
    }
    if !at_line_start {
        out.write_all(b"\n")?;
    }
    out.write_all(format!("{END}\n").as_bytes())?;
    out.flush()
}

/// `contour send`: returns the exit code (0 the program ran, 1 it had an error or was
/// stopped, 2 connection or usage error).
pub fn send(file: &Path, socket: Option<&Path>, dialect: &str, json: bool) -> u8 {
    let mut input: Box<dyn BufRead> = if file == Path::new("-") {
        Box::new(io::stdin().lock())
    } else {
        match File::open(file) {
            Ok(f) => Box::new(BufReader::with_capacity(64 * 1024, f)),
            Err(e) => {
                eprintln!("contour send: {}: {e}", file.display());
                return EXIT_USAGE;
            }
        }
    };
    let stream = match connect(socket) {
        Ok(s) => s,
        Err(e) => {
            eprintln!("contour send: {e}");
            return EXIT_USAGE;
        }
    };
    let mut replies = BufReader::new(&stream);
    let mut out = BufWriter::with_capacity(64 * 1024, &stream);
    let request = format!("PROGRAM {} {dialect}\n", program_name(file));
    if out
        .write_all(request.as_bytes())
        .and_then(|()| out.flush())
        .is_err()
    {
        eprintln!("contour send: the daemon closed the connection");
        return EXIT_USAGE;
    }
    match reply(&mut replies) {
        Some(r) if r.starts_with("OK ") => {}
        Some(r) => {
            eprintln!("contour send: {}", r.trim_start_matches("ERR "));
            return EXIT_USAGE;
        }
        None => {
            eprintln!("contour send: the daemon closed the connection");
            return EXIT_USAGE;
        }
    }
    if let Err(e) = copy_program(&mut input, &mut out) {
        eprintln!("contour send: sending {}: {e}", file.display());
        return EXIT_USAGE;
    }
    drop(out);
    let Some(answer) = reply(&mut replies) else {
        eprintln!("contour send: the daemon closed the connection before the report");
        return EXIT_USAGE;
    };
    let (status, rest) = answer.split_once(' ').unwrap_or((&answer, ""));
    let (kind, text) = rest.split_once(' ').unwrap_or((rest, ""));
    let report: Value = match serde_json::from_str(text) {
        Ok(v) => v,
        Err(_) => {
            eprintln!("contour send: {rest}");
            return EXIT_USAGE;
        }
    };
    print_report(file, &report, json);
    match (status, kind) {
        ("OK", "done") => 0,
        ("ERR", "program" | "aborted") => EXIT_FAILED,
        _ => EXIT_USAGE,
    }
}

/// Prints the completion report: diagnostics and faults on stderr, the summary on stdout.
fn print_report(file: &Path, report: &Value, json: bool) {
    let diagnostics = report["warnings"]
        .as_array()
        .into_iter()
        .flatten()
        .chain(Some(&report["diagnostic"]).filter(|d| !d.is_null()));
    for d in diagnostics {
        eprintln!("{}", render(file, d));
    }
    let hidden = report["warnings_total"].as_u64().unwrap_or(0)
        - report["warnings"].as_array().map_or(0, |w| w.len() as u64);
    if hidden > 0 {
        eprintln!("contour send: {hidden} more warnings");
    }
    for f in report["faults"].as_array().into_iter().flatten() {
        eprintln!("contour send: fault: {}", f.as_str().unwrap_or_default());
    }
    if json {
        println!("{report}");
    } else {
        println!(
            "{}: {}: {} blocks, {:.3} mm, {:.3} s, {} cycles",
            file.display(),
            report["outcome"].as_str().unwrap_or("?"),
            report["blocks"],
            report["path_length_mm"].as_f64().unwrap_or(0.0),
            report["duration_s"].as_f64().unwrap_or(0.0),
            report["cycles"],
        );
    }
}

/// A diagnostic from the report as `PATH:LINE:COL: error[CODE]: message`, with the source
/// line and a caret when the code is one of the front end's (as `contour check` prints it).
fn render(file: &Path, d: &Value) -> String {
    let num = |k: &str| d[k].as_u64().unwrap_or(0);
    let severity = d["severity"].as_str().unwrap_or("error");
    let code = d["code"].as_str().unwrap_or("");
    let message = d["message"].as_str().unwrap_or("");
    let span = Span {
        line: num("line") as u32,
        col: num("col") as u32,
        start: num("start"),
        end: num("end"),
    };
    match Code::ALL.iter().find(|c| c.as_str() == code) {
        Some(&code) => {
            let diag = if severity == "warning" {
                Diagnostic::warning(code, span, message)
            } else {
                Diagnostic::error(code, span, message)
            };
            crate::report::render(file, &diag)
        }
        None => format!(
            "{}:{}:{}: {severity}[{code}]: {message}",
            file.display(),
            span.line,
            span.col
        ),
    }
}
