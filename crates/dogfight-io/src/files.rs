//! Output files: they never overwrite inputs, are known to be writable before any work
//! starts, and are written whole or not at all.
//!
//! [`check`] compares every output path with every input path and with the other outputs
//! (canonical paths, and on Unix the device and inode, so that a symbolic or hard link is the
//! same file), refuses a directory where a file is wanted, and checks that each output's
//! directory exists and takes a new file (an existing file must be writable). Single files are
//! then written by [`write_file`] to a temporary file in the same directory and renamed over
//! the target, so that a failure never leaves half a file in place of a good one.

use std::fs::{File, OpenOptions};
use std::path::{Path, PathBuf};

use std::io::{BufWriter, Write};

/// Why an output cannot be written.
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
pub enum FileError {
    /// Refused before any work: the output is an input, another output, a directory, or not
    /// writable (bad input).
    #[error("{0}")]
    Refused(String),
    /// Writing failed while running (a full disk): the message names the file once.
    #[error("{0}")]
    Failed(String),
}

/// A result of this module.
pub type Result<T> = std::result::Result<T, FileError>;

fn refused(m: String) -> FileError {
    FileError::Refused(m)
}

/// Where a path is on disk: its canonical form (the directory's, plus the name, for a file
/// that does not exist yet), and the (device, inode) of an existing file.
fn identity(path: &Path) -> (Option<PathBuf>, Option<(u64, u64)>) {
    let canon = std::fs::canonicalize(path).ok().or_else(|| {
        let name = path.file_name()?;
        let dir = match path.parent() {
            Some(d) if !d.as_os_str().is_empty() => d,
            _ => Path::new("."),
        };
        Some(std::fs::canonicalize(dir).ok()?.join(name))
    });
    #[cfg(unix)]
    let ino = {
        use std::os::unix::fs::MetadataExt;
        std::fs::metadata(path).ok().map(|m| (m.dev(), m.ino()))
    };
    #[cfg(not(unix))]
    let ino = None;
    (canon, ino)
}

fn same(a: &Path, b: &Path) -> bool {
    let (ca, ia) = identity(a);
    let (cb, ib) = identity(b);
    (ca.is_some() && ca == cb) || (ia.is_some() && ia == ib)
}

/// Checks, before any work, the outputs `outputs` (flag, path) against the inputs `inputs`
/// (flag, path) and against each other, and that each can be written.
pub fn check(inputs: &[(&str, &Path)], outputs: &[(&str, &Path)]) -> Result<()> {
    for (k, (oflag, out)) in outputs.iter().enumerate() {
        for (iflag, input) in inputs {
            if same(out, input) {
                return Err(refused(format!(
                    "{oflag} {}: is the input {iflag} {}; write the output elsewhere",
                    out.display(),
                    input.display()
                )));
            }
        }
        for (oflag2, out2) in &outputs[..k] {
            if same(out, out2) {
                return Err(refused(format!(
                    "{oflag} {}: is also the output of {oflag2}; give each output its own file",
                    out.display()
                )));
            }
        }
        writable(oflag, out)?;
    }
    Ok(())
}

/// Checks that `path` (named `flag`) can be written: not a directory, an existing file open
/// for writing (opened, not truncated), or a new file in an existing, writable directory.
pub fn writable(flag: &str, path: &Path) -> Result<()> {
    let named = || format!("{flag} {}", path.display());
    match std::fs::metadata(path) {
        Ok(m) if m.is_dir() => Err(refused(format!(
            "{}: is a directory; give a file name",
            named()
        ))),
        Ok(_) => OpenOptions::new()
            .write(true)
            .open(path)
            .map(drop)
            .map_err(|e| refused(format!("{}: cannot be written ({e})", named()))),
        Err(_) => {
            let dir = match path.parent() {
                Some(d) if !d.as_os_str().is_empty() => d,
                _ => Path::new("."),
            };
            if !dir.is_dir() {
                return Err(refused(format!(
                    "{}: the directory {} does not exist",
                    named(),
                    dir.display()
                )));
            }
            tempfile::Builder::new()
                .prefix(".dogfight-probe")
                .tempfile_in(dir)
                .map(drop)
                .map_err(|e| {
                    refused(format!(
                        "{}: the directory {} does not take new files ({e})",
                        named(),
                        dir.display()
                    ))
                })
        }
    }
}

/// Writes `path` (named `flag` in errors) with `write`: to a temporary file in the same
/// directory, renamed over `path` once complete, so that a failure (a full disk) never leaves
/// half a file in place of a good one. A device or pipe (e.g. /dev/null) is written in place.
pub fn write_file<E: std::fmt::Display>(
    flag: &str,
    path: &Path,
    write: impl FnOnce(&mut BufWriter<File>) -> std::result::Result<(), E>,
) -> Result<()> {
    let writing =
        |e: &dyn std::fmt::Display| FileError::Failed(format!("writing {}: {e}", path.display()));
    let named = |e: std::io::Error| FileError::Failed(format!("{flag} {}: {e}", path.display()));
    let existing = std::fs::metadata(path).ok();
    if existing.as_ref().is_some_and(|m| !m.is_file()) {
        let file = std::fs::OpenOptions::new()
            .write(true)
            .open(path)
            .map_err(named)?;
        let mut w = BufWriter::new(file);
        write(&mut w).map_err(|e| writing(&e))?;
        w.flush().map_err(|e| writing(&e))?;
        return Ok(());
    }
    let dir = match path.parent() {
        Some(d) if !d.as_os_str().is_empty() => d,
        _ => Path::new("."),
    };
    let name = path.file_name().map(|n| n.to_string_lossy().into_owned());
    let tmp = tempfile::Builder::new()
        .prefix(&format!(".{}.", name.unwrap_or_default()))
        .suffix(".tmp")
        .tempfile_in(dir)
        .map_err(named)?;
    let mut w = BufWriter::new(tmp.as_file().try_clone().map_err(|e| writing(&e))?);
    write(&mut w).map_err(|e| writing(&e))?;
    w.flush().map_err(|e| writing(&e))?;
    drop(w);
    tmp.as_file().sync_all().map_err(|e| writing(&e))?;
    #[cfg(unix)]
    {
        use std::os::unix::fs::PermissionsExt;
        let perms = existing.map_or_else(
            || std::fs::Permissions::from_mode(0o644),
            |m| m.permissions(),
        );
        tmp.as_file()
            .set_permissions(perms)
            .map_err(|e| writing(&e))?;
    }
    tmp.persist(path)
        .map_err(|e| e.error)
        .map_err(|e| writing(&e))?;
    Ok(())
}

/// Checks before any work that the directory `dir` (the flag `flag`) can hold the outputs:
/// created as needed, a directory (not a file), writable.
pub fn prepare_dir(flag: &str, dir: &Path) -> Result<()> {
    let named = || format!("{flag} {}", dir.display());
    if dir.exists() && !dir.is_dir() {
        return Err(refused(format!(
            "{}: exists and is not a directory",
            named()
        )));
    }
    std::fs::create_dir_all(dir).map_err(|e| refused(format!("{}: {e}", named())))?;
    tempfile::Builder::new()
        .prefix(".dogfight-probe")
        .tempfile_in(dir)
        .map(drop)
        .map_err(|e| refused(format!("{}: not writable ({e})", named())))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn an_output_that_is_an_input_or_another_output_is_refused_before_writing() {
        let dir = tempfile::tempdir().unwrap();
        let input = dir.path().join("s.toml");
        std::fs::write(&input, "x").unwrap();
        // The same file by another spelling.
        let other = dir.path().join(".").join("s.toml");
        let e = check(&[("--scenario", &input)], &[("--csv", &other)]).unwrap_err();
        assert!(matches!(&e, FileError::Refused(m) if m.contains("is the input --scenario")));
        #[cfg(unix)]
        {
            let link = dir.path().join("link.csv");
            std::os::unix::fs::symlink(&input, &link).unwrap();
            assert!(check(&[("--scenario", &input)], &[("--csv", &link)]).is_err());
        }
        let out = dir.path().join("a.csv");
        let e = check(&[], &[("--csv", &out), ("--acmi", &out)]).unwrap_err();
        assert!(matches!(&e, FileError::Refused(m) if m.contains("also the output of --csv")));
        let e = check(&[], &[("--csv", dir.path())]).unwrap_err();
        assert!(matches!(&e, FileError::Refused(m) if m.contains("is a directory")));
        assert!(check(&[("--scenario", &input)], &[("--csv", &out)]).is_ok());
        assert_eq!(std::fs::read(&input).unwrap(), b"x");
    }

    #[test]
    fn a_failed_write_leaves_the_old_file_whole() {
        let dir = tempfile::tempdir().unwrap();
        let out = dir.path().join("a.csv");
        std::fs::write(&out, "good").unwrap();
        let e = write_file("--csv", &out, |w| {
            w.write_all(b"half")?;
            Err(std::io::Error::other("disk full"))
        })
        .unwrap_err();
        assert_eq!(
            e,
            FileError::Failed(format!("writing {}: disk full", out.display()))
        );
        assert_eq!(std::fs::read(&out).unwrap(), b"good");
        // No temporary file is left behind.
        assert_eq!(std::fs::read_dir(dir.path()).unwrap().count(), 1);
        write_file("--csv", &out, |w| w.write_all(b"new")).unwrap();
        assert_eq!(std::fs::read(&out).unwrap(), b"new");
    }
}
