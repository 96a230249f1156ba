//! The Value field: the extremals over the slice by seeds, warm waves and cold solves, in
//! deterministic rounds (module docs of [`super`]). It is the global part of an envelope:
//! every cell's extremal may come from its neighbours', so it is computed whole, once per
//! run (also per shard); the plays per cell ([`super::plays`]) are independent of each other.

use std::time::Instant;

use super::attempt::{Attempt, OptimalPlay};
use super::verify::same_unknowns;
use super::{CellExtremal, CellMethod, EnvelopeProblem, Timings, Work};
use crate::study::map;

/// The flight a seed is played before its cold solve (pursuer, evader): Ch. VII's
/// pseudo-optimal law on both sides, the first of the cold solve's guess flights.
pub const SEED_FLIGHT: [&str; 2] = ["pseudo", "pseudo"];

/// The Value field of an envelope.
#[derive(Debug, Clone, PartialEq)]
pub struct ValueField {
    /// Per cell, the extremal chosen by `solve`'s rule among those found
    /// ([`EnvelopeProblem::value_field`]).
    pub extremals: Vec<Option<CellExtremal>>,
    /// Per cell, why the cold solve failed where one was made.
    pub reasons: Vec<Option<String>>,
    /// Per cell, whether a cold solve was made.
    pub cold_tried: Vec<bool>,
    /// Per cell, whether the start is inside (or on) the capture sphere.
    pub inside: Vec<bool>,
    /// Per cell, the vectogram model's closed-form Value (Eq. 6-95), s.
    pub vectogram: Vec<Option<f64>>,
    /// The work done.
    pub work: Work,
    /// Its timings (`value` and the warm and cold sums).
    pub timings: Timings,
}

/// What the warm attempts at one cell of a wave gave.
struct WarmResult {
    /// Distinct fold-free extremals in the order found.
    found: Vec<CellExtremal>,
    tried: u16,
    attempts: usize,
    successes: usize,
    evaluations: usize,
    failed_evaluations: usize,
    found_seconds: f64,
    failed_seconds: f64,
}

/// Adds `e` to `list` unless the same extremal is in it.
fn push_distinct(list: &mut Vec<CellExtremal>, e: CellExtremal) {
    if !list
        .iter()
        .any(|x| same_unknowns(&x.unknowns(), &e.unknowns()))
    {
        list.push(e);
    }
}

impl EnvelopeProblem {
    /// Whether continuation spreads from an extremal: T at most max_time + late_margin.
    fn spreads(&self, e: &CellExtremal) -> bool {
        e.value <= self.max_time + self.options.late_margin
    }

    /// The Value field (module docs of [`super`]).
    ///
    /// Where several distinct fold-free extremals are found at a cell (warm attempts from
    /// different neighbours converging to different ones), the cell is cold-solved and the
    /// extremal is chosen as [`Shooter::solve`](crate::solve::shoot::Shooter::solve)
    /// chooses ([`crate::solve::shoot::saddle_index`] on its own search, which comes first),
    /// then among the warm ones in the order found; a changed choice is offered to the
    /// neighbours as a new donor.
    pub fn value_field(&self) -> ValueField {
        let p = self;
        let n = p.cells();
        let clock = Instant::now();
        let mut work = Work::default();
        let mut timings = Timings::default();
        let inside: Vec<bool> = (0..n).map(|k| p.is_inside(k)).collect();
        let all: Vec<usize> = (0..n).collect();
        let vectogram: Vec<Option<f64>> = map(&all, |&k| {
            if inside[k] {
                Some(0.0)
            } else {
                p.vectogram_value(k)
            }
        });
        let mut sol: Vec<Option<CellExtremal>> = vec![None; n];
        let mut cands: Vec<Vec<CellExtremal>> = vec![Vec::new(); n];
        let mut reason: Vec<Option<String>> = vec![None; n];
        let mut cold_tried = vec![false; n];
        let mut ambiguous = vec![false; n];
        let mut warm_tried: Vec<u16> = vec![0; n];
        // The least Value among the neighbours a cell was warm-started from.
        let mut nearest: Vec<f64> = vec![f64::INFINITY; n];
        let mut wave = 0usize;

        // Seeds: the lattice where the vectogram Value says capture within max_time ...
        let li = EnvelopeProblem::lattice(p.x.n, p.options.seed_stride);
        let lj = EnvelopeProblem::lattice(p.y.n, p.options.seed_stride);
        let seeds: Vec<usize> = lj
            .iter()
            .flat_map(|&j| li.iter().map(move |&i| j * p.x.n + i))
            .filter(|&k| !inside[k] && vectogram[k].is_some_and(|t| t <= p.max_time))
            .collect();
        // ... and where the pseudo law on both sides captures within the horizon of
        // continuation (max_time + late_margin).
        let horizon = p.max_time + p.options.late_margin;
        let flights = map(&seeds, |&k| {
            p.play_until(k, SEED_FLIGHT, OptimalPlay::Registry, horizon)
                .is_some()
        });
        let seeds: Vec<usize> = seeds
            .iter()
            .zip(flights)
            .filter_map(|(&k, captures)| captures.then_some(k))
            .collect();
        let mut cold = seeds;
        let mut method = CellMethod::Seed;
        // Front: (cell, whether its extremal replaced another one).
        let mut front: Vec<(usize, bool)>;
        loop {
            // A batch of cold solves.
            let results = map(&cold, |&k| {
                let t = Instant::now();
                let (a, ev) = p.cold_at(k, method);
                (a, ev, t.elapsed().as_secs_f64())
            });
            work.cold_solves += cold.len();
            front = Vec::new();
            for (&k, (r, ev, secs)) in cold.iter().zip(results) {
                cold_tried[k] = true;
                work.cold_evaluations += ev;
                match r {
                    Attempt::Found(e) => {
                        work.cold_found += 1;
                        timings.cold_found += secs;
                        // solve's choice first, then the warm ones in the order found.
                        cands[k].retain(|x| !same_unknowns(&x.unknowns(), &e.unknowns()));
                        cands[k].insert(0, e);
                        let changed = sol[k].is_some_and(|s| s != e);
                        let new = sol[k].is_none();
                        sol[k] = Some(e);
                        reason[k] = None;
                        if new || changed {
                            front.push((k, changed));
                        }
                    }
                    Attempt::Failed(why) => {
                        timings.cold_failed += secs;
                        if sol[k].is_none() {
                            reason[k] = Some(why);
                        }
                    }
                }
            }
            // Warm waves until none finds anything new.
            while !front.is_empty() {
                wave += 1;
                work.waves += 1;
                // Unsolved neighbours of donors that spread; solved neighbours of changed
                // donors (Newton only, to find a second extremal).
                let mut cand: Vec<usize> = front
                    .iter()
                    .filter(|(k, _)| sol[*k].is_some_and(|e| p.spreads(&e)))
                    .flat_map(|&(k, changed)| {
                        let (inside, sol) = (&inside, &sol);
                        p.neighbours(k)
                            .filter(move |&c| !inside[c] && (sol[c].is_none() || changed))
                            .collect::<Vec<_>>()
                    })
                    .filter(|&c| sol[c].is_none() || !cold_tried[c])
                    .collect();
                cand.sort_unstable();
                cand.dedup();
                let changed: Vec<usize> = front.iter().filter(|f| f.1).map(|f| f.0).collect();
                // Donors: solved neighbours that spread, not tried yet (of solved cells: the
                // changed ones), in the fixed order.
                type Donors = Vec<(usize, usize, CellExtremal)>;
                let jobs: Vec<(usize, bool, Donors)> = cand
                    .iter()
                    .map(|&c| {
                        let solved = sol[c].is_some();
                        let donors: Donors = p
                            .neighbours(c)
                            .enumerate()
                            .filter(|(b, d)| {
                                sol[*d].is_some_and(|e| p.spreads(&e))
                                    && if solved {
                                        changed.contains(d)
                                    } else {
                                        warm_tried[c] & (1 << b) == 0
                                    }
                            })
                            .map(|(b, d)| (b, d, sol[d].expect("solved")))
                            .collect();
                        (c, solved, donors)
                    })
                    .filter(|(_, _, d)| !d.is_empty())
                    .collect();
                let w = wave;
                let results = map(&jobs, |(c, solved, donors)| {
                    let mut r = WarmResult {
                        found: Vec::new(),
                        tried: 0,
                        attempts: 0,
                        successes: 0,
                        evaluations: 0,
                        failed_evaluations: 0,
                        found_seconds: 0.0,
                        failed_seconds: 0.0,
                    };
                    for (b, d, e) in donors {
                        // After the first extremal (or at a solved cell): Newton only, and
                        // only while the first one spreads (a second extremal matters
                        // only where the class may depend on it).
                        let newton_only = *solved || !r.found.is_empty();
                        if newton_only && r.found.first().is_some_and(|f| !p.spreads(f)) {
                            break;
                        }
                        r.tried |= 1 << b;
                        r.attempts += 1;
                        let t = Instant::now();
                        let (x, ev) = p.warm_at(*c, *d, e, w, newton_only);
                        let secs = t.elapsed().as_secs_f64();
                        r.evaluations += ev;
                        match x {
                            Some(x) => {
                                r.successes += 1;
                                r.found_seconds += secs;
                                push_distinct(&mut r.found, x);
                            }
                            None => {
                                r.failed_evaluations += ev;
                                r.failed_seconds += secs;
                            }
                        }
                    }
                    r
                });
                for (c, _, donors) in &jobs {
                    for (_, _, e) in donors {
                        nearest[*c] = nearest[*c].min(e.value);
                    }
                }
                front = Vec::new();
                for ((c, solved, _), r) in jobs.iter().zip(results) {
                    let c = *c;
                    work.warm_attempts += r.attempts;
                    work.warm_found += r.successes;
                    work.warm_evaluations += r.evaluations;
                    work.warm_failed_evaluations += r.failed_evaluations;
                    timings.warm_found += r.found_seconds;
                    timings.warm_failed += r.failed_seconds;
                    if *solved {
                        for e in r.found {
                            push_distinct(&mut cands[c], e);
                        }
                    } else {
                        warm_tried[c] |= r.tried;
                        if let Some(&first) = r.found.first() {
                            sol[c] = Some(first);
                            reason[c] = None;
                            cands[c] = r.found;
                            front.push((c, false));
                        }
                    }
                    if cands[c].len() > 1 && !ambiguous[c] {
                        ambiguous[c] = true;
                        work.ambiguous += 1;
                    }
                }
            }
            // Cold solves: where the warm attempts all failed from a neighbour whose Value
            // is at most max_time (next to `late` cells only, a failed cold solve would cost
            // the most and decide no class within max_time), and where two extremals were
            // found.
            cold = (0..n)
                .filter(|&k| {
                    !cold_tried[k]
                        && ((sol[k].is_none() && warm_tried[k] != 0 && nearest[k] <= p.max_time)
                            || ambiguous[k])
                })
                .collect();
            if cold.is_empty() {
                break;
            }
            method = CellMethod::Cold;
        }
        timings.value = clock.elapsed().as_secs_f64();
        ValueField {
            extremals: sol,
            reasons: reason,
            cold_tried,
            inside,
            vectogram,
            work,
            timings,
        }
    }
}
