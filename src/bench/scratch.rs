//! A scratch directory for the files the bench reads its inputs from (the shipped real curves,
//! the synthetic QI map): created under the system's temporary directory, removed with
//! everything in it when dropped.

use std::path::{Path, PathBuf};
use std::time::{SystemTime, UNIX_EPOCH};

use adhfit::error::{Error, Result};

/// A directory of its own under [`std::env::temp_dir`], removed on drop.
#[derive(Debug)]
pub(super) struct Scratch {
    path: PathBuf,
}

impl Scratch {
    /// Creates `adhfit-bench-PID-NANOS` in the temporary directory (refused if it exists).
    ///
    /// # Errors
    /// The directory cannot be created (the error names it).
    pub(super) fn new() -> Result<Self> {
        let nanos = SystemTime::now()
            .duration_since(UNIX_EPOCH)
            .map_or(0, |d| d.as_nanos());
        let path =
            std::env::temp_dir().join(format!("adhfit-bench-{}-{nanos}", std::process::id()));
        std::fs::create_dir(&path).map_err(|source| Error::Io {
            path: path.clone(),
            source,
        })?;
        Ok(Scratch { path })
    }

    /// The directory.
    pub(super) fn path(&self) -> &Path {
        &self.path
    }

    /// Writes `bytes` to the file `name` in the directory and returns its path.
    ///
    /// # Errors
    /// The file cannot be written (the error names it).
    pub(super) fn write(&self, name: &str, bytes: &[u8]) -> Result<PathBuf> {
        let path = self.path.join(name);
        std::fs::write(&path, bytes).map_err(|source| Error::Io {
            path: path.clone(),
            source,
        })?;
        Ok(path)
    }
}

impl Drop for Scratch {
    fn drop(&mut self) {
        // Best effort: a leftover directory in the temporary directory is no failure.
        let _ = std::fs::remove_dir_all(&self.path);
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn files_written_there_go_with_the_directory() {
        let s = Scratch::new().unwrap();
        let f = s.write("a.txt", b"x").unwrap();
        assert_eq!(std::fs::read(&f).unwrap(), b"x");
        let dir = s.path().to_path_buf();
        drop(s);
        assert!(!dir.exists() && !f.exists());
    }
}
