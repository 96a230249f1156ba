//! Pseudo-arclength continuation (Keller's method) and what the shooting solver does with
//! it: rays of the target for branch switching at folds, and the Newton homotopy.
//!
//! [`trace`] follows a curve H(y) = 0, H: R^M -> R^(M-1) (M = N + 1), from a point on it:
//! an Euler predictor along the unit tangent (the null vector of dH/dy, oriented along the
//! previous one), a Newton corrector on the bordered system [dH/dy; t] dy = [-H; -t . (y -
//! y_pred)], the step grown after an easy correction and halved after a failed one, until
//! the last component lambda of y changes sign. It passes the turning points (folds) in
//! lambda where natural continuation ([`super::continuation`]) stops.
//!
//! The shooting solver traces f(x) = lambda d (f the scaled residual): from an
//! extremal (lambda = 0) along a ray d of the target, where lambda returns to 0 the curve is
//! on another extremal through the same start, met at a fold (branch switching); from
//! a guess g with d = f(g) (lambda = 1) down to lambda = 0 (the Newton homotopy).

use crate::linalg::{smallest_left_singular, solve_dense};

use super::newton::{self, NewtonOptions};
use super::problem::{inf_norm, AtTarget, Residual, Target, NX};
use super::search::{same_extremal, NEWTON_ITERATIONS};
use super::termination::{Infeasible, Meter, Termination};
use super::{Extremal, Method, Shooter};

/// A curve H(y) = 0 in R^M, H with N = M - 1 components.
pub trait Curve<const N: usize, const M: usize> {
    /// H(y) and dH/dy (N x M), or why `y` has none.
    fn eval(&self, y: &[f64; M]) -> Result<([f64; N], [[f64; M]; N]), Infeasible>;
}

/// How [`trace`] steps.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ArcOptions {
    /// The first arclength step.
    pub step: f64,
    /// The largest arclength step.
    pub max_step: f64,
    /// The curve ends when the step falls below this.
    pub min_step: f64,
    /// The largest arclength.
    pub max_arc: f64,
    /// The largest number of steps.
    pub max_steps: usize,
    /// Corrector iterations per step.
    pub corrector_iterations: usize,
    /// A corrected point is on the curve when the inf-norm of H is at most this.
    pub tol: f64,
    /// The factor of the step after a correction of at most 2 iterations (capped by
    /// `max_step`).
    pub grow: f64,
}

/// The first sign change of the last component of y along the curve from `y0` (the
/// tangent there oriented along `seed`), by linear interpolation between the two points
/// around it; `Err` says why the curve ended first (its steps, arclength or the budget).
/// Each corrector iteration counts as an iteration of `meter`, each evaluation as one.
pub fn trace<C: Curve<N, M>, const N: usize, const M: usize>(
    curve: &C,
    y0: &[f64; M],
    seed: &[f64; M],
    o: &ArcOptions,
    meter: &mut Meter,
) -> Result<[f64; M], Termination> {
    const { assert!(M == N + 1) };
    let eval = |y: &[f64; M], meter: &mut Meter| {
        meter.evaluations += 1;
        curve.eval(y)
    };
    // The unit tangent: [jj; prev] t = e_N, oriented along prev.
    let tangent = |jj: &[[f64; M]; N], prev: &[f64; M]| -> Option<[f64; M]> {
        let mut a = [[0.0; M]; M];
        a[..N].copy_from_slice(jj);
        a[N] = *prev;
        let mut b = [0.0; M];
        b[N] = 1.0;
        let t = solve_dense(a, b)?;
        let n = t.iter().map(|v| v * v).sum::<f64>().sqrt();
        (n > 0.0 && n.is_finite()).then(|| t.map(|v| v / n))
    };
    let mut y = *y0;
    let (_, jj) = eval(&y, meter).map_err(|why| Termination::Infeasible { why })?;
    let mut t = tangent(&jj, seed).ok_or(Termination::Singular)?;
    let (mut h, mut arc) = (o.step, 0.0);
    for _ in 0..o.max_steps {
        if arc >= o.max_arc {
            return Err(Termination::CurveEnded);
        }
        if h < o.min_step {
            return Err(Termination::StepTooSmall);
        }
        if let Some(b) = meter.exhausted() {
            return Err(b);
        }
        let yp: [f64; M] = core::array::from_fn(|k| y[k] + h * t[k]);
        let mut yc = yp;
        let mut accepted = None;
        for it in 0..o.corrector_iterations {
            meter.iterations += 1;
            let Ok((g, jj)) = eval(&yc, meter) else { break };
            if inf_norm(&g) <= o.tol {
                accepted = Some((jj, it));
                break;
            }
            let mut a = [[0.0; M]; M];
            let mut b = [0.0; M];
            a[..N].copy_from_slice(&jj);
            for i in 0..N {
                b[i] = -g[i];
            }
            a[N] = t;
            b[N] = -(0..M).map(|k| (yc[k] - yp[k]) * t[k]).sum::<f64>();
            let Some(dy) = solve_dense(a, b) else { break };
            for k in 0..M {
                yc[k] += dy[k];
            }
        }
        let Some((jj, it)) = accepted else {
            h *= 0.5;
            continue;
        };
        let tn = tangent(&jj, &t).ok_or(Termination::Singular)?;
        if y[N] * yc[N] < 0.0 || (yc[N] == 0.0 && y[N] != 0.0) {
            let w = y[N] / (y[N] - yc[N]);
            return Ok(core::array::from_fn(|k| y[k] + w * (yc[k] - y[k])));
        }
        y = yc;
        t = tn;
        arc += h;
        if it <= 2 {
            h = (h * o.grow).min(o.max_step);
        }
    }
    Err(Termination::CurveEnded)
}

/// Scales of the unknowns (S1..S7, T) in the arclength of the shooting curves: speeds in
/// 1000 ft/s, angles in rad, T in 10 s.
pub const ARC_SCALE: [f64; NX] = [1000.0, 1.0, 1.0, 1.0, 1000.0, 1.0, 1.0, 10.0];
/// Number of ray directions (each both ways): the left singular vectors of the smallest
/// singular values of the Jacobian.
pub const RAY_DIRECTIONS: usize = 4;
/// The rays of the branch switching at folds ([`Shooter::solve_all`]).
pub const RAY: ArcOptions = ArcOptions {
    step: 0.05,
    max_step: 0.25,
    min_step: 1e-4,
    max_arc: 2.0,
    max_steps: 40,
    corrector_iterations: 6,
    // Residual at which a corrector step is accepted (the crossing is then polished to
    // the solver's tolerance by Newton at the target).
    tol: 1e-9,
    grow: 1.5,
};
/// The Newton homotopy from a guess: the rays' steps with a longer arclength and four
/// times the steps.
pub const HOMOTOPY: ArcOptions = ArcOptions {
    max_arc: 6.0,
    max_steps: 4 * RAY.max_steps,
    ..RAY
};

/// The curve f(x) = lambda d of the shooting residual f, in y = (x / [`ARC_SCALE`],
/// lambda).
pub(crate) struct Ray<'a> {
    pub problem: AtTarget<'a>,
    pub d: [f64; NX],
}

impl Curve<NX, { NX + 1 }> for Ray<'_> {
    fn eval(&self, y: &[f64; NX + 1]) -> Result<([f64; NX], [[f64; NX + 1]; NX]), Infeasible> {
        let x: [f64; NX] = core::array::from_fn(|k| y[k] * ARC_SCALE[k]);
        let ev = self.problem.evaluate(&x, true)?;
        let mut g = ev.f;
        let j = ev.jacobian.ok_or(Infeasible::Integrator)?;
        let mut jj = [[0.0; NX + 1]; NX];
        for i in 0..NX {
            g[i] -= y[NX] * self.d[i];
            for k in 0..NX {
                jj[i][k] = j[i][k] * ARC_SCALE[k];
            }
            jj[i][NX] = -self.d[i];
        }
        Ok((g, jj))
    }
}

impl Ray<'_> {
    /// Traces the ray from (x0, lam0): lambda first moves towards 0 when lam0 is not 0 and
    /// first increases when it is; returns x where lambda changes sign.
    pub(crate) fn cross(
        &self,
        (x0, lam0): (&[f64; NX], f64),
        o: &ArcOptions,
        meter: &mut Meter,
    ) -> Result<[f64; NX], Termination> {
        let y0: [f64; NX + 1] =
            core::array::from_fn(|k| if k < NX { x0[k] / ARC_SCALE[k] } else { lam0 });
        let mut seed = [0.0; NX + 1];
        seed[NX] = if lam0 > 0.0 { -1.0 } else { 1.0 };
        let y = trace(self, &y0, &seed, o, meter)?;
        Ok(core::array::from_fn(|k| y[k] * ARC_SCALE[k]))
    }
}

impl Shooter {
    /// Branch switching from a known extremal `from` through the target: the other extremals
    /// through the same start that meet `from` at a fold of the field of extremals.
    ///
    /// Near a fold two extremals through nearby starts merge and vanish, so the target is
    /// moved along a ray, f(x) = lambda d (f the scaled residual), and the solution curve
    /// (x, lambda) is followed by pseudo-arclength continuation ([`trace`]), which passes
    /// the turning point where the extremal meets its partner; where lambda returns to 0
    /// the curve is on the partner, which Newton then polishes at the target itself. The
    /// rays are d = +-u for the left singular vectors u of the [`RAY_DIRECTIONS`] smallest
    /// singular values of the (column-scaled) Jacobian at `from`: the directions in which
    /// the start moves fastest towards a fold. Each ray is bounded by [`RAY`]. Returns each
    /// ray's termination, with its extremal where it found one not seen before (neither
    /// `from` nor an earlier ray's).
    pub(crate) fn branches(
        &self,
        target: &Target,
        from: &Extremal,
        meter: &mut Meter,
    ) -> Vec<(Termination, Option<Extremal>)> {
        let mut js = from.jacobian;
        for row in &mut js {
            for (k, v) in row.iter_mut().enumerate() {
                *v *= ARC_SCALE[k];
            }
        }
        let Some(dirs) = smallest_left_singular::<NX, RAY_DIRECTIONS>(&js) else {
            return vec![(Termination::NoDirection, None)];
        };
        let x0 = from.unknowns();
        let problem = self.at(target);
        let mut out: Vec<(Termination, Option<Extremal>)> = Vec::new();
        for d in dirs {
            for sign in [1.0, -1.0] {
                if let Some(t) = meter.exhausted() {
                    out.push((t, None));
                    return out;
                }
                let ray = Ray {
                    problem,
                    d: d.map(|v| sign * v),
                };
                let guess = match ray.cross((&x0, 0.0), &RAY, meter) {
                    Ok(g) => g,
                    Err(t) => {
                        out.push((t, None));
                        continue;
                    }
                };
                match newton::solve(&problem, &guess, &self.newton(NEWTON_ITERATIONS), meter) {
                    Ok(s) => {
                        let e = self.extremal(s, Method::Branch);
                        let new = !same_extremal(&e, from)
                            && !out
                                .iter()
                                .any(|(_, f)| f.as_ref().is_some_and(|f| same_extremal(f, &e)));
                        out.push((e.termination, new.then_some(e)));
                    }
                    Err(f) => out.push((f.termination, None)),
                }
            }
        }
        out
    }

    /// Newton options of the solver with `max_iterations` (the solver's tolerance,
    /// acceptance level, line search and step caps).
    pub(crate) fn newton(&self, max_iterations: usize) -> NewtonOptions<NX> {
        NewtonOptions {
            tol: self.options.tol,
            accept: self.options.accept,
            max_iterations,
            line_search: self.options.line_search,
            caps: self.options.step_caps,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::solve::shoot::termination::Budget;

    /// The unit circle x^2 + lambda^2 = 1, a curve in R^2 with turning points in lambda at
    /// x = 0; parametrised as H(x, lambda) = x^2 + lambda^2 - 1.
    struct Circle;
    impl Curve<1, 2> for Circle {
        fn eval(&self, y: &[f64; 2]) -> Result<([f64; 1], [[f64; 2]; 1]), Infeasible> {
            Ok((
                [y[0] * y[0] + y[1] * y[1] - 1.0],
                [[2.0 * y[0], 2.0 * y[1]]],
            ))
        }
    }

    fn meter() -> Meter {
        Meter::new(
            Budget {
                max_iterations: 10_000,
                max_evaluations: 100_000,
            },
            None,
        )
    }

    const ARC: ArcOptions = ArcOptions {
        step: 0.05,
        max_step: 0.25,
        min_step: 1e-6,
        max_arc: 10.0,
        max_steps: 200,
        corrector_iterations: 6,
        tol: 1e-12,
        grow: 1.5,
    };

    #[test]
    fn pseudo_arclength_passes_the_turning_point_to_the_other_branch() {
        // From (-1, 0) with lambda first increasing: over the top (the fold at lambda = 1,
        // where x(lambda) turns back) to lambda = 0 again at x = +1, the other solution of
        // x^2 = 1 - lambda^2 at lambda = 0.
        let mut m = meter();
        let y = trace(&Circle, &[-1.0, 0.0], &[0.0, 1.0], &ARC, &mut m).unwrap();
        // The crossing is interpolated linearly between two points at most 0.25 apart on
        // the circle: x within 1 - cos(0.125) of 1, lambda 0.
        assert!((y[0] - 1.0).abs() < 0.01, "{y:?}");
        assert!(y[1].abs() < 1e-12, "{y:?}");
        // The arclength from (-1, 0) to (1, 0) over the top is pi: at least pi / 0.25 steps.
        assert!(m.iterations >= 13 && m.evaluations >= m.iterations, "{m:?}");
        // Seeded the other way it goes under the bottom and ends at the same point.
        let y = trace(&Circle, &[-1.0, 0.0], &[0.0, -1.0], &ARC, &mut meter()).unwrap();
        assert!((y[0] - 1.0).abs() < 0.01 && y[1].abs() < 1e-12, "{y:?}");
    }

    #[test]
    fn each_way_a_curve_ends_has_its_termination() {
        // Too short an arc (the crossing is pi away).
        let short = ArcOptions {
            max_arc: 1.0,
            ..ARC
        };
        let e = trace(&Circle, &[-1.0, 0.0], &[0.0, 1.0], &short, &mut meter()).unwrap_err();
        assert_eq!(e, Termination::CurveEnded);
        let few = ArcOptions {
            max_steps: 3,
            ..ARC
        };
        let e = trace(&Circle, &[-1.0, 0.0], &[0.0, 1.0], &few, &mut meter()).unwrap_err();
        assert_eq!(e, Termination::CurveEnded);
        // The budget.
        let mut tight = Meter::new(
            Budget {
                max_iterations: 5,
                max_evaluations: 100,
            },
            None,
        );
        let e = trace(&Circle, &[-1.0, 0.0], &[0.0, 1.0], &ARC, &mut tight).unwrap_err();
        assert_eq!(e, Termination::MaxIterations);
        // A first step below the smallest one.
        let tiny = ArcOptions {
            min_step: 0.1,
            ..ARC
        };
        let e = trace(&Circle, &[-1.0, 0.0], &[0.0, 1.0], &tiny, &mut meter()).unwrap_err();
        assert_eq!(e, Termination::StepTooSmall);
        // Off the curve's domain at the start.
        struct Nowhere;
        impl Curve<1, 2> for Nowhere {
            fn eval(&self, _: &[f64; 2]) -> Result<([f64; 1], [[f64; 2]; 1]), Infeasible> {
                Err(Infeasible::Terminal)
            }
        }
        let e = trace(&Nowhere, &[0.0, 0.0], &[0.0, 1.0], &ARC, &mut meter()).unwrap_err();
        assert_eq!(
            e,
            Termination::Infeasible {
                why: Infeasible::Terminal
            }
        );
        // A singular tangent system at the start: the seed orthogonal to the tangent.
        let e = trace(&Circle, &[-1.0, 0.0], &[1.0, 0.0], &ARC, &mut meter()).unwrap_err();
        assert_eq!(e, Termination::Singular);
    }
}
