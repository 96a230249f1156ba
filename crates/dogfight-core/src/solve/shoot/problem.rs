//! The boundary-value problem: from the unknowns x = (S1..S7, T) to the invariants of the
//! start of the backward path, the scaled residual against a [`Target`] and its exact
//! Jacobian by the variational equations (module docs of [`super`]).
//!
//! The algorithms ([`super::newton`], [`super::continuation`], [`super::branch`]) see the
//! problem only through the [`Residual`] trait, and count its evaluations in their
//! [`Meter`].

use crate::ad::{Dual, Real};
use crate::game::TerminalParams;
use crate::model::{Lift, Model, Standard};
use crate::ode::{self, OdeSystem};
use crate::solve::backward::Augmented;
use crate::solve::limits::{capture_margin, domain_margins, Limits};
use crate::solve::segments::{self, AtCap, Branched, End, PathState, Watches};
use crate::Player;

use super::termination::{Infeasible, Meter};

/// Number of unknowns and of equations: S1..S7 and T.
pub const NX: usize = 8;
/// Scale of the speed components of the residual, ft/s.
pub(crate) const SPEED_SCALE: f64 = 1000.0;

/// The variational state: for each player p, row 8p is (x, lambda) and rows 8p + 1 + k their
/// derivatives with respect to S_{k+1}.
pub(crate) type Var = [[f64; 12]; 16];

impl PathState<6> for Var {
    #[inline]
    fn state(&self, i: usize) -> &[f64; 6] {
        self[8 * i][..6].try_into().expect("6 of 12")
    }
    #[inline]
    fn costate(&self, i: usize) -> &[f64; 6] {
        self[8 * i][6..].try_into().expect("6 of 12")
    }
}

/// A square system of `N` equations in `N` unknowns, f(x) = 0, as the algorithms see it.
pub trait Residual<const N: usize> {
    /// What an evaluation carries besides f and its Jacobian (the shooting problem: the
    /// start of the backward path).
    type Extra: Clone;

    /// f(x) and, with `jacobian`, df/dx; `Err` names why `x` has no residual.
    fn evaluate(
        &self,
        x: &[f64; N],
        jacobian: bool,
    ) -> Result<Evaluation<N, Self::Extra>, Infeasible>;

    /// Brings `x` to its canonical form (angles wrapped) when a solution is reported.
    fn normalise(&self, _x: &mut [f64; N]) {}
}

/// One evaluation of a [`Residual`].
#[derive(Debug, Clone)]
pub struct Evaluation<const N: usize, E> {
    /// f(x).
    pub f: [f64; N],
    /// df/dx, if asked for.
    pub jacobian: Option<[[f64; N]; N]>,
    /// The problem's extra data.
    pub extra: E,
}

impl Meter {
    /// Evaluates `p` at `x`, counting the evaluation.
    pub fn evaluate<P: Residual<N>, const N: usize>(
        &mut self,
        p: &P,
        x: &[f64; N],
        jacobian: bool,
    ) -> Result<Evaluation<N, P::Extra>, Infeasible> {
        self.evaluations += 1;
        p.evaluate(x, jacobian)
    }
}

/// The eight invariants of a pair of standard-model states under translation and rotation
/// about the vertical: r_E - r_P in the pursuer's heading frame, V_P, gamma_P, V_E,
/// gamma_E, chi_E - chi_P (not wrapped).
pub fn invariants(xp: &[f64; 6], xe: &[f64; 6]) -> [f64; NX] {
    let d = [xe[0] - xp[0], xe[1] - xp[1], xe[2] - xp[2]];
    invariants_of(d, xp, xe)
}

/// [`invariants`] over any [`Real`], with `d` = r_E - r_P.
#[inline]
fn invariants_of<R: Real>(d: [R; 3], xp: &[R; 6], xe: &[R; 6]) -> [R; NX] {
    let (s, c) = xp[5].sin_cos();
    [
        c * d[0] + s * d[1],
        c * d[1] - s * d[0],
        d[2],
        xp[3],
        xp[4],
        xe[3],
        xe[4],
        xe[5] - xp[5],
    ]
}

/// Wraps an angle into (-pi, pi].
#[inline]
pub(crate) fn wrap(a: f64) -> f64 {
    crate::geom::wrap_angle(a)
}

/// The given start as the target of the shooting.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Target {
    /// [`invariants`] of the start.
    pub q: [f64; NX],
    /// `[x_P, x_E]` as given.
    pub states: [[f64; 6]; 2],
}

impl Target {
    /// From the pursuer's and the evader's standard-model states.
    pub fn new(xp: &[f64; 6], xe: &[f64; 6]) -> Self {
        Target {
            q: invariants(xp, xe),
            states: [*xp, *xe],
        }
    }

    /// The initial range, ft.
    pub fn range(&self) -> f64 {
        (self.q[0] * self.q[0] + self.q[1] * self.q[1] + self.q[2] * self.q[2]).sqrt()
    }
}

/// The residual map at one point.
#[derive(Debug, Clone, Copy)]
pub(crate) struct Eval {
    /// Invariants of the path's start.
    pub q: [f64; NX],
    /// dq / d(S, T) (unscaled), if asked for.
    pub dq: Option<[[f64; NX]; NX]>,
    /// The path's start.
    pub start: Augmented<6>,
}

/// The physics of the shooting: the standard model, R, and how paths are integrated.
#[derive(Debug, Clone, Copy)]
pub(crate) struct Bvp<'a> {
    pub model: &'a Standard,
    pub capture_radius: f64,
    pub ode: ode::Options,
    pub limits: Limits,
}

/// `[x_P, lambda_P, x_E, lambda_E]` of a path state (its values, not its derivatives).
pub(crate) fn augmented<S: PathState<6>>(y: &S) -> Augmented<6> {
    [*y.state(0), *y.costate(0), *y.state(1), *y.costate(1)]
}

/// The forward-time rates of both players' states and costates at `y` with the lift
/// branches held (the backward system's right-hand side).
pub(crate) fn rates(m: &Standard, branch: [Option<bool>; 2], y: &Augmented<6>) -> Augmented<6> {
    let mut dy: Augmented<6> = [[0.0; 6]; 4];
    Sys { m, branch }.rhs(0.0, y, &mut dy);
    dy
}

/// The values of a terminal state over dual numbers ([`Bvp::terminal_dual`]).
pub(crate) fn terminal_values(term: &[[Dual<7>; 12]; 2]) -> Augmented<6> {
    core::array::from_fn(|r| core::array::from_fn(|j| term[r / 2][6 * (r % 2) + j].re))
}

/// The backward system with the branches held, f64 or variational.
pub(crate) struct Sys<'a> {
    pub m: &'a Standard,
    pub branch: [Option<bool>; 2],
}

impl Branched for Sys<'_> {
    #[inline]
    fn branches(&mut self) -> &mut [Option<bool>; 2] {
        &mut self.branch
    }
}

impl OdeSystem<Augmented<6>> for Sys<'_> {
    #[inline]
    fn rhs(&mut self, _t: f64, y: &Augmented<6>, dy: &mut Augmented<6>) {
        for who in Player::BOTH {
            let i = who.index();
            let (f, l) = self
                .m
                .minimax_rates(who, &y[2 * i], &y[2 * i + 1], self.branch[i]);
            dy[2 * i] = f;
            dy[2 * i + 1] = l;
        }
    }
}

impl OdeSystem<Var> for Sys<'_> {
    #[inline]
    fn rhs(&mut self, _t: f64, y: &Var, dy: &mut Var) {
        for who in Player::BOTH {
            let b = 8 * who.index();
            let mut x = [Dual::<7>::cst(0.0); 6];
            let mut l = [Dual::<7>::cst(0.0); 6];
            for j in 0..6 {
                x[j].re = y[b][j];
                l[j].re = y[b][j + 6];
                for k in 0..7 {
                    x[j].eps[k] = y[b + 1 + k][j];
                    l[j].eps[k] = y[b + 1 + k][j + 6];
                }
            }
            let (f, g) = self
                .m
                .minimax_rates_of(who, &x, &l, self.branch[who.index()]);
            for j in 0..6 {
                dy[b][j] = f[j].re;
                dy[b][j + 6] = g[j].re;
                for k in 0..7 {
                    dy[b + 1 + k][j] = f[j].eps[k];
                    dy[b + 1 + k][j + 6] = g[j].eps[k];
                }
            }
        }
    }
}

/// What a path integration reports at each accepted step: t, the state, the branches.
pub(crate) type StepHook<'a, S> = dyn FnMut(f64, &S, &[Option<bool>; 2]) + 'a;

impl Bvp<'_> {
    /// The terminal augmented state of `s` over dual numbers in S1..S7 (Eqs 4-82..4-93,
    /// transversality 4-57..4-69), or why it is not admissible.
    pub fn terminal_dual(&self, s: &[f64; 7]) -> Result<[[Dual<7>; 12]; 2], Infeasible> {
        let tp = TerminalParams::new(*s);
        if tp.validate().is_err() || s[2].abs() >= core::f64::consts::FRAC_PI_2 {
            return Err(Infeasible::Terminal);
        }
        // Both terminal flights inside the domain limits.
        for (who, v, gamma) in [(Player::Pursuer, s[0], s[1]), (Player::Evader, s[4], s[5])] {
            let x = [0.0, 0.0, 0.0, v, gamma, 0.0];
            if !domain_margins(self.model, who, &x, &self.limits)
                .iter()
                .all(|m| *m > 0.0)
            {
                return Err(Infeasible::Terminal);
            }
        }
        let v: [Dual<7>; 7] = core::array::from_fn(|k| Dual::var(s[k], k));
        let [p, e] = TerminalParams::terminal_augmented(&v, self.capture_radius)
            .ok_or(Infeasible::Terminal)?;
        // Controls 0/0 even in the limit (Error::SingularTerminal).
        for (who, y) in [(Player::Pursuer, &p), (Player::Evader, &e)] {
            let x: [f64; 6] = core::array::from_fn(|j| y[j].re);
            let l: [f64; 6] = core::array::from_fn(|j| y[j + 6].re);
            if self.model.optimal_control_limit(who, &x, &l).is_none() {
                return Err(Infeasible::Singular);
            }
        }
        Ok([p, e])
    }

    /// The backward path of `x` = (S, T): its start and, with `jac`, the Jacobian of the
    /// invariants. `on_step` sees (t, y) at every accepted step (variational runs only).
    pub fn eval(
        &self,
        x: &[f64; NX],
        jac: bool,
        on_step: Option<&mut StepHook<'_, Var>>,
    ) -> Result<Eval, Infeasible> {
        let s: [f64; 7] = core::array::from_fn(|k| x[k]);
        let duration = x[7];
        if !(duration > 0.0 && duration.is_finite()) {
            return Err(Infeasible::Terminal);
        }
        let term = self.terminal_dual(&s)?;
        if !jac {
            let (y, _) = self.run(
                terminal_values(&term),
                duration,
                &mut |_, _: &Augmented<6>, _| {},
            )?;
            return Ok(Eval {
                q: invariants(&y[0], &y[2]),
                dq: None,
                start: y,
            });
        }
        let mut y0: Var = [[0.0; 12]; 16];
        for i in 0..2 {
            for j in 0..12 {
                y0[8 * i][j] = term[i][j].re;
                for k in 0..7 {
                    y0[8 * i + 1 + k][j] = term[i][j].eps[k];
                }
            }
        }
        let mut noop = |_: f64, _: &Var, _: &[Option<bool>; 2]| {};
        let cb: &mut StepHook<'_, Var> = match on_step {
            Some(f) => f,
            None => &mut noop,
        };
        let (y, branch) = self.run(y0, duration, cb)?;
        let (q, dq) = self.invariants_jacobian(&y, &branch);
        Ok(Eval {
            q,
            dq: Some(dq),
            start: augmented(&y),
        })
    }

    /// The invariants at a variational state and their derivatives with respect to S and
    /// the duration (d/dT of the start = minus the right-hand side there).
    pub fn invariants_jacobian(
        &self,
        y: &Var,
        branch: &[Option<bool>; 2],
    ) -> ([f64; NX], [[f64; NX]; NX]) {
        let rate = rates(self.model, *branch, &augmented(y));
        let xd = |i: usize| -> [Dual<NX>; 6] {
            core::array::from_fn(|j| {
                let mut eps = [0.0; NX];
                for (k, e) in eps.iter_mut().enumerate().take(7) {
                    *e = y[8 * i + 1 + k][j];
                }
                eps[7] = -rate[2 * i][j];
                Dual {
                    re: y[8 * i][j],
                    eps,
                }
            })
        };
        let (xp, xe) = (xd(0), xd(1));
        let d = [xe[0] - xp[0], xe[1] - xp[1], xe[2] - xp[2]];
        let q = invariants_of(d, &xp, &xe);
        let mut dq = [[0.0; NX]; NX];
        for (row, qi) in dq.iter_mut().zip(&q) {
            *row = qi.eps;
        }
        (q.map(|v| v.re), dq)
    }

    /// Integrates a backward path of `duration` from `y0` segment by segment
    /// ([`crate::solve::segments`], rejecting paths with more than
    /// [`segments::MAX_SWITCHES`] switches), rejecting paths that enter the capture sphere
    /// or leave the domain. Returns the start and the branches there.
    pub fn run<S: PathState<6>>(
        &self,
        y0: S,
        duration: f64,
        on_step: &mut StepHook<'_, S>,
    ) -> Result<(S, [Option<bool>; 2]), Infeasible>
    where
        for<'a> Sys<'a>: OdeSystem<S>,
    {
        let r2 = self.capture_radius * self.capture_radius;
        let watches = Watches {
            model: self.model,
            limits: self.limits,
            capture: Some((r2, capture_margin(y0.state(0), y0.state(1), r2))),
            at_cap: AtCap::Reject,
        };
        let mut sys = Sys {
            m: self.model,
            branch: [None, None],
        };
        let out = segments::integrate(
            &watches,
            &mut sys,
            y0,
            duration,
            &self.ode,
            &mut |s, branch| on_step(s.t(), s.y(), branch),
        )
        .map_err(|_| Infeasible::Integrator)?;
        match out.end {
            End::Reached => Ok((out.y, out.branches)),
            End::Domain { .. } | End::Capture => Err(Infeasible::Path),
            End::TooManySwitches => Err(Infeasible::Integrator),
        }
    }

    /// Both players' optimal controls at a path start.
    pub fn start_controls(&self, y: &Augmented<6>) -> [Lift; 2] {
        Player::BOTH.map(|who| {
            let i = who.index();
            self.model
                .optimal_control_limit(who, &y[2 * i], &y[2 * i + 1])
                .unwrap_or_default()
        })
    }

    /// The scaled residual of invariants `q` against the target.
    pub fn residual(&self, q: &[f64; NX], target: &Target) -> [f64; NX] {
        let mut f = [0.0; NX];
        for k in 0..NX {
            f[k] = (q[k] - target.q[k]) / self.scale(k);
        }
        f[7] = wrap(q[7] - target.q[7]);
        f
    }

    /// The scale of residual component `k`: positions by R, speeds by [`SPEED_SCALE`],
    /// angles in rad.
    pub fn scale(&self, k: usize) -> f64 {
        match k {
            0..=2 => self.capture_radius,
            3 | 5 => SPEED_SCALE,
            _ => 1.0,
        }
    }

    /// The Jacobian of the invariants scaled as the residual.
    pub fn scaled_jacobian(&self, dq: &[[f64; NX]; NX]) -> [[f64; NX]; NX] {
        let mut j = *dq;
        for (k, row) in j.iter_mut().enumerate() {
            let s = self.scale(k);
            for v in row.iter_mut() {
                *v /= s;
            }
        }
        j
    }
}

/// The shooting residual towards one target: the [`Residual`] the algorithms solve.
#[derive(Debug, Clone, Copy)]
pub(crate) struct AtTarget<'a> {
    pub bvp: Bvp<'a>,
    pub target: Target,
}

impl Residual<NX> for AtTarget<'_> {
    type Extra = Augmented<6>;

    fn evaluate(
        &self,
        x: &[f64; NX],
        jacobian: bool,
    ) -> Result<Evaluation<NX, Augmented<6>>, Infeasible> {
        let ev = self.bvp.eval(x, jacobian, None)?;
        Ok(Evaluation {
            f: self.bvp.residual(&ev.q, &self.target),
            jacobian: ev.dq.map(|d| self.bvp.scaled_jacobian(&d)),
            extra: ev.start,
        })
    }

    fn normalise(&self, x: &mut [f64; NX]) {
        normalise(x);
    }
}

/// Keeps S4 and S7 in (-pi, pi].
pub(crate) fn normalise(x: &mut [f64; NX]) {
    x[3] = wrap(x[3]);
    x[6] = wrap(x[6]);
}

/// The largest absolute component.
pub(crate) fn inf_norm<const N: usize>(f: &[f64; N]) -> f64 {
    f.iter().fold(0.0f64, |a, v| a.max(v.abs()))
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::game::THESIS_RUNS;
    use crate::solve::backward::{self, BackwardOptions, BackwardProblem, Record, Stop};
    use crate::solve::shoot::{ShootOptions, Shooter};
    use crate::GameParams;

    fn model() -> Standard {
        Standard::new(&GameParams::default())
    }

    /// The start of the backward path of terminal parameters `s`.
    fn start_of(s: [f64; 7], duration: f64) -> [[f64; 6]; 2] {
        let t = TerminalParams::new(s).terminal_state(5000.0);
        let o = BackwardOptions {
            record: Record::Ends,
            ..Default::default()
        };
        let p = BackwardProblem::new(model(), t, 5000.0, duration, o).unwrap();
        let sol = backward::solve(&p);
        assert_eq!(sol.stop, Stop::Completed);
        [sol.start.y[0], sol.start.y[2]]
    }

    #[test]
    fn sensitivities_match_finite_differences_of_the_shooting_map() {
        let mut o = ShootOptions::default();
        o.ode.rtol = 1e-12;
        o.ode.atol = 1e-12;
        let shooter = Shooter::new(model(), 5000.0, o).unwrap();
        for (run, s) in THESIS_RUNS.iter().enumerate() {
            let start = start_of(*s, 10.0);
            let target = shooter.target(&start).unwrap();
            let p = shooter.at(&target);
            // A point off the solution, so that the residual is not zero.
            let x: [f64; NX] =
                core::array::from_fn(|k| if k < 7 { s[k] * 1.01 + 0.002 } else { 8.5 });
            let jac = p.evaluate(&x, true).unwrap().jacobian.unwrap();
            for k in 0..NX {
                let h = 1e-5 * x[k].abs().max(0.1);
                let mut a = x;
                a[k] += h;
                let mut b = x;
                b[k] -= h;
                let fa = p.evaluate(&a, false).unwrap().f;
                let fb = p.evaluate(&b, false).unwrap().f;
                let col_scale = (0..NX).fold(0.0f64, |m, i| m.max(jac[i][k].abs()));
                for i in 0..NX {
                    let fd = (fa[i] - fb[i]) / (2.0 * h);
                    assert!(
                        (fd - jac[i][k]).abs() <= 1e-5 * col_scale,
                        "run {} d f{i} / d x{k}: fd {fd} exact {}",
                        run + 1,
                        jac[i][k]
                    );
                }
            }
        }
    }

    #[test]
    fn infeasible_points_are_classified() {
        let shooter = Shooter::new(model(), 5000.0, ShootOptions::default()).unwrap();
        let start = start_of(THESIS_RUNS[0], 10.0);
        let p = shooter.at(&shooter.target(&start).unwrap());
        let mut x: [f64; NX] =
            core::array::from_fn(|k| if k < 7 { THESIS_RUNS[0][k] } else { 10.0 });
        assert!(p.evaluate(&x, false).is_ok());
        // T not positive, a speed outside the limits, an opening terminal state.
        x[7] = -1.0;
        assert_eq!(p.evaluate(&x, false).unwrap_err(), Infeasible::Terminal);
        x[7] = 10.0;
        x[0] = 5000.0;
        assert_eq!(p.evaluate(&x, true).unwrap_err(), Infeasible::Terminal);
        x[0] = 1200.0;
        x[3] = core::f64::consts::PI; // the evader behind the pursuer, flying away
        x[6] = core::f64::consts::PI;
        assert_eq!(p.evaluate(&x, false).unwrap_err(), Infeasible::Terminal);
        // A 40 s path of Run 1 leaves the domain (speeds run away in backward time) or
        // enters the sphere.
        let mut long = x;
        long[3] = THESIS_RUNS[0][3];
        long[6] = THESIS_RUNS[0][6];
        long[7] = 40.0;
        assert_eq!(p.evaluate(&long, false).unwrap_err(), Infeasible::Path);
    }
}
