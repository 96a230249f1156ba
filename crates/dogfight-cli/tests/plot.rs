//! `dogfight plot`: figures from the CSVs of `backward` and `simulate`, as SVG and PNG, and
//! bad input (exit code 2, one line on stderr, no panic).

mod common;

use std::path::{Path, PathBuf};

use common::{assert_bad_input, dogfight, stderr};

const RUN2: &str = "1200,.001,.001,.001,1100,.1,.1";

fn backward_csv(dir: &Path) -> PathBuf {
    let csv = dir.join("run2.csv");
    let o = dogfight(&[
        "backward",
        "--model",
        "standard",
        "--terminal",
        RUN2,
        "--duration",
        "10",
        "--sample-dt",
        "0.1",
        "--csv",
        csv.to_str().unwrap(),
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
    csv
}

fn s(p: &Path) -> &str {
    p.to_str().unwrap()
}

#[test]
fn plots_a_backward_csv_as_svg_and_png() {
    let dir = tempfile::tempdir().unwrap();
    let csv = backward_csv(dir.path());
    let svg_path = dir.path().join("fig.svg");
    let o = dogfight(&[
        "plot",
        s(&csv),
        "--out",
        s(&svg_path),
        "--label",
        "S1=1200",
        "--label",
        "S6=.1",
        "--azimuth",
        "-45",
        "--elevation",
        "30",
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
    assert!(String::from_utf8_lossy(&o.stdout).contains("fig.svg"));
    let svg = std::fs::read_to_string(&svg_path).unwrap();
    for needle in [
        "<polyline class=\"path pursuer\"",
        "<polyline class=\"path evader\"",
        ">MODEL standard<",
        ">S1 = 1200<",
        ">S6 = .1<",
        ">AZ -45.0  EL 30.0 DEG<",
        ">Capture takes 10.0 secs<",
        ">XMAX 5000.0<",
    ] {
        assert!(svg.contains(needle), "SVG lacks {needle}");
    }
    // 10 s: drop lines at -10, -9.6, ..., 0.
    assert_eq!(svg.matches("<line class=\"drop evader\"").count(), 26);

    // Default output name beside the CSV; relative space.
    let o = dogfight(&["plot", s(&csv), "--space", "relative"]);
    assert!(o.status.success(), "{}", stderr(&o));
    let rel = std::fs::read_to_string(dir.path().join("run2_relative.svg")).unwrap();
    assert!(rel.contains("<circle class=\"origin pursuer\""));
    assert!(!rel.contains("class=\"path pursuer\""));

    // PNG, with a title for the caption.
    let png = dir.path().join("fig.png");
    let o = dogfight(&["plot", s(&csv), "--out", s(&png), "--title", "Fig. 5"]);
    assert!(o.status.success(), "{}", stderr(&o));
    let bytes = std::fs::read(&png).unwrap();
    assert_eq!(&bytes[..8], b"\x89PNG\r\n\x1a\n");
    // IHDR: width and height, big-endian, at bytes 16..24.
    let w = u32::from_be_bytes(bytes[16..20].try_into().unwrap());
    let h = u32::from_be_bytes(bytes[20..24].try_into().unwrap());
    assert_eq!((w, h), (960, 720));
    assert!(bytes.len() > 20_000, "PNG of {} bytes", bytes.len());
}

#[test]
fn plots_a_simulate_csv() {
    let dir = tempfile::tempdir().unwrap();
    let csv = dir.path().join("sim.csv");
    let o = dogfight(&[
        "simulate",
        "--initial",
        "examples/head_on.toml",
        "--csv",
        s(&csv),
        "--json",
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
    let v: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
    let out = dir.path().join("sim.svg");
    let o = dogfight(&["plot", s(&csv), "--out", s(&out), "--axes", "fill"]);
    assert!(o.status.success(), "{}", stderr(&o));
    let svg = std::fs::read_to_string(&out).unwrap();
    assert!(svg.contains(">SIMULATE CSV<"));
    if v["outcome"] == "captured" {
        let t = v["capture_time"].as_f64().unwrap();
        assert!(
            svg.contains(&format!(">Capture takes {t:.1} secs<")),
            "capture at {t}"
        );
    } else {
        assert!(svg.contains(">No capture: "));
    }
}

#[test]
fn bad_input_is_one_line_and_exit_2() {
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path();
    let csv = backward_csv(d);
    let text = std::fs::read_to_string(&csv).unwrap();
    let mut lines = text.lines();
    let header = lines.next().unwrap().to_string();
    let row = lines.next().unwrap().to_string();
    let write = |name: &str, body: String| {
        let p = d.join(name);
        std::fs::write(&p, body).unwrap();
        p.to_str().unwrap().to_string()
    };
    let empty = write("empty.csv", String::new());
    let header_only = write("header.csv", format!("{header}\n"));
    let cut = &row[..row.len() / 2];
    let cut = &cut[..cut.rfind(',').unwrap()];
    let truncated = write("cut.csv", format!("{header}\n{row}\n{cut}\n"));
    let missing = write(
        "missing.csv",
        format!("{}\n{row}\n", header.replacen("p_z", "p_q", 1)),
    );
    let mut cells: Vec<&str> = row.split(',').collect();
    cells[1] = "x1";
    let word = write("word.csv", format!("{header}\n{}\n", cells.join(",")));
    let other = write("other.csv", "a,b,c\n1,2,3\n".into());
    let absent = d.join("absent.csv");
    let c = s(&csv);
    for (args, needle) in [
        (vec!["plot", &empty], "empty file"),
        (vec!["plot", &header_only], "no data rows"),
        (vec!["plot", &truncated], "line 3: truncated row"),
        (vec!["plot", &missing], "missing column 'p_z'"),
        (
            vec!["plot", &word],
            "line 2, column 2 (p_x): 'x1' is not a number",
        ),
        (vec!["plot", &other], "not a dogfight CSV"),
        (vec!["plot", s(&absent)], "absent.csv"),
        (vec!["plot", c, "--space", "sideways"], "--space"),
        (vec!["plot", c, "--axes", "skewed"], "--axes"),
        (vec!["plot", c, "--out", "fig.pdf"], ".svg or .png"),
        (vec!["plot", c, "--elevation", "95"], "--elevation"),
        (vec!["plot", c, "--azimuth", "abc"], "abc"),
        (vec!["plot", c, "--label", "S1"], "KEY=VALUE"),
        (
            vec!["plot", c, "--capture-radius", "-5"],
            "--capture-radius",
        ),
        (vec!["plot"], "required"),
    ] {
        assert_bad_input(&args, needle);
    }
    // Nothing written for bad input.
    assert!(!d.join("cut_real.svg").exists());
}
