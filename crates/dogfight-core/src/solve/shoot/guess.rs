//! The initial guesses of the shooting solver (module docs of [`super`]): the capture
//! states of pseudo-optimal flights (Ch. VII's law, Eqs 7-1..7-9) and the vectogram
//! solution (the quartic's time-to-go, Eq. 6-95, and its final line of sight, Eqs
//! 6-96..6-98).

use crate::geom::unit;
use crate::model::{Model, Standard};
use crate::ode;
use crate::quartic::time_to_go;
use crate::solve::engage::{self, EngageOptions, EngageProblem};
use crate::Player;

use super::problem::{wrap, Target, NX};
use super::Shooter;

/// A flight as (t, `[x_P, x_E]`) at every update, from the start to capture.
pub(crate) type FlightPath = Vec<(f64, [[f64; 6]; 2])>;

/// The guesses, the vectogram time-to-go, and the flights that captured as (index of
/// their guess, the flight).
pub(crate) struct Guesses {
    pub guesses: Vec<[f64; NX]>,
    pub time_to_go: Option<f64>,
    pub flights: Vec<(usize, FlightPath)>,
    /// What the quartic was given: r, v, F_P - F_E.
    pub quartic: ([f64; 3], [f64; 3], f64),
}

impl Shooter {
    /// The terminal parameters and duration of a capture state `[x_P, x_E]` reached after
    /// `t` seconds.
    pub(crate) fn unknowns_of_capture(&self, y: &[[f64; 6]; 2], t: f64) -> Option<[f64; NX]> {
        let [xp, xe] = *y;
        let d = [xe[0] - xp[0], xe[1] - xp[1], xe[2] - xp[2]];
        let l = unit(&d)?;
        let lr = crate::geom::rotate_z(&l, -xp[5]);
        Some([
            xp[3],
            xp[4],
            lr[2].asin(),
            lr[1].atan2(lr[0]),
            xe[3],
            xe[4],
            wrap(xe[5] - xp[5]),
            t,
        ])
    }

    /// The initial guesses, best first (module docs), and the vectogram time-to-go. First
    /// the capture state reached when both players fly the Ch. VII pseudo-optimal law (the
    /// vectogram law with F = k_D V^2 C_Lmax, Eqs 7-1..7-9) from the start; then the
    /// vectogram solution itself: T from the time-to-go of Eq. 6-95, the final line of sight
    /// (r + v tau) / |r + v tau| (Eqs 6-96..6-98) for S3, S4, and the velocity directions
    /// either as at the start or turned by F tau along the line of sight.
    ///
    /// Also the flights that captured as (index of their guess, (t, states) at every
    /// update).
    pub(crate) fn guesses_and_path(&self, target: &Target) -> Guesses {
        let m = &self.model;
        let [xp, xe] = target.states;
        let kp = m.kinematics(Player::Pursuer, &xp);
        let ke = m.kinematics(Player::Evader, &xe);
        let r = crate::geom::sub(&ke.pos, &kp.pos);
        let v = crate::geom::sub(&ke.vel, &kp.vel);
        let fp = m.max_force(Player::Pursuer, &xp);
        let fe = m.max_force(Player::Evader, &xe);
        let ttg = time_to_go(r, v, self.capture_radius, fp - fe).value;
        let mut out = Vec::new();
        let horizon = ttg.map_or(30.0, |t| (3.0 * t).clamp(5.0, 30.0));
        let mut paths = Vec::new();
        let eopts = EngageOptions {
            dt: 0.02,
            max_time: horizon,
            limits: self.options.limits,
            ode: ode::Options {
                rtol: 1e-8,
                atol: 1e-8,
                ..ode::Options::default()
            },
        };
        if let Ok(ep) =
            EngageProblem::from_states(m.clone(), target.states, self.capture_radius, eopts)
        {
            use crate::strategy::pseudo::{Pseudo, Variant};
            use crate::strategy::pure_pursuit::PurePursuit;
            use crate::strategy::Strategy;
            // Pseudo vs pseudo first; then with either side on pure pursuit (full lift at
            // or away from the line of sight), for starts from which the pseudo evader
            // escapes the pseudo pursuer.
            for pair in 0..3 {
                let (mut pp, mut pe) = (Pseudo::new(Variant::Pseudo), Pseudo::new(Variant::Pseudo));
                let (mut qp, mut qe) = (PurePursuit, PurePursuit);
                let p: &mut dyn Strategy<Standard, 6> = if pair == 1 { &mut qp } else { &mut pp };
                let e: &mut dyn Strategy<Standard, 6> = if pair == 2 { &mut qe } else { &mut pe };
                let run = engage::simulate(&ep, p, e);
                let Some(t) = run.capture_time else { continue };
                if let Some(x) = self.unknowns_of_capture(&run.final_state, t) {
                    let mut path: Vec<(f64, [[f64; 6]; 2])> =
                        run.updates.iter().map(|u| (u.t, u.state)).collect();
                    path.retain(|(tu, _)| *tu < t);
                    path.push((t, run.final_state));
                    paths.push((out.len(), path));
                    out.push(x);
                }
                if pair == 0 {
                    break;
                }
            }
        }
        let mut taus = Vec::new();
        if let Some(tau) = ttg {
            taus.extend([tau, 1.5 * tau]);
        } else {
            let closing = -crate::geom::dot(&r, &v) / target.range();
            if closing > 1.0 {
                taus.push(((target.range() - self.capture_radius) / closing).clamp(0.5, 30.0));
            }
            if out.is_empty() {
                taus.extend([5.0, 10.0]);
            }
        }
        for &tau in &taus {
            for turn in [0.0, 0.25, 1.0] {
                let add = |a: &[f64; 3], b: &[f64; 3], s: f64| {
                    [a[0] + s * b[0], a[1] + s * b[1], a[2] + s * b[2]]
                };
                let Some(l) = unit(&add(&r, &v, tau)) else {
                    continue;
                };
                let vp = add(&kp.vel, &l, turn * fp * tau);
                let ve = add(&ke.vel, &l, turn * fe * tau);
                let (Some(dp), Some(de)) = (unit(&vp), unit(&ve)) else {
                    continue;
                };
                let chi_p = dp[1].atan2(dp[0]);
                let lr = crate::geom::rotate_z(&l, -chi_p);
                out.push([
                    xp[3],
                    dp[2].asin(),
                    lr[2].asin(),
                    lr[1].atan2(lr[0]),
                    xe[3],
                    de[2].asin(),
                    wrap(de[1].atan2(de[0]) - chi_p),
                    tau,
                ]);
            }
        }
        Guesses {
            guesses: out,
            time_to_go: ttg,
            flights: paths,
            quartic: (r, v, fp - fe),
        }
    }
}
