//! `app-b` (Appendix B): each player extremises the range acceleration d^2r/dt^2 over its own
//! controls, the pursuer minimising and the evader maximising (Eqs B-12..B-14). Checked by
//! brute force over the control disk |C_L| <= C_Lmax, mu in [-pi/2, pi/2].

use super::{acceleration, line_of_sight, observe, standard, standard_pair};
use dogfight_core::geom::{dot, sub};
use dogfight_core::model::{Lift, Model, Standard};
use dogfight_core::strategy::app_b::RangeAcceleration;
use dogfight_core::strategy::Strategy;
use dogfight_core::Player;

/// d^2|r|/dt^2 = (|v|^2 - (r^.v)^2) / |r| + r^.(a_E - a_P) with the controls `u`.
fn range_acceleration(m: &Standard, x: &[[f64; 6]; 2], u: [Lift; 2]) -> f64 {
    let k = [
        m.kinematics(Player::Pursuer, &x[0]),
        m.kinematics(Player::Evader, &x[1]),
    ];
    let r = sub(&k[1].pos, &k[0].pos);
    let v = sub(&k[1].vel, &k[0].vel);
    let n = dot(&r, &r).sqrt();
    let los = line_of_sight(x);
    let a = [
        acceleration(m, Player::Pursuer, &x[0], &u[0]),
        acceleration(m, Player::Evader, &x[1], &u[1]),
    ];
    let rv = dot(&los, &v);
    (dot(&v, &v) - rv * rv) / n + dot(&los, &sub(&a[1], &a[0]))
}

#[test]
fn each_player_extremises_the_range_acceleration() {
    let m = standard();
    let mut interior = 0;
    for i in 0..60 {
        let x = standard_pair(0xb13, i);
        for who in Player::BOTH {
            let law = RangeAcceleration.decide(&observe(&m, &x, who)).control;
            let cl_max = m.aircraft[who.index()].cl_max;
            assert!(law.cl.abs() <= cl_max * (1.0 + 1e-15), "{law:?}");
            interior += (law.cl.abs() < cl_max - 1e-9) as usize;
            // The opponent's control is immaterial (it enters additively); any will do.
            let other = Lift { cl: 0.3, mu: 0.2 };
            let with = |u: Lift| match who {
                Player::Pursuer => [u, other],
                Player::Evader => [other, u],
            };
            // The pursuer minimises, the evader maximises: compare sign * r''.
            let sign = match who {
                Player::Pursuer => -1.0,
                Player::Evader => 1.0,
            };
            let j = |u: Lift| sign * range_acceleration(&m, &x, with(u));
            let at_law = j(law);
            let mut best = f64::NEG_INFINITY;
            for a in 0..=80 {
                for b in 0..=180 {
                    let u = Lift {
                        cl: cl_max * (a as f64 / 40.0 - 1.0),
                        mu: std::f64::consts::PI * (b as f64 / 180.0 - 0.5),
                    };
                    best = best.max(j(u));
                }
            }
            let scale = j(Lift::default()).abs().max(1.0);
            assert!(
                at_law >= best - 1e-12 * scale,
                "{who} at start {i}: the law gives {at_law}, a grid control {best} ({law:?})"
            );
        }
    }
    // The stationary C_L of Eq. B-14 (not only the bound C_Lmax) was exercised.
    assert!(interior > 5, "only {interior} interior lifts");
}
