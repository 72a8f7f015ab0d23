//! Colour on stderr: only on a terminal, never when `NO_COLOR` is set or `TERM=dumb`, so
//! diagnostics piped to a file, a tool or a test stay plain text.

use contour_gcode::Severity;
use std::io::IsTerminal;
use std::sync::OnceLock;

/// ANSI: bold red.
const RED: &str = "\x1b[1;31m";
/// ANSI: bold yellow.
const YELLOW: &str = "\x1b[1;33m";
/// ANSI: bold blue (carets).
const BLUE: &str = "\x1b[1;34m";
/// ANSI: back to plain.
const RESET: &str = "\x1b[0m";

/// True when stderr gets colour (decided once per process).
fn enabled() -> bool {
    static ON: OnceLock<bool> = OnceLock::new();
    *ON.get_or_init(|| {
        std::io::stderr().is_terminal()
            && std::env::var_os("NO_COLOR").is_none()
            && std::env::var("TERM").map_or(true, |t| t != "dumb")
    })
}

/// `text` with its first `error[...]` / `warning[...]` label coloured by `severity`, when
/// stderr gets colour; `text` unchanged otherwise.
pub fn severity_label(text: &str, severity: Severity) -> String {
    let label = format!("{severity}[");
    match (enabled(), text.find(&label)) {
        (true, Some(start)) => {
            let end = text[start..]
                .find(']')
                .map_or(text.len(), |e| start + e + 1);
            let colour = match severity {
                Severity::Error => RED,
                Severity::Warning => YELLOW,
            };
            format!(
                "{}{colour}{}{RESET}{}",
                &text[..start],
                &text[start..end],
                &text[end..]
            )
        }
        _ => text.to_owned(),
    }
}

/// The caret under a diagnostic's column, coloured when stderr gets colour.
pub fn caret() -> String {
    if enabled() {
        format!("{BLUE}^{RESET}")
    } else {
        "^".to_owned()
    }
}
