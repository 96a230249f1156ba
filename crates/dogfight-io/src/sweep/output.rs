//! Where a sweep's rows go ([`SweepOutput`]): a CSV file, or a Parquet file with the CSV
//! journal it is converted from when the sweep is complete.

use std::ops::Range;
use std::path::{Path, PathBuf};

use serde_json::Value;

use super::journal::{meta_path, Files};
use super::{invalid, Disk, Journal, SweepError};

/// Where a sweep's rows go, and the sidecar that says what they are.
///
/// - `--out FILE.csv` (any name not ending in `.parquet`): the rows are appended to
///   `FILE.csv` itself, the journal; the sidecar is `FILE.csv.meta.json`.
/// - `--out FILE.parquet`: while the sweep runs, its rows are journaled to
///   `FILE.parquet.journal.csv` (the same CSV, resumable in the same way), with the sidecar
///   `FILE.parquet.meta.json`. When every row is in, the journal is converted to
///   `FILE.parquet` (streamed, a row group at a time) and removed; the sidecar stays, as it
///   does beside a CSV, marked complete.
#[derive(Debug, Clone)]
pub struct SweepOutput {
    /// The CSV the rows are appended to.
    pub journal: PathBuf,
    /// The sidecar: the sweep's identity, and whether it is complete.
    pub meta: PathBuf,
    /// The Parquet file, if asked for.
    pub parquet: Option<PathBuf>,
    /// The disk the files are written to (the real one, except in tests).
    pub disk: Disk,
}

/// `path` + `suffix`.
fn with_suffix(path: &Path, suffix: &str) -> PathBuf {
    let mut s = path.as_os_str().to_owned();
    s.push(suffix);
    PathBuf::from(s)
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
            SweepOutput {
                journal: with_suffix(out, ".journal.csv"),
                meta: meta_path(out),
                parquet: Some(out.to_path_buf()),
                disk: Disk::real(),
            }
        } else {
            SweepOutput {
                journal: out.to_path_buf(),
                meta: meta_path(out),
                parquet: None,
                disk: Disk::real(),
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

    /// This output written to `disk` instead (tests: a disk that fills up).
    pub fn on(self, disk: Disk) -> SweepOutput {
        SweepOutput { disk, ..self }
    }

    /// Opens the journal for the rows `rows` of the sweep `identity` with CSV `header`, on
    /// this output's disk: [`Journal::open_checked`] with this output's sidecar.
    pub fn open(
        &self,
        header: &str,
        identity: Value,
        rows: Range<u64>,
        resume: bool,
        valid: &dyn Fn(&str) -> bool,
    ) -> Result<Journal, SweepError> {
        let files = Files {
            rows: self.journal.clone(),
            meta: self.meta.clone(),
            disk: self.disk.clone(),
        };
        Journal::open_in(files, header, identity, rows, resume, valid)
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
            super::parquet::journal_to_parquet(
                &self.disk,
                &self.journal,
                p,
                super::parquet::ROW_GROUP_ROWS,
            )?;
            std::fs::remove_file(&self.journal).map_err(|e| super::io_err(&self.journal, e))?;
            return Ok(Some(p));
        }
        Ok(None)
    }
}
