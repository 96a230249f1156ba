//! Solvers: each takes a problem and returns a plain solution with its diagnostics and a
//! reason for stopping.

pub mod backward;
pub mod engage;
pub mod limits;
pub mod segments;
pub mod shoot;
pub mod stepper;

pub use limits::Limits;
