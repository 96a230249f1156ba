//! The game of kind of the vectogram model (src/kind): reduction, classification, the
//! closed-form double-root surfaces, the capture margin, and verification by play.

use dogfight_core::kind::barrier::{
    cusp_tau, double_root_curve, double_root_state, first_root_surface, tau_max,
};
use dogfight_core::kind::escape::g;
use dogfight_core::kind::play::{self, play, rotate, start_from, PlayOptions};
use dogfight_core::kind::{
    capture_margin, classify, reduce, Axis, Class, KindParams, Reduced, Tangency,
};
use dogfight_core::model::Vectogram;
use dogfight_core::quartic::time_to_go;
use dogfight_core::strategy::vectogram::VectogramLaw;
use dogfight_core::{geom, Error};
use proptest::prelude::*;

mod common;

const R: f64 = 5000.0;

/// a / |a| for |a| > 1e-3 (a uniform direction from a uniform point of the cube).
fn unit(a: [f64; 3]) -> Option<[f64; 3]> {
    geom::unit(&a).filter(|_| geom::norm(&a) > 1e-3)
}

/// Smallest gap between consecutive roots, relative to the larger magnitude (near a double
/// root the count is decided by rounding, so those cases are not compared exactly).
fn min_gap(roots: &[f64]) -> f64 {
    roots
        .windows(2)
        .map(|w| (w[1] - w[0]) / w[0].abs().max(w[1].abs()).max(1e-300))
        .fold(f64::INFINITY, f64::min)
}

fn arb_state() -> impl Strategy<Value = ([f64; 3], [f64; 3], f64)> {
    (
        prop::array::uniform3(-1.0f64..1.0),
        prop::array::uniform3(-1.0f64..1.0),
        3.6f64..5.0,
        0.0f64..3000.0,
        -300.0f64..300.0,
    )
        .prop_filter_map("degenerate direction", |(a, b, lr, sv, d)| {
            let (ua, ub) = (unit(a)?, unit(b)?);
            let rr = 10f64.powf(lr);
            Some((
                [rr * ua[0], rr * ua[1], rr * ua[2]],
                [sv * ub[0], sv * ub[1], sv * ub[2]],
                d,
            ))
        })
}

proptest! {
    #![proptest_config(common::proptest_config(2000))]

    /// The quartic's roots from the full 6-D relative state equal those from its three
    /// invariants.
    #[test]
    fn roots_from_invariants_equal_roots_from_full_state((r, v, d) in arb_state()) {
        let full = time_to_go(r, v, R, d);
        let p = KindParams::new(R, d).unwrap();
        let c = classify(&p, &reduce(r, v));
        let (a, b) = (full.roots.as_slice(), c.roots.as_slice());
        if min_gap(a) > 1e-5 && min_gap(b) > 1e-5 {
            prop_assert_eq!(a.len(), b.len(), "{:?} vs {:?}", a, b);
            for (x, y) in a.iter().zip(b) {
                prop_assert!((x - y).abs() <= 1e-9 * x.abs().max(1e-3), "{:?} vs {:?}", a, b);
            }
            prop_assert_eq!(full.valid_positive, c.valid_positive as usize);
            match (full.value, c.value) {
                (Some(x), Some(y)) if r.iter().map(|x| x * x).sum::<f64>() > R * R => {
                    prop_assert!((x - y).abs() <= 1e-9 * x);
                }
                (None, None) => {}
                (_, Some(_)) if c.class == Class::Inside => {}
                (x, y) => prop_assert!(false, "value {:?} vs {:?}", x, y),
            }
        }
    }

    /// The classification does not change under a rotation of the full state.
    #[test]
    fn classification_is_rotation_invariant(
        (r, v, d) in arb_state(),
        q in prop::array::uniform4(-1.0f64..1.0),
    ) {
        prop_assume!(q.iter().map(|x| x * x).sum::<f64>() > 1e-2);
        let p = KindParams::new(R, d).unwrap();
        let a = classify(&p, &reduce(r, v));
        let b = classify(&p, &reduce(rotate(q, &r), rotate(q, &v)));
        if min_gap(a.roots.as_slice()) > 1e-5 && min_gap(b.roots.as_slice()) > 1e-5 {
            prop_assert_eq!(a.class, b.class);
            prop_assert_eq!(a.valid_positive, b.valid_positive);
            match (a.value, b.value) {
                (Some(x), Some(y)) => prop_assert!((x - y).abs() <= 1e-9 * x.max(1e-9)),
                (None, None) => {}
                (x, y) => prop_assert!(false, "{:?} vs {:?}", x, y),
            }
        }
        let (sa, sb) = (reduce(r, v), reduce(rotate(q, &r), rotate(q, &v)));
        prop_assert!((sa.rho - sb.rho).abs() <= 1e-12 * sa.rho);
        prop_assert!((sa.v_r - sb.v_r).abs() <= 1e-9 * (1.0 + sa.v_r.abs() + sa.v_t));
        prop_assert!((sa.v_t - sb.v_t).abs() <= 1e-9 * (1.0 + sa.v_r.abs() + sa.v_t));
    }

    /// States built on the double-root surface (closed form) have a double root there, and
    /// moving v_t off it by a relative 1e-6 changes the count as the surface's kind says.
    #[test]
    fn constructed_surface_states_sit_on_the_surface(
        d in prop_oneof![-200.0f64..-5.0, 5.0f64..200.0],
        lrho in 0.01f64..1.0,
        u in 0.02f64..0.98,
    ) {
        let p = KindParams::new(R, d).unwrap();
        let rho = R * 10f64.powf(lrho);
        let tmax = tau_max(&p, rho).unwrap();
        let tau = u * tmax;
        let Some(dr) = double_root_state(&p, rho, tau) else {
            return Err(TestCaseError::fail("no state inside the range"));
        };
        let s = dr.state;
        prop_assume!(s.v_t > 1e-3 * s.v_r.abs());
        // near the cusp the jump and fold branches are closer than the displacement below
        prop_assume!(cusp_tau(&p, rho).is_none_or(|tc| (tau - tc).abs() > 0.05 * tc));
        // the defining equations |z| = s and z.v = s D tau
        let sr = p.radius_at(tau);
        prop_assert!(g(&p, &s, tau).abs() <= 1e-9 * sr.max(R));
        let (a, b) = (rho + s.v_r * tau, s.v_t * tau);
        let zv = a * s.v_r + b * s.v_t;
        prop_assert!((zv - sr * d * tau).abs() <= 1e-8 * (sr * d * tau).abs().max(1.0) * 10.0);
        // the solver's roots: a (near-)double root at tau. The state is on the surface only
        // to the rounding of its construction, so the double root may instead have split
        // into a complex pair: then the quartic must vanish at tau to within that rounding
        // (64 eps of the sum of its terms' magnitudes; the solver's own bound is 8 eps), and
        // the side checks below decide.
        let c = classify(&p, &s);
        let near: Vec<f64> = c.roots.iter().copied().filter(|x| (x - tau).abs() <= 1e-4 * tau).collect();
        let q = s.quartic(&p);
        let (pv, sv) = q.iter().rev().fold((0.0, 0.0), |(a, b), k| (a * tau + k, b * tau + k.abs()));
        prop_assert!(
            near.len() >= 2 || c.tangency.is_some() || pv.abs() <= 64.0 * f64::EPSILON * sv,
            "roots {:?} tau {} p(tau) {:e} of {:e}", c.roots, tau, pv, sv
        );
        // and either side
        let h = 1e-6 * s.v_t;
        let lo = classify(&p, &Reduced::new(rho, s.v_r, s.v_t - h));
        let hi = classify(&p, &Reduced::new(rho, s.v_r, s.v_t + h));
        let k = match dr.tangency {
            Tangency::Barrier => { prop_assert_eq!((lo.class, hi.class), (Class::Two, Class::Escape)); 0 }
            Tangency::Jump => {
                prop_assert_eq!((lo.class, hi.class), (Class::Three, Class::One));
                // the Value jumps from ~tau to the other root
                let other = dr.other.unwrap();
                prop_assert!((lo.value.unwrap() - tau).abs() <= 1e-2 * tau);
                prop_assert!((hi.value.unwrap() - other).abs() <= 1e-3 * other, "{:?} vs {}", hi, other);
                1
            }
            Tangency::Fold => {
                // the re-entry pair appears on one side (which one depends on the branch)
                prop_assert!(matches!((lo.class, hi.class), (Class::Three, Class::One) | (Class::One, Class::Three)));
                // the Value does not jump: it is the other root on both sides
                let other = dr.other.unwrap();
                prop_assert!((lo.value.unwrap() - other).abs() <= 1e-3 * other);
                prop_assert!((hi.value.unwrap() - other).abs() <= 1e-3 * other);
                2
            }
            Tangency::Cusp => 3,
        };
        prop_assert!(k < 3);
        // D < 0 always barrier, D > 0 never
        prop_assert_eq!(d < 0.0, dr.tangency == Tangency::Barrier);
    }

    /// first_root_surface inverts the parametrisation on the first-root branch.
    #[test]
    fn first_root_surface_inverts_the_parametrisation(
        d in prop_oneof![-200.0f64..-5.0, 5.0f64..200.0, Just(0.0)],
        lrho in 0.01f64..1.0,
        u in 0.02f64..0.98,
    ) {
        let p = KindParams::new(R, d).unwrap();
        let rho = R * 10f64.powf(lrho);
        let end = cusp_tau(&p, rho).or(tau_max(&p, rho)).unwrap();
        let end = if end.is_finite() { end } else { 30.0 };
        let tau = u * end;
        let dr = double_root_state(&p, rho, tau).unwrap();
        prop_assert!(dr.tangency == Tangency::Barrier || dr.tangency == Tangency::Jump);
        let back = first_root_surface(&p, rho, dr.state.v_r).unwrap();
        prop_assert!((back.tau - tau).abs() <= 1e-9 * tau, "{} vs {}", back.tau, tau);
        prop_assert!((back.state.v_t - dr.state.v_t).abs() <= 1e-6 * (1.0 + dr.state.v_t));
    }

    /// The capture margin G = max g agrees with a brute-force scan of g over tau.
    #[test]
    fn capture_margin_is_the_max_of_g(
        d in prop_oneof![-200.0f64..-1.0, Just(0.0)],
        lrho in 0.01f64..1.0,
        vr in -3000.0f64..1000.0,
        vt in 0.0f64..3000.0,
    ) {
        let p = KindParams::new(R, d).unwrap();
        let s = Reduced::new(R * 10f64.powf(lrho), vr, vt);
        let gm = capture_margin(&p, &s);
        let top = 4.0 * s.rho / (vr.hypot(vt) + 1.0) + if d < 0.0 { 2.0 * p.valid_horizon() } else { 0.0 };
        let scan = (0..=20000).map(|i| g(&p, &s, top * i as f64 / 20000.0)).fold(f64::NEG_INFINITY, f64::max);
        prop_assert!(gm >= scan - 1e-9 * R, "G {} below a scanned value {}", gm, scan);
        prop_assert!(gm <= scan + 1e-3 * R, "G {} far above the scan {}", gm, scan);
        // and the sign of G is the classification
        let c = classify(&p, &s);
        if gm.abs() > 1e-6 * R {
            prop_assert_eq!(gm > 0.0, c.class.captured(), "G {} class {:?}", gm, c.class);
        }
    }
}

/// Exactly representable states with an exact double root: the multiplicity rule sees it.
#[test]
fn exact_jump_state() {
    // R = 1, D = 2, rho = 1.25, tau = 0.5: v_r = -1, v_t = 2 (lengths scaled by 4096).
    let p = KindParams::new(4096.0, 8192.0).unwrap();
    let s = Reduced::new(5120.0, -4096.0, 8192.0);
    let dr = double_root_state(&p, 5120.0, 0.5).unwrap();
    assert_eq!(dr.state, s, "the closed form is exact here");
    assert_eq!(dr.tangency, Tangency::Jump);
    let c = classify(&p, &s);
    assert_eq!(c.class, Class::Three);
    assert_eq!(c.tangency, Some(Tangency::Jump));
    assert!((c.value.unwrap() - 0.5).abs() <= 1e-15);
    // the re-entry: -tau + sqrt(tau^2 + 4 (rho^2 - R^2)/(D^2 tau^2)) = -0.5 + sqrt(2.5)
    let other = -0.5 + 2.5f64.sqrt();
    assert!((c.roots[3] - other).abs() <= 1e-14);
    // just across: one root, the Value jumps to the re-entry
    let across = classify(&p, &Reduced::new(5120.0, -4096.0, 8192.0 * (1.0 + 1e-9)));
    assert_eq!(across.class, Class::One);
    assert!((across.value.unwrap() - other).abs() <= 1e-6);
    let before = classify(&p, &Reduced::new(5120.0, -4096.0, 8192.0 * (1.0 - 1e-9)));
    assert_eq!(before.class, Class::Three);
    assert!((before.value.unwrap() - 0.5).abs() <= 1e-3);
}

#[test]
fn exact_barrier_state() {
    // R = 3.25, D = -6, rho = 5, tau = 0.5: s = 2.5, a = 2, b = 1.5; v_r = -6, v_t = 3.
    let p = KindParams::new(3.25, -6.0).unwrap();
    let s = Reduced::new(5.0, -6.0, 3.0);
    assert_eq!(double_root_state(&p, 5.0, 0.5).unwrap().state, s);
    let c = classify(&p, &s);
    assert_eq!(c.class, Class::Two);
    assert_eq!(c.tangency, Some(Tangency::Barrier));
    assert_eq!(c.value, Some(c.roots[1]));
    assert!((c.value.unwrap() - 0.5).abs() <= 1e-15);
    assert!(capture_margin(&p, &s).abs() <= 1e-14);
    let out = Reduced::new(5.0, -6.0, 3.0 + 1e-9);
    assert_eq!(classify(&p, &out).class, Class::Escape);
    assert!(capture_margin(&p, &out) < 0.0);
    let inn = Reduced::new(5.0, -6.0, 3.0 - 1e-9);
    assert_eq!(classify(&p, &inn).class, Class::Two);
    assert!(capture_margin(&p, &inn) > 0.0);
}

#[test]
fn cusp_is_a_triple_root() {
    let p = KindParams::new(R, 34.5).unwrap();
    let rho = 8000.0;
    let tc = cusp_tau(&p, rho).unwrap();
    let dr = double_root_state(&p, rho, tc).unwrap();
    // the deflated root coincides with the double root
    assert!((dr.other.unwrap() - tc).abs() <= 1e-9 * tc);
    let c = classify(&p, &dr.state);
    let near = c
        .roots
        .iter()
        .filter(|x| (**x - tc).abs() <= 2e-3 * tc)
        .count();
    assert_eq!(near, 3, "roots {:?} near {tc}", c.roots);
    // jump below the cusp, fold above
    assert_eq!(
        double_root_state(&p, rho, 0.9 * tc).unwrap().tangency,
        Tangency::Jump
    );
    assert_eq!(
        double_root_state(&p, rho, 1.1 * tc).unwrap().tangency,
        Tangency::Fold
    );
}

/// Far from every surface the classes follow from elementary reasoning.
#[test]
fn far_from_the_surfaces() {
    let pos = KindParams::new(R, 34.5).unwrap();
    let zero = KindParams::new(R, 0.0).unwrap();
    let neg = KindParams::new(R, -20.0).unwrap();
    // D > 0: even opening fast there is (one) root: the faster pursuer catches up
    let c = classify(&pos, &Reduced::new(20000.0, 2000.0, 500.0));
    assert_eq!(c.class, Class::One);
    // head on, closing: one root at the entry (no exit before the re-entry is possible)
    let c = classify(&pos, &Reduced::new(20000.0, -1000.0, 0.0));
    assert!(c.class.captured());
    // D = 0: capture iff the drift line passes within R (miss distance rho v_t / |v|)
    for (vt, captured) in [
        (100.0, true),
        (490.0, true),
        (510.0, false),
        (2000.0, false),
    ] {
        let s = Reduced::new(
            10000.0,
            -1000.0 * (1.0f64 - (vt / 1000.0) * (vt / 1000.0)).max(0.0).sqrt(),
            vt,
        );
        let miss = s.rho * s.v_t / s.v_r.hypot(s.v_t);
        assert_eq!(miss < R, captured);
        let c = classify(&zero, &s);
        assert_eq!(c.class.captured(), captured, "v_t {vt}: {c:?}");
        if captured {
            assert_eq!(c.class, Class::Two);
        }
    }
    // D = 0 opening: escape
    assert_eq!(
        classify(&zero, &Reduced::new(10000.0, 10.0, 0.0)).class,
        Class::Escape
    );
    // D < 0: opening escapes, fast head-on closing is captured (two valid roots)
    assert_eq!(
        classify(&neg, &Reduced::new(10000.0, 100.0, 0.0)).class,
        Class::Escape
    );
    assert_eq!(
        classify(&neg, &Reduced::new(10000.0, -3000.0, 10.0)).class,
        Class::Two
    );
    // inside
    assert_eq!(
        classify(&neg, &Reduced::new(4000.0, 100.0, 0.0)).class,
        Class::Inside
    );
    assert_eq!(
        classify(&neg, &Reduced::new(4000.0, 100.0, 0.0)).value,
        Some(0.0)
    );
    // non-finite input: undefined, no panic
    assert_eq!(
        classify(&neg, &Reduced::new(f64::NAN, 1.0, 1.0)).class,
        Class::Undefined
    );
    assert_eq!(
        classify(&neg, &Reduced::new(1e300, 1e300, 1.0)).class,
        Class::Undefined
    );
}

#[test]
fn curve_points_are_on_the_surface_and_ordered() {
    for d in [-20.0, 0.0, 34.5] {
        let p = KindParams::new(R, d).unwrap();
        for rho in [6000.0, 12000.0, 30000.0] {
            let curve = double_root_curve(&p, rho, 4000.0, 64);
            assert!(curve.len() >= 64, "d {d} rho {rho}: {} points", curve.len());
            for w in curve.windows(2) {
                assert!(w[0].tau < w[1].tau);
            }
            for pt in &curve {
                assert!(g(&p, &pt.state, pt.tau).abs() <= 1e-8 * R);
                assert!(pt.state.v_t >= 0.0 && pt.state.v_r < 0.0);
            }
            if d <= 0.0 {
                assert!(curve.iter().all(|x| x.tangency == Tangency::Barrier));
            }
        }
    }
}

#[test]
fn bad_parameters_are_errors() {
    let field = |e: Error| match e {
        Error::InvalidField { field, .. } => field,
        other => panic!("{other:?}"),
    };
    assert_eq!(
        field(KindParams::from_forces(R, 0.0, 100.0).unwrap_err()),
        "fp"
    );
    assert_eq!(
        field(KindParams::from_forces(R, 100.0, -1.0).unwrap_err()),
        "fe"
    );
    assert_eq!(
        field(KindParams::from_forces(R, f64::NAN, 1.0).unwrap_err()),
        "fp"
    );
    assert_eq!(
        field(KindParams::from_forces(R, 1.0, f64::INFINITY).unwrap_err()),
        "fe"
    );
    assert_eq!(
        field(KindParams::new(0.0, 1.0).unwrap_err()),
        "capture_radius"
    );
    assert_eq!(field(KindParams::new(R, f64::NAN).unwrap_err()), "d");
    assert_eq!(field(Axis::parse("rho", "9000:6000:5").unwrap_err()), "rho");
    assert_eq!(field(Axis::parse("vr", "0:1:0").unwrap_err()), "vr");
    assert_eq!(field(Axis::parse("vt", "1:1:3").unwrap_err()), "vt");
    assert_eq!(field(Axis::parse("vt", "0:x:3").unwrap_err()), "vt");
    assert_eq!(field(Axis::parse("vt", "0:1").unwrap_err()), "vt");
    assert_eq!(field(Axis::parse("vt", "0:1:-2").unwrap_err()), "vt");
    assert_eq!(field(Axis::parse("vt", "nan:1:3").unwrap_err()), "vt.min");
    let a = Axis::parse("vt", "0:3000:4").unwrap();
    assert_eq!(
        a.values().collect::<Vec<_>>(),
        vec![0.0, 1000.0, 2000.0, 3000.0]
    );
    assert_eq!(Axis::parse("rho", "7000").unwrap().n, 1);
    // out-of-range surface queries are None, not panics
    let p = KindParams::new(R, -20.0).unwrap();
    assert!(double_root_state(&p, 4000.0, 1.0).is_none());
    assert!(double_root_state(&p, 8000.0, -1.0).is_none());
    assert!(double_root_state(&p, 8000.0, 1e9).is_none());
    assert!(first_root_surface(&p, 8000.0, f64::NAN).is_none());
    assert!(double_root_curve(&p, f64::NAN, 1000.0, 10).is_empty());
}

/// Play: just inside the barrier (D < 0) the pursuer's vectogram law captures, by the
/// Value, against every evader; just outside, the escape law keeps the range above R + |G|
/// against every pursuer.
#[test]
fn play_across_the_barrier() {
    let forces = [0.9 * 181.5, 181.5];
    let p = KindParams::from_forces(R, forces[0], forces[1]).unwrap();
    for (rho, vr) in [(10000.0, -1500.0), (20000.0, -2500.0), (7000.0, -600.0)] {
        let b = first_root_surface(&p, rho, vr).unwrap();
        for dv in [-2.0, 2.0] {
            let s = Reduced::new(rho, vr, b.state.v_t + dv);
            let ch = play::check(forces, R, &s, b.tau, dv, 0.01);
            assert!(ch.passed(1e-6), "{ch:?}");
            assert_eq!(ch.value.is_some(), dv < 0.0);
            if dv > 0.0 {
                // the escape law's guarantee, |r| >= R + |G|, is sharp (the symmetric law
                // as the pursuer attains it)
                let worst = ch.worst(R);
                assert!(
                    worst >= -ch.margin * (1.0 - 1e-6),
                    "{worst} vs {}",
                    ch.margin
                );
                assert!(
                    worst <= -ch.margin * 1.01 + 1e-6,
                    "{worst} vs {}",
                    ch.margin
                );
            } else {
                // vectogram vs vectogram takes exactly the Value
                let vv = ch.plays.iter().find(|x| x.0 == "vectogram").unwrap().1;
                assert!((vv.capture_time.unwrap() - ch.value.unwrap()).abs() <= 1e-6);
            }
        }
    }
}

/// D > 0: across the jump surface the Value jumps, and play shows it: the evader's
/// vectogram law is caught at about the first root on one side and only at the former third
/// root on the other.
#[test]
fn play_across_the_jump() {
    let forces = [216.0, 181.5];
    let p = KindParams::from_forces(R, forces[0], forces[1]).unwrap();
    let rho = 12000.0;
    let vr = -1500.0;
    let b = first_root_surface(&p, rho, vr).unwrap();
    assert_eq!(b.tangency, Tangency::Jump);
    let model = Vectogram::new(forces);
    let mut times = Vec::new();
    for dv in [-1.0, 1.0] {
        let s = Reduced::new(rho, vr, b.state.v_t + dv);
        let c = classify(&p, &s);
        let start = start_from(&s, [0.3, 0.1, 0.9, -0.2], [1000.0, 0.0, 0.0]);
        let res = play(
            &model,
            R,
            start,
            &mut VectogramLaw,
            &mut VectogramLaw,
            PlayOptions {
                dt: 0.01,
                horizon: 3.0 * c.value.unwrap(),
            },
        );
        let t = res.capture_time.unwrap();
        assert!((t - c.value.unwrap()).abs() <= 1e-6, "{t} vs {:?}", c.value);
        times.push(t);
    }
    assert!((times[0] - b.tau).abs() <= 0.05 * b.tau);
    assert!((times[1] - b.other.unwrap()).abs() <= 0.01 * b.other.unwrap());
    assert!(times[1] > 2.0 * times[0]);
}

/// The independent level-set (time-to-reach) computation agrees with the algebra: most
/// nodes classified alike, and the barrier within a grid cell of the closed form.
#[test]
fn level_set_agrees_with_the_algebra() {
    use dogfight_core::kind::level_set::{agreement, reach};
    for d in [-18.15, 0.0] {
        let p = KindParams::new(R, d).unwrap();
        let ls = reach(
            &p,
            [
                (3000.0, 19000.0, 17),
                (-2500.0, 500.0, 31),
                (0.0, 1500.0, 16),
            ],
            0.2,
            16.0,
            8,
        );
        let a = agreement(&p, &ls);
        let frac = a.agree as f64 / a.nodes as f64;
        assert!(frac > 0.93, "D {d}: {a:?}");
        assert!(a.columns > 50, "D {d}: {a:?}");
        assert!(a.median_surface_error < a.vt_spacing, "D {d}: {a:?}");
        // and it is not trivially agreeing: both outcomes occur on the grid
        let captured = ls.phi.iter().filter(|x| **x <= 0.0).count();
        assert!(captured > 0 && captured < ls.phi.len());
    }
}
