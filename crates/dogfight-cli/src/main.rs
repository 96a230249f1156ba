//! `dogfight`: the command-line front end. Each command's flags are parsed (clap), validated
//! with its files into a job once (`dogfight_io`), run, and written; errors are printed as one
//! line naming the field and the reason, with exit code 2 for bad input and 1 for failures
//! while running (`error::CliError`).

use std::process::ExitCode;

use clap::{Parser, Subcommand};

mod acmi_out;
mod cmd;
mod error;
mod reproduce;

/// The usage-error shim of the commands that still return `anyhow::Result`.
pub(crate) use error::usage;
use error::CliError;

#[derive(Parser)]
#[command(
    name = "dogfight",
    version,
    about = "The three-dimensional two-aircraft pursuit-evasion differential game \
             (Williamson-Noble, AFIT 1971)"
)]
struct Cli {
    #[command(subcommand)]
    command: Command,
}

#[derive(Subcommand)]
enum Command {
    /// Open-loop minimax trajectory by backward integration from a terminal state.
    Backward(cmd::backward::BackwardArgs),
    /// The thesis's Runs 1-4 (Appendix C): 10 s backward with every model.
    Runs(cmd::runs::RunsArgs),
    /// Forward engagement of two feedback laws from an initial state.
    Simulate(cmd::simulate::SimulateArgs),
    /// The main job: Chapter VII reproduced, with the thesis's numbers beside ours.
    Reproduce(reproduce::ReproduceArgs),
    /// A figure in the style of the thesis's Appendix C (SVG or PNG) from a CSV of `backward
    /// --csv` or `simulate --csv`: the 3-D paths projected, ground tracks, extents, legend.
    Plot(cmd::plot::PlotArgs),
    /// The game of kind of the vectogram model: capture region over (rho, v_r, v_t), the
    /// barrier and jump surfaces of Eq. 6-95, pictures, and verification by play.
    CaptureRegion(cmd::capture_region::CaptureRegionArgs),
    /// The open-loop minimax trajectory (standard model) from an initial state of both
    /// aircraft: S1..S7 and T by shooting, verified, with failures classified.
    Solve(cmd::solve::SolveArgs),
    /// Engagement envelope: the standard model's Value (minimax capture time) over a 2-D
    /// slice of starts, classed, compared with laws and the vectogram model, verified.
    Envelope(cmd::envelope::EnvelopeArgs),
    /// Many trajectories at once, one summary row each, resumable and shardable.
    #[command(subcommand)]
    Sweep(cmd::sweep::SweepCommand),
}

/// The longest error line printed, in characters (longer messages are cut, saying so).
const MAX_MESSAGE: usize = 300;

fn main() -> ExitCode {
    let cli = match Cli::try_parse() {
        Ok(c) => c,
        Err(e) => {
            use clap::error::ErrorKind;
            if matches!(e.kind(), ErrorKind::DisplayHelp | ErrorKind::DisplayVersion) {
                let _ = e.print();
                return ExitCode::SUCCESS;
            }
            let text = e.to_string();
            let first = text.lines().find(|l| !l.trim().is_empty()).unwrap_or("");
            eprintln!("{}", dogfight_io::input::clip(first, MAX_MESSAGE));
            return ExitCode::from(2);
        }
    };
    match dispatch(cli.command) {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => {
            // One line: input echoed in the message is cut, control characters escaped.
            eprintln!(
                "error: {}",
                dogfight_io::input::clip(&e.to_string(), MAX_MESSAGE)
            );
            ExitCode::from(e.exit_code())
        }
    }
}

/// Builds the command's job (all input validated) and runs it.
fn dispatch(command: Command) -> Result<(), CliError> {
    match command {
        Command::Backward(a) => {
            let job = a.job()?;
            let inputs: Vec<_> = a
                .scenario
                .iter()
                .map(|p| ("--scenario", p.as_path()))
                .collect();
            dogfight_io::files::check(&inputs, &a.out.files())?;
            cmd::backward::run(&job, &a.out).map(drop)
        }
        Command::Runs(a) => cmd::runs::run(&a, &a.jobs()?),
        Command::Simulate(a) => {
            let job = a.job()?;
            dogfight_io::files::check(&[("--initial", a.initial.as_path())], &a.out.files())?;
            cmd::simulate::run(&job, &a.out, a.fallback_columns)
        }
        Command::Plot(a) => {
            let job = a.job()?;
            dogfight_io::files::check(
                &[("FILE", job.file.as_path())],
                &[("--out", job.out.as_path())],
            )?;
            cmd::plot::run(&job)
        }
        Command::Sweep(c) => cmd::sweep::run(&c),
        Command::Envelope(a) => cmd::envelope::run(&a),
        Command::Reproduce(a) => Ok(reproduce::run(a)?),
        Command::CaptureRegion(a) => Ok(cmd::capture_region::run(a)?),
        Command::Solve(a) => cmd::solve::run(a),
    }
}
