//! `dogfight sweep backward|engage`: many trajectories, one summary row each, written in
//! index order to a resumable CSV (see `dogfight_io::sweep`), on several threads, optionally
//! one shard of the whole.

use std::fs::File;
use std::io::IsTerminal;
use std::path::{Path, PathBuf};

use anyhow::{Context, Result};
use dogfight_core::model::{Flight, Model, ModelKind, Standard, Vectogram, ZeroG};
use dogfight_core::solve::backward::BackwardOptions;
use dogfight_core::solve::engage::{self, EngageOptions, EngageProblem};
use dogfight_core::sweep::{self, BackwardSummary, Design, Draw, TerminalRanges};
use dogfight_core::GameParams;
use dogfight_core::{registry as strategy, strategy::Strategy};
use dogfight_io::scenario::Scenario;
use dogfight_io::sweep::{cell, fill, parse_grid, read_ranges, Journal, Shard};
use serde_json::{json, Value};

use crate::usage;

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
    /// FILE.parquet (with the `parquet` feature; the rows are journaled to FILE.parquet.rows.csv
    /// while the sweep runs and converted when it completes).
    #[arg(long)]
    out: PathBuf,
    /// Rows drawn at random on the usable part of the ranges.
    #[arg(long, value_name = "N")]
    random: Option<u64>,
    /// Seed of --random.
    #[arg(long, value_name = "K", default_value_t = 1)]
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
    /// standard, zero-g or vectogram.
    #[arg(long, default_value = "standard")]
    model: String,
    /// Worker threads (default: all cores). The rows do not depend on it.
    #[arg(long)]
    threads: Option<usize>,
    /// Compute only slice i of n (0-based), e.g. a job array's task index: --shard 3/16.
    #[arg(long, value_name = "i/n")]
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
    #[arg(long, value_name = "SPEC")]
    grid: Option<String>,
    /// Seconds of backward integration.
    #[arg(long, default_value_t = 10.0, allow_hyphen_values = true)]
    duration: f64,
}

#[derive(clap::Args)]
pub struct EngageSweepArgs {
    #[command(flatten)]
    common: Common,
    /// Pursuer laws, comma-separated (every pursuer meets every evader).
    #[arg(long, value_delimiter = ',', required = true)]
    pursuer: Vec<String>,
    /// Evader laws, comma-separated.
    #[arg(long, value_delimiter = ',', required = true)]
    evader: Vec<String>,
    /// Start states from a CSV with columns p_x,p_y,p_z,p_v,p_gamma,p_chi,e_x,...,e_chi
    /// instead of --random; from a `sweep backward` file its s1..s7, duration (the minimax
    /// Value of the start) and stop are carried into the rows.
    #[arg(long, value_name = "FILE")]
    from: Option<PathBuf>,
    /// With --random: each start is drawn by integrating backward from random S1..S7 for a
    /// random duration in MIN:MAX seconds (its open-loop minimax Value).
    #[arg(long, default_value = "2:12", value_name = "MIN:MAX")]
    durations: String,
    /// Seconds between control updates.
    #[arg(long, allow_hyphen_values = true)]
    dt: Option<f64>,
    /// Longest engagement, s.
    #[arg(long, allow_hyphen_values = true)]
    max_time: Option<f64>,
}

pub fn run(cmd: SweepCommand) -> Result<()> {
    match cmd {
        SweepCommand::Backward(a) => backward(a),
        SweepCommand::Engage(a) => engage(a),
    }
}

/// Everything validated before any work starts.
struct Setup {
    scenario: Scenario,
    scenario_text: String,
    params: GameParams,
    options: BackwardOptions,
    kind: ModelKind,
    ranges: TerminalRanges,
    shard: Shard,
    threads: usize,
}

fn setup(c: &Common) -> Result<Setup> {
    let (mut scenario, scenario_text) = match &c.scenario {
        Some(p) => (
            Scenario::from_file(p).map_err(usage)?,
            std::fs::read_to_string(p).unwrap_or_default(),
        ),
        None => (Scenario::default(), String::new()),
    };
    if let Some(x) = c.clmax {
        for s in [&mut scenario.pursuer, &mut scenario.evader] {
            s.get_or_insert_with(Default::default).cl_max = Some(x);
        }
    }
    let params = scenario.game_params();
    params.validate().map_err(usage)?;
    let options = scenario.backward_options();
    options.limits.validate().map_err(usage)?;
    let kind: ModelKind = c.model.parse().map_err(usage)?;
    let ranges = match &c.ranges {
        Some(p) => read_ranges(p).map_err(usage)?,
        None => TerminalRanges::default(),
    };
    ranges.validate(params.capture_radius).map_err(usage)?;
    let shard = match &c.shard {
        Some(s) => Shard::parse(s).map_err(usage)?,
        None => Shard::default(),
    };
    let threads = match c.threads {
        Some(0) => return Err(usage("--threads: must be at least 1")),
        Some(n) => n,
        None => std::thread::available_parallelism().map_or(1, |n| n.get()),
    };
    Ok(Setup {
        scenario,
        scenario_text,
        params,
        options,
        kind,
        ranges,
        shard,
        threads,
    })
}

fn identity(command: &str, c: &Common, s: &Setup, header: &str, extra: Value) -> Value {
    json!({
        "command": command,
        "version": env!("CARGO_PKG_VERSION"),
        "model": s.kind.to_string(),
        "random": c.random,
        "seed": c.seed,
        "ranges": { "lo": s.ranges.lo, "hi": s.ranges.hi },
        "scenario": s.scenario_text,
        "clmax": c.clmax,
        "shard": [s.shard.index, s.shard.count],
        "columns": header,
        "extra": extra,
    })
}

/// Where rows go: the CSV journal, and the Parquet file it becomes when complete.
struct Output {
    journal: PathBuf,
    parquet: Option<PathBuf>,
}

impl Output {
    fn new(out: &Path, resume: bool) -> Result<Output> {
        let parquet = out.extension().is_some_and(|e| e == "parquet");
        if parquet && !cfg!(feature = "parquet") {
            return Err(usage(format!(
                "--out {}: Parquet output needs the `parquet` feature (cargo build --release -p \
                 dogfight-cli --features parquet); or write CSV",
                out.display()
            )));
        }
        let o = if parquet {
            let mut j = out.as_os_str().to_owned();
            j.push(".rows.csv");
            Output {
                journal: PathBuf::from(j),
                parquet: Some(out.to_path_buf()),
            }
        } else {
            Output {
                journal: out.to_path_buf(),
                parquet: None,
            }
        };
        if let Some(p) = &o.parquet {
            if p.exists() && !resume {
                return Err(usage(format!(
                    "--out {}: exists already: remove it first",
                    p.display()
                )));
            }
        }
        check_out(&o.journal, resume)?;
        Ok(o)
    }

    /// True when a Parquet sweep is already complete (nothing to do on --resume).
    fn done(&self) -> bool {
        self.parquet
            .as_ref()
            .is_some_and(|p| p.exists() && !self.journal.exists())
    }

    /// Converts the finished journal to Parquet (and removes it), if asked for.
    fn finish(&self) -> Result<()> {
        #[cfg(feature = "parquet")]
        if let Some(p) = &self.parquet {
            dogfight_io::sweep::csv_to_parquet(&self.journal, p).map_err(anyhow::Error::from)?;
            std::fs::remove_file(&self.journal)
                .with_context(|| self.journal.display().to_string())?;
            eprintln!("converted to {}", p.display());
        }
        Ok(())
    }
}

/// Fails early (before any work) when the output cannot be created.
fn check_out(out: &Path, resume: bool) -> Result<()> {
    if let Some(dir) = out.parent().filter(|d| !d.as_os_str().is_empty()) {
        if !dir.is_dir() {
            return Err(usage(format!(
                "--out {}: the directory {} does not exist",
                out.display(),
                dir.display()
            )));
        }
    }
    if out.exists() && !resume {
        return Err(usage(format!(
            "--out {}: exists already: --resume continues it, or remove it first",
            out.display()
        )));
    }
    Ok(())
}

/// Fills the journal with a progress bar on a terminal, quiet otherwise.
fn fill_with_progress<F>(journal: &mut Journal, threads: usize, row: F) -> Result<()>
where
    F: Fn(u64) -> String + Sync,
{
    let rest = journal.remaining();
    let bar = if std::io::stderr().is_terminal() {
        let b = indicatif::ProgressBar::new(rest.end - rest.start);
        b.set_style(
            indicatif::ProgressStyle::with_template("{bar:40} {pos}/{len} rows  {rate}  ETA {eta}")
                .expect("template")
                .with_key(
                    "rate",
                    |s: &indicatif::ProgressState, w: &mut dyn std::fmt::Write| {
                        let _ = write!(w, "{:.0} rows/s", s.per_sec());
                    },
                ),
        );
        b
    } else {
        indicatif::ProgressBar::hidden()
    };
    // Chunks of about 0.05-0.2 s of work: little is lost to an interruption.
    let chunk = 64 * threads as u64;
    fill(journal, threads, chunk, row, |n| bar.inc(n)).map_err(anyhow::Error::from)?;
    bar.finish_and_clear();
    Ok(())
}

const FLIGHT_COLUMNS: [&str; 6] = ["x", "y", "z", "v", "gamma", "chi"];

fn flight_header(prefix: &str) -> Vec<String> {
    ["p", "e"]
        .iter()
        .flat_map(|p| FLIGHT_COLUMNS.map(|c| format!("{prefix}{p}_{c}")))
        .collect()
}

fn flight_cells(f: Option<&[Flight; 2]>, row: &mut Vec<String>) {
    for who in 0..2 {
        let v = f.map(|f| {
            let a = &f[who];
            [a.pos[0], a.pos[1], a.pos[2], a.speed, a.gamma, a.chi]
        });
        for k in 0..6 {
            row.push(cell(v.map(|v| v[k])));
        }
    }
}

fn backward_header() -> String {
    let mut h: Vec<String> = vec!["index".into()];
    h.extend((1..=7).map(|i| format!("s{i}")));
    h.extend(["duration".into(), "stop".into()]);
    h.extend(flight_header(""));
    h.extend([
        "hamiltonian_max_abs".into(),
        "pursuer_hamiltonian_drift".into(),
        "evader_hamiltonian_drift".into(),
        "entered_capture_sphere".into(),
        "rhs_evaluations".into(),
    ]);
    h.join(",")
}

fn backward_line(i: u64, s: &BackwardSummary) -> String {
    let mut row = vec![i.to_string()];
    let t = s.terminal.map(|t| t.to_array());
    for k in 0..7 {
        row.push(cell(t.map(|t| t[k])));
    }
    row.push(s.duration.to_string());
    row.push(s.stop.to_string());
    flight_cells(s.start.as_ref(), &mut row);
    let inv = s.invariants;
    row.push(cell(inv.map(|v| v.hamiltonian_max_abs)));
    row.push(cell(inv.map(|v| v.pursuer_hamiltonian_drift)));
    row.push(cell(inv.map(|v| v.evader_hamiltonian_drift)));
    row.push(cell(s.entered_capture_sphere));
    row.push(s.n_rhs.to_string());
    row.join(",")
}

/// One backward summary with the model `kind` (the zero-g and vectogram models take their
/// speeds and forces from the terminal state, as `dogfight backward` does).
fn summarise(s: &Setup, draw: Draw, duration: f64) -> BackwardSummary {
    let (p, r, o) = (&s.params, s.params.capture_radius, &s.options);
    match s.kind {
        ModelKind::Standard => sweep::backward_summary(|_| Standard::new(p), draw, r, duration, o),
        ModelKind::ZeroG => {
            sweep::backward_summary(|t| ZeroG::from_terminal(p, t), draw, r, duration, o)
        }
        ModelKind::Vectogram => {
            sweep::backward_summary(|t| Vectogram::from_terminal(p, t), draw, r, duration, o)
        }
    }
}

fn design(c: &Common, grid: Option<&str>) -> Result<Design> {
    match (grid, c.random) {
        (Some(_), Some(_)) => Err(usage("--grid and --random: give one of them")),
        (None, None) => Err(usage("design: give --grid SPEC or --random N")),
        (Some(g), None) => Ok(Design::Grid {
            counts: parse_grid(g).map_err(usage)?,
        }),
        (None, Some(0)) => Err(usage("--random: needs at least 1 row")),
        (None, Some(n)) => Ok(Design::Random { n, seed: c.seed }),
    }
}

fn backward(a: BackwardSweepArgs) -> Result<()> {
    let c = &a.common;
    let s = setup(c)?;
    if !(a.duration.is_finite() && a.duration > 0.0) {
        return Err(usage(format!(
            "--duration: must be a positive number of seconds, got {}",
            a.duration
        )));
    }
    let d = design(c, a.grid.as_deref())?;
    let output = Output::new(&c.out, c.resume)?;
    if output.done() {
        eprintln!("{}: complete", c.out.display());
        return Ok(());
    }
    let header = backward_header();
    let id = identity(
        "sweep backward",
        c,
        &s,
        &header,
        json!({ "grid": a.grid, "duration": a.duration }),
    );
    let rows = s.shard.rows(d.len());
    let mut journal =
        Journal::open(&output.journal, &header, id, rows.clone(), c.resume).map_err(usage)?;
    let start = journal.remaining().start;
    let r = s.params.capture_radius;
    fill_with_progress(&mut journal, s.threads, |i| {
        let draw = d.draw(&s.ranges, i, r);
        backward_line(i, &summarise(&s, draw, a.duration))
    })?;
    journal.finish().map_err(usage)?;
    eprintln!(
        "wrote rows {}..{} of {} ({} this run) to {}",
        rows.start,
        rows.end,
        d.len(),
        rows.end - start,
        output.journal.display()
    );
    output.finish()
}

/// The start states of an engagement sweep.
enum Starts {
    /// Drawn by backward integration: (draw, duration) per row.
    Backward { design: Design, lo: f64, hi: f64 },
    /// Read from a file.
    File(Vec<FileStart>),
}

/// One row of `--from`: the start (None where the row has none, e.g. a backward sweep's
/// row off the usable part) and, when the file is a backward sweep's, its S1..S7, duration
/// (the minimax Value of the start) and stop reason.
struct FileStart {
    flights: Option<[Flight; 2]>,
    terminal: Option<dogfight_core::TerminalParams>,
    duration: Option<f64>,
    stop: String,
}

fn read_starts(path: &Path) -> Result<Vec<FileStart>> {
    let name = path.display().to_string();
    let file = File::open(path).map_err(|e| usage(format!("--from {name}: {e}")))?;
    let mut rd = csv::ReaderBuilder::new().from_reader(file);
    let headers = rd
        .headers()
        .map_err(|e| usage(format!("--from {name}: {e}")))?
        .clone();
    let cols: Vec<String> = flight_header("");
    let idx: Vec<usize> = cols
        .iter()
        .map(|c| {
            headers.iter().position(|h| h == c).ok_or_else(|| {
                usage(format!(
                    "--from {name}: no column '{c}' (needs {})",
                    cols.join(",")
                ))
            })
        })
        .collect::<Result<_>>()?;
    let optional = |c: &str| headers.iter().position(|h| h == c);
    let s_cols: Option<Vec<usize>> = (1..=7).map(|i| optional(&format!("s{i}"))).collect();
    let (d_col, stop_col) = (optional("duration"), optional("stop"));
    let mut out = Vec::new();
    for (k, rec) in rd.records().enumerate() {
        let line = k + 2;
        let rec = rec.map_err(|e| usage(format!("--from {name}: line {line}: {e}")))?;
        let num = |i: Option<usize>| i.and_then(|i| rec.get(i)?.trim().parse::<f64>().ok());
        let terminal = s_cols.as_ref().and_then(|c| {
            let v: Option<Vec<f64>> = c.iter().map(|&i| num(Some(i))).collect();
            v.map(|v| dogfight_core::TerminalParams::new(v.try_into().expect("seven")))
        });
        let duration = num(d_col);
        let stop = stop_col.and_then(|i| rec.get(i)).unwrap_or("").to_string();
        let cells: Vec<&str> = idx.iter().map(|&i| rec.get(i).unwrap_or("")).collect();
        if cells.iter().all(|c| c.trim().is_empty()) {
            out.push(FileStart {
                flights: None,
                terminal,
                duration,
                stop,
            });
            continue;
        }
        let mut v = [0.0; 12];
        for (j, c) in cells.iter().enumerate() {
            v[j] = c
                .trim()
                .parse::<f64>()
                .ok()
                .filter(|x| x.is_finite())
                .ok_or_else(|| {
                    usage(format!(
                        "--from {name}: line {line}, column {}: '{c}' is not a finite number",
                        cols[j]
                    ))
                })?;
        }
        let f = |o: usize| Flight {
            pos: [v[o], v[o + 1], v[o + 2]],
            speed: v[o + 3],
            gamma: v[o + 4],
            chi: v[o + 5],
        };
        out.push(FileStart {
            flights: Some([f(0), f(6)]),
            terminal,
            duration,
            stop,
        });
    }
    if out.is_empty() {
        return Err(usage(format!("--from {name}: no rows")));
    }
    Ok(out)
}

fn parse_durations(s: &str) -> Result<(f64, f64)> {
    let bad = || {
        usage(format!(
            "--durations: '{s}' is not MIN:MAX seconds with 0 < MIN <= MAX"
        ))
    };
    let (a, b) = s.split_once(':').ok_or_else(bad)?;
    let lo: f64 = a.trim().parse().map_err(|_| bad())?;
    let hi: f64 = b.trim().parse().map_err(|_| bad())?;
    if !(lo.is_finite() && hi.is_finite() && lo > 0.0 && lo <= hi) {
        return Err(bad());
    }
    Ok((lo, hi))
}

fn engage_header() -> String {
    let mut h: Vec<String> = vec![
        "index".into(),
        "start".into(),
        "pursuer".into(),
        "evader".into(),
    ];
    h.extend((1..=7).map(|i| format!("s{i}")));
    h.extend(["minimax_duration".into(), "backward_stop".into()]);
    h.extend(flight_header(""));
    h.extend(
        [
            "outcome",
            "capture_time",
            "min_range",
            "min_range_time",
            "end_time",
            "started_inside",
        ]
        .map(String::from),
    );
    h.join(",")
}

type Law<M, const N: usize> = Box<dyn Strategy<M, N>>;
type LawFactory<M, const N: usize> = fn(&str, &str) -> Result<Law<M, N>, dogfight_core::Error>;

fn engage(a: EngageSweepArgs) -> Result<()> {
    let c = &a.common;
    let s = setup(c)?;
    for (names, field) in [(&a.pursuer, "pursuer"), (&a.evader, "evader")] {
        for n in names {
            if n == "open-loop" {
                return Err(usage(format!(
                    "{field}: open-loop needs a backward solution per start; not for sweeps"
                )));
            }
            strategy::check_fits(n, s.kind, field).map_err(usage)?;
        }
    }
    let pairs: Vec<(String, String)> = a
        .pursuer
        .iter()
        .flat_map(|p| a.evader.iter().map(move |e| (p.clone(), e.clone())))
        .collect();
    let defaults = EngageOptions::default();
    let mut opts = EngageOptions {
        dt: a.dt.or(s.scenario.dt).unwrap_or(defaults.dt),
        max_time: a
            .max_time
            .or(s.scenario.max_time)
            .unwrap_or(defaults.max_time),
        limits: s.options.limits,
        ..defaults
    };
    opts.ode.rtol = s.options.ode.rtol;
    opts.ode.atol = s.options.ode.atol;
    opts.validate().map_err(usage)?;
    let starts = match (&a.from, c.random) {
        (Some(_), Some(_)) => return Err(usage("--from and --random: give one of them")),
        (None, None) => return Err(usage("starts: give --random N or --from FILE")),
        (Some(p), None) => Starts::File(read_starts(p)?),
        (None, Some(_)) => {
            let (lo, hi) = parse_durations(&a.durations)?;
            Starts::Backward {
                design: design(c, None)?,
                lo,
                hi,
            }
        }
    };
    let n_starts = match &starts {
        Starts::Backward { design, .. } => design.len(),
        Starts::File(v) => v.len() as u64,
    };
    let output = Output::new(&c.out, c.resume)?;
    if output.done() {
        eprintln!("{}: complete", c.out.display());
        return Ok(());
    }
    let header = engage_header();
    let id = identity(
        "sweep engage",
        c,
        &s,
        &header,
        json!({
            "pairs": pairs, "from": a.from.as_ref().map(|p| p.display().to_string()),
            "durations": a.durations, "dt": opts.dt, "max_time": opts.max_time,
        }),
    );
    let total = n_starts * pairs.len() as u64;
    let rows = s.shard.rows(total);
    let mut journal =
        Journal::open(&output.journal, &header, id, rows.clone(), c.resume).map_err(usage)?;
    let np = pairs.len() as u64;
    let r = s.params.capture_radius;
    let row = |k: u64| -> String {
        let (i, (pn, en)) = (k / np, &pairs[(k % np) as usize]);
        let mut line = vec![k.to_string(), i.to_string(), pn.clone(), en.clone()];
        let (terminal, start, value, bstop) = match &starts {
            Starts::Backward { design, lo, hi } => {
                let draw = design.draw(&s.ranges, i, r);
                let t = sweep::uniform_for_row(c.seed, i, *lo, *hi);
                let b = summarise(&s, draw, t);
                (b.terminal, b.start, Some(b.duration), Some(b.stop))
            }
            Starts::File(v) => {
                let f = &v[i as usize];
                (f.terminal, f.flights, f.duration, Some(f.stop.as_str()))
            }
        };
        let ta = terminal.map(|t| t.to_array());
        for k in 0..7 {
            line.push(cell(ta.map(|t| t[k])));
        }
        line.push(cell(value));
        line.push(bstop.unwrap_or("").to_string());
        flight_cells(start.as_ref(), &mut line);
        let result = start.map(|f| match s.kind {
            ModelKind::Standard => play(
                Standard::new(&s.params),
                f,
                r,
                opts,
                pn,
                en,
                strategy::standard_law,
            ),
            ModelKind::ZeroG => play(
                ZeroG::new(
                    [s.params.pursuer, s.params.evader],
                    [f[0].speed, f[1].speed],
                ),
                f,
                r,
                opts,
                pn,
                en,
                strategy::zero_g_law,
            ),
            ModelKind::Vectogram => play(
                Vectogram::from_speeds(&s.params, [f[0].speed, f[1].speed]),
                f,
                r,
                opts,
                pn,
                en,
                strategy::vectogram_law,
            ),
        });
        match result {
            Some(Ok(e)) => line.extend(e),
            Some(Err(why)) => {
                line.push(why);
                line.extend(std::iter::repeat(String::new()).take(5));
            }
            None => {
                line.push("no_start".into());
                line.extend(std::iter::repeat(String::new()).take(5));
            }
        }
        line.join(",")
    };
    fill_with_progress(&mut journal, s.threads, row)?;
    journal.finish().map_err(usage)?;
    print_summary(&output.journal, &pairs)?;
    output.finish()
}

/// One engagement: outcome, capture time, min range, its time, end time, started inside.
fn play<const N: usize, M: Model<N> + 'static>(
    model: M,
    f: [Flight; 2],
    r: f64,
    opts: EngageOptions,
    pn: &str,
    en: &str,
    law: LawFactory<M, N>,
) -> Result<[String; 6], String> {
    let problem = EngageProblem::new(model, f, r, opts).map_err(|_| "invalid_start".to_string())?;
    let mut p = law(pn, "pursuer").map_err(|e| e.to_string())?;
    let mut e = law(en, "evader").map_err(|e| e.to_string())?;
    let sol = engage::simulate(&problem, p.as_mut(), e.as_mut());
    Ok([
        sol.outcome.name().to_string(),
        cell(sol.capture_time),
        sol.min_range.to_string(),
        sol.min_range_time.to_string(),
        sol.end_time.to_string(),
        sol.started_inside.to_string(),
    ])
}

/// Reads the finished file back (resumed parts included) and prints one line per pair.
fn print_summary(out: &Path, pairs: &[(String, String)]) -> Result<()> {
    let mut rd = csv::Reader::from_path(out).with_context(|| out.display().to_string())?;
    let h = rd.headers()?.clone();
    let col = |n: &str| h.iter().position(|c| c == n).expect("our column");
    let (cp, ce, co, ct, cv) = (
        col("pursuer"),
        col("evader"),
        col("outcome"),
        col("capture_time"),
        col("minimax_duration"),
    );
    struct Acc {
        n: usize,
        captured: Vec<f64>,
        excess: Vec<f64>,
    }
    let mut acc: Vec<Acc> = pairs
        .iter()
        .map(|_| Acc {
            n: 0,
            captured: Vec::new(),
            excess: Vec::new(),
        })
        .collect();
    for rec in rd.records() {
        let rec = rec?;
        let Some(j) = pairs
            .iter()
            .position(|(p, e)| rec.get(cp) == Some(p) && rec.get(ce) == Some(e))
        else {
            continue;
        };
        let a = &mut acc[j];
        a.n += 1;
        if rec.get(co) == Some("captured") {
            if let Some(t) = rec.get(ct).and_then(|s| s.parse::<f64>().ok()) {
                a.captured.push(t);
                if let Some(v) = rec.get(cv).and_then(|s| s.parse::<f64>().ok()) {
                    a.excess.push(t - v);
                }
            }
        }
    }
    println!("| pursuer | evader | runs | captured | capture rate | mean Value (s) | median | p90 | mean (capture - minimax) (s) |");
    println!("|---|---|---|---|---|---|---|---|---|");
    for ((p, e), a) in pairs.iter().zip(acc.iter_mut()) {
        a.captured.sort_by(f64::total_cmp);
        let q = |x: f64| -> String {
            if a.captured.is_empty() {
                "-".into()
            } else {
                let k = ((a.captured.len() - 1) as f64 * x).round() as usize;
                format!("{:.3}", a.captured[k])
            }
        };
        let mean = |v: &[f64]| -> String {
            if v.is_empty() {
                "-".into()
            } else {
                format!("{:.3}", v.iter().sum::<f64>() / v.len() as f64)
            }
        };
        println!(
            "| {p} | {e} | {} | {} | {:.1}% | {} | {} | {} | {} |",
            a.n,
            a.captured.len(),
            if a.n > 0 {
                100.0 * a.captured.len() as f64 / a.n as f64
            } else {
                0.0
            },
            mean(&a.captured),
            q(0.5),
            q(0.9),
            mean(&a.excess),
        );
    }
    Ok(())
}
