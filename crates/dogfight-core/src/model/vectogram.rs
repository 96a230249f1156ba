//! The spherical acceleration vectogram model (Ch. III, Eqs 3-25..3-30; Ch. VI). State per
//! aircraft `[x, y, z, vx, vy, vz]`; control: the direction cosines (l1, l2, l3) of a force of
//! constant specific magnitude F.

use super::{Direction, Flight, Kinematics, Model};
use crate::player::Player;

/// The vectogram model: the force magnitudes F_P and F_E in ft/s^2.
#[derive(Debug, Clone, PartialEq)]
pub struct Vectogram {
    /// `[F_P, F_E]`.
    pub force: [f64; 2],
}

impl Vectogram {
    /// The model with force magnitudes `[F_P, F_E]`.
    pub fn new(force: [f64; 2]) -> Self {
        Vectogram { force }
    }
}

impl Model<6> for Vectogram {
    type Control = Direction;
    const NAME: &'static str = "vectogram";
    const STATE_NAMES: [&'static str; 6] = ["x", "y", "z", "vx", "vy", "vz"];
    const SINGULAR_AT_VERTICAL_AND_REST: bool = false;

    /// Eqs (3-25)..(3-30), (6-2)..(6-13).
    #[inline]
    fn dynamics(&self, who: Player, x: &[f64; 6], u: &Direction) -> [f64; 6] {
        let f = self.force[who.index()];
        let l = u.0;
        [x[3], x[4], x[5], f * l[0], f * l[1], f * l[2]]
    }

    type Held = Direction;

    #[inline]
    fn hold(&self, u: &Direction) -> Direction {
        *u
    }

    #[inline]
    fn dynamics_held(&self, who: Player, x: &[f64; 6], u: &Direction) -> [f64; 6] {
        self.dynamics(who, x, u)
    }

    /// Eqs (6-34)..(6-45).
    #[inline]
    fn costate_rate(&self, _who: Player, _x: &[f64; 6], l: &[f64; 6], _u: &Direction) -> [f64; 6] {
        [0.0, 0.0, 0.0, -l[0], -l[1], -l[2]]
    }

    /// Eqs (6-28)..(6-33): l = -lambda_v / |lambda_v| (pursuer), m = +lambda_v / |lambda_v|
    /// (evader), with the misprint of (6-19) corrected.
    #[inline]
    fn optimal_control(&self, who: Player, _x: &[f64; 6], l: &[f64; 6]) -> Option<Direction> {
        let norm = (l[3] * l[3] + l[4] * l[4] + l[5] * l[5]).sqrt();
        if norm == 0.0 {
            return None;
        }
        let s = -who.sign() / norm;
        Some(Direction([s * l[3], s * l[4], s * l[5]]))
    }

    fn max_force(&self, who: Player, _x: &[f64; 6]) -> f64 {
        self.force[who.index()]
    }

    fn kinematics(&self, _who: Player, x: &[f64; 6]) -> Kinematics {
        Kinematics {
            pos: [x[0], x[1], x[2]],
            vel: [x[3], x[4], x[5]],
        }
    }

    fn state(&self, _who: Player, f: &Flight, prefix: &str) -> Result<[f64; 6], crate::Error> {
        // The vectogram model has no singularity at vertical flight or at rest, but the
        // flight condition given must still be finite and the speed non-negative.
        use crate::error::{finite, non_negative};
        for (i, axis) in ["x", "y", "z"].iter().enumerate() {
            finite(&format!("{prefix}.{axis}"), f.pos[i])?;
        }
        non_negative(&format!("{prefix}.speed"), f.speed)?;
        finite(&format!("{prefix}.gamma"), f.gamma)?;
        finite(&format!("{prefix}.chi"), f.chi)?;
        let v = f.velocity();
        Ok([f.pos[0], f.pos[1], f.pos[2], v[0], v[1], v[2]])
    }
}

impl Vectogram {
    /// The model for a terminal state: F = the configured force, or by default each player's
    /// maximum specific lift at termination, F = k_D V(t_f)^2 C_Lmax (Eqs 6-99, 6-100).
    pub fn from_terminal(params: &crate::GameParams, terminal: &crate::TerminalState) -> Self {
        Self::from_speeds(params, [terminal.pursuer.speed, terminal.evader.speed])
    }

    /// The model whose forces are each aircraft's `force` where given, else
    /// F = k_D V^2 C_Lmax at the speed V given here (pursuer, evader).
    pub fn from_speeds(params: &crate::GameParams, speeds: [f64; 2]) -> Self {
        let f = |a: &crate::Aircraft, v: f64| a.force.unwrap_or(a.max_lift_force(v));
        Vectogram::new([f(&params.pursuer, speeds[0]), f(&params.evader, speeds[1])])
    }
}
