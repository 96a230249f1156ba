//! Engagement envelopes (issue 16): the standard model's Value under optimal play over a
//! two-dimensional slice of starts, by continuation of the field of extremals across a grid.
//!
//! # The slice
//!
//! The pursuer starts at the origin with speed V_P, flight-path angle gamma_P and heading
//! chi_P = 0; the evader at (x, y, dz) relative to it, with V_E, gamma_E and heading chi_E.
//! x and y run over a grid ([`Axis`]); everything else is fixed. Cell `k` is
//! (x_i, y_j) with k = j n_x + i (x fastest).
//!
//! # The Value at a start
//!
//! The fold-free open-loop minimax extremal through the start (S1..S7, T; the boundary-value
//! problem of [`crate::solve::shoot`], the saddle-point rule [`SADDLE_RULE`]). It is found
//! by a sweep front, in deterministic waves:
//!
//! 1. **Seeds.** The cold solve ([`Shooter::search`], as [`Shooter::solve`]) at the cells of
//!    a coarse lattice, every [`EnvelopeOptions::seed_stride`]-th index of each axis counted
//!    from both ends (so the lattice is mirror-symmetric), where capture within max_time is
//!    expected: the vectogram Value is at most max_time or a comparison law captures (a
//!    failed cold solve costs a hundred successful warm ones).
//! 2. **Warm waves.** Every unsolved cell next to (8-neighbourhood) a cell solved in the
//!    previous wave is solved from its solved neighbours, in a fixed order: Newton from the
//!    neighbour's (S, T), then natural continuation in the target along the straight line
//!    from the neighbour's start to its own ([`crate::solve::shoot::continuation::natural`]).
//!    An answer is taken only if its field has no fold (the sign of det d(start)/d(S, t)
//!    is kept along it, [`Shooter::count_folds`]), as `solve` takes it.
//! 3. **Cold where continuation fails.** When the waves stop, the cells whose warm attempts
//!    all failed, from a neighbour whose Value is at most max_time, are cold-solved; each
//!    success starts new waves. (Next to `late` cells only, a failed cold solve would cost
//!    the most and decide no class within max_time: those cells go to play first.)
//! 4. **Play.** Every unsolved start is played ([`crate::solve::engage`]): each pursuer law of
//!    [`EnvelopeOptions::laws`] (and `optimal`) against each evader law of the same set; a
//!    pursuer law captures when it captures within `max_time` against every evader law (the
//!    evader's best law among them). Where some law captures and no cold solve was made yet,
//!    the cold solve is made (a start the front never reached), and its successes start new
//!    waves.
//!
//! Each wave, each batch of cold solves and each batch of plays is a list of independent
//! items mapped in input order (on rayon with the `parallel` feature), and
//! what enters a wave depends only on the results of earlier ones: the map is the same
//! whatever the number of threads.
//!
//! # Classes
//!
//! - `captured`: an extremal with T <= max_time; T is the Value.
//! - `late`: an extremal with T > max_time (optimal play captures, after max_time).
//! - `inside`: the start is inside (or on) the capture sphere.
//! - `not_captured`: no extremal, and no pursuer law played captures within max_time against
//!   the evader's best law. Evidence of escape found by play, not a proof.
//! - `undetermined`: no extremal although some pursuer law captures: the solver's own gap,
//!   with its reason.
//!
//! # Comparisons
//!
//! Every start also carries each law's capture time when both sides fly it, and the vectogram
//! model's closed-form Value (the time-to-go of Eq. 6-95 with F = k_D V^2 C_Lmax of each
//! aircraft at its start speed, Eq. 7-6, as the pseudo law takes it).
//!
//! # Verification
//!
//! At a seeded random subsample of captured starts ([`verify`]): the listed S1..S7 integrated
//! backward for T seconds by the independent backward solver ([`crate::solve::backward`])
//! land on the grid start in the frame-free quantities (range, relative bearing and
//! elevation, speeds, flight-path angles, relative heading); the cold solve from the start
//! gives the same extremal; optimal-vs-optimal play captures at the Value; the pseudo
//! pursuer does not capture the optimal evader sooner, and the optimal pursuer does not
//! capture the pseudo evader later.

use std::time::Instant;

use serde::Serialize;

use super::map;
use crate::error::{finite, positive, Error};
use crate::game::TerminalParams;
use crate::geom::wrap_angle;
use crate::model::{Model, Standard};
use crate::quartic::time_to_go;
use crate::registry;
use crate::rng;
use crate::solve::backward::{self, BackwardOptions, BackwardProblem, Record, Stop};
use crate::solve::engage::{self, EngageOptions, EngageProblem};
use crate::solve::optimal::Optimal;
use crate::solve::shoot::continuation::{self, NaturalOptions};
use crate::solve::shoot::newton;
use crate::solve::shoot::search::TargetLine;
use crate::solve::shoot::termination::Meter;
use crate::solve::shoot::{
    invariants, saddle_index, Budget, ShootOptions, Shooter, SolveError, Target, NX, SADDLE_RULE,
};
use crate::{GameParams, Player};

/// Most points on one axis.
pub const MAX_AXIS: usize = 1001;
/// Most cells of a slice.
pub const MAX_CELLS: usize = 250_000;
/// Most comparison laws.
pub const MAX_LAWS: usize = 8;
/// Most verified starts.
pub const MAX_VERIFY: usize = 1000;
/// Newton iterations from a neighbour's solution.
pub const WARM_ITERATIONS: usize = 12;
/// The bound on one warm attempt (Newton, then continuation in the target).
pub const WARM_BUDGET: Budget = Budget {
    max_iterations: 60,
    max_evaluations: 1500,
};
/// The allowance of the cold solves' Newton homotopy (and branch switching) in an envelope
/// (a fifth of [`ShootOptions::default`]'s): most of a failed cold solve's cost, and failed
/// cold solves along the capture boundary are most of an envelope's.
pub const COLD_BRANCH_BUDGET: Budget = Budget {
    max_iterations: 300,
    max_evaluations: 4000,
};
/// The solver options of `optimal` in the evidence of play (`base` with the budgets below), where no extremal was found
/// from the start: its cold solves (at the start and every 0.5 s after a failed update,
/// [`Optimal::COLD_RETRY`]) bounded to 40 iterations without the homotopy, so that a play
/// costs about as much as a few failed warm attempts, not dozens of full cold solves.
pub fn evidence_shoot(base: &ShootOptions) -> ShootOptions {
    ShootOptions {
        budget: Budget {
            max_iterations: 40,
            max_evaluations: 1500,
        },
        branch_budget: Budget {
            max_iterations: 1,
            max_evaluations: 1,
        },
        deadline: None,
        verify: false,
        folds: false,
        ..*base
    }
}
/// Tolerance of the verification's backward landing, relative (angles: absolute in rad
/// where below 1).
pub const LANDING_TOL: f64 = 1e-6;
/// Tolerance of the verification's plays, s.
pub const PLAY_TOL: f64 = 0.02;
/// S1..S7 and T within this: the same extremal (S4, S7 modulo 2 pi).
pub const SAME_TOL: f64 = 1e-6;

/// One axis of the grid: `n` points from `min` to `max`, ft.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Axis {
    /// First point, ft.
    pub min: f64,
    /// Last point, ft.
    pub max: f64,
    /// Number of points (1..=[`MAX_AXIS`]).
    pub n: usize,
}

impl Axis {
    /// Point `i`.
    pub fn at(&self, i: usize) -> f64 {
        if self.n <= 1 {
            self.min
        } else {
            self.min + (self.max - self.min) * (i as f64) / ((self.n - 1) as f64)
        }
    }

    fn validate(&self, name: &str) -> Result<(), Error> {
        finite(&format!("{name}.min"), self.min)?;
        finite(&format!("{name}.max"), self.max)?;
        if self.n == 0 || self.n > MAX_AXIS {
            return Err(Error::field(
                format!("{name}.n"),
                format!("must be 1..={MAX_AXIS}, got {}", self.n),
            ));
        }
        if self.n > 1 && self.max <= self.min {
            return Err(Error::field(
                format!("{name}.max"),
                format!("must exceed {name}.min = {} ft when {name}.n > 1", self.min),
            ));
        }
        Ok(())
    }
}

/// The pursuer's start: at the origin, heading chi = 0.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct PursuerStart {
    /// Speed, ft/s.
    pub v: f64,
    /// Flight-path angle, rad.
    pub gamma: f64,
}

/// The evader's start apart from its horizontal position.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct EvaderStart {
    /// Speed, ft/s.
    pub v: f64,
    /// Flight-path angle, rad.
    pub gamma: f64,
    /// Heading, rad (from the x axis towards the y axis).
    pub chi: f64,
    /// Height above the pursuer, ft.
    pub dz: f64,
}

/// How the envelope is computed.
#[derive(Debug, Clone, PartialEq)]
pub struct EnvelopeOptions {
    /// The shooting solver's options (of the cold solves; the warm attempts use the same
    /// tolerances without verification, the folds counted). Default: as
    /// [`ShootOptions::default`] with the branch allowance [`COLD_BRANCH_BUDGET`].
    pub shoot: ShootOptions,
    /// The plays' update interval, integrator and limits (`max_time` is the envelope's).
    pub play: EngageOptions,
    /// The comparison laws (standard-model laws of [`crate::registry`]), played from every
    /// start with both sides on the law, and in the evidence of play.
    pub laws: Vec<String>,
    /// Whether `optimal` is in the evidence of play, re-solving with [`evidence_shoot`]
    /// (default false: even so it is the costliest law, seconds per play where no extremal
    /// exists).
    pub play_optimal: bool,
    /// The cold-solved seed lattice: every `seed_stride`-th index of each axis from both
    /// ends (at least 1).
    pub seed_stride: usize,
    /// Captured starts verified ([`verify`]).
    pub verify_samples: usize,
    /// Seed of the verification's subsample ([`crate::rng`]).
    pub seed: u64,
}

impl Default for EnvelopeOptions {
    fn default() -> Self {
        EnvelopeOptions {
            shoot: ShootOptions {
                branch_budget: COLD_BRANCH_BUDGET,
                ..ShootOptions::default()
            },
            play: EngageOptions {
                dt: 0.05,
                ..EngageOptions::default()
            },
            laws: vec!["pseudo".to_string(), "pure-pursuit".to_string()],
            play_optimal: false,
            seed_stride: 10,
            verify_samples: 20,
            seed: 1971,
        }
    }
}

/// An envelope problem, validated: the game, the slice and the options.
#[derive(Debug, Clone)]
pub struct EnvelopeProblem {
    params: GameParams,
    pursuer: PursuerStart,
    evader: EvaderStart,
    x: Axis,
    y: Axis,
    max_time: f64,
    options: EnvelopeOptions,
    model: Standard,
    /// The cold solver (the options as given).
    cold: Shooter,
    /// The warm solver (no verification; folds counted separately).
    warm: Shooter,
}

impl EnvelopeProblem {
    /// Validates everything before any work: fields are named as in the scenario's
    /// `[envelope]` table (`envelope.x.n`, `envelope.evader.v`, `envelope.laws[1]`, ...).
    pub fn new(
        params: GameParams,
        pursuer: PursuerStart,
        evader: EvaderStart,
        x: Axis,
        y: Axis,
        max_time: f64,
        options: EnvelopeOptions,
    ) -> Result<Self, Error> {
        params.validate()?;
        let model = Standard::new(&params);
        let lim = options.shoot.limits;
        lim.validate()?;
        for (who, v, gamma) in [
            ("pursuer", pursuer.v, pursuer.gamma),
            ("evader", evader.v, evader.gamma),
        ] {
            positive(&format!("envelope.{who}.v"), v)?;
            if v <= lim.min_speed || v >= lim.max_speed {
                return Err(Error::field(
                    format!("envelope.{who}.v"),
                    format!(
                        "must be inside the domain limits ({}, {}) ft/s, got {v}",
                        lim.min_speed, lim.max_speed
                    ),
                ));
            }
            finite(&format!("envelope.{who}.gamma"), gamma)?;
            if gamma.abs() >= lim.max_abs_gamma {
                return Err(Error::field(
                    format!("envelope.{who}.gamma"),
                    format!(
                        "|gamma| must be below limits.max_abs_gamma = {} rad, got {gamma}",
                        lim.max_abs_gamma
                    ),
                ));
            }
        }
        finite("envelope.evader.chi", evader.chi)?;
        finite("envelope.evader.dz", evader.dz)?;
        x.validate("envelope.x")?;
        y.validate("envelope.y")?;
        if x.n * y.n > MAX_CELLS {
            return Err(Error::field(
                "envelope.y.n",
                format!(
                    "the grid has {} x {} = {} cells, more than {MAX_CELLS}",
                    x.n,
                    y.n,
                    x.n * y.n
                ),
            ));
        }
        positive("envelope.max_time", max_time)?;
        if max_time > 600.0 {
            return Err(Error::field(
                "envelope.max_time",
                format!("must be at most 600 s, got {max_time}"),
            ));
        }
        if options.laws.len() > MAX_LAWS {
            return Err(Error::field(
                "envelope.laws",
                format!("at most {MAX_LAWS} laws, got {}", options.laws.len()),
            ));
        }
        for (k, name) in options.laws.iter().enumerate() {
            let field = format!("envelope.laws[{k}]");
            registry::standard_law(name, &field)?;
            if options.laws[..k].contains(name) {
                return Err(Error::field(field, format!("'{name}' is listed twice")));
            }
        }
        if options.seed_stride == 0 {
            return Err(Error::field("envelope.seed_stride", "must be at least 1"));
        }
        if options.verify_samples > MAX_VERIFY {
            return Err(Error::field(
                "envelope.verify_samples",
                format!(
                    "must be at most {MAX_VERIFY}, got {}",
                    options.verify_samples
                ),
            ));
        }
        options.play.ode.validate()?;
        positive("engage.dt", options.play.dt)?;
        let cold = Shooter::new(model.clone(), params.capture_radius, options.shoot)?;
        let mut w = options.shoot;
        w.verify = false;
        w.folds = false;
        w.deadline = None;
        let warm = Shooter::new(model.clone(), params.capture_radius, w)?;
        Ok(EnvelopeProblem {
            params,
            pursuer,
            evader,
            x,
            y,
            max_time,
            options,
            model,
            cold,
            warm,
        })
    }

    /// The game's parameters.
    pub fn params(&self) -> &GameParams {
        &self.params
    }
    /// The pursuer's start.
    pub fn pursuer(&self) -> &PursuerStart {
        &self.pursuer
    }
    /// The evader's start apart from its position.
    pub fn evader(&self) -> &EvaderStart {
        &self.evader
    }
    /// The x axis.
    pub fn x(&self) -> &Axis {
        &self.x
    }
    /// The y axis.
    pub fn y(&self) -> &Axis {
        &self.y
    }
    /// The longest engagement, s.
    pub fn max_time(&self) -> f64 {
        self.max_time
    }
    /// The options.
    pub fn options(&self) -> &EnvelopeOptions {
        &self.options
    }
    /// The model.
    pub fn model(&self) -> &Standard {
        &self.model
    }
    /// Number of cells.
    pub fn cells(&self) -> usize {
        self.x.n * self.y.n
    }

    /// (x, y) of cell `k`, ft.
    pub fn position(&self, k: usize) -> (f64, f64) {
        (self.x.at(k % self.x.n), self.y.at(k / self.x.n))
    }

    /// `[x_P, x_E]` of cell `k` (standard-model states).
    pub fn states(&self, k: usize) -> [[f64; 6]; 2] {
        let (x, y) = self.position(k);
        [
            [0.0, 0.0, 0.0, self.pursuer.v, self.pursuer.gamma, 0.0],
            [
                x,
                y,
                self.evader.dz,
                self.evader.v,
                self.evader.gamma,
                self.evader.chi,
            ],
        ]
    }

    /// The same problem mirrored in y: the evader's heading negated and the y axis
    /// reflected (a start (x, y) of one is (x, -y) of the other).
    pub fn mirrored(&self) -> Self {
        let mut m = self.clone();
        m.evader.chi = -self.evader.chi;
        m.y = Axis {
            min: -self.y.max,
            max: -self.y.min,
            n: self.y.n,
        };
        m
    }

    /// The envelope.
    pub fn solve(&self) -> EnvelopeSolution {
        solve(self)
    }
}

/// The class of a start (module docs).
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord, Hash, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum Class {
    /// An extremal with T <= max_time.
    Captured,
    /// An extremal with T > max_time.
    Late,
    /// The start is inside the capture sphere.
    Inside,
    /// No extremal, and no law played captures (evidence by play).
    NotCaptured,
    /// No extremal although some law captures.
    Undetermined,
}

impl Class {
    /// Every class, in the order of the summary.
    pub const ALL: [Class; 5] = [
        Class::Captured,
        Class::Late,
        Class::Inside,
        Class::NotCaptured,
        Class::Undetermined,
    ];

    /// snake_case name.
    pub fn name(self) -> &'static str {
        match self {
            Class::Captured => "captured",
            Class::Late => "late",
            Class::Inside => "inside",
            Class::NotCaptured => "not_captured",
            Class::Undetermined => "undetermined",
        }
    }
}

/// How a start's extremal was found.
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord, Hash, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum CellMethod {
    /// The cold solve at a seed of the lattice.
    Seed,
    /// Newton from a solved neighbour's (S, T).
    Warm,
    /// Continuation in the target from a solved neighbour.
    Continuation,
    /// The cold solve where the warm attempts failed.
    Cold,
    /// The cold solve at a start the front had not reached, where a law captured.
    ColdAfterPlay,
}

impl CellMethod {
    /// Every method, in the order of the summary.
    pub const ALL: [CellMethod; 5] = [
        CellMethod::Seed,
        CellMethod::Warm,
        CellMethod::Continuation,
        CellMethod::Cold,
        CellMethod::ColdAfterPlay,
    ];

    /// snake_case name.
    pub fn name(self) -> &'static str {
        match self {
            CellMethod::Seed => "seed",
            CellMethod::Warm => "warm",
            CellMethod::Continuation => "continuation",
            CellMethod::Cold => "cold",
            CellMethod::ColdAfterPlay => "cold_after_play",
        }
    }
}

/// A start's extremal.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct CellExtremal {
    /// S1..S7.
    pub terminal: [f64; 7],
    /// T, s: the Value.
    pub value: f64,
    /// Folds along it (0: the rule takes only fold-free extremals).
    pub folds: usize,
    /// How it was found.
    pub method: CellMethod,
    /// The wave that found it (0: a cold solve).
    pub wave: usize,
    /// The scaled residual.
    pub residual: f64,
}

impl CellExtremal {
    /// `[S1..S7, T]`.
    pub fn unknowns(&self) -> [f64; NX] {
        let s = self.terminal;
        [s[0], s[1], s[2], s[3], s[4], s[5], s[6], self.value]
    }
}

/// The evidence of play at a start without an extremal.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Evidence {
    /// The first pursuer law that captured against every evader law, and its longest
    /// capture time among them, s.
    pub capturing: Option<(String, f64)>,
    /// For each pursuer law played, the first evader law that kept it from capturing
    /// within max_time (None: it captured against all).
    pub escapes: Vec<(String, Option<String>)>,
}

/// One start of the slice.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Cell {
    /// x of the evader relative to the pursuer, ft.
    pub x: f64,
    /// y, ft.
    pub y: f64,
    /// The class.
    pub class: Class,
    /// The extremal, where found.
    pub extremal: Option<CellExtremal>,
    /// Why no extremal: the cold solve's reason ([`SolveError::reason`], or
    /// `only_extremals_with_folds`), or `not_cold_solved` where it was not tried.
    pub reason: Option<String>,
    /// The evidence of play, where no extremal was found.
    pub evidence: Option<Evidence>,
    /// Each comparison law's capture time with both sides on it, s (None: no capture
    /// within max_time).
    pub laws: Vec<Option<f64>>,
    /// The vectogram model's closed-form Value from the start (Eq. 6-95, F = k_D V^2
    /// C_Lmax at the start speeds), s.
    pub vectogram: Option<f64>,
}

impl Cell {
    /// The Value, where an extremal was found.
    pub fn value(&self) -> Option<f64> {
        self.extremal.map(|e| e.value)
    }
}

/// One verified start.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Check {
    /// The cell.
    pub cell: usize,
    /// Largest relative difference of the frame-free quantities between the backward
    /// integration's start and the grid start (angles absolute where below 1 rad).
    pub landing: f64,
    /// Whether the backward integration completed.
    pub landed: bool,
    /// Whether the cold solve from the start gave the same extremal.
    pub cold_same: bool,
    /// The cold solve's T, s.
    pub cold_value: Option<f64>,
    /// Optimal vs optimal capture time, s.
    pub optimal: Option<f64>,
    /// Pseudo pursuer vs optimal evader capture time, s.
    pub pseudo_pursuer: Option<f64>,
    /// Optimal pursuer vs pseudo evader capture time, s.
    pub pseudo_evader: Option<f64>,
}

impl Check {
    /// Optimal-vs-optimal play captures at the Value within [`PLAY_TOL`].
    pub fn optimal_ok(&self, value: f64) -> bool {
        self.optimal.is_some_and(|t| (t - value).abs() <= PLAY_TOL)
    }
    /// The pseudo pursuer does not capture the optimal evader sooner than the Value.
    pub fn pseudo_pursuer_ok(&self, value: f64) -> bool {
        self.pseudo_pursuer.is_none_or(|t| t >= value - PLAY_TOL)
    }
    /// The optimal pursuer captures the pseudo evader no later than the Value.
    pub fn pseudo_evader_ok(&self, value: f64) -> bool {
        self.pseudo_evader.is_some_and(|t| t <= value + PLAY_TOL)
    }
}

/// The verification of an envelope ([`verify`]).
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Verification {
    /// The seed of the subsample.
    pub seed: u64,
    /// The checks, in cell order.
    pub checks: Vec<Check>,
    /// The largest landing difference.
    pub max_landing: f64,
    /// Checks whose landing is within [`LANDING_TOL`].
    pub landed_within_tol: usize,
    /// Checks whose cold solve gave the same extremal.
    pub cold_same: usize,
    /// Checks passing [`Check::optimal_ok`].
    pub optimal_ok: usize,
    /// Checks passing [`Check::pseudo_pursuer_ok`].
    pub pseudo_pursuer_ok: usize,
    /// Checks passing [`Check::pseudo_evader_ok`].
    pub pseudo_evader_ok: usize,
}

/// Wall-clock times of the phases, s (not part of the results).
#[derive(Debug, Clone, Copy, Default, PartialEq, Serialize)]
pub struct Timings {
    /// Seeds, warm waves and cold solves (the Value).
    pub value: f64,
    /// The plays of the evidence (and the cold solves they trigger).
    pub evidence: f64,
    /// The comparison laws' plays and the vectogram Value.
    pub comparison: f64,
}

/// Counts of the work done.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq, Serialize)]
pub struct Work {
    /// Cold solves.
    pub cold_solves: usize,
    /// Warm attempts (one per donor tried).
    pub warm_attempts: usize,
    /// Warm waves.
    pub waves: usize,
    /// Plays of the evidence.
    pub plays: usize,
}

/// The envelope.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct EnvelopeSolution {
    /// Every start, in cell order.
    pub cells: Vec<Cell>,
    /// The comparison laws, in the order of [`Cell::laws`].
    pub laws: Vec<String>,
    /// The pursuer laws of the evidence of play (also its evader laws).
    pub evidence_laws: Vec<String>,
    /// The saddle-point rule.
    pub rule: &'static str,
    /// The work done.
    pub work: Work,
    /// Timings (not part of the results).
    #[serde(skip)]
    pub timings: Timings,
}

impl EnvelopeSolution {
    /// Number of cells of `class`.
    pub fn count(&self, class: Class) -> usize {
        self.cells.iter().filter(|c| c.class == class).count()
    }

    /// The share of `class` among all cells.
    pub fn share(&self, class: Class) -> f64 {
        self.count(class) as f64 / self.cells.len().max(1) as f64
    }

    /// Number of extremals found by `method`.
    pub fn method_count(&self, method: CellMethod) -> usize {
        self.cells
            .iter()
            .filter(|c| c.extremal.is_some_and(|e| e.method == method))
            .count()
    }
}

/// A cell of a wave and its donors: (bit of the neighbour, its cell, its extremal).
type WarmJob = (usize, Vec<(usize, usize, CellExtremal)>);

/// What a warm or cold attempt at one cell gave.
#[derive(Debug, Clone)]
enum Attempt {
    Found(CellExtremal),
    Failed(String),
}

impl EnvelopeProblem {
    fn target(&self, k: usize) -> Target {
        let s = self.states(k);
        Target::new(&s[0], &s[1])
    }

    fn is_inside(&self, k: usize) -> bool {
        self.target(k).range() <= self.params.capture_radius
    }

    /// The cold solve at cell `k`, by the rule of [`Shooter::solve`].
    fn cold_at(&self, k: usize, method: CellMethod) -> Attempt {
        match self.cold.search(&self.states(k), false) {
            Ok(found) => match saddle_index(&found.extremals) {
                Some(i) => {
                    let e = &found.extremals[i];
                    Attempt::Found(CellExtremal {
                        terminal: e.terminal.to_array(),
                        value: e.duration,
                        folds: e.folds.unwrap_or(0),
                        method,
                        wave: 0,
                        residual: e.residual,
                    })
                }
                None => Attempt::Failed("only_extremals_with_folds".to_string()),
            },
            Err(e) => Attempt::Failed(e.reason().to_string()),
        }
    }

    /// A warm attempt at cell `k` from a neighbour's extremal `from` (solved at cell `d`).
    fn warm_at(
        &self,
        k: usize,
        d: usize,
        from: &CellExtremal,
        wave: usize,
    ) -> Option<CellExtremal> {
        let target = self.target(k);
        let sh = &self.warm;
        let mut meter = Meter::new(WARM_BUDGET, None);
        let x0 = from.unknowns();
        let opts = sh.newton(WARM_ITERATIONS);
        let (s, method) = match newton::solve(&sh.at(&target), &x0, &opts, &mut meter) {
            Ok(s) => (s, CellMethod::Warm),
            Err(_) => {
                let q0 = self.target(d).q;
                let mut dq = [0.0; NX];
                for k in 0..NX {
                    dq[k] = target.q[k] - q0[k];
                }
                dq[7] = wrap_angle(dq[7]);
                let family = TargetLine {
                    shooter: sh,
                    target,
                    q0,
                    dq,
                };
                let s = continuation::natural(
                    &family,
                    &x0,
                    &opts,
                    &NaturalOptions::default(),
                    &mut meter,
                )
                .ok()?;
                (s, CellMethod::Continuation)
            }
        };
        let folds = self.cold.count_folds(&s.x)?;
        (folds == 0).then(|| CellExtremal {
            terminal: core::array::from_fn(|j| s.x[j]),
            value: s.x[7],
            folds,
            method,
            wave,
            residual: s.residual,
        })
    }

    /// The 8 neighbours of cell `k`, in a fixed order.
    fn neighbours(&self, k: usize) -> impl Iterator<Item = usize> + '_ {
        let (nx, ny) = (self.x.n as isize, self.y.n as isize);
        let (i, j) = ((k % self.x.n) as isize, (k / self.x.n) as isize);
        const D: [(isize, isize); 8] = [
            (-1, 0),
            (1, 0),
            (0, -1),
            (0, 1),
            (-1, -1),
            (1, -1),
            (-1, 1),
            (1, 1),
        ];
        D.iter().filter_map(move |(di, dj)| {
            let (a, b) = (i + di, j + dj);
            (a >= 0 && a < nx && b >= 0 && b < ny).then_some((b * nx + a) as usize)
        })
    }

    /// The seed lattice of one axis: every `s`-th index from both ends.
    fn lattice(n: usize, s: usize) -> Vec<usize> {
        let mut v: Vec<usize> = (0..n)
            .step_by(s)
            .chain((0..n).step_by(s).map(|i| n - 1 - i))
            .collect();
        v.sort_unstable();
        v.dedup();
        v
    }

    /// Plays `[pursuer, evader]` laws from cell `k` until capture or max_time; with `cheap`,
    /// `optimal` re-solves with [`evidence_shoot`].
    fn play(&self, k: usize, laws: [&str; 2], cheap: bool) -> Option<f64> {
        let opts = EngageOptions {
            max_time: self.max_time,
            ..self.options.play
        };
        let ep = EngageProblem::from_states(
            self.model.clone(),
            self.states(k),
            self.params.capture_radius,
            opts,
        )
        .ok()?;
        let law = |name: &str, field: &str| -> Option<registry::Law<Standard, 6>> {
            if name == "optimal" && cheap {
                Some(Box::new(Optimal::with_options(evidence_shoot(
                    &self.options.shoot,
                ))))
            } else {
                registry::standard_law(name, field).ok()
            }
        };
        let mut p = law(laws[0], "pursuer")?;
        let mut e = law(laws[1], "evader")?;
        engage::simulate(&ep, p.as_mut(), e.as_mut())
            .capture_time
            .filter(|t| *t <= self.max_time)
    }

    /// The vectogram Value from cell `k` (Eq. 6-95 with F = k_D V^2 C_Lmax, Eq. 7-6).
    fn vectogram_value(&self, k: usize) -> Option<f64> {
        let [xp, xe] = self.states(k);
        let kp = self.model.kinematics(Player::Pursuer, &xp);
        let ke = self.model.kinematics(Player::Evader, &xe);
        let r = crate::geom::sub(&ke.pos, &kp.pos);
        let v = crate::geom::sub(&ke.vel, &kp.vel);
        let d =
            self.model.max_force(Player::Pursuer, &xp) - self.model.max_force(Player::Evader, &xe);
        time_to_go(r, v, self.params.capture_radius, d).value
    }

    /// The evidence of play at cell `k`; `diagonal[l]` is the capture time of law `l` of
    /// [`EnvelopeOptions::laws`] on both sides (already played).
    fn evidence(&self, k: usize, set: &[String], diagonal: &[Option<f64>]) -> (Evidence, usize) {
        let mut plays = 0;
        let mut escapes = Vec::new();
        let mut capturing = None;
        // Evader laws, cheapest first: the comparison laws, then optimal.
        for p in set {
            let mut worst = 0.0f64;
            let mut escaped_by = None;
            for e in set {
                let t = match (p == e, self.options.laws.iter().position(|l| l == p)) {
                    (true, Some(l)) => diagonal[l],
                    _ => {
                        plays += 1;
                        self.play(k, [p, e], true)
                    }
                };
                match t {
                    Some(t) => worst = worst.max(t),
                    None => {
                        escaped_by = Some(e.clone());
                        break;
                    }
                }
            }
            let captured = escaped_by.is_none();
            escapes.push((p.clone(), escaped_by));
            if captured {
                capturing = Some((p.clone(), worst));
                break;
            }
        }
        (Evidence { capturing, escapes }, plays)
    }
}

/// The envelope of `p` (module docs).
pub fn solve(p: &EnvelopeProblem) -> EnvelopeSolution {
    let n = p.cells();
    let mut work = Work::default();
    let mut timings = Timings::default();
    let inside: Vec<bool> = (0..n).map(|k| p.is_inside(k)).collect();
    // The comparison laws from every start, and the vectogram Value.
    let clock_c = Instant::now();
    let all: Vec<usize> = (0..n).collect();
    let laws = p.options.laws.clone();
    let comparison: Vec<(Vec<Option<f64>>, Option<f64>)> = map(&all, |&k| {
        if inside[k] {
            return (vec![Some(0.0); laws.len()], Some(0.0));
        }
        (
            laws.iter().map(|l| p.play(k, [l, l], false)).collect(),
            p.vectogram_value(k),
        )
    });
    timings.comparison = clock_c.elapsed().as_secs_f64();
    let clock = Instant::now();
    let mut sol: Vec<Option<CellExtremal>> = vec![None; n];
    let mut reason: Vec<Option<String>> = vec![None; n];
    let mut cold_tried = vec![false; n];
    let mut warm_tried: Vec<u16> = vec![0; n];
    // The least Value among the neighbours a cell was warm-started from.
    let mut nearest: Vec<f64> = vec![f64::INFINITY; n];
    let mut wave = 0usize;

    // Cold solves of `cells` with `method`: their successes are the next frontier.
    let cold_batch = |cells: Vec<usize>,
                      method: CellMethod,
                      sol: &mut Vec<Option<CellExtremal>>,
                      reason: &mut Vec<Option<String>>,
                      cold_tried: &mut Vec<bool>,
                      work: &mut Work|
     -> Vec<usize> {
        let results = map(&cells, |&k| p.cold_at(k, method));
        work.cold_solves += cells.len();
        let mut front = Vec::new();
        for (&k, r) in cells.iter().zip(results) {
            cold_tried[k] = true;
            match r {
                Attempt::Found(e) => {
                    sol[k] = Some(e);
                    reason[k] = None;
                    front.push(k);
                }
                Attempt::Failed(why) => reason[k] = Some(why),
            }
        }
        front
    };

    let seeds: Vec<usize> = {
        let li = EnvelopeProblem::lattice(p.x.n, p.options.seed_stride);
        let lj = EnvelopeProblem::lattice(p.y.n, p.options.seed_stride);
        lj.iter()
            .flat_map(|&j| li.iter().map(move |&i| j * p.x.n + i))
            .filter(|&k| {
                !inside[k]
                    && (comparison[k].1.is_some_and(|t| t <= p.max_time)
                        || comparison[k].0.iter().any(Option::is_some))
            })
            .collect()
    };
    let mut front = cold_batch(
        seeds,
        CellMethod::Seed,
        &mut sol,
        &mut reason,
        &mut cold_tried,
        &mut work,
    );

    // Warm waves and cold solves until nothing changes.
    let run_front = |mut front: Vec<usize>,
                     sol: &mut Vec<Option<CellExtremal>>,
                     reason: &mut Vec<Option<String>>,
                     cold_tried: &mut Vec<bool>,
                     warm_tried: &mut Vec<u16>,
                     nearest: &mut Vec<f64>,
                     work: &mut Work,
                     wave: &mut usize| {
        loop {
            while !front.is_empty() {
                *wave += 1;
                work.waves += 1;
                let mut cand: Vec<usize> = front
                    .iter()
                    .flat_map(|&k| p.neighbours(k))
                    .filter(|&c| !inside[c] && sol[c].is_none())
                    .collect();
                cand.sort_unstable();
                cand.dedup();
                // Donors: solved neighbours not tried yet, in the fixed order.
                let jobs: Vec<WarmJob> = cand
                    .iter()
                    .map(|&c| {
                        let donors = p
                            .neighbours(c)
                            .enumerate()
                            .filter(|(b, d)| warm_tried[c] & (1 << b) == 0 && sol[*d].is_some())
                            .map(|(b, d)| (b, d, sol[d].expect("solved")))
                            .collect();
                        (c, donors)
                    })
                    .filter(|(_, d): &(usize, Vec<_>)| !d.is_empty())
                    .collect();
                let w = *wave;
                let results = map(&jobs, |(c, donors)| {
                    let mut tried = 0u16;
                    let mut n = 0;
                    for (b, d, e) in donors {
                        tried |= 1 << b;
                        n += 1;
                        if let Some(x) = p.warm_at(*c, *d, e, w) {
                            return (Some(x), tried, n);
                        }
                    }
                    (None, tried, n)
                });
                for (c, donors) in &jobs {
                    for (_, _, e) in donors {
                        nearest[*c] = nearest[*c].min(e.value);
                    }
                }
                front = Vec::new();
                for ((c, _), (r, tried, attempts)) in jobs.iter().zip(results) {
                    warm_tried[*c] |= tried;
                    work.warm_attempts += attempts;
                    if let Some(e) = r {
                        sol[*c] = Some(e);
                        reason[*c] = None;
                        front.push(*c);
                    }
                }
            }
            let cold: Vec<usize> = (0..n)
                .filter(|&k| {
                    sol[k].is_none()
                        && !cold_tried[k]
                        && warm_tried[k] != 0
                        && nearest[k] <= p.max_time
                })
                .collect();
            if cold.is_empty() {
                break;
            }
            front = cold_batch(cold, CellMethod::Cold, sol, reason, cold_tried, work);
        }
    };
    run_front(
        std::mem::take(&mut front),
        &mut sol,
        &mut reason,
        &mut cold_tried,
        &mut warm_tried,
        &mut nearest,
        &mut work,
        &mut wave,
    );
    timings.value = clock.elapsed().as_secs_f64();

    // The evidence of play where no extremal was found; cold solves where a law captures
    // and none was made, and new fronts from their successes.
    let clock = Instant::now();
    let mut set = laws.clone();
    if p.options.play_optimal && !set.iter().any(|l| l == "optimal") {
        set.push("optimal".to_string());
    }
    let mut evidence: Vec<Option<Evidence>> = vec![None; n];
    loop {
        let todo: Vec<usize> = (0..n)
            .filter(|&k| !inside[k] && sol[k].is_none() && evidence[k].is_none())
            .collect();
        let results = map(&todo, |&k| p.evidence(k, &set, &comparison[k].0));
        for (&k, (ev, plays)) in todo.iter().zip(results) {
            work.plays += plays;
            evidence[k] = Some(ev);
        }
        let cold: Vec<usize> = (0..n)
            .filter(|&k| {
                sol[k].is_none()
                    && !cold_tried[k]
                    && evidence[k].as_ref().is_some_and(|e| e.capturing.is_some())
            })
            .collect();
        if cold.is_empty() {
            break;
        }
        let front = cold_batch(
            cold,
            CellMethod::ColdAfterPlay,
            &mut sol,
            &mut reason,
            &mut cold_tried,
            &mut work,
        );
        run_front(
            front,
            &mut sol,
            &mut reason,
            &mut cold_tried,
            &mut warm_tried,
            &mut nearest,
            &mut work,
            &mut wave,
        );
    }
    timings.evidence = clock.elapsed().as_secs_f64();

    let cells = (0..n)
        .zip(comparison)
        .map(|(k, (law_times, vectogram))| {
            let (x, y) = p.position(k);
            let extremal = sol[k];
            let ev = if extremal.is_some() {
                None
            } else {
                evidence[k].clone()
            };
            let class = if inside[k] {
                Class::Inside
            } else if let Some(e) = extremal {
                if e.value <= p.max_time {
                    Class::Captured
                } else {
                    Class::Late
                }
            } else if ev.as_ref().is_some_and(|e| e.capturing.is_some()) {
                Class::Undetermined
            } else {
                Class::NotCaptured
            };
            let why = match class {
                Class::NotCaptured | Class::Undetermined => Some(
                    reason[k]
                        .clone()
                        .unwrap_or_else(|| "not_cold_solved".to_string()),
                ),
                _ => None,
            };
            Cell {
                x,
                y,
                class,
                extremal,
                reason: why,
                evidence: ev,
                laws: law_times,
                vectogram,
            }
        })
        .collect();
    EnvelopeSolution {
        cells,
        laws,
        evidence_laws: set,
        rule: SADDLE_RULE,
        work,
        timings,
    }
}

/// Frame-free quantities of a pair of states: range, relative bearing, relative elevation,
/// V_P, gamma_P, V_E, gamma_E, relative heading.
pub fn frame_free(states: &[[f64; 6]; 2]) -> [f64; 8] {
    let q = invariants(&states[0], &states[1]);
    let range = (q[0] * q[0] + q[1] * q[1] + q[2] * q[2]).sqrt();
    [
        range,
        q[1].atan2(q[0]),
        (q[2] / range).asin(),
        q[3],
        q[4],
        q[5],
        q[6],
        wrap_angle(q[7]),
    ]
}

/// The largest relative difference of [`frame_free`] quantities (angles: absolute where
/// below 1 rad; bearing and heading modulo 2 pi).
pub fn frame_free_difference(a: &[[f64; 6]; 2], b: &[[f64; 6]; 2]) -> f64 {
    let (fa, fb) = (frame_free(a), frame_free(b));
    (0..8).fold(0.0f64, |m, k| {
        let d = if k == 1 || k == 7 {
            wrap_angle(fa[k] - fb[k])
        } else {
            fa[k] - fb[k]
        };
        m.max(d.abs() / fa[k].abs().max(1.0))
    })
}

/// Whether two (S1..S7, T) agree within [`SAME_TOL`] (S4, S7 modulo 2 pi).
pub fn same_unknowns(a: &[f64; NX], b: &[f64; NX]) -> bool {
    (0..NX).all(|k| {
        let d = if k == 3 || k == 6 {
            wrap_angle(a[k] - b[k])
        } else {
            a[k] - b[k]
        };
        d.abs() <= SAME_TOL
    })
}

/// The subsample of [`verify`]: `count` captured cells drawn without replacement from
/// stream 0 of `seed` ([`crate::rng`]), in cell order.
pub fn subsample(s: &EnvelopeSolution, count: usize, seed: u64) -> Vec<usize> {
    let mut pool: Vec<usize> = (0..s.cells.len())
        .filter(|&k| s.cells[k].class == Class::Captured)
        .collect();
    let mut r = rng::stream(seed, 0);
    let m = count.min(pool.len());
    for i in 0..m {
        let j = i + (rng::unit_interval(&mut r) * (pool.len() - i) as f64) as usize;
        let last = pool.len() - 1;
        pool.swap(i, j.min(last));
    }
    let mut out = pool[..m].to_vec();
    out.sort_unstable();
    out
}

/// Verifies the envelope at the subsample of [`EnvelopeOptions::verify_samples`] captured
/// starts (module docs). With `plays` false the plays are skipped (their fields `None`).
pub fn verify(p: &EnvelopeProblem, s: &EnvelopeSolution, plays: bool) -> Verification {
    let cells = subsample(s, p.options.verify_samples, p.options.seed);
    let checks = map(&cells, |&k| {
        let e = s.cells[k]
            .extremal
            .expect("captured cells have an extremal");
        let start = p.states(k);
        let ts = TerminalParams::new(e.terminal).terminal_state(p.params.capture_radius);
        let opts = BackwardOptions {
            ode: p.options.shoot.ode,
            limits: p.options.shoot.limits,
            record: Record::Ends,
            through_capture_sphere: false,
        };
        let (landing, landed) =
            match BackwardProblem::new(p.model.clone(), ts, p.params.capture_radius, e.value, opts)
            {
                Ok(bp) => {
                    let b = backward::solve(&bp);
                    let y = [b.start.y[0], b.start.y[2]];
                    (frame_free_difference(&start, &y), b.stop == Stop::Completed)
                }
                Err(_) => (f64::INFINITY, false),
            };
        let cold: Result<_, SolveError> = p.cold.solve(&start);
        let cold_value = cold.as_ref().ok().map(|c| c.duration);
        let cold_same = cold.as_ref().is_ok_and(|c| {
            c.folds.is_none_or(|f| f == 0) && same_unknowns(&c.unknowns(), &e.unknowns())
        });
        let (optimal, pseudo_pursuer, pseudo_evader) = if plays {
            (
                p.play(k, ["optimal", "optimal"], false),
                p.play(k, ["pseudo", "optimal"], false),
                p.play(k, ["optimal", "pseudo"], false),
            )
        } else {
            (None, None, None)
        };
        Check {
            cell: k,
            landing,
            landed,
            cold_same,
            cold_value,
            optimal,
            pseudo_pursuer,
            pseudo_evader,
        }
    });
    let value = |c: &Check| s.cells[c.cell].value().expect("captured");
    Verification {
        seed: p.options.seed,
        max_landing: checks.iter().fold(0.0f64, |m, c| m.max(c.landing)),
        landed_within_tol: checks
            .iter()
            .filter(|c| c.landed && c.landing <= LANDING_TOL)
            .count(),
        cold_same: checks.iter().filter(|c| c.cold_same).count(),
        optimal_ok: checks.iter().filter(|c| c.optimal_ok(value(c))).count(),
        pseudo_pursuer_ok: checks
            .iter()
            .filter(|c| c.pseudo_pursuer_ok(value(c)))
            .count(),
        pseudo_evader_ok: checks
            .iter()
            .filter(|c| c.pseudo_evader_ok(value(c)))
            .count(),
        checks,
    }
}
