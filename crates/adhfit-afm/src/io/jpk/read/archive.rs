//! The JPK container (JPK.md §2): an ordinary ZIP archive, stored and deflated entries mixed,
//! invalid DOS timestamps tolerated (never read). Entries are read whole, up to a bound, so a
//! hostile archive declaring huge sizes cannot exhaust memory; every error names the entry.
//! An open archive is cheap to clone (the central directory is shared, each clone reads the
//! file at its own position), so the threads of a map batch read curves side by side.

use std::fs::File;
use std::io::{Read, Seek, SeekFrom};
use std::path::Path;
use std::sync::Arc;

use crate::io::text::lines::Failure;

/// The largest entry read [bytes]: 256 MiB, far above any single-curve channel (a 10⁷-point
/// `long` channel is 80 MB).
pub(crate) const MAX_ENTRY: u64 = 256 << 20;

/// An open file read at a position of its own: clones share the file handle, not the position
/// (positioned reads, no seek of the shared handle). Small reads (the central directory's
/// records) go through a buffer of [`BUFFER`] bytes, which a clone starts without (it is a
/// cache of the file's bytes: a batch clones the file per curve and reads elsewhere in it).
#[derive(Debug)]
pub(crate) struct SharedFile {
    file: Arc<File>,
    pos: u64,
    len: u64,
    /// Bytes of the file from `buf_start` on.
    buf: Vec<u8>,
    buf_start: u64,
}

/// Size of a [`SharedFile`]'s read buffer [bytes].
const BUFFER: usize = 16 << 10;

impl SharedFile {
    fn open(path: &Path) -> std::io::Result<Self> {
        let file = File::open(path)?;
        let len = file.metadata()?.len();
        Ok(SharedFile {
            file: Arc::new(file),
            pos: 0,
            len,
            buf: Vec::new(),
            buf_start: 0,
        })
    }
}

impl Clone for SharedFile {
    fn clone(&self) -> Self {
        SharedFile {
            file: Arc::clone(&self.file),
            pos: self.pos,
            len: self.len,
            buf: Vec::new(),
            buf_start: 0,
        }
    }
}

impl Read for SharedFile {
    fn read(&mut self, out: &mut [u8]) -> std::io::Result<usize> {
        let in_buffer = |s: &Self| {
            let off = s.pos.checked_sub(s.buf_start)?;
            let off = usize::try_from(off).ok()?;
            (off < s.buf.len()).then_some(off)
        };
        let off = match in_buffer(self) {
            Some(off) => off,
            None if out.len() >= BUFFER => {
                let n = read_at(&self.file, out, self.pos)?;
                self.pos += n as u64;
                return Ok(n);
            }
            None => {
                self.buf.resize(BUFFER, 0);
                let n = read_at(&self.file, &mut self.buf, self.pos)?;
                self.buf.truncate(n);
                self.buf_start = self.pos;
                if n == 0 {
                    return Ok(0);
                }
                0
            }
        };
        let n = out.len().min(self.buf.len() - off);
        out[..n].copy_from_slice(&self.buf[off..off + n]);
        self.pos += n as u64;
        Ok(n)
    }
}

impl Seek for SharedFile {
    fn seek(&mut self, to: SeekFrom) -> std::io::Result<u64> {
        let new = match to {
            SeekFrom::Start(p) => Some(p),
            SeekFrom::End(d) => self.len.checked_add_signed(d),
            SeekFrom::Current(d) => self.pos.checked_add_signed(d),
        };
        let invalid = || std::io::Error::new(std::io::ErrorKind::InvalidInput, "seek before 0");
        self.pos = new.ok_or_else(invalid)?;
        Ok(self.pos)
    }
}

#[cfg(unix)]
fn read_at(file: &File, buf: &mut [u8], pos: u64) -> std::io::Result<usize> {
    std::os::unix::fs::FileExt::read_at(file, buf, pos)
}

#[cfg(windows)]
fn read_at(file: &File, buf: &mut [u8], pos: u64) -> std::io::Result<usize> {
    std::os::windows::fs::FileExt::seek_read(file, buf, pos)
}

/// An open JPK archive and its entry names, sorted.
#[derive(Clone)]
pub(crate) struct Archive {
    zip: zip::ZipArchive<SharedFile>,
    names: Arc<Vec<String>>,
}

impl Archive {
    /// Opens `path` as a ZIP archive.
    ///
    /// # Errors
    /// [`Failure::Io`] if the file cannot be opened, a message if it is not a readable ZIP
    /// archive (truncated, not a ZIP at all).
    pub(crate) fn open(path: &Path) -> Result<Self, Failure> {
        let file = SharedFile::open(path).map_err(Failure::Io)?;
        let zip = zip::ZipArchive::new(file).map_err(|e| {
            format!(
                "not a readable JPK archive (a JPK file is a ZIP archive: {e}; is it truncated?)"
            )
        })?;
        let mut names: Vec<String> = zip.file_names().map(str::to_string).collect();
        names.sort();
        let names = Arc::new(names);
        Ok(Archive { zip, names })
    }

    /// The entry names, sorted by code point.
    pub(crate) fn names(&self) -> &[String] {
        &self.names
    }

    /// Whether the folder `dir` (ending in `/`) exists: as a directory record (which JPK
    /// writes) or implied by an entry inside it.
    pub(crate) fn has_dir(&self, dir: &str) -> bool {
        let from = self.names.partition_point(|n| n.as_str() < dir);
        self.names.get(from).is_some_and(|n| n.starts_with(dir))
    }

    /// Whether the entry `name` exists.
    pub(crate) fn has(&self, name: &str) -> bool {
        self.names
            .binary_search_by(|n| n.as_str().cmp(name))
            .is_ok()
    }

    /// The size [bytes] entry `name` declares (uncompressed), without reading its data.
    ///
    /// # Errors
    /// A message naming the entry if it is missing or its header cannot be read.
    pub(crate) fn declared_size(&mut self, name: &str) -> Result<u64, Failure> {
        let entry =
            (self.zip.by_name(name)).map_err(|e| Failure::Msg(format!("entry {name}: {e}")))?;
        Ok(entry.size())
    }

    /// The bytes of entry `name`, at most `limit` of them (and never more than [`MAX_ENTRY`]).
    ///
    /// # Errors
    /// A message naming the entry if it is missing, corrupt, or larger than the limit.
    pub(crate) fn read(&mut self, name: &str, limit: u64) -> Result<Vec<u8>, Failure> {
        let limit = limit.min(MAX_ENTRY);
        let fail = |why: String| Failure::Msg(format!("entry {name}: {why}"));
        let entry = self.zip.by_name(name).map_err(|e| fail(e.to_string()))?;
        let declared = entry.size();
        if declared > limit {
            return Err(fail(format!(
                "declares {declared} bytes, more than the {limit} expected"
            )));
        }
        // Capacity from the (checked) declared size; the read itself is bounded by `limit + 1`.
        let mut bytes = Vec::with_capacity(usize::try_from(declared).unwrap_or(0));
        let mut bounded = entry.take(limit + 1);
        bounded
            .read_to_end(&mut bytes)
            .map_err(|e| fail(format!("cannot be read ({e}); is the archive corrupt?")))?;
        if bytes.len() as u64 > limit {
            return Err(fail(format!("holds more than the {limit} bytes expected")));
        }
        Ok(bytes)
    }
}
