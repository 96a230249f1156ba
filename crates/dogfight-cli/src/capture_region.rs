//! `dogfight capture-region`: the game of kind of the vectogram model
//! (`dogfight_core::study::capture_region`, docs/GAME_OF_KIND.md) over a grid of reduced
//! starts (rho, v_r, v_t), with the barrier and jump surfaces in closed form, pictures, the
//! Ch. VII pseudo-law engagements of Runs 2 and 3 in these coordinates, and verification by
//! play; rendered by `dogfight_io::report::kind`.

use std::path::PathBuf;

use anyhow::Result;
use dogfight_core::kind::{Axis, KindParams};
use dogfight_core::model::Standard;
use dogfight_core::study::capture_region::{self, run_forces, RegionConfig};
use dogfight_core::study::chapter7;
use dogfight_core::GameParams;
use dogfight_io::report::kind;
use dogfight_io::report::File;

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

/// The default F_E of --ratio: the evader of Runs 1-3.
fn default_fe() -> f64 {
    run_forces(&GameParams::default(), 0)[1]
}

fn forces(a: &CaptureRegionArgs) -> Result<[f64; 2]> {
    let params = GameParams::default();
    let f = match (a.fp, a.fe, a.ratio, a.run) {
        (None, None, None, Some(n)) => {
            if !(1..=4).contains(&n) {
                return Err(usage(format!("--run: must be 1, 2, 3 or 4, got {n}")));
            }
            run_forces(&params, n - 1)
        }
        (Some(fp), Some(fe), None, None) => [fp, fe],
        (None, fe, Some(k), None) => {
            if !(k.is_finite() && k > 0.0) {
                return Err(usage(format!(
                    "--ratio: must be a positive number, got {k}"
                )));
            }
            let fe = fe.unwrap_or_else(default_fe);
            [k * fe, fe]
        }
        (None, None, None, None) => {
            return Err(usage(
                "give the forces: --fp F --fe F, --ratio K [--fe F], or --run N",
            ))
        }
        _ => {
            return Err(usage(
                "give exactly one of: --fp with --fe, --ratio (optionally with --fe), --run",
            ))
        }
    };
    Ok(f)
}

fn parse_grid(spec: &str) -> Result<[Axis; 3]> {
    let parts: Vec<&str> = spec.split(',').collect();
    if parts.len() != 3 {
        return Err(usage(format!(
            "--grid: '{spec}' is not RHO,VR,VT (each MIN:MAX:N or one value)"
        )));
    }
    let rho = Axis::parse("grid.rho", parts[0]).map_err(usage)?;
    let vr = Axis::parse("grid.vr", parts[1]).map_err(usage)?;
    let vt = Axis::parse("grid.vt", parts[2]).map_err(usage)?;
    if rho.min <= 0.0 {
        return Err(usage(format!(
            "grid.rho: must be positive, got {}",
            rho.min
        )));
    }
    if vt.min < 0.0 {
        return Err(usage(format!(
            "grid.vt: the transverse speed is |v - v_r r^| >= 0, got {}",
            vt.min
        )));
    }
    let cells = (rho.n as u64)
        .checked_mul(vr.n as u64)
        .and_then(|c| c.checked_mul(vt.n as u64));
    match cells {
        Some(c) if c <= MAX_CELLS => {}
        _ => {
            let shown = cells.map_or_else(
                || format!("{} x {} x {}", rho.n, vr.n, vt.n),
                |c| c.to_string(),
            );
            return Err(usage(format!(
                "--grid: {shown} starts is more than {MAX_CELLS}; split the rho range over \
                 several runs"
            )));
        }
    }
    Ok([rho, vr, vt])
}

/// The most starts of one `--grid` (each is held, with its roots, until the files are written).
const MAX_CELLS: u64 = 2_000_000;
/// `--dt` of the plays: its range, s.
const DT_RANGE: (f64, f64) = (1e-3, 1.0);
/// The most `--verify` starts per side and range.
const MAX_VERIFY: usize = 100;
/// The most starts verified by play in one run.
const MAX_CHECKS: u64 = 2000;
/// The most `--offsets`.
const MAX_OFFSETS: usize = 10;

/// The runs whose pseudo-law engagements are drawn in reduced coordinates (1-based).
const OVERLAY_RUNS: [usize; 2] = [2, 3];
/// Nodes of the `--level-set` grid (rho, v_r, v_t).
const LEVEL_SET_NODES: [usize; 3] = [41, 81, 41];

/// Runs `capture-region`.
pub fn run(a: CaptureRegionArgs) -> Result<()> {
    let f = forces(&a)?;
    let axes = parse_grid(&a.grid)?;
    let (lo, hi) = DT_RANGE;
    if !(a.dt.is_finite() && a.dt >= lo && a.dt <= hi) {
        return Err(usage(format!(
            "--dt: must be between {lo} and {hi} s (the plays' control update interval), got {}",
            dogfight_core::error::num(a.dt)
        )));
    }
    if a.verify > MAX_VERIFY {
        return Err(usage(format!(
            "--verify: at most {MAX_VERIFY} starts per side and range, got {}",
            a.verify
        )));
    }
    if a.offsets.len() > MAX_OFFSETS {
        return Err(usage(format!(
            "--offsets: at most {MAX_OFFSETS} offsets, got {}",
            a.offsets.len()
        )));
    }
    if a.offsets.iter().any(|o| !(o.is_finite() && *o > 0.0)) {
        return Err(usage("--offsets: every offset must be a positive number"));
    }
    // Starts verified by play: up to this many per range, side and offset.
    let checks = (axes[0].n as u64)
        .saturating_mul(a.verify as u64)
        .saturating_mul(a.offsets.len() as u64)
        .saturating_mul(2);
    if checks > MAX_CHECKS {
        return Err(usage(format!(
            "--verify: {} ranges x {} starts x {} offsets x 2 sides = {checks} verification \
             starts, more than {MAX_CHECKS}; use fewer (--verify 0 skips the plays)",
            axes[0].n,
            a.verify,
            a.offsets.len()
        )));
    }
    dogfight_io::files::prepare_dir("--out", &a.out).map_err(crate::error::CliError::from)?;
    let p = KindParams::from_forces(a.radius, f[0], f[1]).map_err(usage)?;
    let region = capture_region::region(&RegionConfig {
        forces: f,
        radius: a.radius,
        axes,
        per_rho: a.verify,
        offsets: a.offsets.clone(),
        dt: a.dt,
    })?;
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
        let [ra, va, ta] = &axes;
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
    let summary = kind::summary_json(
        &region,
        &a.grid,
        &overlay,
        level.as_ref().map(|(ag, _)| ag),
        &listed,
    );
    files.push(File::new(
        "summary.json",
        serde_json::to_string_pretty(&summary)?.into_bytes(),
    ));
    dogfight_io::report::write_files(&a.out, &files)?;
    println!(
        "F_P = {}, F_E = {}, D = {} ft/s^2, R = {} ft",
        f[0], f[1], p.d, a.radius
    );
    for (c, n) in region.counts.all() {
        if n > 0 {
            println!("  {:<9} {n}", c.name());
        }
    }
    println!(
        "verification: {}",
        kind::verify_text(&region.verification, p.d)
    );
    if let Some((ag, _)) = &level {
        println!("{}", kind::agreement_text(ag));
    }
    eprintln!(
        "wrote classification.csv, surfaces.csv, verify.csv, summary.json and {} pictures under {}",
        pictures.len(),
        a.out.display()
    );
    Ok(())
}
