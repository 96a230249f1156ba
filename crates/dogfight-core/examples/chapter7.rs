//! Chapter VII in a few lines: for each of the thesis's Runs 1-4, integrate the standard model
//! 10 s backward from its terminal state, then fly both aircraft forward from the state
//! reached with the pseudo-optimal law and its two variations.
//!
//!     cargo run --release -p dogfight-core --example chapter7

use dogfight_core::prelude::*;

fn main() -> Result<(), Error> {
    let game = Game::standard(&GameParams::default())?;
    for (i, s) in THESIS_RUNS.iter().enumerate() {
        let path = game.backward(TerminalParams::new(*s)).solve()?;
        let forward = game.engage_from(&path).build()?;
        for v in [Variant::Pseudo, Variant::Bang, Variant::Energy] {
            let run = forward.simulate(&mut Pseudo::new(v), &mut Pseudo::new(v));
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
    Ok(())
}
