//! The two players of the game. A module of its own, below everything else, so that the
//! error type, the parameters, the models and the game all use it without importing each
//! other ([`crate::game`] and the crate root re-export it).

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
    ///
    /// ```
    /// use dogfight_core::Player;
    /// // One optimal-control formula serves both players: min_u s H = s min_u ... with
    /// // s = sign, so the two signs are opposite and the index order is pursuer first.
    /// assert_eq!(Player::Pursuer.sign() * Player::Evader.sign(), -1.0);
    /// assert_eq!(Player::BOTH.map(Player::index), [0, 1]);
    /// ```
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
