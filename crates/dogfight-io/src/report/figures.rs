//! The figures of the thesis's Appendix C (Figs 3-30), drawn from the paths kept in
//! [`Chapter7::paths`] (no CSV file is read back).

use dogfight_core::study::chapter7::{Chapter7, RunPaths};

use super::ReportError;
use crate::plot::{default_caption, render_svg, PlotOptions, Space, Trajectory};
use crate::trajectory::{from_backward, from_engage};

/// One figure of Appendix C.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct FigureFile {
    /// The thesis's figure number (3..=30).
    pub number: usize,
    /// The run, 1..=4.
    pub run: usize,
    /// The file name without extension, under DIR/figures/.
    pub stem: String,
    /// The caption, e.g. "Figure 3. Standard Model, Real Space, Run 1. Capture takes 10.0 secs".
    pub caption: String,
    /// The SVG text.
    pub svg: String,
}

/// Which path a figure draws.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum Source {
    Standard,
    ZeroG,
    Vectogram,
    Pseudo,
}

/// Per run, in the thesis's order: (path, model label, thesis's title, space).
const LAYOUT: [(Source, &str, &str, Space); 7] = [
    (
        Source::Standard,
        "standard",
        "Standard Model, Real Space",
        Space::Real,
    ),
    (
        Source::ZeroG,
        "zero-g",
        "Zero Gravity, Fixed Velocity Model, Real Space",
        Space::Real,
    ),
    (
        Source::Vectogram,
        "vectogram",
        "Spherical Vectogram Model, Real Space",
        Space::Real,
    ),
    (
        Source::Standard,
        "standard",
        "Standard Model, Relative Space",
        Space::Relative,
    ),
    (
        Source::ZeroG,
        "zero-g",
        "Zero Gravity, Fixed Velocity Model, Relative Space",
        Space::Relative,
    ),
    (
        Source::Vectogram,
        "vectogram",
        "Spherical Vectogram Model, Relative Space",
        Space::Relative,
    ),
    (
        Source::Pseudo,
        "standard",
        "Pseudo Controls with Standard Dynamics, Real Space",
        Space::Real,
    ),
];

/// Figures per run.
pub const PER_RUN: usize = LAYOUT.len();
/// The number of the first figure.
pub const FIRST: usize = 3;

fn trajectory(p: &RunPaths, src: Source) -> Result<Trajectory, ReportError> {
    Ok(match src {
        Source::Standard => from_backward(&p.standard_model, &p.standard)?,
        Source::ZeroG => from_backward(&p.zero_g_model, &p.zero_g)?,
        Source::Vectogram => from_backward(&p.vectogram_model, &p.vectogram)?,
        Source::Pseudo => from_engage(&p.standard_model, p.pseudo())?,
    })
}

/// Figs 3-30: for each run the three models in real and in relative space, then the
/// pseudo-law flight.
pub fn appendix_c(ch7: &Chapter7) -> Result<Vec<FigureFile>, ReportError> {
    let capture_radius = ch7.settings.params.capture_radius;
    let mut figs = Vec::new();
    for (k, (run, paths)) in ch7.runs.iter().zip(&ch7.paths).enumerate() {
        for (offset, (src, model, title, space)) in LAYOUT.iter().enumerate() {
            let number = FIRST + PER_RUN * k + offset;
            let traj = trajectory(paths, *src)?;
            let caption = format!(
                "Figure {number}. {title}, Run {}. {}",
                run.run,
                default_caption(&traj, capture_radius)
            );
            let mut labels = vec![("model".to_string(), model.to_string())];
            labels.extend(
                run.terminal
                    .iter()
                    .enumerate()
                    .map(|(i, v)| (format!("S{}", i + 1), format!("{v}"))),
            );
            let opts = PlotOptions {
                space: *space,
                title: Some(caption.clone()),
                labels,
                capture_radius,
                ..Default::default()
            };
            let svg = render_svg(&traj, &opts);
            let slug = title
                .to_lowercase()
                .replace([',', '.'], "")
                .split_whitespace()
                .collect::<Vec<_>>()
                .join("-");
            figs.push(FigureFile {
                number,
                run: run.run,
                stem: format!("fig{number:02}_run{}_{slug}", run.run),
                caption,
                svg,
            });
        }
    }
    Ok(figs)
}
