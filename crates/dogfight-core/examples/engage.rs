//! The engage job: Ch. VII's four runs, the pseudo-optimal law flown forward from the state
//! reached 10 s backward, against the Values the thesis prints.
//!
//!     cargo run --release -p dogfight-core --example engage

use dogfight_core::prelude::*;
use dogfight_core::study::chapter7::THESIS;

fn main() -> Result<(), Error> {
    let game = Game::standard(&GameParams::default())?;
    for (i, s) in THESIS_RUNS.iter().enumerate() {
        let path = game.backward(TerminalParams::new(*s)).solve()?;
        let law = Pseudo::new(Variant::Pseudo);
        let run = game
            .engage_from(&path)
            .simulate(&mut law.clone(), &mut law.clone())?;
        let fmt = |t: Option<f64>| t.map_or("no capture".to_string(), |t| format!("{t:.2} s"));
        println!(
            "run {}: {:<8} capture {:>10} (thesis {:>10})  min range {:7.1} ft at {:5.2} s, {} updates",
            i + 1,
            run.outcome.name(),
            fmt(run.capture_time),
            fmt(THESIS.value[i]),
            run.min_range,
            run.min_range_time,
            run.updates.len(),
        );
    }
    Ok(())
}
