//! `--acmi FILE` and its reference-point flags, shared by `backward`, `simulate` and
//! `reproduce`.

use std::fs::File;
use std::io::{BufWriter, Write};
use std::path::PathBuf;

use anyhow::{Context, Result};
use dogfight_io::acmi::{self, AcmiOptions, Track};

use crate::usage;

/// East-west spacing of several engagements in one recording, ft (about 15 km).
pub const TRACK_SPACING_FT: f64 = 50_000.0;

#[derive(clap::Args, Debug, Clone)]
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
    /// The reference point, validated (bad values are usage errors, raised before any work).
    pub fn options(&self) -> Result<AcmiOptions> {
        let d = AcmiOptions::default();
        let o = AcmiOptions {
            latitude_deg: self.acmi_latitude.unwrap_or(d.latitude_deg),
            longitude_deg: self.acmi_longitude.unwrap_or(d.longitude_deg),
            altitude_offset_ft: self.acmi_altitude.unwrap_or(d.altitude_offset_ft),
        };
        o.validate().map_err(usage)?;
        if self.acmi.is_none()
            && (self.acmi_latitude.is_some()
                || self.acmi_longitude.is_some()
                || self.acmi_altitude.is_some())
        {
            return Err(usage(
                "acmi: --acmi-latitude/--acmi-longitude/--acmi-altitude need --acmi FILE",
            ));
        }
        Ok(o)
    }

    /// Writes `tracks` to the `--acmi` file, if one was asked for.
    pub fn write(&self, tracks: &[Track], title: &str) -> Result<()> {
        let Some(path) = &self.acmi else {
            return Ok(());
        };
        let opts = self.options()?;
        let file = File::create(path).with_context(|| format!("--acmi {}", path.display()))?;
        let mut w = BufWriter::new(file);
        acmi::write_acmi(&mut w, tracks, title, TRACK_SPACING_FT, &opts)
            .and_then(|_| w.flush())
            .with_context(|| format!("writing {}", path.display()))?;
        Ok(())
    }
}
