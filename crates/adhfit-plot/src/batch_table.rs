//! The tables of a batch, from its rows: `map.csv` ([`map_csv`], written by `--map-plot` and
//! the HTML report) and the summary CSV of `--summary` ([`summary_csv`]), with the cells they
//! share (place, contact point and baseline, values, quality). RFC 4180 quoting by the csv
//! crate.

use adhfit_core::error::{Error, Result};
use adhfit_fit::{BatchRow, FitReport};

/// `x` in `{:e}` notation, empty for `None`.
fn cell(x: Option<f64>) -> String {
    x.map_or(String::new(), |x| format!("{x:e}"))
}

/// The header of the place columns.
const PLACE: [&str; 5] = ["index", "x_m", "y_m", "ix", "iy"];

/// The place columns of a row: index, x_m, y_m, ix, iy.
fn place(r: &BatchRow) -> [String; 5] {
    let g = |k: usize| r.grid.map_or(String::new(), |g| g[k].to_string());
    [r.index.to_string(), cell(r.x_m), cell(r.y_m), g(0), g(1)]
}

/// The header of the contact point and baseline columns.
const BASELINE: [&str; 4] = [
    "contact_point_m",
    "contact_point_m_std_error",
    "baseline_n",
    "baseline_n_std_error",
];

/// The contact point and baseline columns of a row, each with its standard error.
fn baseline_cells(r: &BatchRow) -> [String; 4] {
    match &r.values {
        Some(v) => [
            cell(Some(v.contact_point_m)),
            cell(v.contact_point_std_error_m),
            cell(Some(v.baseline_n)),
            cell(v.baseline_std_error_n),
        ],
        None => Default::default(),
    }
}

/// The header of the quality columns: the rating 0–10 (`fit::quality`) and the model the
/// fit used (for `--model auto`, the one it chose).
const QUALITY: [&str; 2] = ["quality", "model"];

/// The quality columns of a row ([`QUALITY`]).
fn quality_cells(r: &BatchRow) -> [String; 2] {
    let rep = r.report.as_ref();
    let q = rep
        .and_then(|rep| rep.experiments.first())
        .and_then(|e| e.quality);
    [
        q.map_or(String::new(), |q| format!("{q:.1}")),
        rep.map_or(String::new(), |rep| rep.model.clone()),
    ]
}

/// The value and standard error of each of `free` in `report` (empty cells without one).
fn values(report: Option<&FitReport>, free: &[String]) -> Vec<String> {
    let mut out = Vec::with_capacity(2 * free.len());
    for f in free {
        let e = report.and_then(|r| r.parameters.iter().find(|(n, _)| n == f));
        out.push(cell(e.map(|(_, e)| e.value)));
        out.push(cell(e.and_then(|(_, e)| e.std_error)));
    }
    out
}

/// The RMS [N] and R² cells of a row (empty without a fit).
fn misfit_cells(r: &BatchRow) -> [String; 2] {
    match r.report.as_ref().and_then(|rep| rep.experiments.first()) {
        Some(ex) => [format!("{:e}", ex.rms), cell(ex.r2)],
        None => [String::new(), String::new()],
    }
}

/// The header cells of each free quantity: its value and `NAME_std_error`.
fn free_header(free: &[String]) -> impl Iterator<Item = String> + '_ {
    free.iter()
        .flat_map(|f| [f.clone(), format!("{f}_std_error")])
}

/// The depth windows of a batch's tables: the most windows any row's depth profile has
/// (`--depth-profile N` gives every fitted curve N; none without it).
fn windows(rows: &[BatchRow]) -> usize {
    (rows.iter())
        .filter_map(|r| {
            r.report
                .as_ref()?
                .experiments
                .first()?
                .depth_profile
                .as_ref()
        })
        .map(Vec::len)
        .max()
        .unwrap_or(0)
}

/// The header of the depth-profile columns of `windows` windows (`--depth-profile N`), after
/// every other column: per window k = 1…N, shallowest first, `depth_k_from_m` and
/// `depth_k_to_m` (its indentation range past the fitted contact point), `depth_k_E` and
/// `depth_k_E_std_error` (Young's modulus [Pa] of its points) and `depth_k_points`.
fn depth_header(windows: usize) -> Vec<String> {
    (1..=windows)
        .flat_map(|k| {
            ["from_m", "to_m", "E", "E_std_error", "points"].map(|c| format!("depth_{k}_{c}"))
        })
        .collect()
}

/// The depth-profile cells of a row for `windows` windows ([`depth_header`]): empty where the
/// curve has no profile (a failed fit, or no modulus free) or a window no modulus.
fn depth_cells(r: &BatchRow, windows: usize) -> Vec<String> {
    let profile = (r.report.as_ref())
        .and_then(|rep| rep.experiments.first())
        .and_then(|e| e.depth_profile.as_deref())
        .unwrap_or_default();
    (0..windows)
        .flat_map(|k| match profile.get(k) {
            Some(w) => [
                cell(Some(w.from_m)),
                cell(Some(w.to_m)),
                cell(w.e),
                cell(w.e_std_error),
                w.points.to_string(),
            ],
            None => Default::default(),
        })
        .collect()
}

/// The CSV text of `header` and `records`.
fn csv_bytes(header: Vec<String>, records: impl Iterator<Item = Vec<String>>) -> Result<Vec<u8>> {
    let err = |e: csv::Error| Error::Fit(format!("writing the batch's table: {e}"));
    let mut w = csv::Writer::from_writer(Vec::new());
    w.write_record(&header).map_err(err)?;
    for rec in records {
        w.write_record(&rec).map_err(err)?;
    }
    w.into_inner()
        .map_err(|e| Error::Fit(format!("writing the batch's table: {e}")))
}

/// `map.csv` of a map batch: a row per curve (in the rows' order) with its index, position,
/// grid index and status, the value and standard error of each of `free`, contact point,
/// baseline (with standard errors), RMS, R², the file, quality, model and verdict, then the
/// columns of the depth windows ([`depth_header`]; none without `--depth-profile`).
///
/// # Errors
/// [`Error::Fit`] if the table cannot be written (it is built in memory).
pub fn map_csv(rows: &[BatchRow], free: &[String]) -> Result<Vec<u8>> {
    let mut header: Vec<String> = PLACE.iter().map(|s| s.to_string()).collect();
    header.push("status".into());
    header.extend(free_header(free));
    header.extend(BASELINE.iter().map(|s| s.to_string()));
    header.extend(["rms_n", "r2", "file"].map(String::from));
    header.extend(QUALITY.map(String::from));
    header.push("verdict".into());
    let n = windows(rows);
    header.extend(depth_header(n));
    let records = rows.iter().map(|r| {
        let mut rec: Vec<String> = place(r).to_vec();
        rec.push(r.status.name().into());
        rec.extend(values(r.report.as_ref(), free));
        rec.extend(baseline_cells(r));
        rec.extend(misfit_cells(r));
        rec.push(r.file.clone());
        rec.extend(quality_cells(r));
        rec.push(r.verdict.name().into());
        rec.extend(depth_cells(r, n));
        rec
    });
    csv_bytes(header, records)
}

/// The summary CSV of a batch (`--summary`): a row per curve with the file, status, the values
/// and standard errors of `free`, RMS, R², the curve's index in its file, position and grid
/// index, contact point and baseline (each with its standard error), the quality rating 0–10
/// and the model, the warnings as one cell holding a JSON array of strings (so that a
/// warning's commas, semicolons and quotes survive), the error, the verdict (`good`, `poor`,
/// `failed`) and its reasons (a JSON array of strings, as the warnings). `status` keeps what
/// the optimiser did (`converged`, `not_converged`, `failed`). The columns of the depth
/// windows come last, as in [`map_csv`].
///
/// # Errors
/// [`Error::Fit`] if the table cannot be written (it is built in memory).
pub fn summary_csv(rows: &[BatchRow], free: &[String]) -> Result<Vec<u8>> {
    let mut header = vec!["file".to_string(), "status".into()];
    header.extend(free_header(free));
    header.extend(["rms_n", "r2"].map(String::from));
    header.extend(PLACE.iter().chain(&BASELINE).map(|s| s.to_string()));
    header.extend(QUALITY.map(String::from));
    header.extend(["warnings", "error", "verdict", "reasons"].map(String::from));
    let n = windows(rows);
    header.extend(depth_header(n));
    let json = |v: &[String]| serde_json::to_string(v).unwrap_or_default();
    let records = rows.iter().map(|r| {
        let mut rec = vec![r.file.clone(), r.status.name().to_string()];
        let report = r.report.as_ref();
        rec.extend(values(report, free));
        rec.extend(misfit_cells(r));
        rec.extend(place(r));
        rec.extend(baseline_cells(r));
        rec.extend(quality_cells(r));
        rec.push(report.map_or(String::new(), |rep| json(&rep.warnings)));
        rec.push(r.error.clone().unwrap_or_default());
        rec.push(r.verdict.name().to_string());
        rec.push(json(&r.reasons()));
        rec.extend(depth_cells(r, n));
        rec
    });
    csv_bytes(header, records)
}
