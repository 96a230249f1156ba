//! Sharded, resumable envelopes. The Value field
//! ([`EnvelopeProblem::value_field`](dogfight_core::study::envelope::EnvelopeProblem::value_field))
//! is global and deterministic, and every run (every shard) computes it whole; the plays
//! of each cell ([`CellPlays`]) depend only on the field and the cell, and are what shards
//! split and what the journal records, through the journal of `sweep`
//! ([`crate::sweep::Journal`]: rows in index order, each chunk flushed, a sidecar
//! identity, `--resume` after `kill -9` keeping every whole row).
//!
//! A row is `index,"<CellPlays as JSON>"` (serde_json with `float_roundtrip`: every number
//! reads back to the same bits). When every shard's journal in the output directory is
//! complete, the last run to finish assembles the envelope from the field and all rows
//! ([`dogfight_core::study::envelope::assemble`]): the same bytes whatever `--threads`
//! and however sharded.

use std::path::{Path, PathBuf};

use dogfight_core::study::envelope::{CellPlays, EnvelopeProblem, ValueField};
use serde_json::{json, Value};

use super::EnvelopeJob;
use crate::sweep::{meta_path, Journal, Shard, SweepError};

/// The journal's CSV header.
pub const HEADER: &str = "index,plays";

/// The journal of `shard` in `out`: `plays.csv` unsharded, else `plays.shard-I-of-N.csv`.
pub fn journal_path(out: &Path, shard: Shard) -> PathBuf {
    if shard.count == 1 {
        out.join("plays.csv")
    } else {
        out.join(format!(
            "plays.shard-{}-of-{}.csv",
            shard.index, shard.count
        ))
    }
}

/// What identifies an envelope's journal on `--resume`: the problem (every option, by its
/// exact Debug text) and the shard.
pub fn identity(job: &EnvelopeJob, shard: Shard) -> Value {
    let p = &job.problem;
    json!({
        "command": "envelope",
        "format": 1,
        "grid": { "x": p.x(), "y": p.y() },
        "pursuer": p.pursuer(),
        "evader": p.evader(),
        "game": p.params(),
        "max_time": p.max_time(),
        "options": format!("{:?}", p.options()),
        "shard": [shard.index, shard.count],
    })
}

/// One journal line (no newline).
pub fn line(index: u64, plays: &CellPlays) -> String {
    let text = serde_json::to_string(plays).expect("CellPlays serialises");
    format!("{index},\"{}\"", text.replace('"', "\"\""))
}

/// A journal line read back: its index and plays.
pub fn parse_line(text: &str) -> Option<(u64, CellPlays)> {
    let (index, rest) = text.split_once(',')?;
    let index = index.parse().ok()?;
    let inner = rest
        .strip_prefix('"')?
        .strip_suffix('"')?
        .replace("\"\"", "\"");
    Some((index, serde_json::from_str(&inner).ok()?))
}

/// Opens the journal of `shard` (`resume`: continues an existing one of the same envelope,
/// dropping a partial last row).
pub fn open(
    job: &EnvelopeJob,
    out: &Path,
    shard: Shard,
    resume: bool,
) -> Result<Journal, SweepError> {
    let rows = shard.rows(job.problem.cells() as u64);
    let valid = |t: &str| parse_line(t).is_some_and(|(i, p)| line(i, &p) == t);
    Journal::open_checked(
        &journal_path(out, shard),
        HEADER,
        identity(job, shard),
        rows,
        resume,
        &valid,
    )
}

/// The journal line of cell `index`.
pub fn compute(p: &EnvelopeProblem, field: &ValueField, index: u64) -> String {
    line(index, &p.cell_plays(field, index as usize))
}

/// Every cell's plays from the `count` shards' journals in `out`, if all are complete
/// (their sidecars say so, for this envelope); `None` while some shard is missing or
/// unfinished.
pub fn read_all(
    job: &EnvelopeJob,
    out: &Path,
    count: u64,
) -> Result<Option<Vec<CellPlays>>, SweepError> {
    let n = job.problem.cells() as u64;
    let mut all = Vec::with_capacity(n as usize);
    for index in 0..count {
        let shard = Shard { index, count };
        let path = journal_path(out, shard);
        let meta = meta_path(&path);
        let Ok(text) = std::fs::read_to_string(&meta) else {
            return Ok(None);
        };
        let m: Value = serde_json::from_str(&text).unwrap_or(Value::Null);
        if m.get("identity") != Some(&identity(job, shard))
            || m.get("complete") != Some(&Value::Bool(true))
        {
            return Ok(None);
        }
        let body = std::fs::read_to_string(&path).map_err(|e| SweepError::Io {
            path: path.display().to_string(),
            source: e,
        })?;
        let rows = shard.rows(n);
        let mut next = rows.start;
        for l in body.lines().skip(1) {
            let bad = || SweepError::Resume {
                path: path.display().to_string(),
                reason: format!("row {next} is damaged; run this shard again with --resume"),
            };
            let (i, p) = parse_line(l).ok_or_else(bad)?;
            if i != next {
                return Err(bad());
            }
            all.push(p);
            next += 1;
        }
        if next != rows.end {
            return Ok(None);
        }
    }
    Ok(Some(all))
}
