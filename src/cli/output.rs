//! Outputs that never lose data: checked before any work (never over an input, never over an
//! existing file unless `--force`, never twice), then written atomically (temporary file +
//! rename), so a failed or interrupted run leaves what was there before.
//!
//! The staging itself is the library's one mechanism, [`adhfit::io::Staged`] (the
//! figures use it too); this file adds only the command line's rules (`--force`, inputs) and
//! an open file over it, with the CLI's error contexts.

use anyhow::{bail, Context, Result};
use std::io::Write;
use std::path::Path;

use adhfit::io::Staged;

/// Refuses to write `out` over the input file `input`.
pub(crate) fn refuse_input(out: &Path, input: &Path) -> Result<()> {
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
pub(crate) fn check_outputs(outputs: &[&Path], inputs: &[&Path], force: bool) -> Result<()> {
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

/// Refuses a figure output `path` of `flag` that does not end in `.svg` (the figures are SVG
/// only), before any work.
pub(crate) fn check_svg(flag: &str, path: Option<&Path>) -> Result<()> {
    match path {
        Some(p) => adhfit::plot::check_svg_path(p).with_context(|| flag.to_string()),
        None => Ok(()),
    }
}

/// Whether two paths name the same file (the same text, or the same existing file).
pub(crate) fn same(a: &Path, b: &Path) -> bool {
    a == b || matches!((a.canonicalize(), b.canonicalize()), (Ok(x), Ok(y)) if x == y)
}

/// An open file written under a temporary name next to its destination and renamed into
/// place only on success ([`Staged`]), so that a failed run leaves no partial output.
pub(crate) struct TempFile {
    staged: Staged,
    file: std::fs::File,
}

impl TempFile {
    /// Creates the temporary file of `dest` (nothing is at `dest` until [`TempFile::commit`]).
    pub(crate) fn create(dest: &Path) -> Result<Self> {
        let staged = Staged::new(dest);
        let file = std::fs::File::create(&staged.tmp)
            .with_context(|| format!("cannot create {}", dest.display()))?;
        Ok(TempFile { staged, file })
    }

    /// The open temporary file.
    pub(crate) fn file(&self) -> &std::fs::File {
        &self.file
    }

    /// Syncs the file and renames it into place (callers name the destination in errors).
    pub(crate) fn commit(self) -> Result<()> {
        self.file.sync_all()?;
        drop(self.file);
        Ok(self.staged.commit()?)
    }
}

/// Writes `bytes` to `dest` through a [`TempFile`].
pub(crate) fn write_atomic(dest: &Path, bytes: &[u8]) -> Result<()> {
    let t = TempFile::create(dest)?;
    t.file().write_all(bytes)?;
    t.commit()
        .with_context(|| format!("writing {}", dest.display()))
}
