//! `--acmi FILE` and its reference-point flags, shared by `backward`, `simulate` and
//! `reproduce`. The reference point is validated with the job (`dogfight_io::AcmiOverrides`);
//! [`write_acmi`] writes the recording.

use std::path::{Path, PathBuf};

use dogfight_io::acmi::{self, AcmiOptions, Track};
use dogfight_io::AcmiOverrides;

use crate::cmd::write_file;
use crate::error::{usage, Result};

/// East-west spacing of several engagements in one recording, ft (about 15 km).
pub const TRACK_SPACING_FT: f64 = 50_000.0;

#[derive(clap::Args, Debug, Clone, Default)]
pub struct AcmiArgs {
    /// Write a Tacview ACMI 2.2 recording (text) of the flight.
    #[arg(long, value_name = "FILE")]
    pub acmi: Option<PathBuf>,
    /// Latitude of the game's origin in the recording, degrees north (default 39.826,
    /// Wright-Patterson AFB).
    #[arg(long, value_name = "DEG", allow_hyphen_values = true)]
    pub acmi_latitude: Option<f64>,
    /// Longitude of the game's origin, degrees east (default -84.048).
    #[arg(long, value_name = "DEG", allow_hyphen_values = true)]
    pub acmi_longitude: Option<f64>,
    /// Altitude of the game's z = 0 above sea level, ft (default 20000).
    #[arg(long, value_name = "FT", allow_hyphen_values = true)]
    pub acmi_altitude: Option<f64>,
}

impl AcmiArgs {
    /// The flags as parsed.
    pub fn overrides(&self) -> AcmiOverrides {
        AcmiOverrides {
            file: self.acmi.is_some(),
            latitude_deg: self.acmi_latitude,
            longitude_deg: self.acmi_longitude,
            altitude_ft: self.acmi_altitude,
        }
    }

    /// The reference point, validated (for `reproduce`, which has no job yet).
    pub fn options(&self) -> anyhow::Result<AcmiOptions> {
        let o = self.overrides().resolve().map_err(usage)?;
        Ok(o.unwrap_or_default())
    }

    /// Writes `tracks` to the `--acmi` file, if one was asked for (for `reproduce`).
    pub fn write(&self, tracks: &[Track], title: &str) -> anyhow::Result<()> {
        match &self.acmi {
            Some(path) => Ok(write_acmi(path, &self.options()?, tracks, title)?),
            None => Ok(()),
        }
    }
}

/// Writes `tracks` as an ACMI recording to `path` with the reference point `opts`.
pub fn write_acmi(path: &Path, opts: &AcmiOptions, tracks: &[Track], title: &str) -> Result<()> {
    Ok(write_file("--acmi", path, |w| {
        acmi::write_acmi(w, tracks, title, TRACK_SPACING_FT, opts)
    })?)
}
