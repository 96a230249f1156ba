//! `dogfight backward`: the open-loop minimax path by backward integration from S1..S7.

use std::path::PathBuf;

use dogfight_core::solve::backward::{self, BackwardProblem, BackwardSolution};
use dogfight_core::{with_model, Model};
use dogfight_io::acmi;
use dogfight_io::scenario::parse_terminal;
use dogfight_io::{output, BackwardJob, Overrides, Scenario};

use serde_json::Value;

use crate::acmi_out::write_acmi;
use crate::cmd::{write_file, OutputArgs};
use crate::error::{CliError, Result};

#[derive(clap::Args)]
pub struct BackwardArgs {
    /// standard, zero-g or vectogram.
    #[arg(long)]
    model: Option<String>,
    /// Terminal parameters S1,S2,S3,S4,S5,S6,S7 (ft/s and radians, Fig. 2 of the thesis).
    #[arg(long, allow_hyphen_values = true, value_delimiter = ',', num_args = 1)]
    terminal: Option<Vec<String>>,
    /// Seconds of backward integration.
    #[arg(long, allow_hyphen_values = true)]
    duration: Option<f64>,
    /// C_Lmax of both aircraft (default 0.75).
    #[arg(long, allow_hyphen_values = true)]
    clmax: Option<f64>,
    /// Scenario TOML; the flags above override it.
    #[arg(long)]
    pub scenario: Option<PathBuf>,
    /// Record the CSV every DT seconds (dense output) instead of at every integrator step.
    #[arg(long, value_name = "DT", allow_hyphen_values = true)]
    sample_dt: Option<f64>,
    /// Integrate on when the path passes inside the capture sphere (as the thesis's figures
    /// do) instead of stopping there; the entry time is reported either way.
    #[arg(long)]
    through_capture_sphere: bool,
    #[command(flatten)]
    pub out: OutputArgs,
}

impl BackwardArgs {
    /// The scenario file (if any) with the flags over it, validated.
    pub fn job(&self) -> Result<BackwardJob> {
        let (scenario, name) = match &self.scenario {
            Some(p) => (
                Scenario::from_file(p).map_err(CliError::usage)?,
                p.display().to_string(),
            ),
            None => (Scenario::default(), "command line".to_string()),
        };
        let terminal = match &self.terminal {
            Some(t) => Some(parse_terminal(t).map_err(CliError::usage)?),
            None => None,
        };
        let o = Overrides {
            model: self.model.clone(),
            terminal,
            duration: self.duration,
            clmax: self.clmax,
            sample_dt: self.sample_dt,
            through_capture_sphere: self.through_capture_sphere,
            acmi: self.out.acmi.overrides(),
            ..Overrides::default()
        };
        scenario
            .resolve_backward(&name, &o)
            .map_err(CliError::usage)
    }
}

/// Runs `dogfight backward`; returns the result as `--json` prints it.
pub fn run(job: &BackwardJob, out: &OutputArgs) -> Result<Value> {
    let (t, r) = (job.terminal_state(), job.params.capture_radius);
    with_model!(job.build_model(&t), m => {
        let problem = BackwardProblem::new(m, t, r, job.duration, job.options);
        let problem = problem.map_err(CliError::usage)?;
        write(&problem, job, &backward::solve(&problem), out)
    })
}

fn write<const N: usize, M: Model<N>>(
    problem: &BackwardProblem<M, N>,
    job: &BackwardJob,
    sol: &BackwardSolution<N>,
    out: &OutputArgs,
) -> Result<Value> {
    let model = problem.model();
    if let Some(path) = &out.csv {
        write_file("--csv", path, |w| output::write_backward_csv(w, model, sol))?;
    }
    if let (Some(path), Some(opts)) = (&out.acmi.acmi, &job.acmi) {
        let label = format!("{} backward", M::NAME);
        let title = format!("dogfight: minimax path, S = {:?}", job.terminal.to_array());
        // Sampled every 0.1 s of dense output, whatever the CSV records.
        let track = acmi::backward_track(problem, &label).map_err(CliError::usage)?;
        write_acmi(path, opts, &[track], &title)?;
    }
    let mut v = output::backward_json(model, Some(&job.terminal), sol);
    output::add_replay_settings(&mut v, &job.params, &job.options);
    match out.json {
        true => println!("{}", serde_json::to_string_pretty(&v)?),
        false => println!("{}", output::backward_summary(M::NAME, &job.terminal, sol)),
    }
    Ok(v)
}
