//! The boundary-value problem: from the unknowns x = (S1..S7, T) to the invariants of the
//! start of the backward path, the scaled residual against a [`Target`] and its exact
//! Jacobian by the variational equations (module docs of [`super`]).
//!
//! The algorithms ([`super::newton`], [`super::continuation`], [`super::branch`]) see the
//! problem only through the [`Residual`] trait, and count its evaluations in their
//! [`Meter`].

use crate::ad::Dual;
use crate::game::TerminalParams;
use crate::model::{Lift, Model, Standard};
use crate::ode::{self, OdeSystem};
use crate::solve::backward::Augmented;
use crate::solve::limits::{capture_margin, Limits};
use crate::solve::segments::{self, AtCap, Branched, End, PathState, Watches};
use crate::Player;

use super::ad;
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
    pub(crate) fn evaluate<P: Residual<N>, const N: usize>(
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
    let d = |i: usize| Dual::<1>::cst(xe[i] - xp[i]);
    let q = invariants_dual(
        [d(0), d(1), d(2)],
        &xp.map(Dual::<1>::cst),
        &xe.map(Dual::<1>::cst),
    );
    q.map(|v| v.re)
}

#[inline]
fn invariants_dual<const K: usize>(
    d: [Dual<K>; 3],
    xp: &[Dual<K>; 6],
    xe: &[Dual<K>; 6],
) -> [Dual<K>; NX] {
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
            let (f, g) = ad::standard_rates(self.m, who, &x, &l, self.branch[who.index()]);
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
        if !(s[0] > self.limits.min_speed
            && s[0] < self.limits.max_speed
            && s[4] > self.limits.min_speed
            && s[4] < self.limits.max_speed
            && s[1].abs() < self.limits.max_abs_gamma
            && s[5].abs() < self.limits.max_abs_gamma)
        {
            return Err(Infeasible::Terminal);
        }
        let v: [Dual<7>; 7] = core::array::from_fn(|k| Dual::var(s[k], k));
        let big_r = self.capture_radius;
        let (s3s, s3c) = v[2].sin_cos();
        let (s4s, s4c) = v[3].sin_cos();
        let pos_e = [s3c * s4c * big_r, s3c * s4s * big_r, s3s * big_r];
        let vel = |speed: Dual<7>, gamma: Dual<7>, chi: Dual<7>| {
            let (sg, cg) = gamma.sin_cos();
            let (sc, cc) = chi.sin_cos();
            [speed * cg * cc, speed * cg * sc, speed * sg]
        };
        let z = Dual::cst(0.0);
        let vp = vel(v[0], v[1], z);
        let ve = vel(v[4], v[5], v[6]);
        let rv =
            pos_e[0] * (ve[0] - vp[0]) + pos_e[1] * (ve[1] - vp[1]) + pos_e[2] * (ve[2] - vp[2]);
        if rv.re >= 0.0 || !rv.re.is_finite() {
            return Err(Infeasible::Terminal);
        }
        let two_nu = -1.0 / rv;
        let lp = [-two_nu * pos_e[0], -two_nu * pos_e[1], -two_nu * pos_e[2]];
        let p = [z, z, z, v[0], v[1], z, lp[0], lp[1], lp[2], z, z, z];
        let e = [
            pos_e[0], pos_e[1], pos_e[2], v[4], v[5], v[6], -lp[0], -lp[1], -lp[2], z, z, z,
        ];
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
        let q = invariants_dual(d, &xp, &xe);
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
