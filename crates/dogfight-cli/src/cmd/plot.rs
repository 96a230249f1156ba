//! `dogfight plot`: one figure in the style of the thesis's Appendix C from a CSV of
//! `backward --csv` or `simulate --csv`, as SVG or PNG (see `dogfight_io::plot`).

use std::path::{Path, PathBuf};

use anyhow::Context;
use dogfight_io::plot::{self, Axes, PlotError, PlotOptions, Space};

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

#[derive(Clone, Copy, PartialEq)]
enum Format {
    Svg,
    Png,
}

/// Runs `dogfight plot`.
pub fn run(a: PlotArgs) -> Result<()> {
    let space: Space = a
        .space
        .parse()
        .map_err(|e| CliError::usage(format!("--{e}")))?;
    let axes: Axes = a
        .axes
        .parse()
        .map_err(|e| CliError::usage(format!("--{e}")))?;
    let d = PlotOptions::default();
    let mut labels = Vec::with_capacity(a.labels.len());
    for l in &a.labels {
        match l.split_once('=') {
            Some((k, v)) if !k.trim().is_empty() => {
                labels.push((k.trim().to_string(), v.trim().to_string()))
            }
            _ => {
                return Err(CliError::usage(format!(
                    "--label: '{l}' is not KEY=VALUE (e.g. --label S1=1200)"
                )))
            }
        }
    }
    let opts = PlotOptions {
        space,
        azimuth_deg: a.azimuth.unwrap_or(d.azimuth_deg),
        elevation_deg: a.elevation.unwrap_or(d.elevation_deg),
        title: a.title.clone(),
        labels,
        axes,
        capture_radius: a.capture_radius.unwrap_or(d.capture_radius),
        drop_interval: d.drop_interval,
    };
    opts.validate()
        .map_err(|e| CliError::usage(format!("--{e}")))?;
    let out = match &a.out {
        Some(p) => p.clone(),
        None => default_out(&a.file, space),
    };
    let format = match out.extension().and_then(|e| e.to_str()) {
        Some(e) if e.eq_ignore_ascii_case("svg") => Format::Svg,
        Some(e) if e.eq_ignore_ascii_case("png") => Format::Png,
        _ => {
            return Err(CliError::usage(format!(
                "--out: '{}' does not end in .svg or .png",
                out.display()
            )))
        }
    };
    let traj = plot::read_trajectory_csv(&a.file).map_err(CliError::usage)?;
    let svg = plot::render_svg(&traj, &opts);
    let bytes = match format {
        Format::Svg => svg.into_bytes(),
        Format::Png => match plot::render_png(&svg) {
            Ok(b) => b,
            Err(e @ PlotError::PngUnsupported) => {
                return Err(CliError::usage(format!("--out: {e}")))
            }
            Err(e) => Err(e).with_context(|| format!("--out {}", out.display()))?,
        },
    };
    std::fs::write(&out, bytes).with_context(|| format!("--out {}", out.display()))?;
    println!("wrote {}", out.display());
    Ok(())
}

/// FILE.csv -> FILE_real.svg (or FILE_relative.svg) in the same directory.
fn default_out(file: &Path, space: Space) -> PathBuf {
    let stem = file
        .file_stem()
        .map(|s| s.to_string_lossy().into_owned())
        .unwrap_or_else(|| "plot".into());
    file.with_file_name(format!("{stem}_{}.svg", space.name()))
}
