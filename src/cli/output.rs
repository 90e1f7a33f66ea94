//! Outputs that never lose data: atomic writes (temporary file + rename), never over an input.

use anyhow::{bail, Context, Result};
use std::io::Write;
use std::path::{Path, PathBuf};

/// Refuses to write `out` over the input file `input`.
pub fn refuse_input(out: &Path, input: &Path) -> Result<()> {
    if let (Ok(a), Ok(b)) = (out.canonicalize(), input.canonicalize()) {
        if a == b {
            bail!("refusing to overwrite the input {}", input.display());
        }
    }
    Ok(())
}

/// A file written next to its destination and renamed into place only on success, so that a
/// failed run leaves no partial output.
pub struct TempFile {
    tmp: PathBuf,
    dest: PathBuf,
    file: Option<std::fs::File>,
}

impl TempFile {
    pub fn create(dest: &Path) -> Result<Self> {
        let name = dest
            .file_name()
            .with_context(|| format!("{}: not a file name", dest.display()))?;
        let tmp = dest.with_file_name(format!(
            ".{}.{}.tmp",
            name.to_string_lossy(),
            std::process::id()
        ));
        let file = std::fs::File::create(&tmp)
            .with_context(|| format!("cannot create {}", dest.display()))?;
        Ok(TempFile {
            tmp,
            dest: dest.to_path_buf(),
            file: Some(file),
        })
    }

    pub fn file(&self) -> &std::fs::File {
        self.file.as_ref().expect("open until commit")
    }

    pub fn commit(mut self) -> Result<()> {
        if let Some(f) = self.file.take() {
            f.sync_all()?;
        }
        std::fs::rename(&self.tmp, &self.dest)?;
        Ok(())
    }
}

impl Drop for TempFile {
    fn drop(&mut self) {
        if self.file.is_some() || self.tmp.exists() {
            let _ = std::fs::remove_file(&self.tmp);
        }
    }
}

pub fn write_atomic(dest: &Path, bytes: &[u8]) -> Result<()> {
    let t = TempFile::create(dest)?;
    t.file().write_all(bytes)?;
    t.commit()
        .with_context(|| format!("writing {}", dest.display()))
}
