//! Real roots of polynomials of degree <= 4, and the time-to-go quartic of the spherical
//! vectogram model (Eq. 6-95).
//!
//! # Coefficient order
//!
//! Everywhere in this module a polynomial is `[c0, c1, c2, c3, c4]` in **ascending** powers:
//! p(x) = c0 + c1 x + c2 x^2 + c3 x^3 + c4 x^4.
//!
//! # Method: derivative-based isolation, then safeguarded Newton
//!
//! [`real_roots`] does not use Ferrari's or Cardano's formulas. It works up the chain of
//! derivatives p^(n-1) (linear), ..., p'' , p', p:
//!
//! 1. the real roots of p' (computed the same way, recursively) are the critical points
//!    x_1 <= ... <= x_m of p; they split the real line into intervals on which p is monotone,
//!    so each interval holds at most one root, and a root is there exactly when p changes sign
//!    between its ends;
//! 2. the two outer intervals are closed by a root bound B (Fujiwara's bound rounded up to a
//!    power of two), and the sign of p at +-B is that of its leading term;
//! 3. each sign change is solved by Newton's method on the original polynomial, kept inside
//!    the bracket (a bisection step replaces any Newton step that leaves the bracket or does
//!    not at least halve the step before last). The start is the root of p's quadratic Taylor
//!    model at the critical end of the interval (which for a quadratic is the exact closed form).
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
//! is at the rounding level of p (not of some transformed polynomial). The price is a few
//! dozen polynomial evaluations per call (about 50-100 ns for a quartic, see the bench).
//!
//! # Multiplicity rule (double, triple, quadruple roots)
//!
//! Let S(x) = sum |c_i| |x|^i (the scale of the rounding error of evaluating p at x). A
//! critical point x_c of p is a **zero** of p when
//!
//! |p(x_c)| <= 8 eps S(x_c),   eps = `f64::EPSILON`,
//!
//! that is, when the computed value is within twice the worst-case rounding error of Horner's
//! rule for a quartic (gamma_8 ~ 4 eps): there the sign of p is not determined by the data,
//! and the roots on either side of x_c (a root pair about to merge or just merged) are
//! reported as a double root at x_c. A run of k consecutive critical points that are all zeros
//! of p (p is within rounding of 0 on the whole span, being monotone between them) is a root
//! of multiplicity k + 1 and is reported as k + 1 copies of the mean of those critical points
//! (so a triple root appears three times, a quadruple one four times). A critical point with
//! |p| above that bound is not a root: a local minimum clearly above zero gives no roots
//! nearby, one clearly below zero gives two simple roots, one on each side.
//!
//! Consequences: a root of multiplicity m is always reported m times, so counts of positive
//! roots have the right parity; two simple roots closer than about
//! 2 sqrt(16 eps S / |p''|) (the width of the band where |p| is below the bound) merge into a
//! double root at their midpoint; a multiple root is accurate to what its conditioning allows
//! (~ sqrt(eps) relative for a double, ~ eps^(1/3) triple, ~ eps^(1/4) quadruple, when the
//! coefficients themselves are rounded), and to full accuracy when the coefficients are exact.
//!
//! # Degree, special and invalid inputs
//!
//! * Exactly zero leading coefficients lower the degree (cubic, quadratic, linear).
//! * After an exact power-of-two normalisation (largest |c_i| in [1, 2)), the leading
//!   coefficient is also dropped when it is so small that the root bound exceeds 2^(1000/n)
//!   (~1e75 for a quartic): the roots it creates could not be evaluated without overflow.
//!   Those roots (|x| > ~1e72) are not reported, and the lower-degree part, whose roots differ
//!   from the full polynomial's by far less than one ulp, is solved instead. A merely small
//!   leading coefficient (say 1e-30 relative) is **kept**: its large roots (~1e15 for a
//!   quadratic part O(1)) are genuine, well conditioned roots and are reported, and they
//!   do not disturb the small ones.
//! * Exactly zero trailing coefficients are deflated exactly: x = 0 is reported once per zero
//!   trailing coefficient.
//! * A non-zero constant has no roots. The zero polynomial (every x is a root) and any
//!   non-finite coefficient are errors of [`try_real_roots`]; [`real_roots`] returns no roots
//!   for them.

use core::fmt;
use core::ops::Deref;

/// Coefficients `[c0, c1, c2, c3, c4]` of c0 + c1 x + c2 x^2 + c3 x^3 + c4 x^4 (ascending).
pub type Quartic = [f64; 5];

/// The critical-point zero test: |p(x_c)| <= `ZERO_TOL` * S(x_c) makes x_c a multiple root.
pub const ZERO_TOL: f64 = 8.0 * f64::EPSILON;

/// Newton iterations per root before giving up (the bracket keeps the result valid anyway).
const MAX_ITER: usize = 100;

/// Up to four real roots, sorted ascending, a root of multiplicity m appearing m times.
/// Allocation-free; dereferences to `&[f64]`.
#[derive(Clone, Copy, Default, PartialEq)]
pub struct Roots {
    n: usize,
    r: [f64; 4],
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
    if !c.iter().all(|x| x.is_finite()) {
        return Err(PolyError::NonFinite);
    }
    let mut c = c;
    let mut n = 4;
    while n > 0 && c[n] == 0.0 {
        n -= 1;
    }
    if n == 0 && c[0] == 0.0 {
        return Err(PolyError::Zero);
    }
    // Exact deflation of x = 0.
    let mut out = Roots::EMPTY;
    while n > 0 && c[0] == 0.0 {
        out.push(0.0);
        c.copy_within(1..=n, 0);
        c[n] = 0.0;
        n -= 1;
    }
    if n == 0 {
        return Ok(out);
    }
    // Exact normalisation: max |c_i| in [1, 2).
    let m = c[..=n].iter().fold(0.0f64, |m, x| m.max(x.abs()));
    let s = -exponent(m);
    for x in c[..=n].iter_mut() {
        *x = scale2(*x, s);
    }
    // Drop a leading coefficient whose roots would be beyond evaluation range.
    let b = loop {
        let l = log2_bound(&c, n);
        if n >= 1 && (l as i64) * (n as i64) > 1000 {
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
    for &x in found.as_slice() {
        out.push(x);
    }
    out.sort();
    Ok(out)
}

/// floor(log2 |x|) for finite non-zero x (subnormals included).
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

/// An integer L with every root |z| < 2^L (Fujiwara's bound 2 max_k |c_{n-k}/c_n|^(1/k),
/// each ratio rounded up to a power of two). Requires c[n] != 0 and c[0] != 0.
fn log2_bound(c: &Quartic, n: usize) -> i32 {
    let en = exponent(c[n]);
    let mut l = i32::MIN;
    for k in 1..=n {
        let a = c[n - k];
        if a != 0.0 {
            // |a / c_n| < 2^t
            let t = exponent(a) - en + 1;
            let k = k as i32;
            let ceil = -((-t).div_euclid(k));
            l = l.max(ceil);
        }
    }
    // |z| <= 2 * 2^l, strictly less than 2^(l + 1) because each ratio bound is strict.
    (l + 1).max(-1000)
}

/// Roots of the degree-n polynomial c (c[n] != 0), all of which lie in (-b, b).
fn solve(c: &Quartic, n: usize, b: f64) -> Roots {
    match n {
        1 => {
            let mut r = Roots::EMPTY;
            r.push(-c[0] / c[1]);
            r
        }
        2 => {
            let mut crit = Roots::EMPTY;
            crit.push(-c[1] / (2.0 * c[2]));
            isolate::<2>(c, &crit, b)
        }
        3 => {
            let d = derivative(c);
            let crit = solve(&d, 2, b);
            isolate::<3>(c, &crit, b)
        }
        _ => {
            let d = derivative(c);
            let crit = solve(&d, 3, b);
            isolate::<4>(c, &crit, b)
        }
    }
}

#[inline]
fn derivative(c: &Quartic) -> Quartic {
    [c[1], 2.0 * c[2], 3.0 * c[3], 4.0 * c[4], 0.0]
}

/// p(x) and p'(x) for degree N.
#[inline(always)]
fn eval_d<const N: usize>(c: &Quartic, x: f64) -> (f64, f64) {
    let mut p = c[N];
    let mut d = 0.0;
    let mut i = N;
    while i > 0 {
        i -= 1;
        d = d * x + p;
        p = p * x + c[i];
    }
    (p, d)
}

/// p(x), p''(x) and S(x) for degree N.
#[inline(always)]
fn eval_crit<const N: usize>(c: &Quartic, x: f64) -> (f64, f64, f64) {
    let a = x.abs();
    let mut p = c[N];
    let mut s = c[N].abs();
    let mut d1 = 0.0;
    let mut d2 = 0.0;
    let mut i = N;
    while i > 0 {
        i -= 1;
        d2 = d2 * x + d1;
        d1 = d1 * x + p;
        p = p * x + c[i];
        s = s * a + c[i].abs();
    }
    (p, 2.0 * d2, s)
}

/// A critical point with its data.
#[derive(Clone, Copy)]
struct Crit {
    x: f64,
    f: f64,
    f2: f64,
}

/// Given the sorted critical points of the degree-N polynomial c, its roots in (-b, b).
fn isolate<const N: usize>(c: &Quartic, crit: &Roots, b: f64) -> Roots {
    let mut out = Roots::EMPTY;
    let lead = c[N];
    let sign_hi = lead > 0.0;
    let sign_lo = if N % 2 == 1 { !sign_hi } else { sign_hi };

    // Left end of the current interval: None = -b.
    let mut prev: Option<Crit> = None;
    let mut prev_zero = false;
    let mut cl_sum = 0.0;
    let mut cl_n = 0usize;

    if crit.is_empty() {
        // Monotone (odd N): one root in (-b, b). Start at the inflection point for a cubic.
        let guess = if N == 3 { -c[2] / (3.0 * c[3]) } else { 0.0 };
        out.push(refine::<N>(c, -b, b, sign_lo, guess));
        return out;
    }

    for &x in crit.as_slice() {
        let (f, f2, s) = eval_crit::<N>(c, x);
        let here = Crit { x, f, f2 };
        let zero = f.abs() <= ZERO_TOL * s;
        if zero {
            cl_sum += x;
            cl_n += 1;
        } else {
            if cl_n > 0 {
                let mean = cl_sum / cl_n as f64;
                for _ in 0..=cl_n {
                    out.push(mean);
                }
                cl_sum = 0.0;
                cl_n = 0;
            } else if !prev_zero {
                let (lo, s_lo) = match prev {
                    None => (-b, sign_lo),
                    Some(p) => (p.x, p.f > 0.0),
                };
                if s_lo != (f > 0.0) {
                    let guess = guess_between(prev, Some(here), lo, x);
                    out.push(refine::<N>(c, lo, x, s_lo, guess));
                }
            }
        }
        prev = Some(here);
        prev_zero = zero;
    }
    if cl_n > 0 {
        let mean = cl_sum / cl_n as f64;
        for _ in 0..=cl_n {
            out.push(mean);
        }
    } else if !prev_zero {
        let p = prev.expect("at least one critical point");
        if (p.f > 0.0) != sign_hi {
            let guess = guess_between(prev, None, p.x, b);
            out.push(refine::<N>(c, p.x, b, p.f > 0.0, guess));
        }
    }
    out
}

/// Start for the root in (lo, hi): the root of the quadratic Taylor model at the critical end
/// with the smaller |p| (p' = 0 there, so the model is p + p'' t^2 / 2).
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
        let q = -2.0 * e.f / e.f2;
        if q > 0.0 {
            let g = e.x + dir * q.sqrt();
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

/// The root in (lo, hi) of the degree-N polynomial c, where sign p(lo) = `pos_lo` (true: > 0)
/// and p(hi) has the opposite sign. Newton's method from `guess`, safeguarded by bisection.
fn refine<const N: usize>(c: &Quartic, lo: f64, hi: f64, pos_lo: bool, guess: f64) -> f64 {
    let (mut lo, mut hi) = (lo, hi);
    let mut x = if guess > lo && guess < hi {
        guess
    } else {
        split(lo, hi)
    };
    let mut dx_old = hi - lo;
    let mut dx = dx_old;
    for _ in 0..MAX_ITER {
        let (f, df) = eval_d::<N>(c, x);
        if std::env::var("QDBG").is_ok() {
            eprintln!("N={N} lo={lo:e} hi={hi:e} x={x:e} f={f:e} df={df:e}");
        }
        if f == 0.0 {
            return x;
        }
        if (f > 0.0) == pos_lo {
            lo = x;
        } else {
            hi = x;
        }
        let step = f / df;
        let xn = x - step;
        if step.abs() <= 2.0 * f64::EPSILON * x.abs() {
            // converged (the step is at most an ulp or two)
            return xn.clamp(lo, hi);
        }
        let newton = xn > lo && xn < hi && (2.0 * step).abs() <= dx_old.abs();
        dx_old = dx;
        let xn = if newton {
            dx = step;
            xn
        } else {
            let m = split(lo, hi);
            dx = x - m;
            m
        };
        if xn <= lo || xn >= hi || hi - lo <= 2.0 * f64::EPSILON * lo.abs().max(hi.abs()) {
            return xn.clamp(lo, hi);
        }
        x = xn;
    }
    x
}

// ------------------------------------------------------------------------------------------
// The vectogram quartic.

#[inline]
fn dot(a: &[f64; 3], b: &[f64; 3]) -> f64 {
    a[0] * b[0] + a[1] * b[1] + a[2] * b[2]
}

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
