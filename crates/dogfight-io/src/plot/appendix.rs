//! The figures of the thesis's Appendix C (Figs 3-30): for each of Runs 1-4, seven figures in
//! the thesis's order (three models in real space, the same three in relative space, and the
//! pseudo-optimal law with standard dynamics), their titles and captions, and where
//! `dogfight reproduce` keeps the CSV each is drawn from. One table, so that the figures and
//! the tests that measure their captions use the same strings.

use super::Space;

/// Which computation a figure draws.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Source {
    /// The run's backward (minimax) path with the figure's model: `backward/run{k}_{model}.csv`.
    Backward,
    /// The forward engagement, pseudo-optimal law against itself: `forward/run{k}_pseudo.csv`.
    ForwardPseudo,
}

/// One figure of Appendix C.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct AppendixFigure {
    /// The thesis's figure number, 3..=30.
    pub number: usize,
    /// The run, 1..=4.
    pub run: usize,
    /// The model's name as the CLI spells it (`standard`, `zero-g`, `vectogram`).
    pub model: &'static str,
    /// The thesis's title, e.g. "Standard Model, Real Space".
    pub title: &'static str,
    /// Real or relative space.
    pub space: Space,
    /// What is drawn.
    pub source: Source,
}

/// Per run, in the thesis's order: (model, title, space, source).
const PER_RUN: [(&str, &str, Space, Source); 7] = [
    (
        "standard",
        "Standard Model, Real Space",
        Space::Real,
        Source::Backward,
    ),
    (
        "zero-g",
        "Zero Gravity, Fixed Velocity Model, Real Space",
        Space::Real,
        Source::Backward,
    ),
    (
        "vectogram",
        "Spherical Vectogram Model, Real Space",
        Space::Real,
        Source::Backward,
    ),
    (
        "standard",
        "Standard Model, Relative Space",
        Space::Relative,
        Source::Backward,
    ),
    (
        "zero-g",
        "Zero Gravity, Fixed Velocity Model, Relative Space",
        Space::Relative,
        Source::Backward,
    ),
    (
        "vectogram",
        "Spherical Vectogram Model, Relative Space",
        Space::Relative,
        Source::Backward,
    ),
    (
        "standard",
        "Pseudo Controls with Standard Dynamics, Real Space",
        Space::Real,
        Source::ForwardPseudo,
    ),
];

/// Figs 3-30 in order.
pub fn appendix_c() -> Vec<AppendixFigure> {
    (0..4)
        .flat_map(|run| {
            PER_RUN
                .iter()
                .enumerate()
                .map(move |(k, &(model, title, space, source))| AppendixFigure {
                    number: 3 + 7 * run + k,
                    run: run + 1,
                    model,
                    title,
                    space,
                    source,
                })
        })
        .collect()
}

impl AppendixFigure {
    /// The CSV under `reproduce`'s output directory that the figure is drawn from.
    pub fn csv(&self) -> String {
        match self.source {
            Source::Backward => format!("backward/run{}_{}.csv", self.run, self.model),
            Source::ForwardPseudo => format!("forward/run{}_pseudo.csv", self.run),
        }
    }

    /// The caption: "Figure N. {title}, Run k. {ending}", where `ending` says how the
    /// engagement ends ([`super::default_caption`], e.g. "Capture takes 10.0 secs").
    pub fn caption(&self, ending: &str) -> String {
        format!(
            "Figure {}. {}, Run {}. {ending}",
            self.number, self.title, self.run
        )
    }

    /// The file name without extension, e.g. `fig03_run1_standard-model-real-space`.
    pub fn stem(&self) -> String {
        let slug = self
            .title
            .to_lowercase()
            .replace([',', '.'], "")
            .split_whitespace()
            .collect::<Vec<_>>()
            .join("-");
        format!("fig{:02}_run{}_{slug}", self.number, self.run)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn twenty_eight_figures_in_the_thesis_order() {
        let figs = appendix_c();
        assert_eq!(figs.len(), 28);
        assert_eq!(figs[0].number, 3);
        assert_eq!(figs[27].number, 30);
        assert!(figs.windows(2).all(|w| w[1].number == w[0].number + 1));
        let f = figs[11]; // Fig 14: Run 2's zero-g relative-space figure
        assert_eq!((f.number, f.run, f.model), (14, 2, "zero-g"));
        assert_eq!(f.space, Space::Relative);
        assert_eq!(f.csv(), "backward/run2_zero-g.csv");
        assert_eq!(
            f.stem(),
            "fig14_run2_zero-gravity-fixed-velocity-model-relative-space"
        );
        assert_eq!(
            f.caption("Capture takes 10.0 secs"),
            "Figure 14. Zero Gravity, Fixed Velocity Model, Relative Space, Run 2. Capture \
             takes 10.0 secs"
        );
        assert_eq!(figs[27].csv(), "forward/run4_pseudo.csv");
    }
}
