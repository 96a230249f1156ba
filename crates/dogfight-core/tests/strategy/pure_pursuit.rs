//! `pure-pursuit`: full lift (force) along the line of sight, i.e. along the part of r^ normal
//! to V (lift models) or along r^ itself (vectogram), for both players.

use super::{lift_vector, line_of_sight, normal_part, observe, standard, standard_pair};
use dogfight_core::geom::{cross, dot, flight_frame, norm};
use dogfight_core::model::Vectogram;
use dogfight_core::strategy::pure_pursuit::{PurePursuit, PurePursuitForce};
use dogfight_core::strategy::Strategy;
use dogfight_core::Player;

#[test]
fn lift_points_along_the_line_of_sight_normal_to_v() {
    let m = standard();
    for i in 0..200 {
        let x = standard_pair(0x9a9, i);
        let los = line_of_sight(&x);
        for who in Player::BOTH {
            let me = &x[who.index()];
            let u = PurePursuit.decide(&observe(&m, &x, who)).control;
            let cl_max = m.aircraft[who.index()].cl_max;
            let lift = lift_vector(me, &u);
            let vhat = flight_frame(me[4], me[5])[0];
            let target = normal_part(&los, &vhat);
            let t = norm(&target);
            assert!(
                (norm(&lift) - cl_max).abs() <= 1e-12,
                "{who} {i}: |C_L| {u:?}"
            );
            // parallel to the normal part of r^, and pointing the same way
            assert!(
                norm(&cross(&lift, &target)) <= 1e-9 * cl_max * t,
                "{who} {i}"
            );
            assert!(
                dot(&lift, &target) > 0.0,
                "{who} {i}: lift points away from r^"
            );
        }
    }
}

#[test]
fn vectogram_force_points_along_the_line_of_sight() {
    let m = Vectogram::new([160.0, 140.0]);
    for i in 0..100 {
        let s = standard_pair(0x9b9, i);
        // vectogram states [x, y, z, vx, vy, vz] with the same positions
        let x = s.map(|f| {
            let v = dogfight_core::geom::velocity(f[3], f[4], f[5]);
            [f[0], f[1], f[2], v[0], v[1], v[2]]
        });
        let los = line_of_sight(&x);
        for who in Player::BOTH {
            let d = PurePursuitForce.decide(&observe(&m, &x, who)).control.0;
            for k in 0..3 {
                assert!(
                    (d[k] - los[k]).abs() <= 1e-15,
                    "{who} {i}: {d:?} vs {los:?}"
                );
            }
        }
    }
}
