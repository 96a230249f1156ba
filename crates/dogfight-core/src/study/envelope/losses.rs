//! The losses of each comparison law against the optimal opponent ([`LawLoss`]), played at a
//! seeded subsample of the captured starts once the classes are known (drawn as the
//! verification draws, [`subsample`]: the first
//! [`EnvelopeOptions::verify_samples`](super::EnvelopeOptions::verify_samples) of them are
//! the verified starts). Every play is an independent item (cell, law, side), mapped in
//! input order, so that the few long plays run side by side and the result does not depend
//! on the number of threads.

use std::time::Instant;

use super::verify::subsample;
use super::{EnvelopeProblem, EnvelopeSolution, LawLoss};
use crate::study::map;

/// The cells of the loss subsample of `s`
/// ([`EnvelopeOptions::loss_samples`](super::EnvelopeOptions::loss_samples) of its captured
/// starts), in cell order.
pub fn loss_cells(p: &EnvelopeProblem, s: &EnvelopeSolution) -> Vec<usize> {
    subsample(s, p.options.loss_samples, p.options.seed)
}

/// Plays the losses at the cells of [`loss_cells`] and sets their
/// [`Cell::losses`](super::Cell::losses): each comparison law as pursuer against the optimal
/// evader and as evader against the optimal pursuer, the optimal side started from the
/// cell's extremal with bounded retries ([`crate::solve::optimal::ColdRetry`]).
pub fn play_losses(p: &EnvelopeProblem, s: &mut EnvelopeSolution) {
    let clock = Instant::now();
    let cells = loss_cells(p, s);
    let laws = &p.options.laws;
    let items: Vec<(usize, usize, bool)> = cells
        .iter()
        .flat_map(|&k| (0..laws.len()).flat_map(move |l| [(k, l, true), (k, l, false)]))
        .collect();
    let sol = &*s;
    let times = map(&items, |&(k, l, as_pursuer)| {
        let e = sol.cells[k].extremal.expect("loss cells are captured");
        p.play_optimal(k, &laws[l], as_pursuer, Some(&e))
    });
    let mut times = times.chunks_exact(2);
    for &k in &cells {
        let value = s.cells[k].value().expect("loss cells are captured");
        s.cells[k].losses = (0..laws.len())
            .map(|_| {
                let t = times.next().expect("two plays per law");
                Some(LawLoss::new(value, t[0], t[1]))
            })
            .collect();
    }
    s.work.loss_plays = items.len();
    s.timings.losses = clock.elapsed().as_secs_f64();
}
