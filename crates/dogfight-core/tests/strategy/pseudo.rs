//! Ch. VII's pseudo-optimal law and its variations (Eqs 7-1..7-11): the direction l of the
//! vectogram law (6-96..6-98) with the forces of the chapter, turned into a lift in the plane
//! of l and V, pointing along the part of l normal to V, with the printed magnitudes.

use super::vectogram::first_valid_root;
use super::{lift_vector, normal_part, observe, standard, standard_pair};
use dogfight_core::geom::{axpy, cross, dot, flight_frame, norm, sub, unit, velocity};
use dogfight_core::model::Standard;
use dogfight_core::strategy::pseudo::{Pseudo, Variant};
use dogfight_core::strategy::Strategy;
use dogfight_core::Player;

/// F_P and F_E of the variant: k_D V^2 C_Lmax (Eq. 7-6), or from total energy
/// (Eqs 7-10, 7-11), clipped at 0.
fn forces(m: &Standard, x: &[[f64; 6]; 2], variant: Variant) -> [f64; 2] {
    let [p, e] = &m.aircraft;
    let (vp, ve) = (x[0][3], x[1][3]);
    match variant {
        Variant::Pseudo | Variant::Bang => [p.k_d * vp * vp * p.cl_max, e.k_d * ve * ve * e.cl_max],
        Variant::Energy => {
            let dz = x[1][2] - x[0][2];
            [
                (p.k_d * p.cl_max * (vp * vp - m.g * dz)).max(0.0),
                (e.k_d * e.cl_max * (ve * ve + m.g * dz)).max(0.0),
            ]
        }
    }
}

/// l of Eqs 6-96..6-98 for the relative state of `x` with D = F_P - F_E (line of sight where
/// there is no valid root), by the scan of `vectogram.rs`.
fn direction(x: &[[f64; 6]; 2], d: f64) -> [f64; 3] {
    let pos = |s: &[f64; 6]| [s[0], s[1], s[2]];
    let r = sub(&pos(&x[1]), &pos(&x[0]));
    let v = sub(
        &velocity(x[1][3], x[1][4], x[1][5]),
        &velocity(x[0][3], x[0][4], x[0][5]),
    );
    match first_valid_root(&r, &v, d, 1e6, 1e-3) {
        Some(tau) => unit(&axpy(&r, tau, &v)).unwrap(),
        None => unit(&r).unwrap(),
    }
}

#[test]
fn lift_lies_in_the_plane_of_l_and_v_with_the_printed_magnitude() {
    let m = standard();
    for i in 0..150 {
        let x = standard_pair(0x7e7, i);
        for variant in [Variant::Pseudo, Variant::Bang, Variant::Energy] {
            let f = forces(&m, &x, variant);
            let l = direction(&x, f[0] - f[1]);
            for who in Player::BOTH {
                let me = &x[who.index()];
                let a = &m.aircraft[who.index()];
                let mut law = Pseudo::new(variant);
                let u = law.decide(&observe(&m, &x, who)).control;
                let vhat = flight_frame(me[4], me[5])[0];
                let lift = lift_vector(me, &u);
                let ln = normal_part(&l, &vhat);
                let sin_lv = norm(&cross(&l, &vhat)); // |l x V^| = sqrt(1 - (l.V^)^2)
                let ctx = format!("{variant:?} {who} start {i}: {u:?}");
                // Eq. 7-1: in the plane of F (along l) and V, on the side of l.
                assert!(
                    dot(&lift, &cross(&l, &vhat)).abs() <= 1e-9 * a.cl_max,
                    "{ctx}"
                );
                if u.cl != 0.0 {
                    assert!(dot(&lift, &ln) > 0.0, "{ctx}: lift points away from l");
                }
                let want = match variant {
                    // Eqs 7-8, 7-9
                    Variant::Pseudo => a.cl_max * sin_lv,
                    Variant::Bang => {
                        if sin_lv < law.bang_threshold {
                            0.0
                        } else {
                            a.cl_max
                        }
                    }
                    // specific lift F |l x V^| = k_D V^2 C_L
                    Variant::Energy => {
                        (f[who.index()] * sin_lv / (a.k_d * me[3] * me[3])).min(a.cl_max)
                    }
                };
                assert!(
                    (u.cl.abs() - want).abs() <= 1e-8 * a.cl_max,
                    "{ctx}: |C_L| {} vs {want}",
                    u.cl.abs()
                );
            }
        }
    }
}
