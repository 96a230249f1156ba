//! Reading input files with a bound on what is read: no input is read without a size cap
//! (a `--scenario /dev/zero` is refused after the cap, not read forever), and tables are
//! also refused at the first line longer than [`MAX_LINE_BYTES`]. A leading UTF-8 byte order
//! mark is dropped from text, for JSON as for TOML.

use std::fs::File;
use std::io::{self, Read};
use std::path::Path;

/// The most bytes read of a scenario, initial-state, ranges or sidecar file (64 MiB).
pub const MAX_INPUT_BYTES: u64 = 64 << 20;
/// The most bytes read of a table: `sweep engage --from`, the CSV of `plot` (1 GiB).
pub const MAX_TABLE_BYTES: u64 = 1 << 30;
/// The longest line of a table (1 MiB): a row of a path or sweep CSV is under 2 KiB.
pub const MAX_LINE_BYTES: u64 = 1 << 20;

fn mib(n: u64) -> String {
    match n % (1 << 20) {
        0 => format!("{} MiB", n >> 20),
        _ => format!("{n} bytes"),
    }
}

/// A reader that fails once more than `cap` bytes, or a line longer than `line_cap` bytes,
/// have come through.
pub struct Capped<R> {
    inner: R,
    cap: u64,
    line_cap: Option<u64>,
    read: u64,
    line: u64,
}

impl<R: Read> Capped<R> {
    /// Caps `inner` at `cap` bytes and (if given) lines of `line_cap` bytes.
    pub fn new(inner: R, cap: u64, line_cap: Option<u64>) -> Self {
        Capped {
            inner,
            cap,
            line_cap,
            read: 0,
            line: 0,
        }
    }
}

impl<R: Read> Read for Capped<R> {
    fn read(&mut self, buf: &mut [u8]) -> io::Result<usize> {
        let n = self.inner.read(buf)?;
        self.read += n as u64;
        if self.read > self.cap {
            return Err(io::Error::new(
                io::ErrorKind::InvalidData,
                format!(
                    "larger than {}, the limit of this input (is it the right file?)",
                    mib(self.cap)
                ),
            ));
        }
        if let Some(lc) = self.line_cap {
            for &b in &buf[..n] {
                if b == b'\n' {
                    self.line = 0;
                } else {
                    self.line += 1;
                    if self.line > lc {
                        return Err(io::Error::new(
                            io::ErrorKind::InvalidData,
                            format!(
                                "a line longer than {}, the limit of a table row (is it a CSV?)",
                                mib(lc)
                            ),
                        ));
                    }
                }
            }
        }
        Ok(n)
    }
}

/// Opens `path` for reading, refusing a directory.
pub fn open(path: &Path) -> io::Result<File> {
    let f = File::open(path)?;
    if f.metadata()?.is_dir() {
        return Err(io::Error::new(
            io::ErrorKind::InvalidInput,
            "is a directory, not a file",
        ));
    }
    Ok(f)
}

/// Reads at most `cap` bytes of `path` (an error beyond), with lines of at most `line_cap`.
pub fn read_capped(path: &Path, cap: u64, line_cap: Option<u64>) -> io::Result<Vec<u8>> {
    let mut buf = Vec::new();
    Capped::new(open(path)?, cap, line_cap).read_to_end(&mut buf)?;
    Ok(buf)
}

/// Reads `path` as UTF-8 text of at most `cap` bytes, without a leading byte order mark.
pub fn read_text(path: &Path, cap: u64) -> io::Result<String> {
    let bytes = read_capped(path, cap, None)?;
    let mut s = String::from_utf8(bytes).map_err(|e| {
        io::Error::new(
            io::ErrorKind::InvalidData,
            format!(
                "not UTF-8 text (byte {} is not valid UTF-8)",
                e.utf8_error().valid_up_to()
            ),
        )
    })?;
    if s.starts_with('\u{feff}') {
        s.drain(..'\u{feff}'.len_utf8());
    }
    Ok(s)
}

/// `s` cut to about `max` characters for an error message (with how long it was), and its
/// control characters escaped (a raw CR or NUL never reaches the terminal).
pub fn clip(s: &str, max: usize) -> String {
    let n = s.chars().count();
    let mut out: String = s
        .chars()
        .take(max)
        .flat_map(|c| match c {
            '\n' => " ".chars().collect::<Vec<_>>(),
            c if c.is_control() => c.escape_default().collect(),
            c => vec![c],
        })
        .collect();
    if n > max {
        out.push_str(&format!("... ({n} characters)"));
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn caps_and_bom() {
        let mut f = tempfile::NamedTempFile::new().unwrap();
        std::io::Write::write_all(&mut f, "\u{feff}{\"a\": 1}".as_bytes()).unwrap();
        assert_eq!(read_text(f.path(), 100).unwrap(), "{\"a\": 1}");
        let e = read_text(f.path(), 4).unwrap_err().to_string();
        assert!(e.starts_with("larger than 4 bytes"), "{e}");
        let e = read_capped(
            Path::new("/dev/zero"),
            MAX_TABLE_BYTES,
            Some(MAX_LINE_BYTES),
        )
        .unwrap_err()
        .to_string();
        assert!(e.contains("a line longer than 1 MiB"), "{e}");
        let e = read_text(Path::new("/dev/zero"), MAX_INPUT_BYTES)
            .unwrap_err()
            .to_string();
        assert!(e.contains("larger than 64 MiB"), "{e}");
        let e = read_text(Path::new("/"), 10).unwrap_err().to_string();
        assert!(e.contains("is a directory"), "{e}");
    }

    #[test]
    fn clip_escapes_and_cuts() {
        assert_eq!(clip("a\rb\nc", 10), "a\\rb c");
        let long = "x".repeat(500);
        let c = clip(&long, 200);
        assert!(c.starts_with(&"x".repeat(200)) && c.ends_with("(500 characters)"));
    }
}
