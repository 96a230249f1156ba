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

fn envelope(args: &[&str]) -> std::process::Output {
    let mut a = vec!["envelope"];
    a.extend_from_slice(args);
    dogfight(&a)
}

/// summary.json without its timings (the only part that depends on the machine).
fn summary_of(dir: &std::path::Path) -> serde_json::Value {
    let text = std::fs::read_to_string(dir.join("summary.json")).unwrap();
    let mut v: serde_json::Value = serde_json::from_str(&text).unwrap();
    v.as_object_mut().unwrap().remove("timings");
    v
}

#[test]
fn shards_and_resumption_give_the_bytes_of_one_run() {
    let dir = tempfile::tempdir().unwrap();
    let whole = std::path::PathBuf::from(run(dir.path(), SCENARIO, "2", "whole"));
    let scenario = dir.path().join("scenario.toml");
    let sc = scenario.to_str().unwrap();
    let csv = std::fs::read(whole.join("envelope.csv")).unwrap();
    // Three shards, finished in a shuffled order, with different thread counts: only the
    // run that completes the last one writes the outputs.
    let parts = dir.path().join("parts");
    let p = parts.to_str().unwrap();
    for (shard, threads) in [("2/3", "1"), ("0/3", "2"), ("1/3", "1")] {
        assert!(!parts.join("envelope.csv").exists());
        let o = envelope(&[
            "--scenario",
            sc,
            "--out",
            p,
            "--shard",
            shard,
            "--threads",
            threads,
        ]);
        assert!(o.status.success(), "{shard}: {}", stderr(&o));
    }
    assert_eq!(std::fs::read(parts.join("envelope.csv")).unwrap(), csv);
    assert_eq!(summary_of(&parts), summary_of(&whole));
    // Finished work is not overwritten without --resume.
    let o = envelope(&["--scenario", sc, "--out", p, "--shard", "1/3"]);
    assert_eq!(o.status.code(), Some(2), "{}", stderr(&o));
    assert!(stderr(&o).contains("--resume"), "{}", stderr(&o));
    // A journal cut inside a row (as by kill -9) and marked unfinished: --resume keeps
    // the whole rows, computes the rest and gives the same files.
    let cut = dir.path().join("cut");
    std::fs::create_dir(&cut).unwrap();
    let journal = std::fs::read_to_string(whole.join("plays.csv")).unwrap();
    let keep = journal
        .lines()
        .take(6)
        .map(|l| format!("{l}\n"))
        .collect::<String>();
    let partial = &journal[keep.len()..keep.len() + 20];
    std::fs::write(cut.join("plays.csv"), format!("{keep}{partial}")).unwrap();
    let meta = std::fs::read_to_string(whole.join("plays.csv.meta.json")).unwrap();
    let meta = meta.replace("\"complete\": true", "\"complete\": false");
    std::fs::write(cut.join("plays.csv.meta.json"), meta).unwrap();
    let c = cut.to_str().unwrap();
    let o = envelope(&["--scenario", sc, "--out", c, "--resume", "--threads", "1"]);
    assert!(o.status.success(), "{}", stderr(&o));
    assert_eq!(
        std::fs::read(cut.join("plays.csv")).unwrap(),
        journal.as_bytes()
    );
    assert_eq!(std::fs::read(cut.join("envelope.csv")).unwrap(), csv);
    assert_eq!(summary_of(&cut), summary_of(&whole));
    // --resume of another envelope's journal is refused, naming what differs.
    std::fs::write(
        &scenario,
        SCENARIO.replace("max_time = 20.0", "max_time = 21.0"),
    )
    .unwrap();
    let o = envelope(&["--scenario", sc, "--out", c, "--resume"]);
    assert_eq!(o.status.code(), Some(2), "{}", stderr(&o));
    assert!(stderr(&o).contains("cannot resume"), "{}", stderr(&o));
}

#[test]
fn kill_9_then_resume_loses_nothing() {
    let dir = tempfile::tempdir().unwrap();
    let whole = std::path::PathBuf::from(run(dir.path(), SCENARIO, "1", "whole"));
    let sc = dir.path().join("scenario.toml");
    let out = dir.path().join("killed");
    let mut child = std::process::Command::new(env!("CARGO_BIN_EXE_dogfight"))
        .args([
            "envelope",
            "--scenario",
            sc.to_str().unwrap(),
            "--threads",
            "1",
        ])
        .arg("--out")
        .arg(&out)
        .stdout(std::process::Stdio::null())
        .stderr(std::process::Stdio::null())
        .spawn()
        .unwrap();
    // Killed once the journal holds a row (or whenever the run ends first): either way
    // --resume must finish with the same files.
    let journal = out.join("plays.csv");
    while child.try_wait().unwrap().is_none()
        && std::fs::read_to_string(&journal).map_or(0, |t| t.lines().count()) < 3
    {
        std::thread::sleep(std::time::Duration::from_millis(5));
    }
    let _ = child.kill();
    let _ = child.wait();
    let o = envelope(&[
        "--scenario",
        sc.to_str().unwrap(),
        "--resume",
        "--out",
        out.to_str().unwrap(),
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
    for f in ["envelope.csv", "plays.csv", "envelope.svg"] {
        assert_eq!(
            std::fs::read(out.join(f)).unwrap(),
            std::fs::read(whole.join(f)).unwrap(),
            "{f}"
        );
    }
}

#[test]
fn a_progress_bar_is_drawn_on_a_terminal_only() {
    let found = std::process::Command::new("script")
        .arg("--version")
        .output();
    assert!(
        found.is_ok_and(|o| o.status.success()),
        "this test needs script(1) from util-linux (Debian: bsdutils) for a pseudo-terminal"
    );
    let dir = tempfile::tempdir().unwrap();
    let plain = std::path::PathBuf::from(run(dir.path(), SCENARIO, "1", "plain"));
    let out = dir.path().join("tty");
    let cmd = format!(
        "{} envelope --scenario {} --threads 1 --out {}",
        env!("CARGO_BIN_EXE_dogfight"),
        dir.path().join("scenario.toml").display(),
        out.display()
    );
    let o = std::process::Command::new("script")
        .args(["-qec", &cmd, "/dev/null"])
        .output()
        .unwrap();
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let shown = String::from_utf8_lossy(&o.stdout);
    assert!(
        shown.contains("/12 cells") && shown.contains("ETA"),
        "{shown}"
    );
    // Not on a pipe, and the files are the same.
    let quiet = envelope(&[
        "--scenario",
        dir.path().join("scenario.toml").to_str().unwrap(),
        "--out",
        dir.path().join("pipe").to_str().unwrap(),
    ]);
    assert!(!stderr(&quiet).contains("cells"), "{}", stderr(&quiet));
    assert_eq!(
        std::fs::read(out.join("envelope.csv")).unwrap(),
        std::fs::read(plain.join("envelope.csv")).unwrap()
    );
}
