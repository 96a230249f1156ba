//! The solve in deterministic rounds: seeds, warm waves, cold solves where the waves fail,
//! the evidence of play and the cold solves it triggers, then the classes.

use std::time::Instant;

use super::attempt::{Attempt, WarmJob};
use super::{Cell, CellExtremal, CellMethod, Class, EnvelopeProblem, EnvelopeSolution, Evidence};
use super::{Timings, Work};
use crate::solve::shoot::SADDLE_RULE;
use crate::study::map;

/// The envelope of `p` (module docs).
pub fn solve(p: &EnvelopeProblem) -> EnvelopeSolution {
    let n = p.cells();
    let mut work = Work::default();
    let mut timings = Timings::default();
    let inside: Vec<bool> = (0..n).map(|k| p.is_inside(k)).collect();
    // The comparison laws from every start, and the vectogram Value.
    let clock_c = Instant::now();
    let all: Vec<usize> = (0..n).collect();
    let laws = p.options.laws.clone();
    let comparison: Vec<(Vec<Option<f64>>, Option<f64>)> = map(&all, |&k| {
        if inside[k] {
            return (vec![Some(0.0); laws.len()], Some(0.0));
        }
        (
            laws.iter().map(|l| p.play(k, [l, l], false)).collect(),
            p.vectogram_value(k),
        )
    });
    timings.comparison = clock_c.elapsed().as_secs_f64();
    let clock = Instant::now();
    let mut sol: Vec<Option<CellExtremal>> = vec![None; n];
    let mut reason: Vec<Option<String>> = vec![None; n];
    let mut cold_tried = vec![false; n];
    let mut warm_tried: Vec<u16> = vec![0; n];
    // The least Value among the neighbours a cell was warm-started from.
    let mut nearest: Vec<f64> = vec![f64::INFINITY; n];
    let mut wave = 0usize;

    // Cold solves of `cells` with `method`: their successes are the next frontier.
    let cold_batch = |cells: Vec<usize>,
                      method: CellMethod,
                      sol: &mut Vec<Option<CellExtremal>>,
                      reason: &mut Vec<Option<String>>,
                      cold_tried: &mut Vec<bool>,
                      work: &mut Work|
     -> Vec<usize> {
        let results = map(&cells, |&k| p.cold_at(k, method));
        work.cold_solves += cells.len();
        let mut front = Vec::new();
        for (&k, r) in cells.iter().zip(results) {
            cold_tried[k] = true;
            match r {
                Attempt::Found(e) => {
                    sol[k] = Some(e);
                    reason[k] = None;
                    front.push(k);
                }
                Attempt::Failed(why) => reason[k] = Some(why),
            }
        }
        front
    };

    let seeds: Vec<usize> = {
        let li = EnvelopeProblem::lattice(p.x.n, p.options.seed_stride);
        let lj = EnvelopeProblem::lattice(p.y.n, p.options.seed_stride);
        lj.iter()
            .flat_map(|&j| li.iter().map(move |&i| j * p.x.n + i))
            .filter(|&k| {
                !inside[k]
                    && (comparison[k].1.is_some_and(|t| t <= p.max_time)
                        || comparison[k].0.iter().any(Option::is_some))
            })
            .collect()
    };
    let mut front = cold_batch(
        seeds,
        CellMethod::Seed,
        &mut sol,
        &mut reason,
        &mut cold_tried,
        &mut work,
    );

    // Warm waves and cold solves until nothing changes.
    let run_front = |mut front: Vec<usize>,
                     sol: &mut Vec<Option<CellExtremal>>,
                     reason: &mut Vec<Option<String>>,
                     cold_tried: &mut Vec<bool>,
                     warm_tried: &mut Vec<u16>,
                     nearest: &mut Vec<f64>,
                     work: &mut Work,
                     wave: &mut usize| {
        loop {
            while !front.is_empty() {
                *wave += 1;
                work.waves += 1;
                let mut cand: Vec<usize> = front
                    .iter()
                    .flat_map(|&k| p.neighbours(k))
                    .filter(|&c| !inside[c] && sol[c].is_none())
                    .collect();
                cand.sort_unstable();
                cand.dedup();
                // Donors: solved neighbours not tried yet, in the fixed order.
                let jobs: Vec<WarmJob> = cand
                    .iter()
                    .map(|&c| {
                        let donors = p
                            .neighbours(c)
                            .enumerate()
                            .filter(|(b, d)| warm_tried[c] & (1 << b) == 0 && sol[*d].is_some())
                            .map(|(b, d)| (b, d, sol[d].expect("solved")))
                            .collect();
                        (c, donors)
                    })
                    .filter(|(_, d): &(usize, Vec<_>)| !d.is_empty())
                    .collect();
                let w = *wave;
                let results = map(&jobs, |(c, donors)| {
                    let mut tried = 0u16;
                    let mut n = 0;
                    for (b, d, e) in donors {
                        tried |= 1 << b;
                        n += 1;
                        if let Some(x) = p.warm_at(*c, *d, e, w) {
                            return (Some(x), tried, n);
                        }
                    }
                    (None, tried, n)
                });
                for (c, donors) in &jobs {
                    for (_, _, e) in donors {
                        nearest[*c] = nearest[*c].min(e.value);
                    }
                }
                front = Vec::new();
                for ((c, _), (r, tried, attempts)) in jobs.iter().zip(results) {
                    warm_tried[*c] |= tried;
                    work.warm_attempts += attempts;
                    if let Some(e) = r {
                        sol[*c] = Some(e);
                        reason[*c] = None;
                        front.push(*c);
                    }
                }
            }
            let cold: Vec<usize> = (0..n)
                .filter(|&k| {
                    sol[k].is_none()
                        && !cold_tried[k]
                        && warm_tried[k] != 0
                        && nearest[k] <= p.max_time
                })
                .collect();
            if cold.is_empty() {
                break;
            }
            front = cold_batch(cold, CellMethod::Cold, sol, reason, cold_tried, work);
        }
    };
    run_front(
        std::mem::take(&mut front),
        &mut sol,
        &mut reason,
        &mut cold_tried,
        &mut warm_tried,
        &mut nearest,
        &mut work,
        &mut wave,
    );
    timings.value = clock.elapsed().as_secs_f64();

    // The evidence of play where no extremal was found; cold solves where a law captures
    // and none was made, and new fronts from their successes.
    let clock = Instant::now();
    let mut set = laws.clone();
    if p.options.play_optimal && !set.iter().any(|l| l == "optimal") {
        set.push("optimal".to_string());
    }
    let mut evidence: Vec<Option<Evidence>> = vec![None; n];
    loop {
        let todo: Vec<usize> = (0..n)
            .filter(|&k| !inside[k] && sol[k].is_none() && evidence[k].is_none())
            .collect();
        let results = map(&todo, |&k| p.evidence(k, &set, &comparison[k].0));
        for (&k, (ev, plays)) in todo.iter().zip(results) {
            work.plays += plays;
            evidence[k] = Some(ev);
        }
        let cold: Vec<usize> = (0..n)
            .filter(|&k| {
                sol[k].is_none()
                    && !cold_tried[k]
                    && evidence[k].as_ref().is_some_and(|e| e.capturing.is_some())
            })
            .collect();
        if cold.is_empty() {
            break;
        }
        let front = cold_batch(
            cold,
            CellMethod::ColdAfterPlay,
            &mut sol,
            &mut reason,
            &mut cold_tried,
            &mut work,
        );
        run_front(
            front,
            &mut sol,
            &mut reason,
            &mut cold_tried,
            &mut warm_tried,
            &mut nearest,
            &mut work,
            &mut wave,
        );
    }
    timings.evidence = clock.elapsed().as_secs_f64();

    let cells = (0..n)
        .zip(comparison)
        .map(|(k, (law_times, vectogram))| {
            let (x, y) = p.position(k);
            let extremal = sol[k];
            let ev = if extremal.is_some() {
                None
            } else {
                evidence[k].clone()
            };
            let class = if inside[k] {
                Class::Inside
            } else if let Some(e) = extremal {
                if e.value <= p.max_time {
                    Class::Captured
                } else {
                    Class::Late
                }
            } else if ev.as_ref().is_some_and(|e| e.capturing.is_some()) {
                Class::Undetermined
            } else {
                Class::NotCaptured
            };
            let why = match class {
                Class::NotCaptured | Class::Undetermined => Some(
                    reason[k]
                        .clone()
                        .unwrap_or_else(|| "not_cold_solved".to_string()),
                ),
                _ => None,
            };
            Cell {
                x,
                y,
                class,
                extremal,
                reason: why,
                evidence: ev,
                laws: law_times,
                vectogram,
            }
        })
        .collect();
    EnvelopeSolution {
        cells,
        laws,
        evidence_laws: set,
        rule: SADDLE_RULE,
        work,
        timings,
    }
}
