//! Randomised starts for the statistics of the boundary-value solver: each start is drawn by
//! backward integration ([`crate::solve::backward`]) from random terminal parameters on the
//! usable part of the capture sphere (Eqs 4-94..4-97), so its extremal (S, T) is known, and
//! the cold solve ([`Shooter::solve`], then [`Shooter::solve_all`] when the answer is another
//! extremal) is asked to find it again. The first fold-free starts solved right are also
//! played optimal vs optimal, pseudo vs optimal and optimal vs pseudo.
//!
//! The design ([`StartDesign::default`]): S1..S7 uniform over
//! [`TerminalRanges::study_default`], the closing speed at capture (Eq. 4-97) at least
//! 100 ft/s, the duration T uniform in [2, 12] s. Start `i` is drawn from ChaCha8 stream `i`
//! of the seed ([`crate::rng`]): S1..S7 then T, again from the same stream while the draw is
//! rejected (its backward path enters the capture sphere before t_f or leaves the domain
//! limits; counted in [`Draw::rejected`]). So no start depends on another, on threads or
//! on the number of starts.
//!
//! ```
//! use dogfight_core::model::Standard;
//! use dogfight_core::study::random_starts::{draw, StartDesign};
//! use dogfight_core::GameParams;
//! let model = Standard::new(&GameParams::default());
//! let d = draw(&model, 5000.0, &StartDesign::default(), 3, 1971);
//! assert_eq!(d.cases.len(), 3);
//! // the same seed gives the same starts, and start 1 does not depend on how many are drawn
//! assert_eq!(draw(&model, 5000.0, &StartDesign::default(), 2, 1971).cases[1], d.cases[1]);
//! ```

use std::collections::BTreeMap;

use serde::Serialize;

use super::map;
use super::optimal_play::{play, Law, MATCHUPS};
use crate::geom::wrap_angle;
use crate::model::Standard;
use crate::rng;
use crate::solve::backward::{self, BackwardOptions, BackwardProblem, Record, Stop};
use crate::solve::shoot::{Extremal, Shooter, SolveError};
use crate::sweep::{TerminalRanges, MAX_ATTEMPTS};
use crate::TerminalParams;

/// Starts of the report's statistics.
pub const STARTS: usize = 300;
/// Seed of the report's starts.
pub const SEED: u64 = 1971;
/// How many of them are also played.
pub const PLAYS: usize = 40;
/// Update interval of the plays, s (Runs 1-4 use 0.01 s).
pub const PLAY_DT: f64 = 0.05;
/// Residual at or below which a solve counts as converged (scaled, inf-norm).
pub const RESIDUAL_TOL: f64 = 1e-8;
/// S1..S7 and T within this of the drawn ones: the drawn extremal.
pub const SAME_TOL: f64 = 1e-6;

/// The random design of the starts.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct StartDesign {
    /// Ranges of S1..S7.
    pub ranges: TerminalRanges,
    /// (lo, hi) of T, s.
    pub duration: (f64, f64),
    /// Least closing speed at capture, ft/s.
    pub min_closing: f64,
}

impl Default for StartDesign {
    fn default() -> Self {
        StartDesign {
            ranges: TerminalRanges::study_default(),
            duration: (2.0, 12.0),
            min_closing: 100.0,
        }
    }
}

impl StartDesign {
    /// As the default with the evader's terminal heading S7 anywhere in [-pi, pi] (head-on
    /// and crossing captures included).
    pub fn wide() -> Self {
        let mut d = StartDesign::default();
        d.ranges.lo[6] = -core::f64::consts::PI;
        d.ranges.hi[6] = core::f64::consts::PI;
        d
    }
}

/// One random start with the extremal it was drawn from.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Case {
    /// S1..S7 of the drawn extremal.
    pub terminal: [f64; 7],
    /// Its duration T, s.
    pub duration: f64,
    /// `[x_P, x_E]` at its start.
    #[serde(skip)]
    pub start: [[f64; 6]; 2],
}

/// The valid starts drawn and how many draws were rejected.
#[derive(Debug, Clone, PartialEq)]
pub struct Draw {
    /// The starts.
    pub cases: Vec<Case>,
    /// Draws whose backward path did not complete, or not closing fast enough.
    pub rejected: usize,
}

/// Start `i` (module docs): the case, if one of [`MAX_ATTEMPTS`] draws is valid, and the
/// draws rejected on the way.
fn draw_one(
    model: &Standard,
    capture_radius: f64,
    design: &StartDesign,
    seed: u64,
    i: u64,
) -> (Option<Case>, usize) {
    let mut rng = rng::stream(seed, i);
    let opts = BackwardOptions {
        record: Record::Ends,
        ..BackwardOptions::default()
    };
    let mut rejected = 0;
    for _ in 0..MAX_ATTEMPTS {
        let tp = design.ranges.draw(&mut rng);
        let duration = rng::uniform(&mut rng, design.duration.0, design.duration.1);
        if tp.closing_speed() < design.min_closing {
            rejected += 1;
            continue;
        }
        let ts = tp.terminal_state(capture_radius);
        let Ok(bp) = BackwardProblem::new(model.clone(), ts, capture_radius, duration, opts) else {
            rejected += 1;
            continue;
        };
        let sol = backward::solve(&bp);
        if sol.stop != Stop::Completed {
            rejected += 1;
            continue;
        }
        let case = Case {
            terminal: tp.to_array(),
            duration,
            start: sol.start_states().into(),
        };
        return (Some(case), rejected);
    }
    (None, rejected)
}

/// Draws `n` valid starts (module docs).
pub fn draw(
    model: &Standard,
    capture_radius: f64,
    design: &StartDesign,
    n: usize,
    seed: u64,
) -> Draw {
    let idx: Vec<u64> = (0..n as u64).collect();
    let out = map(&idx, |&i| draw_one(model, capture_radius, design, seed, i));
    Draw {
        rejected: out.iter().map(|o| o.1).sum(),
        cases: out.into_iter().filter_map(|o| o.0).collect(),
    }
}

/// `[S1..S7, T]` of an extremal.
fn unknowns(e: &Extremal) -> [f64; 8] {
    let s = e.terminal.to_array();
    [s[0], s[1], s[2], s[3], s[4], s[5], s[6], e.duration]
}

/// Whether two (S1..S7, T) agree within [`SAME_TOL`] (S4, S7 modulo 2 pi).
pub fn same_unknowns(x: &[f64; 8], y: &[f64; 8]) -> bool {
    (0..8).all(|k| {
        let d = if k == 3 || k == 6 {
            wrap_angle(x[k] - y[k])
        } else {
            x[k] - y[k]
        };
        d.abs() <= SAME_TOL
    })
}

/// What the solver made of one case.
#[derive(Debug, Clone, PartialEq)]
pub struct CaseResult {
    /// The solve.
    pub result: Result<Extremal, SolveError>,
    /// Converged to [`RESIDUAL_TOL`] with T within [`SAME_TOL`] of the drawn one.
    pub right: bool,
    /// The drawn extremal (S1..S7 and T within [`SAME_TOL`], residual <= [`RESIDUAL_TOL`])
    /// is the solve's answer or one of the extremals [`Shooter::solve_all`] lists (run only
    /// when the answer is not the drawn one).
    pub listed: bool,
    /// How many extremals [`Shooter::solve_all`] listed, when it ran.
    pub all_count: Option<usize>,
    /// Folds of the drawn extremal (sign changes of the shooting Jacobian's determinant).
    pub drawn_folds: Option<usize>,
    /// Wall-clock time of the solve, s (a measurement of the machine, not a result).
    pub seconds: f64,
}

/// Solves one case cold.
pub fn solve_case(shooter: &Shooter, case: &Case) -> CaseResult {
    let s = case.terminal;
    let x = [s[0], s[1], s[2], s[3], s[4], s[5], s[6], case.duration];
    let drawn_folds = shooter.count_folds(&x);
    let t0 = std::time::Instant::now();
    let result = shooter.solve(&case.start);
    let seconds = t0.elapsed().as_secs_f64();
    let right = matches!(&result, Ok(e) if e.residual <= RESIDUAL_TOL
        && (e.duration - case.duration).abs() <= SAME_TOL);
    let is_drawn = |e: &Extremal| e.residual <= RESIDUAL_TOL && same_unknowns(&unknowns(e), &x);
    let (listed, all_count) = match &result {
        Ok(e) if is_drawn(e) => (true, None),
        _ => match shooter.solve_all(&case.start) {
            Ok(all) => (all.iter().any(is_drawn), Some(all.len())),
            Err(_) => (false, Some(0)),
        },
    };
    CaseResult {
        result,
        right,
        listed,
        all_count,
        drawn_folds,
        seconds,
    }
}

/// Summary statistics of a sample (None when empty).
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Stats {
    /// Mean.
    pub mean: f64,
    /// The element at index n/2 of the sorted sample.
    pub median: f64,
    /// Least.
    pub min: f64,
    /// Largest.
    pub max: f64,
}

impl Stats {
    /// Of `v`, or None when it is empty.
    pub fn of(v: &[f64]) -> Option<Stats> {
        if v.is_empty() {
            return None;
        }
        let mut s = v.to_vec();
        s.sort_by(f64::total_cmp);
        Some(Stats {
            mean: s.iter().sum::<f64>() / s.len() as f64,
            median: s[s.len() / 2],
            min: s[0],
            max: s[s.len() - 1],
        })
    }
}

/// Measured solve times, s: machine-dependent, reported as provenance only.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct SolveTimes {
    /// The element at n/2 of the sorted times.
    pub median: f64,
    /// At 9n/10.
    pub p90: f64,
    /// Largest.
    pub max: f64,
}

/// One played start.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct RandomPlay {
    /// S1..S7 of its extremal.
    pub terminal: [f64; 7],
    /// The solved T, s.
    pub duration: f64,
    /// Capture times, s: optimal vs optimal, pseudo vs optimal, optimal vs pseudo.
    pub times: [Option<f64>; 3],
}

/// How the plays on the random starts came out.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct PlaySummary {
    /// Starts played.
    pub played: usize,
    /// Update interval, s.
    pub dt: f64,
    /// The plays.
    pub plays: Vec<RandomPlay>,
    /// Captures optimal vs optimal.
    pub captured_optimal: usize,
    /// |capture time - T| optimal vs optimal, s.
    pub optimal_error: Option<Stats>,
    /// Pseudo pursuer vs optimal evader minus optimal vs optimal, s.
    pub pursuer_loss: Option<Stats>,
    /// Pseudo pursuers that did not capture (escapes or timeouts).
    pub pursuer_no_capture: usize,
    /// Negative pursuer losses (below -1e-3 s).
    pub pursuer_negative: usize,
    /// Optimal vs optimal minus optimal pursuer vs pseudo evader, s.
    pub evader_loss: Option<Stats>,
    /// Negative evader losses (below -1e-3 s).
    pub evader_negative: usize,
    /// Updates at which an optimal player fell back to the pseudo law, per matchup.
    pub fallbacks: [usize; 3],
}

/// The random-start study.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct RandomStarts {
    /// The design.
    pub design: StartDesign,
    /// [`RESIDUAL_TOL`].
    pub residual_tol: f64,
    /// [`SAME_TOL`].
    pub same_tol: f64,
    /// Seed.
    pub seed: u64,
    /// Starts drawn.
    pub starts: usize,
    /// Draws rejected.
    pub rejected: usize,
    /// Solved right (residual and T).
    pub right: usize,
    /// Drawn extremals without a fold.
    pub fold_free: usize,
    /// Of those, solved right.
    pub right_fold_free: usize,
    /// Drawn extremal found by the cold solve or among all extremals.
    pub listed: usize,
    /// Of those, past a fold.
    pub listed_past_a_fold: usize,
    /// The shortest drawn extremal past a fold, s (infinite when none).
    pub shortest_folded: f64,
    /// Drawn extremal not found, by what was found instead.
    pub not_listed: BTreeMap<String, usize>,
    /// Not solved right, by reason: [fold-free, past a fold].
    pub failures: BTreeMap<String, [usize; 2]>,
    /// The plays.
    pub plays: PlaySummary,
    /// Measured cold-solve times (provenance).
    pub solve_times: SolveTimes,
    /// The cases drawn.
    #[serde(skip)]
    pub cases: Vec<Case>,
}

impl RandomStarts {
    /// Percentage `k` of `n` (0 when n = 0).
    pub fn share(k: usize, n: usize) -> f64 {
        100.0 * k as f64 / n.max(1) as f64
    }
}

/// The settings of [`run`].
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Config {
    /// The design.
    pub design: StartDesign,
    /// Starts.
    pub starts: usize,
    /// Seed.
    pub seed: u64,
    /// Starts played.
    pub plays: usize,
    /// Their update interval, s.
    pub play_dt: f64,
}

impl Default for Config {
    /// The report's: [`STARTS`], [`SEED`], [`PLAYS`], [`PLAY_DT`].
    fn default() -> Self {
        Config {
            design: StartDesign::default(),
            starts: STARTS,
            seed: SEED,
            plays: PLAYS,
            play_dt: PLAY_DT,
        }
    }
}

/// Draws, solves and plays (module docs); `shooter` solves with capture radius
/// `capture_radius`, ft.
pub fn run(shooter: &Shooter, capture_radius: f64, config: &Config) -> RandomStarts {
    let model = shooter.model();
    let r = capture_radius;
    let drawn = draw(model, r, &config.design, config.starts, config.seed);
    let results = map(&drawn.cases, |c| solve_case(shooter, c));
    let n = results.len();
    let folded = |c: &CaseResult| c.drawn_folds != Some(0);
    let right = results.iter().filter(|c| c.right).count();
    let fold_free = results.iter().filter(|c| !folded(c)).count();
    let right_fold_free = results.iter().filter(|c| !folded(c) && c.right).count();
    let shortest_folded = drawn
        .cases
        .iter()
        .zip(&results)
        .filter(|(_, c)| folded(c))
        .map(|(case, _)| case.duration)
        .fold(f64::INFINITY, f64::min);
    let listed = results.iter().filter(|c| c.listed).count();
    let listed_past_a_fold = results.iter().filter(|c| c.listed && folded(c)).count();
    let mut not_listed: BTreeMap<String, usize> = BTreeMap::new();
    for c in results.iter().filter(|c| !c.listed) {
        let key = match (&c.result, c.all_count) {
            (Ok(_), Some(k)) => format!("other extremals only ({k} listed)"),
            (Ok(_), None) => "other extremal".to_string(),
            (Err(e), _) => e.reason().to_string(),
        };
        *not_listed.entry(key).or_default() += 1;
    }
    let mut failures: BTreeMap<String, [usize; 2]> = BTreeMap::new();
    for c in results.iter().filter(|c| !c.right) {
        let key = match &c.result {
            Ok(_) => "another extremal (different T)".to_string(),
            Err(e) => e.reason().to_string(),
        };
        failures.entry(key).or_default()[usize::from(folded(c))] += 1;
    }
    let mut secs: Vec<f64> = results.iter().map(|c| c.seconds).collect();
    secs.sort_by(f64::total_cmp);
    let pick = |k: usize| secs.get(k).copied().unwrap_or(f64::NAN);
    let solve_times = SolveTimes {
        median: pick(secs.len() / 2),
        p90: pick(secs.len() * 9 / 10),
        max: secs.last().copied().unwrap_or(f64::NAN),
    };
    // Plays on the first `plays` starts solved right and fold-free.
    let chosen: Vec<(Case, f64)> = drawn
        .cases
        .iter()
        .zip(&results)
        .filter(|(_, c)| c.right && !folded(c))
        .take(config.plays)
        .map(|(case, c)| (*case, c.result.as_ref().map_or(0.0, |e| e.duration)))
        .collect();
    let played = map(&chosen, |(case, t)| {
        MATCHUPS.map(|laws| play(model, r, &case.start, laws, config.play_dt, t + 10.0))
    });
    let plays = summarise_plays(&chosen, &played, config.play_dt);
    RandomStarts {
        design: config.design,
        residual_tol: RESIDUAL_TOL,
        same_tol: SAME_TOL,
        seed: config.seed,
        starts: n,
        rejected: drawn.rejected,
        right,
        fold_free,
        right_fold_free,
        listed,
        listed_past_a_fold,
        shortest_folded,
        not_listed,
        failures,
        plays,
        solve_times,
        cases: drawn.cases,
    }
}

fn summarise_plays(
    chosen: &[(Case, f64)],
    played: &[[super::optimal_play::Played; 3]],
    dt: f64,
) -> PlaySummary {
    let fallbacks: [usize; 3] =
        core::array::from_fn(|k| played.iter().map(|p| p[k].fallbacks).sum());
    let times: Vec<[Option<f64>; 3]> = played.iter().map(|p| p.map(|x| x.capture_time)).collect();
    let oo_err: Vec<f64> = chosen
        .iter()
        .zip(&times)
        .filter_map(|((_, t), p)| p[0].map(|tc| (tc - t).abs()))
        .collect();
    let loss_p: Vec<f64> = times
        .iter()
        .filter_map(|p| p[1].zip(p[0]).map(|(a, b)| a - b))
        .collect();
    let loss_e: Vec<f64> = times
        .iter()
        .filter_map(|p| p[0].zip(p[2]).map(|(a, b)| a - b))
        .collect();
    let no_cap = |k: usize| times.iter().filter(|p| p[k].is_none()).count();
    debug_assert_eq!(MATCHUPS[1], [Law::Pseudo, Law::Optimal]);
    PlaySummary {
        played: chosen.len(),
        dt,
        plays: chosen
            .iter()
            .zip(&times)
            .map(|((c, t), p)| RandomPlay {
                terminal: c.terminal,
                duration: *t,
                times: *p,
            })
            .collect(),
        captured_optimal: chosen.len() - no_cap(0),
        optimal_error: Stats::of(&oo_err),
        pursuer_loss: Stats::of(&loss_p),
        pursuer_no_capture: no_cap(1),
        pursuer_negative: loss_p.iter().filter(|v| **v < -1e-3).count(),
        evader_loss: Stats::of(&loss_e),
        evader_negative: loss_e.iter().filter(|v| **v < -1e-3).count(),
        fallbacks,
    }
}

impl Case {
    /// As [`TerminalParams`].
    pub fn params(&self) -> TerminalParams {
        TerminalParams::new(self.terminal)
    }
}
