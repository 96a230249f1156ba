//! The figures of the thesis's Appendix C (Figs 3-30), drawn from the CSV files `reproduce`
//! writes, and DIR/index.html: one self-contained page (figures inlined as SVG) with the
//! report's tables and every figure with its caption.

use std::fmt::Write as _;
use std::path::Path;

use anyhow::{Context, Result};
use dogfight_core::game::THESIS_RUNS;
use dogfight_io::plot::{
    default_caption, read_trajectory_csv, render_png, render_svg, PlotOptions, Space,
};

/// One figure of Appendix C.
pub struct FigureFile {
    /// The thesis's figure number (3..=30).
    pub number: usize,
    /// The file name without extension, under DIR/figures/.
    pub stem: String,
    /// The caption, e.g. "Figure 3. Standard Model, Real Space, Run 1. Capture takes 10.0 secs".
    pub caption: String,
    /// The SVG text.
    pub svg: String,
}

/// Per run, in the thesis's order: (offset from the run's first figure, CSV under DIR,
/// model label, thesis's title, space).
fn layout(run: usize) -> [(usize, String, &'static str, &'static str, Space); 7] {
    let k = run + 1;
    [
        (
            0,
            format!("backward/run{k}_standard.csv"),
            "standard",
            "Standard Model, Real Space",
            Space::Real,
        ),
        (
            1,
            format!("backward/run{k}_zero-g.csv"),
            "zero-g",
            "Zero Gravity, Fixed Velocity Model, Real Space",
            Space::Real,
        ),
        (
            2,
            format!("backward/run{k}_vectogram.csv"),
            "vectogram",
            "Spherical Vectogram Model, Real Space",
            Space::Real,
        ),
        (
            3,
            format!("backward/run{k}_standard.csv"),
            "standard",
            "Standard Model, Relative Space",
            Space::Relative,
        ),
        (
            4,
            format!("backward/run{k}_zero-g.csv"),
            "zero-g",
            "Zero Gravity, Fixed Velocity Model, Relative Space",
            Space::Relative,
        ),
        (
            5,
            format!("backward/run{k}_vectogram.csv"),
            "vectogram",
            "Spherical Vectogram Model, Relative Space",
            Space::Relative,
        ),
        (
            6,
            format!("forward/run{k}_pseudo.csv"),
            "standard",
            "Pseudo Controls with Standard Dynamics, Real Space",
            Space::Real,
        ),
    ]
}

/// Draws Figs 3-30 from the CSVs under `dir` into DIR/figures/ as SVG and PNG.
pub fn write_figures(dir: &Path, capture_radius: f64) -> Result<Vec<FigureFile>> {
    let out = dir.join("figures");
    std::fs::create_dir_all(&out).with_context(|| out.display().to_string())?;
    let mut figs = Vec::new();
    for (run, s) in THESIS_RUNS.iter().enumerate() {
        for (offset, csv, model, title, space) in layout(run) {
            let number = 3 + 7 * run + offset;
            let path = dir.join(&csv);
            let traj = read_trajectory_csv(&path).map_err(|e| anyhow::anyhow!("{e}"))?;
            let caption = format!(
                "Figure {number}. {title}, Run {}. {}",
                run + 1,
                default_caption(&traj, capture_radius)
            );
            let mut labels = vec![("model".to_string(), model.to_string())];
            labels.extend(
                s.iter()
                    .enumerate()
                    .map(|(i, v)| (format!("S{}", i + 1), format!("{v}"))),
            );
            let opts = PlotOptions {
                space,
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
            let stem = format!("fig{number:02}_run{}_{slug}", run + 1);
            std::fs::write(out.join(format!("{stem}.svg")), &svg)
                .with_context(|| format!("{stem}.svg"))?;
            let png = render_png(&svg).map_err(|e| anyhow::anyhow!("{e}"))?;
            std::fs::write(out.join(format!("{stem}.png")), png)
                .with_context(|| format!("{stem}.png"))?;
            figs.push(FigureFile {
                number,
                stem,
                caption,
                svg,
            });
        }
    }
    Ok(figs)
}

use dogfight_io::markup::escape;

/// Writes DIR/index.html: the report (markdown rendered to HTML) and every figure, inline.
pub fn write_index(dir: &Path, report_md: &str, figs: &[FigureFile]) -> Result<()> {
    let mut body = String::new();
    let parser = pulldown_cmark::Parser::new_ext(report_md, pulldown_cmark::Options::ENABLE_TABLES);
    pulldown_cmark::html::push_html(&mut body, parser);
    let mut html = String::new();
    writeln!(
        html,
        "<!DOCTYPE html>\n<html lang=\"en\">\n<head>\n<meta charset=\"utf-8\">\n\
         <title>dogfight: Chapter VII reproduced</title>\n<style>\n\
         body {{ font-family: sans-serif; max-width: 1100px; margin: 2em auto; padding: 0 1em; color: #222; }}\n\
         table {{ border-collapse: collapse; margin: 1em 0; }}\n\
         th, td {{ border: 1px solid #bbb; padding: 0.25em 0.6em; text-align: left; }}\n\
         th {{ background: #eee; }}\n\
         figure {{ margin: 2em 0; }}\n\
         figure svg {{ width: 100%; height: auto; border: 1px solid #ddd; }}\n\
         figcaption {{ font-style: italic; margin-top: 0.4em; }}\n\
         </style>\n</head>\n<body>"
    )?;
    html.push_str(&body);
    writeln!(html, "<h2 id=\"figures\">Figures of Appendix C</h2>")?;
    writeln!(html, "<ol class=\"figure-list\">")?;
    for f in figs {
        writeln!(
            html,
            "<li><a href=\"#fig{}\">{}</a></li>",
            f.number,
            escape(&f.caption)
        )?;
    }
    writeln!(html, "</ol>")?;
    for f in figs {
        // Inline the SVG (without its XML declaration) so the page stands alone.
        let svg = f.svg.trim_start();
        let svg = if svg.starts_with("<?xml") {
            svg.split_once("?>").map_or(svg, |(_, rest)| rest)
        } else {
            svg
        };
        writeln!(
            html,
            "<figure id=\"fig{n}\">\n{svg}\n<figcaption>{c} \
             (<a href=\"figures/{stem}.png\">PNG</a>, <a href=\"figures/{stem}.svg\">SVG</a>)</figcaption>\n</figure>",
            n = f.number,
            c = escape(&f.caption),
            stem = f.stem
        )?;
    }
    writeln!(html, "</body>\n</html>")?;
    let path = dir.join("index.html");
    std::fs::write(&path, html).with_context(|| path.display().to_string())?;
    Ok(())
}
