//! Baseline: full lift (or force) toward the line of sight. The pursuer turns towards the
//! evader; the evader turns directly away from the pursuer. Both thus steer along
//! r^ = (r_E - r_P)/|r_E - r_P| with the largest lift: C_L = C_Lmax (0 when already flying
//! along r^), or, in the vectogram model, l = m = r^.

use super::{Decision, Observation, Strategy};
use crate::geom::unit;
use crate::model::{lift_along, Direction, Lift, LiftModel, Vectogram};

/// `pure-pursuit` for the lift models (standard, zero-g).
#[derive(Debug, Clone, Copy, Default)]
pub struct PurePursuit;

impl<M: LiftModel<N>, const N: usize> Strategy<M, N> for PurePursuit {
    fn name(&self) -> &'static str {
        "pure-pursuit"
    }

    fn decide(&mut self, obs: &Observation<'_, M, N>) -> Decision<Lift> {
        let (r, _) = obs.relative();
        let cl_max = obs.model.cl_max(obs.me);
        let f = obs.model.flight(obs.me, obs.own);
        let los = unit(&r).unwrap_or([1.0, 0.0, 0.0]);
        let (lift, normal) = lift_along(f.gamma, f.chi, &los, cl_max);
        if normal < 1e-12 {
            return Decision::plain(Lift { cl: 0.0, mu: 0.0 });
        }
        Decision::plain(lift)
    }
}

/// `pure-pursuit` for the vectogram model.
#[derive(Debug, Clone, Copy, Default)]
pub struct PurePursuitForce;

impl Strategy<Vectogram, 6> for PurePursuitForce {
    fn name(&self) -> &'static str {
        "pure-pursuit"
    }

    fn decide(&mut self, obs: &Observation<'_, Vectogram, 6>) -> Decision<Direction> {
        let (r, _) = obs.relative();
        Decision::plain(Direction(unit(&r).unwrap_or([1.0, 0.0, 0.0])))
    }
}
