//! The commands: each parses its flags into `dogfight_io::Overrides`, has io validate them
//! into a job once, runs it and writes the results.

pub mod backward;
pub mod plot;
pub mod runs;
pub mod simulate;
pub mod sweep;

use std::fs::File;
use std::io::{BufWriter, Write};
use std::path::{Path, PathBuf};

use anyhow::Context;
use dogfight_core::model::{Standard, Vectogram, ZeroG};
use dogfight_core::strategy::{self, Strategy, STRATEGIES};
use dogfight_core::Model;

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

/// A feedback law of model `M`.
pub type Law<M, const N: usize> = Box<dyn Strategy<M, N>>;

/// The link from a concrete model type to the registry's laws for it, so that code generic
/// over the model (under `with_model!`) can build laws by name.
pub trait Laws<const N: usize>: Model<N> + 'static {
    /// The law `name` for `field` (`pursuer` or `evader`).
    fn law(name: &str, field: &str) -> std::result::Result<Law<Self, N>, dogfight_core::Error>;
}

macro_rules! laws {
    ($($model:ty, $n:literal => $factory:path;)*) => {$(
        impl Laws<$n> for $model {
            fn law(name: &str, field: &str) -> std::result::Result<Law<Self, $n>, dogfight_core::Error> {
                $factory(name, field)
            }
        }
    )*};
}
laws! {
    Standard, 6 => strategy::standard_law;
    ZeroG, 5 => strategy::zero_g_law;
    Vectogram, 6 => strategy::vectogram_law;
}

/// `--help` of a law flag, from the registry: the names, and (long help) each with the
/// models it fits and what it does.
pub fn laws_help(lead: &str) -> String {
    let names: Vec<&str> = STRATEGIES.iter().map(|s| s.0).collect();
    format!("{lead}: {}.", names.join(", "))
}

/// The long `--help` of a law flag.
pub fn laws_long_help(lead: &str) -> String {
    let mut h = laws_help(lead);
    for (name, models, what) in STRATEGIES {
        let m: Vec<&str> = models.iter().map(|m| m.name()).collect();
        h.push_str(&format!("\n  {name} ({}): {what}", m.join(", ")));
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
