//! dogfight-core: the numerics of the three-dimensional two-aircraft pursuit-evasion
//! differential game of Williamson-Noble, *Toward a differential game solution to a practical
//! two-aircraft pursuit-evasion problem in three-dimensional space* (AFIT GA/MC/71-5, 1971).
//!
//! No I/O lives here. Data flows one way: parameters and a terminal state ->
//! [`solve::backward::BackwardProblem`] -> [`solve::backward::solve`] -> a plain solution with
//! its path, invariants and stop reason.
//!
//! Units inside: feet, seconds, radians.

pub mod ad;
pub mod episode;
pub mod error;
pub mod game;
pub mod geom;
pub mod kind;
pub mod linalg;
pub mod model;
pub mod ode;
pub mod params;
pub mod quartic;
pub mod registry;
pub mod rng;
pub mod solve;
pub mod strategy;
pub mod study;
pub mod sweep;

pub use error::Error;
pub use game::{Player, TerminalParams, TerminalState};
pub use model::{Control, Flight, Kinematics, Model};
pub use params::{Aircraft, GameParams};
