//! The embeddable motion kernel: G-code text or moves in, one setpoint per interpolation
//! cycle out, planned exactly as `contour simulate` and `contour run` plan.
//!
//! ```text
//!  planning thread                                         real-time thread
//!  Kernel::push_program / add_line / add_arc / add_nurbs
//!  Kernel::plan_ahead ─ StreamBuilder::for_machine ─ Planner ─ SPSC ring ─▶ Cycle::step(k)
//!  Controls (any thread): override, hold, resume, abort ─▶ applied at the next plan_ahead
//! ```
//!
//! [`Kernel::new`] gives the planning side ([`Kernel`]) and the real-time side ([`Cycle`],
//! `contour-interp`'s wait-free sampler). The planning thread pushes input and calls
//! [`Kernel::plan_ahead`] often enough to keep the ring from running dry while moving; the
//! real-time thread calls [`Cycle::step`] with `k = 0, 1, 2, …` once per period, which never
//! allocates, locks or blocks. Setpoints are `Piece::sample(k·T)`, as `contour simulate`
//! samples them, bit for bit.
#![forbid(unsafe_code)]

mod cycle;
mod error;
mod input;
mod kernel;
mod moves;
mod shared;
pub mod trace;

pub use contour_interp::{FLAG_END, FLAG_IO, FLAG_STARVED, Output};
pub use contour_plan::Sample;
pub use contour_plan::io::{IoEvent, IoKind};
pub use cycle::Cycle;
pub use error::KernelError;
pub use kernel::Kernel;
pub use moves::{ArcMove, NurbsMove};
pub use shared::Controls;
pub use trace::{trace_header, write_trace_row};
