//! The multiplicity rule (module docs of [`super`]): a critical point x_c of p is a zero of p,
//! hence a multiple root, when |p(x_c)| <= `ZERO_TOL` S(x_c).

use super::{Buf, Quartic, ZERO_TOL};

/// p(x), p'(x), p''(x), p'''(x) and S(x) for degree N.
#[inline(always)]
pub(super) fn eval_all<const N: usize>(c: &Quartic, x: f64) -> (f64, f64, f64, f64, f64) {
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
pub(super) struct Crit {
    pub(super) x: f64,
    pub(super) f: f64,
    pub(super) f1: f64,
    pub(super) f2: f64,
    pub(super) zero: bool,
}

/// The multiplicity rule at the approximate critical point x, given p, p', p'', S there;
/// `None` when x must first be polished (see [`examine`]).
#[inline]
pub(super) fn classify(x: f64, f: f64, f1: f64, f2: f64, s: f64) -> Option<Crit> {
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
pub(super) fn examine<const N: usize>(c: &Quartic, x: f64) -> Crit {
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
pub(super) fn examine_all<const N: usize>(c: &Quartic, xs: &Buf<f64>) -> Buf<Crit> {
    let mut out = Buf::new();
    let mut floor = f64::NEG_INFINITY;
    for &x in xs.as_slice() {
        let e = examine::<N>(c, x.max(floor));
        floor = e.x;
        out.push(e);
    }
    out
}
