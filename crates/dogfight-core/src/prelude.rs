//! Everything a program needs for the main jobs, in one import:
//!
//! ```
//! use dogfight_core::prelude::*;
//!
//! // The defaults are the thesis's: R = 5000 ft (Ch. II) and Appendix C's aircraft
//! // (Eqs C-1..C-4), the same for both players.
//! let params = GameParams::default();
//! assert_eq!(params.capture_radius, 5000.0);
//! assert_eq!(params.aircraft(Player::Pursuer), params.aircraft(Player::Evader));
//! assert_eq!((params.pursuer.k_t, params.pursuer.k_d), (13.416, 0.0002));
//! ```
//!
//! - the game: [`Game`], [`Pair`], [`Player`], [`GameParams`], [`Aircraft`];
//! - the models: [`Model`], [`Standard`], [`ZeroG`], [`Vectogram`], [`ModelKind`],
//!   [`AnyModel`], [`SpeedsFrom`], [`with_model!`](crate::with_model), [`Flight`],
//!   [`Control`], [`Lift`];
//! - terminal conditions: [`TerminalParams`], [`TerminalState`], [`THESIS_RUNS`];
//! - problems, their builders and options: [`BackwardProblem`], [`EngageProblem`],
//!   [`Shooter`], [`ShootProblem`], [`BackwardOptions`], [`EngageOptions`],
//!   [`ShootOptions`], [`Budget`], [`Record`], [`Limits`];
//! - solutions: [`Solved`], [`BackwardSolution`], [`Sample`], [`Stop`], [`Invariants`],
//!   [`EngageSolution`], [`Outcome`], [`Update`], [`Extremal`], [`saddle_index`];
//! - strategies: [`Strategy`], [`Observation`], [`Decision`], the laws ([`Pseudo`] with
//!   [`Variant`], [`VectogramLaw`], [`EscapeLaw`], [`PurePursuit`], [`PurePursuitForce`],
//!   [`RangeAcceleration`], [`OpenLoop`], [`Optimal`]) and the registry by name ([`Laws`], [`Law`]);
//! - sweeps: [`Design`], [`Draw`], [`TerminalRanges`], [`backward_summary`];
//! - the game of kind: [`KindParams`], [`Reduced`], [`reduce`], [`classify`], [`Class`];
//! - errors: [`Error`], [`SolveError`], [`OdeError`].
//!
//! The solvers are methods of the problems and builders (`solve`, `simulate`,
//! `solve_all`); the free functions [`crate::solve::backward::solve`] and
//! [`crate::solve::engage::simulate`] remain in their modules.

pub use crate::error::Error;
pub use crate::flight::Flight;
pub use crate::game::{TerminalParams, TerminalState, THESIS_RUNS};
pub use crate::kind::escape::EscapeLaw;
pub use crate::kind::{classify, reduce, Class, KindParams, Reduced};
pub use crate::model::{
    AnyModel, Control, Lift, Model, ModelKind, SpeedsFrom, Standard, Vectogram, ZeroG,
};
pub use crate::ode::OdeError;
pub use crate::pair::Pair;
pub use crate::params::{Aircraft, GameParams};
pub use crate::player::Player;
pub use crate::problem::{Game, ShootProblem, Solved};
pub use crate::registry::{Law, Laws};
pub use crate::solve::backward::{
    BackwardOptions, BackwardProblem, BackwardSolution, Invariants, Record, Sample, Stop,
};
pub use crate::solve::engage::{EngageOptions, EngageProblem, EngageSolution, Outcome, Update};
pub use crate::solve::limits::Limits;
pub use crate::solve::open_loop::OpenLoop;
pub use crate::solve::optimal::Optimal;
pub use crate::solve::shoot::{saddle_index, Budget, Extremal, ShootOptions, Shooter, SolveError};
pub use crate::strategy::app_b::RangeAcceleration;
pub use crate::strategy::pseudo::{Pseudo, Variant};
pub use crate::strategy::pure_pursuit::{PurePursuit, PurePursuitForce};
pub use crate::strategy::vectogram::VectogramLaw;
pub use crate::strategy::{Decision, Observation, Strategy};
pub use crate::sweep::{backward_summary, Design, Draw, TerminalRanges};
pub use crate::with_model;
