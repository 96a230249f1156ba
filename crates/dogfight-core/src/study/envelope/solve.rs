//! The envelope from its two parts: the Value field ([`EnvelopeProblem::value_field`]) and
//! the plays per cell ([`EnvelopeProblem::cell_plays`]), assembled into classes
//! ([`assemble`]), and the losses at a subsample of the captured starts ([`play_losses`]).

use std::time::Instant;

use super::{play_losses, Cell, CellPlays, Class, EnvelopeProblem, EnvelopeSolution, ValueField};
use crate::solve::shoot::SADDLE_RULE;
use crate::study::map;

/// The envelope of `p` (module docs).
pub fn solve(p: &EnvelopeProblem) -> EnvelopeSolution {
    let field = p.value_field();
    let clock = Instant::now();
    let all: Vec<usize> = (0..p.cells()).collect();
    let plays = map(&all, |&k| p.cell_plays(&field, k));
    let secs = clock.elapsed().as_secs_f64();
    let mut s = assemble(p, &field, plays);
    s.timings.plays = secs;
    play_losses(p, &mut s);
    s
}

/// The envelope from the Value field and every cell's plays, in cell order (computed in
/// one run or read back from the journals of shards: the result is the same), without
/// the losses ([`play_losses`] plays them).
pub fn assemble(
    p: &EnvelopeProblem,
    field: &ValueField,
    plays: Vec<CellPlays>,
) -> EnvelopeSolution {
    assert_eq!(plays.len(), p.cells(), "one CellPlays per cell");
    let mut work = field.work;
    let cells = plays
        .into_iter()
        .enumerate()
        .map(|(k, cp)| {
            let (x, y) = p.position(k);
            work.plays += cp.plays;
            let mut reason = field.reasons[k].clone();
            let mut extremal = field.extremals[k];
            if let Some(c) = &cp.cold {
                work.cold_solves += 1;
                work.cold_evaluations += c.evaluations;
                if c.extremal.is_some() {
                    work.cold_found += 1;
                    extremal = c.extremal;
                } else {
                    reason.clone_from(&c.reason);
                }
            }
            let ev = if extremal.is_some() {
                None
            } else {
                cp.evidence
            };
            let class = if field.inside[k] {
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
                Class::NotCaptured | Class::Undetermined => {
                    Some(reason.unwrap_or_else(|| "not_cold_solved".to_string()))
                }
                _ => None,
            };
            let losses = vec![None; p.options.laws.len()];
            Cell {
                x,
                y,
                class,
                extremal,
                reason: why,
                evidence: ev,
                laws: cp.laws,
                vectogram: field.vectogram[k],
                losses,
            }
        })
        .collect();
    EnvelopeSolution {
        cells,
        laws: p.options.laws.clone(),
        evidence_laws: p.evidence_laws(),
        rule: SADDLE_RULE,
        work,
        timings: field.timings,
    }
}
