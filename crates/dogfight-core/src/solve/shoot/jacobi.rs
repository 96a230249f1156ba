//! Each player's Jacobi (conjugate-point) test along an extremal: is its control a locally
//! optimal reply to the opponent's open-loop play?
//!
//! Fix the evader's path e(t) of the extremal (t from 0 at the start to T at capture). The
//! pursuer's reply is the free-end-time problem: reach the sphere |r_P - e(t)| = R as early
//! as possible. Its extremals (the pursuer's half of the minimax system, Appendix A; the
//! players' dynamics are uncoupled) form a six-parameter family through the terminal
//! manifold: the pursuer's terminal speed, flight-path angle and heading, the direction l of
//! the line of sight at capture (elevation, azimuth) and the capture time T + delta. With
//! transversality (the same Eqs 4-57..4-69 with the evader's motion given): r_P(T + delta) =
//! e(T + delta) - R l, lambda_r = l / (l . (v_E(T + delta) - v_P)), lambda_V = lambda_gamma =
//! lambda_chi = 0. The extremal is embedded in a field of such extremals, and so (by the
//! field theorem, the pursuer's H being strictly minimised by its controls on every arc,
//! saturated or not) locally optimal, as long as the 6 x 6 Jacobian of the pursuer's state
//! at time t with respect to the six parameters stays regular for t in [0, T); where its
//! determinant changes sign the path has passed a conjugate (focal) point and some nearby
//! reply of the pursuer captures sooner. The evader's reply to the pursuer's fixed path is
//! the same with max for min: r_E(T + delta) = p(T + delta) + R l, lambda_r = -l / (l .
//! (v_E - v_P(T + delta))).
//!
//! The d/d delta column at time-to-go tau is Phi(tau) dy/d delta minus the state's rate
//! there (the path is the flow of the terminal state for tau + delta seconds); the terminal
//! dy/d delta needs the opponent's velocity and acceleration at capture. The sensitivities
//! are integrated with the variational system of the shooting solver (both players at
//! once, each with its own six parameters; the seventh derivative row unused).
//!
//! This is a statement about open-loop replies: an extremal with no conjugate point for
//! either player is a local saddle point of the open-loop game. The fold count of the
//! shooting Jacobian ([`Shooter::count_folds`]) is the corresponding test for the game's
//! field of extremals (the candidate Value is smooth along the path).

use crate::ad::Dual;
use crate::linalg::det;
use crate::Player;

use super::problem::{augmented, rates, terminal_values, Var, NX};
use super::verify::sign_changes;
use super::Shooter;

/// Both players' conjugate-point counts along an extremal.
#[derive(Debug, Clone, Copy, PartialEq, Eq, serde::Serialize)]
pub struct Conjugate {
    /// Sign changes of the pursuer's field determinant from capture back to the start: 0
    /// means the pursuer's control is a locally optimal (earliest-capture) reply to the
    /// evader's open-loop play.
    pub pursuer: usize,
    /// The same for the evader (latest capture against the pursuer's open-loop play).
    pub evader: usize,
}

impl Conjugate {
    /// Neither player has a conjugate point: a local saddle point of the open-loop game.
    pub fn none(&self) -> bool {
        self.pursuer == 0 && self.evader == 0
    }
}

impl Shooter {
    /// The terminal state and the six-parameter sensitivities of each player's reply family
    /// (module docs) at the terminal parameters `s`, as the initial value of the variational
    /// system; `None` if `s` is not a regular terminal state.
    fn reply_family(&self, s: &[f64; 7]) -> Option<Var> {
        let big_r = self.capture_radius;
        let m = &self.model;
        // The extremal's own terminal state (pursuer at the origin, heading 0, Eqs
        // 4-82..4-93 with transversality) and the players' rates there (controls from the
        // t_f limit, as in the backward solve).
        let y = terminal_values(&self.bvp().terminal_dual(s).ok()?);
        let rate = rates(m, [None, None], &y);
        if rate.iter().flatten().any(|v| !v.is_finite()) {
            return None;
        }
        // Velocity and acceleration vectors of player i at capture.
        let kin = |i: usize| {
            let x = &y[2 * i];
            let xd = &rate[2 * i];
            let v = |d: [Dual<1>; 3]| {
                let (sg, cg) = d[1].sin_cos();
                let (sc, cc) = d[2].sin_cos();
                [d[0] * cg * cc, d[0] * cg * sc, d[0] * sg]
            };
            let w = v(core::array::from_fn(|k| Dual {
                re: x[3 + k],
                eps: [xd[3 + k]],
            }));
            (w.map(|c| c.re), w.map(|c| c.eps[0]))
        };
        let (vp, ap) = kin(0);
        let (ve, ae) = kin(1);
        let pos_e = [y[2][0], y[2][1], y[2][2]];
        let mut out: Var = [[0.0; 12]; 16];
        for who in Player::BOTH {
            let i = who.index();
            let x = &y[2 * i];
            // a = (V, gamma, chi, theta, phi, delta) around the extremal's values.
            let a: [Dual<7>; 6] = [
                Dual::var(x[3], 0),
                Dual::var(x[4], 1),
                Dual::var(x[5], 2),
                Dual::var(s[2], 3),
                Dual::var(s[3], 4),
                Dual::var(0.0, 5),
            ];
            let (st, sp) = (a[3].sin_cos(), a[4].sin_cos());
            let l = [st.1 * sp.1, st.1 * sp.0, st.0];
            let (sg, cg) = a[1].sin_cos();
            let (sc, cc) = a[2].sin_cos();
            let own = [a[0] * cg * cc, a[0] * cg * sc, a[0] * sg];
            // The opponent's capture position, velocity at T + delta (first order in delta).
            let (opp_pos, opp_v, opp_a, sign) = match who {
                Player::Pursuer => (pos_e, ve, ae, -1.0),
                Player::Evader => ([0.0; 3], vp, ap, 1.0),
            };
            let pos: [Dual<7>; 3] =
                core::array::from_fn(|k| a[5] * opp_v[k] + opp_pos[k] + l[k] * (sign * big_r));
            let opp: [Dual<7>; 3] = core::array::from_fn(|k| a[5] * opp_a[k] + opp_v[k]);
            // l . (v_E - v_P)
            let closing = match who {
                Player::Pursuer => {
                    l[0] * (opp[0] - own[0]) + l[1] * (opp[1] - own[1]) + l[2] * (opp[2] - own[2])
                }
                Player::Evader => {
                    l[0] * (own[0] - opp[0]) + l[1] * (own[1] - opp[1]) + l[2] * (own[2] - opp[2])
                }
            };
            if closing.re >= 0.0 || closing.re.is_nan() {
                return None;
            }
            let lam_sign = if who == Player::Pursuer { 1.0 } else { -1.0 };
            let lr: [Dual<7>; 3] = core::array::from_fn(|k| l[k] / closing * lam_sign);
            let z = Dual::cst(0.0);
            let full = [
                pos[0], pos[1], pos[2], a[0], a[1], a[2], lr[0], lr[1], lr[2], z, z, z,
            ];
            for j in 0..12 {
                out[8 * i][j] = full[j].re;
                for k in 0..7 {
                    out[8 * i + 1 + k][j] = full[j].eps[k];
                }
            }
        }
        // The family passes through the extremal itself.
        let base = [out[0], out[8]];
        let want = [[y[0], y[1]].concat(), [y[2], y[3]].concat()];
        for (b, w) in base.iter().zip(&want) {
            if b.iter()
                .zip(w)
                .any(|(p, q)| (p - q).abs() > 1e-9 * (1.0 + q.abs()))
            {
                return None;
            }
        }
        Some(out)
    }

    /// Each player's conjugate points along the extremal of `x` = (S1..S7, T) (module
    /// docs), or `None` if its path cannot be integrated.
    pub fn conjugate_points(&self, x: &[f64; NX]) -> Option<Conjugate> {
        let profile = self.reply_profile(x)?;
        let count = |i: usize| sign_changes(profile.iter().map(|(_, d)| d[i]));
        Some(Conjugate {
            pursuer: count(0),
            evader: count(1),
        })
    }

    /// The pursuer's and the evader's field determinants (module docs) at every accepted
    /// step of the path of `x`, as (time-to-go, [pursuer, evader]); positions in units of R.
    pub fn reply_profile(&self, x: &[f64; NX]) -> Option<Vec<(f64, [f64; 2])>> {
        let r = self.capture_radius;
        let mut out = Vec::new();
        self.reply_fields(x, &mut |tau, j| {
            let d = j.map(|mut a| {
                for row in a.iter_mut().take(3) {
                    for v in row.iter_mut() {
                        *v /= r;
                    }
                }
                det(&a)
            });
            out.push((tau, d));
        })?;
        Some(out)
    }

    /// Each player's field Jacobian at the start of the path of `x`: d(x_p(0)) / d(V,
    /// gamma, chi, theta, phi, delta) of its reply family (module docs), unscaled (ft, ft/s,
    /// rad, s), `[pursuer, evader]`.
    pub fn reply_jacobian(&self, x: &[f64; NX]) -> Option<[[[f64; 6]; 6]; 2]> {
        let mut last = None;
        self.reply_fields(x, &mut |_, j| last = Some(j))?;
        last
    }

    /// Calls `f(time-to-go, [J_P, J_E])` at every accepted step of the reply families'
    /// variational integration along the path of `x`.
    fn reply_fields(
        &self,
        x: &[f64; NX],
        f: &mut dyn FnMut(f64, [[[f64; 6]; 6]; 2]),
    ) -> Option<()> {
        let s: [f64; 7] = core::array::from_fn(|k| x[k]);
        let y0 = self.reply_family(&s)?;
        if !(x[7] > 0.0 && x[7].is_finite()) {
            return None;
        }
        let m = &self.model;
        let mut hook = |t: f64, y: &Var, branch: &[Option<bool>; 2]| {
            let rate = rates(m, *branch, &augmented(y));
            let jac: [[[f64; 6]; 6]; 2] = core::array::from_fn(|i| {
                let mut a = [[0.0; 6]; 6];
                for (r, row) in a.iter_mut().enumerate() {
                    for (k, v) in row.iter_mut().enumerate() {
                        *v = y[8 * i + 1 + k][r];
                    }
                    row[5] -= rate[2 * i][r];
                }
                a
            });
            f(-t, jac);
        };
        self.bvp().run(y0, x[7], &mut hook).ok()?;
        Some(())
    }
}
