//! The reproduction report rendered from the study values of `dogfight_core::study`: pure
//! functions from values to text ([`markdown`], [`html`], [`json`], the per-study modules)
//! and to the files `dogfight reproduce` writes ([`files`]). No number in the prose is
//! typed in: each is a field of a study value. Measured timings go to a marked provenance
//! block, so that everything else is the same from run to run.

pub mod chapter7;
pub mod envelope;
pub mod figures;
pub mod html;
pub mod json;
pub mod kind;
pub mod markdown;
pub mod optimal;

use std::path::Path;

use dogfight_core::study::capture_region::CaptureRegion;
use dogfight_core::study::chapter7::Chapter7;
use dogfight_core::study::optimal_play::OptimalPlay;
use dogfight_core::study::random_starts::RandomStarts;

use crate::output;
use crate::plot::PlotError;
use markdown::{Document, Picture, Section};

/// Why the report could not be made or written.
#[derive(Debug, thiserror::Error)]
pub enum ReportError {
    /// A figure.
    #[error(transparent)]
    Plot(#[from] PlotError),
    /// A CSV file.
    #[error("CSV: {0}")]
    Csv(#[from] csv::Error),
    /// A JSON file.
    #[error("JSON: {0}")]
    Json(#[from] serde_json::Error),
    /// Writing a file.
    #[error("{path}: {source}")]
    Io {
        /// The file.
        path: String,
        /// The reason.
        source: std::io::Error,
    },
}

/// A file to write: its path relative to the output directory and its bytes.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct File {
    /// Relative path (`/`-separated).
    pub path: String,
    /// Content.
    pub bytes: Vec<u8>,
}

impl File {
    /// A file.
    pub fn new(path: impl Into<String>, bytes: Vec<u8>) -> Self {
        File {
            path: path.into(),
            bytes,
        }
    }
}

/// Writes `files` under `dir`, creating directories as needed.
pub fn write_files(dir: &Path, files: &[File]) -> Result<(), ReportError> {
    for f in files {
        let path = dir.join(&f.path);
        let io = |source| ReportError::Io {
            path: path.display().to_string(),
            source,
        };
        if let Some(parent) = path.parent() {
            std::fs::create_dir_all(parent).map_err(io)?;
        }
        std::fs::write(&path, &f.bytes).map_err(io)?;
    }
    Ok(())
}

/// PNG bytes of an SVG, or None when built without the `png` feature.
pub(crate) fn png_of(svg: &str) -> Result<Option<Vec<u8>>, ReportError> {
    match crate::plot::render_png(svg) {
        Ok(b) => Ok(Some(b)),
        Err(PlotError::PngUnsupported) => Ok(None),
        Err(e) => Err(e.into()),
    }
}

/// Everything `reproduce` computed.
#[derive(Debug, Clone, Copy)]
pub struct Reproduction<'a> {
    /// Chapter VII.
    pub chapter7: &'a Chapter7,
    /// The game of kind.
    pub capture_region: &'a CaptureRegion,
    /// Optimal play from the Runs 1-4 starts.
    pub optimal: &'a OptimalPlay,
    /// The random starts.
    pub random: &'a RandomStarts,
    /// The engagement envelope at the Runs' speeds, if computed.
    pub envelope: Option<&'a envelope::EnvelopeStudy>,
    /// The program's version.
    pub version: &'a str,
}

/// Measurements of the machine, for the provenance block.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct Provenance {
    /// Wall-clock time of the optimal-play and random-start studies, s.
    pub optimal_seconds: f64,
    /// Wall-clock time of the whole reproduction so far, s.
    pub total_seconds: f64,
    /// Wall-clock time of the engagement envelope (solve and verification), s.
    pub envelope_seconds: f64,
}

fn run2_start_d(r: &Reproduction) -> Option<f64> {
    r.capture_region
        .overlay
        .iter()
        .find(|o| o.run == 2)
        .and_then(|o| o.path.points.first())
        .map(|p| p.d)
}

fn kind_summary(k: &CaptureRegion) -> String {
    let checks: usize = k.cases.iter().map(|c| c.region.verification.checks).sum();
    let passed: usize = k.cases.iter().map(|c| c.region.verification.passed).sum();
    let shares: Vec<f64> = k
        .cases
        .iter()
        .filter_map(|c| c.level_set.map(|a| a.share()))
        .collect();
    let level = if shares.is_empty() {
        String::new()
    } else {
        let lo = shares.iter().copied().fold(f64::INFINITY, f64::min);
        let hi = shares.iter().copied().fold(f64::NEG_INFINITY, f64::max);
        format!(
            "; an independent level-set computation agrees with the closed form at {lo:.2}-{hi:.2} \
             % of its nodes"
        )
    };
    format!(
        "- **Game of kind** (vectogram model): {passed} of {checks} play checks across {} force \
         cases come out as the closed-form barrier and jump surfaces say{level}.\n",
        k.cases.len()
    )
}

fn findings(r: &Reproduction) -> Section {
    let mut s = Section::new("Optimal play and the game of kind in brief");
    s.text(format!(
        "{}{}",
        optimal::summary(r.optimal, r.random),
        kind_summary(r.capture_region)
    ));
    s
}

fn figures_section(figs: &[figures::FigureFile]) -> Section {
    let mut s = Section::new("Figures of Appendix C");
    let (lo, hi) = (
        figs.first().map_or(0, |f| f.number),
        figs.last().map_or(0, |f| f.number),
    );
    s.text(format!(
        "Every figure of Appendix C (Figs {lo}-{hi}), drawn from the paths above; also written \
         to `figures/` as SVG and PNG."
    ));
    let mut runs: Vec<usize> = figs.iter().map(|f| f.run).collect();
    runs.dedup();
    for run in runs {
        let of_run: Vec<&figures::FigureFile> = figs.iter().filter(|f| f.run == run).collect();
        let mut sub = Section::new(format!(
            "Run {run}: Figures {}-{}",
            of_run.first().map_or(0, |f| f.number),
            of_run.last().map_or(0, |f| f.number)
        ));
        sub.pictures(
            of_run
                .iter()
                .map(|f| Picture {
                    id: format!("fig{}", f.number),
                    file: format!("figures/{}.svg", f.stem),
                    caption: f.caption.clone(),
                    svg: f.svg.clone(),
                    inline: true,
                })
                .collect(),
        );
        s.subsections.push(sub);
    }
    s
}

/// The report as a document: a five-line summary under the title, the parameters and
/// terminal conditions, Chapter VII (the pseudo law as printed and under the validity rule),
/// optimal play and the game of kind, the engagement envelope (if computed), the figures,
/// and the provenance block.
pub fn document(
    r: &Reproduction,
    figs: &[figures::FigureFile],
    provenance: &Provenance,
) -> Document {
    let ch7 = r.chapter7;
    let th = &ch7.thesis;
    let quotes = kind::ThesisQuotes {
        run2_time_to_go: th.run2_time_to_go_start,
        run2_jump: (th.run2_jump.from, th.run2_jump.to, th.run2_jump.at),
        run3_jump: (th.run3_jump.from, th.run3_jump.to, th.run3_jump.at),
        run3_miss: th.run3_closest_approach - ch7.settings.params.capture_radius,
    };
    let mut prov = vec![optimal::provenance(r.random)];
    let mut sections = vec![
        chapter7::parameters(ch7),
        chapter7::capture_times(ch7),
        chapter7::printed_and_valid(ch7),
        chapter7::open_loop_distance(ch7),
        chapter7::sensitivity(ch7),
        chapter7::backward(ch7),
        findings(r),
        kind::section(r.capture_region, &quotes),
        optimal::section(r.optimal, r.random),
    ];
    sections.extend(r.envelope.map(envelope::section));
    sections.push(figures_section(figs));
    prov.push(format!(
        "- wall-clock time of the optimal-play and random-start studies: {:.1} s",
        provenance.optimal_seconds
    ));
    if r.envelope.is_some() {
        prov.push(format!(
            "- wall-clock time of the engagement envelope (solve and verification): {:.1} s",
            provenance.envelope_seconds
        ));
    }
    prov.push(format!(
        "- wall-clock time of the reproduction: {:.1} s",
        provenance.total_seconds
    ));
    Document {
        title: "Chapter VII reproduced".into(),
        intro: format!(
            "{}\nGenerated by `dogfight reproduce` (dogfight {}) from the terminal parameters \
             of the thesis's Runs 1-4 (Williamson-Noble, AFIT GA/MC/71-5, 1971). Every number \
             below is computed by this run, except the thesis's own, quoted as printed; \
             nothing is tuned toward them.",
            chapter7::summary(ch7, run2_start_d(r)),
            r.version
        ),
        sections,
        provenance: prov,
    }
}

fn backward_csvs(ch7: &Chapter7, out: &mut Vec<File>) -> Result<(), ReportError> {
    for (run, p) in ch7.runs.iter().zip(&ch7.paths) {
        let k = run.run;
        let mut buf = Vec::new();
        output::write_backward_csv(&mut buf, &p.standard_model, &p.standard)?;
        out.push(File::new(format!("backward/run{k}_standard.csv"), buf));
        let mut buf = Vec::new();
        output::write_backward_csv(&mut buf, &p.zero_g_model, &p.zero_g)?;
        out.push(File::new(format!("backward/run{k}_zero-g.csv"), buf));
        let mut buf = Vec::new();
        output::write_backward_csv(&mut buf, &p.vectogram_model, &p.vectogram)?;
        out.push(File::new(format!("backward/run{k}_vectogram.csv"), buf));
        let flights = run.forward.iter().zip(&p.forward);
        for (f, sol) in flights.chain(run.forward_valid.iter().zip(&p.forward_valid)) {
            let mut buf = Vec::new();
            output::write_engage_csv(&mut buf, &p.standard_model, sol)?;
            out.push(File::new(format!("forward/run{k}_{}.csv", f.law), buf));
        }
    }
    Ok(())
}

/// Every file of `reproduce`: report.md, index.html, results.json, optimal.json, the
/// backward and forward CSVs, the figures (SVG, and PNG when `png`) and the game-of-kind
/// files under `kind/`.
pub fn files(
    r: &Reproduction,
    provenance: &Provenance,
    png: bool,
) -> Result<Vec<File>, ReportError> {
    let mut out = Vec::new();
    backward_csvs(r.chapter7, &mut out)?;
    let figs = figures::appendix_c(r.chapter7)?;
    for f in &figs {
        out.push(File::new(
            format!("figures/{}.svg", f.stem),
            f.svg.clone().into_bytes(),
        ));
        if png {
            if let Some(b) = png_of(&f.svg)? {
                out.push(File::new(format!("figures/{}.png", f.stem), b));
            }
        }
    }
    out.extend(kind::study_files(r.capture_region, png)?);
    if let Some(e) = r.envelope {
        out.extend(envelope::study_files(e, png)?);
    }
    let doc = document(r, &figs, provenance);
    out.push(File::new("report.md", doc.to_markdown().into_bytes()));
    out.push(File::new("index.html", html::page(&doc).into_bytes()));
    out.push(File::new(
        "results.json",
        serde_json::to_string_pretty(&json::results(r.chapter7))?.into_bytes(),
    ));
    out.push(File::new(
        "optimal.json",
        serde_json::to_string_pretty(&json::optimal(
            r.optimal,
            r.random,
            provenance.optimal_seconds,
        ))?
        .into_bytes(),
    ));
    Ok(out)
}

/// A few lines for the terminal: what reproduced and what did not.
pub fn terminal_summary(r: &Reproduction) -> String {
    let ch7 = r.chapter7;
    let mut out =
        String::from("Chapter VII reproduced: pseudo-law capture times (thesis / ours)\n");
    for run in &ch7.runs {
        out.push_str(&format!(
            "  Run {}: {} / {}{}\n",
            run.run,
            markdown::capture(run.thesis.value),
            markdown::capture(run.pseudo().capture_time),
            if run.agrees() { "  (agrees)" } else { "" }
        ));
    }
    out.push_str(&format!(
        "variations agreeing: {} of {}; random starts found again: {} of {}\n",
        ch7.variations_agreeing(),
        2 * ch7.runs.len(),
        r.random.listed,
        r.random.starts
    ));
    out
}
