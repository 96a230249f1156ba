//! DIR/index.html in a real browser: headless Chromium (Debian's `chromium`, which `.ci/run`
//! installs) loads the page, its DOM holds every figure, every linked image file exists, and
//! a screenshot is not blank. Skipped, with the reason printed, where Chromium is absent.

mod common;

use common::{dogfight, stderr};
use std::process::Command;

fn chromium() -> Option<String> {
    ["chromium", "chromium-browser", "google-chrome"]
        .iter()
        .find(|c| {
            Command::new(c)
                .arg("--version")
                .output()
                .is_ok_and(|o| o.status.success())
        })
        .map(|c| c.to_string())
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

#[test]
fn index_html_loads_in_headless_chromium() {
    let Some(browser) = chromium() else {
        println!("skipping: chromium is not installed (apt-get install chromium)");
        return;
    };
    let dir = tempfile::tempdir().unwrap();
    let o = dogfight(&["reproduce", "--out", dir.path().to_str().unwrap()]);
    assert!(o.status.success(), "{}", stderr(&o));
    let index = dir.path().join("index.html");
    let url = format!("file://{}", index.display());
    let html = std::fs::read_to_string(&index).unwrap();

    // Every file the page links to exists.
    for part in html.split("href=\"").skip(1) {
        let target = part.split('"').next().unwrap();
        if target.starts_with('#') {
            continue;
        }
        assert!(dir.path().join(target).exists(), "broken link {target}");
    }

    // The browser parses the page: every figure and its inline SVG are in the DOM.
    let profile = tempfile::tempdir().unwrap();
    let o = headless(&browser, profile.path())
        .args(["--dump-dom", &url])
        .output()
        .expect("run chromium");
    assert!(
        o.status.success(),
        "chromium --dump-dom failed: {}",
        stderr(&o)
    );
    let dom = String::from_utf8_lossy(&o.stdout);
    assert_eq!(
        dom.matches("<figure id=\"fig").count(),
        28,
        "figures in the DOM"
    );
    assert!(dom.matches("<svg").count() >= 28);
    assert!(dom.contains("Chapter VII reproduced"));

    // A screenshot is not blank.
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
