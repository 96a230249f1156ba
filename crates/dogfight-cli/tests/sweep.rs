//! `dogfight sweep`: determinism over threads and shards, agreement with single runs,
//! resumption after `kill -9`, the engagement summary, and bad input.

mod common;

use std::path::Path;
use std::process::{Command, Stdio};
use std::time::{Duration, Instant};

use common::{assert_bad_input, dogfight, stderr, workspace};

fn run_ok(args: &[&str]) -> std::process::Output {
    let o = dogfight(args);
    assert!(o.status.success(), "{args:?}: {}", stderr(&o));
    o
}

fn read(p: &Path) -> String {
    std::fs::read_to_string(p).unwrap()
}

/// The rows of a CSV as header-keyed maps.
fn rows(text: &str) -> Vec<std::collections::HashMap<String, String>> {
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
fn backward_rows_do_not_depend_on_threads_or_shards() {
    let dir = tempfile::tempdir().unwrap();
    let p = |n: &str| dir.path().join(n).to_str().unwrap().to_string();
    let base = [
        "sweep",
        "backward",
        "--random",
        "300",
        "--seed",
        "11",
        "--duration",
        "6",
    ];
    let with = |extra: &[&str]| -> Vec<String> {
        base.iter().chain(extra).map(|s| s.to_string()).collect()
    };
    let go = |extra: &[&str]| {
        let a = with(extra);
        let a: Vec<&str> = a.iter().map(String::as_str).collect();
        let o = run_ok(&a);
        // Not a terminal: no progress bar, one closing line.
        assert_eq!(stderr(&o).trim_end().lines().count(), 1, "{}", stderr(&o));
    };
    go(&["--threads", "1", "--out", &p("t1.csv")]);
    go(&["--threads", "2", "--out", &p("t2.csv")]);
    for i in 0..3 {
        go(&[
            "--shard",
            &format!("{i}/3"),
            "--out",
            &p(&format!("s{i}.csv")),
        ]);
    }
    let t1 = read(dir.path().join("t1.csv").as_path());
    assert_eq!(t1, read(dir.path().join("t2.csv").as_path()));
    // Shards concatenated (headers dropped after the first) are the whole sweep.
    let mut merged = String::new();
    for i in 0..3 {
        let s = read(dir.path().join(format!("s{i}.csv")).as_path());
        let body = if i == 0 {
            &s[..]
        } else {
            &s[s.find('\n').unwrap() + 1..]
        };
        merged.push_str(body);
    }
    assert_eq!(merged, t1);
    // Rows in index order; every stop reason a known one; the usable part respected.
    let r = rows(&t1);
    assert_eq!(r.len(), 300);
    for (i, row) in r.iter().enumerate() {
        assert_eq!(row["index"], i.to_string());
        assert!(
            [
                "completed",
                "entered_capture_sphere",
                "max_speed",
                "min_speed",
                "vertical_flight"
            ]
            .contains(&row["stop"].as_str()),
            "{}",
            row["stop"]
        );
        for k in 1..=7 {
            let v: f64 = row[&format!("s{k}")].parse().unwrap();
            let (lo, hi) = match k {
                1 | 5 => (700.0, 1400.0),
                4 | 7 => (-0.5, 0.5),
                _ => (-0.3, 0.3),
            };
            assert!((lo..=hi).contains(&v), "s{k} = {v}");
        }
    }
    // A different seed gives different rows.
    run_ok(&[
        "sweep",
        "backward",
        "--random",
        "300",
        "--seed",
        "12",
        "--duration",
        "6",
        "--out",
        &p("t3.csv"),
    ]);
    assert_ne!(read(dir.path().join("t3.csv").as_path()), t1);
}

#[test]
fn rows_agree_exactly_with_single_runs() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("b.csv");
    run_ok(&[
        "sweep",
        "backward",
        "--grid",
        "s1=2,s4=3,s7=2",
        "--out",
        out.to_str().unwrap(),
    ]);
    let r = rows(&read(&out));
    assert_eq!(r.len(), 12);
    let mut compared = 0;
    for row in r.iter().filter(|r| r["stop"] != "not_usable").take(4) {
        let s: Vec<&str> = (1..=7).map(|k| row[&format!("s{k}")].as_str()).collect();
        let o = run_ok(&[
            "backward",
            "--model",
            "standard",
            "--terminal",
            &s.join(","),
            "--duration",
            "10",
            "--json",
        ]);
        let v: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
        assert_eq!(v["stop"].as_str().unwrap(), row["stop"]);
        assert_eq!(
            v["duration"].as_f64().unwrap(),
            row["duration"].parse::<f64>().unwrap()
        );
        for (p, who) in [("p", "pursuer"), ("e", "evader")] {
            for c in ["x", "y", "z", "v", "gamma", "chi"] {
                let single = v["start"][who][c].as_f64().unwrap();
                let swept: f64 = row[&format!("{p}_{c}")].parse().unwrap();
                assert_eq!(single.to_bits(), swept.to_bits(), "{who}.{c}");
            }
        }
        let h = v["invariants"]["hamiltonian_max_abs"].as_f64().unwrap();
        assert_eq!(h, row["hamiltonian_max_abs"].parse::<f64>().unwrap());
        compared += 1;
    }
    assert!(compared >= 2, "usable grid rows compared: {compared}");

    // Engagements: a row drawn by backward integration replays exactly with `simulate`
    // from `backward --json` of the same S1..S7 and duration.
    let e = dir.path().join("e.csv");
    run_ok(&[
        "sweep",
        "engage",
        "--pursuer",
        "pseudo",
        "--evader",
        "pseudo,pure-pursuit",
        "--random",
        "3",
        "--seed",
        "5",
        "--out",
        e.to_str().unwrap(),
    ]);
    let r = rows(&read(&e));
    assert_eq!(r.len(), 6);
    for row in &r {
        let s: Vec<&str> = (1..=7).map(|k| row[&format!("s{k}")].as_str()).collect();
        let o = run_ok(&[
            "backward",
            "--model",
            "standard",
            "--terminal",
            &s.join(","),
            "--duration",
            &row["minimax_duration"],
            "--json",
        ]);
        let json = dir.path().join("start.json");
        std::fs::write(&json, &o.stdout).unwrap();
        let o = run_ok(&[
            "simulate",
            "--initial",
            json.to_str().unwrap(),
            "--pursuer",
            &row["pursuer"],
            "--evader",
            &row["evader"],
            "--json",
        ]);
        let v: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
        assert_eq!(v["outcome"].as_str().unwrap(), row["outcome"]);
        let mr = v["min_range"].as_f64().unwrap();
        assert_eq!(
            mr.to_bits(),
            row["min_range"].parse::<f64>().unwrap().to_bits()
        );
        match v["capture_time"].as_f64() {
            Some(t) => assert_eq!(t, row["capture_time"].parse::<f64>().unwrap()),
            None => assert_eq!(row["capture_time"], ""),
        }
    }
}

#[test]
fn killed_sweep_resumes_without_loss_or_duplicates() {
    let dir = tempfile::tempdir().unwrap();
    let args = |out: &Path| -> Vec<String> {
        [
            "sweep",
            "backward",
            "--random",
            "6000",
            "--seed",
            "2",
            "--duration",
            "4",
            "--threads",
            "2",
            "--out",
            out.to_str().unwrap(),
        ]
        .map(String::from)
        .to_vec()
    };
    let reference = dir.path().join("ref.csv");
    let a = args(&reference);
    run_ok(&a.iter().map(String::as_str).collect::<Vec<_>>());

    let out = dir.path().join("k.csv");
    let mut child = Command::new(env!("CARGO_BIN_EXE_dogfight"))
        .args(args(&out))
        .current_dir(workspace())
        .stdout(Stdio::null())
        .stderr(Stdio::null())
        .spawn()
        .unwrap();
    // Kill it (SIGKILL: no chance to tidy up) once some rows, not all, are written.
    let t0 = Instant::now();
    loop {
        let n = std::fs::read(&out).map_or(0, |b| b.iter().filter(|&&c| c == b'\n').count());
        if n > 300 || t0.elapsed() > Duration::from_secs(60) {
            break;
        }
        if child.try_wait().unwrap().is_some() {
            break;
        }
        std::thread::sleep(Duration::from_millis(2));
    }
    child.kill().unwrap();
    child.wait().unwrap();
    let partial = std::fs::read(&out).unwrap();
    let written = partial.iter().filter(|&&c| c == b'\n').count();
    assert!(
        written > 1 && written < 6001,
        "killed mid-sweep: {written} lines"
    );
    // Also as if killed in the middle of writing a line.
    let mut torn = partial.clone();
    torn.extend_from_slice(b"99999,1234.5,0.0");
    std::fs::write(&out, &torn).unwrap();

    // Without --resume the file is not touched.
    let a = args(&out);
    assert_bad_input(
        &a.iter().map(String::as_str).collect::<Vec<_>>(),
        "--resume",
    );
    assert_eq!(std::fs::read(&out).unwrap(), torn);

    let mut a = args(&out);
    a.push("--resume".into());
    let o = run_ok(&a.iter().map(String::as_str).collect::<Vec<_>>());
    assert!(stderr(&o).contains("of 6000"), "{}", stderr(&o));
    assert_eq!(
        read(&out),
        read(&reference),
        "resumed file = uninterrupted file"
    );
    // Resuming a finished sweep changes nothing.
    run_ok(&a.iter().map(String::as_str).collect::<Vec<_>>());
    assert_eq!(read(&out), read(&reference));

    // Resuming with other options is refused, naming the difference.
    let mut b = a.clone();
    let i = b.iter().position(|s| s == "--seed").unwrap();
    b[i + 1] = "3".into();
    assert_bad_input(&b.iter().map(String::as_str).collect::<Vec<_>>(), "seed");
    // Named by its path, with both values, no Rust debug output.
    let mut b = a.clone();
    let i = b.iter().position(|s| s == "--duration").unwrap();
    b[i + 1] = "5".into();
    assert_bad_input(
        &b.iter().map(String::as_str).collect::<Vec<_>>(),
        "(extra.duration: 4.0 then, 5.0 now)",
    );
    b.extend(["--clmax".into(), "1.2".into()]);
    b[i + 1] = "4".into();
    assert_bad_input(
        &b.iter().map(String::as_str).collect::<Vec<_>>(),
        "(clmax: not given then, 1.2 now)",
    );
}

#[test]
fn engage_sweep_summarises_each_pair() {
    let dir = tempfile::tempdir().unwrap();
    let b = dir.path().join("b.csv");
    run_ok(&[
        "sweep",
        "backward",
        "--random",
        "8",
        "--seed",
        "4",
        "--duration",
        "5",
        "--out",
        b.to_str().unwrap(),
    ]);
    let e = dir.path().join("e.csv");
    let o = run_ok(&[
        "sweep",
        "engage",
        "--pursuer",
        "pseudo,app-b",
        "--evader",
        "pseudo",
        "--from",
        b.to_str().unwrap(),
        "--out",
        e.to_str().unwrap(),
    ]);
    let r = rows(&read(&e));
    assert_eq!(r.len(), 16);
    let text = String::from_utf8(o.stdout).unwrap();
    for (pair, pn) in [
        ("| pseudo | pseudo |", "pseudo"),
        ("| app-b | pseudo |", "app-b"),
    ] {
        let line = text.lines().find(|l| l.starts_with(pair)).expect(pair);
        let mine: Vec<_> = r.iter().filter(|x| x["pursuer"] == pn).collect();
        let captured = mine.iter().filter(|x| x["outcome"] == "captured").count();
        let cells: Vec<&str> = line.split('|').map(str::trim).collect();
        assert_eq!(cells[3], "8", "{line}");
        assert_eq!(cells[4], captured.to_string(), "{line}");
        // The backward file's S1..S7 and duration are carried into the rows.
        for x in &mine {
            let bi: usize = x["start"].parse().unwrap();
            let src = &rows(&read(&b))[bi];
            assert_eq!(x["s4"], src["s4"]);
            assert_eq!(x["minimax_duration"], src["duration"]);
            assert_eq!(x["p_x"], src["p_x"]);
        }
    }
}

#[test]
fn bad_sweep_input_is_refused_before_any_work() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("o.csv");
    let o = out.to_str().unwrap();
    let ranges = |name: &str, text: &str| {
        let p = dir.path().join(name);
        std::fs::write(&p, text).unwrap();
        p.to_str().unwrap().to_string()
    };
    let inverted = ranges("inv.toml", "s1 = [1400.0, 700.0]\n");
    let nan = ranges("nan.toml", "s4 = [nan, 0.5]\n");
    let vertical = ranges("vert.toml", "s2 = [-1.6, 0.0]\n");
    // The evader dead ahead, faster and flying away: never closing at t_f.
    let opening = ranges(
        "open.toml",
        "s1 = [300.0, 310.0]\ns5 = [1300.0, 1400.0]\ns2 = [0.0, 0.0]\ns3 = [0.0, 0.0]\n\
         s4 = [0.0, 0.0]\ns6 = [0.0, 0.0]\ns7 = [0.0, 0.0]\n",
    );
    let unknown = ranges("unk.toml", "s8 = [0.0, 1.0]\n");
    let sb = ["sweep", "backward"];
    let cases: Vec<(Vec<&str>, &str)> = vec![
        (
            vec!["--random", "5", "--ranges", &inverted, "--out", o],
            "ranges.s1",
        ),
        (
            vec!["--random", "5", "--ranges", &nan, "--out", o],
            "ranges.s4",
        ),
        (
            vec!["--random", "5", "--ranges", &vertical, "--out", o],
            "ranges.s2",
        ),
        (
            vec!["--random", "5", "--ranges", &opening, "--out", o],
            "usable part",
        ),
        (
            vec!["--random", "5", "--ranges", &unknown, "--out", o],
            "s8",
        ),
        (vec!["--grid", "s1=x", "--out", o], "--grid"),
        (vec!["--grid", "s9=3", "--out", o], "s9"),
        (vec!["--grid", "s1=0", "--out", o], "at least 1"),
        (vec!["--grid", "", "--out", o], "--grid"),
        (vec!["--grid", "s1", "--out", o], "NAME=COUNT"),
        (
            vec!["--grid", "s1=2", "--random", "3", "--out", o],
            "one of them",
        ),
        (vec!["--out", o], "--grid SPEC or --random N"),
        (vec!["--random", "0", "--out", o], "--random"),
        // Found by the fuzz: more rows than indices and strategy pairs can count.
        (
            vec!["--random", "1099511627777", "--out", o],
            "--random: at most 2^40",
        ),
        (vec!["--grid", "s1=1048576,s2=1048577", "--out", o], "2^40"),
        (
            vec!["--random", "5", "--duration", "-1", "--out", o],
            "--duration",
        ),
        (
            vec!["--random", "5", "--shard", "2/2", "--out", o],
            "--shard",
        ),
        (vec!["--random", "5", "--shard", "x", "--out", o], "--shard"),
        (
            vec!["--random", "5", "--threads", "0", "--out", o],
            "--threads",
        ),
        (
            vec!["--random", "5", "--model", "biplane", "--out", o],
            "model",
        ),
        (
            vec!["--random", "5", "--out", "/nonexistent/dir/o.csv"],
            "does not exist",
        ),
    ];
    for (extra, needle) in cases {
        let args: Vec<&str> = sb.iter().copied().chain(extra).collect();
        assert_bad_input(&args, needle);
        assert!(!out.exists(), "{args:?} started work");
    }
    let se = ["sweep", "engage"];
    let cases: Vec<(Vec<&str>, &str)> = vec![
        (
            vec![
                "--pursuer",
                "pseudo,app-b",
                "--evader",
                "pseudo",
                "--random",
                "18446744073709551615",
                "--out",
                o,
            ],
            "--random: at most 2^40",
        ),
        (
            vec![
                "--pursuer",
                "nobody",
                "--evader",
                "pseudo",
                "--random",
                "2",
                "--out",
                o,
            ],
            "pursuer",
        ),
        (
            vec![
                "--pursuer",
                "pseudo",
                "--evader",
                "open-loop",
                "--random",
                "2",
                "--out",
                o,
            ],
            "evader",
        ),
        (
            vec!["--pursuer", "pseudo", "--evader", "pseudo", "--out", o],
            "--random N or --from",
        ),
        (
            vec![
                "--pursuer",
                "pseudo",
                "--evader",
                "pseudo",
                "--random",
                "2",
                "--durations",
                "5:1",
                "--out",
                o,
            ],
            "--durations",
        ),
        (
            vec![
                "--pursuer",
                "pseudo",
                "--evader",
                "pseudo",
                "--from",
                &inverted,
                "--out",
                o,
            ],
            "no column",
        ),
        (
            vec![
                "--pursuer",
                "pseudo",
                "--evader",
                "pseudo",
                "--random",
                "2",
                "--dt",
                "0",
                "--out",
                o,
            ],
            "dt",
        ),
    ];
    for (extra, needle) in cases {
        let args: Vec<&str> = se.iter().copied().chain(extra).collect();
        assert_bad_input(&args, needle);
        assert!(!out.exists(), "{args:?} started work");
    }
}

#[test]
fn progress_bar_on_a_terminal_only() {
    // `script` runs the command on a pseudo-terminal. It is required: Debian ships it in
    // bsdutils (util-linux), an Essential package, so every CI image has it.
    let found = Command::new("script").arg("--version").output();
    assert!(
        found.is_ok_and(|o| o.status.success()),
        "this test needs script(1) from util-linux (Debian: bsdutils) for a pseudo-terminal"
    );
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("tty.csv");
    let cmd = format!(
        "{} sweep backward --random 3000 --duration 2 --threads 1 --out {}",
        env!("CARGO_BIN_EXE_dogfight"),
        out.display()
    );
    let o = Command::new("script")
        .args(["-qec", &cmd, "/dev/null"])
        .output()
        .unwrap();
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let shown = String::from_utf8_lossy(&o.stdout);
    assert!(shown.contains("rows/s") && shown.contains("ETA"), "{shown}");
    assert!(shown.contains("/3000 rows"), "{shown}");
    // The file is the same as without a terminal.
    assert_eq!(rows(&read(&out)).len(), 3000);
}
