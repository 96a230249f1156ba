//! Outputs never overwrite inputs, and are known to be writable before any work starts.
//!
//! [`check`] compares every output path with every input path and with the other outputs
//! (canonical paths, and on Unix the device and inode, so that a symbolic or hard link is the
//! same file), refuses a directory where a file is wanted, and checks that each output's
//! directory exists and takes a new file (an existing file must be writable). Single files are
//! then written by [`crate::cmd::write_file`] to a temporary file in the same directory and
//! renamed over the target, so that a failure never leaves half a file in place of a good one.

use std::fs::OpenOptions;
use std::path::{Path, PathBuf};

use crate::error::{CliError, Result};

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
                return Err(CliError::usage(format!(
                    "{oflag} {}: is the input {iflag} {}; write the output elsewhere",
                    out.display(),
                    input.display()
                )));
            }
        }
        for (oflag2, out2) in &outputs[..k] {
            if same(out, out2) {
                return Err(CliError::usage(format!(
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
        Ok(m) if m.is_dir() => Err(CliError::usage(format!(
            "{}: is a directory; give a file name",
            named()
        ))),
        Ok(_) => OpenOptions::new()
            .write(true)
            .open(path)
            .map(drop)
            .map_err(|e| CliError::usage(format!("{}: cannot be written ({e})", named()))),
        Err(_) => {
            let dir = match path.parent() {
                Some(d) if !d.as_os_str().is_empty() => d,
                _ => Path::new("."),
            };
            if !dir.is_dir() {
                return Err(CliError::usage(format!(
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
                    CliError::usage(format!(
                        "{}: the directory {} does not take new files ({e})",
                        named(),
                        dir.display()
                    ))
                })
        }
    }
}
