//! Ch. VII's pseudo-optimal law and its variations (Eqs 7-1..7-11): the direction l of
//! Eqs (6-96)..(6-98) with the forces of the chapter, turned into a lift in the plane of l and
//! V, pointing along the part of l normal to V, with the printed magnitudes. As printed, l is
//! (r + v tau)/(R + D tau^2/2) at the smallest positive root, sign kept; the `-valid` laws
//! skip roots with R + D tau^2/2 <= 0. The roots are found here by a scan of Eq. (6-93), not
//! by the quartic solver.

use super::vectogram::first_valid_root;
use super::{lift_vector, normal_part, observe, standard, standard_pair, R};
use dogfight_core::geom::{axpy, cross, dot, flight_frame, norm, scale, sub, unit, velocity};
use dogfight_core::model::Standard;
use dogfight_core::strategy::pseudo::{Pseudo, Rule, Variant};
use dogfight_core::strategy::vectogram::direction_or_los;
use dogfight_core::strategy::Strategy;
use dogfight_core::Player;

/// |R + D tau^2/2| - |r + v tau|: zero exactly at the roots of (6-95) (Eq. 6-93 squared),
/// valid or not.
fn h(r: &[f64; 3], v: &[f64; 3], d: f64, tau: f64) -> f64 {
    (R + 0.5 * d * tau * tau).abs() - norm(&axpy(r, tau, v))
}

/// The first tau in (0, horizon] where `h` changes sign (valid or not), by a scan with step
/// max(step, 1e-4 tau) and bisection.
fn first_positive_root(r: &[f64; 3], v: &[f64; 3], d: f64, horizon: f64, step: f64) -> Option<f64> {
    let mut a = 0.0;
    while a < horizon {
        let b = a + step.max(1e-4 * a);
        if (h(r, v, d, a) < 0.0) != (h(r, v, d, b) < 0.0) {
            let (mut lo, mut hi) = (a, b);
            for _ in 0..100 {
                let mid = 0.5 * (lo + hi);
                if (h(r, v, d, lo) < 0.0) == (h(r, v, d, mid) < 0.0) {
                    lo = mid;
                } else {
                    hi = mid;
                }
            }
            return Some(0.5 * (lo + hi));
        }
        a = b;
    }
    None
}

/// r = r_E - r_P and v = v_E - v_P of a standard-model pair.
fn relative(x: &[[f64; 6]; 2]) -> ([f64; 3], [f64; 3]) {
    let pos = |s: &[f64; 6]| [s[0], s[1], s[2]];
    let r = sub(&pos(&x[1]), &pos(&x[0]));
    let v = sub(
        &velocity(x[1][3], x[1][4], x[1][5]),
        &velocity(x[0][3], x[0][4], x[0][5]),
    );
    (r, v)
}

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

/// l of Eqs 6-96..6-98 for the relative state of `x` with D = F_P - F_E under `rule`: as
/// printed, (r + v tau)/(R + D tau^2/2) at the first positive root of the scan, taken
/// literally (a unit vector at a root by Eq. 6-93) and rescaled only by the scan's rounding;
/// under the rule, at the first valid root. The line of sight where there is no root.
fn direction(x: &[[f64; 6]; 2], d: f64, rule: Rule) -> [f64; 3] {
    let (r, v) = relative(x);
    let tau = match rule {
        Rule::Printed => first_positive_root(&r, &v, d, 1e6, 1e-3),
        Rule::Valid => first_valid_root(&r, &v, d, 1e6, 1e-3),
    };
    match tau {
        Some(tau) => {
            let l = scale(1.0 / (R + 0.5 * d * tau * tau), &axpy(&r, tau, &v));
            assert!((norm(&l) - 1.0).abs() < 1e-6, "|l| = {}", norm(&l));
            unit(&l).unwrap()
        }
        None => unit(&r).unwrap(),
    }
}

#[test]
fn printed_direction_is_eqs_6_96_to_6_98_with_the_sign_of_the_denominator() {
    // Brute force: the first positive root of Eq. (6-93) by a scan, and l taken literally as
    // (r + v tau)/(R + D tau^2/2). Both signs of D; the printed law must agree at every start,
    // the validity rule wherever the first positive root is valid.
    let (mut negative, mut differ) = (0, 0);
    for i in 0..200 {
        let x = standard_pair(0x6e96, i);
        let (r, v) = relative(&x);
        if dot(&r, &r) <= R * R {
            continue;
        }
        let d = if i % 2 == 0 { 20.0 } else { -20.0 };
        let (l, diag) = direction_or_los(&r, &v, R, d, Rule::Printed);
        let (lv, diag_v) = direction_or_los(&r, &v, R, d, Rule::Valid);
        match first_positive_root(&r, &v, d, 1e6, 1e-3) {
            Some(tau) => {
                let got = diag.time_to_go.expect("a positive root");
                assert!((got - tau).abs() <= 1e-8 * tau, "{i}: tau {got} vs {tau}");
                let den = R + 0.5 * d * tau * tau;
                let want = scale(1.0 / den, &axpy(&r, tau, &v));
                assert!(norm(&sub(&l, &want)) <= 1e-6, "{i}: {l:?} vs {want:?}");
                assert!(!diag.fallback);
                if den < 0.0 {
                    // the sign kept: l points away from r + v tau
                    negative += 1;
                    assert!(dot(&l, &axpy(&r, tau, &v)) < 0.0, "{i}");
                    assert_ne!(diag_v.time_to_go, Some(got), "{i}: the rule skips it");
                } else {
                    assert_eq!(diag_v.time_to_go, Some(got), "{i}");
                    assert_eq!(lv, l, "{i}: same root, same direction, bit for bit");
                }
            }
            None => {
                assert!(diag.fallback && diag.time_to_go.is_none(), "{i}: {diag:?}");
                assert_eq!(l, unit(&r).unwrap(), "{i}: the line of sight");
            }
        }
        differ += usize::from(lv != l);
    }
    assert!(
        negative >= 10,
        "only {negative} starts with R + D tau^2/2 < 0"
    );
    assert_eq!(
        differ, negative,
        "the laws differ exactly where the root is spurious"
    );
}

#[test]
fn lift_lies_in_the_plane_of_l_and_v_with_the_printed_magnitude() {
    let m = standard();
    for i in 0..150 {
        let x = standard_pair(0x7e7, i);
        for (variant, rule) in [Variant::Pseudo, Variant::Bang, Variant::Energy]
            .into_iter()
            .flat_map(|v| [(v, Rule::Printed), (v, Rule::Valid)])
        {
            let f = forces(&m, &x, variant);
            let l = direction(&x, f[0] - f[1], rule);
            for who in Player::BOTH {
                let me = &x[who.index()];
                let a = &m.aircraft[who.index()];
                let mut law = Pseudo::with_rule(variant, rule);
                let u = law.decide(&observe(&m, &x, who)).control;
                let vhat = flight_frame(me[4], me[5])[0];
                let lift = lift_vector(me, &u);
                let ln = normal_part(&l, &vhat);
                let sin_lv = norm(&cross(&l, &vhat)); // |l x V^| = sqrt(1 - (l.V^)^2)
                let ctx = format!("{variant:?} {rule:?} {who} start {i}: {u:?}");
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
