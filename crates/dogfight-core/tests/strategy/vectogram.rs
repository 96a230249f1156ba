//! `vectogram` (Eqs 6-95..6-98): both players push along l = m = (r + v tau)/|r + v tau| with
//! tau the smallest valid root of (6-95), and with both on the law capture comes at tau.
//! The roots are found here by scanning g(tau) = R + D tau^2/2 - |r + v tau| (Eq. 6-93), not
//! by the quartic solver.

use super::{observe, R};
use crate::common::Rng;
use dogfight_core::geom::{axpy, dot, norm, scale, sub, unit};
use dogfight_core::model::Vectogram;
use dogfight_core::solve::engage::{simulate, EngageOptions, EngageProblem, Outcome};
use dogfight_core::solve::limits::Limits;
use dogfight_core::strategy::vectogram::VectogramLaw;
use dogfight_core::strategy::Strategy;
use dogfight_core::Player;

/// g(tau) of Eq. (6-93): zero at a root of (6-95), valid where R + D tau^2/2 > 0.
pub fn g(r: &[f64; 3], v: &[f64; 3], d: f64, tau: f64) -> f64 {
    R + 0.5 * d * tau * tau - norm(&axpy(r, tau, v))
}

/// The first tau in (0, horizon] where g changes sign with R + D tau^2/2 > 0, by a scan with
/// step max(h, 1e-4 tau) and bisection.
pub fn first_valid_root(r: &[f64; 3], v: &[f64; 3], d: f64, horizon: f64, h: f64) -> Option<f64> {
    let mut a = 0.0;
    while a < horizon {
        let b = a + h.max(1e-4 * a);
        if R + 0.5 * d * b * b <= 0.0 {
            return None;
        }
        if (g(r, v, d, a) < 0.0) != (g(r, v, d, b) < 0.0) {
            let (mut lo, mut hi) = (a, b);
            for _ in 0..100 {
                let mid = 0.5 * (lo + hi);
                if (g(r, v, d, lo) < 0.0) == (g(r, v, d, mid) < 0.0) {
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

/// A vectogram pair `[x_P, x_E]` from stream `i` of `seed`: range 6,000-30,000 ft, speeds
/// 500-1500 ft/s, any directions.
pub fn vectogram_pair(seed: u64, i: u64) -> [[f64; 6]; 2] {
    let mut rng = Rng::stream(seed, i);
    let d = rng.uniform(6000.0, 30000.0);
    let pos = scale(d, &rng.unit_vector());
    let vp = scale(rng.uniform(500.0, 1500.0), &rng.unit_vector());
    let ve = scale(rng.uniform(500.0, 1500.0), &rng.unit_vector());
    [
        [0.0, 0.0, 0.0, vp[0], vp[1], vp[2]],
        [pos[0], pos[1], pos[2], ve[0], ve[1], ve[2]],
    ]
}

fn relative(x: &[[f64; 6]; 2]) -> ([f64; 3], [f64; 3]) {
    let part = |s: &[f64; 6], k: usize| [s[k], s[k + 1], s[k + 2]];
    (
        sub(&part(&x[1], 0), &part(&x[0], 0)),
        sub(&part(&x[1], 3), &part(&x[0], 3)),
    )
}

#[test]
fn direction_is_r_plus_v_tau_at_the_smallest_valid_root() {
    let mut with_root = 0;
    for i in 0..300 {
        let x = vectogram_pair(0x6e95, i);
        let forces = if i % 2 == 0 {
            [160.0, 140.0]
        } else {
            [140.0, 160.0]
        };
        let m = Vectogram::new(forces);
        let d = forces[0] - forces[1];
        let (r, v) = relative(&x);
        let expect = first_valid_root(&r, &v, d, 1e6, 1e-3);
        for who in Player::BOTH {
            let dec = VectogramLaw.decide(&observe(&m, &x, who));
            let l = dec.control.0;
            match expect {
                Some(tau) => {
                    let got = dec.diagnostics.time_to_go.expect("a valid root");
                    assert!((got - tau).abs() <= 1e-9 * tau, "{i}: tau {got} vs {tau}");
                    let want = unit(&axpy(&r, tau, &v)).unwrap();
                    assert!(
                        norm(&sub(&l, &want)) <= 1e-8,
                        "{i} {who}: {l:?} vs {want:?}"
                    );
                    assert!(!dec.diagnostics.fallback);
                }
                None => {
                    // no valid root: the documented fallback, the line of sight
                    assert!(dec.diagnostics.fallback, "{i}: {:?}", dec.diagnostics);
                    let los = unit(&r).unwrap();
                    assert!(norm(&sub(&l, &los)) <= 1e-15, "{i}");
                }
            }
        }
        with_root += expect.is_some() as usize;
    }
    assert!(
        with_root > 100 && with_root < 290,
        "{with_root} of 300 with a root"
    );
}

#[test]
fn both_on_the_law_capture_at_its_time_to_go() {
    let m = Vectogram::new([200.0, 100.0]);
    let mut n = 0;
    for i in 0..80 {
        let x = vectogram_pair(0x6e96, i);
        let (r, v) = relative(&x);
        if dot(&r, &r) <= R * R {
            continue;
        }
        let Some(tau) = first_valid_root(&r, &v, 100.0, 1e6, 1e-3).filter(|&t| t < 60.0) else {
            continue;
        };
        let opts = EngageOptions {
            max_time: 2.0 * tau + 10.0,
            // (the vectogram model has no speed limit of its own; the default guards the
            // standard model)
            limits: Limits {
                max_speed: 1e5,
                ..Default::default()
            },
            ..Default::default()
        };
        let ep = EngageProblem::from_states(m.clone(), x, R, opts).unwrap();
        let run = simulate(&ep, &mut VectogramLaw, &mut VectogramLaw);
        assert_eq!(
            run.outcome,
            Outcome::Captured,
            "{i}: {:?} tau {tau}",
            run.stop_detail
        );
        let tc = run.capture_time.unwrap();
        assert!(
            (tc - tau).abs() <= 1e-6 * tau,
            "{i}: capture at {tc}, tau {tau}"
        );
        n += 1;
    }
    assert!(n >= 20, "{n}");
}
