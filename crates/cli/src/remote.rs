//! The options of the daemon's clients, `contour send` and `contour ctl` (the clients
//! themselves are `daemon::client`).

use crate::daemon::{CtlAction, ctl as control, send as stream};
use crate::program::DialectArg;
use std::path::PathBuf;

/// Options of `contour send`.
#[derive(clap::Args)]
pub struct SendArgs {
    /// The program, or - for stdin.
    pub file: PathBuf,
    /// The daemon's socket.
    #[arg(long)]
    pub socket: Option<PathBuf>,
    #[command(flatten)]
    pub dialect: DialectArg,
    /// Print the completion report as one JSON object.
    #[arg(long)]
    pub json: bool,
}

/// Options of `contour ctl`.
#[derive(clap::Args)]
pub struct CtlArgs {
    #[command(subcommand)]
    pub action: CtlAction,
    /// The daemon's socket.
    #[arg(long, global = true)]
    pub socket: Option<PathBuf>,
}

/// `contour send`: returns the exit code.
pub fn send(a: &SendArgs) -> u8 {
    stream(
        &a.file,
        a.socket.as_deref(),
        a.dialect.choice.name(),
        a.json,
    )
}

/// `contour ctl`: returns the exit code.
pub fn ctl(a: &CtlArgs) -> u8 {
    control(&a.action, a.socket.as_deref())
}
