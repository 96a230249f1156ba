//! `dogfight sweep ... --out FILE.parquet`: the journal and sidecar names, the bytes the same
//! whatever the thread count and equal to the conversion of the CSV output (whose rows
//! `dogfight-io`'s tests/sweep_parquet.rs reads back cell for cell), and `kill -9` then
//! `--resume` giving the bytes of an uninterrupted run.

mod common;

#[cfg(feature = "parquet")]
use std::path::Path;

use common::assert_bad_input;
#[cfg(feature = "parquet")]
use common::{dogfight, stderr};

#[cfg(feature = "parquet")]
fn run_ok(args: &[&str]) -> std::process::Output {
    let o = dogfight(args);
    assert!(o.status.success(), "{args:?}: {}", stderr(&o));
    o
}

/// `sweep backward --random 300 --seed 5 --duration 3` with `extra` flags.
#[cfg(feature = "parquet")]
fn sweep(extra: &[&str]) -> std::process::Output {
    let mut a = vec![
        "sweep",
        "backward",
        "--random",
        "300",
        "--seed",
        "5",
        "--duration",
        "3",
    ];
    a.extend_from_slice(extra);
    run_ok(&a)
}

#[cfg(feature = "parquet")]
#[test]
fn parquet_output_replaces_its_journal_and_keeps_its_sidecar() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("b.parquet");
    let o = out.to_str().unwrap();
    let e = stderr(&sweep(&["--threads", "1", "--out", o]));
    assert!(
        e.contains("b.parquet.journal.csv") && e.contains("converted to"),
        "{e}"
    );
    let bytes = std::fs::read(&out).unwrap();
    assert!(bytes.starts_with(b"PAR1") && bytes.ends_with(b"PAR1"));
    // Left: the Parquet file and its sidecar, marked complete; nothing else.
    let mut names: Vec<String> = std::fs::read_dir(dir.path())
        .unwrap()
        .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
        .collect();
    names.sort();
    assert_eq!(names, ["b.parquet", "b.parquet.meta.json"]);
    let meta: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(dir.path().join(&names[1])).unwrap())
            .unwrap();
    assert_eq!(meta["complete"], true);
    assert_eq!(meta["identity"]["random"], 300);

    // The same bytes on two threads.
    let two = dir.path().join("two.parquet");
    sweep(&["--threads", "2", "--out", two.to_str().unwrap()]);
    assert_eq!(std::fs::read(&two).unwrap(), bytes);
    // The same bytes as the CSV output converted: the same rows.
    let csv = dir.path().join("c.csv");
    sweep(&["--out", csv.to_str().unwrap()]);
    let conv = dir.path().join("conv.parquet");
    assert_eq!(
        dogfight_io::sweep::csv_to_parquet(&csv, &conv).unwrap(),
        300
    );
    assert_eq!(std::fs::read(&conv).unwrap(), bytes);

    // Complete: --resume has nothing to do; without it the file is not overwritten.
    sweep(&["--out", o, "--resume"]);
    assert_eq!(std::fs::read(&out).unwrap(), bytes);
    assert_bad_input(
        &[
            "sweep",
            "backward",
            "--random",
            "300",
            "--seed",
            "5",
            "--duration",
            "3",
            "--out",
            o,
        ],
        "exists already",
    );
}

#[cfg(feature = "parquet")]
#[test]
fn killed_parquet_sweep_resumes_to_the_same_bytes() {
    use std::process::{Command, Stdio};
    use std::time::{Duration, Instant};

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
    let reference = dir.path().join("ref.parquet");
    let a = args(&reference);
    run_ok(&a.iter().map(String::as_str).collect::<Vec<_>>());

    let out = dir.path().join("k.parquet");
    let journal = dir.path().join("k.parquet.journal.csv");
    let mut child = Command::new(env!("CARGO_BIN_EXE_dogfight"))
        .args(args(&out))
        .current_dir(common::workspace())
        .stdout(Stdio::null())
        .stderr(Stdio::null())
        .spawn()
        .unwrap();
    let t0 = Instant::now();
    loop {
        let n = std::fs::read(&journal).map_or(0, |b| b.iter().filter(|&&c| c == b'\n').count());
        if n > 300 || t0.elapsed() > Duration::from_secs(60) || child.try_wait().unwrap().is_some()
        {
            break;
        }
        std::thread::sleep(Duration::from_millis(2));
    }
    child.kill().unwrap();
    child.wait().unwrap();
    assert!(!out.exists(), "killed before the conversion");
    let mut a = args(&out);
    a.push("--resume".into());
    run_ok(&a.iter().map(String::as_str).collect::<Vec<_>>());
    assert_eq!(
        std::fs::read(&out).unwrap(),
        std::fs::read(&reference).unwrap()
    );
    assert!(!journal.exists());
}

#[cfg(not(feature = "parquet"))]
#[test]
fn parquet_output_needs_the_feature() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("b.parquet");
    assert_bad_input(
        &[
            "sweep",
            "backward",
            "--random",
            "4",
            "--out",
            out.to_str().unwrap(),
        ],
        "`parquet` feature",
    );
}
