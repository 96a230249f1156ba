//! Every text of a figure on its canvas, measured in the bundled font (DejaVu Sans Mono from
//! the `dejavu` crate), not with the layout's own estimate: each `<text>` laid out by resvg's
//! text engine (usvg) and its box checked against the page, and the Appendix C captions
//! (Figs 3-30, the strings `dogfight reproduce` builds, from `plot::appendix`) measured glyph
//! by glyph with the font's advance widths (ttf-parser), none of their characters lost.

use std::path::Path;
use std::sync::Arc;

use dogfight_core::game::THESIS_RUNS;
use dogfight_core::model::{Model, Standard, Vectogram, ZeroG};
use dogfight_core::solve::backward::{self, BackwardOptions, BackwardProblem, Record};
use dogfight_core::solve::engage::{self, EngageOptions, EngageProblem};
use dogfight_core::strategy::pseudo::{Pseudo, Variant};
use dogfight_core::{GameParams, TerminalParams};
use dogfight_io::output;
use dogfight_io::plot::appendix::{appendix_c, Source};
use dogfight_io::plot::region::{render_chart_svg, Chart, Line, Mark};
use dogfight_io::plot::{
    self, default_caption, read_trajectory_csv, CsvKind, PlotOptions, Space, Trajectory,
};
use resvg::usvg;

const PAGE: [f64; 2] = [960.0, 720.0];

fn fonts() -> Arc<usvg::fontdb::Database> {
    let mut db = usvg::fontdb::Database::new();
    db.load_font_data(dejavu::sans_mono::regular().to_vec());
    db.load_font_data(dejavu::sans_mono::bold().to_vec());
    db.set_monospace_family("DejaVu Sans Mono");
    Arc::new(db)
}

/// The width of `text` at `size` px from the font's own advance widths; panics on a
/// character the font has no glyph for (it would be lost on the page).
fn advance_px(text: &str, size: f64) -> f64 {
    let face = ttf_parser::Face::parse(dejavu::sans_mono::regular(), 0).unwrap();
    let units: f64 = text
        .chars()
        .map(|c| {
            let g = face
                .glyph_index(c)
                .unwrap_or_else(|| panic!("no glyph for {c:?} in '{text}'"));
            f64::from(face.glyph_hor_advance(g).unwrap())
        })
        .sum();
    units * size / f64::from(face.units_per_em())
}

/// Every text element as resvg lays it out: its characters and its box on the page.
fn laid_out(svg: &str) -> Vec<(String, [f64; 4])> {
    let opt = usvg::Options {
        font_family: "DejaVu Sans Mono".into(),
        fontdb: fonts(),
        ..usvg::Options::default()
    };
    let tree = usvg::Tree::from_str(svg, &opt).unwrap();
    fn walk(g: &usvg::Group, out: &mut Vec<(String, [f64; 4])>) {
        for n in g.children() {
            match n {
                usvg::Node::Group(g) => walk(g, out),
                usvg::Node::Text(t) => {
                    let b = t.abs_bounding_box();
                    let s: String = t.chunks().iter().map(|c| c.text()).collect();
                    out.push((s, [b.left(), b.top(), b.right(), b.bottom()].map(f64::from)));
                }
                _ => {}
            }
        }
    }
    let mut out = Vec::new();
    walk(tree.root(), &mut out);
    out
}

/// Asserts every text element of `svg` is laid out (none dropped) inside the page.
fn assert_on_page(svg: &str, what: &str) {
    let texts = laid_out(svg);
    assert_eq!(
        texts.len(),
        svg.matches("<text").count(),
        "{what}: a text was dropped"
    );
    for (s, b) in &texts {
        let inside = b[0] >= -0.01 && b[1] >= -0.01 && b[2] <= PAGE[0] + 0.01;
        assert!(
            inside && b[3] <= PAGE[1] + 0.01,
            "{what}: '{s}' at {b:?} leaves the 960 x 720 page"
        );
    }
}

/// The `<text>` elements with class `class`: (x, y, font size, anchor, content unescaped).
fn texts_of(svg: &str, class: &str) -> Vec<(f64, f64, f64, String, String)> {
    let attr = |e: &str, name: &str| -> Option<String> {
        let key = format!(" {name}=\"");
        let i = e.find(&key)? + key.len();
        Some(e[i..i + e[i..].find('"')?].to_string())
    };
    let marker = format!("<text class=\"{class}\"");
    let mut out = Vec::new();
    let mut rest = svg;
    while let Some(i) = rest.find(&marker) {
        rest = &rest[i..];
        let open = rest.find('>').unwrap();
        let e = &rest[..open];
        let close = rest.find("</text>").unwrap();
        let content = rest[open + 1..close]
            .replace("&lt;", "<")
            .replace("&gt;", ">")
            .replace("&quot;", "\"")
            .replace("&apos;", "'")
            .replace("&amp;", "&");
        out.push((
            attr(e, "x").unwrap().parse().unwrap(),
            attr(e, "y").unwrap().parse().unwrap(),
            attr(e, "font-size").map_or(12.0, |s| s.parse().unwrap()),
            attr(e, "text-anchor").unwrap_or_else(|| "start".into()),
            content,
        ));
        rest = &rest[close..];
    }
    out
}

fn backward_csv<const N: usize, M: Model<N>>(model: M, run: usize, path: &Path) {
    let params = GameParams::default();
    let r = params.capture_radius;
    let t = TerminalParams::new(THESIS_RUNS[run - 1]).terminal_state(r);
    // As `reproduce` draws them: 10 s, through the capture sphere.
    let opts = BackwardOptions {
        through_capture_sphere: true,
        ..Default::default()
    };
    let bp = BackwardProblem::new(model, t, r, 10.0, opts).unwrap();
    let sol = backward::solve(&bp);
    output::write_backward_csv(std::fs::File::create(path).unwrap(), bp.model(), &sol).unwrap();
}

fn forward_csv(run: usize, path: &Path) {
    let params = GameParams::default();
    let r = params.capture_radius;
    let t = TerminalParams::new(THESIS_RUNS[run - 1]).terminal_state(r);
    let model = Standard::new(&params);
    let opts = BackwardOptions {
        record: Record::Every(0.01),
        ..Default::default()
    };
    let b = backward::solve(&BackwardProblem::new(model.clone(), t, r, 10.0, opts).unwrap());
    let eo = EngageOptions {
        dt: 0.01,
        ..Default::default()
    };
    let ep =
        EngageProblem::from_states(model.clone(), [b.start.y[0], b.start.y[2]], r, eo).unwrap();
    let (mut p, mut e) = (Pseudo::new(Variant::Pseudo), Pseudo::new(Variant::Pseudo));
    let sol = engage::simulate(&ep, &mut p, &mut e);
    output::write_engage_csv(std::fs::File::create(path).unwrap(), &model, &sol).unwrap();
}

/// The longest ending a caption can have within the engagements `reproduce` flies.
const LONGEST_ENDING: &str = "No capture: 999.9 secs, final range 999999 ft";

#[test]
fn appendix_c_captions_and_every_text_stay_on_the_page() {
    let dir = tempfile::tempdir().unwrap();
    let r = GameParams::default().capture_radius;
    let params = GameParams::default();
    let mut two_lines = 0;
    for fig in appendix_c() {
        let csv = dir.path().join(fig.csv().replace('/', "_"));
        if !csv.exists() {
            let ts = TerminalParams::new(THESIS_RUNS[fig.run - 1]).terminal_state(r);
            match (fig.source, fig.model) {
                (Source::ForwardPseudo, _) => forward_csv(fig.run, &csv),
                (_, "standard") => backward_csv(Standard::new(&params), fig.run, &csv),
                (_, "zero-g") => backward_csv(ZeroG::from_terminal(&params, &ts), fig.run, &csv),
                _ => backward_csv(Vectogram::from_terminal(&params, &ts), fig.run, &csv),
            }
        }
        let traj = read_trajectory_csv(&csv).unwrap();
        let mut labels = vec![("model".to_string(), fig.model.to_string())];
        labels.extend(
            THESIS_RUNS[fig.run - 1]
                .iter()
                .enumerate()
                .map(|(i, v)| (format!("S{}", i + 1), format!("{v}"))),
        );
        for ending in [default_caption(&traj, r), LONGEST_ENDING.to_string()] {
            let caption = fig.caption(&ending);
            let opts = PlotOptions {
                space: fig.space,
                title: Some(caption.clone()),
                labels: labels.clone(),
                capture_radius: r,
                ..Default::default()
            };
            let svg = plot::render_svg(&traj, &opts);
            let lines = texts_of(&svg, "caption");
            let joined: Vec<&str> = lines.iter().map(|l| l.4.as_str()).collect();
            assert_eq!(
                joined.join(" "),
                caption,
                "Fig {}: characters lost",
                fig.number
            );
            assert!(
                lines.len() <= 2,
                "Fig {}: {} caption lines",
                fig.number,
                lines.len()
            );
            for (x, _, size, anchor, text) in &lines {
                assert_eq!(anchor, "middle");
                assert!(*size >= 12.0, "Fig {}: caption at {size} px", fig.number);
                let w = advance_px(text, *size);
                assert!(
                    x - 0.5 * w >= 0.0 && x + 0.5 * w <= PAGE[0],
                    "Fig {}: '{text}' is {w:.1} px wide at {size} px, centred at {x}",
                    fig.number
                );
            }
            if advance_px(&caption, 18.0) > PAGE[0] {
                two_lines += 1;
            }
            assert_on_page(&svg, &caption);
        }
    }
    // The thesis's long titles do not fit one line of 18 px type: the test sees wrapping.
    assert!(
        two_lines >= 11,
        "only {two_lines} captions needed two lines"
    );
}

fn line_of(n: usize, t: f64) -> (Vec<f64>, Vec<[f64; 3]>, Vec<[f64; 3]>) {
    let t: Vec<f64> = (0..n).map(|k| k as f64 * t).collect();
    let p = t.iter().map(|t| [0.0, 0.0, 1000.0 * t]).collect();
    let e = t.iter().map(|t| [0.0, 0.0, 6000.0 + 1000.0 * t]).collect();
    (t, p, e)
}

#[test]
fn odd_figures_keep_their_text_on_the_page_and_in_the_panel() {
    let (t, p, e) = line_of(51, 0.1);
    let vertical = Trajectory::new(CsvKind::Simulate, t, p, e).unwrap();
    let many: Vec<(String, String)> = (0..40)
        .map(|k| {
            (
                format!("KEY{k}"),
                format!("a long value, number {k}, with words to wrap in the panel"),
            )
        })
        .collect();
    let word = "W".repeat(250);
    let cases = [
        ("vertical (two widened axes)", PlotOptions::default()),
        (
            "forty long labels",
            PlotOptions {
                labels: many,
                ..Default::default()
            },
        ),
        (
            "one 250-character word as title and label",
            PlotOptions {
                title: Some(word.clone()),
                labels: vec![(word.clone(), word.clone())],
                ..Default::default()
            },
        ),
        (
            "a 400-character title, relative space, odd view",
            PlotOptions {
                title: Some("Figure 99. A caption of many words. ".repeat(11)),
                space: Space::Relative,
                azimuth_deg: 200.0,
                elevation_deg: -80.0,
                ..Default::default()
            },
        ),
    ];
    for (what, opts) in &cases {
        let svg = plot::render_svg(&vertical, opts);
        assert_on_page(&svg, what);
        // The label block and the legend inside the panel (x 736..944).
        for class in [
            "label",
            "legend-text",
            "legend-colours",
            "extent-note",
            "widened-note",
        ] {
            for (x, _, size, anchor, text) in texts_of(&svg, class) {
                assert_eq!(anchor, "start");
                let w = advance_px(&text, size);
                assert!(
                    x >= 736.0 && x + w <= 944.0,
                    "{what}: {class} '{text}' at {x}, {w:.1} px wide"
                );
            }
        }
    }
}

#[test]
fn charts_keep_their_text_on_the_page() {
    let long = "a long caption line with words, repeated to run past the page; ".repeat(6);
    let chart = Chart {
        title: format!("A chart title {}", "that runs on and on ".repeat(8)),
        x_label: "v_r = r^.v, ft/s (closing < 0), a long axis label ".repeat(3),
        y_label: "v_t = |v - v_r r^|, ft/s, a long axis label ".repeat(3),
        x_range: (-2000.0, 0.0),
        y_range: (0.0, 1500.0),
        cells: None,
        lines: vec![Line {
            points: vec![(-1900.0, 100.0), (-10.0, 1490.0)],
            color: dogfight_io::style::run_colour(2).into(),
            label: "Run 2 path, with a legend label too long for the legend".into(),
            dashed: false,
            width: 2.0,
        }],
        marks: vec![
            Mark {
                x: -5.0,
                y: 1495.0,
                label: "a mark in the top right corner".into(),
                color: "#000000".into(),
            },
            Mark {
                x: -1995.0,
                y: 5.0,
                label: "bottom left".into(),
                color: "#000000".into(),
            },
        ],
        notes: vec![long.clone(), long.clone(), long],
    };
    let svg = render_chart_svg(&chart);
    assert_on_page(&svg, "chart");
    // Mark labels inside the plot (x 90..730, y 50..610), which clips what leaves it.
    for (s, b) in laid_out(&svg) {
        if s.contains("corner") || s == "bottom left" {
            assert!(
                b[0] >= 90.0 && b[2] <= 730.0 && b[1] >= 50.0 && b[3] <= 610.0,
                "'{s}' at {b:?} is clipped by the plot"
            );
        }
    }
}

/// A small envelope (4 x 3 starts, two comparison laws), solved.
fn small_envelope() -> (
    dogfight_io::envelope::EnvelopeJob,
    dogfight_core::study::envelope::EnvelopeSolution,
) {
    let job = dogfight_io::envelope::job_from_toml(
        include_str!("../data/envelope_small.toml"),
        "small.toml",
    )
    .unwrap();
    let solution = job.problem.solve();
    (job, solution)
}

#[test]
fn envelope_figures_keep_their_text_on_the_page() {
    let (job, s) = small_envelope();
    let figs = dogfight_io::plot::envelope::figures(&job.problem, &s);
    let stems: Vec<&str> = figs.iter().map(|f| f.stem.as_str()).collect();
    assert_eq!(
        stems,
        [
            "envelope",
            "envelope_vectogram_difference",
            "envelope_loss_pseudo",
            "envelope_loss_pure-pursuit"
        ]
    );
    for f in &figs {
        let svg = f.svg();
        assert_on_page(&svg, &f.stem);
        // Units on the axes and in the notes, the pursuer and the sphere drawn.
        for needle in ["ft", "pursuer", "capture sphere", "scale bar"] {
            assert!(svg.contains(needle), "{}: no '{needle}'", f.stem);
        }
    }
}
