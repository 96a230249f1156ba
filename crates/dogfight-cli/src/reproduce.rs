//! `dogfight reproduce`: Chapter VII of the thesis reproduced. The studies are computed by
//! `dogfight_core::study` (each case once), rendered by `dogfight_io::report`, and written
//! under DIR: report.md, index.html, results.json, optimal.json, the CSV files, the figures
//! of Appendix C, the game-of-kind pictures and the engagement envelope (`envelope/`).

use std::path::PathBuf;
use std::time::Instant;

use anyhow::Result;
use dogfight_core::model::Standard;
use dogfight_core::solve::shoot::{ShootOptions, Shooter};
use dogfight_core::study::{capture_region, chapter7, optimal_play, random_starts};
use dogfight_core::GameParams;
use dogfight_io::acmi::Track;
use dogfight_io::report::{self, Provenance, Reproduction};

/// Arguments of `reproduce`.
#[derive(clap::Args)]
pub struct ReproduceArgs {
    /// Output directory (results.json, report.md, CSV files).
    #[arg(long, default_value = "out")]
    out: PathBuf,
    /// Also write the four Ch. VII engagements (pseudo vs pseudo, Runs 1-4, side by side
    /// 50,000 ft apart) as one Tacview recording.
    #[command(flatten)]
    acmi: crate::acmi_out::AcmiArgs,
}

/// The runs whose pseudo-law engagements the game of kind reads (1-based).
const OVERLAY_RUNS: [usize; 2] = [2, 3];

/// Runs the reproduction.
pub fn run(a: ReproduceArgs) -> Result<()> {
    a.acmi.options()?;
    // The outputs, checked before the work (a directory, writable; the recording a file).
    if let Some(p) = &a.acmi.acmi {
        dogfight_io::files::writable("--acmi", p).map_err(crate::error::CliError::from)?;
    }
    dogfight_io::files::prepare_dir("--out", &a.out).map_err(crate::error::CliError::from)?;
    let clock = Instant::now();
    let params = GameParams::default();
    let r = params.capture_radius;
    let ch7 = chapter7::run(&params)?;
    let flights: Vec<_> = OVERLAY_RUNS
        .iter()
        .map(|&k| (k, ch7.paths[k - 1].pseudo()))
        .collect();
    let kind = capture_region::run(&params, &flights)?;
    let t0 = Instant::now();
    let shooter = Shooter::new(Standard::new(&params), r, ShootOptions::default())?;
    let optimal = optimal_play::run(&shooter, r, &ch7.starts());
    let random = random_starts::run(&shooter, r, &random_starts::Config::default());
    let optimal_seconds = t0.elapsed().as_secs_f64();
    let t1 = Instant::now();
    let envelope = report::envelope::EnvelopeStudy::run(&ch7)?;
    let envelope_seconds = t1.elapsed().as_secs_f64();
    let rep = Reproduction {
        chapter7: &ch7,
        capture_region: &kind,
        optimal: &optimal,
        random: &random,
        envelope: Some(&envelope),
        version: env!("CARGO_PKG_VERSION"),
    };
    let prov = Provenance {
        optimal_seconds,
        total_seconds: clock.elapsed().as_secs_f64(),
        envelope_seconds,
    };
    let files = report::files(&rep, &prov, true)?;
    dogfight_io::report::write_files(&a.out, &files)?;
    let tracks: Vec<Track> = ch7
        .runs
        .iter()
        .zip(&ch7.paths)
        .map(|(run, p)| {
            Track::from_engage(
                &p.standard_model,
                &format!("Run {}", run.run),
                ["pseudo", "pseudo"],
                p.pseudo(),
            )
        })
        .collect();
    a.acmi.write(
        &tracks,
        "dogfight: Ch. VII Runs 1-4, pseudo-optimal vs pseudo-optimal",
    )?;
    print!("{}", report::terminal_summary(&rep));
    eprintln!(
        "wrote {} files (index.html, report.md, results.json, optimal.json, figures, CSV) \
         under {} in {:.1} s",
        files.len(),
        a.out.display(),
        clock.elapsed().as_secs_f64()
    );
    Ok(())
}
