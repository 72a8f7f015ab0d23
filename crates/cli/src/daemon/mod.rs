//! `contour daemon`, `contour send`, `contour ctl`: a long-running motion service on a Unix
//! socket and its clients.
//!
//! ```text
//!  client ─socket─▶ session thread ─inputs (bounded)─▶ motion thread ─pieces (SPSC)─▶ RT thread ─iceoryx2─▶ axis-sim
//!         (protocol, G-code parsing,     (planner, program queue,      (Runner, publisher)
//!          path building)                 controls, consumer watch)
//! ```
//!
//! - [`protocol`]: requests, limits and reply lines; [`wire`]: reading lines and program
//!   bodies off the socket in constant memory;
//! - [`server`]: the socket (default path, 0600, stale and live sockets); [`session`]: one
//!   connection; [`render`]: the engine's answers as reply lines and JSON;
//! - the motion and real-time threads, the queued motion and its cuts: [`contour_engine`];
//! - [`client`]: `contour send` and `contour ctl`.

mod client;
mod protocol;
mod render;
mod server;
mod session;
mod wire;

pub use client::{CtlAction, ctl, send};
pub use server::default_socket_path;

use crate::EXIT_USAGE;
use crate::program::load_machine;
use contour_engine::Engine;
use std::path::PathBuf;
use std::sync::Arc;

/// Options of `contour daemon`.
#[derive(clap::Args, Debug, Clone, Default)]
pub struct DaemonArgs {
    /// Machine description (TOML); the built-in default machine when left out.
    #[arg(long)]
    pub machine: Option<PathBuf>,
    /// Socket path (default $XDG_RUNTIME_DIR/contour.sock, else /tmp/contour-UID.sock).
    #[arg(long)]
    pub socket: Option<PathBuf>,
    /// Service (machine) name to publish on (tests).
    #[arg(long, hide = true)]
    pub service_name: Option<String>,
}

/// `contour daemon`: serves until killed; returns an exit code only when it cannot start.
pub fn run(args: &DaemonArgs) -> u8 {
    match start(args) {
        Ok(()) => 0,
        Err(e) => {
            eprintln!("contour daemon: {e}");
            EXIT_USAGE
        }
    }
}

/// Allocations of this size and more are mapped (and unmapped when freed), bytes.
///
/// The motion thread clones the planner every 25 ms of motion (its window: up to about 1 MB,
/// in blocks of 5 to 300 kB) and drops the clones as the loop passes them. With glibc's
/// default, whose threshold rises to the largest block freed, such blocks end up in the heap,
/// and its fragmentation makes the daemon's memory creep up over a long program (a few MB
/// over 200 000 blocks); mapped, they are returned when freed and memory stays flat.
#[cfg(target_env = "gnu")]
const MMAP_THRESHOLD_BYTES: libc::c_int = 32 * 1024;

fn start(args: &DaemonArgs) -> Result<(), String> {
    // SAFETY: mallopt only sets an allocator parameter; called before any thread starts.
    #[cfg(target_env = "gnu")]
    unsafe {
        libc::mallopt(libc::M_MMAP_THRESHOLD, MMAP_THRESHOLD_BYTES);
    }
    let m = load_machine(args.machine.as_ref())?;
    let path = args.socket.clone().unwrap_or_else(default_socket_path);
    let listener = server::bind(&path)?;
    let service = args.service_name.clone().unwrap_or_else(|| m.name.clone());
    let setup = contour_engine::Setup {
        limits: m.planner_limits(),
        window_blocks: m.interpolator.lookahead_blocks as usize,
        period_us: m.interpolator.period_us,
        service: service.clone(),
        inputs: Arc::new(m.sim_inputs()),
        log: |line| eprintln!("contour daemon: {line}"),
    };
    let socket = path.clone();
    let on_terminate = Box::new(move || {
        let _ = std::fs::remove_file(&socket);
        eprintln!("contour daemon: terminated");
        std::process::exit(0);
    });
    let engine = Engine::start(setup, on_terminate).map_err(|e| {
        let _ = std::fs::remove_file(&path);
        e.to_string()
    })?;
    eprintln!(
        "contour daemon: listening on {} (machine {}, service {service}, {} us)",
        path.display(),
        m.name,
        m.interpolator.period_us
    );
    server::accept(
        listener,
        session::Context {
            engine,
            interp: m.interp_config(),
            arc_radius_tolerance_mm: m.gcode.arc_radius_tolerance_mm,
            limits: m.planner_limits(),
        },
    );
    Ok(())
}
