//! `adhfit fit --batch`: every curve fitted on its own, in parallel, with a progress bar on a
//! terminal; one summary row per curve; a failed curve is reported and the batch goes on. A
//! directory stands for the files in it that a curve format recognises; the others are
//! reported as skipped on stderr, a line each (not with `--quiet`), and counted in the table's
//! last line (the JSON and the summary CSV keep a row per curve). An input that does not
//! exist is a usage error before anything is fitted or written.

use std::path::{Path, PathBuf};
use std::process::ExitCode;

use adhfit::fit::{fit_batch_shard, BatchRow, Prepared, Progress, Shard, Status, Verdict};
use adhfit::io::{curve_files, CurveFiles, Skipped};
use anyhow::{bail, Context, Result};
use indicatif::{ProgressBar, ProgressStyle};

use crate::cli::exit::verdict_exit;
use crate::cli::map::{
    baseline_cells, cell, depth_cells, depth_header, map_outputs, place, quality_cells, values,
    write_map, BASELINE, PLACE, QUALITY,
};
use crate::cli::output::{check_outputs, write_atomic};

/// The line on stderr for a skipped file.
fn say_skipped(s: &Skipped) {
    eprintln!("skipped {}: {}", s.file.display(), s.reason);
}

/// The curve files of `inputs` ([`curve_files`]: files as given, directories expanded to the
/// files a curve format recognises); each skipped file is reported on stderr unless `quiet`.
pub(crate) fn expand(inputs: &[PathBuf], quiet: bool) -> Result<Vec<PathBuf>> {
    let e = curve_files(inputs)?;
    if !quiet {
        e.skipped.iter().for_each(say_skipped);
    }
    Ok(e.files)
}

/// The progress bar as the batch's progress: a file found to hold more curves lengthens it.
struct Bar(ProgressBar);

impl Progress for Bar {
    fn found(&self, n: usize) {
        self.0.inc_length(n as u64);
    }
    fn done(&self) {
        self.0.inc(1);
    }
}

/// The summary CSV (RFC 4180 quoting by the csv crate): a row per curve with the values and
/// standard errors of `free`, RMS, R², the curve's index in its file, position and grid
/// index, contact point and baseline (each with its standard error), the warnings as one
/// cell holding a JSON array of strings (so that a warning's commas, semicolons and quotes
/// survive), the error, the verdict (`good`, `poor`, `failed`) and its reasons (a JSON array
/// of strings, as the warnings), with the quality rating 0–10 and the model before the
/// warnings. `status` keeps what the optimiser did (`converged`,
/// `not_converged`, `failed`). The columns of `windows` depth windows come last, as in
/// `map.csv`.
fn summary_csv(rows: &[BatchRow], free: &[String], windows: usize) -> Result<Vec<u8>> {
    let mut w = csv::Writer::from_writer(Vec::new());
    let mut header = vec!["file".to_string(), "status".into()];
    for f in free {
        header.push(f.clone());
        header.push(format!("{f}_std_error"));
    }
    header.extend(["rms_n", "r2"].map(String::from));
    header.extend(PLACE.iter().chain(&BASELINE).map(|s| s.to_string()));
    header.extend(QUALITY.map(String::from));
    header.extend(["warnings", "error", "verdict", "reasons"].map(String::from));
    header.extend(depth_header(windows));
    w.write_record(&header)?;
    for r in rows {
        let mut rec = vec![r.file.clone(), r.status.name().to_string()];
        let report = r.report.as_ref();
        rec.extend(values(report, free));
        match report.and_then(|rep| rep.experiments.first()) {
            Some(ex) => rec.extend([format!("{:e}", ex.rms), cell(ex.r2)]),
            None => rec.extend([String::new(), String::new()]),
        }
        rec.extend(place(r));
        rec.extend(baseline_cells(r));
        rec.extend(quality_cells(r));
        rec.push(match report {
            Some(rep) => serde_json::to_string(&rep.warnings)?,
            None => String::new(),
        });
        rec.push(r.error.clone().unwrap_or_default());
        rec.push(r.verdict.name().to_string());
        rec.push(serde_json::to_string(&r.reasons())?);
        rec.extend(depth_cells(r, windows));
        w.write_record(&rec)?;
    }
    w.into_inner().map_err(|e| anyhow::anyhow!("{e}"))
}

/// What a batch reads and writes, from `fit`'s flags.
pub(crate) struct Batch<'a> {
    /// Curve files or directories of them.
    pub inputs: &'a [PathBuf],
    /// The scenario or probe file, where given (an input that no output may replace).
    pub scenario: Option<&'a Path>,
    /// JSON with every curve's row.
    pub output: Option<&'a Path>,
    /// CSV with a row per curve.
    pub summary: Option<&'a Path>,
    /// Directory for `map.csv` and the heat maps.
    pub map_plot: Option<&'a Path>,
    /// The heat maps' colour scale.
    pub map_scale: adhfit::plot::ColourScale,
    /// Threads (default: all cores).
    pub jobs: Option<usize>,
    /// The share of the batch to fit (`--shard K/N`; default all of it).
    pub shard: Shard,
    /// No progress bar and no table.
    pub quiet: bool,
    /// Print the JSON rows on stdout instead of the table.
    pub json: bool,
    /// A poor verdict exits 0 instead of 3.
    pub accept_poor: bool,
}

/// Runs the batch `a` of `plan` (already prepared, so a bad setting is refused once): the exit
/// status of the worst verdict (failed 1, poor 3 or 0 with `--accept-poor`, good 0); each
/// curve that is not good is named on stderr with its reasons.
pub(crate) fn run_batch(a: &Batch<'_>, plan: &Prepared<'_>, force: bool) -> Result<ExitCode> {
    let CurveFiles { files, skipped } = curve_files(a.inputs)?;
    if files.is_empty() {
        bail!("--batch: give curve files or a directory");
    }
    // The plan's free quantities (for `auto` its richest candidate's): a curve whose chosen
    // model lacks one leaves its cells empty.
    let free: Vec<String> = (plan.free.iter())
        .map(|f| f.quantity.name().to_string())
        .collect();
    prepare_outputs(a, &files, &free, force)?;
    let rows = fit_all(a, plan, &files, &skipped)?;
    write_outputs(a, &rows, &free, plan.plan.depth_profile.unwrap_or(0))?;
    for r in rows.iter().filter(|r| r.verdict != Verdict::Good) {
        eprintln!(
            "{}: {}: {}",
            r.file,
            r.verdict.name(),
            r.reasons().join("; ")
        );
    }
    if a.json {
        println!("{}", serde_json::to_string_pretty(&rows)?);
    } else if !a.quiet {
        print_table(a, &rows, skipped.len());
    }
    let worst = rows
        .iter()
        .map(|r| r.verdict)
        .max()
        .unwrap_or(Verdict::Good);
    Ok(verdict_exit(worst, a.accept_poor))
}

/// Creates the `--map-plot` directory and checks the batch's outputs (JSON, summary, the map's
/// files for the quantities `free`) against its input `files` and scenario, before any fit.
fn prepare_outputs(a: &Batch<'_>, files: &[PathBuf], free: &[String], force: bool) -> Result<()> {
    if let Some(d) = a.map_plot {
        std::fs::create_dir_all(d).with_context(|| format!("creating {}", d.display()))?;
    }
    let map_files: Vec<PathBuf> = (a.map_plot)
        .map(|d| map_outputs(d, free))
        .unwrap_or_default();
    let outputs: Vec<&Path> = (a.output.into_iter().chain(a.summary))
        .chain(map_files.iter().map(PathBuf::as_path))
        .collect();
    let inputs: Vec<&Path> = files
        .iter()
        .map(PathBuf::as_path)
        .chain(a.scenario)
        .collect();
    check_outputs(&outputs, &inputs, force)
}

/// Fits `a`'s share of `files` on `--jobs` threads behind the progress bar (hidden with
/// `--quiet`), after naming the `skipped` files on stderr (not with `--quiet`): a row per
/// curve.
fn fit_all(
    a: &Batch<'_>,
    plan: &Prepared<'_>,
    files: &[PathBuf],
    skipped: &[Skipped],
) -> Result<Vec<BatchRow>> {
    let jobs = a
        .jobs
        .unwrap_or_else(|| std::thread::available_parallelism().map_or(1, |n| n.get()));
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(jobs.max(1))
        .build()?;
    // Drawn on stderr only when it is a terminal; hidden when piped. One step per curve: a
    // file counts 1 until it is opened and found to hold more (a map).
    let bar = match a.quiet {
        true => ProgressBar::hidden(),
        false => ProgressBar::new(files.len() as u64),
    };
    bar.set_style(
        ProgressStyle::with_template("{bar:40} {pos}/{len} curves, {elapsed} (eta {eta}) {msg}")
            .unwrap_or_else(|_| ProgressStyle::default_bar()),
    );
    if !a.quiet {
        skipped.iter().for_each(say_skipped);
    }
    let bar = Bar(bar);
    let rows: Vec<BatchRow> = pool.install(|| fit_batch_shard(plan, files, a.shard, &bar));
    bar.0.finish_and_clear();
    Ok(rows)
}

/// Writes the batch's outputs: the rows as JSON (`--output`), the summary CSV (`--summary`)
/// and the map's files (`--map-plot`), with the cells of the quantities `free` and of
/// `windows` depth windows.
fn write_outputs(a: &Batch<'_>, rows: &[BatchRow], free: &[String], windows: usize) -> Result<()> {
    if let Some(p) = a.output {
        write_atomic(p, serde_json::to_string_pretty(rows)?.as_bytes())?;
    }
    if let Some(p) = a.summary {
        write_atomic(p, &summary_csv(rows, free, windows)?)?;
    }
    if let Some(dir) = a.map_plot {
        write_map(dir, rows, free, windows, a.map_scale)?;
    }
    Ok(())
}

/// The table on stdout: a line per curve ([`print_row`]), then the counts of the verdicts, of
/// the fits that converged, of the `skipped` files and the shard.
fn print_table(a: &Batch<'_>, rows: &[BatchRow], skipped: usize) {
    rows.iter().for_each(print_row);
    let fitted = rows.len();
    let bad = rows
        .iter()
        .filter(|r| r.status != Status::Converged)
        .count();
    let count = |v: Verdict| rows.iter().filter(|r| r.verdict == v).count();
    let mut skipped = match skipped {
        0 => String::new(),
        n => format!("; {n} other files skipped"),
    };
    if !a.shard.is_all() {
        skipped.push_str(&format!("; shard {}", a.shard));
    }
    println!(
        "{fitted} curves: {} good, {} poor, {} failed ({} converged, {bad} not){skipped}",
        count(Verdict::Good),
        count(Verdict::Poor),
        count(Verdict::Failed),
        fitted - bad
    );
}

/// A curve's line of the table: its verdict, status, model, values, RMS, quality and count of
/// warnings, or its error.
fn print_row(r: &BatchRow) {
    match (&r.report, &r.error) {
        (Some(rep), _) => {
            let vals: Vec<String> = rep
                .parameters
                .iter()
                .map(|(n, e)| format!("{n} {:.4e}", e.value))
                .collect();
            let quality = (rep.experiments.first().and_then(|e| e.quality))
                .map_or(String::new(), |q| format!("; quality {q:.1}"));
            println!(
                "{}: {} {} ({} {}; rms {:.3e} N{quality}; {} warnings)",
                r.file,
                r.verdict.name(),
                r.status.name(),
                rep.model,
                vals.join(", "),
                rep.experiments[0].rms,
                rep.warnings.len()
            );
        }
        (None, Some(e)) => println!("{}: {}: {e}", r.file, r.verdict.name()),
        (None, None) => println!("{}: {}", r.file, r.status.name()),
    }
}
