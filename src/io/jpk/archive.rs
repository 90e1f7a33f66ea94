//! The JPK container (JPK.md §2): an ordinary ZIP archive, stored and deflated entries mixed,
//! invalid DOS timestamps tolerated (never read). Entries are read whole, up to a bound, so a
//! hostile archive declaring huge sizes cannot exhaust memory; every error names the entry.

use std::fs::File;
use std::io::{BufReader, Read};
use std::path::Path;

use crate::io::lines::Failure;

/// The largest entry read [bytes]: 256 MiB, far above any single-curve channel (a 10⁷-point
/// `long` channel is 80 MB).
pub(crate) const MAX_ENTRY: u64 = 256 << 20;

/// An open JPK archive and its entry names, sorted.
pub(crate) struct Archive {
    zip: zip::ZipArchive<BufReader<File>>,
    names: Vec<String>,
}

impl Archive {
    /// Opens `path` as a ZIP archive.
    ///
    /// # Errors
    /// [`Failure::Io`] if the file cannot be opened, a message if it is not a readable ZIP
    /// archive (truncated, not a ZIP at all).
    pub(crate) fn open(path: &Path) -> Result<Self, Failure> {
        let file = File::open(path).map_err(Failure::Io)?;
        let zip = zip::ZipArchive::new(BufReader::new(file)).map_err(|e| {
            format!(
                "not a readable JPK archive (a JPK file is a ZIP archive: {e}; is it truncated?)"
            )
        })?;
        let mut names: Vec<String> = zip.file_names().map(str::to_string).collect();
        names.sort();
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
