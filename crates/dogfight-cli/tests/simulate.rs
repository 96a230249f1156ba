//! `simulate` and `reproduce` on the command line: the JSON contract, the example scenarios,
//! and bad input.

mod common;

use common::{assert_bad_input, dogfight, stderr};
use std::path::PathBuf;

fn backward_json(dir: &std::path::Path, run: usize) -> PathBuf {
    let o = dogfight(&[
        "backward",
        "--scenario",
        &format!("examples/run{run}.toml"),
        "--json",
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
    let p = dir.join(format!("run{run}.json"));
    std::fs::write(&p, &o.stdout).unwrap();
    p
}

#[test]
fn simulate_json_contract_and_thesis_run1() {
    let dir = tempfile::tempdir().unwrap();
    let init = backward_json(dir.path(), 1);
    let csv = dir.path().join("e.csv");
    let o = dogfight(&[
        "simulate",
        "--initial",
        init.to_str().unwrap(),
        "--pursuer",
        "pseudo",
        "--evader",
        "pseudo",
        "--json",
        "--csv",
        csv.to_str().unwrap(),
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
    let v: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
    assert_eq!(v["outcome"], "captured");
    // Thesis Value 10.0 s for Run 1 (Ch. VII); expected within 0.1 s.
    let tc = v["capture_time"].as_f64().unwrap();
    assert!((tc - 10.0).abs() < 0.1, "capture at {tc}");
    assert_eq!(v["min_range"].as_f64().unwrap(), 5000.0);
    assert!((v["min_range_time"].as_f64().unwrap() - tc).abs() < 1e-12);
    // CSV: one row per update, with every quartic root.
    let text = std::fs::read_to_string(&csv).unwrap();
    let header: Vec<&str> = text.lines().next().unwrap().split(',').collect();
    for col in [
        "t",
        "p_cl",
        "e_mu",
        "range",
        "p_time_to_go",
        "p_root1",
        "e_root4",
    ] {
        assert!(header.contains(&col), "missing {col}");
    }
    let rows = text.lines().count() - 1;
    assert_eq!(rows, (tc / 0.01).ceil() as usize);
}

#[test]
fn open_loop_replay_from_backward_json() {
    let dir = tempfile::tempdir().unwrap();
    let init = backward_json(dir.path(), 4);
    let o = dogfight(&[
        "simulate",
        "--initial",
        init.to_str().unwrap(),
        "--pursuer",
        "open-loop",
        "--evader",
        "open-loop",
        "--json",
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
    let v: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
    let tc = v["capture_time"].as_f64().unwrap();
    assert!((tc - 10.0).abs() < 1e-3, "replay captured at {tc}");
}

#[test]
fn toml_initial_state_runs() {
    let o = dogfight(&["simulate", "--initial", "examples/head_on.toml", "--json"]);
    assert!(o.status.success(), "{}", stderr(&o));
    let v: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
    assert!(["captured", "escaped", "timeout"].contains(&v["outcome"].as_str().unwrap()));
}

#[test]
fn simulate_bad_input() {
    let dir = tempfile::tempdir().unwrap();
    let init = backward_json(dir.path(), 1);
    let i = init.to_str().unwrap();
    assert_bad_input(
        &[
            "simulate",
            "--initial",
            i,
            "--pursuer",
            "warp",
            "--evader",
            "pseudo",
        ],
        "unknown strategy",
    );
    assert_bad_input(
        &[
            "simulate",
            "--initial",
            i,
            "--pursuer",
            "vectogram",
            "--evader",
            "pseudo",
        ],
        "does not fit the standard model",
    );
    assert_bad_input(
        &[
            "simulate",
            "--initial",
            i,
            "--pursuer",
            "pseudo",
            "--evader",
            "pseudo",
            "--dt",
            "0",
        ],
        "dt",
    );
    assert_bad_input(
        &[
            "simulate",
            "--initial",
            i,
            "--pursuer",
            "pseudo",
            "--evader",
            "pseudo",
            "--dt",
            "-0.1",
        ],
        "dt",
    );
    assert_bad_input(
        &[
            "simulate",
            "--initial",
            i,
            "--pursuer",
            "pseudo",
            "--evader",
            "pseudo",
            "--dt",
            "nan",
        ],
        "dt",
    );
    assert_bad_input(
        &[
            "simulate",
            "--initial",
            i,
            "--pursuer",
            "pseudo",
            "--evader",
            "pseudo",
            "--max-time",
            "inf",
        ],
        "max_time",
    );
    assert_bad_input(
        &["simulate", "--initial", i, "--evader", "pseudo"],
        "pursuer",
    );
    // Files that are not initial states.
    let bad = dir.path().join("bad.json");
    std::fs::write(&bad, "{\"start\": {\"pursuer\": {\"x\": 1}}}").unwrap();
    assert_bad_input(
        &[
            "simulate",
            "--initial",
            bad.to_str().unwrap(),
            "--pursuer",
            "pseudo",
            "--evader",
            "pseudo",
        ],
        "start.pursuer.y",
    );
    std::fs::write(&bad, "{not json").unwrap();
    assert_bad_input(
        &[
            "simulate",
            "--initial",
            bad.to_str().unwrap(),
            "--pursuer",
            "pseudo",
            "--evader",
            "pseudo",
        ],
        "bad.json",
    );
    let toml = dir.path().join("v.toml");
    std::fs::write(
        &toml,
        "[initial.pursuer]\nx=0\ny=0\nz=0\nv=1000\ngamma=1.6\nchi=0\n[initial.evader]\nx=9000\ny=0\nz=0\nv=900\ngamma=0\nchi=0\n",
    )
    .unwrap();
    assert_bad_input(
        &[
            "simulate",
            "--initial",
            toml.to_str().unwrap(),
            "--pursuer",
            "pseudo",
            "--evader",
            "pseudo",
        ],
        "pursuer.gamma",
    );
    std::fs::write(&toml, "[initial.pursuer]\nx=0\n").unwrap();
    assert_bad_input(
        &[
            "simulate",
            "--initial",
            toml.to_str().unwrap(),
            "--pursuer",
            "pseudo",
            "--evader",
            "pseudo",
        ],
        "v.toml",
    );
}

#[test]
fn reproduce_writes_report_and_results() {
    let dir = tempfile::tempdir().unwrap();
    let acmi = dir.path().join("ch7.acmi");
    let o = dogfight(&[
        "reproduce",
        "--out",
        dir.path().to_str().unwrap(),
        "--acmi",
        acmi.to_str().unwrap(),
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
    // The report's content is tested on the study values (dogfight-io tests/report.rs,
    // dogfight-core tests/study); here the files and their fields.
    let report = std::fs::read_to_string(dir.path().join("report.md")).unwrap();
    assert!(report.starts_with("# Chapter VII reproduced"));
    // The engagement envelope at the Runs' speeds: its section, table and figures.
    assert!(report.contains("## Engagement envelope at the Runs' speeds"));
    let env: serde_json::Value = serde_json::from_str(
        &std::fs::read_to_string(dir.path().join("envelope/summary.json")).unwrap(),
    )
    .unwrap();
    assert_eq!(env["grid"]["cells"], 441);
    for f in [
        "envelope.csv",
        "envelope.svg",
        "envelope_vectogram_difference.svg",
    ] {
        assert!(dir.path().join("envelope").join(f).is_file(), "{f}");
    }
    // stdout: a short summary, not the report
    let out = String::from_utf8_lossy(&o.stdout);
    assert!(out.lines().count() < 20 && out.contains("Run 4"), "{out}");
    let v: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(dir.path().join("results.json")).unwrap())
            .unwrap();
    let runs = v["runs"].as_array().unwrap();
    assert_eq!(runs.len(), 4);
    for run in runs {
        assert_eq!(run["forward"].as_array().unwrap().len(), 3);
        assert!(run["open_loop_evader_cl_start"].is_f64());
    }
    let o: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(dir.path().join("optimal.json")).unwrap())
            .unwrap();
    assert_eq!(o["runs"].as_array().unwrap().len(), 4);
    assert_eq!(o["random"]["starts"], 300);
    assert!(dir.path().join("kind/case1/classification.csv").exists());
    assert!(dir.path().join("kind/runs_overlay.svg").exists());
    assert!(dir.path().join("forward/run3_pseudo.csv").exists());
    assert!(dir.path().join("backward/run2_vectogram.csv").exists());
    // Every figure of Appendix C (Figs 3-30), as SVG and PNG, named after the thesis's figure,
    // listed in index.html with its caption and inlined there.
    let figs: Vec<String> = std::fs::read_dir(dir.path().join("figures"))
        .unwrap()
        .map(|e| e.unwrap().file_name().into_string().unwrap())
        .collect();
    let index = std::fs::read_to_string(dir.path().join("index.html")).unwrap();
    for n in 3..=30 {
        let prefix = format!("fig{n:02}_");
        for ext in ["svg", "png"] {
            assert!(
                figs.iter()
                    .any(|f| f.starts_with(&prefix) && f.ends_with(ext)),
                "figure {n} .{ext} missing"
            );
        }
        assert!(
            index.contains(&format!("<figure id=\"fig{n}\">")),
            "figure {n} not in index.html"
        );
        assert!(
            index.contains(&format!("Figure {n}. ")),
            "caption {n} not in index.html"
        );
    }
    assert_eq!(index.matches("<svg").count(), 28);
    // The Tacview recording holds the four pseudo-vs-pseudo engagements, each pair named
    // and coloured, each capture a bookmark at the capture time of results.json.
    let text = std::fs::read_to_string(&acmi).unwrap();
    assert!(text.starts_with("FileType=text/acmi/tacview\nFileVersion=2.2\n"));
    for (k, run) in runs.iter().enumerate() {
        for role in ["Pursuer", "Evader"] {
            assert_eq!(
                text.matches(&format!("Name=Run {} {role},", k + 1)).count(),
                1
            );
        }
        match run["forward"][0]["capture_time"].as_f64() {
            Some(tc) => assert!(
                text.contains(&format!("Run {}: capture at {tc:.4} s", k + 1)),
                "run {} capture event",
                k + 1
            ),
            None => assert!(!text.contains(&format!("Run {}: capture", k + 1))),
        }
    }
    assert!(index.contains("<table>"), "report tables rendered");
    assert!(index.contains(
        "Pseudo Controls with Standard Dynamics, Real Space, Run 4. Capture takes 10.1 secs"
    ));
    let png = std::fs::read(
        dir.path().join("figures").join(
            figs.iter()
                .find(|f| f.starts_with("fig30_") && f.ends_with("png"))
                .unwrap(),
        ),
    )
    .unwrap();
    assert_eq!(&png[1..4], b"PNG");
}

#[test]
fn escape_law_keeps_clear_of_the_sphere_from_the_escape_region() {
    use dogfight_core::kind::escape::capture_margin;
    use dogfight_core::kind::{classify_class, reduce, KindParams};
    // Vectogram model, the evader's force the larger (D = -20 ft/s^2), closing fast on a
    // crossing course from 15,000 ft: a start of the escape region (no valid root of 6-95;
    // capture margin G < 0), from which the escape law must keep the range above R + |G|
    // against any pursuer (docs/GAME_OF_KIND.md) while the range first closes.
    let (fp, fe) = (160.0, 180.0);
    let (pv, ev, chi) = (1000.0f64, 1100.0f64, 2.5f64);
    let r = [12_000.0, 9_000.0, 0.0];
    let v = [ev * chi.cos() - pv, ev * chi.sin(), 0.0];
    let p = KindParams::from_forces(5000.0, fp, fe).unwrap();
    let s = reduce(r, v);
    assert!(
        !classify_class(&p, &s).captured(),
        "the start is in the escape region"
    );
    let g = capture_margin(&p, &s);
    assert!(g < 0.0, "G = {g}");
    let dir = tempfile::tempdir().unwrap();
    let toml = dir.path().join("escape.toml");
    std::fs::write(
        &toml,
        format!(
            "model = \"vectogram\"\nmax_time = 30.0\n[pursuer]\nforce = {fp}\n[evader]\nforce = {fe}\n\
             [initial.pursuer]\nx = 0.0\ny = 0.0\nz = 0.0\nv = {pv}\ngamma = 0.0\nchi = 0.0\n\
             [initial.evader]\nx = {}\ny = {}\nz = 0.0\nv = {ev}\ngamma = 0.0\nchi = {chi}\n",
            r[0], r[1]
        ),
    )
    .unwrap();
    for pursuer in ["vectogram", "pure-pursuit"] {
        let o = dogfight(&[
            "simulate",
            "--initial",
            toml.to_str().unwrap(),
            "--pursuer",
            pursuer,
            "--evader",
            "escape",
            "--json",
        ]);
        assert!(o.status.success(), "{}", stderr(&o));
        let v: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
        assert_ne!(v["outcome"], "captured", "{pursuer}: {v}");
        // The range closed for seconds before it opened: the test is not decided at t = 0.
        assert!(v["min_range_time"].as_f64().unwrap() > 2.0, "{v}");
        // The game of kind's guarantee: the range never drops below R + |G|.
        let min = v["min_range"].as_f64().unwrap();
        assert!(
            min >= 5000.0 + g.abs() - 1.0,
            "{pursuer}: min range {min}, R + |G| = {}",
            5000.0 + g.abs()
        );
    }
}

/// The rows of a CSV as header-keyed maps.
fn csv_rows(text: &str) -> Vec<std::collections::HashMap<String, String>> {
    let mut lines = text.lines();
    let header: Vec<&str> = lines.next().unwrap().split(',').collect();
    lines
        .map(|l| {
            header
                .iter()
                .zip(l.split(','))
                .map(|(h, v)| (h.to_string(), v.to_string()))
                .collect()
        })
        .collect()
}

#[test]
fn fallbacks_reach_the_json_the_csv_and_the_summary() {
    let dir = tempfile::tempdir().unwrap();
    let mut seen_fallback = false;
    for run in [1, 2] {
        let init = backward_json(dir.path(), run);
        let csv = dir.path().join(format!("e{run}.csv"));
        let plain = dir.path().join(format!("p{run}.csv"));
        let args = [
            "simulate",
            "--initial",
            init.to_str().unwrap(),
            "--pursuer",
            "pseudo-valid",
            "--evader",
            "pseudo-valid",
        ];
        let mut with_json = args.to_vec();
        with_json.extend([
            "--json",
            "--csv",
            csv.to_str().unwrap(),
            "--fallback-columns",
        ]);
        let o = dogfight(&with_json);
        assert!(o.status.success(), "{}", stderr(&o));
        let v: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
        let text = std::fs::read_to_string(&csv).unwrap();
        let rows = csv_rows(&text);
        let mut summary = args.to_vec();
        summary.extend(["--csv", plain.to_str().unwrap()]);
        let o = dogfight(&summary);
        let line = String::from_utf8(o.stdout).unwrap();
        // Without --fallback-columns the CSV is the same minus the two last columns.
        let stripped: Vec<String> = text
            .lines()
            .map(|l| l.rsplitn(3, ',').last().unwrap().to_string())
            .collect();
        let plain = std::fs::read_to_string(&plain).unwrap();
        assert_eq!(plain.lines().collect::<Vec<_>>(), stripped);
        assert!(text
            .lines()
            .next()
            .unwrap()
            .ends_with(",p_fallback,e_fallback"));
        for (who, p) in [("pursuer", "p"), ("evader", "e")] {
            let f = &v["fallbacks"][who];
            let n = f["updates"].as_u64().unwrap() as usize;
            let fell: Vec<_> = rows
                .iter()
                .filter(|r| r[&format!("{p}_fallback")] == "1")
                .collect();
            assert_eq!(fell.len(), n, "run {run} {who}");
            assert!(rows
                .iter()
                .all(|r| ["0", "1"].contains(&r[&format!("{p}_fallback")].as_str())));
            if n == 0 {
                assert!(f["first"].is_null());
                assert!(line.contains(&format!("{who} 0")), "{line}");
                continue;
            }
            seen_fallback = true;
            let first: f64 = fell[0]["t"].parse().unwrap();
            assert_eq!(f["first"].as_f64().unwrap(), first);
            assert!(
                line.contains(&format!("{who} {n} updates from {first:.4} s")),
                "{line}"
            );
            // The pseudo law under the validity rule falls back exactly where (6-95) has no
            // valid time-to-go.
            for r in &fell {
                assert_eq!(
                    r[&format!("{p}_time_to_go")],
                    "",
                    "run {run} {who} t = {}",
                    r["t"]
                );
            }
        }
    }
    assert!(
        seen_fallback,
        "Run 2's escape uses the pseudo-valid law's fallback"
    );
}

#[test]
fn run_2_pseudo_as_printed_records_the_smallest_positive_root() {
    // simulate --pursuer pseudo --evader pseudo from Run 2's 10 s start follows the printed
    // law: at every update each player's time-to-go (a CSV column) is the smallest positive
    // root of (6-95) among the roots the CSV records, valid or not; at the start that is the
    // evader's ~50 s (C_Lmax = 0.75), a root with R + D tau^2/2 < 0 that pseudo-valid skips.
    let dir = tempfile::tempdir().unwrap();
    let init = backward_json(dir.path(), 2);
    let mut first_tau = Vec::new();
    for law in ["pseudo", "pseudo-valid"] {
        let csv = dir.path().join(format!("{law}.csv"));
        let o = dogfight(&[
            "simulate",
            "--initial",
            init.to_str().unwrap(),
            "--pursuer",
            law,
            "--evader",
            law,
            "--csv",
            csv.to_str().unwrap(),
            "--fallback-columns",
        ]);
        assert!(o.status.success(), "{}", stderr(&o));
        let rows = csv_rows(&std::fs::read_to_string(&csv).unwrap());
        for r in &rows {
            for p in ["p", "e"] {
                let roots: Vec<f64> = (1..=4)
                    .filter_map(|k| r[&format!("{p}_root{k}")].parse().ok())
                    .collect();
                let smallest = roots.iter().copied().find(|&t| t > 0.0);
                let tau: Option<f64> = r[&format!("{p}_time_to_go")].parse().ok();
                if law == "pseudo" {
                    assert_eq!(tau, smallest, "{p} at t = {}", r["t"]);
                    assert_eq!(r[&format!("{p}_fallback")], "0");
                } else if let Some(t) = tau {
                    assert!(roots.contains(&t), "{p} at t = {}", r["t"]);
                }
            }
        }
        first_tau.push(rows[0]["e_time_to_go"].parse::<f64>().ok());
    }
    let tau = first_tau[0].expect("the printed law has a time-to-go at the start");
    assert!((45.0..55.0).contains(&tau), "{tau}");
    assert_eq!(first_tau[1], None, "pseudo-valid skips it");
}

#[test]
fn simulate_help_lists_every_law_and_the_defaults() {
    let o = dogfight(&["simulate", "--help"]);
    assert!(o.status.success());
    let help = String::from_utf8(o.stdout).unwrap();
    for e in dogfight_core::registry::STRATEGIES {
        assert!(help.contains(e.name), "--help lacks {}", e.name);
    }
    let d = dogfight_core::solve::engage::EngageOptions::default();
    assert!(help.contains(&format!("else {})", d.dt)), "{help}");
    assert!(help.contains(&format!("else {})", d.max_time)), "{help}");
}
