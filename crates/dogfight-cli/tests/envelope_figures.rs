//! `dogfight envelope`'s figures: one per field (the Value, the vectogram difference, each
//! law's capture-time loss), SVG and PNG, byte-identical whatever --threads, and their
//! numbers from the solution: each diverging map's legend runs from the minimum to the
//! maximum of its field as computed here from envelope.csv, and the cells drawn apart are
//! exactly the captured starts without a value of that field.

mod common;

use common::{dogfight, stderr};

/// The io tests' small envelope with two verified starts, their plays skipped.
fn scenario() -> String {
    include_str!("../../dogfight-io/tests/data/envelope_small.toml").replace(
        "verify_samples = 0",
        "verify_samples = 2\nverify_plays = false",
    )
}

const STEMS: [&str; 4] = [
    "envelope",
    "envelope_vectogram_difference",
    "envelope_loss_pseudo",
    "envelope_loss_pure-pursuit",
];

fn run(dir: &std::path::Path, threads: &str, out: &str) -> std::path::PathBuf {
    let path = dir.join("scenario.toml");
    std::fs::write(&path, scenario()).unwrap();
    let out = dir.join(out);
    let o = dogfight(&[
        "envelope",
        "--scenario",
        path.to_str().unwrap(),
        "--out",
        out.to_str().unwrap(),
        "--threads",
        threads,
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
    out
}

/// The legend's bin labels `A to B s`, as numbers, and half a unit in their last place.
fn legend_bins(svg: &str) -> (Vec<(f64, f64)>, f64) {
    let legend = &svg[svg.find("<g class=\"legend\">").unwrap()..];
    let legend = &legend[..legend.find("</g>").unwrap()];
    let mut out = Vec::new();
    let mut half_ulp = 0.0f64;
    for piece in legend.split("<text").skip(1) {
        let text = &piece[piece.find('>').unwrap() + 1..piece.find("</text>").unwrap()];
        let words: Vec<&str> = text.split(' ').collect();
        if words.len() == 4 && words[1] == "to" && words[3] == "s" {
            if let (Ok(a), Ok(b)) = (words[0].parse(), words[2].parse()) {
                out.push((a, b));
                let decimals = words[0].split_once('.').map_or(0, |(_, d)| d.len());
                half_ulp = half_ulp.max(0.5 * 10f64.powi(-(decimals as i32)));
            }
        }
    }
    (out, half_ulp)
}

#[test]
fn figures_come_from_the_solution_and_not_the_threads() {
    let dir = tempfile::tempdir().unwrap();
    let one = run(dir.path(), "1", "one");
    let two = run(dir.path(), "2", "two");
    let read = |d: &std::path::Path, f: &str| std::fs::read_to_string(d.join(f)).unwrap();
    for stem in STEMS {
        let svg = read(&one, &format!("{stem}.svg"));
        assert_eq!(svg, read(&two, &format!("{stem}.svg")), "{stem}.svg");
        assert!(svg.starts_with("<svg") && svg.trim_end().ends_with("</svg>"));
        for needle in [
            "pursuer",
            "capture sphere R = 5000 ft",
            "scale bar: ",
            " ft",
        ] {
            assert!(svg.contains(needle), "{stem}: no '{needle}'");
        }
        let png = std::fs::read(one.join(format!("{stem}.png"))).unwrap();
        assert!(png.starts_with(b"\x89PNG"), "{stem}.png");
    }

    // The fields, from the CSV.
    let csv = read(&one, "envelope.csv");
    let mut lines = csv.lines();
    let header: Vec<&str> = lines.next().unwrap().split(',').collect();
    let col = |name: &str| header.iter().position(|h| *h == name).unwrap();
    let rows: Vec<Vec<&str>> = lines.map(|l| l.split(',').collect()).collect();
    let num = |r: &Vec<&str>, c: usize| r[c].parse::<f64>().ok();
    let captured = |r: &Vec<&str>| r[col("class")] == "captured";
    let value = col("value");
    let fields: Vec<(&str, usize)> = vec![
        ("envelope_vectogram_difference", col("vectogram")),
        ("envelope_loss_pseudo", col("law_pseudo")),
        ("envelope_loss_pure-pursuit", col("law_pure-pursuit")),
    ];
    let mut apart_seen = false;
    for (stem, c) in fields {
        let field: Vec<f64> = rows
            .iter()
            .filter(|r| captured(r))
            .filter_map(|r| Some(num(r, c)? - num(r, value)?))
            .collect();
        assert!(field.len() >= 2, "{stem}: too few values to test");
        let lo = field.iter().cloned().fold(f64::INFINITY, f64::min);
        let hi = field.iter().cloned().fold(f64::NEG_INFINITY, f64::max);
        let svg = read(&one, &format!("{stem}.svg"));
        let (bins, tol) = legend_bins(&svg);
        assert!(bins.len() >= 2, "{stem}: legend bins {bins:?}");
        assert!(tol <= 5e-3, "{stem}: labels with too few decimals");
        assert!(
            (bins[0].0 - lo).abs() <= tol,
            "{stem}: {bins:?} vs min {lo}"
        );
        assert!(
            (bins.last().unwrap().1 - hi).abs() <= tol,
            "{stem}: {bins:?} vs max {hi}"
        );
        // Contiguous, increasing, 0 an edge where the field changes sign.
        assert!(bins.windows(2).all(|w| w[0].1 == w[1].0 && w[0].0 < w[1].0));
        if lo < 0.0 && hi > 0.0 {
            assert!(bins.iter().any(|b| b.1 == 0.0), "{stem}: 0 is no edge");
        }
        // The captured starts without a value are drawn apart (code 20), and only if there
        // are any.
        let apart = rows
            .iter()
            .filter(|r| captured(r) && num(r, c).is_none())
            .count();
        apart_seen |= apart > 0;
        assert_eq!(svg.contains("class=\"cell c20\""), apart > 0, "{stem}");
    }
    // The loss subsample's starts are marked on each law's loss map with the law's losses
    // against the optimal opponent, as the CSV has them.
    let summary: serde_json::Value = serde_json::from_str(&read(&one, "summary.json")).unwrap();
    let sampled: Vec<usize> = summary["losses"]["cells"]
        .as_array()
        .unwrap()
        .iter()
        .map(|v| v.as_u64().unwrap() as usize)
        .collect();
    assert!(
        !sampled.is_empty(),
        "no loss subsample: the marks are not tested"
    );
    let label = |v: Option<f64>| {
        v.map_or("-".to_string(), |v| {
            let s = format!("{v:+.2}");
            if s == "-0.00" {
                "+0.00".into()
            } else {
                s
            }
        })
    };
    for law in ["pseudo", "pure-pursuit"] {
        let svg = read(&one, &format!("envelope_loss_{law}.svg"));
        let mut marks: Vec<String> = svg
            .split("<g class=\"mark\">")
            .skip(1)
            .map(|m| {
                let t = &m[m.find("<text").unwrap()..];
                t[t.find('>').unwrap() + 1..t.find("</text>").unwrap()].to_string()
            })
            .filter(|t| t.contains('/'))
            .collect();
        let (p, e) = (
            col(&format!("pursuer_loss_{law}")),
            col(&format!("evader_loss_{law}")),
        );
        let mut want: Vec<String> = sampled
            .iter()
            .map(|&k| format!("{}/{}", label(num(&rows[k], p)), label(num(&rows[k], e))))
            .collect();
        marks.sort();
        want.sort();
        assert_eq!(marks, want, "{law}: the marked losses");
    }
    assert!(
        apart_seen,
        "no law failed to capture at a captured start: the test does not test that"
    );
}

/// `--parquet` writes envelope.parquet beside envelope.csv with the feature, and without it
/// is one line of bad input before any work.
#[test]
fn parquet_flag_writes_or_says_what_is_missing() {
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("scenario.toml");
    std::fs::write(&path, scenario()).unwrap();
    let out = dir.path().join("out");
    let args = [
        "envelope",
        "--scenario",
        path.to_str().unwrap(),
        "--out",
        out.to_str().unwrap(),
        "--parquet",
    ];
    if cfg!(feature = "parquet") {
        let o = dogfight(&args);
        assert!(o.status.success(), "{}", stderr(&o));
        let bytes = std::fs::read(out.join("envelope.parquet")).unwrap();
        assert!(bytes.starts_with(b"PAR1") && bytes.ends_with(b"PAR1"));
        assert!(out.join("envelope.csv").is_file());
    } else {
        common::assert_bad_input(
            &args,
            "--parquet: Parquet output needs the `parquet` feature",
        );
        assert!(!out.exists(), "no work before the error");
    }
}
