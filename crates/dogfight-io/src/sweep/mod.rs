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
//!
//! **A full disk** at any byte is recovered from the same way (every byte goes through a
//! [`Disk`], so tests fill it after each byte in turn): the sidecar is written to a temporary
//! file and renamed, so it is either the old one or the new one; the journal holds a prefix
//! of the rows and perhaps a partial line; a Parquet file is written to a temporary file
//! and renamed. `--resume` on a disk with room again finishes the same bytes.
//!
//! **Parquet** (`--out FILE.parquet`, feature `parquet`): the rows are journaled to
//! `FILE.parquet.journal.csv` as above (see [`SweepOutput`] for the file names), and the
//! complete journal is converted a row group at a time, in bounded memory.

use std::io;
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

mod disk;
mod engage;
mod journal;
mod output;
#[cfg(feature = "parquet")]
mod parquet;
mod rows;

pub use rows::valid_line;

pub use disk::{Disk, DiskWriter};
pub use journal::{fill, meta_path, Journal};
pub use output::SweepOutput;

pub use engage::{
    law_pairs, pair_stats, read_starts, summary_table, EngageStarts, FileStart, PairStats,
};
#[cfg(feature = "parquet")]
pub use parquet::{csv_to_parquet, journal_to_parquet, ROW_GROUP_ROWS};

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

/// The most rows of one sweep design (`--grid`, `--random`): 2^40, so that row counts times
/// strategy pairs, and every index, fit in a u64.
pub const MAX_ROWS: u64 = 1 << 40;

/// The most worker threads of one sweep (`--threads`).
pub const MAX_THREADS: usize = 256;

pub(crate) fn invalid(field: &str, reason: impl Into<String>) -> SweepError {
    SweepError::Invalid {
        field: field.to_string(),
        reason: reason.into(),
    }
}

/// `path` + `.tmp`: where a file is written before it is renamed into place.
pub(crate) fn tmp_path(path: &Path) -> PathBuf {
    let mut s = path.as_os_str().to_owned();
    s.push(".tmp");
    PathBuf::from(s)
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
        Some(t) if t <= MAX_ROWS => Ok(counts),
        _ => Err(invalid(
            "--grid",
            format!("more than 2^40 = {MAX_ROWS} points"),
        )),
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
        (None, Some(n)) if n > MAX_ROWS => Err(invalid(
            "--random",
            format!("at most 2^40 = {MAX_ROWS} rows, got {n}"),
        )),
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
