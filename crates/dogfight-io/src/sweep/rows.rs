//! One row of each sweep as a pure function of its index: the backward summary of a draw,
//! the engagement of a pair of laws from a start, and the check that a journal line is a row.

use dogfight_core::model::{AnyModel, SpeedsFrom, Standard};
use dogfight_core::registry::Laws;
use dogfight_core::solve::engage::{self, EngageProblem, EngageSolution};
use dogfight_core::sweep::{self, BackwardSummary, Design, Draw};
use dogfight_core::{with_model, Flight};
use serde::de::DeserializeOwned;
use serde::Serialize;

use super::{EngageStarts, FileStart, SweepJob};
use crate::table::{self, BackwardSweepRow, EngageSweepRow};

impl SweepJob {
    /// One backward summary; the model's zero-g speeds and vectogram forces come from the
    /// draw's terminal state, as in `dogfight backward`.
    pub fn backward_summary(&self, draw: Draw, duration: f64) -> BackwardSummary {
        let r = self.params.capture_radius;
        let model = match draw {
            Draw::Usable(t) => self
                .model
                .build(&self.params, SpeedsFrom::Terminal(&t.terminal_state(r))),
            // Not integrated: `backward_summary` reports the draw without using a model.
            Draw::NotUsable(_) | Draw::NoUsableDraw => {
                AnyModel::Standard(Standard::new(&self.params))
            }
        };
        with_model!(model, m => {
            sweep::backward_summary(|_| m.clone(), draw, r, duration, &self.options)
        })
    }

    /// Row `i` of `sweep backward` over `design`, `duration` s.
    pub fn backward_row(&self, design: &Design, i: u64, duration: f64) -> BackwardSweepRow {
        let draw = design.draw(&self.ranges, i, self.params.capture_radius);
        BackwardSweepRow::new(i, &self.backward_summary(draw, duration))
    }

    /// Row `k` of `sweep engage`: start `k / pairs.len()` and pair `k % pairs.len()`, flown
    /// (or why not: `no_start`, `invalid_start`, the law's error).
    pub fn engage_row(
        &self,
        k: u64,
        pairs: &[(String, String)],
        starts: &EngageStarts,
    ) -> EngageSweepRow {
        let np = pairs.len() as u64;
        let (i, (pn, en)) = (k / np, &pairs[(k % np) as usize]);
        let start = match starts {
            EngageStarts::Backward { design, lo, hi } => {
                let draw = design.draw(&self.ranges, i, self.params.capture_radius);
                let t = sweep::uniform_for_row(self.seed, i, *lo, *hi);
                &FileStart::from(&self.backward_summary(draw, t))
            }
            EngageStarts::File(v) => &v[i as usize],
        };
        let mut row = start.row(k, i, pn, en);
        match start.flights {
            None => row.outcome = "no_start".into(),
            // The zero-g speeds and vectogram forces of an engagement are the start's.
            Some(f) => with_model!(self.model.build(&self.params, SpeedsFrom::Start(&f)), m => {
                match self.play(m, f, [pn, en]) {
                    Ok(sol) => row.set_flown(&sol),
                    Err(why) => row.outcome = why,
                }
            }),
        }
        row
    }

    /// One engagement of the laws `names` from `f`, or why it was not flown.
    fn play<const N: usize, M: Laws<N>>(
        &self,
        model: M,
        f: [Flight; 2],
        names: [&str; 2],
    ) -> Result<EngageSolution<N>, String> {
        let problem = EngageProblem::new(model, f, self.params.capture_radius, self.engage)
            .map_err(|_| "invalid_start".to_string())?;
        let mut p = M::law(names[0], "pursuer").map_err(|e| e.to_string())?;
        let mut e = M::law(names[1], "evader").map_err(|e| e.to_string())?;
        // A row needs no path: constant memory whatever max_time / dt.
        Ok(engage::simulate_summary(&problem, p.as_mut(), e.as_mut()))
    }
}

/// A journal line is a valid row of type `R` (under `header`) when it reads back as `R` and
/// writes back to its own bytes (what `--resume` checks of every row).
pub fn valid_line<R: Serialize + DeserializeOwned>(header: &str, line: &str) -> bool {
    let text = format!("{header}\n{line}\n");
    let mut rd = csv::Reader::from_reader(text.as_bytes());
    let back: Option<R> = rd.deserialize().next().and_then(|r| r.ok());
    back.is_some_and(|r| table::line(&r) == line)
}
