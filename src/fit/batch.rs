//! One fit per curve over files and maps ([`fit_batch`]): every curve of every file (a map's
//! curves one by one) fitted on its own with one prepared plan, in parallel on the current
//! rayon pool, streaming: a thread holds the curve it fits, never the map, so the memory of a
//! batch is a few curves per thread plus one small [`BatchRow`] per curve, whatever the map's
//! size. A curve that cannot be read or fitted is a failed row; the batch goes on.

use std::path::{Path, PathBuf};

use rayon::prelude::*;
use serde::Serialize;

use crate::fit::plan::Prepared;
use crate::fit::report::FitReport;
use crate::fit::select::fit_curves;
use crate::fit::verdict::Verdict;
use crate::io::source::{CurveFile, CurveMeta};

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

/// Fits every curve of `files` with `plan`, in parallel on the current rayon pool: the files
/// side by side, and the curves of a map side by side. Returns a row per curve, in file order
/// then curve order. `progress` learns how many curves each file holds (counted as 1 until it
/// is opened) and when each is done.
pub fn fit_batch(plan: &Prepared<'_>, files: &[PathBuf], progress: &dyn Progress) -> Vec<BatchRow> {
    let per_file: Vec<Vec<BatchRow>> = files
        .par_iter()
        .map(|f| fit_file(plan, f, progress))
        .collect();
    per_file.into_iter().flatten().collect()
}

/// The rows of one file.
fn fit_file(plan: &Prepared<'_>, path: &Path, progress: &dyn Progress) -> Vec<BatchRow> {
    let file = match CurveFile::open(path, &plan.plan.curve.read) {
        Ok(f) => f,
        Err(e) => {
            progress.done();
            let name = path.display().to_string();
            return vec![BatchRow::failed(name, 0, None, error_text(&e))];
        }
    };
    progress.found(file.len().saturating_sub(1));
    (0..file.len())
        .into_par_iter()
        .map(|i| {
            let row = fit_curve(plan, &file, i);
            progress.done();
            row
        })
        .collect()
}

/// The row of curve `i` of `file`.
fn fit_curve(plan: &Prepared<'_>, file: &CurveFile, i: usize) -> BatchRow {
    let name = file.name(i);
    let meta = file.meta(i);
    let meta = meta.as_ref().ok();
    let curve = match file.curve(i) {
        Ok(c) => c,
        Err(e) => return BatchRow::failed(name, i, meta, error_text(&e)),
    };
    let run = fit_curves(plan, vec![curve.clone()]).map(|f| f.report);
    match run {
        Ok(r) => BatchRow {
            file: name,
            index: i,
            status: match r.converged {
                true => Status::Converged,
                false => Status::NotConverged,
            },
            verdict: r.status,
            error: None,
            x_m: meta.and_then(|m| m.x_m),
            y_m: meta.and_then(|m| m.y_m),
            grid: meta.and_then(|m| m.grid),
            values: CurveValues::of(&r),
            report: Some(r),
        },
        Err(e) => BatchRow::failed(name, i, meta, error_text(&e)),
    }
}

/// An error's message with its causes (an I/O error's), as the command line prints them.
fn error_text(e: &crate::Error) -> String {
    let mut msg = e.to_string();
    let mut cause = std::error::Error::source(e);
    while let Some(c) = cause {
        let c_text = c.to_string();
        if !msg.contains(&c_text) {
            msg = format!("{msg}: {c_text}");
        }
        cause = c.source();
    }
    msg
}
