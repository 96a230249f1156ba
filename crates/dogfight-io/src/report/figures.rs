//! The figures of the thesis's Appendix C (Figs 3-30), drawn from the paths kept in
//! [`Chapter7::paths`] (no CSV file is read back).

use dogfight_core::study::chapter7::{Chapter7, RunPaths};

use super::ReportError;
use crate::plot::appendix::{self, AppendixFigure, Source};
use crate::plot::{default_caption, render_svg, PlotOptions, Trajectory};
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

/// The path a figure of the table [`appendix::appendix_c`] draws.
fn trajectory(p: &RunPaths, fig: &AppendixFigure) -> Result<Trajectory, ReportError> {
    Ok(match (fig.source, fig.model) {
        (Source::Backward, "standard") => from_backward(&p.standard_model, &p.standard)?,
        (Source::Backward, "zero-g") => from_backward(&p.zero_g_model, &p.zero_g)?,
        (Source::Backward, _) => from_backward(&p.vectogram_model, &p.vectogram)?,
        (Source::ForwardPseudo, _) => from_engage(&p.standard_model, p.pseudo())?,
    })
}

/// Figs 3-30: for each run the three models in real and in relative space, then the
/// pseudo-law flight.
pub fn appendix_c(ch7: &Chapter7) -> Result<Vec<FigureFile>, ReportError> {
    let capture_radius = ch7.settings.params.capture_radius;
    let mut figs = Vec::new();
    for fig in appendix::appendix_c() {
        let (run, paths) = (&ch7.runs[fig.run - 1], &ch7.paths[fig.run - 1]);
        let traj = trajectory(paths, &fig)?;
        let caption = fig.caption(&default_caption(&traj, capture_radius));
        let mut labels = vec![("model".to_string(), fig.model.to_string())];
        labels.extend(
            run.terminal
                .iter()
                .enumerate()
                .map(|(i, v)| (format!("S{}", i + 1), format!("{v}"))),
        );
        let opts = PlotOptions {
            space: fig.space,
            title: Some(caption.clone()),
            labels,
            capture_radius,
            ..Default::default()
        };
        figs.push(FigureFile {
            number: fig.number,
            run: fig.run,
            stem: fig.stem(),
            caption,
            svg: render_svg(&traj, &opts),
        });
    }
    Ok(figs)
}
