//! Many trajectories at once: designs over the terminal parameters S1..S7 (a grid, or seeded
//! random draws on the usable part) and the one-row summary of each backward trajectory.
//!
//! Everything here is a pure function of its inputs and the row's index: draw `i` of a random
//! design comes from its own ChaCha8 stream (`seed`, stream `i`), so a sweep gives the same
//! rows bit for bit however it is split across threads, shards or resumed runs. Files,
//! threads and progress live at the edge (`dogfight-io`, the CLI).

use crate::error::Error;
use crate::game::{TerminalParams, TerminalState};
use crate::model::{Flight, Model};
use crate::rng::{self, Rng, Salt};
use crate::solve::backward::{self, BackwardOptions, BackwardProblem, Invariants, Record};
use crate::Player;

/// Most draws tried for one random row before it is reported as [`Draw::NoUsableDraw`].
pub const MAX_ATTEMPTS: u32 = 1000;
/// Trial draws used by [`TerminalRanges::validate`] to decide that ranges reach the usable
/// part at all.
pub const TRIAL_DRAWS: u64 = 20_000;

/// A closed interval [lo, hi] for each of S1..S7 (ft/s and rad, as [`TerminalParams`]): the
/// one random terminal-parameter design, with named presets for sweeps
/// ([`TerminalRanges::sweep_default`], also `Default`) and for the random-start study
/// ([`TerminalRanges::study_default`]).
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize)]
pub struct TerminalRanges {
    /// Lower ends, S1..S7.
    pub lo: [f64; 7],
    /// Upper ends, S1..S7.
    pub hi: [f64; 7],
}

impl Default for TerminalRanges {
    /// [`TerminalRanges::sweep_default`].
    fn default() -> Self {
        TerminalRanges::sweep_default()
    }
}

impl TerminalRanges {
    /// The documented default region of sweeps, around the thesis's Runs 1-4 (all four lie
    /// inside): speeds 700..1400 ft/s (S1, S5), flight-path angles +-0.3 rad (S2, S6), the
    /// evader within +-0.3 rad of elevation (S3) and +-0.5 rad of azimuth (S4) ahead of the
    /// pursuer, and its heading within +-0.5 rad of the pursuer's (S7): tail chases and
    /// crossing geometries, of which those closing at t_f form the usable part.
    pub fn sweep_default() -> Self {
        TerminalRanges {
            lo: [700.0, -0.3, -0.3, -0.5, 700.0, -0.3, -0.5],
            hi: [1400.0, 0.3, 0.3, 0.5, 1400.0, 0.3, 0.5],
        }
    }

    /// The region of the random-start study of the boundary-value solver
    /// ([`crate::study::random_starts`]): S1 in [700, 1300] ft/s, S2, S3, S6 in [-0.3, 0.3]
    /// rad, S4 in [-0.8, 0.8] rad, S5 in [600, 1200] ft/s, S7 in [-0.8, 0.8] rad (the
    /// evader heading away from the pursuer's terminal heading by at most 46 degrees, as in
    /// all four thesis runs).
    pub fn study_default() -> Self {
        TerminalRanges {
            lo: [700.0, -0.3, -0.3, -0.8, 600.0, -0.3, -0.8],
            hi: [1300.0, 0.3, 0.3, 0.8, 1200.0, 0.3, 0.8],
        }
    }

    /// Checks every interval (finite ends, lo <= hi, positive speeds, flight-path angles
    /// inside (-90, 90) deg) and that the region reaches the usable part: at least one of
    /// [`TRIAL_DRAWS`] seeded draws is a closing terminal state. Errors name the field, e.g.
    /// `ranges.s4`.
    pub fn validate(&self, capture_radius: f64) -> Result<(), Error> {
        for i in 0..7 {
            let field = format!("ranges.s{}", i + 1);
            let (lo, hi) = (self.lo[i], self.hi[i]);
            if !lo.is_finite() || !hi.is_finite() {
                return Err(Error::field(
                    &field,
                    format!("[{lo}, {hi}] is not a pair of finite numbers"),
                ));
            }
            if lo > hi {
                return Err(Error::field(
                    &field,
                    format!("min {lo} is greater than max {hi}"),
                ));
            }
            if (i == 0 || i == 4) && lo <= 0.0 {
                return Err(Error::field(
                    &field,
                    format!("a speed must be positive, the range starts at {lo}"),
                ));
            }
            if (i == 1 || i == 5) && lo.abs().max(hi.abs()) >= core::f64::consts::FRAC_PI_2 {
                return Err(Error::field(
                    &field,
                    format!(
                        "flight-path angles must stay inside (-90, 90) deg (vertical flight is \
                         singular), got [{lo}, {hi}] rad"
                    ),
                ));
            }
        }
        let mut rng = rng::stream(0, 0);
        for _ in 0..TRIAL_DRAWS {
            if usable(&self.draw(&mut rng), capture_radius).is_some() {
                return Ok(());
            }
        }
        Err(Error::field(
            "ranges",
            format!(
                "no terminal state in these ranges is on the usable part (none of {TRIAL_DRAWS} \
                 trial draws is closing at t_f)"
            ),
        ))
    }

    /// S1..S7 uniform over the ranges, drawn in that order from `rng`.
    pub fn draw(&self, rng: &mut Rng) -> TerminalParams {
        let mut s = [0.0; 7];
        for (i, v) in s.iter_mut().enumerate() {
            *v = rng::uniform(rng, self.lo[i], self.hi[i]);
        }
        TerminalParams::new(s)
    }

    /// Point `k` of `n` evenly spaced over S_i's range (the midpoint when n = 1).
    fn grid_point(&self, i: usize, k: usize, n: usize) -> f64 {
        if n == 1 {
            0.5 * (self.lo[i] + self.hi[i])
        } else {
            self.lo[i] + (self.hi[i] - self.lo[i]) * k as f64 / (n - 1) as f64
        }
    }
}

/// The terminal state when it is a regular point of the usable part.
fn usable(t: &TerminalParams, r: f64) -> Option<TerminalState> {
    t.validate().ok()?;
    let ts = t.terminal_state(r);
    ts.check_usable().ok()?;
    Some(ts)
}

/// Which terminal parameters a sweep visits, in row order.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Design {
    /// `counts[i]` evenly spaced values of S_i over its range (1 = the midpoint); rows run
    /// through the grid with S7 fastest.
    Grid {
        /// Points per parameter, each >= 1.
        counts: [usize; 7],
    },
    /// `n` draws, uniform over the ranges and restricted to the usable part (rejection);
    /// row i uses ChaCha8 stream i of `seed`.
    Random {
        /// Rows.
        n: u64,
        /// Seed.
        seed: u64,
    },
}

/// The terminal parameters of one row.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Draw {
    /// A regular terminal state on the usable part.
    Usable(TerminalParams),
    /// A grid point off the usable part (not closing at t_f) or singular: reported, not
    /// integrated.
    NotUsable(TerminalParams),
    /// No usable draw within [`MAX_ATTEMPTS`] for this random row.
    NoUsableDraw,
}

impl Design {
    /// Number of rows.
    pub fn len(&self) -> u64 {
        match self {
            Design::Grid { counts } => counts.iter().map(|&c| c as u64).product(),
            Design::Random { n, .. } => *n,
        }
    }

    /// True when the design has no rows.
    pub fn is_empty(&self) -> bool {
        self.len() == 0
    }

    /// Row `i`'s terminal parameters (i < len()).
    pub fn draw(&self, ranges: &TerminalRanges, i: u64, capture_radius: f64) -> Draw {
        match self {
            Design::Grid { counts } => {
                let mut rest = i;
                let mut s = [0.0; 7];
                for k in (0..7).rev() {
                    let n = counts[k] as u64;
                    s[k] = ranges.grid_point(k, (rest % n) as usize, counts[k]);
                    rest /= n;
                }
                let t = TerminalParams::new(s);
                match usable(&t, capture_radius) {
                    Some(_) => Draw::Usable(t),
                    None => Draw::NotUsable(t),
                }
            }
            Design::Random { seed, .. } => {
                let mut rng = rng::stream(*seed, i);
                for _ in 0..MAX_ATTEMPTS {
                    let t = ranges.draw(&mut rng);
                    if usable(&t, capture_radius).is_some() {
                        return Draw::Usable(t);
                    }
                }
                Draw::NoUsableDraw
            }
        }
    }
}

/// A seeded uniform number in [lo, hi] for row `i`, from a stream apart from the terminal
/// draws (used for random durations).
pub fn uniform_for_row(seed: u64, i: u64, lo: f64, hi: f64) -> f64 {
    rng::uniform(&mut Salt::DURATION.stream(seed, i), lo, hi)
}

/// What a sweep keeps of one backward trajectory.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct BackwardSummary {
    /// The terminal parameters (None for a random row without a usable draw).
    pub terminal: Option<TerminalParams>,
    /// Seconds integrated backward (0 when not integrated).
    pub duration: f64,
    /// The stop reason (`Stop::name`), or `not_usable` / `no_usable_draw`.
    pub stop: &'static str,
    /// Both aircraft at the start (t_f - duration); None when not integrated.
    pub start: Option<[Flight; 2]>,
    /// Invariants along the path.
    pub invariants: Option<Invariants>,
    /// First entry into the capture sphere, s before t_f (negative), if any.
    pub entered_capture_sphere: Option<f64>,
    /// Right-hand-side evaluations.
    pub n_rhs: usize,
}

impl BackwardSummary {
    fn not_integrated(terminal: Option<TerminalParams>, stop: &'static str) -> Self {
        BackwardSummary {
            terminal,
            duration: 0.0,
            stop,
            start: None,
            invariants: None,
            entered_capture_sphere: None,
            n_rhs: 0,
        }
    }
}

/// Integrates row `draw` backward for `duration` s (or until a stop reason) exactly as
/// `dogfight backward` does (same problem, same options; only the path is not kept) and
/// summarises it. `model` builds the model for a terminal state (the zero-g and vectogram
/// models take their speeds and forces from it).
pub fn backward_summary<const N: usize, M: Model<N>>(
    model: impl Fn(&TerminalState) -> M,
    draw: Draw,
    capture_radius: f64,
    duration: f64,
    options: &BackwardOptions,
) -> BackwardSummary {
    let t = match draw {
        Draw::Usable(t) => t,
        Draw::NotUsable(t) => return BackwardSummary::not_integrated(Some(t), "not_usable"),
        Draw::NoUsableDraw => return BackwardSummary::not_integrated(None, "no_usable_draw"),
    };
    let ts = t.terminal_state(capture_radius);
    let opts = BackwardOptions {
        record: Record::Ends,
        ..*options
    };
    let problem = match BackwardProblem::new(model(&ts), ts, capture_radius, duration, opts) {
        Ok(p) => p,
        Err(_) => return BackwardSummary::not_integrated(Some(t), "not_usable"),
    };
    let sol = backward::solve(&problem);
    let m = problem.model();
    BackwardSummary {
        terminal: Some(t),
        duration: sol.duration,
        stop: sol.stop.name(),
        start: Some(Player::BOTH.map(|who| m.flight(who, sol.start.state(who)))),
        invariants: Some(sol.invariants),
        entered_capture_sphere: sol.entered_capture_sphere,
        n_rhs: sol.stats.n_rhs,
    }
}
