//! Real roots of general polynomials: random coefficients against the reference, known
//! roots (simple, multiple, near-double, complex pairs), tangency, degree drops, invalid input.

use super::companion::try_eig_roots;
use super::*;

// ------------------------------------------------------------------------------------
// Random coefficients: residual and completeness
// ------------------------------------------------------------------------------------

/// A coefficient: 0 (one time in six) or +-m 10^e with m in [1, 10), e in [-6, 6].
fn coef() -> impl Strategy<Value = f64> {
    (0u8..6, any::<bool>(), 1.0f64..10.0, -6i32..=6).prop_map(|(z, s, m, e)| {
        if z == 0 {
            0.0
        } else {
            let x = m * 10f64.powi(e);
            if s {
                x
            } else {
                -x
            }
        }
    })
}

fn coefs() -> impl Strategy<Value = [f64; 5]> {
    [coef(), coef(), coef(), coef(), coef()]
}

proptest! {
    #![proptest_config(config(20000))]

    #[test]
    fn residual_of_every_root_is_at_rounding_level(c in coefs()) {
        let r = real_roots(c);
        assert_sorted(&r);
        assert_residuals(&c, &r, 64.0);
        prop_assert!(r.len() <= 4);
    }

    #[test]
    fn same_real_roots_as_companion_eigenvalues(c in coefs()) {
        if let Err(msg) = compare_with_companion(&c) {
            return Err(TestCaseError::fail(msg));
        }
    }
}

/// Ok(true): the reference decides the case clearly and the roots match; Ok(false): skipped
/// (reference not clear: an eigenvalue with a tiny non-zero imaginary part, two eigenvalues
/// closer than 1e-3 relative or 1e-4 of the spectral radius, or no convergence).
fn compare_with_companion(c: &[f64; 5]) -> Result<bool, String> {
    let Some(eig) = try_eig_roots(c) else {
        return Ok(false);
    };
    if eig.is_empty() {
        return Ok(false);
    }
    let rho = eig.iter().map(|z| z.0.hypot(z.1)).fold(0.0, f64::max);
    for (i, a) in eig.iter().enumerate() {
        let m = a.0.hypot(a.1);
        if a.1 != 0.0 && a.1.abs() < 1e-4 * m {
            return Ok(false);
        }
        for b in &eig[i + 1..] {
            let d = (a.0 - b.0).hypot(a.1 - b.1);
            if d < 1e-3 * m.max(b.0.hypot(b.1)) || d < 1e-4 * rho {
                return Ok(false);
            }
        }
    }
    let mut want: Vec<f64> = eig.iter().filter(|z| z.1 == 0.0).map(|z| z.0).collect();
    want.sort_by(|a, b| a.partial_cmp(b).unwrap());
    let got = roots_of(*c);
    if got.len() != want.len() {
        return Err(format!("roots {got:?} vs eigenvalues {eig:?} of {c:?}"));
    }
    for (g, w) in got.iter().zip(&want) {
        if (g - w).abs() > 1e-8 * w.abs() + 1e-12 * rho {
            return Err(format!("root {g} vs eigenvalue {w} of {c:?}"));
        }
    }
    Ok(true)
}

/// The companion comparison is not vacuous: most random cases are decided, and among them
/// all of 0, 1, 2, 3, 4 real roots occur.
#[test]
fn companion_comparison_covers_most_cases() {
    let mut runner = proptest::test_runner::TestRunner::deterministic();
    let strategy = coefs();
    let mut decided = 0;
    let mut by_count = [0usize; 5];
    let total = 20000;
    for _ in 0..total {
        let c = strategy.new_tree(&mut runner).unwrap().current();
        if compare_with_companion(&c).unwrap() {
            decided += 1;
            by_count[real_roots(c).len()] += 1;
        }
    }
    println!("decided {decided} of {total}; by number of real roots {by_count:?}");
    assert!(decided > total * 6 / 10, "{decided}");
    assert!(by_count.iter().all(|&k| k > 100), "{by_count:?}");
}

// ------------------------------------------------------------------------------------
// Polynomials with known roots
// ------------------------------------------------------------------------------------

fn check_simple(a: f64, rs: &[f64]) {
    let c = from_roots(a, rs);
    let got = roots_of(c);
    let mut want = rs.to_vec();
    want.sort_by(|a, b| a.partial_cmp(b).unwrap());
    assert_eq!(got.len(), want.len(), "{got:?} vs {want:?} ({c:?})");
    for (g, w) in got.iter().zip(&want) {
        let tol = 1e-12f64.max(16.0 * EPS * kappa(&c, *w));
        assert!(
            rel(*g, *w) <= tol,
            "root {g} vs {w}: rel {:e} > {tol:e}",
            rel(*g, *w)
        );
    }
}

#[test]
fn distinct_roots() {
    check_simple(1.0, &[1.0, 2.0, 3.0, 4.0]);
    check_simple(-2.5, &[-3.7, -0.5, 0.25, 11.0]);
    check_simple(1e-7, &[-1.0, 1.0, 2.0, 3.0]);
    check_simple(3e8, &[0.1, 0.2, 0.3, 0.4]);
    // cubic, quadratic and linear by exact zero leading coefficients
    check_simple(1.0, &[-2.0, 0.3, 5.0]);
    check_simple(4.0, &[-2.0, 7.0]);
    check_simple(-0.5, &[9.0]);
    // well-separated: the condition numbers are small, so 1e-12 is the operative tolerance
    for rs in [[1.0, 2.0, 3.0, 4.0], [-3.7, -0.5, 0.25, 11.0]] {
        let c = from_roots(1.0, &rs);
        for &x in &rs {
            assert!(16.0 * EPS * kappa(&c, x) < 1e-12, "kappa {}", kappa(&c, x));
        }
    }
}

#[test]
fn widely_spread_magnitudes() {
    check_simple(1.0, &[1e-3, 0.37, 250.0, 1e4]);
    check_simple(1.0, &[-1e4, -1e-3, 0.37, 250.0]);
    check_simple(7.0, &[-1e4, 2e-3, -0.37, 250.0]);
    check_simple(1.0, &[1e-6, 1e-3, 1.0, 1e3]);
    // and the well-conditioned ones really are at 1e-12
    let rs = [1e-3, 0.37, 250.0, 1e4];
    let c = from_roots(1.0, &rs);
    let got = roots_of(c);
    for (g, w) in got.iter().zip(rs) {
        assert!(rel(*g, w) <= 1e-12, "{g} vs {w}");
    }
}

#[test]
fn exact_double_triple_quadruple_roots() {
    // Integer / dyadic roots: the coefficients are exact, so the multiple roots are found to
    // rounding level and counted with their multiplicity.
    let cases: &[(&[f64], &[f64])] = &[
        (&[2.0, 2.0, 5.0, -1.0], &[-1.0, 2.0, 2.0, 5.0]),
        (&[1.0, 1.0, 4.0, 4.0], &[1.0, 1.0, 4.0, 4.0]),
        (&[-3.0, -3.0, 0.5, 0.5], &[-3.0, -3.0, 0.5, 0.5]),
        (&[1.5, 1.5, 1.5, -2.0], &[-2.0, 1.5, 1.5, 1.5]),
        (&[-0.25, 7.0, 7.0, 7.0], &[-0.25, 7.0, 7.0, 7.0]),
        (&[3.0, 3.0, 3.0, 3.0], &[3.0, 3.0, 3.0, 3.0]),
        (&[-1.0, -1.0, -1.0, -1.0], &[-1.0, -1.0, -1.0, -1.0]),
        (&[2.0, 2.0, 2.0], &[2.0, 2.0, 2.0]),
        (&[6.0, 6.0], &[6.0, 6.0]),
        (&[0.0, 0.0, 1.0, 1.0], &[0.0, 0.0, 1.0, 1.0]),
    ];
    for &(rs, want) in cases {
        for a in [1.0, -3.0, 0.125] {
            let c = from_roots(a, rs);
            let r = real_roots(c);
            assert_eq!(r.len(), want.len(), "{rs:?}: {r:?}");
            for (g, w) in r.iter().zip(want) {
                // a triple/quadruple root is only located to what its cluster of critical
                // points allows even with exact coefficients
                let mult = want.iter().filter(|&&x| x == *w).count();
                let tol = match mult {
                    1 | 2 => 1e-15,
                    3 => 1e-10,
                    _ => 1e-7,
                };
                assert!(
                    (g - w).abs() <= tol * w.abs().max(1.0),
                    "{rs:?} (a = {a}): {g} vs {w} (multiplicity {mult})"
                );
            }
            assert_residuals(&c, &r, 64.0);
        }
    }
}

#[test]
fn rounded_multiple_roots_within_their_conditioning() {
    // Non-dyadic multiple roots: the stored coefficients are rounded, so a double root may
    // come out as two close roots or a double; either way two roots within the band
    // where |p| <= 64 eps S; triples and quadruples likewise within their bands.
    let cases: &[(&[f64], f64, usize)] = &[
        (&[0.3, 0.3, -1.7, 2.9], 0.3, 2),
        (&[1.1, 1.1, 1.1, -0.7], 1.1, 3),
        (&[-0.7, -0.7, -0.7, -0.7], -0.7, 4),
        (&[123.4, 123.4, 0.01, 1e3], 123.4, 2),
    ];
    for &(rs, x0, mult) in cases {
        let c = from_roots(1.0, rs);
        let r = real_roots(c);
        let s = scale(&c, x0);
        let band = match mult {
            2 => (2.0 * 64.0 * EPS * s / d2p(&c, x0).abs()).sqrt(),
            3 => (6.0 * 64.0 * EPS * s / d3p(&c, x0).abs()).cbrt(),
            _ => (24.0 * 64.0 * EPS * s / (24.0 * c[4]).abs()).powf(0.25),
        };
        let near: Vec<f64> = r
            .iter()
            .copied()
            .filter(|x| (x - x0).abs() <= 2.0 * band)
            .collect();
        // a perturbed triple root may legitimately be 1 real + a complex pair, a perturbed
        // quadruple 0, 2 or 4 real roots; count must have the right parity
        assert!(
            near.len() <= mult && near.len() % 2 == mult % 2,
            "{rs:?}: {r:?}, band {band:e}"
        );
        if mult == 2 {
            assert_eq!(near.len(), 2, "{rs:?}: {r:?}, band {band:e}");
        }
        assert_residuals(&c, &r, 64.0);
        println!("{rs:?}: band {band:.3e}, roots near {x0}: {near:?}");
    }
}

#[test]
fn near_double_root() {
    // r2 = r1 (1 + 1e-7). The pair is resolved to within its own separation: the roots
    // reported are two roots, each within 0.6e-7 r1 of its true value (a merged pair is
    // reported at its midpoint, 0.5e-7 r1 from either).
    for (r1, r3, r4, a) in [
        (1.0, -2.0, 3.0, 1.0),
        (0.37, 5.0, 11.0, -2.0),
        (2500.0, -10.0, 1e4, 1e-6),
    ] {
        let r2 = r1 + 1e-7 * r1;
        let c = from_roots(a, &[r1, r2, r3, r4]);
        let r = real_roots(c);
        assert_eq!(r.len(), 4, "{r:?}");
        let near: Vec<f64> = r.iter().copied().filter(|x| rel(*x, r1) < 1e-5).collect();
        assert_eq!(near.len(), 2, "{r:?}");
        assert!(
            (near[0] - r1).abs() <= 0.6e-7 * r1.abs(),
            "{near:?} vs {r1}"
        );
        assert!(
            (near[1] - r2).abs() <= 0.6e-7 * r1.abs(),
            "{near:?} vs {r2}"
        );
        println!("near-double at {r1}: {near:?} (true {r1}, {r2})");
    }
    // Separated by 1e-5: resolved into two simple roots, accurate to ~1e-11.
    let (r1, r2) = (1.0, 1.0 + 1e-5);
    let c = from_roots(1.0, &[r1, r2, -2.0, 3.0]);
    let r = real_roots(c);
    assert_eq!(r.len(), 4);
    assert!(
        (r[1] - r1).abs() < 1e-10 && (r[2] - r2).abs() < 1e-10,
        "{r:?}"
    );
    assert!(r[1] < r[2]);
}

#[test]
fn complex_pairs() {
    // no real roots
    let c = Builder::new(1.0).quad(0.0, 1.0).quad(2.0, 5.0).build();
    assert!(real_roots(c).is_empty(), "{:?}", real_roots(c));
    let c = Builder::new(-3.0)
        .quad(-0.2, 0.0101)
        .quad(1e-3, 1e4)
        .build();
    assert!(real_roots(c).is_empty(), "{:?}", real_roots(c));
    // two real + one complex pair
    let c = Builder::new(2.0)
        .root(1.0)
        .root(-3.0)
        .quad(0.5, 4.0)
        .build();
    let r = real_roots(c);
    assert_eq!(r.len(), 2, "{r:?}");
    assert!(rel(r[0], -3.0) < 1e-12 && rel(r[1], 1.0) < 1e-12, "{r:?}");
    // complex pair right next to two real roots (roots 1 +- 1e-3 i, 0.999, 1.001)
    let c = Builder::new(1.0)
        .root(0.999)
        .root(1.001)
        .quad(-2.0, 1.0 + 1e-6)
        .build();
    let r = real_roots(c);
    assert_eq!(r.len(), 2, "{r:?}");
    // four roots within 1e-3 of each other: kappa ~ 4e9, so ~1e-6 is all the data allow
    for (g, w) in r.iter().zip([0.999, 1.001]) {
        let tol = 16.0 * EPS * kappa(&c, w);
        assert!(
            tol < 1e-4 && rel(*g, w) < tol,
            "{r:?}: {} vs tol {tol:e}",
            rel(*g, w)
        );
    }
    // a cubic with one real root
    let c = Builder::new(1.0).root(4.0).quad(1.0, 1.0).build();
    let r = real_roots(c);
    assert_eq!(r.as_slice().len(), 1);
    assert!(rel(r[0], 4.0) < 1e-12);
}

proptest! {
    #![proptest_config(config(5000))]

    /// Random well-separated simple roots over magnitudes 1e-3..1e4, with random sign and
    /// leading coefficient, plus optionally a complex pair instead of two of them.
    #[test]
    fn random_known_roots(
        e in proptest::collection::vec((any::<bool>(), -3.0f64..4.0), 4),
        la in -8.0f64..8.0,
        pair in any::<bool>(),
        re in -1e3f64..1e3,
        im in 1e-2f64..1e3,
    ) {
        let mut rs: Vec<f64> = e.iter().map(|&(s, l)| if s { 10f64.powf(l) } else { -(10f64.powf(l)) }).collect();
        rs.sort_by(|a, b| a.partial_cmp(b).unwrap());
        for w in rs.windows(2) {
            prop_assume!(rel(w[0], w[1]) > 1e-2);
        }
        let a = 10f64.powf(la);
        let c = if pair {
            Builder::new(a).root(rs[0]).root(rs[3]).quad(-2.0 * re, re * re + im * im).build()
        } else {
            from_roots(a, &rs)
        };
        let want: Vec<f64> = if pair { vec![rs[0], rs[3]] } else { rs.clone() };
        let got = roots_of(c);
        prop_assert_eq!(got.len(), want.len(), "{:?} vs {:?}", got, want);
        for (g, w) in got.iter().zip(&want) {
            let tol = 1e-12f64.max(16.0 * EPS * kappa(&c, *w));
            prop_assert!(rel(*g, *w) <= tol, "{} vs {}: {:e} > {:e}", g, w, rel(*g, *w), tol);
        }
    }

    /// A double root among random ones is reported as two roots within its band.
    #[test]
    fn random_double_root(
        x0 in -1e3f64..1e3,
        r3 in -1e3f64..1e3,
        r4 in -1e3f64..1e3,
    ) {
        prop_assume!(rel(x0, r3) > 1e-2 && rel(x0, r4) > 1e-2 && rel(r3, r4) > 1e-2);
        let c = from_roots(1.0, &[x0, x0, r3, r4]);
        let band = (2.0 * 64.0 * EPS * scale(&c, x0) / d2p(&c, x0).abs()).sqrt();
        let r = real_roots(c);
        let near = r.iter().filter(|x| (*x - x0).abs() <= band).count();
        prop_assert_eq!(near, 2, "{:?}, x0 {}, band {:e}", r, x0, band);
        prop_assert_eq!(r.len(), 4);
    }
}

// ------------------------------------------------------------------------------------
// Tangency: a double root pushed up (no roots) and down (two roots)
// ------------------------------------------------------------------------------------

#[test]
fn tangency_counts_flip() {
    // q = a (x - x0)^2 (x - r3)(x - r4), or a (x - x0)^2 (x^2 + b x + c) with no real roots;
    // p = q +- delta S(x0), delta relative to the evaluation scale S(x0).
    struct Case {
        q: [f64; 5],
        x0: f64,
        others: usize,
    }
    let cases = [
        Case {
            q: Builder::new(1.0)
                .root(0.7)
                .root(0.7)
                .root(-2.0)
                .root(-3.0)
                .build(),
            x0: 0.7,
            others: 2,
        },
        Case {
            q: Builder::new(-1.0)
                .root(0.7)
                .root(0.7)
                .root(-2.0)
                .root(-3.0)
                .build(),
            x0: 0.7,
            others: 2,
        },
        Case {
            q: Builder::new(2.0)
                .root(42.0)
                .root(42.0)
                .quad(1.0, 10.0)
                .build(),
            x0: 42.0,
            others: 0,
        },
        Case {
            q: Builder::new(1.0)
                .root(-3.3e-2)
                .root(-3.3e-2)
                .root(1e2)
                .root(-1e3)
                .build(),
            x0: -3.3e-2,
            others: 2,
        },
        Case {
            q: Builder::new(1.0).root(1.3).root(1.3).root(4.0).build(),
            x0: 1.3,
            others: 1,
        },
        Case {
            q: Builder::new(1e-3).root(1.3).root(1.3).build(),
            x0: 1.3,
            others: 0,
        },
    ];
    for case in &cases {
        let q = case.q;
        let s = scale(&q, case.x0);
        // direction that lifts the extremum away from zero
        let up = d2p(&q, case.x0).signum();
        let mut delta = 1e-3;
        while delta >= 0.99e-13 {
            for (dir, want_near) in [(1.0, 0usize), (-1.0, 2usize)] {
                let mut c = q;
                c[0] += dir * up * delta * s;
                let r = real_roots(c);
                let h = (2.0 * delta * s / d2p(&q, case.x0).abs()).sqrt();
                let near: Vec<f64> = r
                    .iter()
                    .copied()
                    .filter(|x| (x - case.x0).abs() <= 3.0 * h)
                    .collect();
                assert_eq!(
                    near.len(),
                    want_near,
                    "x0 {} delta {delta:e} dir {dir}: {r:?}",
                    case.x0
                );
                assert_eq!(r.len(), case.others + want_near, "{r:?}");
                if want_near == 2 {
                    // x0 -+ h to first order (the cubic term shifts them by O(h^2))
                    assert!(near[0] < case.x0 && near[1] > case.x0, "{near:?}");
                    for x in near {
                        let t = (x - case.x0).abs();
                        assert!(t > 0.5 * h && t < 2.0 * h, "{x} vs x0 {} h {h:e}", case.x0);
                    }
                }
            }
            delta /= 10.0;
        }
    }
}

// ------------------------------------------------------------------------------------
// Degeneration of the leading coefficient
// ------------------------------------------------------------------------------------

#[test]
fn degree_drops() {
    // c4 = 0 exactly: the cubic
    let c = from_roots(1.0, &[-1.0, 0.5, 2.0]);
    assert_eq!(c[4], 0.0);
    assert_eq!(roots_of(c).len(), 3);
    // c4 = 1e-30, c3 = 0, quadratic part -(x - 1)(x - 2): two huge roots +-~1e15, the small
    // ones those of the quadratic
    let c = [-2.0, 3.0, -1.0, 0.0, 1e-30];
    let r = roots_of(c);
    assert_eq!(r.len(), 4, "{r:?}");
    assert!(rel(r[1], 1.0) < 1e-14 && rel(r[2], 2.0) < 1e-14, "{r:?}");
    assert!(rel(r[0], -1e15) < 1e-12 && rel(r[3], 1e15) < 1e-12, "{r:?}");
    // c4 = 1e-30 with +(x - 1)(x - 2): the large pair is complex
    let c = [2.0, -3.0, 1.0, 0.0, 1e-30];
    let r = roots_of(c);
    assert_eq!(r.len(), 2, "{r:?}");
    assert!(rel(r[0], 1.0) < 1e-14 && rel(r[1], 2.0) < 1e-14, "{r:?}");
    // c4 = 1e-30 with a cubic: one huge root near -c3/c4
    let cub = from_roots(1.0, &[-1.0, 0.5, 2.0]);
    let mut c = cub;
    c[4] = 1e-30;
    let r = roots_of(c);
    assert_eq!(r.len(), 4, "{r:?}");
    assert!(rel(r[0], -1e30) < 1e-12, "{r:?}");
    for (g, w) in r[1..].iter().zip([-1.0, 0.5, 2.0]) {
        assert!(rel(*g, w) < 1e-14, "{r:?}");
    }
    // c4 = 1e-300: beyond evaluation range, dropped; the cubic's roots remain
    let mut c = cub;
    c[4] = 1e-300;
    let r = roots_of(c);
    assert_eq!(r.len(), 3, "{r:?}");
    for (g, w) in r.iter().zip([-1.0, 0.5, 2.0]) {
        assert!(rel(*g, w) < 1e-14, "{r:?}");
    }
    // linear and constant
    assert_eq!(roots_of([3.0, -1.5, 0.0, 0.0, 0.0]), vec![2.0]);
    assert!(roots_of([3.0, 0.0, 0.0, 0.0, 0.0]).is_empty());
    // zero trailing coefficients deflate exactly to x = 0
    assert_eq!(
        roots_of([0.0, 0.0, -4.0, 0.0, 1.0]),
        vec![-2.0, 0.0, 0.0, 2.0]
    );
    // huge and tiny scales of the whole polynomial
    for s in [1e-300, 1e-150, 1e150, 1e300] {
        let c = from_roots(s, &[-1.0, 0.5, 2.0, 3.0]);
        let r = roots_of(c);
        assert_eq!(r.len(), 4, "scale {s}: {r:?}");
        for (g, w) in r.iter().zip([-1.0, 0.5, 2.0, 3.0]) {
            assert!(rel(*g, w) < 1e-12, "scale {s}: {r:?}");
        }
    }
}

#[test]
fn invalid_coefficients() {
    assert_eq!(try_real_roots([0.0; 5]), Err(PolyError::Zero));
    assert!(real_roots([0.0; 5]).is_empty());
    for bad in [f64::NAN, f64::INFINITY, f64::NEG_INFINITY] {
        for i in 0..5 {
            let mut c = [1.0, -2.0, 0.5, 3.0, 1.0];
            c[i] = bad;
            assert_eq!(try_real_roots(c), Err(PolyError::NonFinite));
            assert!(real_roots(c).is_empty());
        }
    }
    // extreme finite coefficients do not panic
    for c in [
        [f64::MAX, f64::MAX, -f64::MAX, f64::MAX, f64::MIN_POSITIVE],
        [f64::MIN_POSITIVE, -f64::MAX, 0.0, 0.0, 5e-324],
        [5e-324, -5e-324, 5e-324, -5e-324, 5e-324],
        [-1.0, 0.0, 0.0, 0.0, 5e-324],
        [1.0, -f64::MAX, 0.0, 0.0, 0.0],
    ] {
        let r = real_roots(c);
        assert!(r.iter().all(|x| x.is_finite()), "{c:?}: {r:?}");
    }
}
