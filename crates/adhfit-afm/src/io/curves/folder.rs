//! The curve files that a list of inputs names ([`curve_files`]): files as given, folders
//! expanded to the files in them that the registry recognises, the others listed as skipped.
//! The command line (`adhfit fit DIR`, `--batch`) and Python (`adhfit.fit_map(DIR)`) expand
//! their inputs with it, so both refuse the same inputs with the same words.

use std::path::{Path, PathBuf};

use crate::io::curves::registry::{extension_list, recognise, Recognised};
use adhfit_core::error::{Error, Result};

/// A file of a folder that is not a curve file, and why.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Skipped {
    /// The file.
    pub file: PathBuf,
    /// Why it is not a curve file.
    pub reason: String,
}

/// The files that inputs name.
#[derive(Clone, Debug, Default, PartialEq, Eq)]
pub struct CurveFiles {
    /// Files as given, and the curve files of each folder (sorted, not recursive).
    pub files: Vec<PathBuf>,
    /// The files of the folders that no curve format recognises (extension, then content).
    pub skipped: Vec<Skipped>,
}

/// The data files named by `inputs`: files as given (read whatever their name or content, so
/// that a file that is not a curve is an error when it is read), folders expanded to the
/// files that a registered curve format recognises ([`recognise`]: extension, then the first
/// lines); the others are listed as skipped.
///
/// # Errors
/// [`Error::Io`] naming an input that does not exist (before any other is looked at), or a
/// folder or file that cannot be read; [`Error::Parse`] naming a folder that holds no curve
/// file, with every extension the registry reads.
pub fn curve_files(inputs: &[PathBuf]) -> Result<CurveFiles> {
    if let Some(p) = inputs.iter().find(|p| !p.exists()) {
        return Err(Error::Io {
            path: p.clone(),
            source: std::io::Error::new(std::io::ErrorKind::NotFound, "no such file or folder"),
        });
    }
    let mut out = CurveFiles::default();
    for p in inputs {
        match p.is_dir() {
            true => folder(p, &mut out)?,
            false => out.files.push(p.clone()),
        }
    }
    Ok(out)
}

/// Adds the curve files of folder `dir` to `out`, and the others to its skipped files.
fn folder(dir: &Path, out: &mut CurveFiles) -> Result<()> {
    let io = |source| Error::Io {
        path: dir.to_path_buf(),
        source,
    };
    let mut entries: Vec<PathBuf> = std::fs::read_dir(dir)
        .map_err(io)?
        .filter_map(|e| e.ok().map(|e| e.path()))
        .filter(|f| f.is_file())
        .collect();
    entries.sort();
    let before = out.files.len();
    for f in entries {
        match recognise(&f)? {
            Recognised::Curve => out.files.push(f),
            Recognised::Not(reason) => out.skipped.push(Skipped { file: f, reason }),
        }
    }
    if out.files.len() == before {
        return Err(Error::Parse {
            path: dir.to_path_buf(),
            message: format!(
                "no curve files (files ending in {}, whose content a curve format \
                 recognises)",
                extension_list()
            ),
        });
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn folders_expand_and_missing_inputs_are_refused() {
        let dir = tempfile::tempdir().unwrap();
        let d = dir.path();
        std::fs::write(d.join("b.csv"), "h_nm,force_nN\n0,0\n").unwrap();
        std::fs::write(d.join("a.txt"), "notes\n").unwrap();
        let got = curve_files(&[d.to_path_buf()]).unwrap();
        assert_eq!(got.files, vec![d.join("b.csv")]);
        assert_eq!(got.skipped.len(), 1);
        assert_eq!(got.skipped[0].file, d.join("a.txt"));

        // A missing input is refused first, by name.
        let missing = d.join("nowhere");
        let e = curve_files(&[d.to_path_buf(), missing.clone()]).unwrap_err();
        assert!(
            matches!(&e, Error::Io { path, .. } if *path == missing),
            "{e}"
        );
        assert!(e.to_string().contains("no such file or folder"), "{e}");

        // A folder without curves names every extension the registry reads.
        let empty = d.join("empty");
        std::fs::create_dir(&empty).unwrap();
        let e = curve_files(&[empty]).unwrap_err().to_string();
        for x in [
            ".csv",
            ".tsv",
            ".tab",
            ".txt",
            ".jpk-force",
            ".jpk-force-map",
            ".jpk-qi-data",
            ".jpk-qi-series",
        ] {
            assert!(e.contains(x), "{x} in {e}");
        }
    }
}
