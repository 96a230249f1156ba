//! The experiments of the report, each computed once into a typed value (no I/O, no
//! printing), which `dogfight-io` renders as Markdown, HTML, JSON, CSV and figures:
//!
//! - [`chapter7`]: Chapter VII reproduced (Runs 1-4 backward with every model, forward with
//!   the pseudo-optimal law and its variations, sensitivity tables, the thesis's numbers);
//! - [`optimal_play`]: the open-loop minimax extremals through the Runs 1-4 starts and the
//!   feedback plays optimal vs optimal, pseudo vs optimal, optimal vs pseudo;
//! - [`random_starts`]: the boundary-value solver on starts drawn by backward integration
//!   from random terminal parameters;
//! - [`envelope`]: the standard model's Value over a 2-D slice of starts (issue 16), by
//!   continuation of the field of extremals across a grid;
//! - [`capture_region`]: the vectogram game of kind over a (rho, v_r, v_t) grid, verified by
//!   play and by a level set, and the Runs 2-3 pseudo-law engagements in those coordinates.
//!
//! Ensembles (runs, random starts, plays) are mapped over their items in input order; with
//! the `parallel` feature on rayon's pool. Every item is independent of the others, so the
//! results do not depend on the number of threads.

pub mod capture_region;
pub mod chapter7;
pub mod envelope;
pub mod optimal_play;
pub mod random_starts;

/// `f` over `items`, results in input order: on rayon's pool with the `parallel` feature,
/// serially without.
#[cfg(feature = "parallel")]
pub(crate) fn map<T: Sync, R: Send>(items: &[T], f: impl Fn(&T) -> R + Sync + Send) -> Vec<R> {
    use rayon::prelude::*;
    items.par_iter().map(f).collect()
}

/// `f` over `items`, results in input order: on rayon's pool with the `parallel` feature,
/// serially without.
#[cfg(not(feature = "parallel"))]
pub(crate) fn map<T: Sync, R: Send>(items: &[T], f: impl Fn(&T) -> R + Sync + Send) -> Vec<R> {
    items.iter().map(f).collect()
}
