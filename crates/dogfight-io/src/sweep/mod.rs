//! Sweep files: the validated [`SweepJob`]; grid specs, ranges files and shard specs parsed
//! strictly; the output files ([`SweepOutput`]); the resumable CSV journal every sweep writes,
//! the ordered parallel loop that fills it, and its readers ([`read_starts`] for `sweep
//! engage --from`, [`pair_stats`] for the closing summary), all through the row types of
//! [`crate::table`].
//!
//! **Resumption.** Rows go to the output in index order, a whole chunk at a time, each chunk
//! flushed before the next is started, so after an interruption at any point (Ctrl-C or
//! `kill -9`) the file holds a prefix of the rows, possibly followed by one partial line.
//! A sidecar `FILE.meta.json` records what the sweep is (its identity: command, model, design,
//! ranges, options, shard, columns). `--resume` checks that identity, drops a trailing partial
//! line, checks the index of the last row, and carries on with the next index: no row is
//! lost or duplicated, and since every row is a pure function of its index the finished file
//! is byte for byte the file of an uninterrupted run.

use std::fs::{File, OpenOptions};
use std::io::{self, BufRead, Read, Seek, SeekFrom, Write};
use std::ops::Range;
use std::path::{Path, PathBuf};

use dogfight_core::model::ModelKind;
use dogfight_core::solve::backward::BackwardOptions;
use dogfight_core::solve::engage::EngageOptions;
use dogfight_core::sweep::{Design, TerminalRanges};
use dogfight_core::GameParams;
use serde::Deserialize;
use serde_json::Value;
use thiserror::Error;

use crate::scenario::{Overrides, Scenario};

mod engage;
#[cfg(feature = "parquet")]
mod parquet;
mod rows;

pub use rows::valid_line;

pub use engage::{
    law_pairs, pair_stats, read_starts, summary_table, EngageStarts, FileStart, PairStats,
};
#[cfg(feature = "parquet")]
pub use parquet::csv_to_parquet;

/// Errors of sweep inputs and files.
#[derive(Debug, Error)]
pub enum SweepError {
    /// A malformed or out-of-range option.
    #[error("{field}: {reason}")]
    Invalid {
        /// The option or field.
        field: String,
        /// Why.
        reason: String,
    },
    /// A file could not be read or written.
    #[error("{path}: {source}")]
    Io {
        /// The file.
        path: String,
        /// The cause.
        source: io::Error,
    },
    /// `--resume` on a file that is not this sweep's.
    #[error("{path}: cannot resume: {reason}")]
    Resume {
        /// The file.
        path: String,
        /// Why.
        reason: String,
    },
    /// A game, model or integrator setting is out of range.
    #[error(transparent)]
    Setting(#[from] dogfight_core::Error),
    /// The scenario file cannot be read or is invalid.
    #[error(transparent)]
    Scenario(#[from] crate::scenario::ScenarioError),
}

/// A validated sweep: the model, constants and options every row uses, the ranges of S1..S7,
/// this run's shard, threads and output, and what identifies the sweep on `--resume`.
#[derive(Debug, Clone)]
pub struct SweepJob {
    /// Which model (`--model`; the zero-g speeds and vectogram forces follow the rule of
    /// [`dogfight_core::model::kind`]: terminal speeds for backward rows, start speeds for
    /// engagements).
    pub model: ModelKind,
    /// Aircraft and game constants.
    pub params: GameParams,
    /// Backward integration settings.
    pub options: BackwardOptions,
    /// Engagement settings (`sweep engage`).
    pub engage: EngageOptions,
    /// The ranges of S1..S7 (`--ranges`, else the defaults), reaching the usable part.
    pub ranges: TerminalRanges,
    /// `--shard`, else the whole.
    pub shard: Shard,
    /// Where the rows go (checked before any work).
    pub output: SweepOutput,
    /// `--resume`: continue the output.
    pub resume: bool,
    /// Worker threads (`--threads`, else all cores); the rows do not depend on them.
    pub threads: usize,
    /// `--random` and `--seed`, as given.
    pub random: Option<u64>,
    /// The seed of `--random` (row i of a random design uses stream i).
    pub seed: u64,
    /// The scenario's `duration`, s (`sweep backward`'s default for `--duration`).
    pub duration: Option<f64>,
    clmax: Option<f64>,
    scenario_text: String,
}

impl SweepJob {
    /// Reads the scenario file (if any) and validates it merged with `o` into a sweep job.
    pub fn resolve(scenario: Option<&Path>, o: &Overrides) -> Result<SweepJob, SweepError> {
        let (s, scenario_text) = match scenario {
            Some(p) => (
                Scenario::from_file(p)?,
                crate::input::read_text(p, crate::input::MAX_INPUT_BYTES).unwrap_or_default(),
            ),
            None => (Scenario::default(), String::new()),
        };
        s.check()?;
        let params = s.params_with(o);
        params.validate()?;
        let options = s.backward_options();
        options.limits.validate()?;
        options.ode.validate().map_err(dogfight_core::Error::from)?;
        // --model, else the scenario's, else standard.
        let model: ModelKind = o
            .model
            .as_deref()
            .or(s.model.as_deref())
            .unwrap_or("standard")
            .parse()?;
        for (key, given, why) in [
            (
                "terminal",
                s.terminal.is_some(),
                "S1..S7 come from --grid or --random",
            ),
            (
                "initial",
                s.initial.is_some(),
                "the starts come from --from or --random",
            ),
            (
                "strategy",
                s.strategy.is_some(),
                "the laws are --pursuer and --evader",
            ),
        ] {
            if given {
                return Err(invalid(
                    key,
                    format!("a sweep does not use it ({why}); remove it from the scenario"),
                ));
            }
        }
        let ranges = match &o.ranges {
            Some(p) => read_ranges(p)?,
            None => TerminalRanges::default(),
        };
        ranges.validate(params.capture_radius)?;
        let shard = match &o.shard {
            Some(s) => Shard::parse(s)?,
            None => Shard::default(),
        };
        let engage = s.engage_options_with(o);
        engage.validate()?;
        let threads = match o.threads {
            Some(0) => return Err(invalid("--threads", "must be at least 1")),
            Some(n) if n > MAX_THREADS => {
                return Err(invalid(
                    "--threads",
                    format!(
                        "must be at most {MAX_THREADS}, got {n}; for more parallelism run \
                         shards (--shard i/n) on several machines"
                    ),
                ))
            }
            Some(n) => n,
            None => std::thread::available_parallelism().map_or(1, |n| n.get()),
        };
        let out = o
            .out
            .as_deref()
            .ok_or_else(|| invalid("--out", "missing"))?;
        Ok(SweepJob {
            model,
            params,
            options,
            engage,
            ranges,
            shard,
            output: SweepOutput::new(out, o.resume)?,
            resume: o.resume,
            threads,
            random: o.random,
            seed: o.seed.unwrap_or(1),
            duration: s.duration,
            clmax: o.clmax,
            scenario_text,
        })
    }

    /// The identity of the sweep `command` with CSV `columns` and the command's `extra`
    /// settings: what its sidecar records and `--resume` compares.
    pub fn identity(&self, command: &str, columns: &str, extra: Value) -> Value {
        serde_json::json!({
            "command": command,
            "version": env!("CARGO_PKG_VERSION"),
            "model": self.model.to_string(),
            "random": self.random,
            "seed": self.seed,
            "ranges": { "lo": self.ranges.lo, "hi": self.ranges.hi },
            "scenario": self.scenario_text,
            "clmax": self.clmax,
            "shard": [self.shard.index, self.shard.count],
            "columns": columns,
            "extra": extra,
        })
    }
}

/// The most worker threads of one sweep (`--threads`).
pub const MAX_THREADS: usize = 256;

pub(crate) fn invalid(field: &str, reason: impl Into<String>) -> SweepError {
    SweepError::Invalid {
        field: field.to_string(),
        reason: reason.into(),
    }
}

pub(crate) fn io_err(path: &Path, source: io::Error) -> SweepError {
    SweepError::Io {
        path: path.display().to_string(),
        source,
    }
}

/// `--grid SPEC`: `s1=4,s4=11` gives 4 evenly spaced values of S1 and 11 of S4 over their
/// ranges; parameters not named sit at the middle of their range (count 1).
pub fn parse_grid(spec: &str) -> Result<[usize; 7], SweepError> {
    let mut counts = [1usize; 7];
    let mut seen = [false; 7];
    if spec.trim().is_empty() {
        return Err(invalid("--grid", "empty (expected e.g. s1=4,s4=11)"));
    }
    for part in spec.split(',') {
        let part = part.trim();
        let (name, count) = part
            .split_once('=')
            .ok_or_else(|| invalid("--grid", format!("'{part}' is not NAME=COUNT (e.g. s4=11)")))?;
        let i = match name.trim() {
            "s1" => 0,
            "s2" => 1,
            "s3" => 2,
            "s4" => 3,
            "s5" => 4,
            "s6" => 5,
            "s7" => 6,
            other => {
                return Err(invalid(
                    "--grid",
                    format!("'{other}' is not a terminal parameter (s1..s7)"),
                ))
            }
        };
        if seen[i] {
            return Err(invalid("--grid", format!("s{} given twice", i + 1)));
        }
        seen[i] = true;
        let n: usize = count.trim().parse().map_err(|_| {
            invalid(
                "--grid",
                format!("s{}: '{count}' is not a whole number of points", i + 1),
            )
        })?;
        if n == 0 {
            return Err(invalid(
                "--grid",
                format!("s{}: needs at least 1 point", i + 1),
            ));
        }
        counts[i] = n;
    }
    let total = counts
        .iter()
        .try_fold(1u64, |acc, &c| acc.checked_mul(c as u64));
    match total {
        Some(t) if t <= 1 << 40 => Ok(counts),
        _ => Err(invalid("--grid", "more than 2^40 points")),
    }
}

/// The design of `--grid SPEC` or `--random N` (with `--seed`): exactly one of them.
pub fn design(grid: Option<&str>, random: Option<u64>, seed: u64) -> Result<Design, SweepError> {
    match (grid, random) {
        (Some(_), Some(_)) => Err(invalid("--grid and --random", "give one of them")),
        (None, None) => Err(invalid("design", "give --grid SPEC or --random N")),
        (Some(g), None) => Ok(Design::Grid {
            counts: parse_grid(g)?,
        }),
        (None, Some(0)) => Err(invalid("--random", "needs at least 1 row")),
        (None, Some(n)) => Ok(Design::Random { n, seed }),
    }
}

/// `--durations MIN:MAX`: seconds, 0 < MIN <= MAX.
pub fn parse_durations(s: &str) -> Result<(f64, f64), SweepError> {
    let bad = || {
        invalid(
            "--durations",
            format!("'{s}' is not MIN:MAX seconds with 0 < MIN <= MAX"),
        )
    };
    let (a, b) = s.split_once(':').ok_or_else(bad)?;
    let lo: f64 = a.trim().parse().map_err(|_| bad())?;
    let hi: f64 = b.trim().parse().map_err(|_| bad())?;
    if !(lo.is_finite() && hi.is_finite() && lo > 0.0 && lo <= hi) {
        return Err(bad());
    }
    Ok((lo, hi))
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct RangesFile {
    s1: Option<[f64; 2]>,
    s2: Option<[f64; 2]>,
    s3: Option<[f64; 2]>,
    s4: Option<[f64; 2]>,
    s5: Option<[f64; 2]>,
    s6: Option<[f64; 2]>,
    s7: Option<[f64; 2]>,
}

/// `--ranges FILE`: a TOML file `s1 = [min, max]` ... `s7 = [min, max]` (ft/s and rad);
/// parameters not given keep the default range. Unknown keys are errors. The ranges are
/// validated by the caller ([`TerminalRanges::validate`]) with the game's capture radius.
pub fn read_ranges(path: &Path) -> Result<TerminalRanges, SweepError> {
    let text = crate::input::read_text(path, crate::input::MAX_INPUT_BYTES)
        .map_err(|e| io_err(path, e))?;
    let f: RangesFile = toml::from_str(&text).map_err(|e| SweepError::Invalid {
        field: path.display().to_string(),
        reason: e.message().replace('\n', " "),
    })?;
    let mut r = TerminalRanges::default();
    for (i, v) in [f.s1, f.s2, f.s3, f.s4, f.s5, f.s6, f.s7]
        .iter()
        .enumerate()
    {
        if let Some([lo, hi]) = v {
            r.lo[i] = *lo;
            r.hi[i] = *hi;
        }
    }
    Ok(r)
}

/// `--shard i/n`: the i-th (0-based) of n contiguous, disjoint slices of the rows.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Shard {
    /// 0-based.
    pub index: u64,
    /// How many.
    pub count: u64,
}

impl Default for Shard {
    fn default() -> Self {
        Shard { index: 0, count: 1 }
    }
}

impl Shard {
    /// Parses `i/n` with 0 <= i < n.
    pub fn parse(s: &str) -> Result<Shard, SweepError> {
        let bad = || invalid("--shard", format!("'{s}' is not i/n with 0 <= i < n"));
        let (i, n) = s.split_once('/').ok_or_else(bad)?;
        let index: u64 = i.trim().parse().map_err(|_| bad())?;
        let count: u64 = n.trim().parse().map_err(|_| bad())?;
        if count == 0 || index >= count {
            return Err(bad());
        }
        Ok(Shard { index, count })
    }

    /// This shard's rows of `0..len`: [i len / n, (i + 1) len / n).
    pub fn rows(&self, len: u64) -> Range<u64> {
        let at = |k: u64| ((k as u128 * len as u128) / self.count as u128) as u64;
        at(self.index)..at(self.index + 1)
    }
}

/// The sidecar file of a sweep output.
pub fn meta_path(out: &Path) -> PathBuf {
    let mut s = out.as_os_str().to_owned();
    s.push(".meta.json");
    PathBuf::from(s)
}

/// The output of a sweep, open for appending rows.
pub struct Journal {
    file: File,
    path: PathBuf,
    rows: Range<u64>,
    next: u64,
    identity: Value,
}

impl Journal {
    /// Opens `path` for the rows `rows` of the sweep `identity`, with CSV `header` (whose
    /// first column is `index`). Without `resume` the file must not exist (finished work is
    /// never overwritten); with it, an existing file of the same sweep is continued after
    /// every row it holds has been checked (see [`Journal::open_checked`]).
    pub fn open(
        path: &Path,
        header: &str,
        identity: Value,
        rows: Range<u64>,
        resume: bool,
    ) -> Result<Journal, SweepError> {
        Self::open_checked(path, header, identity, rows, resume, &|_| true)
    }

    /// [`Journal::open`], with `valid(line)` telling whether a row's line is one this sweep
    /// writes (e.g. that it parses as the row type and writes back to the same bytes). On
    /// `--resume` every complete row is checked: its column count, its index (consecutive
    /// from the shard's first row) and `valid`. The rows from the first damaged one on are
    /// dropped, with a warning, and computed again: since every row is a pure function of
    /// its index, the finished file is still that of an uninterrupted run. The file is read
    /// a line at a time (constant memory).
    pub fn open_checked(
        path: &Path,
        header: &str,
        identity: Value,
        rows: Range<u64>,
        resume: bool,
        valid: &dyn Fn(&str) -> bool,
    ) -> Result<Journal, SweepError> {
        let meta = meta_path(path);
        if resume && path.exists() {
            return Self::reopen(path, header, identity, rows, valid);
        }
        if path.exists() {
            return Err(SweepError::Io {
                path: path.display().to_string(),
                source: io::Error::new(
                    io::ErrorKind::AlreadyExists,
                    "exists already: --resume continues it, or remove it first",
                ),
            });
        }
        // The sidecar first: an output never exists without the record of what it is.
        write_meta(&meta, &identity, false)?;
        let mut file = OpenOptions::new()
            .write(true)
            .create_new(true)
            .open(path)
            .map_err(|e| io_err(path, e))?;
        file.write_all(format!("{header}\n").as_bytes())
            .and_then(|_| file.flush())
            .map_err(|e| io_err(path, e))?;
        Ok(Journal {
            file,
            path: path.to_path_buf(),
            next: rows.start,
            rows,
            identity,
        })
    }

    fn reopen(
        path: &Path,
        header: &str,
        identity: Value,
        rows: Range<u64>,
        valid: &dyn Fn(&str) -> bool,
    ) -> Result<Journal, SweepError> {
        let resume_err = |reason: String| SweepError::Resume {
            path: path.display().to_string(),
            reason,
        };
        let meta = meta_path(path);
        let stored = match crate::input::read_text(&meta, crate::input::MAX_INPUT_BYTES) {
            Ok(text) => serde_json::from_str::<Value>(&text)
                .map_err(|e| resume_err(format!("{} is not valid JSON: {e}", meta.display())))?,
            // A full disk while the sidecar was first written leaves none (or an empty
            // one); the header is written after it, so an output holding no row yet is
            // started again (nothing is lost).
            Err(e) => {
                let len = std::fs::metadata(path).map_or(0, |m| m.len());
                if len <= header.len() as u64 + 1 {
                    std::fs::remove_file(path).map_err(|e| io_err(path, e))?;
                    return Self::open_checked(path, header, identity, rows, false, valid);
                }
                return Err(resume_err(format!(
                    "its sidecar {} cannot be read ({e}), so what it holds is unknown",
                    meta.display()
                )));
            }
        };
        if stored.get("identity") != Some(&identity) {
            let what = first_difference(stored.get("identity").unwrap_or(&Value::Null), &identity);
            return Err(resume_err(format!(
                "it was written by a different sweep ({what}); use another --out or the same \
                 options"
            )));
        }
        let mut file = OpenOptions::new()
            .read(true)
            .write(true)
            .open(path)
            .map_err(|e| io_err(path, e))?;
        let head = format!("{header}\n");
        let columns = header.split(',').count();
        let mut rd = io::BufReader::new(&mut file);
        let mut line = Vec::new();
        let n = (&mut rd)
            .take(head.len() as u64)
            .read_to_end(&mut line)
            .map_err(|e| io_err(path, e))?;
        if line != head.as_bytes() {
            // Killed before even the header was complete: start again.
            if head.as_bytes().starts_with(&line) && rd.fill_buf().is_ok_and(|b| b.is_empty()) {
                drop(rd);
                file.set_len(0).map_err(|e| io_err(path, e))?;
                file.seek(SeekFrom::Start(0)).map_err(|e| io_err(path, e))?;
                file.write_all(head.as_bytes())
                    .map_err(|e| io_err(path, e))?;
                return Ok(Journal {
                    file,
                    path: path.to_path_buf(),
                    next: rows.start,
                    rows,
                    identity,
                });
            }
            return Err(resume_err("its header is not this sweep's".into()));
        }
        // Whole, valid rows only: the first row that is not (a partial last line, or a
        // damaged one) and everything after it is dropped and computed again.
        let mut end = n as u64;
        let mut next = rows.start;
        let mut damaged = None;
        loop {
            line.clear();
            let k = rd
                .read_until(b'\n', &mut line)
                .map_err(|e| io_err(path, e))?;
            if k == 0 || line.last() != Some(&b'\n') {
                break;
            }
            if next >= rows.end {
                return Err(resume_err(format!(
                    "it holds more than the {} rows of this sweep",
                    rows.end - rows.start
                )));
            }
            let text = std::str::from_utf8(&line[..k - 1]).ok();
            let ok = text.is_some_and(|t| {
                let index = t.split(',').next().and_then(|s| s.parse::<u64>().ok());
                csv_cells(t) == columns && index == Some(next) && valid(t)
            });
            if !ok {
                damaged = Some(next);
                break;
            }
            end += k as u64;
            next += 1;
        }
        drop(rd);
        if let Some(i) = damaged {
            eprintln!(
                "{}: row {i} is damaged; it and the rows after it are computed again",
                path.display()
            );
        }
        file.set_len(end).map_err(|e| io_err(path, e))?;
        file.seek(SeekFrom::End(0)).map_err(|e| io_err(path, e))?;
        Ok(Journal {
            file,
            path: path.to_path_buf(),
            next,
            rows,
            identity,
        })
    }

    /// The rows still to compute.
    pub fn remaining(&self) -> Range<u64> {
        self.next..self.rows.end
    }

    /// Appends the next `count` rows (`text` = whole lines) and flushes them to the OS.
    pub fn append(&mut self, text: &str, count: u64) -> Result<(), SweepError> {
        self.file
            .write_all(text.as_bytes())
            .and_then(|_| self.file.flush())
            .map_err(|e| io_err(&self.path, e))?;
        self.next += count;
        Ok(())
    }

    /// Marks the sweep complete in its sidecar.
    pub fn finish(self) -> Result<(), SweepError> {
        self.file.sync_all().map_err(|e| io_err(&self.path, e))?;
        write_meta(&meta_path(&self.path), &self.identity, true)
    }
}

/// The number of cells of one CSV line (quotes respected).
fn csv_cells(line: &str) -> usize {
    let mut rd = csv::ReaderBuilder::new()
        .has_headers(false)
        .from_reader(line.as_bytes());
    rd.records()
        .next()
        .and_then(Result::ok)
        .map_or(0, |r| r.len())
}

fn write_meta(path: &Path, identity: &Value, complete: bool) -> Result<(), SweepError> {
    let v = serde_json::json!({ "identity": identity, "complete": complete });
    let tmp = {
        let mut s = path.as_os_str().to_owned();
        s.push(".tmp");
        PathBuf::from(s)
    };
    std::fs::write(&tmp, serde_json::to_string_pretty(&v).expect("JSON"))
        .and_then(|_| std::fs::rename(&tmp, path))
        .map_err(|e| io_err(path, e))
}

fn first_difference(a: &Value, b: &Value) -> String {
    match (a, b) {
        (Value::Object(x), Value::Object(y)) => {
            for (k, v) in y {
                if x.get(k) != Some(v) {
                    return format!(
                        "{k}: {} then, {} now",
                        x.get(k).map_or("absent".to_string(), |v| v.to_string()),
                        v
                    );
                }
            }
            "different keys".to_string()
        }
        _ => format!("{a} then, {b} now"),
    }
}

/// Computes the journal's remaining rows with `row(i)` (one CSV line, no newline) on
/// `threads` threads, writing them in index order a chunk at a time, and calls `progress`
/// with the number of rows done after each chunk. Rows are pure functions of their index,
/// so the file does not depend on `threads`.
pub fn fill<F>(
    journal: &mut Journal,
    threads: usize,
    chunk: u64,
    row: F,
    mut progress: impl FnMut(u64),
) -> Result<(), SweepError>
where
    F: Fn(u64) -> String + Sync,
{
    use rayon::prelude::*;
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(threads.max(1))
        .build()
        .map_err(|e| invalid("--threads", e.to_string()))?;
    let rest = journal.remaining();
    let mut at = rest.start;
    let mut text = String::new();
    while at < rest.end {
        let end = (at + chunk.max(1)).min(rest.end);
        let lines: Vec<String> = pool.install(|| (at..end).into_par_iter().map(&row).collect());
        text.clear();
        for l in &lines {
            text.push_str(l);
            text.push('\n');
        }
        journal.append(&text, end - at)?;
        progress(end - at);
        at = end;
    }
    Ok(())
}

/// Where a sweep's rows go: the CSV journal, and the Parquet file it becomes when complete
/// (`--out FILE.parquet`: the journal is then `FILE.parquet.rows.csv`).
#[derive(Debug, Clone)]
pub struct SweepOutput {
    /// The CSV the rows are appended to.
    pub journal: PathBuf,
    /// The Parquet file, if asked for.
    pub parquet: Option<PathBuf>,
}

impl SweepOutput {
    /// Checks, before any work, that `out` can be written: its directory exists, it is not
    /// finished work (unless `resume`), and Parquet output is built in.
    pub fn new(out: &Path, resume: bool) -> Result<SweepOutput, SweepError> {
        let field = format!("--out {}", out.display());
        let parquet = out.extension().is_some_and(|e| e == "parquet");
        if parquet && !cfg!(feature = "parquet") {
            return Err(invalid(
                &field,
                "Parquet output needs the `parquet` feature (cargo build --release -p \
                 dogfight-cli --features parquet); or write CSV",
            ));
        }
        let o = if parquet {
            let mut j = out.as_os_str().to_owned();
            j.push(".rows.csv");
            SweepOutput {
                journal: PathBuf::from(j),
                parquet: Some(out.to_path_buf()),
            }
        } else {
            SweepOutput {
                journal: out.to_path_buf(),
                parquet: None,
            }
        };
        for p in [Some(&o.journal), o.parquet.as_ref()].into_iter().flatten() {
            if p.is_dir() {
                return Err(invalid(&field, "is a directory; give a file name"));
            }
            if p.exists() && !p.is_file() {
                return Err(invalid(
                    &field,
                    "is not a regular file (a sweep writes its rows to a file it can resume)",
                ));
            }
        }
        if o.parquet.as_ref().is_some_and(|p| p.exists()) && !resume {
            return Err(invalid(&field, "exists already: remove it first"));
        }
        let journal = &o.journal;
        let field = format!("--out {}", journal.display());
        if let Some(dir) = journal.parent().filter(|d| !d.as_os_str().is_empty()) {
            if !dir.is_dir() {
                let why = format!("the directory {} does not exist", dir.display());
                return Err(invalid(&field, why));
            }
        }
        if journal.exists() && !resume {
            return Err(invalid(
                &field,
                "exists already: --resume continues it, or remove it first",
            ));
        }
        Ok(o)
    }

    /// True when a Parquet sweep is already complete (nothing to do on `--resume`).
    pub fn done(&self) -> bool {
        self.parquet
            .as_ref()
            .is_some_and(|p| p.exists() && !self.journal.exists())
    }

    /// Converts the finished journal to Parquet and removes it, if Parquet was asked for;
    /// returns the Parquet file.
    pub fn finish(&self) -> Result<Option<&Path>, SweepError> {
        #[cfg(feature = "parquet")]
        if let Some(p) = &self.parquet {
            csv_to_parquet(&self.journal, p)?;
            std::fs::remove_file(&self.journal).map_err(|e| io_err(&self.journal, e))?;
            return Ok(Some(p));
        }
        Ok(None)
    }
}
