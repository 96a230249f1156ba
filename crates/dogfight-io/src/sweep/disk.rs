//! The file-system seam of the sweep files: every byte a sweep writes (its sidecar, the
//! journal's header and rows, the Parquet file) goes through a [`Disk`], so that tests can
//! make the disk full after any number of bytes and check that `--resume` recovers.

use std::fs::File;
use std::io::{self, Write};
use std::path::Path;
use std::sync::atomic::{AtomicU64, Ordering};
use std::sync::Arc;

/// Where a sweep's files are written: the real file system ([`Disk::real`], the default), or
/// one that is full after a given number of bytes ([`Disk::full_after`], for tests).
#[derive(Debug, Clone, Default)]
pub struct Disk {
    /// Bytes that still fit, shared by the clones; `None`: the real disk's own limit.
    room: Option<Arc<AtomicU64>>,
}

impl Disk {
    /// The real file system.
    pub fn real() -> Disk {
        Disk::default()
    }

    /// A disk that is full once `bytes` more bytes have been written through this value or
    /// its clones: the write that crosses the limit writes what still fits and then fails with
    /// `ENOSPC` ("No space left on device"), as `write(2)` does on a full file system, and so
    /// does every later write.
    pub fn full_after(bytes: u64) -> Disk {
        Disk {
            room: Some(Arc::new(AtomicU64::new(bytes))),
        }
    }

    /// Bytes that still fit (`u64::MAX` for the real disk).
    pub fn room(&self) -> u64 {
        self.room
            .as_ref()
            .map_or(u64::MAX, |r| r.load(Ordering::SeqCst))
    }

    /// `w` writing through this disk.
    pub fn writer<W: Write>(&self, w: W) -> DiskWriter<W> {
        DiskWriter {
            inner: w,
            disk: self.clone(),
        }
    }

    /// Writes all of `buf` to `w` and flushes it, or fails as a full disk would.
    pub(crate) fn write_all(&self, w: &mut impl Write, buf: &[u8]) -> io::Result<()> {
        let mut d = self.writer(w);
        d.write_all(buf)?;
        d.flush()
    }

    /// Writes `bytes` to a new file `path` (truncating an old one) and syncs it.
    pub(crate) fn write_file(&self, path: &Path, bytes: &[u8]) -> io::Result<()> {
        let mut f = File::create(path)?;
        self.write_all(&mut f, bytes)?;
        f.sync_all()
    }
}

/// A writer whose bytes go through a [`Disk`].
pub struct DiskWriter<W> {
    inner: W,
    disk: Disk,
}

impl<W> DiskWriter<W> {
    /// The writer inside.
    pub fn into_inner(self) -> W {
        self.inner
    }
}

impl<W: Write> Write for DiskWriter<W> {
    fn write(&mut self, buf: &[u8]) -> io::Result<usize> {
        let Some(room) = &self.disk.room else {
            return self.inner.write(buf);
        };
        let left = room.load(Ordering::SeqCst);
        if left == 0 && !buf.is_empty() {
            return Err(io::Error::from_raw_os_error(28)); // ENOSPC
        }
        let n = buf.len().min(usize::try_from(left).unwrap_or(usize::MAX));
        let n = self.inner.write(&buf[..n])?;
        room.fetch_sub(n as u64, Ordering::SeqCst);
        Ok(n)
    }

    fn flush(&mut self) -> io::Result<()> {
        self.inner.flush()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_full_disk_writes_what_fits_then_fails_with_enospc() {
        let disk = Disk::full_after(5);
        let mut out = Vec::new();
        let e = disk.write_all(&mut out, b"abcdefgh").unwrap_err();
        assert_eq!(out, b"abcde");
        assert_eq!(e.raw_os_error(), Some(28));
        assert!(e.to_string().contains("No space left"), "{e}");
        // Clones share the room; every later write fails.
        let mut more = Vec::new();
        assert!(disk.clone().write_all(&mut more, b"x").is_err());
        assert!(more.is_empty());
        // The real disk lets everything through.
        let mut all = Vec::new();
        Disk::real().write_all(&mut all, b"abcdefgh").unwrap();
        assert_eq!(all, b"abcdefgh");
    }
}
