//! The game of kind's escape law for the vectogram model (`escape`): the mathematics is in
//! [`crate::kind::escape`].

use super::{Decision, Diagnostics, Observation, Strategy};
use crate::kind::escape::escape_direction;
use crate::model::{Direction, Vectogram};
use crate::quartic::time_to_go;

/// The documented escape strategy (for the evader; symmetric, so it can fly the pursuer
/// too): push along z^ = (r + v tau)^, with tau the smallest valid root of (6-95) where there
/// is one (the thesis's law, Eqs 6-96..6-98), and otherwise tau = tau_m, the argmax of g
/// ([`crate::kind::most_dangerous_time`]). From a capture margin G < 0
/// ([`crate::kind::capture_margin`]) the range stays above R + |G| against any pursuer
/// ([`escape_direction`]).
#[derive(Debug, Clone, Copy, Default)]
pub struct EscapeLaw;

impl EscapeLaw {
    /// The direction for the relative state r, v with R and D ([`escape_direction`]).
    pub fn direction(r: &[f64; 3], v: &[f64; 3], capture_radius: f64, d: f64) -> [f64; 3] {
        escape_direction(r, v, capture_radius, d)
    }
}

impl Strategy<Vectogram, 6> for EscapeLaw {
    fn name(&self) -> &'static str {
        "escape"
    }

    fn decide(&mut self, obs: &Observation<'_, Vectogram, 6>) -> Decision<Direction> {
        let (r, v) = obs.relative();
        let d = obs.model.force[0] - obs.model.force[1];
        let ttg = time_to_go(r, v, obs.capture_radius, d);
        Decision {
            control: Direction(escape_direction(&r, &v, obs.capture_radius, d)),
            diagnostics: Diagnostics {
                time_to_go: ttg.value,
                roots: Some(ttg.roots),
                fallback: ttg.value.is_none(),
            },
        }
    }
}
