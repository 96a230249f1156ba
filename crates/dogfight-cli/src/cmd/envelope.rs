//! `dogfight envelope --scenario FILE.toml --out DIR [--threads N]`: the standard model's
//! Value over a slice of starts (`dogfight_core::study::envelope`), written as
//! `DIR/envelope.csv`, `DIR/summary.json` (`dogfight_io::envelope`) and the figures
//! `DIR/STEM.svg` / `.png` (`dogfight_io::plot::envelope`: the Value, the vectogram
//! difference, each law's loss).

use dogfight_core::study::envelope::Class;
use dogfight_io::envelope::{read_job, solve_job, summary, write_csv};
use dogfight_io::envelope_parquet;
use dogfight_io::plot::envelope::{figures, stems};
use serde_json::json;
use std::path::{Path, PathBuf};

use crate::cmd::write_file;
use crate::error::{CliError, Result};

/// The tables written into `--out` (the figures' names follow the laws: [`stems`]).
pub const OUTPUTS: [&str; 2] = ["envelope.csv", "summary.json"];

#[derive(clap::Args)]
pub struct EnvelopeArgs {
    /// Scenario TOML with an envelope table (the slice, max_time, laws) and the usual
    /// game, pursuer, evader, integrator and limits tables.
    #[arg(long)]
    scenario: PathBuf,
    /// Output directory (created): envelope.csv, summary.json and the figures (SVG and
    /// PNG): envelope (the Value), envelope_vectogram_difference, envelope_loss_LAW.
    #[arg(long)]
    out: PathBuf,
    /// Worker threads (default: all cores). The results do not depend on it.
    #[arg(long)]
    threads: Option<usize>,
    /// Also write envelope.parquet: envelope.csv's columns, typed and compressed (needs the
    /// `parquet` feature).
    #[arg(long)]
    parquet: bool,
}

fn same_file(a: &Path, b: &Path) -> bool {
    match (a.canonicalize(), b.canonicalize()) {
        (Ok(a), Ok(b)) => a == b,
        _ => false,
    }
}

/// Runs `dogfight envelope`.
pub fn run(a: &EnvelopeArgs) -> Result<()> {
    let job = read_job(&a.scenario).map_err(CliError::usage)?;
    if a.threads == Some(0) {
        return Err(CliError::usage("--threads: must be at least 1"));
    }
    if a.parquet && !envelope_parquet::AVAILABLE {
        return Err(CliError::usage(format!(
            "--parquet: {}",
            envelope_parquet::UNAVAILABLE
        )));
    }
    if a.out.exists() && !a.out.is_dir() {
        return Err(CliError::usage(format!(
            "--out: '{}' exists and is not a directory",
            a.out.display()
        )));
    }
    let mut names: Vec<String> = OUTPUTS.iter().map(|s| s.to_string()).collect();
    names.push("envelope.parquet".to_string());
    for stem in stems(&job.problem.options().laws) {
        names.extend([format!("{stem}.svg"), format!("{stem}.png")]);
    }
    for f in &names {
        if same_file(&a.out.join(f), &a.scenario) {
            return Err(CliError::usage(format!(
                "--out: writing {f} would overwrite the scenario '{}'",
                a.scenario.display()
            )));
        }
    }
    std::fs::create_dir_all(&a.out)
        .map_err(|e| CliError::Failure(anyhow::anyhow!("--out {}: {e}", a.out.display())))?;
    let run = solve_job(&job, a.threads).map_err(|e| CliError::Failure(e.into()))?;
    let (sol, ver) = (&run.solution, &run.verification);
    let mut doc = summary(&job, sol, ver);
    doc["timings"] = json!({
        "threads": run.threads,
        "value_seconds": sol.timings.value,
        "evidence_seconds": sol.timings.evidence,
        "comparison_seconds": sol.timings.comparison,
        "verification_seconds": run.verify_seconds,
    });
    write_file("--out", &a.out.join(OUTPUTS[0]), |w| write_csv(w, sol))?;
    if a.parquet {
        let path = a.out.join("envelope.parquet");
        envelope_parquet::write_parquet(&path, sol)
            .map_err(|e| CliError::Failure(anyhow::anyhow!("--out {}: {e}", path.display())))?;
    }
    write_file("--out", &a.out.join(OUTPUTS[1]), |w| {
        serde_json::to_writer_pretty(&mut *w, &doc)?;
        use std::io::Write;
        w.write_all(b"\n").map_err(serde_json::Error::io)
    })?;
    for fig in figures(&job.problem, sol) {
        let picture = fig.svg();
        let path = a.out.join(format!("{}.svg", fig.stem));
        write_file("--out", &path, |w| {
            use std::io::Write;
            w.write_all(picture.as_bytes())
        })?;
        match dogfight_io::plot::render_png(&picture) {
            Ok(png) => write_file("--out", &path.with_extension("png"), |w| {
                use std::io::Write;
                w.write_all(&png)
            })?,
            Err(dogfight_io::plot::PlotError::PngUnsupported) => {}
            Err(e) => return Err(CliError::Failure(anyhow::anyhow!("{}.png: {e}", fig.stem))),
        }
    }
    let pct = |c: Class| 100.0 * sol.share(c);
    println!(
        "envelope: {} starts: captured {:.1} %, late {:.1} %, inside {:.1} %, not captured {:.1} %, undetermined {:.1} %; verified {}/{} landings, {}/{} cold solves; wrote {}",
        sol.cells.len(),
        pct(Class::Captured),
        pct(Class::Late),
        pct(Class::Inside),
        pct(Class::NotCaptured),
        pct(Class::Undetermined),
        ver.landed_within_tol,
        ver.checks.len(),
        ver.cold_same,
        ver.checks.len(),
        a.out.display()
    );
    Ok(())
}
