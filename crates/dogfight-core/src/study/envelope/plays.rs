//! The plays at one cell, given the Value field: each comparison law on both sides, the
//! evidence of play where no extremal was found (and the cold solve it calls for).
//! Every cell's plays depend only on the field and the cell, so cells can be computed in
//! any order, split into shards and journaled ([`CellPlays`] round-trips through serde).

use serde::{Deserialize, Serialize};

use super::attempt::{Attempt, OptimalPlay};
use super::{CellExtremal, CellMethod, EnvelopeProblem, Evidence, ValueField};

/// The cold solve made after play at a cell without an extremal where a law captures.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct ColdAfterPlay {
    /// The extremal, where found (method [`CellMethod::ColdAfterPlay`]).
    pub extremal: Option<CellExtremal>,
    /// Why not, where not.
    pub reason: Option<String>,
    /// Its evaluations.
    pub evaluations: usize,
}

/// The plays at one cell.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct CellPlays {
    /// Each comparison law's capture time with both sides on it, s.
    pub laws: Vec<Option<f64>>,
    /// The evidence of play, where the field has no extremal at the cell.
    pub evidence: Option<Evidence>,
    /// The cold solve after play, where made.
    pub cold: Option<ColdAfterPlay>,
    /// Plays of the evidence.
    pub plays: usize,
}

impl EnvelopeProblem {
    /// The pursuer (and evader) laws of the evidence of play: the comparison laws, and
    /// `optimal` with [`EnvelopeOptions::play_optimal`](super::EnvelopeOptions::play_optimal).
    pub fn evidence_laws(&self) -> Vec<String> {
        let mut set = self.options.laws.clone();
        if self.options.play_optimal && !set.iter().any(|l| l == "optimal") {
            set.push("optimal".to_string());
        }
        set
    }

    /// The plays at cell `k` given the Value field `field` (module docs; the losses are
    /// played after the classes are known, [`super::play_losses`]).
    pub fn cell_plays(&self, field: &ValueField, k: usize) -> CellPlays {
        let laws = &self.options.laws;
        if field.inside[k] {
            return CellPlays {
                laws: vec![Some(0.0); laws.len()],
                evidence: None,
                cold: None,
                plays: 0,
            };
        }
        let diagonal: Vec<Option<f64>> = laws
            .iter()
            .map(|l| self.play(k, [l, l], OptimalPlay::Registry))
            .collect();
        let (mut evidence, mut cold, mut plays) = (None, None, 0);
        if field.extremals[k].is_none() {
            let (ev, n) = self.evidence(k, &self.evidence_laws(), &diagonal);
            plays = n;
            if ev.capturing.is_some() && !field.cold_tried[k] {
                let (a, evaluations) = self.cold_at(k, CellMethod::ColdAfterPlay);
                cold = Some(match a {
                    Attempt::Found(e) => ColdAfterPlay {
                        extremal: Some(e),
                        reason: None,
                        evaluations,
                    },
                    Attempt::Failed(why) => ColdAfterPlay {
                        extremal: None,
                        reason: Some(why),
                        evaluations,
                    },
                });
            }
            evidence = Some(ev);
        }
        CellPlays {
            laws: diagonal,
            evidence,
            cold,
            plays,
        }
    }
}
