//! Newton's method with a backtracking (Armijo) line search and per-component step caps,
//! over any [`Residual`], ending in a typed [`Termination`] (argmin's Gauss-Newton with
//! line search is the model: the line search is a small solver of its own inside each
//! step).
//!
//! One iteration: solve J d = -f (LU, [`crate::linalg::Lu`]; numerically singular J ends
//! with [`Termination::Singular`]), shrink d uniformly so that no component exceeds its
//! cap ([`StepCaps`]), then halve the step length alpha from 1 until
//! |f(x + alpha d)|^2 <= (1 - c alpha) |f(x)|^2 (c the Armijo constant) or the halvings
//! run out; a trial point without a residual counts as no decrease. Converged when the
//! inf-norm of f is at most the tolerance; a failed line search at a residual within the
//! acceptance level is reported as [`Termination::Accepted`].

use crate::linalg::Lu;

use super::problem::{inf_norm, Evaluation, Residual};
use super::termination::{Failed, Meter, Termination};

/// The backtracking line search.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct LineSearch {
    /// The Armijo constant c of the sufficient-decrease test (default 1e-4).
    pub armijo: f64,
    /// Halvings of the step length before the search fails (default 12).
    pub halvings: usize,
}

impl Default for LineSearch {
    fn default() -> Self {
        LineSearch {
            armijo: 1e-4,
            halvings: 12,
        }
    }
}

/// Per-component bounds on a Newton step: |d_k| <= max(relative_k x_k, absolute_k); the
/// whole step is shrunk by the largest violation.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct StepCaps<const N: usize> {
    /// Caps relative to the current x_k (0 for none).
    pub relative: [f64; N],
    /// Absolute caps (infinite for none).
    pub absolute: [f64; N],
}

impl<const N: usize> StepCaps<N> {
    /// No caps.
    pub fn none() -> Self {
        StepCaps {
            relative: [0.0; N],
            absolute: [f64::INFINITY; N],
        }
    }

    /// The cap of component `k` at `x`.
    #[inline]
    pub fn cap(&self, x: &[f64; N], k: usize) -> f64 {
        (self.relative[k] * x[k]).max(self.absolute[k])
    }
}

/// How Newton runs.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct NewtonOptions<const N: usize> {
    /// Converged when the inf-norm of f is at most this.
    pub tol: f64,
    /// When the line search fails, a residual at most this (or `tol`) is accepted.
    pub accept: f64,
    /// Iterations of this call (the [`Meter`]'s budget bounds it too).
    pub max_iterations: usize,
    /// The line search.
    pub line_search: LineSearch,
    /// The step caps.
    pub caps: StepCaps<N>,
}

/// A converged Newton solve.
#[derive(Debug, Clone)]
pub struct Solution<const N: usize, E> {
    /// The solution, normalised by [`Residual::normalise`].
    pub x: [f64; N],
    /// The inf-norm of f there.
    pub residual: f64,
    /// The Jacobian there.
    pub jacobian: [[f64; N]; N],
    /// The problem's extra data of the last evaluation.
    pub extra: E,
    /// Iterations spent.
    pub iterations: usize,
    /// [`Termination::Converged`] or [`Termination::Accepted`].
    pub termination: Termination,
}

/// Newton from `x0` (module docs). The iterations and evaluations count against `meter`.
pub fn solve<P: Residual<N>, const N: usize>(
    p: &P,
    x0: &[f64; N],
    o: &NewtonOptions<N>,
    meter: &mut Meter,
) -> Result<Solution<N, P::Extra>, Failed> {
    let mut x = *x0;
    let mut ev: Evaluation<N, P::Extra> = meter
        .evaluate(p, &x, true)
        .map_err(|why| Failed::at_start(Termination::Infeasible { why }))?;
    let mut n2 = norm2(&ev.f);
    let mut best = inf_norm(&ev.f);
    let mut it = 0;
    loop {
        let f = ev.f;
        let ninf = inf_norm(&f);
        best = best.min(ninf);
        let jac = ev.jacobian.unwrap_or([[0.0; N]; N]);
        let done = |x: &[f64; N], ev: Evaluation<N, P::Extra>, it: usize, termination| {
            let mut x = *x;
            p.normalise(&mut x);
            Solution {
                x,
                residual: ninf,
                jacobian: jac,
                extra: ev.extra,
                iterations: it,
                termination,
            }
        };
        if ninf <= o.tol {
            return Ok(done(&x, ev, it, Termination::Converged));
        }
        if it >= o.max_iterations {
            return Err(Failed::new(Termination::MaxIterations, best));
        }
        if let Some(t) = meter.exhausted() {
            return Err(Failed::new(t, best));
        }
        meter.iterations += 1;
        it += 1;
        let Some(lu) = Lu::new(&jac) else {
            return Err(Failed::new(Termination::Singular, best));
        };
        let mut d = lu.solve(&f.map(|v| -v));
        let mut shrink = 1.0f64;
        for (k, dk) in d.iter().enumerate() {
            let cap = o.caps.cap(&x, k);
            if dk.abs() > cap {
                shrink = shrink.min(cap / dk.abs());
            }
        }
        for v in &mut d {
            *v *= shrink;
        }
        let mut alpha = 1.0;
        let mut accepted = None;
        for _ in 0..o.line_search.halvings {
            let mut xt = x;
            for k in 0..N {
                xt[k] += alpha * d[k];
            }
            if let Ok(evt) = meter.evaluate(p, &xt, true) {
                let nt = norm2(&evt.f);
                if nt <= (1.0 - o.line_search.armijo * alpha) * n2 {
                    accepted = Some((xt, evt, nt));
                    break;
                }
            }
            alpha *= 0.5;
        }
        match accepted {
            Some((xt, evt, nt)) => {
                (x, ev, n2) = (xt, evt, nt);
            }
            None => {
                if ninf <= o.accept.max(o.tol) {
                    return Ok(done(&x, ev, it, Termination::Accepted));
                }
                return Err(Failed::new(Termination::LineSearchFailed, best));
            }
        }
    }
}

fn norm2<const N: usize>(f: &[f64; N]) -> f64 {
    f.iter().map(|v| v * v).sum()
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::solve::shoot::termination::{Budget, Infeasible};

    /// F(x, y) = (x^2 + y^2 - 1, x - y): roots +-(1, 1)/sqrt 2, a singular Jacobian on the
    /// line x = -y (J = [[2x, 2y], [1, -1]]); no residual for x < `floor`.
    struct Circle {
        floor: f64,
    }

    impl Residual<2> for Circle {
        type Extra = ();
        fn evaluate(&self, x: &[f64; 2], _: bool) -> Result<Evaluation<2, ()>, Infeasible> {
            if x[0] < self.floor {
                return Err(Infeasible::Path);
            }
            Ok(Evaluation {
                f: [x[0] * x[0] + x[1] * x[1] - 1.0, x[0] - x[1]],
                jacobian: Some([[2.0 * x[0], 2.0 * x[1]], [1.0, -1.0]]),
                extra: (),
            })
        }
    }

    fn options() -> NewtonOptions<2> {
        NewtonOptions {
            tol: 1e-14,
            accept: 1e-12,
            max_iterations: 50,
            line_search: LineSearch::default(),
            caps: StepCaps::none(),
        }
    }

    fn meter() -> Meter {
        Meter::new(
            Budget {
                max_iterations: 1000,
                max_evaluations: 10_000,
            },
            None,
        )
    }

    const FREE: Circle = Circle {
        floor: f64::NEG_INFINITY,
    };

    #[test]
    fn converges_quadratically_to_the_root() {
        let mut m = meter();
        let s = solve(&FREE, &[2.0, 0.5], &options(), &mut m).unwrap();
        let r = core::f64::consts::FRAC_1_SQRT_2;
        assert_eq!(s.termination, Termination::Converged);
        assert!(
            (s.x[0] - r).abs() < 1e-15 && (s.x[1] - r).abs() < 1e-15,
            "{:?}",
            s.x
        );
        assert!(s.iterations <= 7, "{} iterations", s.iterations);
        assert_eq!(m.iterations, s.iterations);
        // One evaluation at the start plus at least one per iteration.
        assert!(m.evaluations > s.iterations);
    }

    #[test]
    fn each_way_of_stopping_has_its_termination() {
        let o = options();
        // A singular Jacobian at the start: x = -y.
        let e = solve(&FREE, &[0.5, -0.5], &o, &mut meter()).unwrap_err();
        assert_eq!(e.termination, Termination::Singular);
        // An infeasible start.
        let e = solve(&Circle { floor: 1.0 }, &[0.5, 0.5], &o, &mut meter()).unwrap_err();
        assert_eq!(
            e.termination,
            Termination::Infeasible {
                why: Infeasible::Path
            }
        );
        assert!(!e.feasible_start);
        // The root (x = 0.707) is in the infeasible region: every trial point is refused.
        let e = solve(&Circle { floor: 0.9 }, &[2.0, 0.5], &o, &mut meter()).unwrap_err();
        assert_eq!(e.termination, Termination::LineSearchFailed);
        assert!(e.feasible_start && e.residual.is_finite());
        // The iteration bound of the call.
        let one = NewtonOptions {
            max_iterations: 1,
            ..o
        };
        let e = solve(&FREE, &[2.0, 0.5], &one, &mut meter()).unwrap_err();
        assert_eq!(e.termination, Termination::MaxIterations);
        // The budget's bounds.
        let mut few = Meter::new(
            Budget {
                max_iterations: 2,
                max_evaluations: 100,
            },
            None,
        );
        let e = solve(&FREE, &[2.0, 0.5], &o, &mut few).unwrap_err();
        assert_eq!(e.termination, Termination::MaxIterations);
        assert_eq!(few.iterations, 2);
        let mut few = Meter::new(
            Budget {
                max_iterations: 100,
                max_evaluations: 2,
            },
            None,
        );
        let e = solve(&FREE, &[2.0, 0.5], &o, &mut few).unwrap_err();
        assert_eq!(e.termination, Termination::MaxEvaluations);
        // The deadline, when set, ends the solve with its own termination.
        let mut late = Meter::new(
            Budget {
                max_iterations: 100,
                max_evaluations: 100,
            },
            Some(std::time::Duration::ZERO),
        );
        let e = solve(&FREE, &[2.0, 0.5], &o, &mut late).unwrap_err();
        assert_eq!(e.termination, Termination::Deadline);
        // A failed line search within the acceptance level is reported as accepted (no
        // halvings allowed, from just off the root).
        let r = core::f64::consts::FRAC_1_SQRT_2;
        let strict = NewtonOptions {
            accept: 1e-8,
            line_search: LineSearch {
                halvings: 0,
                ..LineSearch::default()
            },
            ..o
        };
        let s = solve(&FREE, &[r + 1e-10, r], &strict, &mut meter()).unwrap();
        assert_eq!(s.termination, Termination::Accepted);
        assert!(s.residual <= 1e-8 && s.residual > strict.tol);
        let e = solve(&FREE, &[2.0, 0.5], &strict, &mut meter()).unwrap_err();
        assert_eq!(e.termination, Termination::LineSearchFailed);
    }

    #[test]
    fn step_caps_bound_every_component() {
        // From (10, 0.5) the full step moves x by about -5; capped at 1 per iteration (and y
        // by 25 % of itself), the iterates creep in, and still converge.
        let capped = NewtonOptions {
            caps: StepCaps {
                relative: [0.0, 0.25],
                absolute: [1.0, 0.0],
            },
            ..options()
        };
        assert_eq!(capped.caps.cap(&[10.0, 0.5], 0), 1.0);
        assert_eq!(capped.caps.cap(&[10.0, 0.5], 1), 0.125);
        let free = solve(&FREE, &[10.0, 0.5], &options(), &mut meter()).unwrap();
        let s = solve(&FREE, &[10.0, 0.5], &capped, &mut meter()).unwrap();
        assert_eq!(s.termination, Termination::Converged);
        assert!(s.iterations > free.iterations);
    }
}
