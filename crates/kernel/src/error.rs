//! Why a kernel call failed.

use contour_gcode::Diagnostic;
use contour_machine::MachineError;
use contour_plan::PathError;
use contour_plan::lookahead::PlanError;
use std::fmt;

/// Why a [`crate::Kernel`] call failed. Input after a failed block is dropped; what was
/// accepted before it still runs, and the motion stops at its end.
#[derive(Debug, Clone, PartialEq)]
pub enum KernelError {
    /// The machine description is invalid.
    Machine(MachineError),
    /// An error in the program text, at its line and column.
    Program(Diagnostic),
    /// A move that cannot become a curve (a bad arc or NURBS).
    Path(PathError),
    /// A segment the planner cannot take (an axis the machine lacks, no motion possible).
    Plan(PlanError),
    /// An argument out of range; the text says which and why.
    Argument(String),
    /// The call is not possible in the kernel's present state; the text says why.
    State(&'static str),
}

impl fmt::Display for KernelError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            KernelError::Machine(e) => e.fmt(f),
            KernelError::Program(d) => write!(f, "program: {d}"),
            KernelError::Path(e) => e.fmt(f),
            KernelError::Plan(e) => e.fmt(f),
            KernelError::Argument(why) => write!(f, "invalid argument: {why}"),
            KernelError::State(why) => write!(f, "not now: {why}"),
        }
    }
}

impl std::error::Error for KernelError {
    fn source(&self) -> Option<&(dyn std::error::Error + 'static)> {
        match self {
            KernelError::Machine(e) => Some(e),
            KernelError::Program(d) => Some(d),
            KernelError::Path(e) => Some(e),
            KernelError::Plan(e) => Some(e),
            KernelError::Argument(_) | KernelError::State(_) => None,
        }
    }
}

impl From<MachineError> for KernelError {
    fn from(e: MachineError) -> Self {
        KernelError::Machine(e)
    }
}

impl From<PathError> for KernelError {
    fn from(e: PathError) -> Self {
        KernelError::Path(e)
    }
}

impl From<PlanError> for KernelError {
    fn from(e: PlanError) -> Self {
        KernelError::Plan(e)
    }
}
