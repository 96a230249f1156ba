//! `dogfight capture-region`: the files it writes agree with the core's game of kind (the
//! science itself is tested on the study values, dogfight-core tests/study/capture_region.rs),
//! and bad input is one line with exit code 2.

mod common;

use common::{assert_bad_input, dogfight, stderr};
use dogfight_core::kind::{capture_margin, classify, KindParams, Reduced};

fn run(args: &[&str]) -> (tempfile::TempDir, serde_json::Value) {
    let dir = tempfile::tempdir().unwrap();
    let mut a = vec!["capture-region", "--out", dir.path().to_str().unwrap()];
    a.extend_from_slice(args);
    let o = dogfight(&a);
    assert!(o.status.success(), "{a:?}: {}", stderr(&o));
    let summary: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(dir.path().join("summary.json")).unwrap())
            .unwrap();
    (dir, summary)
}

#[test]
fn slower_pursuer_files_agree_with_the_core() {
    let (dir, summary) = run(&[
        "--ratio",
        "0.9",
        "--grid",
        "8000:16000:2,-2500:500:31,0:2000:21",
        "--verify",
        "1",
        "--offsets",
        "1",
        "--no-png",
    ]);
    let fe = 181.5;
    let p = KindParams::from_forces(5000.0, 0.9 * fe, fe).unwrap();
    assert!((summary["d"].as_f64().unwrap() - p.d).abs() < 1e-9);
    // classification.csv: every start, classes and margins as the core says
    let csv = std::fs::read_to_string(dir.path().join("classification.csv")).unwrap();
    let mut lines = csv.lines();
    let header: Vec<&str> = lines.next().unwrap().split(',').collect();
    assert_eq!(&header[..4], &["rho", "v_r", "v_t", "class"]);
    let rows: Vec<Vec<&str>> = lines.map(|l| l.split(',').collect()).collect();
    assert_eq!(rows.len(), 2 * 31 * 21);
    let mut counts = std::collections::BTreeMap::<&str, u64>::new();
    for r in &rows {
        let s = Reduced::new(
            r[0].parse().unwrap(),
            r[1].parse().unwrap(),
            r[2].parse().unwrap(),
        );
        let c = classify(&p, &s);
        assert_eq!(r[3], c.class.name(), "{r:?}");
        let margin: f64 = r[6].parse().unwrap();
        assert!((margin - capture_margin(&p, &s)).abs() <= 1e-9 * 5000.0);
        *counts.entry(r[3]).or_default() += 1;
    }
    for (class, n) in &counts {
        assert_eq!(summary["counts"][class], *n, "{class}");
    }
    // surfaces.csv: the barrier's points
    let surf = std::fs::read_to_string(dir.path().join("surfaces.csv")).unwrap();
    assert!(surf.starts_with("rho,tau,v_r,v_t,surface,other_root\n"));
    assert!(surf
        .lines()
        .skip(1)
        .all(|l| l.split(',').nth(4) == Some("barrier")));
    assert!(surf.lines().count() > 100);
    // play verification
    let v = &summary["verify"];
    assert!(v["checks"].as_u64().unwrap() >= 4);
    assert!(v["passed"].is_u64() && v["least_clearance_over_margin"].is_f64());
    let verify = std::fs::read_to_string(dir.path().join("verify.csv")).unwrap();
    // five opponents per start
    assert_eq!(
        verify.lines().count() - 1,
        5 * v["checks"].as_u64().unwrap() as usize
    );
    // the pictures: both classes drawn, and the barrier
    let svg = std::fs::read_to_string(dir.path().join("slice_rho_8000.svg")).unwrap();
    assert!(svg.contains("class=\"cell c1\"") && svg.contains("class=\"cell c3\""));
    assert!(svg.contains("class=\"line barrier\""));
    let overlay = std::fs::read_to_string(dir.path().join("runs_overlay.svg")).unwrap();
    assert!(overlay.contains("Run 2 path") && overlay.contains("Run 3 path"));
}

#[test]
fn faster_pursuer_files_and_the_jump_lines() {
    let (dir, summary) = run(&[
        "--run",
        "3",
        "--grid",
        "9000,-2500:500:41,0:2500:26",
        "--verify",
        "1",
        "--offsets",
        "1",
    ]);
    assert_eq!(summary["d"].as_f64().unwrap(), 216.0 - 181.5);
    let total: u64 = ["inside", "escape", "one", "two", "three", "undefined"]
        .iter()
        .map(|c| summary["counts"][c].as_u64().unwrap())
        .sum();
    assert_eq!(total, 41 * 26);
    assert!(dir.path().join("slice_rho_9000.png").exists());
    let svg = std::fs::read_to_string(dir.path().join("surfaces.svg")).unwrap();
    assert!(svg.contains("class=\"line jump, rho = 9000\""));
    // Run 2's pseudo-law time-to-go jumps where the path crosses the surface
    let jumps: Vec<&str> = summary["runs_overlay_jumps"]
        .as_array()
        .unwrap()
        .iter()
        .map(|v| v.as_str().unwrap())
        .collect();
    assert!(
        jumps.iter().any(|j| j.starts_with("Run 2: at t =")),
        "{jumps:?}"
    );
}

#[test]
fn bad_input_is_one_line_exit_2() {
    let out = ["--out", "/tmp/dogfight-capture-region-never"];
    let with = |extra: &[&'static str]| {
        let mut a = vec!["capture-region"];
        a.extend_from_slice(extra);
        a.extend_from_slice(&out);
        a
    };
    assert_bad_input(&with(&["--fp", "0", "--fe", "100"]), "fp");
    assert_bad_input(&with(&["--fp", "100", "--fe", "-3"]), "fe");
    assert_bad_input(&with(&["--fp", "nan", "--fe", "100"]), "fp");
    assert_bad_input(&with(&["--fp", "inf", "--fe", "100"]), "fp");
    assert_bad_input(&with(&["--ratio", "-1"]), "--ratio");
    assert_bad_input(&with(&["--run", "7"]), "--run");
    assert_bad_input(&with(&[]), "forces: give --fp F --fe F");
    assert_bad_input(&with(&["--fp", "100", "--ratio", "2"]), "exactly one");
    assert_bad_input(
        &with(&["--run", "1", "--grid", "9000:6000:5,-1000:0:5,0:100:5"]),
        "grid.rho",
    );
    assert_bad_input(
        &with(&["--run", "1", "--grid", "6000:9000:5,-1000:0:0,0:100:5"]),
        "grid.vr",
    );
    assert_bad_input(
        &with(&["--run", "1", "--grid", "6000:9000:5,-1000:0:5,-5:100:5"]),
        "grid.vt",
    );
    assert_bad_input(&with(&["--run", "1", "--grid", "6000:9000:5"]), "--grid");
    assert_bad_input(
        &with(&["--run", "1", "--grid", "6000:9000:5,a:0:5,0:100:5"]),
        "grid.vr",
    );
    assert_bad_input(&with(&["--run", "1", "--radius", "0"]), "capture_radius");
    assert_bad_input(&with(&["--run", "1", "--dt", "0"]), "--dt");
    assert_bad_input(&with(&["--run", "1", "--offsets", "0"]), "--offsets");
}
