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
//!
//! # Files
//!
//! * `mod.rs`: the types, evaluation, and [`try_real_roots`] (degree, scaling, deflation);
//! * `bounds.rs`: exact powers of two and the root bounds that close the outer brackets;
//! * `isolate.rs`: derivative-based isolation (brackets and runs of multiple roots);
//! * `multiplicity.rs`: the multiplicity rule at a critical point;
//! * `polish.rs`: the safeguarded Halley iteration in lock step;
//! * `vectogram.rs`: the time-to-go quartic of Eq. (6-95) and its validity rule.

use core::fmt;
use core::ops::Deref;

mod bounds;
mod isolate;
mod multiplicity;
mod polish;
mod vectogram;

use self::bounds::{exponent, log2_bound, pow2, scale2, MAX_LOG2_BOUND_N};
use self::isolate::solve;
pub use self::vectogram::{time_to_go, vectogram_quartic, TimeToGo};

/// Coefficients `[c0, c1, c2, c3, c4]` of c0 + c1 x + c2 x^2 + c3 x^3 + c4 x^4 (ascending).
pub type Quartic = [f64; 5];

/// The critical-point zero test: |p(x_c)| <= `ZERO_TOL` * S(x_c) makes x_c a multiple root.
pub const ZERO_TOL: f64 = 8.0 * f64::EPSILON;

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
///
/// ```
/// use dogfight_core::quartic::real_roots;
/// // (x - 1)(x - 2)(x - 3)(x - 4) = 24 - 50 x + 35 x^2 - 10 x^3 + x^4
/// let r = real_roots([24.0, -50.0, 35.0, -10.0, 1.0]);
/// assert_eq!(r.len(), 4);
/// for (got, want) in r.as_slice().iter().zip([1.0, 2.0, 3.0, 4.0]) {
///     assert!((got - want).abs() < 1e-14, "{got}");
/// }
/// // (x - 2)^2 (x^2 + 1): the double root is counted twice, the complex pair not at all.
/// let r = real_roots([4.0, -4.0, 5.0, -4.0, 1.0]);
/// assert_eq!(r.as_slice(), [2.0, 2.0]);
/// ```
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

// Internal values shared by the stages.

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
