//! Tests of the quartic root finder and the vectogram time-to-go (src/quartic.rs).
//!
//! Tolerances (relative to the root unless stated):
//! * simple, well-separated roots: 1e-12;
//! * roots of a polynomial with rounded coefficients: additionally 16 eps kappa, with
//!   kappa = S(x) / |x p'(x)| the root's relative condition number (S = sum |c_i| |x|^i);
//! * double roots: exact (1e-15) for exact coefficients, else the width of the band where
//!   |p| <= 64 eps S, sqrt(2 * 64 eps S / |p''|) (~ sqrt(eps));
//! * triple roots: cbrt(6 * 64 eps S / |p'''|) (~ eps^(1/3)); quadruple: the 4th-root analogue.
//!
//! The independent reference is the eigenvalues of the balanced companion matrix by the
//! Francis double-shift QR iteration (EISPACK hqr / balanc, transcribed below).

// (the reference is a 1-based transcription; index loops keep it recognisable)
#![allow(clippy::needless_range_loop)]

use dogfight_core::geom::{axpy, dot, norm};
use dogfight_core::quartic::{
    real_roots, time_to_go, try_real_roots, vectogram_quartic, PolyError, Roots,
};
use proptest::prelude::*;
use proptest::strategy::ValueTree;

mod common;

const EPS: f64 = f64::EPSILON;

/// The shared configuration ([`common::proptest_config`]) without a bound on rejected
/// draws (several generators here filter heavily, e.g. for well-separated roots).
fn config(cases: u32) -> ProptestConfig {
    ProptestConfig {
        max_global_rejects: u32::MAX,
        max_local_rejects: u32::MAX,
        ..common::proptest_config(cases)
    }
}

// ------------------------------------------------------------------------------------
// Helpers (independent of the module under test)
// ------------------------------------------------------------------------------------

fn p(c: &[f64; 5], x: f64) -> f64 {
    c.iter().rev().fold(0.0, |acc, &ci| acc * x + ci)
}

fn dp(c: &[f64; 5], x: f64) -> f64 {
    (1..5).rev().fold(0.0, |acc, i| acc * x + i as f64 * c[i])
}

fn d2p(c: &[f64; 5], x: f64) -> f64 {
    (2..5)
        .rev()
        .fold(0.0, |acc, i| acc * x + (i * (i - 1)) as f64 * c[i])
}

fn d3p(c: &[f64; 5], x: f64) -> f64 {
    6.0 * c[3] + 24.0 * c[4] * x
}

fn scale(c: &[f64; 5], x: f64) -> f64 {
    c.iter()
        .rev()
        .fold(0.0, |acc, &ci| acc * x.abs() + ci.abs())
}

/// Relative condition number of a simple root.
fn kappa(c: &[f64; 5], x: f64) -> f64 {
    scale(c, x) / (x.abs() * dp(c, x).abs())
}

fn rel(a: f64, b: f64) -> f64 {
    if a == b {
        0.0
    } else {
        (a - b).abs() / a.abs().max(b.abs())
    }
}

// Double-double construction of a * prod (x - r_i) * prod (x^2 + b_j x + c_j), each final
// coefficient correctly rounded (to within ~1 ulp).
#[derive(Clone, Copy)]
struct Dd(f64, f64);

fn two_sum(a: f64, b: f64) -> Dd {
    let s = a + b;
    let bb = s - a;
    Dd(s, (a - (s - bb)) + (b - bb))
}

fn dd_add(x: Dd, y: Dd) -> Dd {
    let s = two_sum(x.0, y.0);
    let t = s.1 + x.1 + y.1;
    let h = s.0 + t;
    Dd(h, t - (h - s.0))
}

fn dd_mul_f(x: Dd, b: f64) -> Dd {
    let ph = x.0 * b;
    let pl = x.0.mul_add(b, -ph) + x.1 * b;
    let h = ph + pl;
    Dd(h, pl - (h - ph))
}

struct Builder {
    c: [Dd; 5],
    deg: usize,
}

impl Builder {
    fn new(a: f64) -> Self {
        let mut c = [Dd(0.0, 0.0); 5];
        c[0] = Dd(a, 0.0);
        Builder { c, deg: 0 }
    }
    /// times (x - r)
    fn root(mut self, r: f64) -> Self {
        let old = self.c;
        for i in 0..=self.deg + 1 {
            let shifted = if i > 0 { old[i - 1] } else { Dd(0.0, 0.0) };
            let times = if i <= self.deg {
                dd_mul_f(old[i], -r)
            } else {
                Dd(0.0, 0.0)
            };
            self.c[i] = dd_add(shifted, times);
        }
        self.deg += 1;
        self
    }
    /// times (x^2 + b x + c)
    fn quad(mut self, b: f64, c: f64) -> Self {
        let old = self.c;
        for i in 0..=self.deg + 2 {
            let mut acc = Dd(0.0, 0.0);
            if i >= 2 {
                acc = dd_add(acc, old[i - 2]);
            }
            if i >= 1 && i - 1 <= self.deg {
                acc = dd_add(acc, dd_mul_f(old[i - 1], b));
            }
            if i <= self.deg {
                acc = dd_add(acc, dd_mul_f(old[i], c));
            }
            self.c[i] = acc;
        }
        self.deg += 2;
        self
    }
    fn build(self) -> [f64; 5] {
        let mut out = [0.0; 5];
        for i in 0..5 {
            out[i] = self.c[i].0 + self.c[i].1;
        }
        out
    }
}

fn from_roots(a: f64, rs: &[f64]) -> [f64; 5] {
    rs.iter().fold(Builder::new(a), |b, &r| b.root(r)).build()
}

// ---- companion-matrix eigenvalues (balanc + hqr, 1-based like the original) ----

fn sign(a: f64, b: f64) -> f64 {
    if b >= 0.0 {
        a.abs()
    } else {
        -a.abs()
    }
}

type Mat = [[f64; 5]; 5];

fn balanc(a: &mut Mat, n: usize) {
    const RADIX: f64 = 2.0;
    let sqrdx = RADIX * RADIX;
    let mut last = false;
    while !last {
        last = true;
        for i in 1..=n {
            let mut r = 0.0;
            let mut c = 0.0;
            for j in 1..=n {
                if j != i {
                    c += a[j][i].abs();
                    r += a[i][j].abs();
                }
            }
            if c != 0.0 && r != 0.0 {
                let mut g = r / RADIX;
                let mut f = 1.0;
                let s = c + r;
                while c < g {
                    f *= RADIX;
                    c *= sqrdx;
                }
                g = r * RADIX;
                while c > g {
                    f /= RADIX;
                    c /= sqrdx;
                }
                if (c + r) / f < 0.95 * s {
                    last = false;
                    let g = 1.0 / f;
                    for j in 1..=n {
                        a[i][j] *= g;
                    }
                    for j in 1..=n {
                        a[j][i] *= f;
                    }
                }
            }
        }
    }
}

/// Eigenvalues (re, im) of the upper Hessenberg matrix a[1..=n][1..=n]; `None` if the
/// iteration does not converge.
fn hqr(a: &mut Mat, n: usize) -> Option<Vec<(f64, f64)>> {
    let mut wr = [0.0; 5];
    let mut wi = [0.0; 5];
    let mut anorm = 0.0;
    for i in 1..=n {
        for j in i.saturating_sub(1).max(1)..=n {
            anorm += a[i][j].abs();
        }
    }
    let mut nn = n as isize;
    let mut t = 0.0;
    while nn >= 1 {
        let mut its = 0;
        loop {
            let mut l = nn;
            while l >= 2 {
                let lu = l as usize;
                let mut s = a[lu - 1][lu - 1].abs() + a[lu][lu].abs();
                if s == 0.0 {
                    s = anorm;
                }
                if a[lu][lu - 1].abs() + s == s {
                    a[lu][lu - 1] = 0.0;
                    break;
                }
                l -= 1;
            }
            let nu = nn as usize;
            let mut x = a[nu][nu];
            if l == nn {
                wr[nu] = x + t;
                wi[nu] = 0.0;
                nn -= 1;
            } else {
                let mut y = a[nu - 1][nu - 1];
                let mut w = a[nu][nu - 1] * a[nu - 1][nu];
                if l == nn - 1 {
                    let p = 0.5 * (y - x);
                    let q = p * p + w;
                    let mut z = q.abs().sqrt();
                    x += t;
                    if q >= 0.0 {
                        z = p + sign(z, p);
                        wr[nu - 1] = x + z;
                        wr[nu] = x + z;
                        if z != 0.0 {
                            wr[nu] = x - w / z;
                        }
                        wi[nu - 1] = 0.0;
                        wi[nu] = 0.0;
                    } else {
                        wr[nu - 1] = x + p;
                        wr[nu] = x + p;
                        wi[nu - 1] = -z;
                        wi[nu] = z;
                    }
                    nn -= 2;
                } else {
                    if its == 200 {
                        return None;
                    }
                    if its > 0 && its % 10 == 0 {
                        t += x;
                        for i in 1..=nu {
                            a[i][i] -= x;
                        }
                        let s = a[nu][nu - 1].abs() + a[nu - 1][nu - 2].abs();
                        x = 0.75 * s;
                        y = x;
                        w = -0.4375 * s * s;
                    }
                    its += 1;
                    let mut m = nn - 2;
                    let (mut p, mut q, mut r);
                    loop {
                        let mu = m as usize;
                        let z = a[mu][mu];
                        let rr = x - z;
                        let ss = y - z;
                        p = (rr * ss - w) / a[mu + 1][mu] + a[mu][mu + 1];
                        q = a[mu + 1][mu + 1] - z - rr - ss;
                        r = a[mu + 2][mu + 1];
                        let s = p.abs() + q.abs() + r.abs();
                        p /= s;
                        q /= s;
                        r /= s;
                        if m == l {
                            break;
                        }
                        let u = a[mu][mu - 1].abs() * (q.abs() + r.abs());
                        let v =
                            p.abs() * (a[mu - 1][mu - 1].abs() + z.abs() + a[mu + 1][mu + 1].abs());
                        if u + v == v {
                            break;
                        }
                        m -= 1;
                    }
                    let mu = m as usize;
                    for i in (mu + 2)..=nu {
                        a[i][i - 2] = 0.0;
                        if i != mu + 2 {
                            a[i][i - 3] = 0.0;
                        }
                    }
                    let lu = l as usize;
                    for k in mu..nu {
                        if k != mu {
                            p = a[k][k - 1];
                            q = a[k + 1][k - 1];
                            r = 0.0;
                            if k != nu - 1 {
                                r = a[k + 2][k - 1];
                            }
                            x = p.abs() + q.abs() + r.abs();
                            if x != 0.0 {
                                p /= x;
                                q /= x;
                                r /= x;
                            }
                        }
                        let s = sign((p * p + q * q + r * r).sqrt(), p);
                        if s != 0.0 {
                            if k == mu {
                                if lu != mu {
                                    a[k][k - 1] = -a[k][k - 1];
                                }
                            } else {
                                a[k][k - 1] = -s * x;
                            }
                            p += s;
                            x = p / s;
                            y = q / s;
                            let z = r / s;
                            q /= p;
                            r /= p;
                            for j in k..=nu {
                                p = a[k][j] + q * a[k + 1][j];
                                if k != nu - 1 {
                                    p += r * a[k + 2][j];
                                    a[k + 2][j] -= p * z;
                                }
                                a[k + 1][j] -= p * y;
                                a[k][j] -= p * x;
                            }
                            let mmin = if nu < k + 3 { nu } else { k + 3 };
                            for i in lu..=mmin {
                                p = x * a[i][k] + y * a[i][k + 1];
                                if k != nu - 1 {
                                    p += z * a[i][k + 2];
                                    a[i][k + 2] -= p * r;
                                }
                                a[i][k + 1] -= p * q;
                                a[i][k] -= p;
                            }
                        }
                    }
                }
            }
            if l >= nn - 1 {
                break;
            }
        }
    }
    Some((1..=n).map(|i| (wr[i], wi[i])).collect())
}

/// All complex roots of the polynomial (ascending coefficients, degree = last non-zero one)
/// as eigenvalues of its balanced companion matrix, after removing exact roots x = 0 (zero
/// trailing coefficients).
fn eig_roots(c: &[f64; 5]) -> Vec<(f64, f64)> {
    try_eig_roots(c).expect("hqr converges")
}

fn try_eig_roots(c: &[f64; 5]) -> Option<Vec<(f64, f64)>> {
    let mut n = 4;
    while n > 0 && c[n] == 0.0 {
        n -= 1;
    }
    let mut zeros = vec![];
    let mut c = *c;
    while n > 0 && c[0] == 0.0 {
        zeros.push((0.0, 0.0));
        c.copy_within(1..5, 0);
        c[4] = 0.0;
        n -= 1;
    }
    if n == 0 {
        return Some(zeros);
    }
    let mut a: Mat = [[0.0; 5]; 5];
    for k in 1..=n {
        a[1][k] = -c[n - k] / c[n];
    }
    for j in 2..=n {
        a[j][j - 1] = 1.0;
    }
    balanc(&mut a, n);
    let mut e = hqr(&mut a, n)?;
    e.extend(zeros);
    Some(e)
}

fn roots_of(c: [f64; 5]) -> Vec<f64> {
    real_roots(c).as_slice().to_vec()
}

fn assert_sorted(r: &Roots) {
    for w in r.as_slice().windows(2) {
        assert!(w[0] <= w[1], "not sorted: {r:?}");
    }
}

/// The residual bound every reported root must meet.
fn assert_residuals(c: &[f64; 5], r: &Roots, k: f64) {
    for &x in r.as_slice() {
        assert!(x.is_finite(), "non-finite root {x} of {c:?}");
        let res = p(c, x).abs();
        let bound = k * EPS * scale(c, x);
        assert!(
            res <= bound,
            "residual |p({x:e})| = {res:e} > {bound:e} for {c:?} (roots {r:?})"
        );
    }
}

// ------------------------------------------------------------------------------------
// The reference itself
// ------------------------------------------------------------------------------------

#[test]
fn reference_eigenvalues_are_right() {
    let c = from_roots(2.0, &[-3.0, 0.5, 1.25, 7.0]);
    let mut e: Vec<f64> = eig_roots(&c).iter().map(|z| z.0).collect();
    e.sort_by(|a, b| a.partial_cmp(b).unwrap());
    for (a, b) in e.iter().zip([-3.0, 0.5, 1.25, 7.0]) {
        assert!(rel(*a, b) < 1e-12, "{e:?}");
    }
    // (x^2 + 1)(x^2 + 2x + 5): +-i, -1 +- 2i
    let c = Builder::new(1.0).quad(0.0, 1.0).quad(2.0, 5.0).build();
    let mut e = eig_roots(&c);
    e.sort_by(|a, b| (a.0, a.1).partial_cmp(&(b.0, b.1)).unwrap());
    let want = [(-1.0, -2.0), (-1.0, 2.0), (0.0, -1.0), (0.0, 1.0)];
    for (z, w) in e.iter().zip(want) {
        assert!(
            (z.0 - w.0).abs() < 1e-12 && (z.1 - w.1).abs() < 1e-12,
            "{e:?}"
        );
    }
}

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
