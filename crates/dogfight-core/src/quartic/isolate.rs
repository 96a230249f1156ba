//! Derivative-based isolation of the real roots (module docs of [`super`]): inflection
//! points, then critical points, then roots, each level bracketed by the one below; a run of
//! critical points that are zeros of p ([`super::multiplicity`]) is a multiple root.

use super::multiplicity::{examine_all, Crit};
use super::polish::{crits_of_slots, roots_of_slots, split};
use super::{Buf, Quartic, Roots, Slot, ZERO_TOL};

/// Roots of the degree-n polynomial c (c[n] != 0), all of which lie in (-b, b).
pub(super) fn solve(c: &Quartic, n: usize, b: f64) -> Roots {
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
/// they serve as critical points of the cubic above, which
/// [`examine`](super::multiplicity::examine) polishes when needed).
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
