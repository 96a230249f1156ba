//! `dogfight runs`: the thesis's Runs 1-4 (Appendix C), 10 s backward with every model.

use std::path::PathBuf;

use anyhow::Context;
use dogfight_core::game::THESIS_RUNS;
use dogfight_core::model::ModelKind;
use dogfight_io::{BackwardJob, Overrides, Scenario};

use crate::cmd::OutputArgs;
use crate::error::{CliError, Result};

#[derive(clap::Args)]
pub struct RunsArgs {
    /// Directory for one CSV per run and model, and summary.json.
    #[arg(long)]
    out: Option<PathBuf>,
    /// C_Lmax of both aircraft (default 0.75).
    #[arg(long)]
    clmax: Option<f64>,
}

impl RunsArgs {
    /// One backward job per run and model, in that order: the run's S1..S7, 10 s, defaults.
    pub fn jobs(&self) -> Result<Vec<(usize, BackwardJob)>> {
        let job = |s: &[f64; 7], kind: ModelKind| {
            let o = Overrides {
                model: Some(kind.name().to_string()),
                terminal: Some(s.to_vec()),
                duration: Some(10.0),
                clmax: self.clmax,
                ..Overrides::default()
            };
            let r = Scenario::default().resolve_backward("command line", &o);
            r.map_err(CliError::usage)
        };
        let runs = THESIS_RUNS.iter().enumerate();
        runs.flat_map(|(i, s)| ModelKind::ALL.map(|k| job(s, k).map(|j| (i + 1, j))))
            .collect()
    }
}

/// Runs `dogfight runs`: each job as `dogfight backward` (summary line, CSV), and the
/// results in summary.json.
pub fn run(a: &RunsArgs, jobs: &[(usize, BackwardJob)]) -> Result<()> {
    if let Some(dir) = &a.out {
        std::fs::create_dir_all(dir).with_context(|| format!("--out {}", dir.display()))?;
    }
    let mut summary = Vec::new();
    for (run, job) in jobs {
        let csv = a.out.as_ref();
        let out = OutputArgs {
            csv: csv.map(|d| d.join(format!("run{run}_{}.csv", job.model.name()))),
            ..OutputArgs::default()
        };
        let v = super::backward::run(job, &out)?;
        summary.push(serde_json::json!({ "run": run, "result": v }));
    }
    if let Some(dir) = &a.out {
        let path = dir.join("summary.json");
        let text = format!("{}\n", serde_json::to_string_pretty(&summary)?);
        std::fs::write(&path, text).with_context(|| path.display().to_string())?;
        eprintln!("wrote {} CSV files and {}", summary.len(), path.display());
    }
    Ok(())
}
