//! `dogfight simulate`: a forward engagement of two feedback laws from an initial state.

use std::path::PathBuf;

use dogfight_core::solve::backward::{self, BackwardProblem};
use dogfight_core::solve::engage::{self, EngageOptions, EngageProblem, EngageSolution};
use dogfight_core::solve::open_loop::OpenLoop;
use dogfight_core::with_model;
use dogfight_io::acmi::Track;
use dogfight_io::initial::read_initial;
use dogfight_io::{output, EngageJob, Overrides};

use crate::acmi_out::write_acmi;
use crate::cmd::{laws_help, laws_long_help, write_file, Law, Laws, OutputArgs};
use crate::error::{CliError, Result};

#[derive(clap::Args)]
pub struct SimulateArgs {
    /// The JSON of `dogfight backward --json` (its "start" is used), or a scenario TOML with
    /// [initial.pursuer] and [initial.evader].
    #[arg(long)]
    pub initial: PathBuf,
    #[arg(long, help = laws_help("The pursuer's law"), long_help = laws_long_help("The pursuer's law"))]
    pursuer: Option<String>,
    #[arg(long, help = laws_help("The evader's law"), long_help = laws_long_help("The evader's law"))]
    evader: Option<String>,
    /// standard, zero-g or vectogram (default: the file's, else standard).
    #[arg(long)]
    model: Option<String>,
    #[arg(long, allow_hyphen_values = true, help = format!(
        "Seconds between control updates (default: the file's dt, else {})",
        EngageOptions::default().dt
    ))]
    dt: Option<f64>,
    #[arg(long, allow_hyphen_values = true, help = format!(
        "Longest engagement, s (default: the file's max_time, else {})",
        EngageOptions::default().max_time
    ))]
    max_time: Option<f64>,
    /// C_Lmax of both aircraft (default 0.75).
    #[arg(long, allow_hyphen_values = true)]
    clmax: Option<f64>,
    /// What a law does where it has no answer (`optimal` without a converged solve, the
    /// vectogram-based laws without a valid root of 6-95): default (its documented fallback,
    /// counted in the summary, the JSON and --fallback-columns) or none (the engagement stops
    /// there, as "stopped" with the reason). Default: the file's `[strategy]` fallback, else
    /// default.
    #[arg(long, value_name = "default|none")]
    fallback: Option<String>,
    #[command(flatten)]
    pub out: OutputArgs,
    /// Add the columns p_fallback and e_fallback to the CSV: 1 where that law used its
    /// fallback at the update (no valid time-to-go, or no converged solve), else 0.
    #[arg(long, requires = "csv")]
    pub fallback_columns: bool,
}

impl SimulateArgs {
    /// The initial-state file with the flags over it, validated.
    pub fn job(&self) -> Result<EngageJob> {
        let init = read_initial(&self.initial).map_err(CliError::usage)?;
        let o = Overrides {
            model: self.model.clone(),
            clmax: self.clmax,
            pursuer: self.pursuer.clone(),
            evader: self.evader.clone(),
            dt: self.dt,
            max_time: self.max_time,
            fallback: self.fallback.clone(),
            acmi: self.out.acmi.overrides(),
            ..Overrides::default()
        };
        init.resolve_engage(&o).map_err(CliError::usage)
    }
}

/// Runs `dogfight simulate`; `fallbacks` adds the fallback columns to the CSV.
pub fn run(job: &EngageJob, out: &OutputArgs, fallbacks: bool) -> Result<()> {
    with_model!(job.build_model(), m => fly(m, job, out, fallbacks))
}

fn fly<const N: usize, M: Laws<N>>(
    model: M,
    job: &EngageJob,
    out: &OutputArgs,
    fallbacks: bool,
) -> Result<()> {
    let r = job.params.capture_radius;
    let problem =
        EngageProblem::new(model.clone(), job.flights, r, job.options).map_err(CliError::usage)?;
    let mut laws: Vec<Law<M, N>> = Vec::with_capacity(2);
    for (name, field) in job.laws.iter().zip(["pursuer", "evader"]) {
        if name == "open-loop" {
            let (terminal, duration, opts) = job.replay().expect("checked by resolve_engage");
            let bp = BackwardProblem::new(model.clone(), terminal, r, duration, opts)
                .map_err(CliError::usage)?;
            let path = backward::solve(&bp);
            laws.push(Box::new(OpenLoop::new(model.clone(), &path)));
        } else {
            laws.push(M::law(name, field).map_err(CliError::usage)?);
        }
    }
    let mut evader = laws.pop().expect("two laws");
    let mut pursuer = laws.pop().expect("two laws");
    // Keep the updates only for the outputs that draw the path.
    let how = engage::Flying {
        keep_updates: out.csv.is_some() || out.acmi.acmi.is_some(),
        stop_on_fallback: [job.stop_on_fallback; 2],
    };
    let sol = engage::simulate_with(&problem, pursuer.as_mut(), evader.as_mut(), how);
    write(problem.model(), job, &sol, out, fallbacks)
}

fn write<const N: usize, M: Laws<N>>(
    model: &M,
    job: &EngageJob,
    sol: &EngageSolution<N>,
    out: &OutputArgs,
    fallbacks: bool,
) -> Result<()> {
    let [p, e] = [job.laws[0].as_str(), job.laws[1].as_str()];
    if let Some(path) = &out.csv {
        write_file("--csv", path, |w| {
            output::write_engage_csv_with(w, model, sol, fallbacks)
        })?;
    }
    let label = format!("{p} vs {e}");
    if let (Some(path), Some(opts)) = (&out.acmi.acmi, &job.acmi) {
        let title = format!("dogfight: {label} ({} model)", M::NAME);
        let track = Track::from_engage(model, &label, [p, e], sol);
        write_acmi(path, opts, &[track], &title)?;
    }
    let dt = job.options.dt;
    let line = match out.json {
        true => serde_json::to_string_pretty(&output::engage_json(sol, M::NAME, p, e, dt))?,
        false => output::engage_summary(sol, M::NAME, p, e, dt),
    };
    println!("{line}");
    Ok(())
}
