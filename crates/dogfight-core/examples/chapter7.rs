//! Chapter VII in a few lines: for each of the thesis's Runs 1-4, integrate the standard model
//! 10 s backward from its terminal state, then fly both aircraft forward from the state
//! reached with the pseudo-optimal law and its two variations.
//!
//!     cargo run --release -p dogfight-core --example chapter7

use dogfight_core::game::THESIS_RUNS;
use dogfight_core::model::Standard;
use dogfight_core::solve::backward::{self, BackwardProblem};
use dogfight_core::solve::engage::{simulate, EngageOptions, EngageProblem};
use dogfight_core::strategy::pseudo::{Pseudo, Variant};
use dogfight_core::{GameParams, TerminalParams};

fn main() {
    let p = GameParams::default();
    let model = Standard::new(&p);
    for (i, s) in THESIS_RUNS.iter().enumerate() {
        let t = TerminalParams::new(*s).terminal_state(p.capture_radius);
        let bp = BackwardProblem::new(model.clone(), t, p.capture_radius, 10.0, Default::default())
            .expect("thesis run is valid");
        let sol = backward::solve(&bp);
        let start = [sol.start.y[0], sol.start.y[2]];
        let ep = EngageProblem::from_states(
            model.clone(),
            start,
            p.capture_radius,
            EngageOptions::default(),
        )
        .expect("valid start");
        for v in [Variant::Pseudo, Variant::Bang, Variant::Energy] {
            let run = simulate(&ep, &mut Pseudo::new(v), &mut Pseudo::new(v));
            let first = &run.updates[0];
            println!(
                "run {} {:<14} {:<8} capture {:>8} min range {:8.1} ft at {:6.2} s; tau0 {:?} roots {:?} C_LE0 {:?}",
                i + 1,
                Pseudo::new(v).variant_name(),
                run.outcome.name(),
                run.capture_time.map_or("-".into(), |c| format!("{c:.3}")),
                run.min_range,
                run.min_range_time,
                first.diagnostics[0].time_to_go,
                first.diagnostics[0].roots,
                first.controls[1],
            );
        }
    }
}
