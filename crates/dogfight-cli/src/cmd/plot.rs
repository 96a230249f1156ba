//! `dogfight plot`: one figure in the style of the thesis's Appendix C from a CSV of
//! `backward --csv` or `simulate --csv`, as SVG or PNG (see `dogfight_io::plot`).

use std::path::PathBuf;

use anyhow::Context;
use dogfight_io::plot::{self, PlotError};
use dogfight_io::scenario::{PlotJob, PlotOverrides};

use crate::error::{CliError, Result};

/// Arguments of `plot`.
#[derive(clap::Args)]
pub struct PlotArgs {
    /// The CSV of `dogfight backward --csv` or `dogfight simulate --csv`.
    file: PathBuf,
    /// real (both aircraft) or relative (the evader about the pursuer at the origin).
    #[arg(long, default_value = "real")]
    space: String,
    /// Output file, .svg or .png (default: beside FILE, named FILE_real.svg or
    /// FILE_relative.svg).
    #[arg(long)]
    out: Option<PathBuf>,
    /// Viewing azimuth, degrees, in the x-y plane from +x toward +y (default -60).
    #[arg(long, allow_hyphen_values = true)]
    azimuth: Option<f64>,
    /// Viewing elevation above the x-y plane, degrees, in [-90, 90] (default 25).
    #[arg(long, allow_hyphen_values = true)]
    elevation: Option<f64>,
    /// The caption (default: computed, e.g. "Capture takes 10.1 secs").
    #[arg(long, allow_hyphen_values = true)]
    title: Option<String>,
    /// A line of the label block, `KEY=VALUE` (e.g. S1=1200 or model=standard); repeat it.
    #[arg(long = "label", value_name = "KEY=VALUE", allow_hyphen_values = true)]
    labels: Vec<String>,
    /// equal (one scale for x, y and z) or fill (each axis its own scale).
    #[arg(long, default_value = "equal")]
    axes: String,
    /// Capture radius, ft: whether a simulate CSV ends in capture (default 5000).
    #[arg(long, allow_hyphen_values = true)]
    capture_radius: Option<f64>,
}

impl PlotArgs {
    /// The flags, validated.
    pub fn job(&self) -> Result<PlotJob> {
        let o = PlotOverrides {
            file: self.file.clone(),
            out: self.out.clone(),
            space: self.space.clone(),
            axes: self.axes.clone(),
            azimuth_deg: self.azimuth,
            elevation_deg: self.elevation,
            title: self.title.clone(),
            labels: self.labels.clone(),
            capture_radius: self.capture_radius,
        };
        o.resolve().map_err(CliError::usage)
    }
}

/// Runs `dogfight plot`.
pub fn run(job: &PlotJob) -> Result<()> {
    let traj = plot::read_trajectory_csv(&job.file).map_err(CliError::usage)?;
    let svg = plot::render_svg(&traj, &job.options);
    let out = &job.out;
    let bytes = match job.png {
        false => svg.into_bytes(),
        true => match plot::render_png(&svg) {
            Ok(b) => b,
            Err(e @ PlotError::PngUnsupported) => {
                return Err(CliError::usage(format!("--out: {e}")))
            }
            Err(e) => Err(e).with_context(|| format!("--out {}", out.display()))?,
        },
    };
    crate::cmd::write_file("--out", out, |w| std::io::Write::write_all(w, &bytes))?;
    println!("wrote {}", out.display());
    Ok(())
}
