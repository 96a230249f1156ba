//! `dogfight envelope`: the files it writes agree with each other and with the class rules,
//! do not depend on --threads, and bad input is one line with exit code 2. (The science is
//! tested on the library values, dogfight-core tests/envelope.rs.)

mod common;

use common::{assert_bad_input, dogfight, stderr};

const SCENARIO: &str = r#"
[pursuer]
k_t = 20.0
cl_max = 1.0
[envelope]
pursuer = { v = 1000.0, gamma = 0.0 }
evader = { v = 900.0, gamma = 0.0, chi = 2.5, dz = 500.0 }
x = { min = 6000.0, max = 18000.0, n = 4 }
y = { min = -6000.0, max = 6000.0, n = 3 }
max_time = 20.0
laws = ["pseudo"]
play_optimal = false
seed_stride = 3
verify_samples = 3
verify_plays = false
"#;

fn run(dir: &std::path::Path, scenario: &str, threads: &str, out: &str) -> String {
    let path = dir.join("scenario.toml");
    std::fs::write(&path, scenario).unwrap();
    let out = dir.join(out);
    let args = [
        "envelope",
        "--scenario",
        path.to_str().unwrap(),
        "--out",
        out.to_str().unwrap(),
        "--threads",
        threads,
    ];
    let o = dogfight(&args);
    assert!(o.status.success(), "{args:?}: {}", stderr(&o));
    out.to_str().unwrap().to_string()
}

#[test]
fn files_agree_and_do_not_depend_on_threads() {
    let dir = tempfile::tempdir().unwrap();
    let one = run(dir.path(), SCENARIO, "1", "one");
    let two = run(dir.path(), SCENARIO, "2", "two");
    let read = |d: &str, f: &str| std::fs::read_to_string(format!("{d}/{f}")).unwrap();
    let csv = read(&one, "envelope.csv");
    assert_eq!(csv, read(&two, "envelope.csv"));
    assert_eq!(read(&one, "envelope.svg"), read(&two, "envelope.svg"));
    let mut lines = csv.lines();
    let header: Vec<&str> = lines.next().unwrap().split(',').collect();
    assert_eq!(
        header[..13],
        ["x", "y", "class", "value", "folds", "s1", "s2", "s3", "s4", "s5", "s6", "s7", "method"]
    );
    assert!(header.contains(&"law_pseudo") && header.contains(&"vectogram"));
    let rows: Vec<Vec<&str>> = lines.map(|l| l.split(',').collect()).collect();
    assert_eq!(rows.len(), 12);
    let summary: serde_json::Value = serde_json::from_str(&read(&one, "summary.json")).unwrap();
    let mut total = 0;
    for (class, v) in summary["classes"].as_object().unwrap() {
        let n = rows.iter().filter(|r| r[2] == class).count();
        assert_eq!(v["count"].as_u64().unwrap() as usize, n, "{class}");
        total += n;
    }
    assert_eq!(total, 12);
    for r in &rows {
        let value: Option<f64> = r[3].parse().ok();
        match r[2] {
            "captured" => assert!(value.unwrap() <= 20.0 && r[4] == "0"),
            "late" => assert!(value.unwrap() > 20.0),
            _ => assert!(value.is_none()),
        }
    }
    assert!(rows.iter().any(|r| r[2] == "captured"));
    let v = &summary["verification"];
    assert_eq!(v["samples"], 3);
    assert_eq!(v["landed_within_tol"], 3);
    assert_eq!(v["cold_same"], 3);
    assert!(summary["timings"]["value_seconds"].as_f64().is_some());
    assert!(read(&one, "envelope.svg").contains("capture boundary"));
    let png = std::fs::read(format!("{one}/envelope.png")).unwrap();
    assert_eq!(&png[1..4], b"PNG");
}

#[test]
fn bad_input_is_one_line() {
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("bad.toml");
    let out = dir.path().join("out");
    let args = |p: &std::path::Path| {
        vec![
            "envelope".to_string(),
            "--scenario".to_string(),
            p.to_str().unwrap().to_string(),
            "--out".to_string(),
            out.to_str().unwrap().to_string(),
        ]
    };
    let check = |text: &str, needle: &str| {
        std::fs::write(&path, text).unwrap();
        let a = args(&path);
        let a: Vec<&str> = a.iter().map(String::as_str).collect();
        assert_bad_input(&a, needle);
    };
    check(
        &SCENARIO.replace("max_time = 20.0", "max_time = 20.0\nbogus = 1"),
        "bogus",
    );
    check(&SCENARIO.replace("n = 4", "n = 2000"), "envelope.x.n");
    check(
        &SCENARIO.replace("[\"pseudo\"]", "[\"nope\"]"),
        "envelope.laws[0]",
    );
    check(
        &SCENARIO.replace("v = 900.0", "v = -900.0"),
        "envelope.evader.v",
    );
    std::fs::write(&path, SCENARIO).unwrap();
    let mut a = args(&path);
    a.extend(["--threads".to_string(), "0".to_string()]);
    let a: Vec<&str> = a.iter().map(String::as_str).collect();
    assert_bad_input(&a, "--threads");
    assert!(!out.exists(), "nothing is written on bad input");
}
