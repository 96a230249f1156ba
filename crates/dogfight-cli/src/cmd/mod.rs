//! The commands: each parses its flags into `dogfight_io::Overrides`, has io validate them
//! into a job once, runs it and writes the results.

pub mod backward;
pub mod capture_region;
pub mod envelope;
pub mod plot;
pub mod runs;
pub mod simulate;
pub mod solve;
pub mod sweep;

use std::path::{Path, PathBuf};

use dogfight_core::registry::STRATEGIES;
pub use dogfight_core::registry::{Law, Laws};
pub use dogfight_io::files::write_file;

use crate::acmi_out::AcmiArgs;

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
