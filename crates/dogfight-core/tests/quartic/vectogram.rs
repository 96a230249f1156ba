//! The vectogram quartic (Eq. 6-95) and its time-to-go.

use super::companion::eig_roots;
use super::*;

// ------------------------------------------------------------------------------------
// The vectogram quartic
// ------------------------------------------------------------------------------------

const BIG_R: f64 = 5000.0;

/// Uniform on the unit sphere.
fn unit3() -> impl Strategy<Value = [f64; 3]> {
    (-1.0f64..1.0, 0.0f64..std::f64::consts::TAU).prop_map(|(z, phi)| {
        let s = (1.0 - z * z).sqrt();
        [s * phi.cos(), s * phi.sin(), z]
    })
}

/// A uniformly distributed unit quaternion (Shoemake).
fn unit_quaternion() -> impl Strategy<Value = [f64; 4]> {
    (0.0f64..1.0, 0.0f64..1.0, 0.0f64..1.0).prop_map(|(u1, u2, u3)| {
        let tau = std::f64::consts::TAU;
        let (a, b) = ((1.0 - u1).sqrt(), u1.sqrt());
        [
            a * (tau * u2).sin(),
            a * (tau * u2).cos(),
            b * (tau * u3).sin(),
            b * (tau * u3).cos(),
        ]
    })
}

/// r with |r| log-uniform in 1e3..1e5, v with |v| in 0..3000, D in -300..300.
fn engagement() -> impl Strategy<Value = ([f64; 3], [f64; 3], f64)> {
    (
        unit3(),
        3.0f64..5.0,
        unit3(),
        0.0f64..3000.0,
        -300.0f64..300.0,
    )
        .prop_map(|(ur, lr, uv, sv, d)| {
            let rr = 10f64.powf(lr);
            (
                [ur[0] * rr, ur[1] * rr, ur[2] * rr],
                [uv[0] * sv, uv[1] * sv, uv[2] * sv],
                d,
            )
        })
}

fn rotate(qu: [f64; 4], a: &[f64; 3]) -> [f64; 3] {
    let [w, x, y, z] = qu;
    let m = [
        [
            1.0 - 2.0 * (y * y + z * z),
            2.0 * (x * y - w * z),
            2.0 * (x * z + w * y),
        ],
        [
            2.0 * (x * y + w * z),
            1.0 - 2.0 * (x * x + z * z),
            2.0 * (y * z - w * x),
        ],
        [
            2.0 * (x * z - w * y),
            2.0 * (y * z + w * x),
            1.0 - 2.0 * (x * x + y * y),
        ],
    ];
    [dot(&m[0], a), dot(&m[1], a), dot(&m[2], a)]
}

#[test]
fn vectogram_coefficients() {
    let r = [1000.0, -2000.0, 500.0];
    let v = [-300.0, 100.0, 50.0];
    let c = vectogram_quartic(r, v, BIG_R, 40.0);
    assert_eq!(
        c,
        [
            BIG_R * BIG_R - dot(&r, &r),
            -2.0 * dot(&r, &v),
            40.0 * BIG_R - dot(&v, &v),
            0.0,
            400.0
        ]
    );
}

proptest! {
    #![proptest_config(config(20000))]

    /// Every valid root satisfies the capture geometry |r + v tau| = R + D tau^2 / 2
    /// (Eqs 6-90..6-93), to within the rounding of the quartic's terms; the counts have the
    /// parity the sign of D forces; `value` is the first valid positive root.
    #[test]
    fn roots_satisfy_the_capture_geometry((r, v, d) in engagement()) {
        let t = time_to_go(r, v, BIG_R, d);
        prop_assert!(t.error.is_none());
        assert_sorted(&t.roots);
        let mut first = None;
        for &tau in t.roots.iter() {
            let radius = BIG_R + 0.5 * d * tau * tau;
            if tau > 0.0 && radius > 0.0 {
                first = first.or(Some(tau));
                let reach = norm(&axpy(&r, tau, &v));
                let s = 0.25 * d * d * tau.powi(4)
                    + (d.abs() * BIG_R + dot(&v, &v)) * tau * tau
                    + 2.0 * norm(&r) * norm(&v) * tau
                    + BIG_R * BIG_R
                    + dot(&r, &r);
                let tol = 64.0 * EPS * s / (reach + radius);
                prop_assert!(
                    (reach - radius).abs() <= tol,
                    "tau {}: |r + v tau| = {} vs R + D tau^2/2 = {} (tol {:e})", tau, reach, radius, tol
                );
            }
        }
        prop_assert_eq!(t.value, first);
        prop_assert_eq!(t.positive, t.roots.iter().filter(|&&x| x > 0.0).count());
        prop_assert_eq!(t.inside, dot(&r, &r) < BIG_R * BIG_R);
        if !t.inside && d > 0.0 {
            prop_assert_eq!(t.valid_positive % 2, 1, "{:?}", t);
            prop_assert!(t.value.is_some());
        }
        if !t.inside && d < 0.0 {
            prop_assert_eq!(t.valid_positive % 2, 0, "{:?}", t);
        }
    }

    /// The roots depend on r and v only through |r|, r.v, |v|: a rotation leaves them
    /// unchanged to 1e-12 wherever they are well conditioned.
    #[test]
    fn rotation_invariance(
        (r, v, d) in engagement(),
        qu in unit_quaternion(),
    ) {
        let a = time_to_go(r, v, BIG_R, d);
        let b = time_to_go(rotate(qu, &r), rotate(qu, &v), BIG_R, d);
        let c = a.coefficients;
        // Skip the ill-conditioned (near-tangency, or |r| within rounding of R) cases: the
        // rotation perturbs the coefficients by O(eps), which moves such roots by far more.
        let crit = eig_roots(&[c[1], 2.0 * c[2], 3.0 * c[3], 4.0 * c[4], 0.0]);
        for z in crit.iter().filter(|z| z.1.abs() <= 1e-6 * z.0.abs()) {
            if p(&c, z.0).abs() <= 1e-6 * scale(&c, z.0) {
                return Ok(());
            }
        }
        prop_assert_eq!(a.roots.len(), b.roots.len(), "{:?} vs {:?}", a.roots, b.roots);
        // condition number with respect to the rounding of the terms r.r, r.v, v.v, R^2, D R
        let cond = |tau: f64| {
            let s = 0.25 * d * d * tau.powi(4)
                + (d.abs() * BIG_R + dot(&v, &v)) * tau * tau
                + 2.0 * norm(&r) * norm(&v) * tau.abs()
                + BIG_R * BIG_R
                + dot(&r, &r);
            s / (tau.abs() * dp(&c, tau).abs())
        };
        for (x, y) in a.roots.iter().zip(b.roots.iter()) {
            if cond(*x) < 1e2 {
                prop_assert!(rel(*x, *y) <= 1e-12, "{} vs {}", x, y);
            }
        }
        prop_assert_eq!(a.valid_positive, b.valid_positive);
    }
}

#[test]
fn tail_chase_and_head_on_analytic() {
    for (rho, s) in [
        (20000.0, 300.0),
        (5001.0, 1.0),
        (1e5, 2999.0),
        (7000.0, 0.5),
    ] {
        for u in [[1.0, 0.0, 0.0], [0.0, -0.6, 0.8], [0.48, 0.6, -0.64]] {
            let r = [rho * u[0], rho * u[1], rho * u[2]];
            // closing along the line of sight: v = -s u
            let v = [-s * u[0], -s * u[1], -s * u[2]];
            let t = time_to_go(r, v, BIG_R, 0.0);
            let want = (rho - BIG_R) / s;
            assert!(rel(t.value.unwrap(), want) < 1e-12, "{t:?} vs {want}");
            assert_eq!(t.roots.len(), 2);
            assert!(rel(t.roots[1], (rho + BIG_R) / s) < 1e-12, "{t:?}");
            // and with a force difference: rho - s tau = R + D tau^2 / 2
            for d in [50.0, -2.0, 1e-3, 300.0] {
                let t = time_to_go(r, v, BIG_R, d);
                let disc = s * s + 2.0 * d * (rho - BIG_R);
                if disc < 0.0 {
                    continue;
                }
                // tau = (rho - R) / (s/2 + sqrt(disc)/2) * 2 / 2, the stable form of
                // (-s + sqrt(disc)) / d
                let want = 2.0 * (rho - BIG_R) / (s + disc.sqrt());
                assert!(
                    rel(t.value.unwrap(), want) < 1e-12,
                    "D {d}: {t:?} vs {want}"
                );
            }
            // opening along the line of sight with D > 0: rho + s tau = R + D tau^2 / 2
            let v = [s * u[0], s * u[1], s * u[2]];
            for d in [50.0, 300.0, 1.0] {
                let t = time_to_go(r, v, BIG_R, d);
                let want = (s + (s * s + 2.0 * d * (rho - BIG_R)).sqrt()) / d;
                assert!(
                    rel(t.value.unwrap(), want) < 1e-12,
                    "D {d}: {t:?} vs {want}"
                );
                assert_eq!(t.valid_positive, 1, "{t:?}");
            }
            // opening with D <= 0: never captured
            for d in [0.0, -10.0] {
                assert_eq!(time_to_go(r, v, BIG_R, d).value, None);
            }
        }
    }
}

#[test]
fn vectogram_small_and_zero_d() {
    let r = [12000.0, -3000.0, 1500.0];
    let v = [-900.0, 350.0, -20.0];
    let q = dot(&r, &r);
    let rv = dot(&r, &v);
    let vv = dot(&v, &v);
    // D = 0: v.v tau^2 + 2 r.v tau + r.r - R^2 = 0
    let disc = rv * rv - vv * (q - BIG_R * BIG_R);
    assert!(disc > 0.0);
    let t1 = (q - BIG_R * BIG_R) / (-rv + disc.sqrt());
    let t2 = (-rv + disc.sqrt()) / vv;
    let t0 = time_to_go(r, v, BIG_R, 0.0);
    assert_eq!(t0.roots.len(), 2, "{t0:?}");
    assert!(
        rel(t0.roots[0], t1) < 1e-12 && rel(t0.roots[1], t2) < 1e-12,
        "{t0:?}"
    );
    assert_eq!(t0.value, Some(t0.roots[0]));
    // D = 1e-12: the same two plus +-~2|v|/D
    for d in [1e-12, -1e-12] {
        let t = time_to_go(r, v, BIG_R, d);
        assert_eq!(t.roots.len(), 4, "{t:?}");
        assert!(
            rel(t.roots[1], t1) < 1e-12 && rel(t.roots[2], t2) < 1e-12,
            "{t:?}"
        );
        let big = 2.0 * (vv - d * BIG_R).sqrt() / d.abs();
        assert!(
            rel(t.roots[3], big) < 1e-6 && rel(t.roots[0], -big) < 1e-6,
            "{t:?}"
        );
        assert_eq!(t.value, Some(t.roots[1]));
        // for D < 0 the huge root is spurious (R + D tau^2/2 < 0)
        assert_eq!(t.valid_positive, if d > 0.0 { 3 } else { 2 }, "{t:?}");
    }
    // receding, D = 0: no positive root; D = +1e-12: only the huge one
    let vr = [900.0, -350.0, 20.0];
    assert_eq!(time_to_go(r, vr, BIG_R, 0.0).value, None);
    let t = time_to_go(r, vr, BIG_R, 1e-12);
    let big = t.value.unwrap();
    assert!(big > 1e14, "{t:?}");
    let t = time_to_go(r, vr, BIG_R, -1e-12);
    assert_eq!(t.value, None, "{t:?}");
    // v = 0, D = 0: a constant, no roots; on the sphere too: the zero polynomial
    assert!(time_to_go(r, [0.0; 3], BIG_R, 0.0).roots.is_empty());
    let t = time_to_go([BIG_R, 0.0, 0.0], [0.0; 3], BIG_R, 0.0);
    assert_eq!(t.error, Some(PolyError::Zero));
    assert_eq!(t.value, None);
}

#[test]
fn inside_and_on_the_sphere() {
    // inside, closing, D = 0: the positive root is the exit time, |r + v tau| = R
    let r = [3000.0, 0.0, 0.0];
    let v = [-100.0, 0.0, 0.0];
    let t = time_to_go(r, v, BIG_R, 0.0);
    assert!(t.inside);
    assert_eq!(t.positive, 1);
    assert!(rel(t.value.unwrap(), 80.0) < 1e-12, "{t:?}");
    // on the sphere: tau = 0 is a root, reported but not positive
    let r = [0.0, 3000.0, 4000.0];
    let t = time_to_go(r, [0.0, -10.0, 5.0], BIG_R, 20.0);
    assert!(!t.inside);
    assert!(t.roots.contains(&0.0), "{t:?}");
    assert!(t.value.map_or(true, |x| x > 0.0));
}

#[test]
fn no_panic_on_non_finite_input() {
    let good_r = [1e4, 2e3, -1e3];
    let good_v = [-500.0, 20.0, 10.0];
    let bads = [f64::NAN, f64::INFINITY, f64::NEG_INFINITY];
    for bad in bads {
        for i in 0..3 {
            let mut r = good_r;
            r[i] = bad;
            let t = time_to_go(r, good_v, BIG_R, 10.0);
            assert!(t.roots.is_empty() && t.value.is_none());
            assert_eq!(t.error, Some(PolyError::NonFinite));
            let mut v = good_v;
            v[i] = bad;
            let t = time_to_go(good_r, v, BIG_R, 10.0);
            assert!(t.roots.is_empty() && t.value.is_none());
        }
        let t = time_to_go(good_r, good_v, bad, 10.0);
        assert!(t.value.is_none() && t.error.is_some());
        let t = time_to_go(good_r, good_v, BIG_R, bad);
        assert!(t.value.is_none() && t.error.is_some());
    }
    // overflow of r.r
    let t = time_to_go([1e200, 0.0, 0.0], good_v, BIG_R, 10.0);
    assert_eq!(t.error, Some(PolyError::NonFinite));
    // extreme but finite
    for (r, v, big_r, d) in [
        ([1e150, 1e150, 0.0], [1e-300, 0.0, 0.0], 1.0, 1e-300),
        ([1e-300, 0.0, 0.0], [1e150, 0.0, 0.0], 1e-300, 1e150),
        ([0.0; 3], [0.0; 3], 0.0, 0.0),
        ([0.0; 3], [0.0; 3], BIG_R, -1e3),
        ([1.0, 1.0, 1.0], [1.0, 1.0, 1.0], -5.0, 0.0),
    ] {
        let t = time_to_go(r, v, big_r, d);
        assert!(t.roots.iter().all(|x| x.is_finite()), "{t:?}");
    }
}
