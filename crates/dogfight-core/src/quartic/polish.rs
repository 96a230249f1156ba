//! The safeguarded Halley iteration that solves every bracket to full accuracy, all
//! brackets of a level in lock step so that their independent evaluations overlap.

use super::bounds::lower_bound;
use super::multiplicity::{classify, eval_all, examine, Crit};
use super::{Buf, Quartic, Slot};

/// Iterations per bracket before giving up (the bracket keeps the result valid anyway).
const MAX_ITER: usize = 100;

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
pub(super) fn roots_of_slots<const N: usize>(c: &Quartic, slots: &Buf<Slot>) -> Buf<f64> {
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
pub(super) fn crits_of_slots(c: &Quartic, d: &Quartic, slots: &Buf<Slot>) -> Buf<Crit> {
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

/// A bisection point of (lo, hi): the midpoint, or the geometric mean for a wide bracket on one
/// side of zero (so that brackets spanning many orders of magnitude shrink quickly).
#[inline]
pub(super) fn split(lo: f64, hi: f64) -> f64 {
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
