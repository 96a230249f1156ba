//! dogfight-core: the numerics of the three-dimensional two-aircraft pursuit-evasion
//! differential game of Williamson-Noble, *Toward a differential game solution to a practical
//! two-aircraft pursuit-evasion problem in three-dimensional space* (AFIT GA/MC/71-5, 1971).
//!
//! No I/O lives here. Data flows one way: parameters and a terminal state ->
//! [`solve::backward::BackwardProblem`] -> [`solve::backward::solve`] -> a plain solution with
//! its path, invariants and stop reason.
//!
//! Units inside: feet, seconds, radians.

pub mod error;
pub mod game;
pub mod kind;
pub mod model;
pub mod ode;
pub mod params;
pub mod quartic;
pub mod solve;
pub mod strategy;
pub mod sweep;

pub use error::Error;
pub use game::{TerminalParams, TerminalState};
pub use model::{Control, Flight, Kinematics, Model};
pub use params::{Aircraft, GameParams};

use serde::{Deserialize, Serialize};

/// The two players. The pursuer minimises the payoff (time to capture), the evader maximises.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum Player {
    /// P, who minimises H.
    Pursuer,
    /// E, who maximises H.
    Evader,
}

impl Player {
    /// Both players, pursuer first.
    pub const BOTH: [Player; 2] = [Player::Pursuer, Player::Evader];

    /// 0 for the pursuer, 1 for the evader.
    #[inline]
    pub fn index(self) -> usize {
        match self {
            Player::Pursuer => 0,
            Player::Evader => 1,
        }
    }

    /// +1 for the pursuer (who minimises H), -1 for the evader (who maximises it).
    #[inline]
    pub fn sign(self) -> f64 {
        match self {
            Player::Pursuer => 1.0,
            Player::Evader => -1.0,
        }
    }

    /// "pursuer" or "evader".
    pub fn name(self) -> &'static str {
        match self {
            Player::Pursuer => "pursuer",
            Player::Evader => "evader",
        }
    }
}

impl core::fmt::Display for Player {
    fn fmt(&self, f: &mut core::fmt::Formatter<'_>) -> core::fmt::Result {
        f.write_str(self.name())
    }
}
