//! `adhfit fit --batch`: every curve fitted on its own, in parallel, with a progress bar on a
//! terminal; one summary row per curve; a failed curve is reported and the batch goes on.

use std::path::{Path, PathBuf};
use std::process::ExitCode;

use adhfit::fit::{fit, FitReport, Prepared};
use anyhow::{bail, Context, Result};
use indicatif::{ProgressBar, ProgressStyle};
use rayon::prelude::*;
use serde::Serialize;

use crate::cli::output::{check_outputs, write_atomic};

/// One curve of a batch.
#[derive(Serialize)]
struct Row {
    file: String,
    /// `converged`, `not_converged` or `failed`.
    status: &'static str,
    error: Option<String>,
    report: Option<FitReport>,
}

/// The data files named by `inputs`: files as given, directories expanded to their `.csv`,
/// `.tsv`, `.tab` and `.txt` files (sorted, not recursive).
pub fn expand(inputs: &[PathBuf]) -> Result<Vec<PathBuf>> {
    let mut out = Vec::new();
    for p in inputs {
        if p.is_dir() {
            let mut files: Vec<PathBuf> = std::fs::read_dir(p)
                .with_context(|| format!("reading the directory {}", p.display()))?
                .filter_map(|e| e.ok().map(|e| e.path()))
                .filter(|f| f.is_file() && adhfit::io::registry::is_curve_file(f))
                .collect();
            files.sort();
            if files.is_empty() {
                bail!("{}: no .csv, .tsv, .tab or .txt files", p.display());
            }
            out.extend(files);
        } else {
            out.push(p.clone());
        }
    }
    Ok(out)
}

/// Fits the one curve `file` with the batch's plan.
fn one(plan: &Prepared<'_>, file: &Path) -> Row {
    // As anyhow errors, so that `{e:#}` prints the causes (an I/O error's) as before.
    let run: Result<FitReport> = plan
        .objective(&[file.to_path_buf()])
        .and_then(|(obj, opts)| fit(&obj, &opts))
        .map_err(anyhow::Error::from);
    let file = file.display().to_string();
    match run {
        Ok(r) => Row {
            file,
            status: if r.converged {
                "converged"
            } else {
                "not_converged"
            },
            error: None,
            report: Some(r),
        },
        Err(e) => Row {
            file,
            status: "failed",
            error: Some(format!("{e:#}")),
            report: None,
        },
    }
}

fn csv_cell(s: &str) -> String {
    if s.contains([',', '"', '\n']) {
        format!("\"{}\"", s.replace('"', "\"\""))
    } else {
        s.to_string()
    }
}

fn summary_csv(rows: &[Row], free: &[String]) -> String {
    let mut s = String::from("file,status");
    for f in free {
        s += &format!(",{f},{f}_std_error");
    }
    s += ",rms_N,r2,warnings,error\n";
    for r in rows {
        s += &format!("{},{}", csv_cell(&r.file), r.status);
        match &r.report {
            Some(rep) => {
                for (_, e) in &rep.parameters {
                    s += &format!(
                        ",{:e},{}",
                        e.value,
                        e.std_error.map_or(String::new(), |x| format!("{x:e}"))
                    );
                }
                let ex = &rep.experiments[0];
                s += &format!(
                    ",{:e},{},{},",
                    ex.rms,
                    ex.r2.map_or(String::new(), |x| x.to_string()),
                    csv_cell(&rep.warnings.join("; "))
                );
            }
            None => {
                s += &",".repeat(2 * free.len() + 3);
                s += &format!(",{}", csv_cell(r.error.as_deref().unwrap_or("")));
            }
        }
        s.push('\n');
    }
    s
}

/// What a batch reads and writes, from `fit`'s flags.
pub struct Batch<'a> {
    /// Curve files or directories of them.
    pub inputs: &'a [PathBuf],
    /// The scenario file, where given (an input that no output may replace).
    pub scenario: Option<&'a Path>,
    /// JSON with every curve's row.
    pub output: Option<&'a Path>,
    /// CSV with a row per curve.
    pub summary: Option<&'a Path>,
    /// Threads (default: all cores).
    pub jobs: Option<usize>,
    /// No progress bar and no table.
    pub quiet: bool,
    /// Print the JSON rows on stdout instead of the table.
    pub json: bool,
}

/// Runs the batch `a` of `plan` (already prepared, so a bad setting is refused once): exit 0
/// when every curve converged, 1 when any did not or failed.
pub fn run_batch(a: &Batch<'_>, plan: &Prepared<'_>, force: bool) -> Result<ExitCode> {
    let files = expand(a.inputs)?;
    if files.is_empty() {
        bail!("--batch: give curve files or a directory");
    }
    let outputs: Vec<&Path> = [a.output, a.summary].into_iter().flatten().collect();
    let inputs: Vec<&Path> = files
        .iter()
        .map(PathBuf::as_path)
        .chain(a.scenario)
        .collect();
    check_outputs(&outputs, &inputs, force)?;
    let jobs = a
        .jobs
        .unwrap_or_else(|| std::thread::available_parallelism().map_or(1, |n| n.get()));
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(jobs.max(1))
        .build()?;
    // Drawn on stderr only when it is a terminal; hidden when piped.
    let bar = if a.quiet {
        ProgressBar::hidden()
    } else {
        ProgressBar::new(files.len() as u64)
    };
    bar.set_style(
        ProgressStyle::with_template("{bar:40} {pos}/{len} curves, {elapsed} (eta {eta}) {msg}")
            .unwrap_or_else(|_| ProgressStyle::default_bar()),
    );
    let rows: Vec<Row> = pool.install(|| {
        files
            .par_iter()
            .map(|f| {
                let r = one(plan, f);
                bar.inc(1);
                r
            })
            .collect()
    });
    bar.finish_and_clear();
    let free: Vec<String> = rows
        .iter()
        .find_map(|r| r.report.as_ref().map(|r| r.free.clone()))
        .unwrap_or_default();
    if let Some(p) = a.output {
        write_atomic(p, serde_json::to_string_pretty(&rows)?.as_bytes())?;
    }
    if let Some(p) = a.summary {
        write_atomic(p, summary_csv(&rows, &free).as_bytes())?;
    }
    let bad = rows.iter().filter(|r| r.status != "converged").count();
    if a.json {
        println!("{}", serde_json::to_string_pretty(&rows)?);
    } else if !a.quiet {
        for r in &rows {
            match (&r.report, &r.error) {
                (Some(rep), _) => {
                    let vals: Vec<String> = rep
                        .parameters
                        .iter()
                        .map(|(n, e)| format!("{n} {:.4e}", e.value))
                        .collect();
                    println!(
                        "{}: {} ({}; rms {:.3e} N; {} warnings)",
                        r.file,
                        r.status,
                        vals.join(", "),
                        rep.experiments[0].rms,
                        rep.warnings.len()
                    );
                }
                (None, Some(e)) => println!("{}: failed: {e}", r.file),
                (None, None) => println!("{}: failed", r.file),
            }
        }
        println!(
            "{} curves, {} converged, {bad} not",
            rows.len(),
            rows.len() - bad
        );
    }
    Ok(if bad == 0 {
        ExitCode::SUCCESS
    } else {
        ExitCode::from(1)
    })
}
