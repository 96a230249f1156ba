//! A full disk at any byte of a sweep (issue 13, defect 11): the sweep's files are written
//! through a [`Disk`] that is full after N bytes, for N over every byte of the sidecar, the
//! header and the first rows, a stride through the rest of the rows, and every byte of
//! `finish()` (the sidecar marked complete, and the Parquet file). Each failed run must fail
//! with one line naming the file; then a plain run either redoes the sweep or is refused
//! without touching anything, and `--resume` on a disk with room gives the files of an
//! uninterrupted run byte for byte. The same through the binary, with real failed writes, is
//! in dogfight-cli's tests/harden_messages.rs (d11) and tests/full_disk.rs.

use std::collections::BTreeMap;
use std::path::Path;

use dogfight_io::sweep::{fill, Disk, SweepError, SweepOutput};

const ROWS: u64 = 120;

/// Row `i` of the test sweep: a pure function of `i`, as every sweep row is.
fn row(i: u64) -> String {
    let stop = ["completed", "max_speed", "no_usable_draw"][(i % 3) as usize];
    let x = if i % 7 == 3 {
        String::new()
    } else {
        format!("{}", (i as f64 * 0.37).sin() * 1e4)
    };
    format!("{i},{},{stop},{x}", 700.0 + i as f64 * 3.5)
}

/// The sweep skeleton of `dogfight sweep` (cmd/sweep.rs's `run_sweep`) on `disk`, into
/// `dir/name`, on two threads in chunks of 16 rows.
fn sweep(dir: &Path, name: &str, disk: Disk, resume: bool) -> Result<(), SweepError> {
    let output = SweepOutput::new(&dir.join(name), resume)?.on(disk);
    if output.done() {
        return Ok(());
    }
    let header = "index,s1,stop,p_x";
    let identity = serde_json::json!({ "command": "fault test", "rows": ROWS });
    let valid = |line: &str| {
        let i = line.split(',').next().and_then(|s| s.parse().ok());
        i.is_some_and(|i| row(i) == line)
    };
    let mut j = output.open(header, identity, 0..ROWS, resume, &valid)?;
    fill(&mut j, 2, 16, row, |_| {})?;
    j.finish()?;
    output.finish()?;
    Ok(())
}

/// A fresh directory, on a tmpfs where there is one (fsync is then free: thousands of runs
/// take seconds).
fn tempdir() -> tempfile::TempDir {
    match Path::new("/dev/shm").is_dir() {
        true => tempfile::tempdir_in("/dev/shm").unwrap(),
        false => tempfile::tempdir().unwrap(),
    }
}

/// Every file in `dir`, by name.
fn files(dir: &Path) -> BTreeMap<String, Vec<u8>> {
    std::fs::read_dir(dir)
        .unwrap()
        .map(|e| {
            let e = e.unwrap();
            let name = e.file_name().to_string_lossy().into_owned();
            (name, std::fs::read(e.path()).unwrap())
        })
        .collect()
}

/// The bytes an uninterrupted run writes, and the files it leaves.
fn reference(name: &str) -> (u64, BTreeMap<String, Vec<u8>>) {
    let dir = tempdir();
    let big = u64::MAX / 2;
    let disk = Disk::full_after(big);
    sweep(dir.path(), name, disk.clone(), false).unwrap();
    (big - disk.room(), files(dir.path()))
}

/// The disk-full points tried: every byte of the first and last 700, a stride between.
fn points(total: u64) -> Vec<u64> {
    let mut v: Vec<u64> = (0..total.min(700)).collect();
    v.extend((700..total.saturating_sub(700)).step_by(11));
    v.extend(total.saturating_sub(700).max(700)..total);
    v
}

fn full_disk_at_any_byte_is_recovered(name: &str) {
    let (total, want) = reference(name);
    eprintln!(
        "{name}: {total} bytes written, {} full-disk points",
        points(total).len()
    );
    assert!(
        total > 3000,
        "{name}: the sweep writes {total} bytes, enough to try"
    );
    let mut refused = 0;
    for n in points(total) {
        let dir = tempdir();
        let d = dir.path();
        let e = sweep(d, name, Disk::full_after(n), false)
            .expect_err("a disk full before the last byte fails the run");
        let msg = e.to_string();
        assert!(
            matches!(e, SweepError::Io { .. }),
            "{name}, full at {n}: {msg}"
        );
        assert!(!msg.contains('\n'), "{name}, full at {n}: {msg}");
        assert!(msg.contains("No space left on device"), "{msg}");
        assert_eq!(msg.matches(d.to_str().unwrap()).count(), 1, "{msg}");
        assert_ne!(files(d), want, "{name}, full at {n}: nothing was missing");

        // A plain run redoes the sweep, or is refused without touching anything.
        let before = files(d);
        match sweep(d, name, Disk::real(), false) {
            Ok(()) => assert_eq!(files(d), want, "{name}, full at {n}, then a plain run"),
            Err(e) => {
                refused += 1;
                assert!(e.to_string().contains("exists already"), "{e}");
                assert_eq!(files(d), before);
                sweep(d, name, Disk::real(), true)
                    .unwrap_or_else(|e| panic!("{name}, full at {n}, then --resume: {e}"));
                assert_eq!(files(d), want, "{name}, full at {n}, then --resume");
            }
        }
        // Resuming the finished sweep changes nothing.
        sweep(d, name, Disk::real(), true).unwrap();
        assert_eq!(files(d), want);
    }
    assert!(refused > 0);
}

#[test]
fn a_csv_sweep_recovers_from_a_full_disk_at_any_byte() {
    full_disk_at_any_byte_is_recovered("s.csv");
}

#[cfg(feature = "parquet")]
#[test]
fn a_parquet_sweep_recovers_from_a_full_disk_at_any_byte() {
    full_disk_at_any_byte_is_recovered("s.parquet");
}

#[test]
fn a_disk_full_again_while_resuming_is_recovered_too() {
    for name in ["r.csv", "r.parquet"] {
        if name.ends_with("parquet") && !cfg!(feature = "parquet") {
            continue;
        }
        let (total, want) = reference(name);
        let dir = tempdir();
        let d = dir.path();
        // Full at a growing series of points, each run resuming the one before.
        let mut room = 1u64;
        let mut first = true;
        while room < total {
            let r = sweep(d, name, Disk::full_after(room), !first);
            // A resume may find that the bytes it needs still fit.
            if let Err(e) = r {
                assert!(matches!(e, SweepError::Io { .. }), "{e}");
            }
            first = false;
            room = room * 2 + 17;
        }
        sweep(d, name, Disk::real(), true).unwrap();
        assert_eq!(files(d), want, "{name}");
    }
}
