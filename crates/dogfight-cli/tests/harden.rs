//! Hostile input (issue 13): every quantity that scales work or memory is bounded before any
//! work, outputs never overwrite inputs, meaningless settings are refused, nothing is
//! silently ignored, and errors are one short line. One test per defect of the issue, named
//! by its number.

mod common;

use std::path::Path;

use common::{assert_bad_input, assert_fails, dogfight, s, stderr, write};

const HEAD_ON: &str = "examples/head_on.toml";
const RUN1: &str = "examples/run1.toml";

#[test]
fn d01_grid_cells_are_counted_without_overflow() {
    let d = tempfile::tempdir().unwrap();
    let out = d.path().join("cr");
    for grid in [
        "6000:30000:4294967296,-3000:1000:4294967296,0",
        "6000:30000:18446744073709551615,-3000:1000:18446744073709551615,0:1:3",
        "6000:30000:2000,-3000:1000:2000,0",
    ] {
        let o = dogfight(&[
            "capture-region",
            "--run",
            "2",
            "--out",
            s(&out),
            "--grid",
            grid,
        ]);
        assert_fails(&o, 2, "--grid:");
        assert!(stderr(&o).contains("split the rho range"), "{}", stderr(&o));
    }
    assert!(!out.exists(), "nothing written for a refused grid");
}

#[test]
fn d02_update_counts_are_bounded_before_any_work() {
    for dt in ["1e-6", "1e-300"] {
        assert_bad_input(
            &[
                "simulate",
                "--initial",
                HEAD_ON,
                "--dt",
                dt,
                "--max-time",
                "10",
            ],
            "dt: max_time / dt",
        );
    }
    // The same bound holds for sweep engage (checked with the job).
    let d = tempfile::tempdir().unwrap();
    let out = d.path().join("e.csv");
    let o = dogfight(&[
        "sweep",
        "engage",
        "--random",
        "2",
        "--pursuer",
        "pseudo",
        "--evader",
        "pseudo",
        "--dt",
        "1e-9",
        "--out",
        s(&out),
    ]);
    assert_fails(&o, 2, "control updates, more than 1e6");
    assert!(!out.exists());
    // capture-region: the plays' dt and the verification are bounded.
    let cr = d.path().join("cr");
    for (flag, v, needle) in [
        ("--dt", "1e-7", "--dt: must be between"),
        ("--verify", "100000000", "--verify: at most"),
    ] {
        let o = dogfight(&["capture-region", "--run", "2", "--out", s(&cr), flag, v]);
        assert_fails(&o, 2, needle);
    }
    let o = dogfight(&[
        "capture-region",
        "--run",
        "2",
        "--out",
        s(&cr),
        "--grid",
        "6000:30000:1000,-3000:1000:11,0:3000:11",
        "--verify",
        "100",
    ]);
    assert_fails(&o, 2, "verification starts, more than");
}

#[test]
fn d02_a_summary_keeps_no_updates() {
    // 10^5 updates, no path output: the memory does not grow with them (checked with
    // /usr/bin/time in the issue's notes); here, the result equals the one that keeps them.
    let args = [
        "simulate",
        "--initial",
        HEAD_ON,
        "--dt",
        "0.001",
        "--max-time",
        "20",
        "--json",
    ];
    let a = dogfight(&args);
    assert_eq!(a.status.code(), Some(0), "{}", stderr(&a));
    let d = tempfile::tempdir().unwrap();
    let csv = d.path().join("a.csv");
    let mut with_csv = args.to_vec();
    with_csv.extend(["--csv", s(&csv)]);
    let b = dogfight(&with_csv);
    assert_eq!(b.status.code(), Some(0), "{}", stderr(&b));
    assert_eq!(
        a.stdout, b.stdout,
        "keeping the updates changes nothing else"
    );
    let rows = std::fs::read_to_string(&csv).unwrap().lines().count();
    assert_eq!(rows, 20_000 + 1, "one row per update and the header");
}

#[test]
fn d03_backward_samples_are_bounded() {
    assert_bad_input(
        &[
            "backward",
            "--scenario",
            RUN1,
            "--sample-dt",
            "1e-9",
            "--csv",
            "/dev/null",
        ],
        "--sample-dt",
    );
    assert_bad_input(
        &[
            "backward",
            "--scenario",
            RUN1,
            "--duration",
            "1e6",
            "--sample-dt",
            "0.01",
            "--csv",
            "/dev/null",
        ],
        "samples, more than 1e6",
    );
    let d = tempfile::tempdir().unwrap();
    let big = write(d.path(), "s.toml", "[integrator]\nmax_steps = 100000000\n");
    assert_bad_input(
        &[
            "backward",
            "--scenario",
            s(&big),
            "--model",
            "standard",
            "--duration",
            "1",
            "--terminal",
            "1200,0.1,0.1,0.1,1100,0.1,0.1",
        ],
        "integrator.max_steps: must be at most 1000000",
    );
}

#[test]
fn d09_threads_are_capped() {
    let d = tempfile::tempdir().unwrap();
    let out = d.path().join("t.csv");
    for n in ["100000", "18446744073709551615"] {
        let o = dogfight(&[
            "sweep",
            "backward",
            "--random",
            "4",
            "--threads",
            n,
            "--out",
            s(&out),
        ]);
        assert_fails(&o, 2, "--threads: must be at most 256");
    }
    assert!(!out.exists());
}

#[test]
fn d15_reads_are_size_capped() {
    let d = tempfile::tempdir().unwrap();
    let out = d.path().join("e.csv");
    for (args, needle) in [
        (
            vec!["backward", "--scenario", "/dev/zero"],
            "larger than 64 MiB",
        ),
        (
            vec!["simulate", "--initial", "/dev/zero"],
            "larger than 64 MiB",
        ),
        (
            vec!["plot", "/dev/zero", "--out", "/dev/null.svg"],
            "a line longer than 1 MiB",
        ),
        (
            vec![
                "sweep",
                "engage",
                "--from",
                "/dev/zero",
                "--pursuer",
                "pseudo",
                "--evader",
                "pseudo",
                "--out",
                s(&out),
            ],
            "a line longer than 1 MiB",
        ),
    ] {
        let o = dogfight(&args);
        assert_fails(&o, 2, needle);
        assert!(
            stderr(&o).contains("/dev/zero"),
            "names the file: {}",
            stderr(&o)
        );
    }
    // A directory is not a file.
    assert_bad_input(&["backward", "--scenario", "examples"], "is a directory");
}

/// Every way of naming an input as an output is refused before any work, and the input is
/// byte-identical afterwards.
#[test]
fn d04_outputs_never_overwrite_inputs() {
    let d = tempfile::tempdir().unwrap();
    let scen = d.path().join("s.toml");
    std::fs::copy(common::workspace().join(RUN1), &scen).unwrap();
    let before = std::fs::read(&scen).unwrap();
    // The JSON of a backward run, for simulate.
    let o = dogfight(&["backward", "--scenario", s(&scen), "--json"]);
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    let run = write(d.path(), "run.json", &String::from_utf8(o.stdout).unwrap());
    let run_before = std::fs::read(&run).unwrap();
    let link = d.path().join("link.toml");
    std::os::unix::fs::symlink(&scen, &link).unwrap();
    let dotted = format!("{}/./s.toml", d.path().display());
    let csv = d.path().join("a.csv");
    let o = dogfight(&["backward", "--scenario", s(&scen), "--csv", s(&csv)]);
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    let csv_before = std::fs::read(&csv).unwrap();
    // A CSV named like a figure, so that only the input check can refuse it.
    let svg = d.path().join("p.svg");
    std::fs::copy(&csv, &svg).unwrap();
    for args in [
        vec!["backward", "--scenario", s(&scen), "--csv", s(&scen)],
        vec!["backward", "--scenario", s(&scen), "--acmi", s(&scen)],
        vec!["backward", "--scenario", s(&scen), "--csv", s(&link)],
        vec!["backward", "--scenario", s(&scen), "--csv", &dotted],
        vec![
            "simulate",
            "--initial",
            s(&run),
            "--pursuer",
            "pseudo",
            "--evader",
            "pseudo",
            "--csv",
            s(&run),
        ],
        vec!["plot", s(&svg), "--out", s(&svg)],
    ] {
        let o = dogfight(&args);
        let err = stderr(&o);
        assert_fails(&o, 2, "is the input");
        assert!(o.stdout.is_empty(), "{args:?}: {err}");
    }
    // Two outputs on one file.
    let x = d.path().join("x.out");
    let o = dogfight(&[
        "backward",
        "--scenario",
        s(&scen),
        "--csv",
        s(&x),
        "--acmi",
        s(&x),
    ]);
    assert_fails(&o, 2, "is also the output of --csv");
    // A sweep's output or sidecar on its scenario or ranges.
    let consts = write(d.path(), "o.csv.meta.json", "[game]\ng = 32.174\n");
    let consts_before = std::fs::read(&consts).unwrap();
    for (out, needle) in [
        (consts.clone(), "--out"),
        (d.path().join("o.csv"), "--out (its sidecar)"),
    ] {
        let o = dogfight(&[
            "sweep",
            "backward",
            "--random",
            "2",
            "--scenario",
            s(&consts),
            "--out",
            s(&out),
            "--resume",
        ]);
        assert_fails(&o, 2, "is the input --scenario");
        assert!(stderr(&o).contains(needle), "{}", stderr(&o));
    }
    assert_eq!(std::fs::read(&consts).unwrap(), consts_before);
    assert_eq!(std::fs::read(&scen).unwrap(), before);
    assert_eq!(std::fs::read(&run).unwrap(), run_before);
    assert_eq!(std::fs::read(&csv).unwrap(), csv_before);
    assert_eq!(std::fs::read(&svg).unwrap(), csv_before);
}

#[test]
fn d04_outputs_are_checked_writable_first_and_replaced_whole() {
    let d = tempfile::tempdir().unwrap();
    let missing = d.path().join("no/such/dir/a.csv");
    let o = dogfight(&["backward", "--scenario", RUN1, "--csv", s(&missing)]);
    assert_fails(&o, 2, "does not exist");
    assert!(o.stdout.is_empty(), "refused before the work");
    let o = dogfight(&["backward", "--scenario", RUN1, "--csv", s(d.path())]);
    assert_fails(&o, 2, "is a directory");
    // /dev/null is written in place (not replaced by a rename).
    let o = dogfight(&["backward", "--scenario", RUN1, "--csv", "/dev/null"]);
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    assert!(Path::new("/dev/null").exists());
    // A file is replaced whole and no temporary file is left behind.
    let csv = d.path().join("a.csv");
    std::fs::write(&csv, "old").unwrap();
    let o = dogfight(&["backward", "--scenario", RUN1, "--csv", s(&csv)]);
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    assert!(std::fs::read_to_string(&csv).unwrap().starts_with("t,"));
    let names: Vec<_> = std::fs::read_dir(d.path())
        .unwrap()
        .map(|e| e.unwrap().file_name())
        .collect();
    assert_eq!(names.len(), 1, "{names:?}");
}

#[test]
fn d13_sweep_out_that_is_a_directory_or_a_device() {
    let d = tempfile::tempdir().unwrap();
    let o = dogfight(&["sweep", "backward", "--random", "2", "--out", s(d.path())]);
    assert_fails(&o, 2, "is a directory; give a file name");
    let o = dogfight(&["sweep", "backward", "--random", "2", "--out", "/dev/null"]);
    assert_fails(&o, 2, "is not a regular file");
}
