//! The backward job: the minimax path of each model from Run 4's terminal state (Appendix C),
//! 10 s back from capture, with the invariants that check it (H = 0, Eq. 4-57; H_P and H_E
//! constant, Appendix A). (The vectogram paths of Runs 1 and 2 re-enter the capture sphere
//! before 10 s and stop there, `entered_capture_sphere`.)
//!
//!     cargo run --release -p dogfight-core --example backward

use dogfight_core::prelude::*;

fn report<const N: usize, M: Model<N>>(game: &Game<M>, s: TerminalParams) -> Result<(), Error> {
    let path = game.backward(s).solve()?;
    let start = path.start_flights();
    println!(
        "{:<10} stop {:<10} {:>5} samples  max|H| {:.2e}  H_P drift {:.2e}  start: V_P {:7.1} ft/s  V_E {:7.1} ft/s  range {:7.1} ft",
        M::NAME,
        path.stop.name(),
        path.samples.len(),
        path.invariants.hamiltonian_max_abs,
        path.invariants.pursuer_hamiltonian_drift,
        start.pursuer.speed,
        start.evader.speed,
        dogfight_core::geom::norm(&dogfight_core::geom::sub(&start.evader.pos, &start.pursuer.pos)),
    );
    Ok(())
}

fn main() -> Result<(), Error> {
    let params = GameParams::default();
    let s = TerminalParams::new(THESIS_RUNS[3]);
    let speeds = Pair::new(s.s1, s.s5); // the zero-g speeds and vectogram forces from t_f
    report(&Game::standard(&params)?, s)?;
    report(&Game::zero_g(&params, speeds)?, s)?;
    report(&Game::vectogram(&params, speeds)?, s)?;
    Ok(())
}
