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
//! 1000 ft/s, angles in rad; its size is the largest component (the inf-norm).
//!
//! # Sensitivities
//!
//! Exact, by the variational equations: the players' dynamics are uncoupled (Appendix A),
//! so the backward state-costate system is two independent 12-dimensional systems coupled
//! only through the terminal conditions, and each is integrated together with its
//! derivatives with respect to S1..S7 (forward-mode dual numbers through the right-hand
//! side, [`crate::ad`]; 12 x 7 per player, block-diagonal). The derivative with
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
//! Newton at each step. Every solve is bounded in iterations and evaluations ([`Budget`]:
//! nothing else shapes the answer, so it is the same on any machine under any load) and
//! ends in an [`Extremal`] or a classified [`SolveError`] that carries why each stage
//! stopped ([`Search`]). A wall-clock [`ShootOptions::deadline`] is an optional outer
//! guard, off by default; when it fires the solve ends in [`SolveError::Deadline`] with
//! whatever was found, never in a silently different answer.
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
//! continuation along rays of the target ([`branch`]; this is how it finds Run
//! 3's 10 s thesis extremal from the fold-free one through the same start). Each extremal
//! carries its fold count ([`Shooter::count_folds`]), the players' conjugate points as
//! replies to open-loop play ([`jacobi`]), and [`saddle_index`] picks the saddle point by
//! [`SADDLE_RULE`].
//!
//! A backward path that enters the capture sphere before t_f, or leaves the domain limits,
//! is no solution: such trial points are rejected by the line search.

//!
//! # Layout
//!
//! - [`problem`]: the boundary-value problem (S, T) -> residual and Jacobian, behind the
//!   [`Residual`] trait;
//! - the algorithms over that trait, each ending in a [`Termination`]: [`newton`] (Newton
//!   with line search and step caps), [`continuation`] (natural continuation in a
//!   parameter and along a sampled flight), [`branch`] (pseudo-arclength continuation,
//!   rays, branch switching, the Newton homotopy);
//! - [`guess`] (the initial guesses), [`search`] (the stages, the saddle-point rule),
//!   [`verify`] (verification, folds), [`jacobi`] (conjugate points);
//! - this module: the options, the answer types and the [`Shooter`] front door.

pub mod branch;
pub mod continuation;
pub mod guess;
pub mod jacobi;
pub mod newton;
pub mod problem;
pub mod search;
pub mod termination;
pub mod verify;

use std::time::Duration;

use serde::Serialize;

use crate::error::Error;
use crate::game::TerminalParams;
use crate::linalg::Lu;
use crate::model::{Lift, Model, Standard};
use crate::ode;
use crate::solve::backward::Augmented;
use crate::solve::limits::{domain_margins, Limits};
use crate::Player;

pub use newton::{LineSearch, NewtonOptions, StepCaps};
use problem::{inf_norm, normalise, AtTarget, Bvp};
pub use problem::{invariants, Residual, Target, NX};
pub use search::{saddle_index, Found, Search, Stage, StageReport, SADDLE_RULE};
use termination::Meter;
pub use termination::{Budget, Infeasible, Termination};
pub use verify::Verification;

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
    /// The bound on the stages of one solve, all guesses and continuation steps together
    /// (default 120 iterations, 6000 evaluations; [`Shooter::solve_all`] doubles it).
    pub budget: Budget,
    /// The allowance of the Newton homotopy and, separately, of the branch switching of
    /// [`Shooter::solve_all`] (default 1500 iterations, 20000 evaluations each).
    pub branch_budget: Budget,
    /// Newton's line search (default Armijo constant 1e-4, 12 halvings).
    pub line_search: LineSearch,
    /// Newton's step caps: speeds S1, S5 by 25 %, angles by 0.5 rad, T by 30 % (at least
    /// 0.5 s).
    pub step_caps: StepCaps<NX>,
    /// An optional wall-clock guard on one solve (default `None`). When it fires the solve
    /// ends in [`SolveError::Deadline`]; it never changes a converged answer silently.
    pub deadline: Option<Duration>,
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
            budget: Budget {
                max_iterations: 120,
                max_evaluations: 6000,
            },
            branch_budget: Budget {
                max_iterations: 1500,
                max_evaluations: 20_000,
            },
            line_search: LineSearch::default(),
            step_caps: StepCaps {
                relative: [0.25, 0.0, 0.0, 0.0, 0.25, 0.0, 0.0, 0.3],
                absolute: [0.0, 0.5, 0.5, 0.5, 0.0, 0.5, 0.5, 0.5],
            },
            deadline: None,
            verify: true,
            folds: true,
        }
    }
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
    /// [`Termination::Converged`] (residual within [`ShootOptions::tol`]) or
    /// [`Termination::Accepted`] (within [`ShootOptions::accept`]).
    pub termination: Termination,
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

    /// Both players' states at the start of the backward path `[x_P, x_E]`, in the
    /// terminal frame of S (see [`Extremal::start`]).
    pub fn start_states(&self) -> crate::pair::Pair<[f64; 6]> {
        crate::pair::Pair::new(self.start[0], self.start[2])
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
    /// F = k_D V^2 C_Lmax, has no valid time-to-go: the evader is predicted to keep out of
    /// reach (a heuristic classification).
    #[error(
        "no capture possible: the vectogram quartic (Eq. 6-95) with F = k_D V^2 C_Lmax has no \
         valid time-to-go (range {range:.1} ft, range rate {range_rate:.1} ft/s, F_P - F_E \
         {force_margin:.3} ft/s^2), and no extremal was found"
    )]
    NoCapture {
        /// The initial range |r|, ft.
        range: f64,
        /// dr/dt at the start, ft/s.
        range_rate: f64,
        /// F_P - F_E at the start, ft/s^2 (the quartic's d).
        force_margin: f64,
        /// Why each stage stopped.
        search: Search,
    },
    /// The iterates ran into a terminal state whose controls are 0/0 even in the limit
    /// (Eqs 4-98..4-101), a singular arc of the game (e.g. an exact tail chase).
    #[error("singular arc: the controls are undefined at t_f (exact tail chase or similar)")]
    SingularArc {
        /// Why each stage stopped.
        search: Search,
    },
    /// The shooting Jacobian turned singular (a fold of the field of extremals).
    #[error("singular shooting Jacobian after {iterations} iterations (a fold of the extremal field; residual {residual:.3e})")]
    SingularJacobian {
        /// Iterations spent.
        iterations: usize,
        /// The best scaled residual of the last stage that failed.
        residual: f64,
        /// Why each stage stopped.
        search: Search,
    },
    /// Newton and continuation failed within the budget.
    #[error("no convergence after {iterations} iterations (best residual {residual:.3e})")]
    NoConvergence {
        /// Iterations spent.
        iterations: usize,
        /// The best scaled residual of the last stage that failed.
        residual: f64,
        /// Why each stage stopped.
        search: Search,
    },
    /// The optional wall-clock deadline fired before the search ended; `found` holds what
    /// the stages before it found (the complete search might have answered otherwise).
    #[error("deadline reached after {iterations} iterations ({} extremals found so far)", found.len())]
    Deadline {
        /// Iterations spent.
        iterations: usize,
        /// The best scaled residual of the last stage that failed.
        residual: f64,
        /// The extremals found before the deadline.
        found: Vec<Extremal>,
        /// Why each stage stopped.
        search: Search,
    },
    /// A solution was found but failed its verification.
    #[error(
        "verification failed: capture time error {:.3e} s, |H| {:.3e}, drift {:.3e}, start \
         mismatch {:.3e}",
        verification.capture_time_error,
        verification.hamiltonian_max_abs,
        verification.hamiltonian_drift,
        verification.start_mismatch
    )]
    VerificationFailed {
        /// The checks and their values.
        verification: Verification,
    },
}

impl SolveError {
    /// A short snake_case name of the reason.
    pub fn reason(&self) -> &'static str {
        match self {
            SolveError::Invalid(_) => "invalid_input",
            SolveError::StartInsideSphere { .. } => "start_inside_sphere",
            SolveError::NoCapture { .. } => "no_capture",
            SolveError::SingularArc { .. } => "singular_arc",
            SolveError::SingularJacobian { .. } => "singular_jacobian",
            SolveError::NoConvergence { .. } => "no_convergence",
            SolveError::Deadline { .. } => "deadline",
            SolveError::VerificationFailed { .. } => "verification_failed",
        }
    }

    /// Why each stage of the search stopped, where the error comes from a search.
    pub fn search(&self) -> Option<&Search> {
        match self {
            SolveError::NoCapture { search, .. }
            | SolveError::SingularArc { search }
            | SolveError::SingularJacobian { search, .. }
            | SolveError::NoConvergence { search, .. }
            | SolveError::Deadline { search, .. } => Some(search),
            _ => None,
        }
    }
}

/// The shooting solver of the standard model.
#[derive(Debug, Clone)]
pub struct Shooter {
    model: Standard,
    capture_radius: f64,
    options: ShootOptions,
}

impl Shooter {
    /// A solver for `model` and capture radius R.
    pub fn new(model: Standard, capture_radius: f64, options: ShootOptions) -> Result<Self, Error> {
        crate::error::positive("capture_radius", capture_radius)?;
        options.ode.validate()?;
        options.limits.validate()?;
        for (name, b) in [
            ("budget", options.budget),
            ("branch_budget", options.branch_budget),
        ] {
            if b.max_iterations == 0 || b.max_evaluations == 0 {
                return Err(Error::field(
                    format!("{name}.max_iterations"),
                    "the iteration and evaluation bounds must be at least 1",
                ));
            }
        }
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

    /// The capture radius R, ft.
    pub fn capture_radius(&self) -> f64 {
        self.capture_radius
    }

    /// The options.
    pub fn options(&self) -> &ShootOptions {
        &self.options
    }

    /// Mutable options.
    pub fn options_mut(&mut self) -> &mut ShootOptions {
        &mut self.options
    }

    /// The problem's physics.
    pub(crate) fn bvp(&self) -> Bvp<'_> {
        Bvp {
            model: &self.model,
            capture_radius: self.capture_radius,
            ode: self.options.ode,
            limits: self.options.limits,
        }
    }

    /// The residual towards `target`.
    pub(crate) fn at(&self, target: &Target) -> AtTarget<'_> {
        AtTarget {
            bvp: self.bvp(),
            target: *target,
        }
    }

    fn meter(&self, budget: Budget) -> Meter {
        Meter::new(budget, self.options.deadline)
    }

    /// A converged Newton solve as an extremal.
    pub(crate) fn extremal(
        &self,
        s: newton::Solution<NX, Augmented<6>>,
        method: Method,
    ) -> Extremal {
        Extremal {
            terminal: TerminalParams::new(core::array::from_fn(|k| s.x[k])),
            duration: s.x[7],
            residual: s.residual,
            iterations: s.iterations,
            method,
            termination: s.termination,
            controls: self.bvp().start_controls(&s.extra),
            start: s.extra,
            jacobian: s.jacobian,
            folds: None,
            conjugate: None,
            verification: None,
        }
    }

    /// The target of the standard-model states `[x_P, x_E]`, checked: finite, inside the
    /// domain limits, outside the capture sphere.
    pub(crate) fn target(&self, states: &[[f64; 6]; 2]) -> Result<Target, SolveError> {
        for who in Player::BOTH {
            let x = &states[who.index()];
            let f = self.model.flight(who, x);
            self.model.state(who, &f, who.name())?;
            let lim = &self.options.limits;
            let m = domain_margins(&self.model, who, x, lim);
            if !(m[0] > 0.0 && m[1] > 0.0) {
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

    /// Solves from the standard-model states `[x_P, x_E]` (cold: the stages of
    /// [`search`], stopping at the first verified extremal without a fold; the saddle
    /// point by [`SADDLE_RULE`] among those found).
    pub fn solve(&self, states: &[[f64; 6]; 2]) -> Result<Extremal, SolveError> {
        let target = self.target(states)?;
        let mut meter = self.meter(self.options.budget);
        self.solve_cold(&target, &mut meter)
    }

    fn solve_cold(&self, target: &Target, meter: &mut Meter) -> Result<Extremal, SolveError> {
        let found = self.run_search(target, meter, false)?.extremals;
        let k = saddle_index(&found).unwrap_or(0);
        Ok(found[k].clone())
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
        let mut meter = self.meter(self.options.budget);
        match self.newton_extremal(
            &target,
            guess,
            search::WARM_ITERATIONS,
            &mut meter,
            Method::Warm,
        ) {
            Ok(e) => self.finish(e),
            Err(_) => self.solve_cold(&target, &mut meter),
        }
    }

    /// Every distinct extremal that the stages of the cold solve find from `states`
    /// (Newton from each guess, continuation along the pseudo-optimal flight, continuation
    /// in the target, the Newton homotopy, branch switching at the folds), each verified
    /// and with its folds counted, in the order found; pick the saddle point with
    /// [`saddle_index`].
    pub fn solve_all(&self, states: &[[f64; 6]; 2]) -> Result<Vec<Extremal>, SolveError> {
        self.search(states, true).map(|f| f.extremals)
    }

    /// The search from `states` with its record of why each stage stopped: with `all`, as
    /// [`Shooter::solve_all`] (the budget doubled); without, as [`Shooter::solve`] (up to
    /// the first verified extremal without a fold).
    pub fn search(&self, states: &[[f64; 6]; 2], all: bool) -> Result<Found, SolveError> {
        let target = self.target(states)?;
        let budget = if all {
            self.options.budget.doubled()
        } else {
            self.options.budget
        };
        let mut meter = self.meter(budget);
        self.run_search(&target, &mut meter, all)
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
                let Ok(ev) = self.bvp().eval(&x, false, None) else {
                    break;
                };
                let f = self.bvp().residual(&ev.q, &target);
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
                        termination: if n <= self.options.tol {
                            Termination::Converged
                        } else {
                            Termination::Accepted
                        },
                        controls: self.bvp().start_controls(&ev.start),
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
            let mut meter = self.meter(self.options.budget);
            quick
                .newton_extremal(
                    &target,
                    guess,
                    search::WARM_ITERATIONS,
                    &mut meter,
                    Method::Warm,
                )
                .map_err(|f| {
                    let (iterations, residual) = (meter.iterations, f.residual);
                    if f.termination == Termination::Deadline {
                        SolveError::Deadline {
                            iterations,
                            residual,
                            found: Vec::new(),
                            search: Search::default(),
                        }
                    } else {
                        SolveError::NoConvergence {
                            iterations,
                            residual,
                            search: Search::default(),
                        }
                    }
                })
        }
    }
}

/// A converged extremal's unknowns shifted for a guidance update `dt` seconds later: the
/// same terminal parameters, T shortened by dt.
pub fn shifted(e: &Extremal, dt: f64) -> [f64; NX] {
    let mut x = e.unknowns();
    x[7] -= dt;
    x
}
