//! Outputs written under a temporary name next to their destination and renamed into place
//! only on success, so a failed or interrupted run leaves what was there before.

use std::path::{Path, PathBuf};

use adhfit_core::error::{Error, Result};

/// A destination and the temporary path to write it under; the temporary file is removed
/// unless [`Staged::commit`] renames it into place.
#[derive(Debug)]
pub struct Staged {
    /// Where to write: `.NAME.PID.tmp` in the destination's directory.
    pub tmp: PathBuf,
    dest: PathBuf,
    done: bool,
}

impl Staged {
    /// Stages `dest` (nothing is created yet).
    pub fn new(dest: &Path) -> Self {
        let name = dest
            .file_name()
            .map_or("output".into(), |n| n.to_string_lossy());
        let tmp = dest.with_file_name(format!(".{name}.{}.tmp", std::process::id()));
        Staged {
            tmp,
            dest: dest.to_path_buf(),
            done: false,
        }
    }

    /// The destination.
    pub fn dest(&self) -> &Path {
        &self.dest
    }

    /// Renames the temporary file over the destination.
    ///
    /// # Errors
    /// [`Error::Io`] naming the destination if the rename fails.
    pub fn commit(mut self) -> Result<()> {
        std::fs::rename(&self.tmp, &self.dest).map_err(|source| Error::Io {
            path: self.dest.clone(),
            source,
        })?;
        self.done = true;
        Ok(())
    }
}

impl Drop for Staged {
    fn drop(&mut self) {
        if !self.done {
            let _ = std::fs::remove_file(&self.tmp);
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn committed_replaces_the_destination_and_dropped_leaves_it() {
        let dir = tempfile::tempdir().unwrap();
        let dest = dir.path().join("out.txt");
        std::fs::write(&dest, "old").unwrap();
        let s = Staged::new(&dest);
        std::fs::write(&s.tmp, "half").unwrap();
        drop(s);
        assert_eq!(std::fs::read_to_string(&dest).unwrap(), "old");
        let s = Staged::new(&dest);
        std::fs::write(&s.tmp, "new").unwrap();
        s.commit().unwrap();
        assert_eq!(std::fs::read_to_string(&dest).unwrap(), "new");
        assert_eq!(std::fs::read_dir(dir.path()).unwrap().count(), 1);
    }
}
