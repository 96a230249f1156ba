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
//!    from both ends (so the lattice is mirror-symmetric), where the vectogram Value is at
//!    most max_time and the pseudo law on both sides ([`SEED_FLIGHT`], the first of the
//!    cold solve's guess flights) captures within max_time + late_margin. A failed cold
//!    solve costs a hundred successful warm ones, and where the vectogram says capture but
//!    the pseudo flight does not capture, the seeds' cold solves fail nearly always (on
//!    the thesis head-on slice all of them: BENCHMARKS.md); a start the front does not
//!    reach is then classed by play, as any other.
//! 2. **Warm waves.** Every unsolved cell next to (8-neighbourhood) a cell solved in the
//!    previous wave is solved from its solved neighbours, in a fixed order: Newton from the
//!    neighbour's (S, T), then natural continuation in the target along the straight line
//!    from the neighbour's start to its own ([`crate::solve::shoot::continuation::natural`]).
//!    An answer is taken only if its field has no fold (the sign of det d(start)/d(S, t)
//!    is kept along it, [`Shooter::count_folds`]), as `solve` takes it. After the first
//!    answer the remaining donors are tried by Newton alone, so that a second fold-free
//!    extremal through the start is seen. Continuation spreads only from extremals with
//!    T <= max_time + [`EnvelopeOptions::late_margin`]: the cells beyond are `late` or
//!    `not_captured` in the slice whatever their extremal.
//! 3. **Cold where continuation fails or is ambiguous.** When the waves stop, the cells
//!    whose warm attempts all failed, from a neighbour whose Value is at most max_time, and
//!    the cells where two distinct fold-free extremals were found, are cold-solved. The
//!    extremal of a cell is chosen by `solve`'s rule ([`SADDLE_RULE`]): the cold solve's own
//!    choice first where one was made, then the warm ones in the order found. Each new or
//!    changed extremal starts new waves (a changed one is offered by Newton to the solved
//!    neighbours too, which are cold-solved in turn where that gives a second extremal).
//!    Each cell is cold-solved at most once.
//! 4. **Plays, per cell** ([`EnvelopeProblem::cell_plays`]). Every comparison law with both
//!    sides on it; where the field has no extremal, the evidence of play
//!    ([`crate::solve::engage`]): each pursuer law of [`EnvelopeOptions::laws`] (and
//!    `optimal`) against each evader law of the same set; a pursuer law captures when it
//!    captures within `max_time` against every evader law (the evader's best law among
//!    them; the pursuer's own law is tried first, its play being the diagonal's). Where
//!    some law captures and no cold solve was made yet, the cold solve is made
//!    (method `cold_after_play`; it does not spread: the plays of a cell depend only on the
//!    field and the cell, so they can be sharded and journaled).
//! 5. **Losses** ([`play_losses`]), once the classes are known: at a seeded subsample of the
//!    captured starts ([`EnvelopeOptions::loss_samples`], drawn as the verification draws),
//!    each law against the optimal opponent both ways ([`LawLoss`]), the optimal side
//!    started from the cell's extremal, with bounded cold retries
//!    ([`crate::solve::optimal::ColdRetry`]): a law that does not capture takes the optimal
//!    evader where no extremal is found, and a failed cold solve at every retry would cost
//!    seconds per play.
//!
//! Each wave, each batch of cold solves and each batch of plays is a list of independent
//! items mapped in input order (on rayon with the `parallel` feature), and
//! what enters a wave depends only on the results of earlier ones: the map is the same
//! whatever the number of threads. [`solve`] is [`EnvelopeProblem::value_field`], the plays
//! of every cell, [`assemble`] and [`play_losses`].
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

mod attempt;
mod cell;
mod field;
mod losses;
mod plays;
mod problem;
mod solve;
mod verify;

pub use cell::{
    Cell, CellExtremal, CellMethod, Class, EnvelopeSolution, Evidence, LawLoss, Timings, Work,
};
pub use field::{ValueField, SEED_FLIGHT};
pub use losses::{loss_cells, play_losses};
pub use plays::{CellPlays, ColdAfterPlay};
pub use problem::{Axis, EnvelopeOptions, EnvelopeProblem, EvaderStart, PursuerStart};
pub use solve::{assemble, solve};
pub use verify::{
    frame_free, frame_free_difference, same_unknowns, subsample, verify, Check, Verification,
};

#[cfg(doc)]
use crate::solve::optimal::Optimal;
use crate::solve::shoot::{Budget, ShootOptions};
#[cfg(doc)]
use crate::solve::shoot::{Shooter, SADDLE_RULE};

/// Most points on one axis.
pub const MAX_AXIS: usize = 1001;
/// Most cells of a slice.
pub const MAX_CELLS: usize = 250_000;
/// Most comparison laws.
pub const MAX_LAWS: usize = 8;
/// Most verified starts (and most starts of the loss subsample).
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
/// The bound on the main stages of a cold solve at a cell next to the front where
/// continuation failed (a third of [`ShootOptions::default`]'s): nearly all of them fail,
/// each to its budget, and on the example slices none found an extremal with the full
/// budget either (BENCHMARKS.md).
pub const BOUNDARY_BUDGET: Budget = Budget {
    max_iterations: 40,
    max_evaluations: 2000,
};
/// The homotopy allowance of those cold solves.
pub const BOUNDARY_BRANCH_BUDGET: Budget = Budget {
    max_iterations: 100,
    max_evaluations: 1500,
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
/// The solver options of `optimal` as the opponent in the losses and the verification's
/// plays: `base`'s tolerances and budgets without the verification, the fold count and a
/// wall-clock deadline (a guidance update needs neither; results must not depend on the
/// clock).
pub fn opponent_shoot(base: &ShootOptions) -> ShootOptions {
    ShootOptions {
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
