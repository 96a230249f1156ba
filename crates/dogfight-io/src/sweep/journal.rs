//! The resumable CSV journal every sweep writes (see the module documentation of
//! [`crate::sweep`]), its sidecar, and the ordered parallel loop that fills it. Every byte
//! goes through a [`Disk`], so a full disk at any byte can be tested.

use std::fs::{File, OpenOptions};
use std::io::{self, BufRead, Read, Seek, SeekFrom};
use std::ops::Range;
use std::path::{Path, PathBuf};

use serde_json::Value;

use super::{invalid, io_err, Disk, SweepError};

/// The sidecar of the CSV output `out`: `out` + `.meta.json`.
pub fn meta_path(out: &Path) -> PathBuf {
    let mut s = out.as_os_str().to_owned();
    s.push(".meta.json");
    PathBuf::from(s)
}

/// Where a journal's rows and sidecar are written, and on which disk.
#[derive(Debug, Clone)]
pub(crate) struct Files {
    pub rows: PathBuf,
    pub meta: PathBuf,
    pub disk: Disk,
}

/// The output of a sweep, open for appending rows.
pub struct Journal {
    file: File,
    files: Files,
    rows: Range<u64>,
    next: u64,
    identity: Value,
}

impl Journal {
    /// Opens `path` for the rows `rows` of the sweep `identity`, with CSV `header` (whose
    /// first column is `index`) and sidecar [`meta_path`]`(path)`. Without `resume` the file
    /// must not exist (finished work is never overwritten); with it, an existing file of the
    /// same sweep is continued after every row it holds has been checked (see
    /// [`Journal::open_checked`]).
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
        let files = Files {
            rows: path.to_path_buf(),
            meta: meta_path(path),
            disk: Disk::real(),
        };
        Self::open_in(files, header, identity, rows, resume, valid)
    }

    /// [`Journal::open_checked`] on `files`.
    pub(crate) fn open_in(
        files: Files,
        header: &str,
        identity: Value,
        rows: Range<u64>,
        resume: bool,
        valid: &dyn Fn(&str) -> bool,
    ) -> Result<Journal, SweepError> {
        let path = &files.rows;
        if resume && path.exists() {
            return Self::reopen(files, header, identity, rows, valid);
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
        write_meta(&files, &identity, false)?;
        let mut file = OpenOptions::new()
            .write(true)
            .create_new(true)
            .open(path)
            .map_err(|e| io_err(path, e))?;
        files
            .disk
            .write_all(&mut file, format!("{header}\n").as_bytes())
            .map_err(|e| io_err(path, e))?;
        Ok(Journal {
            file,
            files,
            next: rows.start,
            rows,
            identity,
        })
    }

    fn reopen(
        files: Files,
        header: &str,
        identity: Value,
        rows: Range<u64>,
        valid: &dyn Fn(&str) -> bool,
    ) -> Result<Journal, SweepError> {
        let path = &files.rows;
        let resume_err = |reason: String| SweepError::Resume {
            path: path.display().to_string(),
            reason,
        };
        let meta = &files.meta;
        let stored = match crate::input::read_text(meta, crate::input::MAX_INPUT_BYTES) {
            Ok(text) => serde_json::from_str::<Value>(&text)
                .map_err(|e| resume_err(format!("{} is not valid JSON: {e}", meta.display())))?,
            // A full disk while the sidecar was first written leaves none (it is written to
            // a temporary file and renamed); the header is written after it, so an output
            // holding no row yet is started again (nothing is lost).
            Err(e) => {
                let len = std::fs::metadata(path).map_or(0, |m| m.len());
                if len <= header.len() as u64 + 1 {
                    std::fs::remove_file(path).map_err(|e| io_err(path, e))?;
                    return Self::open_in(files, header, identity, rows, false, valid);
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
                files
                    .disk
                    .write_all(&mut file, head.as_bytes())
                    .map_err(|e| io_err(path, e))?;
                return Ok(Journal {
                    file,
                    files,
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
            files,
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
        self.files
            .disk
            .write_all(&mut self.file, text.as_bytes())
            .map_err(|e| io_err(&self.files.rows, e))?;
        self.next += count;
        Ok(())
    }

    /// Marks the sweep complete in its sidecar.
    pub fn finish(self) -> Result<(), SweepError> {
        self.file
            .sync_all()
            .map_err(|e| io_err(&self.files.rows, e))?;
        write_meta(&self.files, &self.identity, true)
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

/// Writes the sidecar to a temporary file, syncs it and renames it over the old one: a full
/// disk leaves the old sidecar (or none) in place, never a partial one.
fn write_meta(files: &Files, identity: &Value, complete: bool) -> Result<(), SweepError> {
    let v = serde_json::json!({ "identity": identity, "complete": complete });
    let path = &files.meta;
    let tmp = super::tmp_path(path);
    let text = serde_json::to_string_pretty(&v).expect("JSON");
    files
        .disk
        .write_file(&tmp, text.as_bytes())
        .and_then(|_| std::fs::rename(&tmp, path))
        .map_err(|e| io_err(path, e))
}

/// The first setting that differs between the stored identity `a` and this run's `b`, named
/// by its path (`extra.duration`), with both values as JSON, an absent or null one as "not
/// given": no Rust `Some(..)`/`None`, no whole objects.
fn first_difference(a: &Value, b: &Value) -> String {
    fn shown(v: Option<&Value>) -> String {
        match v {
            None | Some(Value::Null) => "not given".to_string(),
            Some(v) => v.to_string(),
        }
    }
    fn walk(path: &str, a: Option<&Value>, b: Option<&Value>) -> Option<String> {
        fn given(v: Option<&Value>) -> Option<&Value> {
            v.filter(|v| !v.is_null())
        }
        if given(a) == given(b) {
            return None;
        }
        if let (Some(Value::Object(x)), Some(Value::Object(y))) = (a, b) {
            let keys = y.keys().chain(x.keys().filter(|k| !y.contains_key(*k)));
            for k in keys {
                let p = match path {
                    "" => k.clone(),
                    _ => format!("{path}.{k}"),
                };
                if let Some(d) = walk(&p, x.get(k), y.get(k)) {
                    return Some(d);
                }
            }
            // Differing only in keys without a value.
            return None;
        }
        let path = if path.is_empty() { "identity" } else { path };
        Some(format!("{path}: {} then, {} now", shown(a), shown(b)))
    }
    walk("", Some(a), Some(b)).unwrap_or_else(|| "settings not given then or now".to_string())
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

#[cfg(test)]
mod tests {
    use super::first_difference;
    use serde_json::json;

    #[test]
    fn the_difference_is_named_by_its_path_without_rust_debug_output() {
        let then = json!({"seed": 1, "clmax": null, "extra": {"grid": null, "duration": 4.0}});
        let d = |now| first_difference(&then, &now);
        let now = json!({"seed": 1, "clmax": null, "extra": {"grid": null, "duration": 5.0}});
        assert_eq!(d(now), "extra.duration: 4.0 then, 5.0 now");
        let now = json!({"seed": 1, "clmax": 1.2, "extra": {"grid": null, "duration": 4.0}});
        assert_eq!(d(now), "clmax: not given then, 1.2 now");
        let now = json!({"seed": 1, "extra": {"grid": null, "duration": 4.0}});
        assert_eq!(d(now), "settings not given then or now");
        assert_eq!(
            first_difference(&json!(null), &json!({"a": 1})),
            "identity: not given then, {\"a\":1} now"
        );
    }
}
