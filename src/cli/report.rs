//! `fit --report DIR`: the directory checked and created before the fit (so that a directory
//! that cannot be written is refused, exit 2, before any work and with nothing written), the
//! files it will hold, and the run's settings and title for the page, which the library
//! writes (`adhfit::plot::write_report`).

use std::path::{Path, PathBuf};

use adhfit::fit::Prepared;
use adhfit::plot::{plan_settings, Setting};
use anyhow::{bail, Context, Result};

/// Refuses a `--report` directory that is a file, or under one, before anything is created.
pub(crate) fn check_report_dir(dir: &Path) -> Result<()> {
    if dir.exists() && !dir.is_dir() {
        bail!(
            "--report {}: it is a file, not a directory (the report is written as \
             DIR/index.html)",
            dir.display()
        );
    }
    let mut up = dir.parent();
    while let Some(p) = up.filter(|p| !p.as_os_str().is_empty()) {
        if p.exists() {
            if !p.is_dir() {
                bail!(
                    "--report {}: {} is a file, so the directory cannot be created",
                    dir.display(),
                    p.display()
                );
            }
            break;
        }
        up = p.parent();
    }
    Ok(())
}

/// Creates the `--report` directory and checks that a file can be written in it; a
/// directory created here is removed again if it cannot be written.
pub(crate) fn create_report_dir(dir: &Path) -> Result<()> {
    check_report_dir(dir)?;
    let existed = dir.is_dir();
    std::fs::create_dir_all(dir)
        .with_context(|| format!("--report {}: cannot create the directory", dir.display()))?;
    let probe = dir.join(format!(".adhfit-report-check.{}", std::process::id()));
    match std::fs::write(&probe, b"") {
        Ok(()) => {
            let _ = std::fs::remove_file(&probe);
            Ok(())
        }
        Err(e) => {
            if !existed {
                let _ = std::fs::remove_dir(dir);
            }
            bail!(
                "--report {}: cannot write into the directory: {e}",
                dir.display()
            )
        }
    }
}

/// The files `--report DIR` writes: `index.html`, and `map.csv` for a batch unless
/// `--map-plot` writes it into the same directory.
pub(crate) fn report_outputs(dir: &Path, map_csv: bool) -> Vec<PathBuf> {
    let mut v = vec![dir.join("index.html")];
    if map_csv {
        v.push(dir.join("map.csv"));
    }
    v
}

/// The page's title: the inputs' names (the first three, then how many more).
pub(crate) fn title(inputs: &[PathBuf]) -> String {
    let names: Vec<String> = (inputs.iter().take(3))
        .map(|p| {
            p.file_name().map_or(p.display().to_string(), |n| {
                n.to_string_lossy().into_owned()
            })
        })
        .collect();
    match inputs.len() {
        n if n > 3 => format!("{} and {} more", names.join(", "), n - 3),
        _ => names.join(", "),
    }
}

/// The run's settings: the command line as given, then the plan's ([`plan_settings`]).
pub(crate) fn settings(prepared: &Prepared<'_>) -> Vec<Setting> {
    let quote = |a: String| match a
        .chars()
        .all(|c| c.is_ascii_alphanumeric() || "-_./=:,+@".contains(c))
    {
        true => a,
        false => format!("'{}'", a.replace('\'', "'\\''")),
    };
    let args: Vec<String> = (std::env::args_os().skip(1))
        .map(|a| quote(a.to_string_lossy().into_owned()))
        .collect();
    let mut v = vec![Setting {
        name: "command".into(),
        value: format!("adhfit {}", args.join(" ")),
    }];
    v.extend(plan_settings(prepared));
    v
}
