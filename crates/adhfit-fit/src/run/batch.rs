//! One fit per curve over files and maps ([`fit_batch`]): every curve of every file (a map's
//! curves one by one) fitted on its own with one prepared plan, in parallel on the current
//! rayon pool, streaming: a thread holds the curve it fits, never the map, so the memory of a
//! batch is a few curves per thread plus one small [`BatchRow`] per curve, whatever the map's
//! size. A curve that cannot be read or fitted is a failed row; the batch goes on. What more
//! a caller wants of each fit than its row (a report's drawing of the curve) is taken by a
//! [`Keep`] on the thread that fitted it ([`fit_batch_keeping`]).

use std::path::{Path, PathBuf};

use rayon::prelude::*;
use serde::Serialize;

use crate::judge::Verdict;
use crate::report::FitReport;
use crate::run::plan::Prepared;
use crate::run::select::{fit_curves, Fitted};
use crate::run::shard::Shard;
use adhfit_afm::afm::ForceCurve;
use adhfit_afm::io::{CurveFile, CurveMeta};

/// What became of one curve of a batch.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum Status {
    /// The fit converged.
    Converged,
    /// The fit ended without converging (its report is kept).
    NotConverged,
    /// The curve could not be read or fitted (`error` says why).
    Failed,
}

impl Status {
    /// The name written in tables and CSV: `converged`, `not_converged`, `failed`.
    pub fn name(self) -> &'static str {
        match self {
            Status::Converged => "converged",
            Status::NotConverged => "not_converged",
            Status::Failed => "failed",
        }
    }
}

/// Values a map shows besides the fitted parameters, read off the fitted curve.
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct CurveValues {
    /// Contact point [m] in tip coordinates (the report's `contact_point.tip_position_m`: the
    /// file's tip position, as nanite and JPK give it).
    pub contact_point_m: f64,
    /// Its standard error [m], where determined.
    pub contact_point_std_error_m: Option<f64>,
    /// Force baseline [N] (the fitted `force_offset`).
    pub baseline_n: f64,
    /// Its standard error [N], where determined.
    pub baseline_std_error_n: Option<f64>,
    /// Pull-off force [N]: the baseline minus the lowest retract force (the adhesion the
    /// retract shows; the report's `pull_off_n`); `null` for an approach-only curve.
    pub pull_off_n: Option<f64>,
    /// Maximum indentation [m]: the largest overlap past the fitted contact point (the
    /// report's `max_indentation_m`).
    pub max_indentation_m: f64,
    /// Maximum indentation [m] of the retract, where the retract is fitted (the report's
    /// `max_indentation_retract_m`).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub max_indentation_retract_m: Option<f64>,
    /// RMS residual over the force noise σ the fit weighed the curve with (about 1 for a fit
    /// that explains the curve to its noise).
    pub rms_over_noise: f64,
}

impl CurveValues {
    /// The values fitted in `report` (its first experiment and nuisance), if the report has
    /// them.
    fn of(report: &FitReport) -> Option<Self> {
        let (_, n) = report.nuisance.first()?;
        let ex = report.experiments.first()?;
        let se = |name: &str| {
            (n.std_errors.iter())
                .find(|(k, _)| k == name)
                .and_then(|(_, s)| *s)
        };
        Some(CurveValues {
            contact_point_m: n.contact_point.tip_position_m,
            contact_point_std_error_m: n.contact_point.std_error_m,
            baseline_n: n.force_offset,
            baseline_std_error_n: se("force_offset"),
            pull_off_n: n.pull_off_n,
            max_indentation_m: n.max_indentation_m,
            max_indentation_retract_m: n.max_indentation_retract_m,
            rms_over_noise: ex.rms / n.noise,
        })
    }
}

/// One curve of a batch: where it is, what became of it.
#[derive(Clone, Debug, Serialize)]
pub struct BatchRow {
    /// The curve's name: the file as given, with `#i` for a curve of a file holding several.
    pub file: String,
    /// The curve's index in its file (as `adhfit info` numbers them).
    pub index: usize,
    /// What became of it.
    pub status: Status,
    /// The fit's verdict (its report's `status`); `failed` where the curve could not be read
    /// or fitted.
    pub verdict: Verdict,
    /// Why it failed.
    pub error: Option<String>,
    /// Position x [m] on the sample, where the file gives it.
    pub x_m: Option<f64>,
    /// Position y [m] on the sample, where the file gives it.
    pub y_m: Option<f64>,
    /// Grid index `[ix, iy]` on a map's grid.
    pub grid: Option<[usize; 2]>,
    /// The size `[nx, ny]` of the map's grid, where the file describes it (the whole grid,
    /// also of an extract: [`CurveMeta::grid_size`]).
    pub grid_size: Option<[usize; 2]>,
    /// Contact point, baseline and the other values a map shows, where the fit ran.
    pub values: Option<CurveValues>,
    /// The fit's report, where the fit ran.
    pub report: Option<FitReport>,
}

impl BatchRow {
    /// Why the verdict is not good: the report's reasons, or the error of a curve that could
    /// not be read or fitted (`error: …`).
    pub fn reasons(&self) -> Vec<String> {
        match (&self.report, &self.error) {
            (Some(r), _) => r.reasons.clone(),
            (None, Some(e)) => vec![format!("error: {e}")],
            (None, None) => Vec::new(),
        }
    }

    /// The row of a curve named `file`, curve `index` of its file at the place `meta`, whose
    /// fit gave `report` (its first force curve's values: [`CurveValues`]).
    pub fn of_report(
        file: String,
        index: usize,
        report: FitReport,
        meta: Option<&CurveMeta>,
    ) -> Self {
        BatchRow {
            file,
            index,
            status: match report.converged {
                true => Status::Converged,
                false => Status::NotConverged,
            },
            verdict: report.status,
            error: None,
            x_m: meta.and_then(|m| m.x_m),
            y_m: meta.and_then(|m| m.y_m),
            grid: meta.and_then(|m| m.grid),
            grid_size: meta.and_then(|m| m.grid_size),
            values: CurveValues::of(&report),
            report: Some(report),
        }
    }

    /// A failed row for curve `index` named `file`, with what is known of its place.
    fn failed(file: String, index: usize, meta: Option<&CurveMeta>, error: String) -> Self {
        BatchRow {
            file,
            index,
            status: Status::Failed,
            verdict: Verdict::Failed,
            error: Some(error),
            x_m: meta.and_then(|m| m.x_m),
            y_m: meta.and_then(|m| m.y_m),
            grid: meta.and_then(|m| m.grid),
            grid_size: meta.and_then(|m| m.grid_size),
            values: None,
            report: None,
        }
    }
}

/// What the batch reports while it runs.
pub trait Progress: Sync {
    /// `n` more curves to fit (a file was opened and holds them).
    fn found(&self, n: usize);
    /// One curve done.
    fn done(&self);
}

impl Progress for () {
    fn found(&self, _: usize) {}
    fn done(&self) {}
}

/// What a batch keeps of each curve's fit besides its row ([`fit_batch_keeping`]): taken on
/// the thread that fitted the curve, while the fit's objective (the curve, the model) is at
/// hand, so that a batch wanting more of each fit than its row never holds the curves.
pub trait Keep: Sync {
    /// What is kept of one fit.
    type Kept: Send;
    /// What to keep of `fitted`, the fit of one curve.
    fn keep(&self, fitted: &Fitted) -> Self::Kept;
}

/// Nothing kept: the plain batch.
impl Keep for () {
    type Kept = ();
    fn keep(&self, _: &Fitted) {}
}

/// A curve's row and what the batch's [`Keep`] kept of its fit.
#[derive(Clone, Debug)]
pub struct KeptRow<T> {
    /// The curve's row.
    pub row: BatchRow,
    /// What was kept of its fit; `None` where the curve could not be read or fitted.
    pub kept: Option<T>,
}

/// Fits every curve of `files` with `plan`, in parallel on the current rayon pool: the files
/// side by side, and the curves of a map side by side. Returns a row per curve, in file order
/// then curve order. `progress` learns how many curves each file holds (counted as 1 until it
/// is opened) and when each is done.
pub fn fit_batch(plan: &Prepared<'_>, files: &[PathBuf], progress: &dyn Progress) -> Vec<BatchRow> {
    fit_batch_shard(plan, files, Shard::ALL, progress)
}

/// [`fit_batch`] of the curves `shard` keeps ([`Shard`]: position i in the batch's row order
/// with i mod N = K − 1). A file that cannot be opened is one position (its failed row), as in
/// the whole batch. To number the curves, a sharded batch first opens every file to count its
/// curves (a map's directory, a text file's rows), then opens each again to fit its share.
pub fn fit_batch_shard(
    plan: &Prepared<'_>,
    files: &[PathBuf],
    shard: Shard,
    progress: &dyn Progress,
) -> Vec<BatchRow> {
    (fit_batch_keeping(plan, files, shard, progress, &()).into_iter())
        .map(|k| k.row)
        .collect()
}

/// [`fit_batch_shard`] keeping, besides each row, what `keep` takes of each curve's fit.
pub fn fit_batch_keeping<K: Keep>(
    plan: &Prepared<'_>,
    files: &[PathBuf],
    shard: Shard,
    progress: &dyn Progress,
    keep: &K,
) -> Vec<KeptRow<K::Kept>> {
    let counts: Vec<usize> = match shard.is_all() {
        true => vec![0; files.len()],
        false => files
            .par_iter()
            .map(|f| CurveFile::open(f, &plan.plan.curve.read).map_or(1, |c| c.len()))
            .collect(),
    };
    let offsets: Vec<usize> = (counts.iter())
        .scan(0, |at, n| {
            let first = *at;
            *at += n;
            Some(first)
        })
        .collect();
    let per_file: Vec<Vec<KeptRow<K::Kept>>> = files
        .par_iter()
        .zip(offsets)
        .map(|(f, first)| fit_file(plan, f, |i| shard.keeps(first + i), progress, keep))
        .collect();
    per_file.into_iter().flatten().collect()
}

/// The rows of the curves `select` selects (by index in the file) of one file, with what
/// `keep` takes of their fits.
fn fit_file<K: Keep>(
    plan: &Prepared<'_>,
    path: &Path,
    select: impl Fn(usize) -> bool + Sync,
    progress: &dyn Progress,
    keep: &K,
) -> Vec<KeptRow<K::Kept>> {
    let file = match CurveFile::open(path, &plan.plan.curve.read) {
        Ok(f) => f,
        Err(e) => {
            progress.done();
            let name = path.display().to_string();
            return match select(0) {
                true => vec![KeptRow {
                    row: BatchRow::failed(name, 0, None, error_text(&e)),
                    kept: None,
                }],
                false => Vec::new(),
            };
        }
    };
    let kept: Vec<usize> = (0..file.len()).filter(|&i| select(i)).collect();
    match kept.len() {
        // The file counted 1 until it was opened.
        0 => progress.done(),
        n => progress.found(n - 1),
    }
    kept.into_par_iter()
        .map(|i| {
            let row = fit_curve(plan, &file, i, keep);
            progress.done();
            row
        })
        .collect()
}

/// The row of curve `i` of `file`: its metadata and data decoded in one pass over its
/// entries ([`CurveFile::meta_and_curve`], the same as `meta` then `curve`), then fitted, on
/// the calling thread; the batch runs these side by side, so one thread decodes a curve
/// while another fits one.
fn fit_curve<K: Keep>(
    plan: &Prepared<'_>,
    file: &CurveFile,
    i: usize,
    keep: &K,
) -> KeptRow<K::Kept> {
    let name = file.name(i);
    let (meta, curve) = file.meta_and_curve(i);
    let meta = meta.as_ref();
    match curve {
        Ok(c) => fit_row_keeping(plan, c, i, meta, keep),
        Err(e) => KeptRow {
            row: BatchRow::failed(name, i, meta, error_text(&e)),
            kept: None,
        },
    }
}

/// The row of one curve already read (or built in memory) fitted on its own with `plan`, as
/// a batch fits each of its curves: `index` is its position in its file, `meta` its place on
/// the sample where known. A fit that cannot run is a failed row, as in a batch.
pub fn fit_row(
    plan: &Prepared<'_>,
    curve: ForceCurve,
    index: usize,
    meta: Option<&CurveMeta>,
) -> BatchRow {
    fit_row_keeping(plan, curve, index, meta, &()).row
}

/// [`fit_row`] keeping, besides the row, what `keep` takes of the fit.
pub fn fit_row_keeping<K: Keep>(
    plan: &Prepared<'_>,
    curve: ForceCurve,
    index: usize,
    meta: Option<&CurveMeta>,
    keep: &K,
) -> KeptRow<K::Kept> {
    let name = curve.name.clone();
    let fitted = match fit_curves(plan, vec![curve]) {
        Ok(f) => f,
        Err(e) => {
            return KeptRow {
                row: BatchRow::failed(name, index, meta, error_text(&e)),
                kept: None,
            }
        }
    };
    let kept = Some(keep.keep(&fitted));
    let row = BatchRow::of_report(name, index, fitted.report, meta);
    KeptRow { row, kept }
}

/// An error's message with its causes, as the command line prints them.
fn error_text(e: &adhfit_core::Error) -> String {
    e.with_causes()
}
