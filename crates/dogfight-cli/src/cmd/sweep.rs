//! `dogfight sweep backward|engage`: many trajectories, one summary row each, written in
//! index order to a resumable CSV (see `dogfight_io::sweep`), on several threads, optionally
//! one shard of the whole. Both commands go through one skeleton, [`run_sweep`].

use std::io::IsTerminal;
use std::ops::Range;
use std::path::{Path, PathBuf};

use dogfight_io::sweep::{
    design, fill, law_pairs, pair_stats, summary_table, EngageStarts, Journal, SweepError,
};
use dogfight_io::table;
use dogfight_io::{Overrides, SweepJob};
use serde::Serialize;
use serde_json::{json, Value};

use crate::cmd::{laws_help, laws_long_help};
use crate::error::{CliError, Result};

#[derive(clap::Subcommand)]
pub enum SweepCommand {
    /// Backward minimax trajectories over a grid or random draws of S1..S7: one row each
    /// (S1..S7, duration reached, stop reason, both start states, invariants).
    Backward(BackwardSweepArgs),
    /// Monte Carlo engagements of feedback laws: one row per start and strategy pair
    /// (initial state, outcome, capture time, minimum range), and a summary table.
    Engage(EngageSweepArgs),
}

/// What every sweep shares.
#[derive(clap::Args, Clone)]
pub struct Common {
    /// Output CSV (rows in index order; a sidecar FILE.meta.json describes the sweep), or
    /// FILE.parquet (with the `parquet` feature; the rows are journaled to
    /// FILE.parquet.journal.csv while the sweep runs and converted, Snappy-compressed, when it
    /// completes; the sidecar is FILE.parquet.meta.json).
    #[arg(long)]
    out: PathBuf,
    /// Rows drawn at random on the usable part of the ranges.
    #[arg(long, value_name = "N", allow_hyphen_values = true)]
    random: Option<u64>,
    /// Seed of --random.
    #[arg(
        long,
        value_name = "K",
        default_value_t = 1,
        allow_hyphen_values = true
    )]
    seed: u64,
    /// TOML file of ranges: s1 = [min, max] ... s7 = [min, max] (ft/s, rad); the rest keep
    /// the defaults (S1, S5 700..1400 ft/s; S2, S3, S6 +-0.3 rad; S4, S7 +-0.5 rad).
    #[arg(long, value_name = "FILE")]
    ranges: Option<PathBuf>,
    /// Scenario TOML for the game and aircraft constants, integrator and limits.
    #[arg(long)]
    scenario: Option<PathBuf>,
    /// C_Lmax of both aircraft (default 0.75).
    #[arg(long, allow_hyphen_values = true)]
    clmax: Option<f64>,
    /// standard, zero-g or vectogram (default: the scenario's, else standard).
    #[arg(long)]
    model: Option<String>,
    /// Worker threads (default: all cores). The rows do not depend on it.
    #[arg(long, allow_hyphen_values = true)]
    threads: Option<usize>,
    /// Compute only slice i of n (0-based), e.g. a job array's task index: --shard 3/16.
    #[arg(long, value_name = "i/n", allow_hyphen_values = true)]
    shard: Option<String>,
    /// Continue an interrupted sweep's --out file.
    #[arg(long)]
    resume: bool,
}

#[derive(clap::Args)]
pub struct BackwardSweepArgs {
    #[command(flatten)]
    common: Common,
    /// Grid over the ranges: s1=4,s4=11 (parameters not named sit mid-range).
    #[arg(long, value_name = "SPEC", allow_hyphen_values = true)]
    grid: Option<String>,
    /// Seconds of backward integration (default: the scenario's duration, else 10).
    #[arg(long, allow_hyphen_values = true)]
    duration: Option<f64>,
}

#[derive(clap::Args)]
pub struct EngageSweepArgs {
    #[command(flatten)]
    common: Common,
    #[arg(long, value_delimiter = ',', required = true,
          help = laws_help("Pursuer laws, comma-separated (every pursuer meets every evader)"),
          long_help = laws_long_help("Pursuer laws, comma-separated (each meets every evader)"))]
    pursuer: Vec<String>,
    #[arg(long, value_delimiter = ',', required = true,
          help = laws_help("Evader laws, comma-separated"),
          long_help = laws_long_help("Evader laws, comma-separated"))]
    evader: Vec<String>,
    /// Start states from a CSV with columns p_x,p_y,p_z,p_v,p_gamma,p_chi,e_x,...,e_chi
    /// instead of --random; from a `sweep backward` file its s1..s7, duration (the minimax
    /// Value of the start) and stop are carried into the rows.
    #[arg(long, value_name = "FILE")]
    from: Option<PathBuf>,
    /// With --random: each start is drawn by integrating backward from random S1..S7 for a
    /// random duration in MIN:MAX seconds (its open-loop minimax Value).
    #[arg(
        long,
        default_value = "2:12",
        value_name = "MIN:MAX",
        allow_hyphen_values = true
    )]
    durations: String,
    /// Seconds between control updates.
    #[arg(long, allow_hyphen_values = true)]
    dt: Option<f64>,
    /// Longest engagement, s.
    #[arg(long, allow_hyphen_values = true)]
    max_time: Option<f64>,
}

/// Runs `dogfight sweep ...`.
pub fn run(cmd: &SweepCommand) -> Result<()> {
    match cmd {
        SweepCommand::Backward(a) => backward(a),
        SweepCommand::Engage(a) => engage(a),
    }
}

impl Common {
    /// The flags, and the scenario file, validated.
    fn job(&self, o: Overrides) -> Result<SweepJob> {
        let o = Overrides {
            model: self.model.clone(),
            clmax: self.clmax,
            ranges: self.ranges.clone(),
            shard: self.shard.clone(),
            random: self.random,
            seed: Some(self.seed),
            threads: self.threads,
            out: Some(self.out.clone()),
            resume: self.resume,
            ..o
        };
        SweepJob::resolve(self.scenario.as_deref(), &o).map_err(CliError::usage)
    }

    /// Checks before any work that no output (the rows, the sidecar, the Parquet file) is an
    /// input (`--scenario`, `--ranges`, `from`), and that each can be written.
    fn check_files(&self, job: &SweepJob, from: Option<&Path>) -> Result<()> {
        let mut inputs: Vec<(&str, &Path)> = Vec::new();
        if let Some(p) = &self.scenario {
            inputs.push(("--scenario", p));
        }
        if let Some(p) = &self.ranges {
            inputs.push(("--ranges", p));
        }
        if let Some(p) = from {
            inputs.push(("--from", p));
        }
        let mut outputs: Vec<(&str, &Path)> = vec![("--out", &job.output.journal)];
        outputs.push(("--out (its sidecar)", &job.output.meta));
        if let Some(p) = &job.output.parquet {
            outputs.push(("--out", p));
        }
        Ok(dogfight_io::files::check(&inputs, &outputs)?)
    }
}

/// The one sweep skeleton: the output, header and identity (with the sweep's `command` and
/// `extra` settings, checked on `--resume`), the journal, its remaining rows of `0..len`
/// (`row(i)`, on the plan's threads, in index order), the report (`done(journal, rows of
/// this shard, rows computed by this run)`) and the Parquet conversion.
fn run_sweep<R: Serialize + Default + serde::de::DeserializeOwned>(
    job: &SweepJob,
    command: &str,
    extra: Value,
    len: u64,
    row: impl Fn(u64) -> R + Sync,
    done: impl FnOnce(&Path, Range<u64>, u64) -> Result<()>,
) -> Result<()> {
    let output = &job.output;
    if output.done() {
        let out = output.parquet.as_ref().unwrap_or(&output.journal);
        eprintln!("{}: complete", out.display());
        return Ok(());
    }
    let header = table::header::<R>();
    let identity = job.identity(command, &header, extra);
    let rows = job.shard.rows(len);
    let path = &output.journal;
    let valid = |line: &str| dogfight_io::sweep::valid_line::<R>(&header, line);
    let mut journal = output
        .open(&header, identity, rows.clone(), job.resume, &valid)
        .map_err(running)?;
    let fresh = rows.end - journal.remaining().start;
    fill_with_progress(&mut journal, job.threads, |i| table::line(&row(i)))?;
    journal.finish().map_err(running)?;
    done(path, rows, fresh)?;
    if let Some(p) = output.finish().map_err(running)? {
        eprintln!("converted to {}", p.display());
    }
    Ok(())
}

/// A sweep file's error: bad input (exit 2) where the file is not this sweep's, a failure
/// while running (exit 1) where it cannot be read or written (a full disk).
fn running(e: SweepError) -> CliError {
    match e {
        SweepError::Io { .. } => CliError::Failure(e.into()),
        other => CliError::usage(other),
    }
}

/// Fills the journal with a progress bar on a terminal, quiet otherwise.
fn fill_with_progress<F>(journal: &mut Journal, threads: usize, row: F) -> Result<()>
where
    F: Fn(u64) -> String + Sync,
{
    let rest = journal.remaining();
    let bar = match std::io::stderr().is_terminal() {
        true => indicatif::ProgressBar::new(rest.end - rest.start),
        false => indicatif::ProgressBar::hidden(),
    };
    let rate = |s: &indicatif::ProgressState, w: &mut dyn std::fmt::Write| {
        let _ = write!(w, "{:.0} rows/s", s.per_sec());
    };
    let style =
        indicatif::ProgressStyle::with_template("{bar:40} {pos}/{len} rows  {rate}  ETA {eta}");
    bar.set_style(style.expect("template").with_key("rate", rate));
    // Chunks of about 0.05-0.2 s of work: little is lost to an interruption.
    // (threads is at most dogfight_io::sweep::MAX_THREADS: no overflow.)
    let chunk = 64u64.saturating_mul(threads as u64);
    fill(journal, threads, chunk, row, |n| bar.inc(n)).map_err(running)?;
    bar.finish_and_clear();
    Ok(())
}

fn backward(a: &BackwardSweepArgs) -> Result<()> {
    let job = &a.common.job(Overrides::default())?;
    a.common.check_files(job, None)?;
    let duration = a.duration.or(job.duration).unwrap_or(10.0);
    if !(duration.is_finite() && duration > 0.0) {
        return Err(CliError::usage(format!(
            "--duration: must be a positive number of seconds, got {}",
            dogfight_core::error::num(duration)
        )));
    }
    let d = design(a.grid.as_deref(), job.random, job.seed).map_err(CliError::usage)?;
    let extra = json!({ "grid": a.grid, "duration": duration });
    run_sweep(
        job,
        "sweep backward",
        extra,
        d.len(),
        |i| job.backward_row(&d, i, duration),
        |journal, rows, fresh| {
            eprintln!(
                "wrote rows {}..{} of {} ({fresh} this run) to {}",
                rows.start,
                rows.end,
                d.len(),
                journal.display()
            );
            Ok(())
        },
    )
}

fn engage(a: &EngageSweepArgs) -> Result<()> {
    let o = Overrides {
        dt: a.dt,
        max_time: a.max_time,
        ..Overrides::default()
    };
    let job = &a.common.job(o)?;
    a.common.check_files(job, a.from.as_deref())?;
    if job.duration.is_some() {
        return Err(CliError::usage(
            "duration: sweep engage does not use the scenario's duration (the starts' backward \
             durations are --durations MIN:MAX); remove it",
        ));
    }
    let pairs = law_pairs(&a.pursuer, &a.evader, job.model).map_err(CliError::usage)?;
    let starts = EngageStarts::resolve(a.from.as_deref(), job.random, job.seed, &a.durations)
        .map_err(CliError::usage)?;
    let opts = &job.engage;
    let extra = json!({
        "pairs": pairs, "from": a.from.as_ref().map(|p| p.display().to_string()),
        "durations": a.durations, "dt": opts.dt, "max_time": opts.max_time,
    });
    let row = |k: u64| job.engage_row(k, &pairs, &starts);
    let len = (starts.len().checked_mul(pairs.len() as u64))
        .ok_or_else(|| CliError::usage("starts times strategy pairs: more than 2^64 rows"))?;
    run_sweep(job, "sweep engage", extra, len, row, |journal, _, _| {
        let stats = pair_stats(journal, &pairs).map_err(anyhow::Error::from)?;
        print!("{}", summary_table(&pairs, &stats));
        Ok(())
    })
}
