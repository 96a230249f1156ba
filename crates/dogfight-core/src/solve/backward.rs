//! Open-loop minimax trajectories by backward integration of states and costates from a
//! terminal state on the usable part of the capture sphere (Ch. IV-VI, Appendix C).
//!
//! The augmented state is `[x_P, lambda_P, x_E, lambda_E]`. At t_f the costates come from the
//! transversality conditions (Eqs 4-57..4-63, 4-69); the controls, 0/0 there, are taken by
//! their limit (Eqs 4-98..4-101, 5-76..5-79). Time is measured from t_f: the path runs from
//! t = 0 (capture) back to t = -duration.
//!
//! Integration stops early, with a named [`Stop`], when the path leaves the model's domain
//! (speed above [`Limits::max_speed`] or below [`Limits::min_speed`], |gamma| above
//! [`Limits::max_abs_gamma`]), when a value turns non-finite, or when the path passes inside
//! the capture sphere before t_f: such a path is no solution of the game, which would have
//! ended there.

use serde::Serialize;

use crate::error::{positive, Error};
use crate::game::TerminalState;
use crate::model::{Control, Model};
use crate::ode::{self, OdeError, OdeSystem, StepView};
use crate::pair::Pair;
pub use crate::solve::limits::Limits;
use crate::solve::limits::{capture_margin, domain_margins, LIMIT_FIELDS, MAX_SAMPLES};
use crate::solve::segments::{self, AtCap, Branched, End, Watches};
use crate::solve::Solved;
use crate::Player;

/// `[x_P, lambda_P, x_E, lambda_E]`.
pub type Augmented<const N: usize> = [[f64; N]; 4];

/// Which points of the path to keep.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub enum Record {
    /// Keep only the terminal and start points (for sweeps).
    Ends,
    /// Keep every accepted integrator step.
    Steps,
    /// Keep points every `dt` seconds of backward time (dense output), and the last point.
    Every(f64),
}

/// Everything about how to integrate, apart from the mathematics of the problem.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct BackwardOptions {
    /// Integrator tolerances and limits.
    pub ode: ode::Options,
    /// Domain limits.
    pub limits: Limits,
    /// What to keep of the path.
    pub record: Record,
    /// Go on integrating when the path passes inside the capture sphere (as the thesis's
    /// figures do) instead of stopping there; the first entry time is still reported in
    /// [`BackwardSolution::entered_capture_sphere`].
    pub through_capture_sphere: bool,
}

impl Default for BackwardOptions {
    fn default() -> Self {
        BackwardOptions {
            ode: ode::Options::default(),
            limits: Limits::default(),
            record: Record::Steps,
            through_capture_sphere: false,
        }
    }
}

/// Why a backward integration ended.
#[derive(Debug, Clone, PartialEq, Serialize)]
#[serde(tag = "reason", rename_all = "snake_case")]
pub enum Stop {
    /// The requested duration was integrated.
    Completed,
    /// A speed exceeded [`Limits::max_speed`].
    MaxSpeed {
        /// Whose.
        player: Player,
    },
    /// A speed fell below [`Limits::min_speed`].
    MinSpeed {
        /// Whose.
        player: Player,
    },
    /// |gamma| reached [`Limits::max_abs_gamma`].
    VerticalFlight {
        /// Whose.
        player: Player,
    },
    /// The path passed inside the capture sphere before t_f: the game would have ended
    /// there, so the path beyond this point is no solution.
    EnteredCaptureSphere,
    /// A state or costate became non-finite.
    NonFinite,
    /// The integrator gave up (step size too small, too many steps).
    IntegratorFailure {
        /// The integrator's message.
        message: String,
    },
}

impl Stop {
    /// A short snake_case name.
    pub fn name(&self) -> &'static str {
        match self {
            Stop::Completed => "completed",
            Stop::MaxSpeed { .. } => "max_speed",
            Stop::MinSpeed { .. } => "min_speed",
            Stop::VerticalFlight { .. } => "vertical_flight",
            Stop::EnteredCaptureSphere => "entered_capture_sphere",
            Stop::NonFinite => "non_finite",
            Stop::IntegratorFailure { .. } => "integrator_failure",
        }
    }
}

impl core::fmt::Display for Stop {
    fn fmt(&self, f: &mut core::fmt::Formatter<'_>) -> core::fmt::Result {
        match self {
            Stop::MaxSpeed { player } | Stop::MinSpeed { player } => {
                write!(f, "{} ({player})", self.name())
            }
            Stop::VerticalFlight { player } => write!(f, "{} ({player})", self.name()),
            Stop::IntegratorFailure { message } => write!(f, "{}: {message}", self.name()),
            _ => f.write_str(self.name()),
        }
    }
}

/// A point of the path.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Sample<const N: usize> {
    /// Time measured from capture, t - t_f (<= 0).
    pub t: f64,
    /// `[x_P, lambda_P, x_E, lambda_E]`.
    pub y: Augmented<N>,
    /// The pursuer's and the evader's optimal controls.
    pub controls: [Control; 2],
    /// H_P = lambda_P . f_P (Appendix A).
    pub h_p: f64,
    /// H_E = lambda_E . f_E.
    pub h_e: f64,
}

impl<const N: usize> Sample<N> {
    /// H = 1 + H_P + H_E, zero along a minimax path (Eq. 4-57).
    pub fn hamiltonian(&self) -> f64 {
        1.0 + self.h_p + self.h_e
    }

    /// State of `who`.
    pub fn state(&self, who: Player) -> &[f64; N] {
        &self.y[2 * who.index()]
    }

    /// Costates of `who`.
    pub fn costate(&self, who: Player) -> &[f64; N] {
        &self.y[2 * who.index() + 1]
    }

    /// Both players' states `[x_P, x_E]`, named.
    pub fn states(&self) -> Pair<[f64; N]> {
        Pair::new(self.y[0], self.y[2])
    }

    /// Both players' costates `[lambda_P, lambda_E]`, named.
    pub fn costates(&self) -> Pair<[f64; N]> {
        Pair::new(self.y[1], self.y[3])
    }

    /// The optimal control of `who`.
    pub fn control(&self, who: Player) -> Control {
        self.controls[who.index()]
    }
}

impl<const N: usize> BackwardSolution<N> {
    /// Both players' states at the start of the path (t_f - duration): the start of the
    /// game, from which a forward engagement flies.
    pub fn start_states(&self) -> Pair<[f64; N]> {
        self.start.states()
    }
}

/// How well the path keeps the invariants of the necessary conditions.
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize)]
pub struct Invariants {
    /// max |H| over the recorded steps (H = 0, Eq. 4-57).
    pub hamiltonian_max_abs: f64,
    /// max |H_P(t) - H_P(t_f)| / max(|H_P(t_f)|, 1) (H_P constant, Appendix A).
    pub pursuer_hamiltonian_drift: f64,
    /// max |H_E(t) - H_E(t_f)| / max(|H_E(t_f)|, 1).
    pub evader_hamiltonian_drift: f64,
}

/// A backward minimax path.
#[derive(Debug, Clone, PartialEq)]
pub struct BackwardSolution<const N: usize> {
    /// The recorded points, from t_f backwards (see [`Record`]).
    pub samples: Vec<Sample<N>>,
    /// The point at t_f.
    pub terminal: Sample<N>,
    /// The point where integration ended (t = -duration): the start of the game.
    pub start: Sample<N>,
    /// The duration actually integrated, s.
    pub duration: f64,
    /// Why it ended.
    pub stop: Stop,
    /// Invariants along the path.
    pub invariants: Invariants,
    /// Integrator counters.
    pub stats: ode::Stats,
    /// The time (t - t_f) at which the path first passed inside the capture sphere, if it
    /// did. Beyond that point (further back in time) the path is no solution of the game.
    pub entered_capture_sphere: Option<f64>,
}

/// A backward problem: a model, a terminal state, a duration and how to integrate.
#[derive(Debug, Clone)]
pub struct BackwardProblem<M, const N: usize> {
    model: M,
    terminal: TerminalState,
    capture_radius: f64,
    duration: f64,
    options: BackwardOptions,
    y0: Augmented<N>,
}

impl<M: Model<N>, const N: usize> BackwardProblem<M, N> {
    /// Validates everything and builds the terminal augmented state. Errors: a terminal state
    /// off the sphere, not closing (Eq. 4-94), outside the model's domain or the limits, with
    /// singular terminal controls, and bad durations or options.
    pub fn new(
        model: M,
        terminal: TerminalState,
        capture_radius: f64,
        duration: f64,
        options: BackwardOptions,
    ) -> Result<Self, Error> {
        positive("duration", duration)?;
        options.ode.validate()?;
        crate::solve::limits::check_tolerances(&options.ode)?;
        options.limits.validate()?;
        if let Record::Every(dt) = options.record {
            positive("sample_dt", dt)?;
            let n = duration / dt;
            if n > MAX_SAMPLES {
                use crate::error::num;
                return Err(Error::field(
                    "sample_dt",
                    format!(
                        "duration / sample_dt = {} s / {} s = {} samples, more than \
                         {MAX_SAMPLES:e}; use a larger sample_dt or a shorter duration",
                        num(duration),
                        num(dt),
                        num(n.ceil())
                    ),
                ));
            }
        }
        let mut y0 = [[0.0; N]; 4];
        for who in Player::BOTH {
            y0[2 * who.index()] = model.state(who, terminal.flight(who), who.name())?;
        }
        terminal.check_on_sphere(capture_radius)?;
        let lam = terminal.position_costates()?;
        for who in Player::BOTH {
            let i = who.index();
            y0[2 * i + 1][..3].copy_from_slice(&lam[i]);
            let margins = domain_margins(&model, who, &y0[2 * i], &options.limits);
            for (m, field) in margins.iter().zip(LIMIT_FIELDS) {
                if *m <= 0.0 {
                    return Err(Error::field(
                        format!("{}.{field}", who.name()),
                        format!("the terminal state is outside limits.{field}"),
                    ));
                }
            }
            if model
                .optimal_control_limit(who, &y0[2 * i], &y0[2 * i + 1])
                .is_none()
            {
                return Err(Error::SingularTerminal { player: who });
            }
        }
        Ok(BackwardProblem {
            model,
            terminal,
            capture_radius,
            duration,
            options,
            y0,
        })
    }

    /// The model.
    pub fn model(&self) -> &M {
        &self.model
    }

    /// The terminal state.
    pub fn terminal(&self) -> &TerminalState {
        &self.terminal
    }

    /// The augmented state at t_f.
    pub fn terminal_augmented(&self) -> &Augmented<N> {
        &self.y0
    }

    /// The requested duration.
    pub fn duration(&self) -> f64 {
        self.duration
    }

    /// The options.
    pub fn options(&self) -> &BackwardOptions {
        &self.options
    }

    /// The capture radius R.
    pub fn capture_radius(&self) -> f64 {
        self.capture_radius
    }

    /// Integrates backward ([`solve`]) and keeps the problem with its solution.
    pub fn solve(&self) -> Solved<Self, BackwardSolution<N>> {
        Solved::new(self.clone(), solve(self))
    }
}

/// The state-costate system of Ch. IV-VI with the optimal controls substituted.
#[derive(Debug, Clone, Copy)]
pub struct MinimaxSystem<'a, M, const N: usize> {
    model: &'a M,
    /// Per player: the branch of the control law held fixed during integration (Some(true)
    /// saturated, Some(false) interior), or None to use the law as it is.
    branch: [Option<bool>; 2],
}

impl<'a, M, const N: usize> MinimaxSystem<'a, M, N> {
    /// The system of `model`.
    pub fn new(model: &'a M) -> Self {
        MinimaxSystem {
            model,
            branch: [None, None],
        }
    }
}

impl<M: Model<N>, const N: usize> MinimaxSystem<'_, M, N> {
    /// Both players' optimal controls at `y` (limits at t_f; the default control where even
    /// the limit is undefined).
    #[inline]
    pub fn controls(&self, y: &Augmented<N>) -> [M::Control; 2] {
        let m = self.model;
        Player::BOTH.map(|who| {
            let i = who.index();
            let (x, lam) = (&y[2 * i], &y[2 * i + 1]);
            let at_tf = lam[m.control_costates()].iter().all(|&l| l == 0.0);
            match self.branch[i] {
                Some(sat) if !at_tf => m.optimal_control_on_branch(who, x, lam, sat),
                _ => m.optimal_control_limit(who, x, lam),
            }
            .unwrap_or_default()
        })
    }

    /// H_P and H_E at `y` under the optimal controls (the fused right-hand side; cheaper
    /// than [`MinimaxSystem::sample`], which also forms the controls for output).
    #[inline]
    pub fn hamiltonian_parts(&self, y: &Augmented<N>) -> (f64, f64) {
        let part = |who: Player| {
            let i = who.index();
            let (f, _) = self
                .model
                .minimax_rates(who, &y[2 * i], &y[2 * i + 1], None);
            f.iter().zip(&y[2 * i + 1]).map(|(a, b)| a * b).sum::<f64>()
        };
        (part(Player::Pursuer), part(Player::Evader))
    }

    /// The full sample at (t, y).
    pub fn sample(&self, t: f64, y: &Augmented<N>) -> Sample<N> {
        let u = self.controls(y);
        let m = self.model;
        Sample {
            t,
            y: *y,
            controls: [u[0].into(), u[1].into()],
            h_p: m.hamiltonian(Player::Pursuer, &y[0], &y[1], &u[0]),
            h_e: m.hamiltonian(Player::Evader, &y[2], &y[3], &u[1]),
        }
    }
}

impl<M: Model<N>, const N: usize> OdeSystem<Augmented<N>> for MinimaxSystem<'_, M, N> {
    #[inline]
    fn rhs(&mut self, _t: f64, y: &Augmented<N>, dy: &mut Augmented<N>) {
        for who in Player::BOTH {
            let i = who.index();
            let (f, l) = self
                .model
                .minimax_rates(who, &y[2 * i], &y[2 * i + 1], self.branch[i]);
            dy[2 * i] = f;
            dy[2 * i + 1] = l;
        }
    }
}

impl<M, const N: usize> Branched for MinimaxSystem<'_, M, N> {
    #[inline]
    fn branches(&mut self) -> &mut [Option<bool>; 2] {
        &mut self.branch
    }
}

/// Integrates the problem backward from t_f.
pub fn solve<M: Model<N>, const N: usize>(problem: &BackwardProblem<M, N>) -> BackwardSolution<N> {
    let model = &problem.model;
    let opts = &problem.options;
    let mut sys = MinimaxSystem::new(model);
    let y0 = problem.y0;
    let terminal = sys.sample(0.0, &y0);
    let r2 = problem.capture_radius * problem.capture_radius;
    let offset = capture_margin(&y0[0], &y0[2], r2);
    let watches = Watches {
        model,
        limits: opts.limits,
        capture: (!opts.through_capture_sphere).then_some((r2, offset)),
        at_cap: AtCap::IgnoreSwitches,
    };
    let mut inv = InvariantTracker::new(&terminal);
    let mut samples = Vec::new();
    let record = opts.record;
    if record != Record::Ends {
        samples.push(terminal);
    }
    let mut next_grid = 1usize;
    let sample_sys = MinimaxSystem::new(model);
    let mut entered = None;
    let mut prev_margin = 0.0;
    let mut last_good = (0.0, y0);
    let watch_entry = opts.through_capture_sphere;
    let mut on_step = |s: &mut StepView<'_, Augmented<N>, MinimaxSystem<'_, M, N>>,
                       _: &[Option<bool>; 2]| {
        let (t, y) = (s.t(), *s.y());
        last_good = (t, y);
        let (h_p, h_e) = sample_sys.hamiltonian_parts(&y);
        inv.add(h_p, h_e);
        if watch_entry && entered.is_none() {
            let margin = capture_margin(&y[0], &y[2], r2) - offset;
            if prev_margin > 0.0 && margin <= 0.0 {
                let g = |_t: f64, y: &Augmented<N>| capture_margin(&y[0], &y[2], r2) - offset;
                let (t_root, _) = s.locate_root(g, s.t_prev(), prev_margin, t, margin);
                entered = Some(t_root);
            }
            prev_margin = margin;
        }
        match record {
            Record::Ends => {}
            Record::Steps => samples.push(sample_sys.sample(t, &y)),
            Record::Every(dt) => {
                // Grid points -k dt inside the step just taken (t decreasing).
                loop {
                    let tg = -(next_grid as f64) * dt;
                    if tg < t {
                        break;
                    }
                    let yg = if tg == t { y } else { s.interpolate(tg) };
                    samples.push(sample_sys.sample(tg, &yg));
                    next_grid += 1;
                }
            }
        }
    };

    // Segment by segment, restarting at each control switch (solve/segments.rs).
    let result = segments::integrate(
        &watches,
        &mut sys,
        y0,
        problem.duration,
        &opts.ode,
        &mut on_step,
    );
    let (t_end, y_end, stop, stats) = match result {
        Ok(out) => {
            let stop = match out.end {
                End::Reached => Stop::Completed,
                End::Capture => {
                    entered = Some(out.t);
                    Stop::EnteredCaptureSphere
                }
                End::Domain { who, which } => match which {
                    0 => Stop::MaxSpeed { player: who },
                    1 => Stop::MinSpeed { player: who },
                    _ => Stop::VerticalFlight { player: who },
                },
                End::TooManySwitches => {
                    unreachable!("the backward solver ignores switches at the cap")
                }
            };
            (out.t, out.y, stop, out.stats)
        }
        Err((e, total)) => {
            let stop = match e {
                OdeError::NonFinite { .. } => Stop::NonFinite,
                other => Stop::IntegratorFailure {
                    message: other.to_string(),
                },
            };
            (last_good.0, last_good.1, stop, total)
        }
    };
    let start = sys.sample(t_end, &y_end);
    inv.add(start.h_p, start.h_e);
    match record {
        Record::Ends => samples.extend([terminal, start]),
        _ => {
            if samples.last().map(|s| s.t) != Some(t_end) {
                samples.push(start);
            }
        }
    }
    BackwardSolution {
        samples,
        terminal,
        start,
        duration: -t_end,
        stop,
        invariants: inv.result(),
        stats,
        entered_capture_sphere: entered,
    }
}

struct InvariantTracker {
    h_p0: f64,
    h_e0: f64,
    out: Invariants,
}

impl InvariantTracker {
    fn new<const N: usize>(terminal: &Sample<N>) -> Self {
        InvariantTracker {
            h_p0: terminal.h_p,
            h_e0: terminal.h_e,
            out: Invariants {
                hamiltonian_max_abs: terminal.hamiltonian().abs(),
                ..Invariants::default()
            },
        }
    }

    fn add(&mut self, h_p: f64, h_e: f64) {
        let o = &mut self.out;
        o.hamiltonian_max_abs = o.hamiltonian_max_abs.max((1.0 + h_p + h_e).abs());
        o.pursuer_hamiltonian_drift = o
            .pursuer_hamiltonian_drift
            .max((h_p - self.h_p0).abs() / self.h_p0.abs().max(1.0));
        o.evader_hamiltonian_drift = o
            .evader_hamiltonian_drift
            .max((h_e - self.h_e0).abs() / self.h_e0.abs().max(1.0));
    }

    fn result(&self) -> Invariants {
        self.out
    }
}
