//! Fuzzing the binary with generated command lines (proptest, stable Rust), each run under a
//! 3 GiB address-space limit (`ulimit -v`) and 15 s of CPU (`ulimit -t`; CPU time, so that a
//! loaded machine fails no run; a 120 s wall-clock watchdog for a run blocked without using
//! the CPU; a sweep stopped by the limit must have been writing rows): no panic, no abort,
//! no hang, exit 0, 1 or 2 only, an error is one line, and exit 0 prints no non-finite
//! number (`null` for a number in JSON, `inf` or `NaN` in text).
//!
//! Deterministic: a fixed seed, and `DOGFIGHT_FUZZ_CASES` cases (default 24, a few seconds);
//! a longer run: `DOGFIGHT_FUZZ_CASES=2000 cargo test --release -p dogfight-cli --test
//! fuzz_cli`. Cases it finds become regression tests (the `found_*` tests below and
//! `tests/harden.rs`, `tests/harden_messages.rs`).

mod common;

use std::process::{Command, Stdio};
use std::time::{Duration, Instant};

use proptest::prelude::*;
use proptest::test_runner::{Config, RngAlgorithm, TestCaseError, TestRng, TestRunner};

fn cases() -> u32 {
    std::env::var("DOGFIGHT_FUZZ_CASES")
        .ok()
        .and_then(|v| v.parse().ok())
        .unwrap_or(24)
}

/// A number as typed: plausible, extreme, negative, or not a number.
fn number() -> impl Strategy<Value = String> {
    prop_oneof![
        3 => (0.001f64..20.0).prop_map(|x| format!("{x:.3}")),
        2 => prop::sample::select(vec![
            "0", "-1", "-0", "1e308", "-1e308", "1e-300", "inf", "nan", "1e9", "18446744073709551615",
            "4294967296", "0.0001", "abc", "", "1,2", "1e-7", "100000",
        ])
        .prop_map(String::from),
    ]
}

fn law() -> impl Strategy<Value = String> {
    prop::sample::select(vec![
        "pseudo",
        "pseudo-bang",
        "pure-pursuit",
        "app-b",
        "vectogram",
        "escape",
        "open-loop",
        "nope",
        "pseudo,pseudo",
        "",
    ])
    .prop_map(String::from)
}

/// One command line: a subcommand with a random subset of its flags.
fn command_line(dir: String) -> impl Strategy<Value = Vec<String>> {
    let flags = |names: &'static [&'static str]| {
        prop::collection::vec((prop::sample::select(names.to_vec()), number()), 0..4)
    };
    let out = format!("{dir}/out");
    prop_oneof![
        (
            flags(&["--duration", "--clmax", "--sample-dt"]),
            prop::sample::select(vec![
                "examples/run1.toml",
                "examples/run4.toml",
                "/dev/zero",
                "examples"
            ])
        )
            .prop_map(move |(f, scen)| {
                let mut v = vec!["backward".to_string(), "--scenario".into(), scen.into()];
                for (k, x) in f {
                    v.extend([k.to_string(), x]);
                }
                v.push("--json".into());
                v
            }),
        (flags(&["--dt", "--max-time", "--clmax"]), law(), law()).prop_map(|(f, p, e)| {
            let mut v: Vec<String> = ["simulate", "--initial", "examples/head_on.toml", "--json"]
                .map(String::from)
                .to_vec();
            v.extend(["--pursuer".into(), p, "--evader".into(), e]);
            let mut t = false;
            for (k, x) in f {
                t |= k == "--max-time";
                v.extend([k.to_string(), x]);
            }
            if !t {
                v.extend(["--max-time".into(), "5".into()]);
            }
            v
        }),
        (
            flags(&["--random", "--threads", "--seed", "--duration", "--shard"]),
            any::<u16>()
        )
            .prop_map({
                let out = out.clone();
                move |(f, k)| {
                    let mut v: Vec<String> = ["sweep", "backward"].map(String::from).to_vec();
                    let mut random = false;
                    for (name, x) in f {
                        random |= name == "--random";
                        v.extend([name.to_string(), x]);
                    }
                    if !random {
                        v.extend(["--random".into(), "3".into()]);
                    }
                    v.extend(["--out".into(), format!("{out}{k}.csv")]);
                    v
                }
            }),
        (
            flags(&["--dt", "--verify", "--radius", "--fp", "--fe", "--ratio"]),
            any::<u16>()
        )
            .prop_map({
                let out = out.clone();
                move |(f, k)| {
                    let mut v: Vec<String> = [
                        "capture-region",
                        "--grid",
                        "6000:30000:2,-3000:1000:5,0:3000:5",
                        "--no-png",
                    ]
                    .map(String::from)
                    .to_vec();
                    let forces = f
                        .iter()
                        .any(|(n, _)| ["--fp", "--fe", "--ratio"].contains(n));
                    if !forces {
                        v.extend(["--run".into(), "2".into()]);
                    }
                    for (name, x) in f {
                        v.extend([name.to_string(), x]);
                    }
                    v.extend(["--out".into(), format!("{out}{k}")]);
                    v
                }
            }),
    ]
}

/// How a run ended: its exit code (`None` when stopped by a signal), the signal, stdout,
/// stderr, and wall-clock seconds.
struct Ran {
    code: Option<i32>,
    signal: Option<i32>,
    out: String,
    err: String,
    secs: f64,
}

/// The CPU seconds a run may use (`ulimit -t`: the kernel stops it with SIGXCPU). CPU time,
/// not wall-clock time, so that a loaded machine does not fail a run that is not hanging; a
/// wall-clock watchdog of [`WALL_SECONDS`] still catches a run blocked without using the CPU.
const CPU_SECONDS: u32 = 15;
/// See [`CPU_SECONDS`].
const WALL_SECONDS: u64 = 120;

/// Runs the binary under the limits: 3 GiB of address space, [`CPU_SECONDS`] of CPU, no core
/// file, [`WALL_SECONDS`] of wall-clock time.
fn run_limited(args: &[String]) -> Ran {
    use std::os::unix::process::ExitStatusExt;
    let bin = env!("CARGO_BIN_EXE_dogfight");
    let mut child = Command::new("sh")
        .arg("-c")
        .arg(format!(
            "ulimit -v 3145728; ulimit -c 0; ulimit -t {CPU_SECONDS}; exec \"$0\" \"$@\""
        ))
        .arg(bin)
        .args(args)
        .current_dir(common::workspace())
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .expect("run dogfight");
    let t0 = Instant::now();
    let status = loop {
        if let Some(s) = child.try_wait().expect("wait") {
            break Some(s);
        }
        if t0.elapsed() > Duration::from_secs(WALL_SECONDS) {
            let _ = child.kill();
            let _ = child.wait();
            break None;
        }
        std::thread::sleep(Duration::from_millis(10));
    };
    let out = child.wait_with_output().expect("output");
    let text = |b: &[u8]| String::from_utf8_lossy(b).into_owned();
    Ran {
        code: status.and_then(|s| s.code()),
        signal: status.map_or(Some(9), |s| s.signal()),
        out: text(&out.stdout),
        err: text(&out.stderr),
        secs: t0.elapsed().as_secs_f64(),
    }
}

/// The rows a sweep's `--out` journal holds (0 when it has none).
fn journal_rows(args: &[String]) -> usize {
    let out = args.iter().position(|a| a == "--out").map(|i| &args[i + 1]);
    let Some(out) = out else { return 0 };
    let journal = match out.ends_with(".parquet") {
        true => format!("{out}.journal.csv"),
        false => out.clone(),
    };
    let f = std::fs::File::open(journal);
    let lines = f.map_or(0, |f| {
        use std::io::BufRead;
        std::io::BufReader::new(f).split(b'\n').count()
    });
    lines.saturating_sub(1)
}

fn check(args: &[String]) -> Result<(), TestCaseError> {
    let Ran {
        code,
        signal,
        out,
        err,
        secs,
    } = run_limited(args);
    if signal.is_some() && args[0] == "sweep" {
        // A sweep of billions of rows is legitimate work, bounded in memory by the address
        // space limit, and resumable: stopped by the CPU limit, it must have been writing
        // rows, not hanging.
        let rows = journal_rows(args);
        prop_assert!(rows > 0, "{args:?}: {secs:.1} s without writing a row");
        let out = &args[args.iter().position(|a| a == "--out").expect("--out") + 1];
        for p in [out.clone(), format!("{out}.journal.csv")] {
            let _ = std::fs::remove_file(p);
        }
        return Ok(());
    }
    prop_assert!(
        signal.is_none(),
        "{args:?}: stopped by signal {signal:?} after {secs:.1} s (24: over {CPU_SECONDS} s of \
         CPU; 9: over {WALL_SECONDS} s)"
    );
    prop_assert!(
        matches!(code, Some(0..=2)),
        "{args:?}: exit {code:?}: {err}"
    );
    prop_assert!(!err.contains("panicked"), "{args:?}: {err}");
    if code != Some(0) {
        prop_assert_eq!(err.trim_end().lines().count(), 1, "{:?}: {}", args, err);
        prop_assert!(err.len() <= 320, "{args:?}: {err}");
    } else {
        prop_assert!(
            !out.contains("null,") || !out.contains("\"min_range\": null"),
            "{args:?}: {out}"
        );
        for bad in [
            "\"min_range\": null",
            "\"capture_time\": NaN",
            "inf,",
            "NaN",
        ] {
            prop_assert!(!out.contains(bad), "{args:?}: {bad} in {out}");
        }
        if out.trim_start().starts_with('{') {
            let v: serde_json::Value = serde_json::from_str(&out)
                .map_err(|e| TestCaseError::fail(format!("{args:?}: {e}")))?;
            for key in ["min_range", "min_range_time", "end_time", "duration"] {
                if let Some(x) = v.get(key) {
                    prop_assert!(x.is_number(), "{args:?}: {key} = {x}");
                }
            }
        }
    }
    Ok(())
}

#[test]
fn generated_command_lines_exit_cleanly() {
    let dir = tempfile::tempdir().unwrap();
    let config = Config {
        cases: cases(),
        failure_persistence: None,
        ..Config::default()
    };
    let mut runner =
        TestRunner::new_with_rng(config, TestRng::deterministic_rng(RngAlgorithm::ChaCha));
    let d = dir.path().display().to_string();
    runner.run(&command_line(d), |args| check(&args)).unwrap();
}

/// Found by fuzzing (issue 13): each was a crash, a hang or a flood of memory.
#[test]
fn found_command_lines() {
    let dir = tempfile::tempdir().unwrap();
    let out = |name: &str| dir.path().join(name).display().to_string();
    for args in [
        vec![
            "capture-region".to_string(),
            "--run".into(),
            "2".into(),
            "--out".into(),
            out("cr"),
            "--grid".into(),
            "6000:30000:4294967296,-3000:1000:4294967296,0".into(),
        ],
        [
            "simulate",
            "--initial",
            "examples/head_on.toml",
            "--dt",
            "1e-300",
        ]
        .map(String::from)
        .to_vec(),
        [
            "backward",
            "--scenario",
            "examples/run1.toml",
            "--sample-dt",
            "1e-9",
            "--json",
        ]
        .map(String::from)
        .to_vec(),
        vec![
            "sweep".to_string(),
            "backward".into(),
            "--random".into(),
            "3".into(),
            "--threads".into(),
            "18446744073709551615".into(),
            "--out".into(),
            out("t.csv"),
        ],
        ["backward", "--scenario", "/dev/zero"]
            .map(String::from)
            .to_vec(),
        // 2,000 cases (session 3): legitimate work, not a hang (the other, `sweep backward
        // --random 4294967296`, is stopped by the CPU limit while writing rows; designs over
        // 2^40 rows are refused: tests/sweep.rs). Weak forces whose verification plays last
        // 1,400 s of game time: 7.5 s of CPU here, which a 15 s wall-clock watchdog failed on
        // a loaded machine.
        vec![
            "capture-region".to_string(),
            "--grid".into(),
            "6000:30000:2,-3000:1000:5,0:3000:5".into(),
            "--no-png".into(),
            "--fp".into(),
            "12.258".into(),
            "--fe".into(),
            "5.823".into(),
            "--out".into(),
            out("weak"),
        ],
    ] {
        check(&args).unwrap();
    }
}
