//! Starts whose exact Value is known, for episodes of a learning environment (or any study
//! that scores play against the game's Value).
//!
//! A start is drawn backward: terminal parameters S1..S7 on the usable part of the capture
//! sphere (Eqs 4-82..4-97) and a duration T, then the open-loop minimax path from that
//! terminal state is integrated back for T seconds ([`crate::solve::backward`]). Its start is
//! kept only when the path is an extremal of the game without a fold:
//! - the backward path completed the T seconds without passing inside the capture sphere
//!   or leaving the domain limits (else it is no solution of the game);
//! - the determinant of the shooting Jacobian d(start)/d(S, t) keeps its sign from capture
//!   back to the start ([`Shooter::count_folds`] is 0): no fold of the field of extremals
//!   (conjugate point) lies on the path, so the extremal is embedded in a regular field and,
//!   by the saddle rule of [`crate::solve::shoot::SADDLE_RULE`], its T is the Value of the
//!   start. Past a fold other extremals run through the same start and T need not be the
//!   Value.
//!
//! # The distribution
//!
//! Episode `index` of `seed` is a pure function of (seed, index), never of what was drawn
//! before, of threads or of batch sizes:
//! - attempt 0 takes row `index` of the sweep's random design with `seed`
//!   ([`Design::Random`]: S1..S7 uniform over [`TerminalRanges`], rejected until closing at
//!   t_f, ChaCha8 stream `index`) and T = [`sweep::uniform_for_row`]`(seed, index, T_lo,
//!   T_hi)`, i.e. exactly the start of row `index` of `dogfight sweep engage --random N
//!   --seed seed --durations T_lo:T_hi`;
//! - a rejected attempt a is followed by attempt a + 1 with the seed replaced by the a-th
//!   number of an own ChaCha8 stream of (seed, index) ([`EPISODE_SALT`]), drawn the same way.
//!
//! So the accepted starts are the sweep's starts conditioned on a completed, fold-free path:
//! S uniform over the default ranges restricted to the usable part and T uniform in
//! [T_lo, T_hi], both reweighted by the acceptance. The default T range is [2, 8] s
//! ([`ValueStarts::DEFAULT_DURATIONS`]): below 2 s an episode is a handful of control
//! intervals, and from about 7-8 s on the standard model's extremals start to pass folds
//! (`solve::shoot` module docs), so longer T would be rejected more and more often.

use crate::error::{positive, Error};
use crate::game::TerminalParams;
use crate::model::{Flight, Model, Standard};
use crate::params::GameParams;
use crate::rng::{RngCore, Salt};
use crate::solve::backward::{self, BackwardOptions, BackwardProblem, Record, Stop};
use crate::solve::shoot::{ShootOptions, Shooter};
use crate::sweep::{self, Design, Draw, TerminalRanges};
use crate::Player;

/// Separates the retry seeds of rejected attempts from every other use of a seed.
pub const EPISODE_SALT: Salt = Salt(0xe915_0de5_7a27_0001);

/// A start with its Value.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ValueStart {
    /// The terminal parameters of the extremal through the start.
    pub terminal: TerminalParams,
    /// The Value of the start: T, the duration of the fold-free extremal, s.
    pub value: f64,
    /// Both aircraft at the start (pursuer, evader), in the terminal frame of S (the
    /// pursuer's terminal position at the origin, its terminal heading 0).
    pub flights: [Flight; 2],
    /// The standard-model states of `flights`.
    pub states: [[f64; 6]; 2],
    /// Attempts made (1 when the first draw was kept).
    pub attempts: u32,
}

/// The generator of Value starts for the standard model (module docs).
#[derive(Debug, Clone)]
pub struct ValueStarts {
    params: GameParams,
    ranges: TerminalRanges,
    durations: (f64, f64),
    options: BackwardOptions,
    shooter: Shooter,
}

impl ValueStarts {
    /// Default T range, s (module docs).
    pub const DEFAULT_DURATIONS: (f64, f64) = (2.0, 8.0);
    /// Most attempts for one start before [`ValueStarts::draw`] gives up.
    pub const MAX_ATTEMPTS: u32 = 200;

    /// Starts for the game `params` with S1..S7 over `ranges` and T uniform in `durations`
    /// = (lo, hi), 0 < lo <= hi. Errors name the field (`durations`, `ranges.s4`, ...).
    pub fn new(
        params: GameParams,
        ranges: TerminalRanges,
        durations: (f64, f64),
    ) -> Result<Self, Error> {
        params.validate()?;
        ranges.validate(params.capture_radius)?;
        positive("durations.min", durations.0)?;
        positive("durations.max", durations.1)?;
        if durations.0 > durations.1 {
            return Err(Error::field(
                "durations",
                format!("min {} is greater than max {}", durations.0, durations.1),
            ));
        }
        let shooter = Shooter::new(
            Standard::new(&params),
            params.capture_radius,
            ShootOptions::default(),
        )?;
        Ok(ValueStarts {
            params,
            ranges,
            durations,
            options: BackwardOptions {
                record: Record::Ends,
                ..BackwardOptions::default()
            },
            shooter,
        })
    }

    /// The default game, ranges and T range.
    pub fn standard() -> Self {
        Self::new(
            GameParams::default(),
            TerminalRanges::default(),
            Self::DEFAULT_DURATIONS,
        )
        .expect("the defaults are valid")
    }

    /// The game.
    pub fn params(&self) -> &GameParams {
        &self.params
    }

    /// The T range, s.
    pub fn durations(&self) -> (f64, f64) {
        self.durations
    }

    /// Start `index` of `seed` (module docs). Errors only when no attempt of
    /// [`ValueStarts::MAX_ATTEMPTS`] was kept (ranges that hardly reach fold-free paths).
    pub fn draw(&self, seed: u64, index: u64) -> Result<ValueStart, Error> {
        let mut retry = EPISODE_SALT.stream(seed, index);
        let mut s = seed;
        for attempt in 1..=Self::MAX_ATTEMPTS {
            if let Some(mut v) = self.attempt(s, index) {
                v.attempts = attempt;
                return Ok(v);
            }
            s = retry.next_u64();
        }
        Err(Error::field(
            "start",
            format!(
                "no fold-free start in {} attempts for seed {seed}, episode {index}",
                Self::MAX_ATTEMPTS
            ),
        ))
    }

    /// One attempt with design seed `seed`: the start, or `None` when rejected.
    fn attempt(&self, seed: u64, index: u64) -> Option<ValueStart> {
        let r = self.params.capture_radius;
        let design = Design::Random { n: u64::MAX, seed };
        let Draw::Usable(terminal) = design.draw(&self.ranges, index, r) else {
            return None;
        };
        let (lo, hi) = self.durations;
        let t = sweep::uniform_for_row(seed, index, lo, hi);
        let model = Standard::new(&self.params);
        let problem =
            BackwardProblem::new(model, terminal.terminal_state(r), r, t, self.options).ok()?;
        let sol = backward::solve(&problem);
        if sol.stop != Stop::Completed || sol.entered_capture_sphere.is_some() {
            return None;
        }
        let s = terminal.to_array();
        let x = [s[0], s[1], s[2], s[3], s[4], s[5], s[6], sol.duration];
        if self.shooter.count_folds(&x)? != 0 {
            return None;
        }
        let states = sol.start_states();
        let m = problem.model();
        Some(ValueStart {
            terminal,
            value: sol.duration,
            flights: Player::BOTH.map(|who| m.flight(who, &states[who])),
            states: states.into(),
            attempts: 0,
        })
    }
}
