//! `dogfight envelope --scenario FILE.toml --out DIR [--threads N] [--shard i/n] [--resume]`:
//! the standard model's Value over a slice of starts (`dogfight_core::study::envelope`),
//! written as `DIR/envelope.csv`, `DIR/summary.json` (`dogfight_io::envelope`), with
//! `--parquet` `DIR/envelope.parquet`, and the figures `DIR/STEM.svg` / `.png`
//! (`dogfight_io::plot::envelope`: the Value, the vectogram difference, each law's loss). Each cell's plays go to a resumable journal in DIR
//! (`dogfight_io::envelope::journal`); with `--shard i/n` only the i-th part of them, and the
//! run that completes the last shard writes the outputs.

use dogfight_io::envelope::{
    console_line, finish_job, journal, pool, read_job, summary_with_timings, write_csv,
};
use dogfight_io::envelope_parquet;
use dogfight_io::plot::envelope::{figures, stems};
use dogfight_io::sweep::{fill, Shard, SweepError};
use std::io::IsTerminal;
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
    /// Compute only the i-th (0-based) of n parts of the per-cell plays, into
    /// DIR/plays.shard-i-of-n.csv; the run that completes the last part writes the outputs
    /// (the same bytes as one unsharded run).
    #[arg(long)]
    shard: Option<String>,
    /// Continue this envelope's journal in DIR after an interruption.
    #[arg(long)]
    resume: bool,
    /// Also write envelope.parquet: envelope.csv's columns, typed and compressed (needs the
    /// `parquet` feature).
    #[arg(long)]
    parquet: bool,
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
    let shard = match &a.shard {
        Some(s) => Shard::parse(s).map_err(CliError::usage)?,
        None => Shard::default(),
    };
    // The directory (created) and every file written into it, checked before any work: none
    // is the scenario, each can be written.
    dogfight_io::files::prepare_dir("--out", &a.out)?;
    let mut names: Vec<String> = OUTPUTS.iter().map(|s| s.to_string()).collect();
    names.push("envelope.parquet".to_string());
    for stem in stems(&job.problem.options().laws) {
        names.extend([format!("{stem}.svg"), format!("{stem}.png")]);
    }
    let paths: Vec<PathBuf> = names.iter().map(|f| a.out.join(f)).collect();
    let outputs: Vec<(&str, &Path)> = paths.iter().map(|p| ("--out", p.as_path())).collect();
    dogfight_io::files::check(&[("--scenario", a.scenario.as_path())], &outputs)?;
    // Finished work in the way is bad input (exit 2); a disk that fails is a failure.
    let failure = |e: SweepError| match e {
        SweepError::Io { ref source, .. } if source.kind() != std::io::ErrorKind::AlreadyExists => {
            CliError::Failure(e.into())
        }
        other => CliError::usage(other),
    };
    let mut jl = journal::open(&job, &a.out, shard, a.resume).map_err(failure)?;
    let pool = pool(a.threads).map_err(|e| CliError::Failure(e.into()))?;
    let p = &job.problem;
    let field = pool.install(|| p.value_field());
    let rest = jl.remaining();
    let bar = match std::io::stderr().is_terminal() {
        true => indicatif::ProgressBar::new(rest.end - rest.start),
        false => indicatif::ProgressBar::hidden(),
    };
    let style = indicatif::ProgressStyle::with_template("{bar:40} {pos}/{len} cells  ETA {eta}");
    bar.set_style(style.expect("template"));
    let clock = std::time::Instant::now();
    let threads = pool.current_num_threads();
    let chunk = 16 * threads as u64;
    fill(
        &mut jl,
        threads,
        chunk,
        |i| journal::compute(p, &field, i),
        |n| bar.inc(n),
    )
    .map_err(failure)?;
    bar.finish_and_clear();
    let plays_seconds = clock.elapsed().as_secs_f64();
    jl.finish().map_err(failure)?;
    let Some(plays) = journal::read_all(&job, &a.out, shard.count).map_err(failure)? else {
        println!(
            "envelope: shard {}/{} complete in {}; the run completing the last shard writes the outputs",
            shard.index,
            shard.count,
            a.out.display()
        );
        return Ok(());
    };
    let run = finish_job(&job, &field, plays, plays_seconds, &pool);
    let (sol, ver) = (&run.solution, &run.verification);
    let doc = summary_with_timings(&job, &run);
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
    println!("{}; wrote {}", console_line(sol, ver), a.out.display());
    Ok(())
}
