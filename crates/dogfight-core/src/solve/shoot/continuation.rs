//! Natural-parameter continuation: a family of problems f_lambda(x) = 0 solved by Newton at
//! a sequence of parameters, each from the previous solution.
//!
//! - [`natural`]: lambda from 0 (where the start is exact) to 1 (the problem wanted), the
//!   step adapted (grown after an easy solve, halved after a failure). The shooting solver
//!   moves the target along the straight line from the start of a guess's own path to the
//!   given start.
//! - [`along`]: the problems are the points of a sampled curve in time (the states of a
//!   flight from near capture back to its start), with a secant predictor in time.
//!
//! Both stop at a fold of the family, where the solution turns back in lambda
//! ([`super::branch`] follows the curve through it).

use super::newton::{self, NewtonOptions, Solution};
use super::problem::Residual;
use super::termination::{Failed, Meter, Termination};

/// A one-parameter family of problems.
pub trait Family<const N: usize> {
    /// The problem at one parameter.
    type Problem: Residual<N>;
    /// The problem at `lambda` in [0, 1].
    fn at(&self, lambda: f64) -> Self::Problem;
}

/// How [`natural`] steps.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct NaturalOptions {
    /// The first step in lambda (default 0.25).
    pub first_step: f64,
    /// The continuation fails when the step falls below this (default 1/1024).
    pub min_step: f64,
    /// The factor of the step after a solve of at most [`NaturalOptions::easy`] iterations
    /// (default 1.5).
    pub grow: f64,
    /// Newton iterations of an easy solve (default 3).
    pub easy: usize,
    /// The Newton tolerance before lambda = 1 (default 1e-6).
    pub intermediate_tol: f64,
}

impl Default for NaturalOptions {
    fn default() -> Self {
        NaturalOptions {
            first_step: 0.25,
            min_step: 1.0 / 1024.0,
            grow: 1.5,
            easy: 3,
            intermediate_tol: 1e-6,
        }
    }
}

/// Natural continuation from `x0`, exact at lambda = 0, to lambda = 1 (module docs).
/// `newton` is the solve at lambda = 1 (its tolerance); the intermediate ones use
/// [`NaturalOptions::intermediate_tol`]. The solution's iterations are those of all steps.
pub fn natural<F: Family<N>, const N: usize>(
    family: &F,
    x0: &[f64; N],
    newton: &NewtonOptions<N>,
    o: &NaturalOptions,
    meter: &mut Meter,
) -> Result<Solution<N, <F::Problem as Residual<N>>::Extra>, Failed> {
    let mut x = *x0;
    let (mut lam, mut step) = (0.0f64, o.first_step);
    let mut iterations = 0;
    let mut last: Option<Failed> = None;
    let fail = |last: Option<Failed>, t: Termination| match last {
        Some(f) => f.within(t),
        None => Failed {
            feasible_start: false,
            ..Failed::new(t, f64::INFINITY)
        },
    };
    while lam < 1.0 {
        if let Some(t) = meter.exhausted() {
            return Err(fail(last, t));
        }
        if step < o.min_step {
            return Err(fail(last, Termination::StepTooSmall));
        }
        let next = (lam + step).min(1.0);
        let p = family.at(next);
        let tol = if next >= 1.0 {
            newton.tol
        } else {
            o.intermediate_tol
        };
        match newton::solve(&p, &x, &NewtonOptions { tol, ..*newton }, meter) {
            Ok(s) => {
                iterations += s.iterations;
                x = s.x;
                lam = next;
                if lam >= 1.0 {
                    let mut s = s;
                    s.iterations = iterations;
                    return Ok(s);
                }
                if s.iterations <= o.easy {
                    step *= o.grow;
                }
            }
            Err(f) => {
                last = Some(f);
                step *= 0.5;
            }
        }
    }
    Err(fail(last, Termination::StepTooSmall))
}

/// A family of problems at the points of a curve sampled in time (t increasing with the
/// index; the last point is the end where the continuation starts).
pub trait Samples<const N: usize> {
    /// The problem at one point.
    type Problem: Residual<N>;
    /// Number of points.
    fn points(&self) -> usize;
    /// The time of point `j`.
    fn time(&self, j: usize) -> f64;
    /// The problem at point `j`.
    fn at(&self, j: usize) -> Self::Problem;
    /// d x / d tau at the end, tau = t_end - t (the first predictor step).
    fn slope(&self) -> [f64; N];
}

/// How [`along`] steps.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct AlongOptions {
    /// Newton tolerance before the last point (default 1e-8).
    pub intermediate_tol: f64,
    /// Newton iterations per point (default 10).
    pub max_iterations: usize,
    /// The first step, as a fraction of the number of points (default 1/20).
    pub first_step_fraction: usize,
}

impl Default for AlongOptions {
    fn default() -> Self {
        AlongOptions {
            intermediate_tol: 1e-8,
            max_iterations: 10,
            first_step_fraction: 20,
        }
    }
}

/// Continuation along sampled points from point `j0` with the guess `x0` there back to
/// point 0: each point is solved by Newton from the previous solution advanced by a secant
/// predictor in tau (the first step by [`Samples::slope`]); the step in points doubles after
/// an easy solve (at most 3 iterations, up to a quarter of the points), and after a failure
/// the continuation returns to the last solution and halves it. `newton` is the solve at
/// point 0.
pub fn along<S: Samples<N>, const N: usize>(
    samples: &S,
    (j0, x0): (usize, [f64; N]),
    newton: &NewtonOptions<N>,
    o: &AlongOptions,
    meter: &mut Meter,
) -> Result<Solution<N, <S::Problem as Residual<N>>::Extra>, Failed> {
    let n = samples.points();
    let tc = samples.time(n - 1);
    let slope = samples.slope();
    let (mut j, mut x) = (j0, x0);
    let mut prev: Option<(f64, [f64; N])> = None;
    let mut step = (n / o.first_step_fraction).max(1);
    let mut iterations = 0;
    let mut last = Failed::at_start(Termination::StepTooSmall);
    loop {
        if let Some(t) = meter.exhausted() {
            return Err(Failed::new(t, last.residual));
        }
        let tol = if j == 0 {
            newton.tol
        } else {
            o.intermediate_tol
        };
        let opts = NewtonOptions {
            tol,
            max_iterations: o.max_iterations,
            ..*newton
        };
        match newton::solve(&samples.at(j), &x, &opts, meter) {
            Ok(s) => {
                iterations += s.iterations;
                if j == 0 {
                    let mut s = s;
                    s.iterations = iterations;
                    return Ok(s);
                }
                let xs = s.x;
                let tau = tc - samples.time(j);
                if s.iterations <= 3 {
                    step = (step * 2).min(n / 4 + 1);
                }
                let jn = j.saturating_sub(step);
                let dtau = samples.time(j) - samples.time(jn);
                // Secant predictor in tau.
                x = xs;
                if let Some((tp, xp)) = prev {
                    let h = tau - tp;
                    if h > 0.0 {
                        for k in 0..N {
                            x[k] += (xs[k] - xp[k]) / h * dtau;
                        }
                    }
                } else {
                    for k in 0..N {
                        x[k] += slope[k] * dtau;
                    }
                }
                prev = Some((tau, xs));
                j = jn;
            }
            Err(f) => {
                last = f;
                if step <= 1 {
                    return Err(last.within(Termination::StepTooSmall));
                }
                // Back to the last solution, half the step.
                let Some((tp, xp)) = prev else {
                    return Err(last.within(Termination::StepTooSmall));
                };
                let jp = (0..n)
                    .rposition(|i| tc - samples.time(i) >= tp - 1e-9)
                    .unwrap_or(0);
                step /= 2;
                j = jp.saturating_sub(step);
                x = xp;
                for k in 0..N {
                    x[k] += slope[k] * (samples.time(jp) - samples.time(j));
                }
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::solve::shoot::newton::{LineSearch, StepCaps};
    use crate::solve::shoot::problem::Evaluation;
    use crate::solve::shoot::termination::{Budget, Infeasible};

    /// f_lambda(x) = x^2 - (1 + 3 lambda): from x = 1 at lambda 0 to x = 2 at lambda 1.
    struct Square(f64);
    impl Residual<1> for Square {
        type Extra = ();
        fn evaluate(&self, x: &[f64; 1], _: bool) -> Result<Evaluation<1, ()>, Infeasible> {
            Ok(Evaluation {
                f: [x[0] * x[0] - self.0],
                jacobian: Some([[2.0 * x[0]]]),
                extra: (),
            })
        }
    }
    struct Line {
        to: f64,
    }
    impl Family<1> for Line {
        type Problem = Square;
        fn at(&self, lambda: f64) -> Square {
            Square(1.0 + self.to * lambda)
        }
    }

    fn newton() -> NewtonOptions<1> {
        NewtonOptions {
            tol: 1e-14,
            accept: 1e-12,
            max_iterations: 12,
            line_search: LineSearch::default(),
            caps: StepCaps {
                relative: [0.0],
                absolute: [0.1],
            },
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

    #[test]
    fn natural_continuation_reaches_the_end_of_a_regular_family() {
        let s = natural(
            &Line { to: 3.0 },
            &[1.0],
            &newton(),
            &NaturalOptions::default(),
            &mut meter(),
        )
        .unwrap();
        assert!((s.x[0] - 2.0).abs() < 1e-14, "{:?}", s.x);
        assert!(
            s.iterations >= 10,
            "the step caps make it work: {}",
            s.iterations
        );
    }

    #[test]
    fn natural_continuation_stops_at_a_fold() {
        // x^2 = 1 - 2 lambda has no real solution beyond lambda = 1/2: the steps shrink at
        // the fold until they are too small.
        let e = natural(
            &Line { to: -2.0 },
            &[1.0],
            &newton(),
            &NaturalOptions::default(),
            &mut meter(),
        )
        .unwrap_err();
        assert_eq!(e.termination, Termination::StepTooSmall);
        let mut few = Meter::new(
            Budget {
                max_iterations: 3,
                max_evaluations: 10_000,
            },
            None,
        );
        let e = natural(
            &Line { to: 3.0 },
            &[1.0],
            &newton(),
            &NaturalOptions::default(),
            &mut few,
        )
        .unwrap_err();
        assert_eq!(e.termination, Termination::MaxIterations);
    }

    /// Points t_j = j / 10 (j = 0..=10) of the family x^2 = 1 + 3 (1 - t): x = 1 at the end
    /// (t = 1), x = 2 at t = 0.
    struct Track;
    impl Samples<1> for Track {
        type Problem = Square;
        fn points(&self) -> usize {
            11
        }
        fn time(&self, j: usize) -> f64 {
            j as f64 / 10.0
        }
        fn at(&self, j: usize) -> Square {
            Square(1.0 + 3.0 * (1.0 - self.time(j)))
        }
        fn slope(&self) -> [f64; 1] {
            [1.5] // dx/dtau at tau = 0
        }
    }

    #[test]
    fn continuation_along_samples_reaches_the_first_point() {
        let s = along(
            &Track,
            (10, [1.0]),
            &newton(),
            &AlongOptions::default(),
            &mut meter(),
        )
        .unwrap();
        assert!((s.x[0] - 2.0).abs() < 1e-14, "{:?}", s.x);
    }
}
