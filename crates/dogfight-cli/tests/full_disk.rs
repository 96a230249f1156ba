//! A sweep whose writes really fail (issue 13, defect 11), through the binary: under a file
//! size limit (`ulimit -f`, so the kernel refuses the write that crosses it, at the sidecar or
//! among the rows), and on a real full tmpfs (root only). The run exits 1 with one line
//! naming the file; `--resume` with room again writes the files of an uninterrupted run, byte
//! for byte. dogfight-io's tests/fault.rs fills the disk after every byte in turn, `finish()`
//! included, through its `Disk` seam.

mod common;

use std::collections::BTreeMap;
use std::path::Path;
use std::process::{Command, Output};

use common::{dogfight, stderr, workspace};

/// `sweep backward` of 1,500 rows (about 0.7 MB of CSV) into `out`, with `extra` flags.
fn args(out: &Path, extra: &[&str]) -> Vec<String> {
    let mut a: Vec<String> = [
        "sweep",
        "backward",
        "--random",
        "1500",
        "--seed",
        "4",
        "--duration",
        "2",
        "--threads",
        "2",
        "--out",
        out.to_str().unwrap(),
    ]
    .map(String::from)
    .to_vec();
    a.extend(extra.iter().map(|s| s.to_string()));
    a
}

fn run(a: &[String]) -> Output {
    dogfight(&a.iter().map(String::as_str).collect::<Vec<_>>())
}

/// The files of `dir`, by name.
fn files(dir: &Path) -> BTreeMap<String, Vec<u8>> {
    std::fs::read_dir(dir)
        .unwrap()
        .map(|e| {
            let e = e.unwrap();
            (
                e.file_name().to_string_lossy().into_owned(),
                std::fs::read(e.path()).unwrap(),
            )
        })
        .collect()
}

/// A failure while running: exit 1, one line, naming `path` once, with `cause`.
fn assert_failed(o: &Output, path: &Path, cause: &str) {
    let err = stderr(o);
    assert_eq!(o.status.code(), Some(1), "exit {:?}: {err}", o.status);
    assert!(!err.contains("panicked"), "{err}");
    assert_eq!(err.trim_end().lines().count(), 1, "not one line: {err}");
    assert_eq!(
        err.matches(cause).count(),
        1,
        "'{cause}' not once in '{err}'"
    );
    let dir = path.parent().unwrap().to_str().unwrap();
    assert_eq!(err.matches(dir).count(), 1, "{err}");
}

/// The files of an uninterrupted run into `name`.
fn reference(name: &str) -> BTreeMap<String, Vec<u8>> {
    let dir = tempfile::tempdir().unwrap();
    let o = run(&args(&dir.path().join(name), &[]));
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    files(dir.path())
}

/// Output names to try: CSV, and Parquet when built in.
fn names() -> Vec<&'static str> {
    let mut v = vec!["s.csv"];
    if cfg!(feature = "parquet") {
        v.push("s.parquet");
    }
    v
}

#[test]
fn sweep_writes_refused_by_the_kernel_exit_1_and_resume_to_the_same_bytes() {
    for name in names() {
        let want = reference(name);
        // ulimit -f counts 1 KiB blocks: 0 fails the sidecar, the others the rows.
        for kib in ["0", "1", "3", "40", "300"] {
            let dir = tempfile::tempdir().unwrap();
            let out = dir.path().join(name);
            let a = args(&out, &[]);
            // SIGXFSZ ignored (inherited through exec): the write fails with EFBIG.
            let o = Command::new("bash")
                .arg("-c")
                .arg("trap '' XFSZ; ulimit -f \"$1\"; shift; exec \"$@\"")
                .arg("bash")
                .arg(kib)
                .arg(env!("CARGO_BIN_EXE_dogfight"))
                .args(&a)
                .current_dir(workspace())
                .output()
                .unwrap();
            assert_failed(&o, &out, "File too large");
            let o = run(&args(&out, &["--resume"]));
            assert_eq!(
                o.status.code(),
                Some(0),
                "{name}, {kib} KiB: {}",
                stderr(&o)
            );
            assert_eq!(files(dir.path()), want, "{name}, {kib} KiB, then --resume");
        }
    }
}

/// Runs `cmd`, panicking with its stderr when it fails.
fn sh(cmd: &mut Command) {
    let o = cmd.output().unwrap();
    assert!(o.status.success(), "{cmd:?}: {}", stderr(&o));
}

#[test]
#[ignore = "needs root to mount a tmpfs"]
fn a_sweep_on_a_full_tmpfs_exits_1_and_resumes_once_there_is_room() {
    for name in names() {
        let want = reference(name);
        // Room left on a 64 KiB tmpfs: none, about the sidecar, some rows, more rows.
        for filler in [65536u64, 61440, 40960, 8192] {
            let dir = tempfile::tempdir().unwrap();
            let mnt = dir.path().join("mnt");
            std::fs::create_dir(&mnt).unwrap();
            sh(Command::new("mount")
                .args(["-t", "tmpfs", "-o", "size=64k", "tmpfs"])
                .arg(&mnt));
            let result = std::panic::catch_unwind(|| {
                let fill = mnt.join("filler");
                // Fill what fits of `filler` bytes (a full tmpfs refuses the rest).
                let _ = std::fs::write(&fill, vec![0u8; filler as usize]);
                let out = mnt.join(name);
                let o = run(&args(&out, &[]));
                assert_failed(&o, &out, "No space left on device");
                std::fs::remove_file(&fill).unwrap();
                sh(Command::new("mount")
                    .args(["-o", "remount,size=64m"])
                    .arg(&mnt));
                let o = run(&args(&out, &["--resume"]));
                assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
                assert_eq!(files(&mnt), want, "{name}, {filler} B of filler");
            });
            sh(Command::new("umount").arg(&mnt));
            if let Err(e) = result {
                std::panic::resume_unwind(e);
            }
        }
    }
}
