//! Optimal play from the Runs 1-4 starts: the open-loop minimax extremals through each 10 s
//! start (the boundary-value problem of Ch. IV solved by [`Shooter`]: S1..S7 and T), every
//! extremal through it ([`Shooter::solve_all`]), where the field of extremals folds and
//! where each player's conjugate point lies (the Jacobi condition), and the feedback plays
//! optimal vs optimal, pseudo-optimal (Ch. VII) pursuer vs optimal evader and optimal
//! pursuer vs pseudo-optimal evader, with what each player loses on the pseudo law.
//!
//! The saddle point among several extremals follows [`SADDLE_RULE`].
//!
//! ```no_run
//! use dogfight_core::solve::shoot::{ShootOptions, Shooter};
//! use dogfight_core::study::{chapter7, optimal_play};
//! use dogfight_core::model::Standard;
//! use dogfight_core::GameParams;
//! let params = GameParams::default();
//! let r = params.capture_radius;
//! let shooter = Shooter::new(Standard::new(&params), r, ShootOptions::default()).unwrap();
//! let study = optimal_play::run(&shooter, r, &chapter7::starts(&params).unwrap());
//! // Run 1: the cold solve recovers the thesis's extremal (S of the run, T = 10 s)
//! assert_eq!(study.runs[0].thesis_extremal, optimal_play::ThesisExtremal::Answer);
//! ```

use serde::Serialize;

use super::map;
use crate::game::THESIS_RUNS;
use crate::model::{Lift, Standard};
use crate::solve::engage::{self, EngageOptions, EngageProblem, Outcome};
use crate::solve::optimal::Optimal;
use crate::solve::shoot::jacobi::Conjugate;
use crate::solve::shoot::{saddle_index, Extremal, Method, Shooter, Verification, SADDLE_RULE};
use crate::strategy::pseudo::{Pseudo, Variant};
use crate::strategy::Strategy;

/// Update interval of the Runs 1-4 plays, s.
pub const DT: f64 = 0.01;
/// The plays run to the solved T plus this, s (to [`NO_SOLUTION_HORIZON`] without one).
pub const HORIZON_MARGIN: f64 = 5.0;
/// The plays' horizon when the start has no solution, s.
pub const NO_SOLUTION_HORIZON: f64 = 20.0;
/// Resolution of the fold and conjugate-point times, s.
pub const LOCATE_TOL: f64 = 1e-3;
/// The thesis extremal: S1..S7 within this of the run's and T within this of 10 s.
pub const THESIS_TOL: f64 = 1e-6;
/// The thesis's duration of each run, s (Appendix C).
pub const THESIS_DURATION: f64 = 10.0;

/// Who plays which law in [`play`].
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum Law {
    /// [`Optimal`]: re-solves the extremal at every update and applies its controls.
    Optimal,
    /// The Ch. VII pseudo-optimal law.
    Pseudo,
}

/// The three matchups `[pursuer, evader]`: optimal vs optimal, pseudo vs optimal, optimal
/// vs pseudo.
pub const MATCHUPS: [[Law; 2]; 3] = [
    [Law::Optimal, Law::Optimal],
    [Law::Pseudo, Law::Optimal],
    [Law::Optimal, Law::Pseudo],
];

/// How a [`play`] ended.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Played {
    /// The capture time, if captured before the time limit, s.
    pub capture_time: Option<f64>,
    /// Updates at which an `optimal` player fell back to the pseudo law (no solution).
    pub fallbacks: usize,
}

/// Flies `[pursuer, evader]` laws from `start` with updates every `dt` s until capture or
/// `max_time`.
pub fn play(
    model: &Standard,
    capture_radius: f64,
    start: &[[f64; 6]; 2],
    laws: [Law; 2],
    dt: f64,
    max_time: f64,
) -> Played {
    let opts = EngageOptions {
        dt,
        max_time,
        ..EngageOptions::default()
    };
    let Ok(ep) = EngageProblem::from_states(model.clone(), *start, capture_radius, opts) else {
        return Played {
            capture_time: None,
            fallbacks: 0,
        };
    };
    let (mut op, mut oe) = (Optimal::new(), Optimal::new());
    let (mut pp, mut pe) = (Pseudo::new(Variant::Pseudo), Pseudo::new(Variant::Pseudo));
    let sol = {
        let p: &mut dyn Strategy<Standard, 6> = match laws[0] {
            Law::Optimal => &mut op,
            Law::Pseudo => &mut pp,
        };
        let e: &mut dyn Strategy<Standard, 6> = match laws[1] {
            Law::Optimal => &mut oe,
            Law::Pseudo => &mut pe,
        };
        engage::simulate(&ep, p, e)
    };
    Played {
        capture_time: (sol.outcome == Outcome::Captured)
            .then_some(sol.capture_time)
            .flatten(),
        fallbacks: op.stats.fallback + oe.stats.fallback,
    }
}

/// A lift control.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct LiftSummary {
    /// C_L.
    pub cl: f64,
    /// Bank angle mu, rad.
    pub mu: f64,
}

/// Both players' controls at the start.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Controls {
    /// The pursuer's.
    pub pursuer: LiftSummary,
    /// The evader's.
    pub evader: LiftSummary,
}

/// What an [`Extremal`] tells, as data.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct ExtremalSummary {
    /// S1..S7.
    pub terminal: [f64; 7],
    /// T, s.
    pub duration: f64,
    /// Scaled residual.
    pub residual: f64,
    /// Iterations spent.
    pub iterations: usize,
    /// How it was reached.
    pub method: Method,
    /// Folds of the field of extremals along it.
    pub folds: Option<usize>,
    /// Each player's conjugate points as a reply to the other's open-loop play.
    pub conjugate_points: Option<Conjugate>,
    /// Neither player has one.
    pub open_loop_saddle: Option<bool>,
    /// Its check.
    pub verification: Option<Verification>,
    /// Controls at the start.
    pub controls: Controls,
}

impl From<&Extremal> for ExtremalSummary {
    fn from(e: &Extremal) -> Self {
        let lift = |u: &Lift| LiftSummary { cl: u.cl, mu: u.mu };
        ExtremalSummary {
            terminal: e.terminal.to_array(),
            duration: e.duration,
            residual: e.residual,
            iterations: e.iterations,
            method: e.method,
            folds: e.folds,
            conjugate_points: e.conjugate,
            open_loop_saddle: e.conjugate.map(|c| c.none()),
            verification: e.verification,
            controls: Controls {
                pursuer: lift(&e.controls[0]),
                evader: lift(&e.controls[1]),
            },
        }
    }
}

impl ExtremalSummary {
    /// `[S1..S7, T]`.
    pub fn unknowns(&self) -> [f64; 8] {
        let s = self.terminal;
        [s[0], s[1], s[2], s[3], s[4], s[5], s[6], self.duration]
    }
}

/// Where the thesis's extremal (the run's S1..S7, T = 10 s) was found.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum ThesisExtremal {
    /// The cold solve's answer.
    Answer,
    /// Among the extremals of the full search, not the answer.
    Listed,
    /// Not found.
    NotFound,
}

/// The cold solve.
#[derive(Debug, Clone, PartialEq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum Solved {
    /// An extremal.
    Found(ExtremalSummary),
    /// None.
    Failed {
        /// `SolveError::reason`.
        reason: &'static str,
        /// The error's text.
        message: String,
    },
}

impl Solved {
    /// The extremal, if found.
    pub fn extremal(&self) -> Option<&ExtremalSummary> {
        match self {
            Solved::Found(e) => Some(e),
            Solved::Failed { .. } => None,
        }
    }
}

/// An extremal of the full search through a start.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Listed {
    /// The extremal.
    pub extremal: ExtremalSummary,
    /// It is the thesis's.
    pub thesis: bool,
    /// Time before capture at which its field of extremals first folds (the determinant of
    /// the shooting Jacobian changes sign), s, when it has a fold.
    pub first_fold_before_capture: Option<f64>,
}

/// One run.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct RunPlay {
    /// 1..=4.
    pub run: usize,
    /// The cold solve.
    pub solve: Solved,
    /// The full search (every extremal found through the start).
    pub extremals: Vec<Listed>,
    /// Where the thesis's extremal was found.
    pub thesis_extremal: ThesisExtremal,
    /// The saddle point's index in `extremals` by [`SADDLE_RULE`].
    pub saddle: Option<usize>,
    /// Time before capture of the pursuer's first conjugate point on the cold solve's
    /// extremal, s.
    pub pursuer_conjugate_before_capture: Option<f64>,
    /// The same for the evader, s.
    pub evader_conjugate_before_capture: Option<f64>,
    /// Capture times of [`MATCHUPS`], s.
    pub times: [Option<f64>; 3],
    /// Fallback updates of [`MATCHUPS`].
    pub fallbacks: [usize; 3],
}

impl RunPlay {
    /// Pseudo pursuer vs optimal evader minus optimal vs optimal, s.
    pub fn pursuer_loss(&self) -> Option<f64> {
        self.times[1].zip(self.times[0]).map(|(a, b)| a - b)
    }

    /// Optimal vs optimal minus optimal pursuer vs pseudo evader, s.
    pub fn evader_loss(&self) -> Option<f64> {
        self.times[0].zip(self.times[2]).map(|(a, b)| a - b)
    }

    /// The thesis's extremal among those found, if any.
    pub fn thesis(&self) -> Option<&Listed> {
        self.extremals.iter().find(|l| l.thesis)
    }
}

/// The optimal-play study of Runs 1-4.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct OptimalPlay {
    /// Update interval of the plays, s.
    pub dt: f64,
    /// The thesis's duration of the runs, s ([`THESIS_DURATION`]).
    pub thesis_duration: f64,
    /// How the saddle point is chosen.
    pub saddle_rule: &'static str,
    /// Runs 1-4.
    pub runs: Vec<RunPlay>,
    /// Fallback updates of [`MATCHUPS`] over the runs.
    pub fallbacks: [usize; 3],
}

impl OptimalPlay {
    /// (least, largest) time before capture of the evader's conjugate point over the runs
    /// that have one, with those runs.
    pub fn evader_conjugate_range(&self) -> Option<(f64, f64, Vec<usize>)> {
        let v: Vec<(usize, f64)> = self
            .runs
            .iter()
            .filter_map(|r| r.evader_conjugate_before_capture.map(|t| (r.run, t)))
            .collect();
        if v.is_empty() {
            return None;
        }
        let lo = v.iter().map(|x| x.1).fold(f64::INFINITY, f64::min);
        let hi = v.iter().map(|x| x.1).fold(f64::NEG_INFINITY, f64::max);
        Some((lo, hi, v.iter().map(|x| x.0).collect()))
    }
}

fn is_thesis(run: usize, e: &ExtremalSummary) -> bool {
    (0..7).all(|k| (e.terminal[k] - THESIS_RUNS[run][k]).abs() <= THESIS_TOL)
        && (e.duration - THESIS_DURATION).abs() <= THESIS_TOL
}

/// The time-to-go (of `duration`) at which `count` first becomes positive, by bisection on
/// the length of the path from capture: `count(tau)` counts sign changes along the path of
/// the same S shortened to tau seconds. `None` when `count(duration)` is 0 or fails.
fn first_change(duration: f64, count: impl Fn(f64) -> Option<usize>) -> Option<f64> {
    if count(duration)? == 0 {
        return None;
    }
    let (mut lo, mut hi) = (0.0, duration);
    while hi - lo > LOCATE_TOL {
        let mid = 0.5 * (lo + hi);
        if count(mid)? >= 1 {
            hi = mid;
        } else {
            lo = mid;
        }
    }
    Some(0.5 * (lo + hi))
}

fn with_duration(e: &ExtremalSummary, tau: f64) -> [f64; 8] {
    let mut x = e.unknowns();
    x[7] = tau;
    x
}

fn run_one(shooter: &Shooter, capture_radius: f64, run: usize, start: &[[f64; 6]; 2]) -> RunPlay {
    let model = shooter.model();
    let e = shooter.solve(start);
    let all = shooter.solve_all(start).unwrap_or_default();
    let horizon = e
        .as_ref()
        .map_or(NO_SOLUTION_HORIZON, |e| e.duration + HORIZON_MARGIN);
    let played = MATCHUPS.map(|laws| play(model, capture_radius, start, laws, DT, horizon));
    let solve = match &e {
        Ok(e) => Solved::Found(e.into()),
        Err(err) => Solved::Failed {
            reason: err.reason(),
            message: err.to_string(),
        },
    };
    let extremals: Vec<Listed> = all
        .iter()
        .map(|x| {
            let s = ExtremalSummary::from(x);
            Listed {
                thesis: is_thesis(run, &s),
                first_fold_before_capture: match s.folds {
                    Some(k) if k > 0 => first_change(s.duration, |tau| {
                        shooter.count_folds(&with_duration(&s, tau))
                    }),
                    _ => None,
                },
                extremal: s,
            }
        })
        .collect();
    let thesis_extremal = if solve.extremal().is_some_and(|s| is_thesis(run, s)) {
        ThesisExtremal::Answer
    } else if extremals.iter().any(|l| l.thesis) {
        ThesisExtremal::Listed
    } else {
        ThesisExtremal::NotFound
    };
    let conj = |who: usize| {
        let s = solve.extremal()?;
        let c = s.conjugate_points?;
        if [c.pursuer, c.evader][who] == 0 {
            return None;
        }
        first_change(s.duration, |tau| {
            shooter
                .conjugate_points(&with_duration(s, tau))
                .map(|c| [c.pursuer, c.evader][who])
        })
    };
    RunPlay {
        run: run + 1,
        pursuer_conjugate_before_capture: conj(0),
        evader_conjugate_before_capture: conj(1),
        saddle: saddle_index(&all),
        solve,
        extremals,
        thesis_extremal,
        times: played.map(|p| p.capture_time),
        fallbacks: played.map(|p| p.fallbacks),
    }
}

/// Solves and plays from each of `starts` (the Runs 1-4 starts, [`super::chapter7::starts`]);
/// `shooter` solves with capture radius `capture_radius`, ft.
pub fn run(shooter: &Shooter, capture_radius: f64, starts: &[[[f64; 6]; 2]]) -> OptimalPlay {
    let idx: Vec<usize> = (0..starts.len()).collect();
    let runs = map(&idx, |&i| run_one(shooter, capture_radius, i, &starts[i]));
    OptimalPlay {
        dt: DT,
        thesis_duration: THESIS_DURATION,
        saddle_rule: SADDLE_RULE,
        fallbacks: core::array::from_fn(|k| runs.iter().map(|r| r.fallbacks[k]).sum()),
        runs,
    }
}
