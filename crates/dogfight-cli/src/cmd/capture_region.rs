//! `dogfight capture-region`: the game of kind of the vectogram model
//! (`dogfight_core::study::capture_region`, docs/GAME_OF_KIND.md) over a grid of reduced
//! starts (rho, v_r, v_t), with the barrier and jump surfaces in closed form, pictures, the
//! Ch. VII pseudo-law engagements of Runs 2 and 3 in these coordinates, and verification by
//! play; validated by `dogfight_io::region`, rendered by `dogfight_io::report::kind`.

use std::path::PathBuf;

use anyhow::Result;
use dogfight_core::model::Standard;
use dogfight_core::study::capture_region;
use dogfight_core::study::chapter7;
use dogfight_core::GameParams;
use dogfight_io::region::RegionFlags;
use dogfight_io::report::kind;
use dogfight_io::report::File;

use crate::error::CliError;
use crate::usage;

/// Arguments of `capture-region`.
#[derive(clap::Args)]
pub struct CaptureRegionArgs {
    /// The pursuer's force F_P, ft/s^2 (with --fe).
    #[arg(long, allow_hyphen_values = true)]
    fp: Option<f64>,
    /// The evader's force F_E, ft/s^2 (default with --ratio: 181.5, the evader of Runs 1-3).
    #[arg(long, allow_hyphen_values = true)]
    fe: Option<f64>,
    /// F_P / F_E (F_E from --fe or its default).
    #[arg(long, allow_hyphen_values = true)]
    ratio: Option<f64>,
    /// The forces of thesis Run N (1-4): F = k_D V(t_f)^2 C_Lmax for each aircraft.
    #[arg(long, allow_hyphen_values = true)]
    run: Option<usize>,
    /// Capture radius R, ft.
    #[arg(long, allow_hyphen_values = true, default_value_t = 5000.0)]
    radius: f64,
    /// RHO,VR,VT: each axis MIN:MAX:N (or one value); one picture per rho.
    #[arg(
        long,
        allow_hyphen_values = true,
        default_value = "6000:30000:5,-3000:1000:201,0:3000:151"
    )]
    grid: String,
    /// Starts verified by play on each side of the surface, per range (0: none).
    #[arg(long, default_value_t = 3, allow_hyphen_values = true)]
    verify: usize,
    /// v_t displacements from the surface for the play verification, ft/s.
    #[arg(
        long,
        value_delimiter = ',',
        default_value = "10,1,0.1",
        allow_hyphen_values = true
    )]
    offsets: Vec<f64>,
    /// Control update interval of the plays, s.
    #[arg(long, allow_hyphen_values = true, default_value_t = 0.01)]
    dt: f64,
    /// Also solve the game of kind by an independent level-set (time-to-reach) iteration on a
    /// grid over the same ranges (41 x 81 x 41 nodes, dt 0.1 s, 20 s horizon, 8 control
    /// directions; about half a minute) and report its agreement with the algebra.
    #[arg(long)]
    level_set: bool,
    /// Skip the PNG copies of the pictures.
    #[arg(long)]
    no_png: bool,
    /// Output directory.
    #[arg(long)]
    out: PathBuf,
}

/// The runs whose pseudo-law engagements are drawn in reduced coordinates (1-based).
const OVERLAY_RUNS: [usize; 2] = [2, 3];
/// Nodes of the `--level-set` grid (rho, v_r, v_t).
const LEVEL_SET_NODES: [usize; 3] = [41, 81, 41];

/// Runs `capture-region`.
pub fn run(a: CaptureRegionArgs) -> Result<()> {
    let cfg = RegionFlags {
        fp: a.fp,
        fe: a.fe,
        ratio: a.ratio,
        run: a.run,
        radius: a.radius,
        grid: a.grid.clone(),
        verify: a.verify,
        offsets: a.offsets.clone(),
        dt: a.dt,
    }
    .resolve()
    .map_err(usage)?;
    dogfight_io::files::prepare_dir("--out", &a.out).map_err(CliError::from)?;
    let region = capture_region::region(&cfg)?;
    // The Ch. VII engagements, with the thesis's parameters whatever the forces above.
    let params = GameParams::default();
    let flights = OVERLAY_RUNS
        .iter()
        .map(|&k| Ok((k, chapter7::pseudo_flight(&params, k - 1)?)))
        .collect::<Result<Vec<_>>>()?;
    let refs: Vec<_> = flights.iter().map(|(k, s)| (*k, s)).collect();
    let overlay = capture_region::overlay(&Standard::new(&params), params.capture_radius, &refs);
    let png = !a.no_png;
    let mut files: Vec<File> = Vec::new();
    let mut pictures = kind::region_files("", &region, png, &mut files)?;
    pictures.extend(kind::overlay_files("", &overlay, png, &mut files)?);
    let level = a.level_set.then(|| {
        let [ra, va, ta] = &cfg.axes;
        capture_region::level_set(
            &region,
            ra.max.max(2.0 * a.radius),
            (va.min, va.max.max(va.min + 1.0)),
            (ta.min, ta.max.max(ta.min + 1.0)),
            LEVEL_SET_NODES,
        )
    });
    if let Some((_, ls)) = &level {
        files.push(File::new(
            "level_set.csv",
            kind::level_set_csv(ls).into_bytes(),
        ));
    }
    let mut listed = pictures.clone();
    listed.extend(["classification.csv", "surfaces.csv", "verify.csv"].map(String::from));
    let agreement = level.as_ref().map(|(ag, _)| ag);
    let summary = kind::summary_json(&region, &a.grid, &overlay, agreement, &listed);
    files.push(File::new(
        "summary.json",
        serde_json::to_string_pretty(&summary)?.into_bytes(),
    ));
    dogfight_io::report::write_files(&a.out, &files)?;
    print!("{}", kind::console_summary(&region, agreement));
    eprintln!(
        "wrote classification.csv, surfaces.csv, verify.csv, summary.json and {} pictures under {}",
        pictures.len(),
        a.out.display()
    );
    Ok(())
}
