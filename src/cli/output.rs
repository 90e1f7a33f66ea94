//! Outputs that never lose data: checked before any work (never over an input, never over an
//! existing file unless `--force`, never twice), then written atomically (temporary file +
//! rename), so a failed or interrupted run leaves what was there before.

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

/// Checks the outputs of a run before it starts: none is one of the `inputs` (refused even
/// with `force`), none is named twice, each one's directory exists, and none exists already
/// unless `force`.
pub fn check_outputs(outputs: &[&Path], inputs: &[&Path], force: bool) -> Result<()> {
    for (i, out) in outputs.iter().enumerate() {
        for input in inputs {
            refuse_input(out, input)?;
        }
        if outputs[..i].iter().any(|o| same(o, out)) {
            bail!("{} is given as two outputs", out.display());
        }
        let dir = match out.parent() {
            Some(d) if !d.as_os_str().is_empty() => d,
            _ => Path::new("."),
        };
        if !dir.is_dir() {
            bail!(
                "cannot write {}: the directory {} does not exist",
                out.display(),
                dir.display()
            );
        }
        if out.is_dir() {
            bail!("cannot write {}: it is a directory", out.display());
        }
        if !force && out.exists() {
            bail!(
                "{} exists: refusing to overwrite it (give --force to replace it, or another name)",
                out.display()
            );
        }
    }
    Ok(())
}

/// Whether two paths name the same file (the same text, or the same existing file).
fn same(a: &Path, b: &Path) -> bool {
    a == b || matches!((a.canonicalize(), b.canonicalize()), (Ok(x), Ok(y)) if x == y)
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
