//! Writing the files the report renderers made (`dogfight_io::report::File`): the figures,
//! pictures, CSV and JSON files and the pages of `reproduce` and `capture-region`.

use std::path::Path;

use anyhow::{Context, Result};
use dogfight_io::report::{write_files, File};

/// Writes `files` under `dir` (created as needed).
pub fn write(dir: &Path, files: &[File]) -> Result<()> {
    std::fs::create_dir_all(dir).with_context(|| format!("--out {}", dir.display()))?;
    write_files(dir, files)?;
    Ok(())
}
