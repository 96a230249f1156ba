//! One value per player, named: [`Pair`] instead of `y[0]` / `y[1]`.
//!
//! The solvers keep both players' states in arrays (`[x_P, x_E]`, and `[x_P, lambda_P, x_E,
//! lambda_E]` for the backward system) because the integrator works on fixed-size arrays;
//! [`Pair`] is the typed view for callers, with conversions from and to those arrays.
//!
//! ```
//! use dogfight_core::{Pair, Player};
//!
//! let speeds = Pair::new(1200.0, 1100.0);
//! assert_eq!(speeds[Player::Evader], 1100.0);
//! // map, zip and the arrays of today's solvers
//! let excess = speeds.zip(Pair::new(900.0, 900.0)).map(|(v, v_min)| v - v_min);
//! assert_eq!(excess, Pair::new(300.0, 200.0));
//! let arr: [f64; 2] = speeds.into();
//! assert_eq!(Pair::from(arr), speeds);
//! ```

use serde::{Deserialize, Serialize};

use crate::player::Player;

/// A value for each player, pursuer first.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Default, Serialize, Deserialize)]
pub struct Pair<T> {
    /// The pursuer's.
    pub pursuer: T,
    /// The evader's.
    pub evader: T,
}

impl<T> Pair<T> {
    /// The pursuer's and the evader's.
    pub const fn new(pursuer: T, evader: T) -> Self {
        Pair { pursuer, evader }
    }

    /// `f(Pursuer)` and `f(Evader)`, in that order.
    pub fn from_fn(mut f: impl FnMut(Player) -> T) -> Self {
        let pursuer = f(Player::Pursuer);
        let evader = f(Player::Evader);
        Pair { pursuer, evader }
    }

    /// The value of `who`.
    pub fn get(&self, who: Player) -> &T {
        match who {
            Player::Pursuer => &self.pursuer,
            Player::Evader => &self.evader,
        }
    }

    /// The value of `who`, mutably.
    pub fn get_mut(&mut self, who: Player) -> &mut T {
        match who {
            Player::Pursuer => &mut self.pursuer,
            Player::Evader => &mut self.evader,
        }
    }

    /// `f` applied to each value, pursuer first.
    pub fn map<U>(self, mut f: impl FnMut(T) -> U) -> Pair<U> {
        let pursuer = f(self.pursuer);
        let evader = f(self.evader);
        Pair { pursuer, evader }
    }

    /// `f(who, value)` for each player, pursuer first.
    pub fn map_with<U>(self, mut f: impl FnMut(Player, T) -> U) -> Pair<U> {
        let pursuer = f(Player::Pursuer, self.pursuer);
        let evader = f(Player::Evader, self.evader);
        Pair { pursuer, evader }
    }

    /// The values side by side with `other`'s.
    pub fn zip<U>(self, other: Pair<U>) -> Pair<(T, U)> {
        Pair {
            pursuer: (self.pursuer, other.pursuer),
            evader: (self.evader, other.evader),
        }
    }

    /// References to the values.
    pub fn as_ref(&self) -> Pair<&T> {
        Pair {
            pursuer: &self.pursuer,
            evader: &self.evader,
        }
    }

    /// The opponent's value first: `(evader, pursuer)`.
    pub fn swap(self) -> Self {
        Pair {
            pursuer: self.evader,
            evader: self.pursuer,
        }
    }

    /// `[pursuer, evader]`.
    pub fn into_array(self) -> [T; 2] {
        [self.pursuer, self.evader]
    }

    /// `(who, value)` for each player, pursuer first.
    pub fn iter(&self) -> impl Iterator<Item = (Player, &T)> {
        [
            (Player::Pursuer, &self.pursuer),
            (Player::Evader, &self.evader),
        ]
        .into_iter()
    }
}

impl<T> From<[T; 2]> for Pair<T> {
    /// From `[pursuer, evader]`.
    fn from([pursuer, evader]: [T; 2]) -> Self {
        Pair { pursuer, evader }
    }
}

impl<T> From<Pair<T>> for [T; 2] {
    /// `[pursuer, evader]`.
    fn from(p: Pair<T>) -> Self {
        p.into_array()
    }
}

impl<T> core::ops::Index<Player> for Pair<T> {
    type Output = T;
    fn index(&self, who: Player) -> &T {
        self.get(who)
    }
}

impl<T> core::ops::IndexMut<Player> for Pair<T> {
    fn index_mut(&mut self, who: Player) -> &mut T {
        self.get_mut(who)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn index_follows_player_index() {
        let arr = [10, 20];
        let p = Pair::from(arr);
        for who in Player::BOTH {
            assert_eq!(p[who], arr[who.index()]);
        }
        assert_eq!(Pair::from_fn(|w| w.index()), Pair::new(0, 1));
        assert_eq!(p.swap().into_array(), [20, 10]);
        let mut q = p;
        q[Player::Evader] += 1;
        assert_eq!(q.evader, 21);
        let seen: Vec<_> = p.iter().map(|(w, v)| (w, *v)).collect();
        assert_eq!(seen, [(Player::Pursuer, 10), (Player::Evader, 20)]);
        assert_eq!(p.map_with(|w, v| v * (1 + w.index())), Pair::new(10, 40));
    }
}
