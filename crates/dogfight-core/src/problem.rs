//! The front door: a [`Game`] (the model of both aircraft and the capture radius R) and
//! builders with defaults for the three main problems, each ending in a solution that keeps
//! the problem it solved ([`Solved`]).
//!
//! | job | builder | defaults | answer |
//! |---|---|---|---|
//! | minimax path backward from a terminal state (Ch. IV-VI) | [`Game::backward`] | 10 s (Appendix C), [`BackwardOptions::default`] | [`BackwardSolution`] |
//! | forward engagement under two feedback laws (Ch. VII) | [`Game::engage`], [`Game::engage_from`] | dt 0.01 s, 60 s, [`EngageOptions::default`] | [`EngageSolution`] |
//! | the open-loop minimax trajectory through a start (boundary-value problem) | [`Game::shoot`] | [`ShootOptions::default`] | [`Extremal`] |
//!
//! The builders only collect settings; `build` validates everything the problem's own
//! constructor validates (errors name the field) and `solve` / `simulate` run it. The
//! lower-level constructors ([`BackwardProblem::new`], [`EngageProblem::from_states`],
//! [`Shooter::new`]) remain for callers that hold the pieces already.
//!
//! ```
//! use dogfight_core::prelude::*;
//!
//! // Run 1 of Appendix C: 10 s backward, then the pseudo-optimal law of Ch. VII forward
//! // from the start reached.
//! let game = Game::standard(&GameParams::default())?;
//! let path = game.backward(TerminalParams::new(THESIS_RUNS[0])).solve()?;
//! assert_eq!(path.stop, Stop::Completed);
//! let law = Pseudo::new(Variant::Pseudo);
//! let flight = game
//!     .engage_from(&path)
//!     .simulate(&mut law.clone(), &mut law.clone())?;
//! // The thesis: "Run 1  Value = 10.0 secs" (Ch. VII); ours within 0.1 s.
//! let tc = flight.capture_time.expect("captured");
//! assert!((tc - 10.0).abs() < 0.1, "{tc}");
//! // The solution keeps its problem: the start it flew from is the path's start.
//! assert_eq!(flight.problem.initial_states(), path.start_states());
//! # Ok::<(), dogfight_core::Error>(())
//! ```

use core::time::Duration;

use crate::error::{positive, Error};
use crate::flight::Flight;
use crate::game::{TerminalParams, TerminalState};
use crate::model::{AnyModel, Model, ModelKind, SpeedsFrom, Standard, Vectogram, ZeroG};
use crate::ode;
use crate::pair::Pair;
use crate::params::GameParams;
use crate::player::Player;
use crate::solve::backward::{BackwardOptions, BackwardProblem, BackwardSolution, Record};
use crate::solve::engage::{EngageOptions, EngageProblem, EngageSolution};
use crate::solve::limits::Limits;
use crate::solve::shoot::{Budget, Extremal, ShootOptions, Shooter, SolveError};
pub use crate::solve::Solved;
use crate::strategy::Strategy;

/// The backward time of the thesis's Appendix C runs, s.
pub const DEFAULT_DURATION: f64 = 10.0;

/// The game apart from the state: the model (which holds both aircraft's constants, and g
/// for the standard model) and the capture radius R (Eq. 2-13).
#[derive(Debug, Clone, PartialEq)]
pub struct Game<M> {
    model: M,
    capture_radius: f64,
}

impl<M> Game<M> {
    /// `model` with capture radius R = `capture_radius` ft (finite and > 0).
    pub fn new(model: M, capture_radius: f64) -> Result<Self, Error> {
        positive("capture_radius", capture_radius)?;
        Ok(Game {
            model,
            capture_radius,
        })
    }

    /// The model.
    pub fn model(&self) -> &M {
        &self.model
    }

    /// R, ft.
    pub fn capture_radius(&self) -> f64 {
        self.capture_radius
    }

    /// The model and R.
    pub fn into_parts(self) -> (M, f64) {
        (self.model, self.capture_radius)
    }
}

impl Game<Standard> {
    /// The standard model of Ch. IV for `params` (validated; errors name the field).
    pub fn standard(params: &GameParams) -> Result<Self, Error> {
        params.validate()?;
        Game::new(Standard::new(params), params.capture_radius)
    }
}

impl Game<ZeroG> {
    /// The zero-g model of Ch. V for `params`, flying at the constant speeds `speeds`, ft/s.
    pub fn zero_g(params: &GameParams, speeds: Pair<f64>) -> Result<Self, Error> {
        params.validate()?;
        for (who, v) in speeds.iter() {
            positive(&format!("{who}.speed"), *v)?;
        }
        Game::new(
            ZeroG::new([params.pursuer, params.evader], speeds.into()),
            params.capture_radius,
        )
    }
}

impl Game<Vectogram> {
    /// The spherical vectogram model of Ch. VI for `params`, with F = k_D V^2 C_Lmax at the
    /// speeds `speeds` (Eq. 6-99) unless an aircraft's `force` is set.
    ///
    /// Its minimax path has a closed form (Eqs 6-79..6-87): both players push along the
    /// terminal line of sight l = r(t_f) / R, so each velocity is linear in time:
    ///
    /// ```
    /// use dogfight_core::prelude::*;
    ///
    /// let params = GameParams::default();
    /// let s = TerminalParams::new(THESIS_RUNS[1]);
    /// let game = Game::vectogram(&params, Pair::new(s.s1, s.s5))?;
    /// let path = game.backward(s).solve()?;
    /// let t = path.problem.terminal();
    /// let l = t.relative_position().map(|x| x / params.capture_radius);
    /// let tau = path.start.t; // t - t_f = -10 s
    /// for who in Player::BOTH {
    ///     let f = params.aircraft(who).max_lift_force(t.flight(who).speed);
    ///     let v_f = t.flight(who).velocity();
    ///     for i in 0..3 {
    ///         let closed = v_f[i] + f * l[i] * tau;
    ///         assert!((path.start.state(who)[3 + i] - closed).abs() < 1e-8 * closed.abs().max(1.0));
    ///     }
    /// }
    /// # Ok::<(), Error>(())
    /// ```
    pub fn vectogram(params: &GameParams, speeds: Pair<f64>) -> Result<Self, Error> {
        params.validate()?;
        for (who, v) in speeds.iter() {
            positive(&format!("{who}.speed"), *v)?;
        }
        Game::new(
            Vectogram::from_speeds(params, speeds.into()),
            params.capture_radius,
        )
    }
}

impl Game<AnyModel> {
    /// The model of kind `kind` for `params`, its zero-g speeds and vectogram forces taken
    /// from `speeds` ([`ModelKind::build`]). Dispatch on the model with
    /// [`with_model!`](crate::with_model) and rebuild a typed game with [`Game::new`].
    pub fn of_kind(
        kind: ModelKind,
        params: &GameParams,
        speeds: SpeedsFrom<'_>,
    ) -> Result<Self, Error> {
        params.validate()?;
        Game::new(kind.build(params, speeds), params.capture_radius)
    }
}

impl<M: Clone> Game<M> {
    /// A backward problem from the terminal parameters S1..S7 (Eqs 4-82..4-93) on this
    /// game's capture sphere, for [`DEFAULT_DURATION`] s with the default options.
    pub fn backward(&self, terminal: TerminalParams) -> BackwardBuilder<M> {
        self.backward_from(terminal.terminal_state(self.capture_radius))
    }

    /// A backward problem from a terminal state in any frame (checked on the sphere).
    pub fn backward_from(&self, terminal: TerminalState) -> BackwardBuilder<M> {
        BackwardBuilder {
            game: self.clone(),
            terminal,
            duration: DEFAULT_DURATION,
            options: BackwardOptions::default(),
        }
    }

    /// A forward engagement from both aircraft's flight conditions, with the default
    /// options (dt 0.01 s, 60 s).
    pub fn engage<const N: usize>(&self, start: Pair<Flight>) -> EngageBuilder<M, N>
    where
        M: Model<N>,
    {
        EngageBuilder {
            game: self.clone(),
            start: Start::Flights(start),
            options: EngageOptions::default(),
        }
    }

    /// A forward engagement from both aircraft's model states `[x_P, x_E]`.
    pub fn engage_states<const N: usize>(&self, start: Pair<[f64; N]>) -> EngageBuilder<M, N>
    where
        M: Model<N>,
    {
        EngageBuilder {
            game: self.clone(),
            start: Start::States(start),
            options: EngageOptions::default(),
        }
    }

    /// A forward engagement from the start of a backward path (the state reached at
    /// t_f - duration), as Ch. VII flies its runs.
    pub fn engage_from<const N: usize>(&self, path: &BackwardSolution<N>) -> EngageBuilder<M, N>
    where
        M: Model<N>,
    {
        self.engage_states(path.start_states())
    }
}

impl Game<Standard> {
    /// The boundary-value problem through the start `start` (standard model), with the
    /// default options.
    pub fn shoot(&self, start: Pair<Flight>) -> ShootBuilder {
        ShootBuilder {
            game: self.clone(),
            start: Start::Flights(start),
            options: ShootOptions::default(),
        }
    }

    /// The boundary-value problem through the standard-model states `[x_P, x_E]`.
    pub fn shoot_states(&self, start: Pair<[f64; 6]>) -> ShootBuilder {
        ShootBuilder {
            game: self.clone(),
            start: Start::States(start),
            options: ShootOptions::default(),
        }
    }
}

/// A start given as flight conditions or as model states.
#[derive(Debug, Clone, Copy, PartialEq)]
enum Start<const N: usize> {
    Flights(Pair<Flight>),
    States(Pair<[f64; N]>),
}

impl<const N: usize> Start<N> {
    fn states<M: Model<N>>(&self, model: &M) -> Result<Pair<[f64; N]>, Error> {
        match self {
            Start::States(s) => Ok(*s),
            Start::Flights(f) => {
                let x = |who: Player| model.state(who, f.get(who), who.name());
                Ok(Pair::new(x(Player::Pursuer)?, x(Player::Evader)?))
            }
        }
    }
}

/// Settings of a backward problem ([`Game::backward`]).
#[derive(Debug, Clone)]
pub struct BackwardBuilder<M> {
    game: Game<M>,
    terminal: TerminalState,
    duration: f64,
    options: BackwardOptions,
}

impl<M> BackwardBuilder<M> {
    /// How long to integrate backward, s (default [`DEFAULT_DURATION`]).
    pub fn duration(mut self, seconds: f64) -> Self {
        self.duration = seconds;
        self
    }

    /// What to keep of the path (default every step, [`Record::Steps`]).
    pub fn record(mut self, record: Record) -> Self {
        self.options.record = record;
        self
    }

    /// Go on through the capture sphere as the thesis's figures do (default off).
    pub fn through_capture_sphere(mut self, on: bool) -> Self {
        self.options.through_capture_sphere = on;
        self
    }

    /// Domain limits (default [`Limits::default`]).
    pub fn limits(mut self, limits: Limits) -> Self {
        self.options.limits = limits;
        self
    }

    /// Integrator settings (default [`ode::Options::default`]).
    pub fn ode(mut self, ode: ode::Options) -> Self {
        self.options.ode = ode;
        self
    }

    /// All options at once.
    pub fn options(mut self, options: BackwardOptions) -> Self {
        self.options = options;
        self
    }

    /// The terminal state.
    pub fn terminal(&self) -> &TerminalState {
        &self.terminal
    }

    /// The validated problem ([`BackwardProblem::new`]).
    ///
    /// ```
    /// use dogfight_core::prelude::*;
    ///
    /// let game = Game::standard(&GameParams::default())?;
    /// // Run 1 with an evader faster than the pursuer (1500 ft/s against 1200): ahead of it
    /// // and on the same heading, it is drawing away at t_f, off the usable part
    /// // (Eq. 4-94), so no minimax path ends there.
    /// let mut s = TerminalParams::new(THESIS_RUNS[0]);
    /// s.s5 = 1500.0;
    /// let err = game.backward(s).build().unwrap_err();
    /// assert!(matches!(err, Error::NotClosing { range_rate } if range_rate > 0.0), "{err}");
    /// // A bad setting names its field.
    /// let err = game.backward(TerminalParams::new(THESIS_RUNS[0])).duration(-1.0).build();
    /// assert!(err.unwrap_err().to_string().starts_with("duration:"));
    /// # Ok::<(), Error>(())
    /// ```
    pub fn build<const N: usize>(self) -> Result<BackwardProblem<M, N>, Error>
    where
        M: Model<N>,
    {
        let (model, r) = self.game.into_parts();
        BackwardProblem::new(model, self.terminal, r, self.duration, self.options)
    }

    /// Builds and integrates ([`crate::solve::backward::solve`]).
    pub fn solve<const N: usize>(
        self,
    ) -> Result<Solved<BackwardProblem<M, N>, BackwardSolution<N>>, Error>
    where
        M: Model<N>,
    {
        Ok(self.build()?.solve())
    }
}

/// Settings of a forward engagement ([`Game::engage`]).
#[derive(Debug, Clone)]
pub struct EngageBuilder<M, const N: usize> {
    game: Game<M>,
    start: Start<N>,
    options: EngageOptions,
}

impl<M: Model<N>, const N: usize> EngageBuilder<M, N> {
    /// Interval between control updates, s (default 0.01, the thesis's "short time
    /// interval" of Ch. VII as we read it).
    pub fn dt(mut self, dt: f64) -> Self {
        self.options.dt = dt;
        self
    }

    /// Longest engagement, s (default 60).
    pub fn max_time(mut self, seconds: f64) -> Self {
        self.options.max_time = seconds;
        self
    }

    /// Domain limits (default [`Limits::default`]).
    pub fn limits(mut self, limits: Limits) -> Self {
        self.options.limits = limits;
        self
    }

    /// Integrator settings of the motion between updates.
    pub fn ode(mut self, ode: ode::Options) -> Self {
        self.options.ode = ode;
        self
    }

    /// All options at once.
    pub fn options(mut self, options: EngageOptions) -> Self {
        self.options = options;
        self
    }

    /// The validated problem ([`EngageProblem::from_states`]; flight conditions are
    /// checked by [`Model::state`], errors named `pursuer.*`, `evader.*`).
    ///
    /// ```
    /// use dogfight_core::prelude::*;
    ///
    /// let game = Game::standard(&GameParams::default())?;
    /// let level = |x: f64, speed: f64| Flight { pos: [x, 0.0, 10_000.0], speed, gamma: 0.0, chi: 0.0 };
    /// let start = Pair::new(level(0.0, 1200.0), level(9000.0, 900.0));
    /// // Vertical flight is singular (Eq. 3-19 divides by cos gamma): refused, named.
    /// let mut up = start;
    /// up.evader.gamma = std::f64::consts::FRAC_PI_2;
    /// let err = game.engage(up).build().unwrap_err();
    /// assert!(matches!(&err, Error::InvalidField { field, .. } if field == "evader.gamma"), "{err}");
    /// // A tail chase: the faster pursuer closes 9000 ft to R = 5000 ft under pure pursuit.
    /// let run = game.engage(start).max_time(30.0).simulate(&mut PurePursuit, &mut PurePursuit)?;
    /// assert_eq!(run.outcome, Outcome::Captured);
    /// // It ends on the capture sphere, |r_E - r_P| = R, located between updates.
    /// let end = run.final_flights();
    /// let gap = dogfight_core::geom::sub(&end.evader.pos, &end.pursuer.pos);
    /// assert!((dogfight_core::geom::norm(&gap) - 5000.0).abs() < 1e-6);
    /// assert_eq!(run.end_time, run.capture_time.unwrap());
    /// # Ok::<(), Error>(())
    /// ```
    pub fn build(self) -> Result<EngageProblem<M, N>, Error> {
        let (model, r) = self.game.into_parts();
        let x = self.start.states(&model)?;
        EngageProblem::from_states(model, x.into(), r, self.options)
    }

    /// Builds and flies the engagement with the laws `pursuer` and `evader`
    /// ([`crate::solve::engage::simulate`]).
    pub fn simulate(
        self,
        pursuer: &mut dyn Strategy<M, N>,
        evader: &mut dyn Strategy<M, N>,
    ) -> Result<Solved<EngageProblem<M, N>, EngageSolution<N>>, Error> {
        Ok(self.build()?.simulate(pursuer, evader))
    }
}

/// Settings of the boundary-value problem ([`Game::shoot`]).
#[derive(Debug, Clone)]
pub struct ShootBuilder {
    game: Game<Standard>,
    start: Start<6>,
    options: ShootOptions,
}

impl ShootBuilder {
    /// The bound on one solve's iterations and evaluations (default 120 and 6000).
    pub fn budget(mut self, budget: Budget) -> Self {
        self.options.budget = budget;
        self
    }

    /// An optional wall-clock guard (default none; see [`ShootOptions::deadline`]).
    pub fn deadline(mut self, deadline: Option<Duration>) -> Self {
        self.options.deadline = deadline;
        self
    }

    /// Verify each solution (default on).
    pub fn verify(mut self, on: bool) -> Self {
        self.options.verify = on;
        self
    }

    /// Count folds along each extremal (default on).
    pub fn folds(mut self, on: bool) -> Self {
        self.options.folds = on;
        self
    }

    /// All options at once.
    pub fn options(mut self, options: ShootOptions) -> Self {
        self.options = options;
        self
    }

    /// The validated problem: the solver ([`Shooter::new`]) and the start.
    pub fn build(self) -> Result<ShootProblem, Error> {
        let (model, r) = self.game.into_parts();
        let start = self.start.states(&model)?;
        Ok(ShootProblem {
            shooter: Shooter::new(model, r, self.options)?,
            start,
        })
    }

    /// Builds and solves ([`ShootProblem::solve`]).
    pub fn solve(self) -> Result<Solved<ShootProblem, Extremal>, SolveError> {
        self.build()?.solve()
    }

    /// Builds and lists every extremal found ([`ShootProblem::solve_all`]).
    pub fn solve_all(self) -> Result<Solved<ShootProblem, Vec<Extremal>>, SolveError> {
        self.build()?.solve_all()
    }
}

/// The boundary-value problem of the standard model through one start: the solver and the
/// start `[x_P, x_E]`.
#[derive(Debug, Clone)]
pub struct ShootProblem {
    shooter: Shooter,
    start: Pair<[f64; 6]>,
}

impl ShootProblem {
    /// The solver (model, R, options).
    pub fn shooter(&self) -> &Shooter {
        &self.shooter
    }

    /// The start, standard-model states.
    pub fn start(&self) -> &Pair<[f64; 6]> {
        &self.start
    }

    /// The start's flight conditions.
    pub fn start_flights(&self) -> Pair<Flight> {
        let m = self.shooter.model();
        Pair::from_fn(|who| m.flight(who, self.start.get(who)))
    }

    /// The saddle-point extremal ([`Shooter::solve`]).
    pub fn solve(&self) -> Result<Solved<ShootProblem, Extremal>, SolveError> {
        let e = self.shooter.solve(&self.start.into())?;
        Ok(Solved::new(self.clone(), e))
    }

    /// Every extremal found ([`Shooter::solve_all`]); the saddle point among them is
    /// [`crate::solve::shoot::saddle_index`]'s.
    pub fn solve_all(&self) -> Result<Solved<ShootProblem, Vec<Extremal>>, SolveError> {
        let e = self.shooter.solve_all(&self.start.into())?;
        Ok(Solved::new(self.clone(), e))
    }
}

impl<M: Model<N>, const N: usize> Solved<BackwardProblem<M, N>, BackwardSolution<N>> {
    /// Both aircraft's flight conditions at the start of the path (t_f - duration).
    pub fn start_flights(&self) -> Pair<Flight> {
        let m = self.problem.model();
        let s = self.solution.start_states();
        Pair::from_fn(|who| m.flight(who, s.get(who)))
    }
}

impl<M: Model<N>, const N: usize> Solved<EngageProblem<M, N>, EngageSolution<N>> {
    /// Both aircraft's flight conditions at the end of the engagement.
    pub fn final_flights(&self) -> Pair<Flight> {
        let m = self.problem.model();
        let s = self.solution.final_states();
        Pair::from_fn(|who| m.flight(who, s.get(who)))
    }
}
