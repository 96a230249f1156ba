//! Appendix B's instantaneous law (Eqs B-12..B-14): the pursuer minimises, the evader
//! maximises, the second derivative of the range. With r^ the line of sight from P to E,
//! r'' contains the controls only through -r^ . a_P + r^ . a_E, so each player maximises the
//! component of its own acceleration along r^. The control part of r^ . a is
//! -k_D k_I V^2 (r^ . V^) C_L^2 + k_D V^2 C_L (cos mu r^ . n_up + sin mu r^ . n_side), of the
//! same form as the Hamiltonian of Ch. IV: the lift points along the part of r^ normal to V
//! (tan mu of Eq. B-13), with the stationary C_L of Eq. B-14,
//! |(r^ . n_up, r^ . n_side)| / (2 k_I r^ . V^), when that is a maximum (r^ . V^ > 0), clipped
//! to C_Lmax, and C_Lmax otherwise.

use super::{Decision, Observation, Strategy};
use crate::geom::{dot, flight_frame, norm};
use crate::model::{lift_from_direction, Lift, Standard};

/// `app-b`.
#[derive(Debug, Clone, Copy, Default)]
pub struct RangeAcceleration;

impl Strategy<Standard, 6> for RangeAcceleration {
    fn name(&self) -> &'static str {
        "app-b"
    }

    fn decide(&mut self, obs: &Observation<'_, Standard, 6>) -> Decision<Lift> {
        let (r, _) = obs.relative();
        let n = norm(&r);
        let a = &obs.model.aircraft[obs.me.index()];
        let x = obs.own;
        if n == 0.0 {
            return Decision::plain(Lift {
                cl: a.cl_max,
                mu: 0.0,
            });
        }
        let los = [r[0] / n, r[1] / n, r[2] / n];
        let [vhat, up, side] = flight_frame(x[4], x[5]);
        let p = dot(&los, &vhat);
        let (u, s) = (dot(&los, &up), dot(&los, &side));
        let rho = u.hypot(s);
        if rho == 0.0 {
            // Flying straight along the line of sight: no lift helps.
            return Decision::plain(Lift { cl: 0.0, mu: 0.0 });
        }
        let c = if p > 0.0 {
            (rho / (2.0 * a.k_i * p)).min(a.cl_max)
        } else {
            a.cl_max
        };
        Decision::plain(lift_from_direction(c, [u / rho, s / rho]))
    }
}
