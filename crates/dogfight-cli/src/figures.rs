//! Writing the files the report renderers made (`dogfight_io::report::File`): the figures,
//! pictures, CSV and JSON files and the pages of `reproduce` and `capture-region`.

use std::path::Path;

use anyhow::{Context, Result};
use dogfight_io::report::{write_files, File};

/// Checks before any work that `dir` can hold the output: created as needed, a directory
/// (not a file), writable.
pub fn prepare(dir: &Path) -> Result<()> {
    let flag = || format!("--out {}", dir.display());
    if dir.exists() && !dir.is_dir() {
        return Err(crate::usage(format!(
            "{}: exists and is not a directory",
            flag()
        )));
    }
    std::fs::create_dir_all(dir).with_context(flag)?;
    let probe = tempfile::Builder::new()
        .prefix(".dogfight-probe")
        .tempfile_in(dir)
        .with_context(|| format!("{}: not writable", flag()))?;
    drop(probe);
    Ok(())
}

/// Writes `files` under `dir` (created as needed).
pub fn write(dir: &Path, files: &[File]) -> Result<()> {
    std::fs::create_dir_all(dir).with_context(|| format!("--out {}", dir.display()))?;
    write_files(dir, files)?;
    Ok(())
}
