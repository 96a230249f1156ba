//! The report and the figures in a real browser, headless Chromium (Debian's `chromium`):
//! DIR/index.html loads, holds every figure, refers to no file beside it, and its screenshot
//! is not blank; and every text element of every Appendix C figure, laid out by the
//! browser's own text engine, lies inside its SVG's viewBox.
//!
//! These tests need Chromium, so they are ignored by default (`#[ignore]`, with the reason);
//! CI runs them with `--include-ignored`. Run without Chromium they fail, saying what is
//! missing: they never pass by skipping.

mod common;

use common::{dogfight, stderr};
use dogfight_core::study::chapter7;
use dogfight_core::GameParams;
use dogfight_io::report::figures;
use std::process::Command;

/// The Chromium binary; panics, naming the package, where there is none.
fn chromium() -> String {
    ["chromium", "chromium-browser", "google-chrome"]
        .iter()
        .find(|c| {
            Command::new(c)
                .arg("--version")
                .output()
                .is_ok_and(|o| o.status.success())
        })
        .map(|c| c.to_string())
        .unwrap_or_else(|| {
            panic!(
                "this test needs headless Chromium and none was found on PATH (chromium, \
                 chromium-browser, google-chrome); install it: apt-get install -y chromium"
            )
        })
}

fn headless(browser: &str, profile: &std::path::Path) -> Command {
    let mut c = Command::new(browser);
    c.args([
        "--headless",
        "--no-sandbox",
        "--disable-gpu",
        "--disable-quic",
        "--no-first-run",
        "--disable-background-networking",
        "--disable-component-update",
        "--disable-sync",
        "--allow-file-access-from-files",
    ])
    .arg(format!("--user-data-dir={}", profile.display()));
    c
}

/// The DOM of `url` after its scripts ran, as Chromium serialises it.
fn dump_dom(browser: &str, url: &str) -> String {
    let profile = tempfile::tempdir().unwrap();
    let o = headless(browser, profile.path())
        .args(["--virtual-time-budget=10000", "--dump-dom", url])
        .output()
        .expect("run chromium");
    assert!(
        o.status.success(),
        "chromium --dump-dom failed: {}",
        stderr(&o)
    );
    String::from_utf8_lossy(&o.stdout).into_owned()
}

/// The values of every `name="..."` attribute in `html`.
fn attributes<'a>(html: &'a str, name: &str) -> Vec<&'a str> {
    let pat = format!(" {name}=\"");
    html.match_indices(&pat)
        .map(|(i, _)| {
            let rest = &html[i + pat.len()..];
            &rest[..rest.find('"').unwrap()]
        })
        .collect()
}

#[test]
#[ignore = "needs chromium (apt-get install chromium)"]
fn index_html_loads_in_headless_chromium() {
    let browser = chromium();
    let dir = tempfile::tempdir().unwrap();
    let o = dogfight(&["reproduce", "--out", dir.path().to_str().unwrap()]);
    assert!(o.status.success(), "{}", stderr(&o));
    let index = dir.path().join("index.html");
    let url = format!("file://{}", index.display());
    let html = std::fs::read_to_string(&index).unwrap();

    // The page refers to no file: every src and href is an anchor or a data URI, and there
    // is no style sheet, script or CSS url() to fetch.
    for v in attributes(&html, "src")
        .into_iter()
        .chain(attributes(&html, "href"))
    {
        assert!(
            v.starts_with('#') || v.starts_with("data:"),
            "index.html refers to {v:?}"
        );
    }
    for bad in [
        "<link", "<script", "@import", "url(", "<iframe", "<object", "<embed",
    ] {
        assert!(!html.contains(bad), "index.html contains {bad:?}");
    }

    // The browser parses the page: every figure and its inline SVG are in the DOM, once.
    let dom = dump_dom(&browser, &url);
    for n in 3..=30 {
        assert_eq!(
            dom.matches(&format!("<figure id=\"fig{n}\">")).count(),
            1,
            "figure {n} in the DOM"
        );
    }
    assert_eq!(dom.matches("<figure id=\"fig").count(), 28);
    // The engagement envelope's figures (the Value, the vectogram difference, each law's
    // loss), once each.
    for stem in [
        "envelope",
        "envelope_vectogram_difference",
        "envelope_loss_pseudo",
        "envelope_loss_pure-pursuit",
    ] {
        assert_eq!(
            dom.matches(&format!("<figure id=\"envelope-{stem}\">"))
                .count(),
            1,
            "{stem} in the DOM"
        );
    }
    assert!(dom.contains("Engagement envelope at the Runs"));
    assert!(dom.matches("<svg").count() >= 28);
    assert!(dom.contains("Chapter VII reproduced"));

    // A screenshot is not blank.
    let profile = tempfile::tempdir().unwrap();
    let shot = dir.path().join("shot.png");
    let o = headless(&browser, profile.path())
        .arg(format!("--screenshot={}", shot.display()))
        .args(["--window-size=1200,2400", &url])
        .output()
        .expect("run chromium");
    assert!(
        o.status.success(),
        "chromium --screenshot failed: {}",
        stderr(&o)
    );
    let decoder = png::Decoder::new(std::io::BufReader::new(std::fs::File::open(&shot).unwrap()));
    let mut reader = decoder.read_info().unwrap();
    let mut buf = vec![0; reader.output_buffer_size()];
    let info = reader.next_frame(&mut buf).unwrap();
    let bytes = &buf[..info.buffer_size()];
    let px = info.color_type.samples();
    let dark = bytes
        .chunks(px)
        .filter(|p| p[..3].iter().map(|&c| c as u32).sum::<u32>() < 384)
        .count();
    let total = bytes.len() / px;
    assert!(
        dark * 1000 > total,
        "screenshot looks blank: {dark} dark of {total} pixels"
    );
}

/// The script of the layout page: for every `<text>` of every SVG, its box (getBBox, mapped
/// through its transform to the SVG's user space, the viewBox's coordinates) against the
/// viewBox, with half a unit of slack; the result as JSON in `#result`.
const LAYOUT_SCRIPT: &str = r#"
function check() {
  const out = [];
  let texts = 0, svgs = 0;
  for (const div of document.querySelectorAll("div.fig")) {
    const svg = div.querySelector("svg");
    svgs++;
    const vb = svg.viewBox.baseVal;
    const inv = svg.getScreenCTM().inverse();
    for (const t of svg.querySelectorAll("text")) {
      texts++;
      const b = t.getBBox();
      const m = inv.multiply(t.getScreenCTM());
      let x0 = Infinity, y0 = Infinity, x1 = -Infinity, y1 = -Infinity;
      for (const [x, y] of [[b.x, b.y], [b.x + b.width, b.y], [b.x, b.y + b.height],
                            [b.x + b.width, b.y + b.height]]) {
        const p = new DOMPoint(x, y).matrixTransform(m);
        x0 = Math.min(x0, p.x); y0 = Math.min(y0, p.y);
        x1 = Math.max(x1, p.x); y1 = Math.max(y1, p.y);
      }
      const label = div.dataset.name + ": " + JSON.stringify(t.textContent);
      if (t.textContent.trim() !== "" && !(b.width > 0 && b.height > 0)) {
        out.push(label + " has an empty box");
      }
      const s = 0.5;
      if (x0 < vb.x - s || y0 < vb.y - s || x1 > vb.x + vb.width + s ||
          y1 > vb.y + vb.height + s) {
        out.push(label + " [" + [x0, y0, x1, y1].map(v => v.toFixed(1)).join(", ") +
                 "] outside the viewBox [" + [vb.x, vb.y, vb.x + vb.width,
                 vb.y + vb.height].join(", ") + "]");
      }
    }
  }
  document.getElementById("result").textContent =
    "RESULT" + JSON.stringify({svgs: svgs, texts: texts, outside: out}) + "END";
}
document.fonts.ready.then(check);
"#;

/// Lays out every `(name, svg)` in Chromium, with a control label that leaves its canvas,
/// and asserts the control is caught, every text was measured and none of the figures'
/// leaves its viewBox.
fn assert_text_inside_in_chromium(browser: &str, figs: &[(String, String)]) {
    let mut page =
        String::from("<!DOCTYPE html>\n<html><head><meta charset=\"utf-8\"></head><body>\n");
    for (stem, svg) in figs {
        let svg = svg.trim_start();
        let svg = svg
            .strip_prefix("<?xml")
            .and_then(|s| s.split_once("?>"))
            .map_or(svg, |(_, rest)| rest.trim_start());
        page.push_str(&format!(
            "<div class=\"fig\" data-name=\"{stem}\">\n{svg}\n</div>\n"
        ));
    }
    // A control: a label that does leave its canvas must be reported, so that a check that
    // finds nothing is not a check that cannot find anything.
    page.push_str(
        "<div class=\"fig\" data-name=\"control\"><svg xmlns=\"http://www.w3.org/2000/svg\" \
         width=\"200\" height=\"100\" viewBox=\"0 0 200 100\" font-family=\"DejaVu Sans Mono, \
         monospace\" font-size=\"12\"><text x=\"150\" y=\"50\">past the right edge</text>\
         </svg></div>\n",
    );
    page.push_str(&format!(
        "<pre id=\"result\"></pre>\n<script>{LAYOUT_SCRIPT}</script>\n</body></html>\n"
    ));
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("layout.html");
    std::fs::write(&path, &page).unwrap();
    let dom = dump_dom(browser, &format!("file://{}", path.display()));
    let json = dom
        .split_once("RESULT")
        .and_then(|(_, rest)| rest.split_once("END"))
        .map(|(j, _)| j)
        .unwrap_or_else(|| panic!("no result in the DOM: the script did not run"));
    // (the DOM serialiser escapes the text content)
    let json = json
        .replace("&quot;", "\"")
        .replace("&lt;", "<")
        .replace("&gt;", ">")
        .replace("&amp;", "&");
    let v: serde_json::Value = serde_json::from_str(&json).unwrap();
    assert_eq!(v["svgs"], figs.len() + 1);
    let texts = v["texts"].as_u64().unwrap();
    let in_figures: usize = figs.iter().map(|f| f.1.matches("<text").count()).sum();
    assert_eq!(
        texts as usize,
        in_figures + 1,
        "every text element was measured"
    );
    let outside: Vec<&str> = v["outside"]
        .as_array()
        .unwrap()
        .iter()
        .map(|s| s.as_str().unwrap())
        .collect();
    assert!(
        outside.iter().any(|s| s.starts_with("control: ")),
        "the control label was not caught: {outside:#?}"
    );
    let figures_outside: Vec<&&str> = outside
        .iter()
        .filter(|s| !s.starts_with("control: "))
        .collect();
    assert!(
        figures_outside.is_empty(),
        "{} text elements leave their figure:\n{figures_outside:#?}",
        figures_outside.len()
    );
}

#[test]
#[ignore = "needs chromium (apt-get install chromium)"]
fn appendix_c_text_lies_inside_each_figure_in_chromium() {
    let browser = chromium();
    let ch7 = chapter7::run(&GameParams::default()).unwrap();
    let figs = figures::appendix_c(&ch7).unwrap();
    assert_eq!(figs.len(), 28);
    let figs: Vec<(String, String)> = figs
        .iter()
        .map(|f| (f.stem.clone(), f.svg.clone()))
        .collect();
    assert_text_inside_in_chromium(&browser, &figs);
}

/// The envelope's figures (the Value, the vectogram difference, each law's loss) of a small
/// slice with two comparison laws whose names are long in the legend.
#[test]
#[ignore = "needs chromium (apt-get install chromium)"]
fn envelope_text_lies_inside_each_figure_in_chromium() {
    let browser = chromium();
    let job = dogfight_io::envelope::job_from_toml(
        include_str!("../../dogfight-io/tests/data/envelope_small.toml"),
        "small.toml",
    )
    .unwrap();
    let solution = job.problem.solve();
    let figs: Vec<(String, String)> = dogfight_io::plot::envelope::figures(&job.problem, &solution)
        .iter()
        .map(|f| (f.stem.clone(), f.svg()))
        .collect();
    assert_eq!(figs.len(), 4);
    assert_text_inside_in_chromium(&browser, &figs);
}
