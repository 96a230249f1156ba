//! The boundary-value problem of the standard model (Ch. IV, Ch. VIII's recommendation): from
//! a given initial state of both aircraft, the open-loop minimax trajectory that ends on the
//! capture sphere, found by shooting on the terminal parameters.
//!
//! # Unknowns and equations
//!
//! The unknowns are x = (S1..S7, T): the terminal parameters of Fig. 2 (Eqs 4-82..4-93) and
//! the duration. The backward path from the terminal state of S (states and costates,
//! transversality Eqs 4-57..4-69, the control limit at t_f Eqs 4-98..4-101) is integrated for
//! T seconds; its start must equal the given state modulo the game's symmetries (translation
//! in x, y, z and rotation about the vertical). The eight invariants compared are ([`invariants`])
//! the relative position r_E - r_P turned into the pursuer's heading frame (3), V_P, gamma_P,
//! V_E, gamma_E and chi_E - chi_P. The residual is scaled: positions by R, speeds by
//! [`SPEED_SCALE`], angles in rad; its size is the largest component (the inf-norm).
//!
//! # Sensitivities
//!
//! Exact, by the variational equations: the players' dynamics are uncoupled (Appendix A),
//! so the backward state-costate system is two independent 12-dimensional systems coupled
//! only through the terminal conditions, and each is integrated together with its
//! derivatives with respect to S1..S7 (forward-mode dual numbers through the right-hand
//! side, [`ad::standard_rates`]; 12 x 7 per player, block-diagonal). The derivative with
//! respect to T is minus the right-hand side at the start. The lift-saturation switch is a
//! kink where the right-hand side is continuous, so the sensitivities pass it without a jump
//! (the saltation matrix is the identity for a transversal switch); each branch is
//! integrated with its own Jacobian (segments restart at the switch, as in
//! [`crate::solve::backward`]).
//!
//! # Method
//!
//! Newton's method with a backtracking (Armijo) line search on the scaled residual, steps
//! limited in size and kept on the usable part; the initial guess comes from the vectogram
//! quartic (Eq. 6-95): its time-to-go for T and its final line of sight (Eqs 6-96..6-98)
//! for S3, S4, with the terminal velocity directions of the vectogram solution. When Newton
//! fails from every guess, continuation in the target: the given start is reached along the
//! straight line from the start of the guess's own path (where the guess is exact), by
//! Newton at each step. Every solve is bounded in iterations and in wall-clock time and
//! ends in an [`Extremal`] or a classified [`SolveError`].
//!
//! When nothing converges, the Newton homotopy f(x) = lambda f(g) from each guess g is
//! followed by pseudo-arclength continuation, which passes the turning points (folds) where
//! the natural continuation stops.
//!
//! # Several extremals, folds and the saddle point
//!
//! Long extremals (here from about 7 s) pass folds of the field of extremals: the
//! determinant of d(start)/d(S, t) changes sign along them, and several extremals run
//! through one start. [`Shooter::solve_all`] lists them: besides the stages of the cold
//! solve it switches branches at the folds, from every extremal found, by pseudo-arclength
//! continuation along rays of the target (`Shooter::branches`; this is how it finds Run
//! 3's 10 s thesis extremal from the fold-free one through the same start). Each extremal
//! carries its fold count ([`Shooter::count_folds`]), the players' conjugate points as
//! replies to open-loop play ([`jacobi`]), and [`saddle_index`] picks the saddle point by
//! [`SADDLE_RULE`].
//!
//! A backward path that enters the capture sphere before t_f, or leaves the domain limits,
//! is no solution: such trial points are rejected by the line search.

pub mod ad;
pub mod dual;
pub mod jacobi;

use std::time::{Duration, Instant};

use serde::Serialize;

use crate::error::Error;
use crate::game::TerminalParams;
use crate::geom::unit;
use crate::model::{Lift, Model, Standard};
use crate::ode::{self, OdeError, OdeState, OdeSystem, StopReason};
use crate::quartic::time_to_go;
use crate::solve::backward::{self, Augmented, BackwardOptions, BackwardProblem, Record, Stop};
use crate::solve::engage::{self, EngageOptions, EngageProblem};
use crate::solve::limits::Limits;
use crate::strategy::open_loop::OpenLoop;
use crate::Player;
use dual::Dual;

/// Number of unknowns and of equations: S1..S7 and T.
pub const NX: usize = 8;
/// Scale of the speed components of the residual, ft/s.
pub const SPEED_SCALE: f64 = 1000.0;

/// The variational state: for each player p, row 8p is (x, lambda) and rows 8p + 1 + k their
/// derivatives with respect to S_{k+1}.
type Var = [[f64; 12]; 16];

/// How to solve.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ShootOptions {
    /// Integrator settings of every backward path (default rtol 1e-10, atol 1e-10).
    pub ode: ode::Options,
    /// Domain limits of the paths.
    pub limits: Limits,
    /// Newton stops when the scaled residual is at most this.
    pub tol: f64,
    /// A solution is accepted (and reported converged) at this residual when Newton can no
    /// longer improve it.
    pub accept: f64,
    /// Bound on the Newton iterations of one solve (all guesses and continuation steps).
    pub max_iterations: usize,
    /// Bound on the wall-clock time of one solve (only truncates; the numerics are otherwise
    /// deterministic).
    pub max_time: Duration,
    /// Verify each solution before returning it ([`Verification`]).
    pub verify: bool,
    /// Count folds (sign changes of the shooting Jacobian's determinant along the path).
    pub folds: bool,
}

impl Default for ShootOptions {
    fn default() -> Self {
        ShootOptions {
            ode: ode::Options {
                rtol: 1e-10,
                atol: 1e-10,
                ..ode::Options::default()
            },
            limits: Limits::default(),
            tol: 1e-10,
            accept: 1e-8,
            max_iterations: 120,
            max_time: Duration::from_secs(5),
            verify: true,
            folds: true,
        }
    }
}

/// How a solution was checked (the acceptance rule: forward flight with the
/// open-loop controls reaches the sphere at T; H = 0, H_P and H_E constant, Appendix A).
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Verification {
    /// When the forward replay of both open-loop controls from the start captured.
    pub capture_time: Option<f64>,
    /// |capture_time - T|, s (infinite without capture).
    pub capture_time_error: f64,
    /// max |H| along the path (Eq. 4-57).
    pub hamiltonian_max_abs: f64,
    /// max relative drift of H_P and of H_E.
    pub hamiltonian_drift: f64,
    /// Largest difference (scaled) between the start of the independent backward solve
    /// ([`crate::solve::backward`]) and the shooting path's start.
    pub start_mismatch: f64,
    /// All of: captured within [`Verification::CAPTURE_TOL`] s of T, |H| and the drifts at
    /// most [`Verification::INVARIANT_TOL`], start mismatch at most 1e-6.
    pub passed: bool,
}

impl Verification {
    /// Tolerance on the capture time of the forward replay, s.
    pub const CAPTURE_TOL: f64 = 1e-3;
    /// Tolerance on |H| and the drifts of H_P, H_E.
    pub const INVARIANT_TOL: f64 = 1e-6;
}

/// How the solution was reached.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum Method {
    /// Newton from the warm start (the previous solution).
    Warm,
    /// Chord steps with the previous solution's Jacobian (guidance update).
    Chord,
    /// Newton from a vectogram guess.
    Newton,
    /// Continuation in the target from a guess.
    Continuation,
    /// Branch switching at a fold from another extremal ([`Shooter::solve_all`]).
    Branch,
    /// The Newton homotopy from a guess, followed by pseudo-arclength continuation.
    Homotopy,
}

/// An open-loop minimax trajectory through the given start state.
#[derive(Debug, Clone, PartialEq)]
pub struct Extremal {
    /// S1..S7 (S4 and S7 in (-pi, pi]).
    pub terminal: TerminalParams,
    /// T, s.
    pub duration: f64,
    /// The scaled residual (inf-norm) at the solution.
    pub residual: f64,
    /// Newton (and chord) iterations spent, continuation steps included.
    pub iterations: usize,
    /// How it was reached.
    pub method: Method,
    /// `[x_P, lambda_P, x_E, lambda_E]` at the start of the backward path, in the terminal
    /// frame of S (pursuer's terminal position at the origin, terminal heading 0).
    pub start: Augmented<6>,
    /// Both players' optimal controls at the start (frame-independent).
    pub controls: [Lift; 2],
    /// d(residual)/d(S1..S7, T) at the solution.
    pub jacobian: [[f64; NX]; NX],
    /// Sign changes of det d(residual)/d(S, t) along the path, t from 0 to T: a fold of the
    /// field of extremals (a conjugate point) passed; `None` if not counted.
    pub folds: Option<usize>,
    /// Each player's conjugate points along the path as a reply to the opponent's
    /// open-loop play ([`jacobi`]); counted with the folds.
    pub conjugate: Option<jacobi::Conjugate>,
    /// The check of the solution, if made.
    pub verification: Option<Verification>,
}

impl Extremal {
    /// `[S1..S7, T]`.
    pub fn unknowns(&self) -> [f64; NX] {
        let s = self.terminal.to_array();
        [s[0], s[1], s[2], s[3], s[4], s[5], s[6], self.duration]
    }
}

/// Why no solution was returned.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum SolveError {
    /// The given state is not a valid start (non-finite, outside the domain limits).
    #[error(transparent)]
    Invalid(#[from] Error),
    /// The evader starts inside (or on) the capture sphere: the game is over at t = 0.
    #[error("start inside the capture sphere: range {range} ft <= R = {radius} ft")]
    StartInsideSphere {
        /// The initial range, ft.
        range: f64,
        /// R, ft.
        radius: f64,
    },
    /// No extremal was found and the vectogram quartic (6-95), with each aircraft's
    /// F = k_D V^2 C_Lmax, has no valid time-to-go: the evader can keep out of reach.
    #[error("no capture possible: {detail}")]
    NoCapture {
        /// What the quartic said.
        detail: String,
    },
    /// The iterates ran into a terminal state whose controls are 0/0 even in the limit
    /// (Eqs 4-98..4-101), a singular arc of the game (e.g. an exact tail chase).
    #[error("singular arc: the controls are undefined at t_f (exact tail chase or similar)")]
    SingularArc,
    /// The shooting Jacobian turned singular (a fold of the field of extremals).
    #[error("singular shooting Jacobian after {iterations} iterations (a fold of the extremal field; residual {residual:.3e})")]
    SingularJacobian {
        /// Iterations spent.
        iterations: usize,
        /// Best scaled residual.
        residual: f64,
    },
    /// Newton and continuation failed within the iteration bound.
    #[error("no convergence after {iterations} iterations (best residual {residual:.3e})")]
    NoConvergence {
        /// Iterations spent.
        iterations: usize,
        /// Best scaled residual.
        residual: f64,
    },
    /// The wall-clock bound ran out.
    #[error("time limit reached after {iterations} iterations (best residual {residual:.3e})")]
    TimeLimit {
        /// Iterations spent.
        iterations: usize,
        /// Best scaled residual.
        residual: f64,
    },
    /// A solution was found but failed its verification.
    #[error("verification failed: {detail}")]
    VerificationFailed {
        /// Which check.
        detail: String,
    },
}

impl SolveError {
    /// A short snake_case name of the reason.
    pub fn reason(&self) -> &'static str {
        match self {
            SolveError::Invalid(_) => "invalid_input",
            SolveError::StartInsideSphere { .. } => "start_inside_sphere",
            SolveError::NoCapture { .. } => "no_capture",
            SolveError::SingularArc => "singular_arc",
            SolveError::SingularJacobian { .. } => "singular_jacobian",
            SolveError::NoConvergence { .. } => "no_convergence",
            SolveError::TimeLimit { .. } => "time_limit",
            SolveError::VerificationFailed { .. } => "verification_failed",
        }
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
pub fn wrap(a: f64) -> f64 {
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

/// Why a trial point has no residual.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum Infeasible {
    /// Not a regular terminal state (speed, angles, not closing).
    Terminal,
    /// Controls 0/0 at t_f.
    Singular,
    /// The path entered the capture sphere before t_f, or left the domain.
    Path,
    /// Integrator failure or non-finite values.
    Integrator,
}

/// The residual map at one point.
#[derive(Debug, Clone, Copy)]
struct Eval {
    /// Invariants of the path's start.
    q: [f64; NX],
    /// dq / d(S, T) (unscaled), if asked for.
    dq: Option<[[f64; NX]; NX]>,
    /// The path's start.
    start: Augmented<6>,
}

/// The shooting solver of the standard model.
#[derive(Debug, Clone)]
pub struct Shooter {
    model: Standard,
    capture_radius: f64,
    options: ShootOptions,
}

/// State layouts that carry both players' (x, lambda).
trait Layout: OdeState {
    fn xl(&self, i: usize) -> ([f64; 6], [f64; 6]);
}

/// `[x_P, lambda_P, x_E, lambda_E]` of a path state (its values, not its derivatives).
fn augmented<S: Layout>(y: &S) -> Augmented<6> {
    let (p, e) = (y.xl(0), y.xl(1));
    [p.0, p.1, e.0, e.1]
}

/// The forward-time rates of both players' states and costates at `y` with the lift
/// branches held (the backward system's right-hand side).
fn rates(m: &Standard, branch: [Option<bool>; 2], y: &Augmented<6>) -> Augmented<6> {
    let mut dy: Augmented<6> = [[0.0; 6]; 4];
    Sys { m, branch }.rhs(0.0, y, &mut dy);
    dy
}

/// The values of a terminal state over dual numbers ([`Shooter::terminal_dual`]).
fn terminal_values(term: &[[Dual<7>; 12]; 2]) -> Augmented<6> {
    core::array::from_fn(|r| core::array::from_fn(|j| term[r / 2][6 * (r % 2) + j].re))
}

impl Layout for Augmented<6> {
    #[inline]
    fn xl(&self, i: usize) -> ([f64; 6], [f64; 6]) {
        (self[2 * i], self[2 * i + 1])
    }
}

impl Layout for Var {
    #[inline]
    fn xl(&self, i: usize) -> ([f64; 6], [f64; 6]) {
        let r = &self[8 * i];
        let mut x = [0.0; 6];
        let mut l = [0.0; 6];
        x.copy_from_slice(&r[..6]);
        l.copy_from_slice(&r[6..]);
        (x, l)
    }
}

/// The backward system with the branches held, f64 or variational.
struct Sys<'a> {
    m: &'a Standard,
    branch: [Option<bool>; 2],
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

/// A flight as (t, `[x_P, x_E]`) at every update, from the start to capture.
type FlightPath = Vec<(f64, [[f64; 6]; 2])>;

/// What a path integration reports at each accepted step: t, the state, the branches.
type StepHook<'a, S> = dyn FnMut(f64, &S, &[Option<bool>; 2]) + 'a;

/// The largest number of lift-saturation switches on one path.
const MAX_SWITCHES: usize = 500;

/// Scales of the unknowns (S1..S7, T) in the arclength of the branch rays: speeds in
/// 1000 ft/s, angles in rad, T in 10 s.
const ARC_SCALE: [f64; NX] = [1000.0, 1.0, 1.0, 1.0, 1000.0, 1.0, 1.0, 10.0];
/// Number of ray directions (each both ways): the left singular vectors of the smallest
/// singular values of the Jacobian.
const RAY_DIRECTIONS: usize = 4;
/// First arclength step of a branch ray.
const RAY_STEP: f64 = 0.05;
/// Largest arclength step of a branch ray.
const RAY_MAX_STEP: f64 = 0.25;
/// A ray stops when its step falls below this.
const RAY_MIN_STEP: f64 = 1e-4;
/// Largest arclength of a branch ray.
const RAY_MAX_ARC: f64 = 2.0;
/// Largest number of steps of a branch ray.
const RAY_MAX_STEPS: usize = 40;
/// Corrector iterations per step of a branch ray.
const RAY_CORRECTOR_ITERATIONS: usize = 6;
/// Iteration allowance (corrector and Newton iterations) of the branch switching of
/// [`Shooter::solve_all`], over all its rays.
const BRANCH_ITERATIONS: usize = 1500;
/// Largest arclength of the Newton homotopy from one guess.
const HOMOTOPY_MAX_ARC: f64 = 6.0;
/// Residual at which a corrector step is accepted (the crossing is then polished to the
/// solver's tolerance by Newton at the target).
const RAY_TOL: f64 = 1e-9;

impl Shooter {
    /// A solver for `model` and capture radius R.
    pub fn new(model: Standard, capture_radius: f64, options: ShootOptions) -> Result<Self, Error> {
        crate::error::positive("capture_radius", capture_radius)?;
        options.ode.validate()?;
        options.limits.validate()?;
        Ok(Shooter {
            model,
            capture_radius,
            options,
        })
    }

    /// The model.
    pub fn model(&self) -> &Standard {
        &self.model
    }

    /// The options.
    pub fn options(&self) -> &ShootOptions {
        &self.options
    }

    /// Mutable options.
    pub fn options_mut(&mut self) -> &mut ShootOptions {
        &mut self.options
    }

    /// The target of the standard-model states `[x_P, x_E]`, checked: finite, inside the
    /// domain limits, outside the capture sphere.
    pub fn target(&self, states: &[[f64; 6]; 2]) -> Result<Target, SolveError> {
        for who in Player::BOTH {
            let x = &states[who.index()];
            let f = self.model.flight(who, x);
            self.model.state(who, &f, who.name())?;
            let lim = &self.options.limits;
            if !(f.speed > lim.min_speed && f.speed < lim.max_speed) {
                return Err(Error::field(
                    format!("{}.speed", who.name()),
                    format!(
                        "must be inside the domain limits ({}, {}) ft/s, got {}",
                        lim.min_speed, lim.max_speed, f.speed
                    ),
                )
                .into());
            }
        }
        let t = Target::new(&states[0], &states[1]);
        let range = t.range();
        if range <= self.capture_radius {
            return Err(SolveError::StartInsideSphere {
                range,
                radius: self.capture_radius,
            });
        }
        Ok(t)
    }

    /// The terminal augmented state of `s` over dual numbers in S1..S7 (Eqs 4-82..4-93,
    /// transversality 4-57..4-69), or why it is not admissible.
    fn terminal_dual(&self, s: &[f64; 7]) -> Result<[[Dual<7>; 12]; 2], Infeasible> {
        let tp = TerminalParams::new(*s);
        if tp.validate().is_err() || s[2].abs() >= core::f64::consts::FRAC_PI_2 {
            return Err(Infeasible::Terminal);
        }
        if !(s[0] > self.options.limits.min_speed
            && s[0] < self.options.limits.max_speed
            && s[4] > self.options.limits.min_speed
            && s[4] < self.options.limits.max_speed
            && s[1].abs() < self.options.limits.max_abs_gamma
            && s[5].abs() < self.options.limits.max_abs_gamma)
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
    fn eval(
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
    fn invariants_jacobian(
        &self,
        y: &Var,
        branch: &[Option<bool>; 2],
    ) -> ([f64; NX], [[f64; NX]; NX]) {
        let rate = rates(&self.model, *branch, &augmented(y));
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

    /// Integrates a backward path of `duration` from `y0` segment by segment (restarting at
    /// each lift-saturation switch), rejecting paths that enter the capture sphere or leave
    /// the domain. Returns the start and the branches there.
    fn run<S: Layout>(
        &self,
        y0: S,
        duration: f64,
        on_step: &mut StepHook<'_, S>,
    ) -> Result<(S, [Option<bool>; 2]), Infeasible>
    where
        for<'a> Sys<'a>: OdeSystem<S>,
    {
        let m = &self.model;
        let lim = self.options.limits;
        let r2 = self.capture_radius * self.capture_radius;
        let capture = |y: &S| {
            let (p, _) = y.xl(0);
            let (e, _) = y.xl(1);
            let d = [e[0] - p[0], e[1] - p[1], e[2] - p[2]];
            (d[0] * d[0] + d[1] * d[1] + d[2] * d[2]) / r2 - 1.0
        };
        let offset = capture(&y0);
        // Branches at t_f from the first-order behaviour of the switch functions.
        let mut branch = [None, None];
        for who in Player::BOTH {
            let (x, lam) = y0.xl(who.index());
            let u = m.optimal_control_limit(who, &x, &lam).unwrap_or_default();
            let rate = m.costate_rate(who, &x, &lam, &u);
            let mut eff = lam;
            for k in 3..6 {
                eff[k] = -rate[k];
            }
            branch[who.index()] = m.control_switch(who, &x, &eff).map(|g| g > 0.0);
        }
        let mut sys = Sys { m, branch };
        let (mut t0, mut y_seg, mut ode_opts) = (0.0, y0, self.options.ode);
        let mut switches = 0usize;
        loop {
            let mut sw_p = |_t: f64, y: &S| switch_value(m, Player::Pursuer, y);
            let mut sw_e = |_t: f64, y: &S| switch_value(m, Player::Evader, y);
            let mut cap = |_t: f64, y: &S| capture(y) - offset;
            let mut dom = |_t: f64, y: &S| {
                let mut g = f64::INFINITY;
                for i in 0..2 {
                    let (x, _) = y.xl(i);
                    g = g
                        .min((lim.max_speed - x[3]) / lim.max_speed)
                        .min((x[3] - lim.min_speed) / lim.max_speed)
                        .min(lim.max_abs_gamma - x[4].abs());
                }
                g
            };
            let mut events: [&mut dyn ode::EventFn<S>; 4] =
                [&mut sw_p, &mut sw_e, &mut cap, &mut dom];
            let branch_now = sys.branch;
            let mut last_h = 0.0;
            let r = ode::integrate(
                &mut sys,
                t0,
                y_seg,
                -duration,
                &ode_opts,
                &mut events,
                &mut |s| {
                    last_h = (s.t() - s.t_prev()).abs();
                    on_step(s.t(), s.y(), &branch_now);
                },
            );
            match r {
                Ok(out) => match out.stop {
                    StopReason::Reached => return Ok((out.y, sys.branch)),
                    StopReason::Event { index } if index < 2 => {
                        switches += 1;
                        if switches > MAX_SWITCHES {
                            return Err(Infeasible::Integrator);
                        }
                        (t0, y_seg) = (out.t, out.y);
                        for who in Player::BOTH {
                            let i = who.index();
                            let (x, lam) = y_seg.xl(i);
                            let g = m.control_switch(who, &x, &lam);
                            sys.branch[i] = match g {
                                Some(g) if g > 0.0 => Some(true),
                                Some(g) if g < 0.0 => Some(false),
                                Some(_) if i == index => sys.branch[i].map(|b| !b),
                                _ => sys.branch[i],
                            };
                        }
                        if last_h > 0.0 {
                            ode_opts.h_init = Some(last_h);
                        }
                    }
                    StopReason::Event { .. } => return Err(Infeasible::Path),
                },
                Err(OdeError::NonFinite { .. }) | Err(_) => return Err(Infeasible::Integrator),
            }
        }
    }

    /// Solves from the standard-model states `[x_P, x_E]` (cold: vectogram guesses, then
    /// continuation).
    pub fn solve(&self, states: &[[f64; 6]; 2]) -> Result<Extremal, SolveError> {
        let target = self.target(states)?;
        let mut budget = Budget::new(&self.options);
        self.solve_cold(&target, &mut budget)
    }

    /// Solves from the states, starting Newton at `guess` = (S1..S7, T) first (a warm
    /// start, e.g. the previous solution with T shortened by the time elapsed); falls back
    /// to the cold solve.
    pub fn solve_from(
        &self,
        states: &[[f64; 6]; 2],
        guess: &[f64; NX],
    ) -> Result<Extremal, SolveError> {
        let target = self.target(states)?;
        let mut budget = Budget::new(&self.options);
        match self.newton(
            &target,
            guess,
            self.options.tol,
            12,
            &mut budget,
            Method::Warm,
        ) {
            Ok(e) => self.finish(&target, e),
            Err(_) => self.solve_cold(&target, &mut budget),
        }
    }

    /// One guidance update: chord steps with a previous Jacobian `jacobian` from `guess`,
    /// at most `max_steps` of them, accepting when the residual is at most `accept`; falls
    /// back to [`Shooter::solve_from`] when they do not converge (with `cold` false: to
    /// Newton from `guess` only). No verification.
    pub fn update(
        &self,
        states: &[[f64; 6]; 2],
        guess: &[f64; NX],
        jacobian: &[[f64; NX]; NX],
        max_steps: usize,
        cold: bool,
    ) -> Result<Extremal, SolveError> {
        let target = self.target(states)?;
        if let Some(lu) = Lu::new(jacobian) {
            let mut x = *guess;
            for it in 1..=max_steps {
                let Ok(ev) = self.eval(&x, false, None) else {
                    break;
                };
                let f = self.residual(&ev.q, &target);
                let n = inf_norm(&f);
                if n <= self.options.accept {
                    let mut x = x;
                    normalise(&mut x);
                    return Ok(Extremal {
                        terminal: TerminalParams::new(core::array::from_fn(|k| x[k])),
                        duration: x[7],
                        residual: n,
                        iterations: it - 1,
                        method: Method::Chord,
                        controls: self.start_controls(&ev.start),
                        start: ev.start,
                        jacobian: *jacobian,
                        folds: None,
                        conjugate: None,
                        verification: None,
                    });
                }
                let d = lu.solve(&f.map(|v| -v));
                for k in 0..NX {
                    x[k] += d[k];
                }
            }
        }
        let mut quick = self.clone();
        quick.options.verify = false;
        quick.options.folds = false;
        if cold {
            quick.solve_from(states, guess)
        } else {
            let mut budget = Budget::new(&self.options);
            quick
                .newton(
                    &target,
                    guess,
                    self.options.tol,
                    12,
                    &mut budget,
                    Method::Warm,
                )
                .map_err(|f| SolveError::NoConvergence {
                    iterations: budget.iterations,
                    residual: f.residual,
                })
        }
    }

    /// The scaled residual at `x` = (S1..S7, T) and, with `jacobian`, its exact Jacobian
    /// (variational equations); `Err` names why `x` has no residual (not a regular
    /// terminal state, singular controls at t_f, a path that enters the capture sphere or
    /// leaves the domain, integrator failure).
    #[allow(clippy::type_complexity)]
    pub fn evaluate(
        &self,
        target: &Target,
        x: &[f64; NX],
        jacobian: bool,
    ) -> Result<([f64; NX], Option<[[f64; NX]; NX]>), &'static str> {
        let ev = self.eval(x, jacobian, None).map_err(|k| match k {
            Infeasible::Terminal => "terminal",
            Infeasible::Singular => "singular",
            Infeasible::Path => "path",
            Infeasible::Integrator => "integrator",
        })?;
        Ok((
            self.residual(&ev.q, target),
            ev.dq.map(|d| self.scaled_jacobian(&d)),
        ))
    }

    fn start_controls(&self, y: &Augmented<6>) -> [Lift; 2] {
        Player::BOTH.map(|who| {
            let i = who.index();
            self.model
                .optimal_control_limit(who, &y[2 * i], &y[2 * i + 1])
                .unwrap_or_default()
        })
    }

    /// The scaled residual of invariants `q` against the target.
    fn residual(&self, q: &[f64; NX], target: &Target) -> [f64; NX] {
        let mut f = [0.0; NX];
        for k in 0..NX {
            f[k] = (q[k] - target.q[k]) / self.scale(k);
        }
        f[7] = wrap(q[7] - target.q[7]);
        f
    }

    fn scale(&self, k: usize) -> f64 {
        match k {
            0..=2 => self.capture_radius,
            3 | 5 => SPEED_SCALE,
            _ => 1.0,
        }
    }

    fn scaled_jacobian(&self, dq: &[[f64; NX]; NX]) -> [[f64; NX]; NX] {
        let mut j = *dq;
        for (k, row) in j.iter_mut().enumerate() {
            let s = self.scale(k);
            for v in row.iter_mut() {
                *v /= s;
            }
        }
        j
    }

    /// The terminal parameters and duration of a capture state `[x_P, x_E]` reached after
    /// `t` seconds.
    fn unknowns_of_capture(&self, y: &[[f64; 6]; 2], t: f64) -> Option<[f64; NX]> {
        let [xp, xe] = *y;
        let d = [xe[0] - xp[0], xe[1] - xp[1], xe[2] - xp[2]];
        let l = unit(&d)?;
        let lr = crate::geom::rotate_z(&l, -xp[5]);
        Some([
            xp[3],
            xp[4],
            lr[2].asin(),
            lr[1].atan2(lr[0]),
            xe[3],
            xe[4],
            wrap(xe[5] - xp[5]),
            t,
        ])
    }

    /// The initial guesses, best first (module docs), and the vectogram time-to-go. First
    /// the capture state reached when both players fly the Ch. VII pseudo-optimal law (the
    /// vectogram law with F = k_D V^2 C_Lmax, Eqs 7-1..7-9) from the start; then the
    /// vectogram solution itself: T from the time-to-go of Eq. 6-95, the final line of sight
    /// (r + v tau) / |r + v tau| (Eqs 6-96..6-98) for S3, S4, and the velocity directions
    /// either as at the start or turned by F tau along the line of sight.
    pub fn guesses(&self, target: &Target) -> (Vec<[f64; NX]>, Option<f64>) {
        let (g, ttg, _) = self.guesses_and_path(target);
        (g, ttg)
    }

    /// [`Shooter::guesses`], and the flights that captured as (index of their guess, (t,
    /// states) at every update).
    #[allow(clippy::type_complexity)]
    fn guesses_and_path(
        &self,
        target: &Target,
    ) -> (Vec<[f64; NX]>, Option<f64>, Vec<(usize, FlightPath)>) {
        let m = &self.model;
        let [xp, xe] = target.states;
        let kp = m.kinematics(Player::Pursuer, &xp);
        let ke = m.kinematics(Player::Evader, &xe);
        let r = crate::geom::sub(&ke.pos, &kp.pos);
        let v = crate::geom::sub(&ke.vel, &kp.vel);
        let fp = m.max_force(Player::Pursuer, &xp);
        let fe = m.max_force(Player::Evader, &xe);
        let ttg = time_to_go(r, v, self.capture_radius, fp - fe).value;
        let mut out = Vec::new();
        let horizon = ttg.map_or(30.0, |t| (3.0 * t).clamp(5.0, 30.0));
        let mut paths = Vec::new();
        let eopts = EngageOptions {
            dt: 0.02,
            max_time: horizon,
            limits: self.options.limits,
            ode: ode::Options {
                rtol: 1e-8,
                atol: 1e-8,
                ..ode::Options::default()
            },
        };
        if let Ok(ep) =
            EngageProblem::from_states(m.clone(), target.states, self.capture_radius, eopts)
        {
            use crate::strategy::pseudo::{Pseudo, Variant};
            use crate::strategy::pure_pursuit::PurePursuit;
            use crate::strategy::Strategy;
            // Pseudo vs pseudo first; then with either side on pure pursuit (full lift at
            // or away from the line of sight), for starts from which the pseudo evader
            // escapes the pseudo pursuer.
            for pair in 0..3 {
                let (mut pp, mut pe) = (Pseudo::new(Variant::Pseudo), Pseudo::new(Variant::Pseudo));
                let (mut qp, mut qe) = (PurePursuit, PurePursuit);
                let p: &mut dyn Strategy<Standard, 6> = if pair == 1 { &mut qp } else { &mut pp };
                let e: &mut dyn Strategy<Standard, 6> = if pair == 2 { &mut qe } else { &mut pe };
                let run = engage::simulate(&ep, p, e);
                let Some(t) = run.capture_time else { continue };
                if let Some(x) = self.unknowns_of_capture(&run.final_state, t) {
                    let mut path: Vec<(f64, [[f64; 6]; 2])> =
                        run.updates.iter().map(|u| (u.t, u.state)).collect();
                    path.retain(|(tu, _)| *tu < t);
                    path.push((t, run.final_state));
                    paths.push((out.len(), path));
                    out.push(x);
                }
                if pair == 0 {
                    break;
                }
            }
        }
        let mut taus = Vec::new();
        if let Some(tau) = ttg {
            taus.extend([tau, 1.5 * tau]);
        } else {
            let closing = -crate::geom::dot(&r, &v) / target.range();
            if closing > 1.0 {
                taus.push(((target.range() - self.capture_radius) / closing).clamp(0.5, 30.0));
            }
            if out.is_empty() {
                taus.extend([5.0, 10.0]);
            }
        }
        for &tau in &taus {
            for turn in [0.0, 0.25, 1.0] {
                let add = |a: &[f64; 3], b: &[f64; 3], s: f64| {
                    [a[0] + s * b[0], a[1] + s * b[1], a[2] + s * b[2]]
                };
                let Some(l) = unit(&add(&r, &v, tau)) else {
                    continue;
                };
                let vp = add(&kp.vel, &l, turn * fp * tau);
                let ve = add(&ke.vel, &l, turn * fe * tau);
                let (Some(dp), Some(de)) = (unit(&vp), unit(&ve)) else {
                    continue;
                };
                let chi_p = dp[1].atan2(dp[0]);
                let lr = crate::geom::rotate_z(&l, -chi_p);
                out.push([
                    xp[3],
                    dp[2].asin(),
                    lr[2].asin(),
                    lr[1].atan2(lr[0]),
                    xe[3],
                    de[2].asin(),
                    wrap(de[1].atan2(de[0]) - chi_p),
                    tau,
                ]);
            }
        }
        (out, ttg, paths)
    }

    fn solve_cold(&self, target: &Target, budget: &mut Budget) -> Result<Extremal, SolveError> {
        let found = self.search(target, budget, false)?;
        let k = saddle_index(&found).unwrap_or(0);
        Ok(found[k].clone())
    }

    /// Every distinct extremal that the stages of the cold solve find from `states`
    /// (Newton from each guess, continuation along the pseudo-optimal flight, continuation
    /// in the target), each verified and with its folds counted, in the order found; pick
    /// the saddle point with [`saddle_index`].
    pub fn solve_all(&self, states: &[[f64; 6]; 2]) -> Result<Vec<Extremal>, SolveError> {
        let target = self.target(states)?;
        let mut budget = Budget::new(&self.options);
        budget.max_iterations *= 2;
        budget.max_time *= 2;
        self.search(&target, &mut budget, true)
    }

    /// The stages of the cold solve. Without `all`, stops at the first verified extremal
    /// without a fold.
    fn search(
        &self,
        target: &Target,
        budget: &mut Budget,
        all: bool,
    ) -> Result<Vec<Extremal>, SolveError> {
        let (guesses, ttg, paths) = self.guesses_and_path(target);
        let mut last: Option<Failure> = None;
        let mut last_verify: Option<SolveError> = None;
        let mut found: Vec<Extremal> = Vec::new();
        // The stages, in order: for each flight that captured, Newton from its capture
        // state and continuation along it; Newton from the vectogram guesses; continuation
        // in the target from each feasible guess and from the 1 s paths of all guesses
        // (always near the sphere, so feasible whenever the terminal state is).
        enum Stage {
            Newton(usize),
            Along(usize),
            Feasible(usize),
            Short(usize),
        }
        let mut stages = Vec::new();
        for (k, (g, _)) in paths.iter().enumerate() {
            stages.extend([Stage::Newton(*g), Stage::Along(k)]);
        }
        stages.extend((paths.len()..guesses.len()).map(Stage::Newton));
        stages.extend((0..guesses.len()).map(Stage::Feasible));
        stages.extend((0..guesses.len()).map(Stage::Short));
        let mut feasible = Vec::new();
        for stage in &stages {
            if budget.exhausted() {
                break;
            }
            let r = match *stage {
                Stage::Along(k) => {
                    let (g, p) = &paths[k];
                    self.continuation_along(p, &guesses[*g], budget)
                }
                Stage::Newton(k) => {
                    let g = &guesses[k];
                    let r = self.newton(target, g, self.options.tol, 20, budget, Method::Newton);
                    if let Err(f) = &r {
                        if f.feasible_start {
                            feasible.push(*g);
                        }
                    }
                    r
                }
                Stage::Feasible(k) => match feasible.get(k) {
                    Some(g) => {
                        let g = *g;
                        self.continuation(target, &g, budget)
                    }
                    None => continue,
                },
                Stage::Short(k) => {
                    let mut short = guesses[k];
                    short[7] = short[7].min(1.0);
                    self.continuation(target, &short, budget)
                }
            };
            match r {
                Ok(e) => {
                    if found.iter().any(|f| same_extremal(f, &e)) {
                        continue;
                    }
                    match self.finish(target, e) {
                        Ok(e) => {
                            let regular = e.folds.map_or(true, |f| f == 0);
                            found.push(e);
                            if regular && !all {
                                break;
                            }
                        }
                        Err(v) => last_verify = Some(v),
                    }
                }
                Err(f) => last = Some(f),
            }
        }
        if found.is_empty() {
            // The Newton homotopy f(x) = lambda f(g) from each guess g (lambda from 1 to 0),
            // followed by pseudo-arclength continuation, so that it passes the folds where
            // the natural-parameter continuation in the target stops.
            let mut arcs = budget.allowance(BRANCH_ITERATIONS);
            let mut starts: Vec<[f64; NX]> = guesses.clone();
            starts.extend(guesses.iter().map(|g| {
                let mut g = *g;
                g[7] = g[7].min(1.0);
                g
            }));
            for g in &starts {
                if arcs.exhausted() {
                    break;
                }
                let Ok(ev) = self.eval(g, false, None) else {
                    continue;
                };
                let f0 = self.residual(&ev.q, target);
                let Some(x) = self.trace_ray(target, (g, 1.0), &f0, HOMOTOPY_MAX_ARC, &mut arcs)
                else {
                    continue;
                };
                let Ok(e) = self.newton(
                    target,
                    &x,
                    self.options.tol,
                    20,
                    &mut arcs,
                    Method::Homotopy,
                ) else {
                    continue;
                };
                match self.finish(target, e) {
                    Ok(e) => {
                        let regular = e.folds.map_or(true, |f| f == 0);
                        found.push(e);
                        if regular || !all {
                            break;
                        }
                    }
                    Err(v) => last_verify = Some(v),
                }
            }
        }
        if all {
            // Branch switching: from every extremal found (new ones included), follow the
            // rays of the target that lead to the nearest folds ([`Shooter::branches`]),
            // with an iteration allowance of their own.
            let mut rays = budget.allowance(BRANCH_ITERATIONS);
            let mut k = 0;
            while k < found.len() && !rays.exhausted() {
                let from = found[k].clone();
                for e in self.branches(target, &from, &mut rays) {
                    if found.iter().any(|f| same_extremal(f, &e)) {
                        continue;
                    }
                    match self.finish(target, e) {
                        Ok(e) => found.push(e),
                        Err(v) => last_verify = Some(v),
                    }
                }
                k += 1;
            }
        }
        if !found.is_empty() {
            return Ok(found);
        }
        let best = last.map(|f| f.residual).unwrap_or(f64::INFINITY);
        let iterations = budget.iterations;
        if let Some(v) = last_verify {
            return Err(v);
        }
        if budget.out_of_time() {
            return Err(SolveError::TimeLimit {
                iterations,
                residual: best,
            });
        }
        if ttg.is_none() {
            return Err(SolveError::NoCapture {
                detail: "the vectogram quartic (Eq. 6-95) with F = k_D V^2 C_Lmax has no valid \
                         time-to-go, and no extremal was found (a heuristic classification: \
                         the evader is predicted to keep out of reach)"
                    .into(),
            });
        }
        match last.map(|f| f.kind) {
            Some(FailKind::Singular) => Err(SolveError::SingularJacobian {
                iterations,
                residual: best,
            }),
            Some(FailKind::SingularArc) => Err(SolveError::SingularArc),
            _ => Err(SolveError::NoConvergence {
                iterations,
                residual: best,
            }),
        }
    }

    /// Continuation along a flight `path` ((t, states) from the start to capture, with the
    /// unknowns `xc` of its capture state): the targets are the path's states from near
    /// capture back to the start, each solved by Newton from the previous solution with T
    /// lengthened by the step (a secant predictor), the step adapted.
    fn continuation_along(
        &self,
        path: &[(f64, [[f64; 6]; 2])],
        xc: &[f64; NX],
        budget: &mut Budget,
    ) -> Result<Extremal, Failure> {
        let n = path.len();
        if n < 2 {
            return Err(Failure::at_start(FailKind::Infeasible));
        }
        let tc = path[n - 1].0;
        // The first target: about 0.2 s before capture.
        let mut j = path.iter().rposition(|(t, _)| tc - t >= 0.2).unwrap_or(0);
        let mut x = *xc;
        x[7] = tc - path[j].0;
        let mut prev: Option<(f64, [f64; NX])> = None;
        let mut step = (n / 20).max(1);
        let mut iterations = 0;
        let mut last = Failure::at_start(FailKind::Stalled);
        loop {
            if budget.exhausted() {
                return Err(Failure::new(FailKind::Budget, last.residual));
            }
            let target = Target::new(&path[j].1[0], &path[j].1[1]);
            let tol = if j == 0 { self.options.tol } else { 1e-8 };
            match self.newton(&target, &x, tol, 10, budget, Method::Continuation) {
                Ok(e) => {
                    iterations += e.iterations;
                    if j == 0 {
                        let mut e = e;
                        e.iterations = iterations;
                        return Ok(e);
                    }
                    let xs = e.unknowns();
                    let tau = tc - path[j].0;
                    if e.iterations <= 3 {
                        step = (step * 2).min(n / 4 + 1);
                    }
                    let jn = j.saturating_sub(step);
                    let dtau = path[j].0 - path[jn].0;
                    // Secant predictor in tau.
                    x = xs;
                    if let Some((tp, xp)) = prev {
                        let h = tau - tp;
                        if h > 0.0 {
                            for k in 0..NX {
                                x[k] += (xs[k] - xp[k]) / h * dtau;
                            }
                        }
                    } else {
                        x[7] += dtau;
                    }
                    prev = Some((tau, xs));
                    j = jn;
                }
                Err(f) => {
                    last = f;
                    if step <= 1 {
                        return Err(last);
                    }
                    // Back to the last solution, half the step.
                    let (tp, xp) = match prev {
                        Some(p) => p,
                        None => return Err(last),
                    };
                    let jp = path
                        .iter()
                        .rposition(|(t, _)| tc - t >= tp - 1e-9)
                        .unwrap_or(0);
                    step /= 2;
                    j = jp.saturating_sub(step);
                    x = xp;
                    x[7] += path[jp].0 - path[j].0;
                }
            }
        }
    }

    /// Continuation in the target from guess `g`: the target moves in steps along the line
    /// from the invariants of g's own path start (where g is exact) to the given ones.
    fn continuation(
        &self,
        target: &Target,
        g: &[f64; NX],
        budget: &mut Budget,
    ) -> Result<Extremal, Failure> {
        let ev = self
            .eval(g, false, None)
            .map_err(|k| Failure::at_start(k.into()))?;
        let q0 = ev.q;
        let mut dq = [0.0; NX];
        for k in 0..NX {
            dq[k] = target.q[k] - q0[k];
        }
        dq[7] = wrap(dq[7]);
        let mut x = *g;
        let (mut lam, mut step) = (0.0f64, 0.25f64);
        let mut iterations = 0;
        let mut last = Failure::at_start(FailKind::Stalled);
        while lam < 1.0 {
            if budget.exhausted() || step < 1.0 / 1024.0 {
                return Err(last);
            }
            let next = (lam + step).min(1.0);
            let mut t = *target;
            for k in 0..NX {
                t.q[k] = q0[k] + next * dq[k];
            }
            let tol = if next >= 1.0 { self.options.tol } else { 1e-6 };
            match self.newton(&t, &x, tol, 12, budget, Method::Continuation) {
                Ok(e) => {
                    iterations += e.iterations;
                    x = e.unknowns();
                    lam = next;
                    if lam >= 1.0 {
                        let mut e = e;
                        e.iterations = iterations;
                        return Ok(e);
                    }
                    if e.iterations <= 3 {
                        step *= 1.5;
                    }
                }
                Err(f) => {
                    last = f;
                    step *= 0.5;
                }
            }
        }
        Err(last)
    }

    /// Branch switching from a known extremal `from` through the target: the other extremals
    /// through the same start that meet `from` at a fold of the field of extremals.
    ///
    /// Near a fold two extremals through nearby starts merge and vanish, so the target is
    /// moved along a ray, f(x) = lambda d (f the scaled residual), and the solution curve
    /// (x, lambda) is followed by pseudo-arclength continuation (Keller's method: Euler
    /// predictor along the tangent of [df/dx, -d], Newton corrector on the bordered system),
    /// which passes the turning point where the extremal meets its partner; where lambda
    /// returns to 0 the curve is on the partner, which Newton then polishes at the target
    /// itself. The rays are d = +-u for the left singular vectors u of the two smallest
    /// singular values of the (column-scaled) Jacobian at `from`: the directions in which the
    /// start moves fastest towards a fold. Each ray is bounded in steps and arclength.
    fn branches(&self, target: &Target, from: &Extremal, budget: &mut Budget) -> Vec<Extremal> {
        let mut js = from.jacobian;
        for row in &mut js {
            for (k, v) in row.iter_mut().enumerate() {
                *v *= ARC_SCALE[k];
            }
        }
        let Some(dirs) = smallest_left_singular::<RAY_DIRECTIONS>(&js) else {
            return Vec::new();
        };
        let x0 = from.unknowns();
        let mut out: Vec<Extremal> = Vec::new();
        for d in dirs {
            for sign in [1.0, -1.0] {
                if budget.exhausted() {
                    return out;
                }
                let d = d.map(|v| sign * v);
                let Some(guess) = self.trace_ray(target, (&x0, 0.0), &d, RAY_MAX_ARC, budget)
                else {
                    continue;
                };
                if let Ok(e) =
                    self.newton(target, &guess, self.options.tol, 20, budget, Method::Branch)
                {
                    if !same_extremal(&e, from) && !out.iter().any(|f| same_extremal(f, &e)) {
                        out.push(e);
                    }
                }
            }
        }
        out
    }

    /// Follows the curve f(x) = lambda d (f the scaled residual) by pseudo-arclength
    /// continuation from (x0, lam0), a point on it, with lambda first moving towards 0
    /// when lam0 is not 0 and first increasing when it is, until lambda changes sign;
    /// returns the point there (linear interpolation between the two steps), or `None` when
    /// the bounds (`max_arc`, [`RAY_MAX_STEPS`], the budget) end the curve first.
    fn trace_ray(
        &self,
        target: &Target,
        (x0, lam0): (&[f64; NX], f64),
        d: &[f64; NX],
        max_arc: f64,
        budget: &mut Budget,
    ) -> Option<[f64; NX]> {
        const N: usize = NX + 1;
        // y = (x / ARC_SCALE, lambda); G(y) = f(x) - lambda d and its Jacobian.
        let eval = |y: &[f64; N]| -> Option<([f64; NX], [[f64; N]; NX])> {
            let x: [f64; NX] = core::array::from_fn(|k| y[k] * ARC_SCALE[k]);
            let ev = self.eval(&x, true, None).ok()?;
            let mut g = self.residual(&ev.q, target);
            let j = self.scaled_jacobian(&ev.dq?);
            let mut jj = [[0.0; N]; NX];
            for i in 0..NX {
                g[i] -= y[NX] * d[i];
                for k in 0..NX {
                    jj[i][k] = j[i][k] * ARC_SCALE[k];
                }
                jj[i][NX] = -d[i];
            }
            Some((g, jj))
        };
        // The unit tangent: [jj; prev] t = e_N, oriented along prev.
        let tangent = |jj: &[[f64; N]; NX], prev: &[f64; N]| -> Option<[f64; N]> {
            let mut a = [[0.0; N]; N];
            a[..NX].copy_from_slice(jj);
            a[NX] = *prev;
            let mut b = [0.0; N];
            b[NX] = 1.0;
            let t = solve_dense(a, b)?;
            let n = t.iter().map(|v| v * v).sum::<f64>().sqrt();
            (n > 0.0 && n.is_finite()).then(|| t.map(|v| v / n))
        };
        let mut y: [f64; N] =
            core::array::from_fn(|k| if k < NX { x0[k] / ARC_SCALE[k] } else { lam0 });
        let (_, jj) = eval(&y)?;
        let mut seed = [0.0; N];
        seed[NX] = if lam0 > 0.0 { -1.0 } else { 1.0 };
        let mut t = tangent(&jj, &seed)?;
        let (mut h, mut arc) = (RAY_STEP, 0.0);
        let max_steps = if lam0 == 0.0 {
            RAY_MAX_STEPS
        } else {
            4 * RAY_MAX_STEPS
        };
        for _ in 0..max_steps {
            if arc >= max_arc || h < RAY_MIN_STEP || budget.exhausted() {
                return None;
            }
            let yp: [f64; N] = core::array::from_fn(|k| y[k] + h * t[k]);
            let mut yc = yp;
            let mut accepted = None;
            for it in 0..RAY_CORRECTOR_ITERATIONS {
                budget.iterations += 1;
                let Some((g, jj)) = eval(&yc) else { break };
                if inf_norm(&g) <= RAY_TOL {
                    accepted = Some((jj, it));
                    break;
                }
                let mut a = [[0.0; N]; N];
                let mut b = [0.0; N];
                a[..NX].copy_from_slice(&jj);
                for i in 0..NX {
                    b[i] = -g[i];
                }
                a[NX] = t;
                b[NX] = -(0..N).map(|k| (yc[k] - yp[k]) * t[k]).sum::<f64>();
                let Some(dy) = solve_dense(a, b) else { break };
                for k in 0..N {
                    yc[k] += dy[k];
                }
            }
            let Some((jj, it)) = accepted else {
                h *= 0.5;
                continue;
            };
            let tn = tangent(&jj, &t)?;
            if y[NX] * yc[NX] < 0.0 || (yc[NX] == 0.0 && y[NX] != 0.0) {
                let w = y[NX] / (y[NX] - yc[NX]);
                return Some(core::array::from_fn(|k| {
                    (y[k] + w * (yc[k] - y[k])) * ARC_SCALE[k]
                }));
            }
            y = yc;
            t = tn;
            arc += h;
            if it <= 2 {
                h = (h * 1.5).min(RAY_MAX_STEP);
            }
        }
        None
    }

    /// Newton with line search from `x0` towards `target`, to residual `tol`.
    fn newton(
        &self,
        target: &Target,
        x0: &[f64; NX],
        tol: f64,
        max_it: usize,
        budget: &mut Budget,
        method: Method,
    ) -> Result<Extremal, Failure> {
        let mut x = *x0;
        let mut ev = self
            .eval(&x, true, None)
            .map_err(|k| Failure::at_start(k.into()))?;
        let mut f = self.residual(&ev.q, target);
        let mut n2 = norm2(&f);
        let mut best = inf_norm(&f);
        let mut it = 0;
        loop {
            let ninf = inf_norm(&f);
            best = best.min(ninf);
            let jac = self.scaled_jacobian(&ev.dq.unwrap_or_default());
            let done = |x: &[f64; NX], ev: &Eval, ninf: f64, it: usize| {
                let mut x = *x;
                normalise(&mut x);
                Extremal {
                    terminal: TerminalParams::new(core::array::from_fn(|k| x[k])),
                    duration: x[7],
                    residual: ninf,
                    iterations: it,
                    method,
                    controls: self.start_controls(&ev.start),
                    start: ev.start,
                    jacobian: jac,
                    folds: None,
                    conjugate: None,
                    verification: None,
                }
            };
            if ninf <= tol {
                return Ok(done(&x, &ev, ninf, it));
            }
            if budget.exhausted() || it >= max_it {
                return Err(Failure::new(FailKind::Budget, best));
            }
            budget.iterations += 1;
            it += 1;
            let Some(lu) = Lu::new(&jac) else {
                return Err(Failure::new(FailKind::Singular, best));
            };
            let mut d = lu.solve(&f.map(|v| -v));
            // Limit the step: speeds by 25 %, angles by 0.5 rad, T by 30 % (at least 0.5 s).
            let mut shrink = 1.0f64;
            for k in 0..NX {
                let cap = match k {
                    0 | 4 => 0.25 * x[k],
                    7 => (0.3 * x[7]).max(0.5),
                    _ => 0.5,
                };
                if d[k].abs() > cap {
                    shrink = shrink.min(cap / d[k].abs());
                }
            }
            for v in &mut d {
                *v *= shrink;
            }
            let mut alpha = 1.0;
            let mut accepted = None;
            for _ in 0..12 {
                let mut xt = x;
                for k in 0..NX {
                    xt[k] += alpha * d[k];
                }
                if let Ok(evt) = self.eval(&xt, true, None) {
                    let ft = self.residual(&evt.q, target);
                    let nt = norm2(&ft);
                    if nt <= (1.0 - 1e-4 * alpha) * n2 {
                        accepted = Some((xt, evt, ft, nt));
                        break;
                    }
                }
                alpha *= 0.5;
            }
            match accepted {
                Some((xt, evt, ft, nt)) => {
                    (x, ev, f, n2) = (xt, evt, ft, nt);
                }
                None => {
                    let ninf = inf_norm(&f);
                    if ninf <= self.options.accept.max(tol) {
                        return Ok(done(&x, &ev, ninf, it));
                    }
                    return Err(Failure::new(FailKind::Stalled, best));
                }
            }
        }
    }

    /// Counts folds and verifies a converged extremal, as the options say.
    fn finish(&self, target: &Target, mut e: Extremal) -> Result<Extremal, SolveError> {
        let _ = target;
        if self.options.folds {
            e.folds = self.count_folds(&e.unknowns());
            e.conjugate = self.conjugate_points(&e.unknowns());
        }
        if self.options.verify {
            let v = self.verify(&e);
            e.verification = Some(v);
            if !v.passed {
                return Err(SolveError::VerificationFailed {
                    detail: format!(
                        "capture time error {:.3e} s, |H| {:.3e}, drift {:.3e}, start mismatch {:.3e}",
                        v.capture_time_error,
                        v.hamiltonian_max_abs,
                        v.hamiltonian_drift,
                        v.start_mismatch
                    ),
                });
            }
        }
        Ok(e)
    }

    /// Sign changes of det d(invariants)/d(S, t) along the path of `x` (t from 0 to T).
    pub fn count_folds(&self, x: &[f64; NX]) -> Option<usize> {
        let p = self.det_profile(x)?;
        Some(sign_changes(p.iter().map(|(_, d)| *d)))
    }

    /// det d(residual)/d(S, t) at every accepted step of the path of `x`, as (t, det).
    pub fn det_profile(&self, x: &[f64; NX]) -> Option<Vec<(f64, f64)>> {
        let mut out = Vec::new();
        let mut cb = |t: f64, y: &Var, branch: &[Option<bool>; 2]| {
            let (_, dq) = self.invariants_jacobian(y, branch);
            out.push((t, det(&self.scaled_jacobian(&dq))));
        };
        self.eval(x, true, Some(&mut cb)).ok()?;
        Some(out)
    }

    /// Checks an extremal: an independent backward solve ([`crate::solve::backward`])
    /// reproduces its start and keeps the invariants (H = 0, H_P and H_E constant), and the
    /// forward replay of both players' open-loop controls from that start (engage.rs)
    /// captures at T.
    pub fn verify(&self, e: &Extremal) -> Verification {
        let fail = Verification {
            capture_time: None,
            capture_time_error: f64::INFINITY,
            hamiltonian_max_abs: f64::INFINITY,
            hamiltonian_drift: f64::INFINITY,
            start_mismatch: f64::INFINITY,
            passed: false,
        };
        let ts = e.terminal.terminal_state(self.capture_radius);
        let opts = BackwardOptions {
            ode: self.options.ode,
            limits: self.options.limits,
            record: Record::Every(0.01),
            through_capture_sphere: false,
        };
        let Ok(bp) = BackwardProblem::new(
            self.model.clone(),
            ts,
            self.capture_radius,
            e.duration,
            opts,
        ) else {
            return fail;
        };
        let sol = backward::solve(&bp);
        if sol.stop != Stop::Completed {
            return fail;
        }
        let q_ind = invariants(&sol.start.y[0], &sol.start.y[2]);
        let q_own = invariants(&e.start[0], &e.start[2]);
        let mut mismatch = 0.0f64;
        for k in 0..NX {
            let d = if k == 7 {
                wrap(q_ind[k] - q_own[k])
            } else {
                (q_ind[k] - q_own[k]) / self.scale(k)
            };
            mismatch = mismatch.max(d.abs());
        }
        let inv = sol.invariants;
        let drift = inv
            .pursuer_hamiltonian_drift
            .max(inv.evader_hamiltonian_drift);
        let eopts = EngageOptions {
            max_time: e.duration + 1.0,
            limits: self.options.limits,
            ..EngageOptions::default()
        };
        let capture_time = EngageProblem::from_states(
            self.model.clone(),
            [sol.start.y[0], sol.start.y[2]],
            self.capture_radius,
            eopts,
        )
        .ok()
        .and_then(|ep| {
            let mut lp = OpenLoop::new(self.model.clone(), &sol);
            let mut le = OpenLoop::new(self.model.clone(), &sol);
            engage::simulate(&ep, &mut lp, &mut le).capture_time
        });
        let err = capture_time.map_or(f64::INFINITY, |t| (t - e.duration).abs());
        Verification {
            capture_time,
            capture_time_error: err,
            hamiltonian_max_abs: inv.hamiltonian_max_abs,
            hamiltonian_drift: drift,
            start_mismatch: mismatch,
            passed: err <= Verification::CAPTURE_TOL
                && inv.hamiltonian_max_abs <= Verification::INVARIANT_TOL
                && drift <= Verification::INVARIANT_TOL
                && mismatch <= 1e-6,
        }
    }
}

#[inline]
fn switch_value<S: Layout>(m: &Standard, who: Player, y: &S) -> f64 {
    let (x, l) = y.xl(who.index());
    m.control_switch(who, &x, &l).unwrap_or(1.0)
}

/// Sign changes along a sequence of determinants, zeros and non-finite values skipped.
fn sign_changes(d: impl Iterator<Item = f64>) -> usize {
    let signs: Vec<bool> = d
        .filter(|d| *d != 0.0 && d.is_finite())
        .map(|d| d > 0.0)
        .collect();
    signs.windows(2).filter(|w| w[0] != w[1]).count()
}

/// Keeps S4 and S7 in (-pi, pi].
fn normalise(x: &mut [f64; NX]) {
    x[3] = wrap(x[3]);
    x[6] = wrap(x[6]);
}

fn inf_norm(f: &[f64; NX]) -> f64 {
    f.iter().fold(0.0f64, |a, v| a.max(v.abs()))
}

fn norm2(f: &[f64; NX]) -> f64 {
    f.iter().map(|v| v * v).sum()
}

/// Iteration and time bounds shared by the stages of one solve.
struct Budget {
    iterations: usize,
    max_iterations: usize,
    start: Instant,
    max_time: Duration,
}

impl Budget {
    fn new(o: &ShootOptions) -> Self {
        Budget {
            iterations: 0,
            max_iterations: o.max_iterations,
            start: Instant::now(),
            max_time: o.max_time,
        }
    }

    /// A fresh allowance of `iterations` under the same wall-clock bound.
    fn allowance(&self, iterations: usize) -> Self {
        Budget {
            iterations: 0,
            max_iterations: iterations,
            start: self.start,
            max_time: self.max_time,
        }
    }

    fn out_of_time(&self) -> bool {
        self.start.elapsed() > self.max_time
    }

    fn exhausted(&self) -> bool {
        self.iterations >= self.max_iterations || self.out_of_time()
    }
}

#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum FailKind {
    /// The starting point has no residual.
    Infeasible,
    SingularArc,
    Singular,
    Stalled,
    Budget,
}

impl From<Infeasible> for FailKind {
    fn from(k: Infeasible) -> Self {
        match k {
            Infeasible::Singular => FailKind::SingularArc,
            _ => FailKind::Infeasible,
        }
    }
}

#[derive(Debug, Clone, Copy)]
struct Failure {
    kind: FailKind,
    residual: f64,
    feasible_start: bool,
}

impl Failure {
    fn at_start(kind: FailKind) -> Self {
        Failure {
            kind,
            residual: f64::INFINITY,
            feasible_start: false,
        }
    }
    fn new(kind: FailKind, residual: f64) -> Self {
        Failure {
            kind,
            residual,
            feasible_start: true,
        }
    }
}

/// LU factors of an N x N matrix (the 8 x 8 shooting Jacobians by default, the bordered
/// 9 x 9 systems of the branch rays) with scaled partial pivoting.
struct Lu<const N: usize = NX> {
    a: [[f64; N]; N],
    perm: [usize; N],
    /// The sign of the permutation.
    sign: f64,
}

impl<const N: usize> Lu<N> {
    /// `None` when a pivot is below 1e-13 of its row's scale (numerically singular).
    fn new(m: &[[f64; N]; N]) -> Option<Self> {
        Self::with_tolerance(m, 1e-13)
    }

    /// `None` when a pivot is below `tol` of its row's scale, or zero.
    #[allow(clippy::needless_range_loop)]
    fn with_tolerance(m: &[[f64; N]; N], tol: f64) -> Option<Self> {
        let mut a = *m;
        let scale: [f64; N] =
            core::array::from_fn(|i| a[i].iter().fold(0.0f64, |s, v| s.max(v.abs())));
        if scale.iter().any(|&s| !(s > 0.0 && s.is_finite())) {
            return None;
        }
        let mut perm: [usize; N] = core::array::from_fn(|i| i);
        let mut sign = 1.0;
        for k in 0..N {
            let p = (k..N)
                .max_by(|&i, &j| {
                    (a[i][k].abs() / scale[perm[i]]).total_cmp(&(a[j][k].abs() / scale[perm[j]]))
                })
                .unwrap_or(k);
            let pivot = a[p][k].abs() / scale[perm[p]];
            if pivot < tol || pivot == 0.0 || pivot.is_nan() {
                return None;
            }
            if p != k {
                a.swap(k, p);
                perm.swap(k, p);
                sign = -sign;
            }
            for i in k + 1..N {
                let f = a[i][k] / a[k][k];
                a[i][k] = f;
                for j in k + 1..N {
                    a[i][j] -= f * a[k][j];
                }
            }
        }
        Some(Lu { a, perm, sign })
    }

    fn solve(&self, b: &[f64; N]) -> [f64; N] {
        let mut x: [f64; N] = core::array::from_fn(|i| b[self.perm[i]]);
        for i in 0..N {
            for j in 0..i {
                x[i] -= self.a[i][j] * x[j];
            }
        }
        for i in (0..N).rev() {
            for j in i + 1..N {
                x[i] -= self.a[i][j] * x[j];
            }
            x[i] /= self.a[i][i];
        }
        x
    }
}

/// Solves a x = b (the bordered (NX + 1)-systems of the branch rays); `None` if a pivot is
/// zero or the solution is not finite.
fn solve_dense<const N: usize>(a: [[f64; N]; N], b: [f64; N]) -> Option<[f64; N]> {
    let x = Lu::with_tolerance(&a, 0.0)?.solve(&b);
    x.iter().all(|v| v.is_finite()).then_some(x)
}

/// The left singular vectors of the `M` smallest singular values of `j` (unit vectors u
/// with j j^T u = sigma^2 u), by subspace inverse iteration with (j j^T)^-1 (two LU
/// solves per vector and sweep, Gram-Schmidt; deterministic starting vectors), smallest
/// first; `None` if `j` is singular. An 8 x 8 problem: a linear-algebra crate would bring
/// more build than it saves.
fn smallest_left_singular<const M: usize>(j: &[[f64; NX]; NX]) -> Option<[[f64; NX]; M]> {
    let lu = Lu::new(j)?;
    let jt: [[f64; NX]; NX] = core::array::from_fn(|r| core::array::from_fn(|c| j[c][r]));
    let lut = Lu::new(&jt)?;
    // Starting vectors: rows of a Hadamard-like sign pattern (independent for M <= 8).
    let mut u: [[f64; NX]; M] = core::array::from_fn(|i| {
        core::array::from_fn(
            |k| if (k >> (i % 3)) & 1 == 0 { 1.0 } else { -1.0 } + 0.1 * (i * k) as f64,
        )
    });
    let dot = |a: &[f64; NX], b: &[f64; NX]| a.iter().zip(b).map(|(x, y)| x * y).sum::<f64>();
    for _ in 0..30 {
        let prev = u;
        for (i, v) in prev.iter().enumerate() {
            // (j j^T)^-1 v = j^-T (j^-1 v)
            u[i] = lut.solve(&lu.solve(v));
        }
        for i in 0..M {
            for p in 0..i {
                let c = dot(&u[i], &u[p]);
                let up = u[p];
                for (a, b) in u[i].iter_mut().zip(&up) {
                    *a -= c * b;
                }
            }
            let n = dot(&u[i], &u[i]).sqrt();
            if !(n > 0.0 && n.is_finite()) {
                return None;
            }
            for a in &mut u[i] {
                *a /= n;
            }
        }
    }
    Some(u)
}

/// Determinant of a square matrix by its LU factors (0 if a pivot is zero): the shooting
/// Jacobians (8 x 8) and the players' reply fields (6 x 6, [`jacobi`]).
fn det<const N: usize>(m: &[[f64; N]; N]) -> f64 {
    Lu::with_tolerance(m, 0.0).map_or(0.0, |lu| (0..N).fold(lu.sign, |d, k| d * lu.a[k][k]))
}

/// Whether two extremals are the same (S within 1e-6, T within 1e-6 s).
fn same_extremal(a: &Extremal, b: &Extremal) -> bool {
    same_unknowns(&a.unknowns(), &b.unknowns())
}

/// Whether two (S1..S7, T) agree within 1e-6 (S4, S7 modulo 2 pi).
pub(crate) fn same_unknowns(x: &[f64; NX], y: &[f64; NX]) -> bool {
    (0..NX).all(|k| {
        let d = if k == 3 || k == 6 {
            wrap(x[k] - y[k])
        } else {
            x[k] - y[k]
        };
        d.abs() <= 1e-6
    })
}

/// How the saddle point is chosen among extremals through one start, as printed in reports.
pub const SADDLE_RULE: &str = "Jacobi condition of the game: the saddle point is an \
    extremal whose field of extremals has no fold between capture and the start (the \
    determinant of the shooting Jacobian d(start)/d(S, t) keeps its sign), so that the \
    candidate Value is smooth along it, the local sufficient condition of Isaacs' verification; \
    an extremal past a fold is not embedded in a regular field (neighbouring extremals cross it \
    and other extremals pass through the same start) and is not taken. Among several fold-free \
    extremals the first found is taken (continuation from near-capture states along the \
    pseudo-optimal flight comes first), which these local conditions do not decide. Reported \
    beside: each player's conjugate points as a reply to the other's open-loop play (a player \
    with one can do better against an opponent who keeps to the open-loop controls; this does \
    not bear on feedback play, where the opponent answers).";

/// The index of the saddle point among `found` by [`SADDLE_RULE`]: the first verified
/// extremal without a fold, else `None`.
pub fn saddle_index(found: &[Extremal]) -> Option<usize> {
    found
        .iter()
        .position(|e| e.folds.map_or(true, |f| f == 0) && e.verification.map_or(true, |v| v.passed))
}

/// A converged extremal's unknowns shifted for a guidance update `dt` seconds later: the
/// same terminal parameters, T shortened by dt.
pub fn shifted(e: &Extremal, dt: f64) -> [f64; NX] {
    let mut x = e.unknowns();
    x[7] -= dt;
    x
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The Householder reflection I - 2 v v^T / (v^T v).
    fn reflection<const N: usize>(v: [f64; N]) -> [[f64; N]; N] {
        let n2: f64 = v.iter().map(|x| x * x).sum();
        core::array::from_fn(|i| {
            core::array::from_fn(|j| f64::from(u8::from(i == j)) - 2.0 * v[i] * v[j] / n2)
        })
    }

    fn mul<const N: usize>(a: &[[f64; N]; N], b: &[[f64; N]; N]) -> [[f64; N]; N] {
        core::array::from_fn(|i| core::array::from_fn(|j| (0..N).map(|k| a[i][k] * b[k][j]).sum()))
    }

    #[test]
    fn lu_solves_and_determinants_are_exact_on_constructed_matrices() {
        // J = Q1 diag(sigma) Q2 with reflections: |det J| = prod sigma, sign -1 * -1 = +1.
        let sigma = [5.0, 4.0, 3.0, 2.0, 1.5, 1.0, 0.1, 0.01];
        let q1 = reflection([1.0, -2.0, 0.5, 3.0, -1.0, 0.25, 2.0, -0.5]);
        let q2 = reflection([0.3, 1.0, -1.0, 0.2, 2.0, -0.7, 0.1, 1.5]);
        let d: [[f64; NX]; NX] =
            core::array::from_fn(|i| core::array::from_fn(|j| if i == j { sigma[i] } else { 0.0 }));
        let j = mul(&mul(&q1, &d), &q2);
        let want: f64 = sigma.iter().product();
        assert!(
            (det(&j) - want).abs() <= 1e-12 * want,
            "{} vs {want}",
            det(&j)
        );
        // A row swap flips the sign; a zero row gives 0.
        let mut s = j;
        s.swap(0, 5);
        assert!((det(&s) + want).abs() <= 1e-12 * want);
        let mut z = j;
        z[3] = [0.0; NX];
        assert_eq!(det(&z), 0.0);
        assert!(Lu::new(&z).is_none());
        // Solve: J x = J x0 recovers x0.
        let x0 = [1.0, -1.0, 2.0, 0.5, -3.0, 0.25, 4.0, -2.0];
        let b: [f64; NX] = core::array::from_fn(|i| (0..NX).map(|k| j[i][k] * x0[k]).sum());
        let x = solve_dense(j, b).unwrap();
        let lu = Lu::new(&j).unwrap().solve(&b);
        for k in 0..NX {
            assert!((x[k] - x0[k]).abs() <= 1e-11, "{k}: {} vs {}", x[k], x0[k]);
            assert!((lu[k] - x0[k]).abs() <= 1e-11);
        }
        // The two smallest left singular vectors are Q1's columns 7 and 6 (up to sign).
        let u = smallest_left_singular::<2>(&j).unwrap();
        for (m, col) in [(0, 7), (1, 6)] {
            let c: f64 = (0..NX).map(|i| u[m][i] * q1[i][col]).sum();
            assert!(
                (c.abs() - 1.0).abs() <= 1e-10,
                "vector {m}: |u . q| = {}",
                c.abs()
            );
        }
    }
}
