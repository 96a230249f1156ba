//! Randomised starts for the statistics of the boundary-value solver (issue 5): each start
//! is drawn by backward integration ([`crate::solve::backward`]) from random terminal
//! parameters on the usable part of the capture sphere, so its extremal (S, T) is known.
//!
//! The range ([`StartRange::default`]): S1 in [700, 1300] ft/s, S2 in [-0.3, 0.3] rad,
//! S3 in [-0.3, 0.3] rad, S4 in [-0.8, 0.8] rad, S5 in [600, 1200] ft/s, S6 in [-0.3, 0.3]
//! rad, S7 in [-0.8, 0.8] rad (the evader heading away from the pursuer's terminal heading
//! by at most 46 degrees, as in all four thesis runs), all uniform; closing speed at capture (Eq. 4-97) at least
//! 100 ft/s; duration T uniform in [2, 12] s. A draw whose backward path does not complete
//! (it enters the capture sphere before t_f or leaves the domain limits) is no valid start
//! and is drawn again (counted in [`Draw::rejected`]). Deterministic for a seed.

use super::{Extremal, Shooter, SolveError};
use crate::model::Standard;
use crate::solve::backward::{self, BackwardOptions, BackwardProblem, Record, Stop};
use crate::solve::engage::{self, EngageOptions, EngageProblem, Outcome};
use crate::strategy::optimal::Optimal;
use crate::strategy::pseudo::{Pseudo, Variant};
use crate::strategy::Strategy;
use crate::TerminalParams;

/// The ranges of the random terminal parameters and durations.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct StartRange {
    /// (lo, hi) of S1..S7.
    pub s: [(f64, f64); 7],
    /// (lo, hi) of T, s.
    pub duration: (f64, f64),
    /// Least closing speed at capture, ft/s.
    pub min_closing: f64,
}

impl StartRange {
    /// As the default with the evader's terminal heading S7 anywhere in [-pi, pi] (head-on
    /// and crossing captures included).
    pub fn wide() -> Self {
        let mut r = StartRange::default();
        r.s[6] = (-core::f64::consts::PI, core::f64::consts::PI);
        r
    }
}

impl Default for StartRange {
    fn default() -> Self {
        StartRange {
            s: [
                (700.0, 1300.0),
                (-0.3, 0.3),
                (-0.3, 0.3),
                (-0.8, 0.8),
                (600.0, 1200.0),
                (-0.3, 0.3),
                (-0.8, 0.8),
            ],
            duration: (2.0, 12.0),
            min_closing: 100.0,
        }
    }
}

/// One random start with the extremal it was drawn from.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Case {
    /// S1..S7 of the drawn extremal.
    pub terminal: [f64; 7],
    /// Its duration T, s.
    pub duration: f64,
    /// `[x_P, x_E]` at its start.
    pub start: [[f64; 6]; 2],
}

/// The valid starts drawn and how many draws were rejected.
#[derive(Debug, Clone, PartialEq)]
pub struct Draw {
    /// The starts.
    pub cases: Vec<Case>,
    /// Draws whose backward path did not complete.
    pub rejected: usize,
}

/// SplitMix64.
#[derive(Debug, Clone, Copy)]
pub struct Rng(u64);

impl Rng {
    /// A generator from a seed.
    pub fn new(seed: u64) -> Self {
        Rng(seed)
    }

    /// Uniform in [lo, hi).
    pub fn uniform(&mut self, lo: f64, hi: f64) -> f64 {
        self.0 = self.0.wrapping_add(0x9E37_79B9_7F4A_7C15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
        z ^= z >> 31;
        lo + (hi - lo) * ((z >> 11) as f64 / (1u64 << 53) as f64)
    }
}

/// Draws `n` valid starts (at most `20 n` draws).
pub fn draw(
    model: &Standard,
    capture_radius: f64,
    range: &StartRange,
    n: usize,
    seed: u64,
) -> Draw {
    let mut rng = Rng::new(seed);
    let mut cases = Vec::with_capacity(n);
    let mut rejected = 0;
    let opts = BackwardOptions {
        record: Record::Ends,
        ..BackwardOptions::default()
    };
    for _ in 0..20 * n.max(1) {
        if cases.len() >= n {
            break;
        }
        let s: [f64; 7] = core::array::from_fn(|k| rng.uniform(range.s[k].0, range.s[k].1));
        let duration = rng.uniform(range.duration.0, range.duration.1);
        let tp = TerminalParams::new(s);
        if tp.closing_speed() < range.min_closing {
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
        cases.push(Case {
            terminal: s,
            duration,
            start: [sol.start.y[0], sol.start.y[2]],
        });
    }
    Draw { cases, rejected }
}

/// What the solver made of one case.
#[derive(Debug, Clone, PartialEq)]
pub struct CaseResult {
    /// The solve.
    pub result: Result<Extremal, SolveError>,
    /// Converged to residual <= 1e-8 with T within 1e-6 s of the drawn one.
    pub right: bool,
    /// The drawn extremal (S1..S7 within 1e-6, T within 1e-6 s, residual <= 1e-8) is the
    /// solve's answer or one of the extremals [`Shooter::solve_all`] lists (run only when
    /// the answer is not the drawn one).
    pub listed: bool,
    /// How many extremals [`Shooter::solve_all`] listed, when it ran.
    pub all_count: Option<usize>,
    /// Folds of the drawn extremal (sign changes of the shooting Jacobian's determinant).
    pub drawn_folds: Option<usize>,
    /// Wall-clock time of the solve, s.
    pub seconds: f64,
}

/// Solves one case cold.
pub fn solve_case(shooter: &Shooter, case: &Case) -> CaseResult {
    let x: [f64; super::NX] = core::array::from_fn(|k| {
        if k < 7 {
            case.terminal[k]
        } else {
            case.duration
        }
    });
    let drawn_folds = shooter.count_folds(&x);
    let t0 = std::time::Instant::now();
    let result = shooter.solve(&case.start);
    let seconds = t0.elapsed().as_secs_f64();
    let right = matches!(&result, Ok(e) if e.residual <= 1e-8
        && (e.duration - case.duration).abs() <= 1e-6);
    let is_drawn = |e: &Extremal| e.residual <= 1e-8 && super::same_unknowns(&e.unknowns(), &x);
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

/// Who plays which law in [`play`].
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Law {
    /// [`Optimal`].
    Optimal,
    /// The Ch. VII pseudo-optimal law.
    Pseudo,
}

/// How a [`play`] ended.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Played {
    /// The capture time, if captured before the time limit.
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
