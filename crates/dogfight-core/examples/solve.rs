//! The solve job (boundary-value problem): from the start reached 10 s backward from each of
//! Runs 1-4, find the open-loop minimax trajectories through it and compare with the terminal
//! parameters it came from. Run 3's 10 s path has passed a fold of the field of extremals:
//! through its start runs a second, fold-free extremal, which the solver returns as the
//! saddle point (`solve_all` lists both).
//!
//!     cargo run --release -p dogfight-core --example solve

use dogfight_core::prelude::*;

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let game = Game::standard(&GameParams::default())?;
    for (i, s) in THESIS_RUNS.iter().enumerate() {
        let path = game
            .backward(TerminalParams::new(*s))
            .record(Record::Ends)
            .solve()?;
        let found = game.shoot_states(path.start_states()).solve()?;
        let err = found
            .terminal
            .to_array()
            .iter()
            .zip(s)
            .map(|(a, b)| dogfight_core::geom::wrap_angle(a - b).abs())
            .fold(0.0, f64::max);
        println!(
            "run {}: T {:8.4} s  max|S - S_run| {:.1e}  residual {:.1e}  folds {:?}  {:?} in {} iterations",
            i + 1,
            found.duration,
            err,
            found.residual,
            found.folds,
            found.method,
            found.iterations,
        );
    }
    Ok(())
}
