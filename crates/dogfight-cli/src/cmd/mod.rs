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

/// Creates `path` (named `flag` in errors) and writes it with `write`.
pub fn write_file<E>(
    flag: &str,
    path: &Path,
    write: impl FnOnce(&mut BufWriter<File>) -> std::result::Result<(), E>,
) -> Result<()>
where
    E: std::error::Error + Send + Sync + 'static,
{
    let file = File::create(path).with_context(|| format!("{flag} {}", path.display()))?;
    let mut w = BufWriter::new(file);
    write(&mut w).with_context(|| format!("writing {}", path.display()))?;
    w.flush()
        .with_context(|| format!("writing {}", path.display()))?;
    Ok(())
}
