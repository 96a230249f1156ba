//! `dogfight solve`: the open-loop minimax trajectory of the standard model from a given
//! initial state of both aircraft (`dogfight_core::solve::shoot`).

use std::path::PathBuf;

use dogfight_core::solve::shoot::SolveError;
use dogfight_io::initial::read_initial;
use dogfight_io::solve::{failure_json, solution_json, solution_text};
use dogfight_io::Overrides;

use crate::error::{CliError, Result};

/// Arguments of `solve`.
#[derive(clap::Args)]
pub struct SolveArgs {
    /// The JSON of `dogfight backward --json` (its "start" is used), or a scenario TOML with
    /// [initial.pursuer] and [initial.evader].
    #[arg(long)]
    initial: PathBuf,
    /// C_Lmax of both aircraft (default 0.75).
    #[arg(long, allow_hyphen_values = true)]
    clmax: Option<f64>,
    /// Run every stage of the search and list every extremal found (with the saddle point
    /// chosen among them), instead of stopping at the first fold-free one.
    #[arg(long)]
    all: bool,
    /// Optional wall-clock guard on the solve, s (off by default; the solve is bounded by
    /// iterations and evaluations). When it fires the answer is "deadline".
    #[arg(long, allow_hyphen_values = true)]
    deadline: Option<f64>,
    /// Bound on the Newton iterations (default 120).
    #[arg(long, allow_hyphen_values = true)]
    max_iterations: Option<usize>,
    /// Print one JSON object to stdout.
    #[arg(long)]
    json: bool,
}

/// Runs `solve`: exit 1 (after printing the answer) when no solution was found.
pub fn run(a: SolveArgs) -> Result<()> {
    let o = Overrides {
        clmax: a.clmax,
        deadline: a.deadline,
        max_iterations: a.max_iterations,
        ..Overrides::default()
    };
    let init = read_initial(&a.initial).map_err(CliError::usage)?;
    let job = init.resolve_solve(&o).map_err(CliError::usage)?;
    let (shooter, states) = job.shooter().map_err(CliError::usage)?;
    let t0 = std::time::Instant::now();
    let result = if a.all {
        shooter.solve_all(&states)
    } else {
        shooter.solve(&states).map(|e| vec![e])
    };
    let seconds = t0.elapsed().as_secs_f64();
    match result {
        Ok(found) if a.json => println!(
            "{}",
            serde_json::to_string_pretty(&solution_json(&found, seconds))?
        ),
        Ok(found) => print!("{}", solution_text(&found, seconds)),
        Err(SolveError::Invalid(e)) => return Err(CliError::usage(e)),
        Err(err) => {
            if a.json {
                let v = failure_json(err.reason(), &err.to_string(), seconds);
                println!("{}", serde_json::to_string_pretty(&v)?);
            } else {
                println!("no solution ({}): {err}", err.reason());
            }
            return Err(CliError::NoSolution(format!("no solution: {err}")));
        }
    }
    Ok(())
}
