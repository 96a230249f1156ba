//! The verification by independent means at a seeded subsample of captured starts.

use serde::Serialize;

use super::attempt::OptimalPlay;
use super::{Class, EnvelopeProblem, EnvelopeSolution, LANDING_TOL, PLAY_TOL, SAME_TOL};
use crate::game::TerminalParams;
use crate::geom::wrap_angle;
use crate::rng;
use crate::solve::backward::{self, BackwardOptions, BackwardProblem, Record, Stop};
use crate::solve::shoot::{invariants, SolveError, NX};
use crate::study::map;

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
    /// The folds of the cold solve's extremal (`Shooter::solve` returns the first extremal
    /// found, folds and all, where its search found none without a fold: then it is not the
    /// envelope's, which is fold-free by the rule).
    pub cold_folds: Option<usize>,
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
    let pool: Vec<usize> = (0..s.cells.len())
        .filter(|&k| s.cells[k].class == Class::Captured)
        .collect();
    draw(pool, count, seed)
}

/// `count` of `pool` drawn without replacement (a partial Fisher-Yates shuffle on stream 0
/// of `seed`), in increasing order. The first m draws do not depend on `count` >= m, so a
/// smaller subsample of the same pool is part of a larger one.
pub(super) fn draw(mut pool: Vec<usize>, count: usize, seed: u64) -> Vec<usize> {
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

/// Verifies the envelope at the subsample of [`EnvelopeOptions::verify_samples`](super::EnvelopeOptions::verify_samples) captured
/// starts (module docs). With `plays` false the plays are skipped (their fields `None`).
/// The plays' `optimal` is the losses' opponent ([`super::play_losses`]), started from the
/// cell's extremal; where the pseudo law's losses were played at the cell, its two plays
/// are theirs.
pub fn verify(p: &EnvelopeProblem, s: &EnvelopeSolution, plays: bool) -> Verification {
    let cells = subsample(s, p.options.verify_samples, p.options.seed);
    let pseudo = p.options.laws.iter().position(|l| l == "pseudo");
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
        let cold_folds = cold.as_ref().ok().and_then(|c| c.folds);
        let cold_same = cold.as_ref().is_ok_and(|c| {
            c.folds.is_none_or(|f| f == 0) && same_unknowns(&c.unknowns(), &e.unknowns())
        });
        let seed = OptimalPlay::Opponent(Some(&e));
        // The pseudo law's plays against the optimal opponent are its losses' where they
        // were played (the same plays, `play_optimal`).
        let played = pseudo.and_then(|l| s.cells[k].losses.get(l).copied().flatten());
        let (optimal, pseudo_pursuer, pseudo_evader) = if plays {
            (
                p.play(k, ["optimal", "optimal"], seed),
                played.map_or_else(
                    || p.play_optimal(k, "pseudo", true, Some(&e)).0,
                    |l| l.pursuer_time,
                ),
                played.map_or_else(
                    || p.play_optimal(k, "pseudo", false, Some(&e)).0,
                    |l| l.evader_time,
                ),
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
            cold_folds,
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
