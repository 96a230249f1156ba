//! The commands: each parses its flags into `dogfight_io::Overrides`, has io validate them
//! into a job once, runs it and writes the results.

pub mod backward;
pub mod envelope;
pub mod plot;
pub mod runs;
pub mod simulate;
pub mod sweep;

use std::fs::File;
use std::io::{BufWriter, Write};
use std::path::{Path, PathBuf};

use anyhow::Context;
use dogfight_core::registry::STRATEGIES;
pub use dogfight_core::registry::{Law, Laws};

use crate::acmi_out::AcmiArgs;
use crate::error::Result;

/// Where the results of `backward` and `simulate` go.
#[derive(clap::Args, Default)]
pub struct OutputArgs {
    /// Write the path (backward) or one row per control update (simulate) as CSV.
    #[arg(long)]
    pub csv: Option<PathBuf>,
    #[command(flatten)]
    pub acmi: AcmiArgs,
    /// Print one JSON object to stdout (else a summary line).
    #[arg(long)]
    pub json: bool,
}

impl OutputArgs {
    /// The files asked for, with their flags.
    pub fn files(&self) -> Vec<(&'static str, &Path)> {
        let mut v: Vec<(&str, &Path)> = Vec::new();
        if let Some(p) = &self.csv {
            v.push(("--csv", p));
        }
        if let Some(p) = &self.acmi.acmi {
            v.push(("--acmi", p));
        }
        v
    }
}

/// `--help` of a law flag, from the registry: the names, and (long help) each with the
/// models it fits and what it does.
pub fn laws_help(lead: &str) -> String {
    let names: Vec<&str> = STRATEGIES.iter().map(|e| e.name).collect();
    format!("{lead}: {}.", names.join(", "))
}

/// The long `--help` of a law flag.
pub fn laws_long_help(lead: &str) -> String {
    let mut h = laws_help(lead);
    for e in &STRATEGIES {
        let m: Vec<&str> = e.models.iter().map(|m| m.name()).collect();
        h.push_str(&format!(
            "\n  {} ({}): {}",
            e.name,
            m.join(", "),
            e.description
        ));
    }
    h
}

/// Writes `path` (named `flag` in errors) with `write`: to a temporary file in the same
/// directory, renamed over `path` once complete, so that a failure (a full disk) never leaves
/// half a file in place of a good one. A device or pipe (e.g. /dev/null) is written in place.
pub fn write_file<E>(
    flag: &str,
    path: &Path,
    write: impl FnOnce(&mut BufWriter<File>) -> std::result::Result<(), E>,
) -> Result<()>
where
    E: std::error::Error + Send + Sync + 'static,
{
    let writing = || format!("writing {}", path.display());
    let existing = std::fs::metadata(path).ok();
    if existing.as_ref().is_some_and(|m| !m.is_file()) {
        let file = std::fs::OpenOptions::new()
            .write(true)
            .open(path)
            .with_context(|| format!("{flag} {}", path.display()))?;
        let mut w = BufWriter::new(file);
        write(&mut w).with_context(writing)?;
        w.flush().with_context(writing)?;
        return Ok(());
    }
    let dir = match path.parent() {
        Some(d) if !d.as_os_str().is_empty() => d,
        _ => Path::new("."),
    };
    let name = path.file_name().map(|n| n.to_string_lossy().into_owned());
    let tmp = tempfile::Builder::new()
        .prefix(&format!(".{}.", name.unwrap_or_default()))
        .suffix(".tmp")
        .tempfile_in(dir)
        .with_context(|| format!("{flag} {}", path.display()))?;
    let mut w = BufWriter::new(tmp.as_file().try_clone().with_context(writing)?);
    write(&mut w).with_context(writing)?;
    w.flush().with_context(writing)?;
    drop(w);
    tmp.as_file().sync_all().with_context(writing)?;
    #[cfg(unix)]
    {
        use std::os::unix::fs::PermissionsExt;
        let perms = existing.map_or_else(
            || std::fs::Permissions::from_mode(0o644),
            |m| m.permissions(),
        );
        tmp.as_file().set_permissions(perms).with_context(writing)?;
    }
    tmp.persist(path)
        .map_err(|e| e.error)
        .with_context(writing)?;
    Ok(())
}
