//! The envelope problem: the slice (axes, the two starts), the options, and their
//! validation before any work.

use serde::Serialize;

use super::{solve, EnvelopeSolution};
use super::{
    BOUNDARY_BRANCH_BUDGET, BOUNDARY_BUDGET, COLD_BRANCH_BUDGET, MAX_AXIS, MAX_CELLS, MAX_LAWS,
    MAX_VERIFY,
};
use crate::error::{finite, positive, Error};
use crate::model::Standard;
use crate::registry;
use crate::solve::engage::EngageOptions;
use crate::solve::shoot::{ShootOptions, Shooter};
use crate::GameParams;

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
    /// Whether `optimal` is in the evidence of play, re-solving with [`evidence_shoot`](super::evidence_shoot)
    /// (default false: even so it is the costliest law, seconds per play where no extremal
    /// exists).
    pub play_optimal: bool,
    /// The cold-solved seed lattice: every `seed_stride`-th index of each axis from both
    /// ends (at least 1).
    pub seed_stride: usize,
    /// Captured starts verified ([`verify`](super::verify)).
    pub verify_samples: usize,
    /// Captured starts at which each law's losses against the optimal opponent are played
    /// ([`super::LawLoss`]): drawn as the verification's subsample (same seed and stream,
    /// so the first `verify_samples` of them are the verified ones), from the captured
    /// starts of the assembled envelope ([`super::play_losses`]).
    pub loss_samples: usize,
    /// Continuation spreads only from extremals with T <= max_time + late_margin, s: the
    /// cells beyond are `late` or `not_captured` in the slice and need no extremal of
    /// their own (default 5 s).
    pub late_margin: f64,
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
            loss_samples: 24,
            late_margin: 5.0,
            seed: 1971,
        }
    }
}

/// An envelope problem, validated: the game, the slice and the options.
#[derive(Debug, Clone)]
pub struct EnvelopeProblem {
    pub(super) params: GameParams,
    pub(super) pursuer: PursuerStart,
    pub(super) evader: EvaderStart,
    pub(super) x: Axis,
    pub(super) y: Axis,
    pub(super) max_time: f64,
    pub(super) options: EnvelopeOptions,
    pub(super) model: Standard,
    /// The cold solver (the options as given).
    pub(super) cold: Shooter,
    /// The warm solver (no verification; folds counted separately).
    pub(super) warm: Shooter,
    /// The cold solver of the cells next to the front where continuation failed (the
    /// budgets at most [`BOUNDARY_BUDGET`] and [`BOUNDARY_BRANCH_BUDGET`]).
    pub(super) boundary: Shooter,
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
        if options.loss_samples > MAX_VERIFY {
            return Err(Error::field(
                "envelope.loss_samples",
                format!("must be at most {MAX_VERIFY}, got {}", options.loss_samples),
            ));
        }
        finite("envelope.late_margin", options.late_margin)?;
        if options.late_margin < 0.0 || options.late_margin > 600.0 {
            return Err(Error::field(
                "envelope.late_margin",
                format!("must be in 0..=600 s, got {}", options.late_margin),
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
        let b = ShootOptions {
            budget: options.shoot.budget.min(BOUNDARY_BUDGET),
            branch_budget: options.shoot.branch_budget.min(BOUNDARY_BRANCH_BUDGET),
            ..options.shoot
        };
        let boundary = Shooter::new(model.clone(), params.capture_radius, b)?;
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
            boundary,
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
