//! Real roots of polynomials of degree <= 4, and the time-to-go quartic of the spherical
//! vectogram model (Eq. 6-95).
//!
//! # Coefficient order
//!
//! Everywhere in this module a polynomial is `[c0, c1, c2, c3, c4]` in **ascending** powers:
//! p(x) = c0 + c1 x + c2 x^2 + c3 x^3 + c4 x^4.
//!
//! # Method: derivative-based isolation, then safeguarded Halley iteration
//!
//! [`real_roots`] does not use Ferrari's or Cardano's formulas. For a quartic it works up the
//! chain of derivatives:
//!
//! 1. the inflection points (real roots of the quadratic p'') by the cancellation-free
//!    quadratic formula;
//! 2. the critical points (real roots of p'): p' is monotone between consecutive inflection
//!    points, so each such interval holds at most one, exactly when p' changes sign across it;
//! 3. the roots: p is monotone between consecutive critical points, so each such interval
//!    holds at most one root, exactly when p changes sign between its ends.
//!
//! The two outer intervals of each level are closed by a root bound B (Fujiwara's bound rounded
//! up to a power of two; the sign at +-B is that of the leading term), and a bracket that
//! contains 0 is cut there (p(0) = c0 exactly) and at a lower bound on the roots' magnitude, so
//! that brackets never span both signs. Each bracket is solved by Halley's method on the given
//! polynomial, kept inside the bracket (a bisection step, geometric on wide brackets, replaces
//! any step that leaves the bracket or does not at least halve the previous one), started
//! from the root of the quadratic Taylor model at the critical end of the interval; all
//! brackets of a level are iterated in lock step. Critical points are only needed to ~1e-7
//! (or less, once the sign of p there is settled); where p is within reach of 0 at one, it is
//! polished to convergence before the multiplicity rule below is applied. A cubic skips step 2,
//! a quadratic is solved by the formula and polished.
//!
//! Why this rather than Ferrari/Descartes or a companion-matrix eigen-solver: the question that
//! matters for the vectogram law is *how many* positive roots there are, and the law fails
//! exactly where a double root appears or disappears. Closed forms decide that through the sign
//! of a discriminant or of a resolvent-cubic root, a quantity that suffers catastrophic
//! cancellation near a double root and whose rounding error is not related to p in any simple
//! way; the count near a tangency is then essentially random. Eigenvalues of the companion
//! matrix are backward stable but return a near-double real root as a complex pair with an
//! imaginary part of order sqrt(eps), so the count needs a tolerance on the imaginary part
//! anyway. Here the count is decided by evaluating p itself at its critical points, which is
//! the best-conditioned question one can ask: p(x_c) is compared against the rigorous bound of
//! its own rounding error. Every root is also polished on the given polynomial, so the residual
//! is at the rounding level of p (not of some transformed polynomial). The price is speed:
//! about a dozen polynomial evaluations plus the bracket bookkeeping per quartic, ~0.5 us
//! (see `benches/quartic.rs`), where a bare closed form would be a few times faster.
//!
//! # Multiplicity rule (double, triple, quadruple roots)
//!
//! Let S(x) = sum |c_i| |x|^i (the scale of the rounding error of evaluating p at x). A
//! critical point x_c of p is a **zero** of p when
//!
//! |p(x_c)| <= 8 eps S(x_c),   eps = `f64::EPSILON` ([`ZERO_TOL`]),
//!
//! that is, when the computed value is within twice the worst-case rounding error of Horner's
//! rule for a quartic (gamma_8 ~ 4 eps): there the sign of p is not determined by the data,
//! and the roots on either side of x_c (a root pair about to merge or just merged) are
//! reported as a double root at x_c. A run of k consecutive critical points that are all zeros
//! of p (p is within rounding of 0 on the whole span, being monotone between them) is a root
//! of multiplicity k + 1 and is reported as k + 1 copies of the mean of those critical points
//! (so a triple root appears three times, a quadruple one four times). A critical point with
//! |p| above that bound is not a root: a local minimum clearly above zero gives no roots
//! nearby, one clearly below zero gives two simple roots, one on each side. The same rule is
//! applied to p' at the inflection points (double critical points, hence triple roots of p).
//!
//! Consequences: a root of multiplicity m is always reported m times, so counts of positive
//! roots have the right parity; two simple roots closer than about 8 sqrt(eps S / |p''|) (the
//! width of the band where |p| is below the bound) merge into a double root at their midpoint;
//! a multiple root is accurate to what its conditioning allows (~ sqrt(eps) relative for a
//! double, ~ eps^(1/3) triple, ~ eps^(1/4) quadruple, when the coefficients themselves are
//! rounded), and to about full accuracy for a double root of exact coefficients.
//!
//! # Degree, special and invalid inputs
//!
//! * Exactly zero leading coefficients lower the degree (cubic, quadratic, linear).
//! * The leading coefficient is also dropped when it is so small relative to the others that
//!   the power-of-two root bound B exceeds 2^(700/n) (2^175 ~ 5e52 for a quartic): the roots it
//!   creates could not be evaluated without overflow. Those roots (|x| > ~1e51) are not
//!   reported, and the lower-degree part, whose roots differ from the full polynomial's by far
//!   less than one ulp, is solved instead. A merely small leading coefficient (say 1e-30
//!   relative) is **kept**: its large roots (~1e15 for a quadratic part O(1)) are genuine, well
//!   conditioned roots and are reported, and they do not disturb the small ones.
//! * Coefficients are scaled exactly by a power of two when the largest is outside 2^+-256.
//! * Exactly zero trailing coefficients are deflated exactly: x = 0 is reported once per zero
//!   trailing coefficient.
//! * A non-zero constant has no roots. The zero polynomial (every x is a root) and any
//!   non-finite coefficient are errors of [`try_real_roots`]; [`real_roots`] returns no roots
//!   for them.

use core::fmt;
use core::ops::Deref;

use crate::geom::dot;

/// Coefficients `[c0, c1, c2, c3, c4]` of c0 + c1 x + c2 x^2 + c3 x^3 + c4 x^4 (ascending).
pub type Quartic = [f64; 5];

/// The critical-point zero test: |p(x_c)| <= `ZERO_TOL` * S(x_c) makes x_c a multiple root.
pub const ZERO_TOL: f64 = 8.0 * f64::EPSILON;

/// Iterations per bracket before giving up (the bracket keeps the result valid anyway).
const MAX_ITER: usize = 100;

/// Up to four real roots, sorted ascending, a root of multiplicity m appearing m times.
/// Allocation-free; dereferences to `&[f64]`.
#[derive(Clone, Copy, Default)]
pub struct Roots {
    n: usize,
    r: [f64; 4],
}

impl PartialEq for Roots {
    fn eq(&self, other: &Self) -> bool {
        self.as_slice() == other.as_slice()
    }
}

impl Roots {
    /// No roots.
    pub const EMPTY: Roots = Roots { n: 0, r: [0.0; 4] };

    /// The roots, ascending.
    #[inline]
    pub fn as_slice(&self) -> &[f64] {
        &self.r[..self.n]
    }

    /// Number of roots (with multiplicity).
    #[inline]
    pub fn len(&self) -> usize {
        self.n
    }

    /// `true` when there are no real roots.
    #[inline]
    pub fn is_empty(&self) -> bool {
        self.n == 0
    }

    /// Number of roots strictly greater than zero (with multiplicity).
    #[inline]
    pub fn count_positive(&self) -> usize {
        self.as_slice().iter().filter(|&&x| x > 0.0).count()
    }

    #[inline]
    fn push(&mut self, x: f64) {
        debug_assert!(self.n < 4, "more than four roots");
        if self.n < 4 {
            self.r[self.n] = x;
            self.n += 1;
        }
    }

    /// Insertion sort (at most four elements; NaN never occurs here).
    fn sort(&mut self) {
        for i in 1..self.n {
            let mut j = i;
            while j > 0 && self.r[j - 1] > self.r[j] {
                self.r.swap(j - 1, j);
                j -= 1;
            }
        }
    }
}

impl Deref for Roots {
    type Target = [f64];
    #[inline]
    fn deref(&self) -> &[f64] {
        self.as_slice()
    }
}

impl<'a> IntoIterator for &'a Roots {
    type Item = &'a f64;
    type IntoIter = core::slice::Iter<'a, f64>;
    fn into_iter(self) -> Self::IntoIter {
        self.as_slice().iter()
    }
}

impl fmt::Debug for Roots {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.debug_list().entries(self.as_slice()).finish()
    }
}

/// Why [`try_real_roots`] has no answer.
#[derive(Debug, Clone, Copy, PartialEq, Eq, thiserror::Error)]
pub enum PolyError {
    /// A coefficient is NaN or infinite.
    #[error("polynomial coefficient is not finite")]
    NonFinite,
    /// All coefficients are zero: every x is a root.
    #[error("the zero polynomial: every x is a root")]
    Zero,
}

/// p(x) by Horner's rule, `c` ascending.
#[inline]
pub fn eval(c: &Quartic, x: f64) -> f64 {
    (((c[4] * x + c[3]) * x + c[2]) * x + c[1]) * x + c[0]
}

/// S(x) = sum |c_i| |x|^i, the scale of the rounding error of [`eval`] (|error| <= ~4 eps S).
#[inline]
pub fn eval_scale(c: &Quartic, x: f64) -> f64 {
    let a = x.abs();
    (((c[4].abs() * a + c[3].abs()) * a + c[2].abs()) * a + c[1].abs()) * a + c[0].abs()
}

/// The real roots of c0 + c1 x + c2 x^2 + c3 x^3 + c4 x^4, ascending, with multiplicity (see
/// the module docs for the multiplicity and degree rules). No roots for the zero polynomial or
/// non-finite coefficients; use [`try_real_roots`] to tell those apart.
#[inline]
pub fn real_roots(c: Quartic) -> Roots {
    try_real_roots(c).unwrap_or(Roots::EMPTY)
}

/// [`real_roots`], reporting the zero polynomial and non-finite coefficients as errors.
pub fn try_real_roots(c: Quartic) -> Result<Roots, PolyError> {
    // 0 * (inf or NaN) is NaN, and NaN propagates: one test for all five.
    if c[0] * 0.0 + c[1] * 0.0 + c[2] * 0.0 + c[3] * 0.0 + c[4] * 0.0 != 0.0 {
        return Err(PolyError::NonFinite);
    }
    let mut c = c;
    let mut n = 4;
    while n > 0 && c[n] == 0.0 {
        n -= 1;
    }
    if n == 0 {
        return if c[0] == 0.0 {
            Err(PolyError::Zero)
        } else {
            Ok(Roots::EMPTY)
        };
    }
    // Exact normalisation by a power of two, only where the scale is extreme (keeps every
    // evaluation below overflow together with the bound on B^n below).
    let m = c.iter().fold(0.0f64, |m, x| m.max(x.abs()));
    let e = exponent(m);
    if !(-256..=256).contains(&e) {
        for x in c.iter_mut() {
            *x = scale2(*x, -e);
        }
    }
    // Exact deflation of x = 0.
    let mut out = Roots::EMPTY;
    while c[0] == 0.0 {
        out.push(0.0);
        c.copy_within(1..=n, 0);
        c[n] = 0.0;
        n -= 1;
    }
    if n == 0 {
        return Ok(out);
    }
    // Root bound; drop a leading coefficient whose roots would lie beyond evaluation range.
    let b = loop {
        let l = log2_bound(&c, n);
        if (l as i64) * (n as i64) > MAX_LOG2_BOUND_N {
            c[n] = 0.0;
            while n > 0 && c[n] == 0.0 {
                n -= 1;
            }
            if n == 0 {
                return Ok(out);
            }
            continue;
        }
        break pow2(l);
    };
    let found = solve(&c, n, b);
    if out.is_empty() {
        return Ok(found);
    }
    for &x in found.as_slice() {
        out.push(x);
    }
    out.sort();
    Ok(out)
}

/// The leading coefficient is dropped when the root bound B has n log2 B above this.
const MAX_LOG2_BOUND_N: i64 = 700;

/// floor(log2 |x|) for finite non-zero x (subnormals included).
#[inline]
fn exponent(x: f64) -> i32 {
    let bits = x.abs().to_bits();
    let e = ((bits >> 52) & 0x7ff) as i32;
    if e == 0 {
        let m = bits & ((1u64 << 52) - 1);
        63 - m.leading_zeros() as i32 - 1074
    } else {
        e - 1023
    }
}

/// 2^k for -1022 <= k <= 1023.
#[inline]
fn pow2(k: i32) -> f64 {
    debug_assert!((-1022..=1023).contains(&k));
    f64::from_bits(((k + 1023) as u64) << 52)
}

/// x * 2^k, exactly unless the result under- or overflows.
fn scale2(x: f64, k: i32) -> f64 {
    let mut x = x;
    let mut k = k;
    while k > 1000 {
        x *= pow2(1000);
        k -= 1000;
    }
    while k < -1000 {
        x *= pow2(-1000);
        k += 1000;
    }
    x * pow2(k)
}

/// ceil(t / k) for k = 1..=4 (constant divisors).
#[inline]
fn ceil_div(t: i32, k: usize) -> i32 {
    match k {
        1 => t,
        2 => (t + 1) >> 1,
        3 => -((-t).div_euclid(3)),
        _ => (t + 3) >> 2,
    }
}

/// An integer L with every root |z| < 2^L (Fujiwara's bound 2 max_k |c_{n-k}/c_n|^(1/k),
/// each ratio rounded up to a power of two). Requires c[n] != 0 and c[0] != 0.
fn log2_bound(c: &Quartic, n: usize) -> i32 {
    let en = exponent(c[n]);
    let mut l = i32::MIN;
    for k in 1..=n {
        let a = c[n - k];
        if a != 0.0 {
            // |a / c_n| < 2^t
            l = l.max(ceil_div(exponent(a) - en + 1, k));
        }
    }
    // |z| <= 2 * 2^l, strictly less than 2^(l + 1) because each ratio bound is strict.
    (l + 1).max(-1000)
}

/// 2^-L with every root |z| > 2^-L: the same bound for the reversed polynomial. Requires
/// c[0] != 0.
#[inline]
fn lower_bound<const N: usize>(c: &Quartic) -> f64 {
    let e0 = exponent(c[0]);
    let mut l = i32::MIN;
    for (k, &a) in c.iter().enumerate().take(N + 1).skip(1) {
        if a != 0.0 {
            l = l.max(ceil_div(exponent(a) - e0 + 1, k));
        }
    }
    pow2((-(l.saturating_add(1))).clamp(-1022, 1022))
}

/// Up to four roots or critical points.
#[derive(Clone, Copy)]
struct Buf<T: Copy> {
    n: usize,
    v: [T; 4],
}

impl<T: Copy + Default> Buf<T> {
    #[inline]
    fn new() -> Self {
        Buf {
            n: 0,
            v: [T::default(); 4],
        }
    }
    #[inline]
    fn push(&mut self, t: T) {
        debug_assert!(self.n < 4, "more than four roots");
        if self.n < 4 {
            self.v[self.n] = t;
            self.n += 1;
        }
    }
    #[inline]
    fn as_slice(&self) -> &[T] {
        &self.v[..self.n]
    }
}

/// Roots of the degree-n polynomial c (c[n] != 0), all of which lie in (-b, b).
fn solve(c: &Quartic, n: usize, b: f64) -> Roots {
    let r = match n {
        1 => {
            let mut r = Buf::new();
            r.push(-c[0] / c[1]);
            r
        }
        2 => quadratic::<true>(c, b),
        3 => {
            let inflections = quadratic::<false>(&derivative(c), b);
            let crit = examine_all::<3>(c, &inflections);
            roots_of_slots::<3>(c, &plan::<3>(c, crit.as_slice(), b))
        }
        _ => {
            // critical points of p: the roots of p', found with p evaluated alongside
            let d = derivative(c);
            let inflections = quadratic::<false>(&derivative(&d), b);
            let dcrit = examine_all::<3>(&d, &inflections);
            let mut crit = crits_of_slots(c, &d, &plan::<3>(&d, dcrit.as_slice(), b));
            // (polishing near a tangency moves a critical point by a few percent at most;
            // keep them sorted regardless)
            for i in 1..crit.n {
                let mut j = i;
                while j > 0 && crit.v[j - 1].x > crit.v[j].x {
                    crit.v.swap(j - 1, j);
                    j -= 1;
                }
            }
            roots_of_slots::<4>(c, &plan::<4>(c, crit.as_slice(), b))
        }
    };
    Roots { n: r.n, r: r.v }
}

#[inline]
fn derivative(c: &Quartic) -> Quartic {
    [c[1], 2.0 * c[2], 3.0 * c[3], 4.0 * c[4], 0.0]
}

/// Roots of the quadratic c (c[2] != 0) in (-b, b), by the multiplicity rule at the vertex and
/// the cancellation-free formula; `POLISH`: then refined on c like every other root (otherwise
/// they serve as critical points of the cubic above, which [`examine`] polishes when needed).
fn quadratic<const POLISH: bool>(c: &Quartic, b: f64) -> Buf<f64> {
    let mut out = Buf::new();
    let (c0, c1, c2) = (c[0], c[1], c[2]);
    let xc = -c1 / (2.0 * c2);
    let f = (c2 * xc + c1) * xc + c0;
    let s = (c2.abs() * xc.abs() + c1.abs()) * xc.abs() + c0.abs();
    if f.abs() <= ZERO_TOL * s {
        out.push(xc);
        out.push(xc);
        return out;
    }
    if (f > 0.0) == (c2 > 0.0) {
        return out;
    }
    let disc = c1 * c1 - 4.0 * c2 * c0;
    let (mut r1, mut r2) = if disc > 0.0 {
        let q = -0.5 * (c1 + disc.sqrt().copysign(c1));
        let (a, z) = (q / c2, c0 / q);
        (a.min(z), a.max(z))
    } else {
        (xc, xc)
    };
    if POLISH {
        let pos = c2 > 0.0;
        let mut slots = Buf::new();
        for (lo, hi, pos_lo, guess) in [(-b, xc, pos, r1), (xc, b, !pos, r2)] {
            slots.push(Slot {
                lo,
                hi,
                guess,
                pos_lo,
                multiple: false,
            });
        }
        let r = roots_of_slots::<2>(c, &slots);
        (r1, r2) = (r.v[0], r.v[1]);
    }
    out.push(r1.max(-b));
    out.push(r2.min(b));
    out
}

/// `if c { a } else { b }` without a branch (the bracket update is a coin flip for the branch
/// predictor).
#[inline(always)]
fn select(c: bool, a: f64, b: f64) -> f64 {
    let m = (c as u64).wrapping_neg();
    f64::from_bits((a.to_bits() & m) | (b.to_bits() & !m))
}

/// p(x), p'(x) and p''(x) for degree N.
#[inline(always)]
fn eval_d2<const N: usize>(c: &Quartic, x: f64) -> (f64, f64, f64) {
    let mut p = c[N];
    let mut d1 = 0.0;
    let mut d2 = 0.0;
    let mut i = N;
    while i > 0 {
        i -= 1;
        d2 = d2 * x + d1;
        d1 = d1 * x + p;
        p = p * x + c[i];
    }
    (p, d1, 2.0 * d2)
}

/// p(x), p'(x), p''(x), p'''(x) and S(x) for degree N.
#[inline(always)]
fn eval_all<const N: usize>(c: &Quartic, x: f64) -> (f64, f64, f64, f64, f64) {
    let a = x.abs();
    let mut p = c[N];
    let mut s = c[N].abs();
    let mut d1 = 0.0;
    let mut d2 = 0.0;
    let mut d3 = 0.0;
    let mut i = N;
    while i > 0 {
        i -= 1;
        d3 = d3 * x + d2;
        d2 = d2 * x + d1;
        d1 = d1 * x + p;
        p = p * x + c[i];
        s = s * a + c[i].abs();
    }
    (p, d1, 2.0 * d2, 6.0 * d3, s)
}

/// An (approximate) critical point x of p with p, p' and p'' there, and whether it is a
/// (multiple) root of p.
#[derive(Clone, Copy, Default)]
struct Crit {
    x: f64,
    f: f64,
    f1: f64,
    f2: f64,
    zero: bool,
}

/// The multiplicity rule at the approximate critical point x, given p, p', p'', S there;
/// `None` when x must first be polished (see [`examine`]).
#[inline]
fn classify(x: f64, f: f64, f1: f64, f2: f64, s: f64) -> Option<Crit> {
    let tol = ZERO_TOL * s;
    let gap = if f1 == 0.0 {
        0.0
    } else {
        f1 * f1 / (2.0 * f2.abs())
    };
    (f.abs() > 2.0 * gap + tol).then_some(Crit {
        x,
        f,
        f1,
        f2,
        zero: false,
    })
}

/// Evaluates p at the (approximate) critical point x and applies the multiplicity rule.
///
/// The critical points come from the level below to about 1e-7 relative only. Where that
/// could matter, i.e. where |p(x)| is not clearly larger than the quadratic-model gap
/// p'^2 / (2 |p''|) between p(x) and the true extremum value, x is first polished to
/// convergence by Newton's method on p' (a few steps at most; only near a tangency), so that a
/// multiple root is also located as well as its critical point allows.
fn examine<const N: usize>(c: &Quartic, x: f64) -> Crit {
    let mut x = x;
    let mut k = 0;
    loop {
        let (f, f1, f2, _, s) = eval_all::<N>(c, x);
        if let Some(crit) = classify(x, f, f1, f2, s) {
            return crit;
        }
        let dx = f1 / f2;
        let polishable = dx.abs() <= (1.0 / 32.0) * x.abs(); // (false for NaN)
        if k == 6 || !polishable || dx.abs() <= 2.0 * f64::EPSILON * x.abs() {
            return Crit {
                x,
                f,
                f1,
                f2,
                zero: f.abs() <= ZERO_TOL * s,
            };
        }
        x -= dx;
        k += 1;
    }
}

/// [`examine`] for each of the sorted points xs, keeping them sorted.
fn examine_all<const N: usize>(c: &Quartic, xs: &Buf<f64>) -> Buf<Crit> {
    let mut out = Buf::new();
    let mut floor = f64::NEG_INFINITY;
    for &x in xs.as_slice() {
        let e = examine::<N>(c, x.max(floor));
        floor = e.x;
        out.push(e);
    }
    out
}

/// A root to find: a bracket (lo, hi) with sign p(lo) = `pos_lo` and a start, or (`multiple`)
/// a copy of the multiple root `lo`.
#[derive(Clone, Copy, Default)]
struct Slot {
    lo: f64,
    hi: f64,
    guess: f64,
    pos_lo: bool,
    multiple: bool,
}

/// The roots of the degree-N polynomial c in (-b, b) given its sorted, examined critical
/// points, as slots in ascending order: one bracket per sign change between consecutive ones
/// (or the bounds), and k + 1 copies of the mean for a run of k critical points that are zeros.
fn plan<const N: usize>(c: &Quartic, crit: &[Crit], b: f64) -> Buf<Slot> {
    let mut out = Buf::new();
    let sign_hi = c[N] > 0.0;
    let sign_lo = if N % 2 == 1 { !sign_hi } else { sign_hi };
    let bracket = |lo: f64, hi: f64, pos_lo: bool, guess: f64| Slot {
        lo,
        hi,
        guess,
        pos_lo,
        multiple: false,
    };
    if crit.is_empty() {
        // Monotone (odd N): one root in (-b, b). Start at the inflection point for a cubic.
        let guess = if N == 3 { -c[2] / (3.0 * c[3]) } else { 0.0 };
        out.push(bracket(-b, b, sign_lo, guess));
        return out;
    }
    let flush = |out: &mut Buf<Slot>, sum: f64, k: usize| {
        let m = Slot {
            lo: sum / k as f64,
            multiple: true,
            ..Slot::default()
        };
        for _ in 0..=k {
            out.push(m);
        }
    };
    // Left end of the current interval: None = -b.
    let mut prev: Option<Crit> = None;
    let mut cl_sum = 0.0;
    let mut cl_n = 0usize;
    for &here in crit {
        if here.zero {
            cl_sum += here.x;
            cl_n += 1;
        } else if cl_n > 0 {
            flush(&mut out, cl_sum, cl_n);
            cl_sum = 0.0;
            cl_n = 0;
        } else {
            let (lo, s_lo) = match prev {
                None => (-b, sign_lo),
                Some(p) => (p.x, p.f > 0.0),
            };
            if s_lo != (here.f > 0.0) {
                let guess = guess_between(prev, Some(here), lo, here.x);
                out.push(bracket(lo, here.x, s_lo, guess));
            }
        }
        prev = Some(here);
    }
    let last = crit[crit.len() - 1];
    if cl_n > 0 {
        flush(&mut out, cl_sum, cl_n);
    } else if (last.f > 0.0) != sign_hi {
        let guess = guess_between(Some(last), None, last.x, b);
        out.push(bracket(last.x, b, last.f > 0.0, guess));
    }
    out
}

/// Lane state of the lock-step iteration.
#[derive(Clone, Copy, Default)]
struct Lane {
    lo: f64,
    hi: f64,
    x: f64,
    last: f64,
    pos_lo: bool,
    done: bool,
}

impl Lane {
    /// The lane for a bracket slot of the polynomial q (degree M): a bracket containing 0 is
    /// first cut at 0 (q(0) = q[0] exact), so that no bracket spans both signs and bisection
    /// can be geometric; q[0] == 0 there means the root is 0 exactly (`done`).
    #[inline]
    fn new<const M: usize>(q: &Quartic, s: &Slot) -> Lane {
        let (mut lo, mut hi) = (s.lo, s.hi);
        if lo < 0.0 && hi > 0.0 {
            if q[0] == 0.0 {
                return Lane {
                    x: 0.0,
                    done: true,
                    ..Lane::default()
                };
            }
            (lo, hi) = cut_at_zero(lo, hi, s.pos_lo, q[0], lower_bound::<M>(q));
        }
        let x = if s.guess > lo && s.guess < hi {
            s.guess
        } else {
            split(lo, hi)
        };
        Lane {
            lo,
            hi,
            x,
            last: hi - lo,
            pos_lo: s.pos_lo,
            done: false,
        }
    }

    /// One safeguarded Halley iteration for q with q, q', q'' = f, d1, d2 at the current x;
    /// `Some(root)` when converged: once K^2 |t|^3 <= `acc` and |t| <= `t_max` after a Halley
    /// step of relative size t (the relative error left is about K^2 |t|^3 / 4,
    /// K = x q''/q'), or a step within two ulps, or the bracket down to adjacent floats.
    ///
    /// A step is taken only if it stays inside the bracket and is at most half the previous
    /// one (so slow, linearly converging phases alternate with bisection steps, geometric on
    /// wide brackets); Newton's step replaces Halley's where Halley's is not between 1/2 and 2
    /// Newton steps (far from a root, where it can be spuriously small).
    #[inline(always)]
    fn step(&mut self, f: f64, d1: f64, d2: f64, t_max: f64, acc: f64) -> Option<f64> {
        let x = self.x;
        if f == 0.0 {
            return Some(x);
        }
        let up = (f > 0.0) == self.pos_lo;
        self.lo = select(up, x, self.lo);
        self.hi = select(up, self.hi, x);
        // Halley: 2 f f' / (2 f'^2 - f f''), i.e. Newton's step times 2 f'^2 / (2 f'^2 - f f'')
        let num = 2.0 * f * d1;
        let den = 2.0 * d1 * d1 - f * d2;
        let halley = den > 0.0 && 4.0 * d1 * d1 >= den && den >= d1 * d1;
        let step = select(halley, num, f) / select(halley, den, d1);
        if step.abs() <= t_max * x.abs() {
            let t = step / x;
            let k = x * d2 / d1;
            if (halley && t * t * t.abs() * k * k <= acc)
                || step.abs() <= 2.0 * f64::EPSILON * x.abs()
            {
                return Some((x - step).clamp(self.lo, self.hi));
            }
        }
        let xn = x - step;
        let xn = if xn > self.lo && xn < self.hi && (2.0 * step).abs() <= self.last.abs() {
            self.last = step;
            xn
        } else {
            let m = split(self.lo, self.hi);
            self.last = x - m;
            m
        };
        if xn <= self.lo || xn >= self.hi {
            return Some(xn.clamp(self.lo, self.hi));
        }
        self.x = xn;
        None
    }
}

/// The roots of the degree-N polynomial c for the slots, to full accuracy (K^2 |t|^3 <= 2^-50,
/// |t| <= 2^-16; see [`Lane::step`]), all brackets iterated in lock step so that their
/// independent evaluations overlap.
fn roots_of_slots<const N: usize>(c: &Quartic, slots: &Buf<Slot>) -> Buf<f64> {
    const T_MAX: f64 = 1.0 / (1u64 << 16) as f64;
    const ACC: f64 = 1.0 / (1u64 << 50) as f64;
    let m = slots.n;
    let mut lanes = [Lane::default(); 4];
    let mut res = [0.0; 4];
    for j in 0..m {
        let s = &slots.v[j];
        if s.multiple {
            res[j] = s.lo;
            lanes[j].done = true;
        } else {
            lanes[j] = Lane::new::<N>(c, s);
            res[j] = lanes[j].x;
        }
    }
    for _ in 0..MAX_ITER {
        let mut busy = false;
        for j in 0..m {
            let l = &mut lanes[j];
            if l.done {
                continue;
            }
            let (f, d1, d2) = eval_d2::<N>(c, l.x);
            match l.step(f, d1, d2, T_MAX, ACC) {
                Some(r) => {
                    res[j] = r;
                    l.done = true;
                }
                None => {
                    res[j] = l.x;
                    busy = true;
                }
            }
        }
        if !busy {
            break;
        }
    }
    Buf { n: m, v: res }
}

/// The critical points of the quartic c for the slots of its derivative d: Halley's method on
/// d with c evaluated alongside, so that each result is examined ([`examine`]) at its last
/// iterate. To ~1e-7 relative (K^2 |t|^3 <= 2^-24, |t| <= 2^-5); lock step as in
/// [`roots_of_slots`].
fn crits_of_slots(c: &Quartic, d: &Quartic, slots: &Buf<Slot>) -> Buf<Crit> {
    const T_MAX: f64 = 1.0 / 32.0;
    const ACC: f64 = 1.0 / (1u64 << 24) as f64;
    let m = slots.n;
    let mut lanes = [Lane::default(); 4];
    let mut res = [Crit::default(); 4];
    let mut fresh = [false; 4];
    for j in 0..m {
        let s = &slots.v[j];
        if s.multiple {
            res[j] = examine::<4>(c, s.lo);
            lanes[j].done = true;
        } else {
            lanes[j] = Lane::new::<3>(d, s);
            if lanes[j].done {
                res[j] = examine::<4>(c, lanes[j].x);
            }
            fresh[j] = !lanes[j].done;
        }
    }
    for _ in 0..MAX_ITER {
        let mut busy = false;
        for j in 0..m {
            let l = &mut lanes[j];
            if l.done {
                continue;
            }
            let x = l.x;
            let (p, f, d1, d2, s) = eval_all::<4>(c, x);
            // Early exit: within ~1/32 of the critical point, with the sign of p there
            // robustly that of the extremum, x serves as well (the top-level start uses
            // p' too).
            if f.abs() <= T_MAX * (x * d1).abs() {
                if let Some(crit) = classify(x, p, f, d1, s) {
                    l.done = true;
                    res[j] = crit;
                    continue;
                }
            }
            match l.step(f, d1, d2, T_MAX, ACC) {
                Some(r) => {
                    l.done = true;
                    res[j] = match classify(x, p, f, d1, s) {
                        Some(crit) => crit,
                        None => examine::<4>(c, r),
                    };
                }
                None => busy = true,
            }
        }
        if !busy {
            break;
        }
    }
    for j in 0..m {
        if !lanes[j].done && fresh[j] {
            res[j] = examine::<4>(c, lanes[j].x);
        }
    }
    Buf { n: m, v: res }
}

/// Start for the root in (lo, hi): the root of the quadratic Taylor model p + p' t + p'' t^2/2
/// at the critical end with the smaller |p| (written about its vertex, p' being ~0 there).
#[inline]
fn guess_between(a: Option<Crit>, b: Option<Crit>, lo: f64, hi: f64) -> f64 {
    let pick = match (a, b) {
        (Some(a), Some(b)) => {
            if a.f.abs() <= b.f.abs() {
                Some((a, 1.0))
            } else {
                Some((b, -1.0))
            }
        }
        (Some(a), None) => Some((a, 1.0)),
        (None, Some(b)) => Some((b, -1.0)),
        (None, None) => None,
    };
    if let Some((e, dir)) = pick {
        let h = e.f1 / e.f2;
        let q = -2.0 * e.f / e.f2 + h * h;
        if q > 0.0 {
            let g = (e.x - h) + dir * q.sqrt();
            if g > lo && g < hi {
                return g;
            }
        }
    }
    split(lo, hi)
}

/// A bisection point of (lo, hi): the midpoint, or the geometric mean for a wide bracket on one
/// side of zero (so that brackets spanning many orders of magnitude shrink quickly).
#[inline]
fn split(lo: f64, hi: f64) -> f64 {
    if lo > 0.0 && hi > 16.0 * lo {
        (lo * hi).sqrt()
    } else if hi < 0.0 && lo < 16.0 * hi {
        -(lo * hi).sqrt()
    } else {
        0.5 * (lo + hi)
    }
}

/// A bracket (lo, hi) containing 0 cut at 0 (q(0) = q0 exact, q0 != 0), so that no bracket
/// spans both signs and bisection can be geometric: the half with the sign change, its end at
/// 0 moved to +-lb (a lower bound on the roots' magnitude; sign q = sign q0 inside it).
#[inline]
fn cut_at_zero(lo: f64, hi: f64, pos_lo: bool, q0: f64, lb: f64) -> (f64, f64) {
    if (q0 > 0.0) == pos_lo {
        (lb.min(0.5 * hi), hi)
    } else {
        (lo, (-lb).max(0.5 * lo))
    }
}

// ------------------------------------------------------------------------------------------
// The vectogram quartic.

/// Coefficients (ascending) of the time-to-go quartic of the spherical vectogram model,
/// Eq. (6-95):
///
/// (D^2/4) tau^4 + (D R - v.v) tau^2 - 2 (r.v) tau + (R^2 - r.r) = 0,
///
/// i.e. `[R^2 - r.r, -2 r.v, D R - v.v, 0, D^2/4]`, with r = r_E - r_P, v = v_E - v_P,
/// R = `capture_radius`, D = `d` = F_P - F_E and tau = t_f - t.
///
/// ERRATA: the thesis prints the last two terms as "- 2 (t_f - t) r-dot x + (R^2 - r-dot^2)";
/// they read -2 (t_f - t)(r . v) + (R^2 - r . r). (The quartic is Eq. 6-93,
/// |r + v tau| = R + D tau^2 / 2, squared: r.r + 2 (r.v) tau + (v.v) tau^2 =
/// R^2 + D R tau^2 + D^2 tau^4 / 4.)
pub fn vectogram_quartic(r: [f64; 3], v: [f64; 3], capture_radius: f64, d: f64) -> Quartic {
    let big_r = capture_radius;
    [
        big_r * big_r - dot(&r, &r),
        -2.0 * dot(&r, &v),
        d * big_r - dot(&v, &v),
        0.0,
        0.25 * d * d,
    ]
}

/// The roots of the vectogram quartic and the law's time-to-go. See [`time_to_go`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct TimeToGo {
    /// The quartic's coefficients, ascending ([`vectogram_quartic`]).
    pub coefficients: Quartic,
    /// Every real root tau, ascending, with multiplicity (including negative and spurious ones).
    pub roots: Roots,
    /// Number of roots tau > 0 (with multiplicity), whether or not R + D tau^2/2 > 0.
    pub positive: usize,
    /// Number of roots tau > 0 with R + D tau^2/2 > 0 (the physically meaningful ones).
    pub valid_positive: usize,
    /// The smallest root tau > 0 with R + D tau^2/2 > 0; `None` when there is none.
    pub value: Option<f64>,
    /// r.r < R^2: the evader is already strictly inside the capture sphere.
    pub inside: bool,
    /// Set when there is no answer: non-finite input or coefficient (overflow), or the zero
    /// polynomial (r.r = R^2, r.v = 0, v = 0, D = 0: every tau satisfies (6-93)).
    pub error: Option<PolyError>,
}

impl TimeToGo {
    fn failed(coefficients: Quartic, error: PolyError) -> Self {
        TimeToGo {
            coefficients,
            roots: Roots::EMPTY,
            positive: 0,
            valid_positive: 0,
            value: None,
            inside: false,
            error: Some(error),
        }
    }
}

/// The time-to-go tau = t_f - t of the closed-loop law of the spherical vectogram model: the
/// smallest positive real root of the quartic (6-95) ([`vectogram_quartic`]) for which
/// R + D tau^2 / 2 > 0.
///
/// r = r_E - r_P (ft), v = v_E - v_P (ft/s), R = `capture_radius` (ft), D = `d` = F_P - F_E
/// (ft/s^2, either sign).
///
/// # What the roots mean
///
/// Write q(tau) for the quartic. q(tau) = (R + D tau^2/2)^2 - |r + v tau|^2, so a root is a time
/// at which the drifting relative position r + v tau lies on a sphere of radius
/// |R + D tau^2/2|: R plus the distance D tau^2/2 that the force difference buys when both
/// players push along the final line of sight (Eqs 6-90..6-93). Squaring lets in roots with
/// R + D tau^2/2 < 0 (possible only for D < 0, for tau > sqrt(2R/|D|)); they are spurious
/// and are excluded from `valid_positive` and `value` (but kept in `roots`).
///
/// * Outside the sphere (r.r > R^2) q(0) < 0.
///   - D > 0: q -> +inf, so there are 1 or 3 positive roots (with multiplicity), all valid.
///     With 3, the first is the entry into the capture sphere, the second an exit, the third
///     the re-entry; `value` is the first. Where the first two merge (a double root, tangency)
///     and vanish, `value` jumps to the former third root: the discontinuity of the law.
///   - D < 0: q(sqrt(2R/|D|)) <= 0 as well, so the valid positive roots come in pairs
///     (0 or 2): entry and exit, the evader's force advantage winning in the end. `value` is
///     the entry; at the tangency it disappears (`None`).
///   - D = 0: the quadratic -v.v tau^2 - 2 r.v tau + R^2 - r.r: 0 or 2 positive roots (closest
///     approach inside or outside the sphere, r.v < 0 needed).
///   - D tiny: the leading coefficient D^2/4 is tiny and two roots are huge,
///     tau ~ +-2 |v| / |D|; the positive one is reported (and, for D > 0, is `value` when the
///     D = 0 quadratic has no positive root: the slightly faster pursuer catches up eventually).
/// * Inside (r.r < R^2, `inside`) q(0) > 0: tau = 0 is already a capture and the positive roots
///   are the times at which the relative position would leave (or re-enter) the moving sphere;
///   `value` still follows the rule above (the first such time), and the caller decides what
///   to do (tau = 0 is the natural answer for a capture test).
/// * On the sphere (r.r = R^2 exactly) tau = 0 is a root (reported in `roots`, not counted as
///   positive).
///
/// # Invalid input
///
/// Non-finite input (or coefficients that overflow, |r| or |v| above ~1e154) gives no roots,
/// `value` `None` and `error` `Some(PolyError::NonFinite)`; the zero polynomial gives
/// `error` `Some(PolyError::Zero)`. No input panics. The capture radius is used as given
/// (a negative R has no physical meaning).
pub fn time_to_go(r: [f64; 3], v: [f64; 3], capture_radius: f64, d: f64) -> TimeToGo {
    let c = vectogram_quartic(r, v, capture_radius, d);
    let roots = match try_real_roots(c) {
        Ok(roots) => roots,
        Err(e) => return TimeToGo::failed(c, e),
    };
    let mut positive = 0;
    let mut valid_positive = 0;
    let mut value = None;
    for &tau in roots.as_slice() {
        if tau > 0.0 {
            positive += 1;
            if capture_radius + 0.5 * d * tau * tau > 0.0 {
                valid_positive += 1;
                if value.is_none() {
                    value = Some(tau);
                }
            }
        }
    }
    TimeToGo {
        coefficients: c,
        roots,
        positive,
        valid_positive,
        value,
        inside: c[0] > 0.0,
        error: None,
    }
}
