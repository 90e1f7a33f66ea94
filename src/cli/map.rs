//! The tables and figures of a map batch, from its rows: the cells every CSV shares (place,
//! contact point and baseline, values), `map.csv`, and the heat maps of `--map-plot DIR`.

use std::path::{Path, PathBuf};

use adhfit::fit::{BatchRow, FitReport};
use anyhow::{bail, Result};

use crate::cli::output::write_atomic;

/// `x` in `{:e}` notation, empty for `None`.
pub(crate) fn cell(x: Option<f64>) -> String {
    x.map_or(String::new(), |x| format!("{x:e}"))
}

/// The place columns of a row: index, x_m, y_m, ix, iy.
pub(crate) fn place(r: &BatchRow) -> [String; 5] {
    let g = |k: usize| r.grid.map_or(String::new(), |g| g[k].to_string());
    [r.index.to_string(), cell(r.x_m), cell(r.y_m), g(0), g(1)]
}

/// The contact point and baseline columns of a row, each with its standard error.
pub(crate) fn baseline_cells(r: &BatchRow) -> [String; 4] {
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
pub(crate) const QUALITY: [&str; 2] = ["quality", "model"];

/// The quality columns of a row ([`QUALITY`]).
pub(crate) fn quality_cells(r: &BatchRow) -> [String; 2] {
    let rep = r.report.as_ref();
    let q = rep
        .and_then(|rep| rep.experiments.first())
        .and_then(|e| e.quality);
    [
        q.map_or(String::new(), |q| format!("{q:.1}")),
        rep.map_or(String::new(), |rep| rep.model.clone()),
    ]
}

/// The header of the place, contact point and baseline columns.
pub(crate) const PLACE: [&str; 5] = ["index", "x_m", "y_m", "ix", "iy"];
pub(crate) const BASELINE: [&str; 4] = [
    "contact_point_m",
    "contact_point_m_std_error",
    "baseline_n",
    "baseline_n_std_error",
];

/// The header of the depth-profile columns of `windows` windows (`--depth-profile N`), after
/// every other column: per window k = 1…N, shallowest first, `depth_k_from_m` and
/// `depth_k_to_m` (its indentation range past the fitted contact point), `depth_k_E` and
/// `depth_k_E_std_error` (Young's modulus [Pa] of its points) and `depth_k_points`.
pub(crate) fn depth_header(windows: usize) -> Vec<String> {
    (1..=windows)
        .flat_map(|k| {
            ["from_m", "to_m", "E", "E_std_error", "points"].map(|c| format!("depth_{k}_{c}"))
        })
        .collect()
}

/// The depth-profile cells of a row for `windows` windows ([`depth_header`]): empty where the
/// curve has no profile (a failed fit, or no modulus free) or a window no modulus.
pub(crate) fn depth_cells(r: &BatchRow, windows: usize) -> Vec<String> {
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

/// The value and standard error of each of `free` in `report` (empty cells without one).
pub(crate) fn values(report: Option<&FitReport>, free: &[String]) -> Vec<String> {
    let mut out = Vec::with_capacity(2 * free.len());
    for f in free {
        let e = report.and_then(|r| r.parameters.iter().find(|(n, _)| n == f));
        out.push(cell(e.map(|(_, e)| e.value)));
        out.push(cell(e.and_then(|(_, e)| e.std_error)));
    }
    out
}

/// `map.csv` of a map batch: a row per curve with its index, position, grid index and status,
/// every free value and standard error, contact point, baseline (with standard errors), RMS,
/// R², the file, quality, model and verdict, then the columns of `windows` depth windows
/// ([`depth_header`]; none without `--depth-profile`).
pub(crate) fn map_csv(rows: &[BatchRow], free: &[String], windows: usize) -> Result<Vec<u8>> {
    let mut w = csv::Writer::from_writer(Vec::new());
    let mut header: Vec<String> = PLACE.iter().map(|s| s.to_string()).collect();
    header.push("status".into());
    for f in free {
        header.push(f.clone());
        header.push(format!("{f}_std_error"));
    }
    header.extend(BASELINE.iter().map(|s| s.to_string()));
    header.extend(["rms_n", "r2", "file"].map(String::from));
    header.extend(QUALITY.map(String::from));
    header.push("verdict".into());
    header.extend(depth_header(windows));
    w.write_record(&header)?;
    for r in rows {
        let mut rec: Vec<String> = place(r).to_vec();
        rec.push(r.status.name().into());
        rec.extend(values(r.report.as_ref(), free));
        rec.extend(baseline_cells(r));
        match r.report.as_ref().and_then(|rep| rep.experiments.first()) {
            Some(ex) => rec.extend([format!("{:e}", ex.rms), cell(ex.r2)]),
            None => rec.extend([String::new(), String::new()]),
        }
        rec.push(r.file.clone());
        rec.extend(quality_cells(r));
        rec.push(r.verdict.name().into());
        rec.extend(depth_cells(r, windows));
        w.write_record(&rec)?;
    }
    w.into_inner().map_err(|e| anyhow::anyhow!("{e}"))
}

/// The files `--map-plot DIR` writes: `map.csv` and a heat map per quantity.
pub(crate) fn map_outputs(dir: &Path, free: &[String]) -> Vec<PathBuf> {
    let mut v = vec![dir.join("map.csv")];
    v.extend(
        map_quantities(free)
            .iter()
            .map(|q| dir.join(format!("{}.svg", q.file))),
    );
    v
}

/// How a heat map's value is read from a row.
type Value = Box<dyn Fn(&BatchRow) -> Option<f64>>;

/// A quantity a heat map shows.
struct MapQuantity {
    /// File stem of its SVG (and the title).
    file: String,
    /// The name on the colour bar.
    label: String,
    /// Its SI unit ("" dimensionless).
    unit: &'static str,
    /// Its value in a row, where the row has one.
    value: Value,
}

/// The quantities of the heat maps: each free parameter, contact point, pull-off force,
/// maximum indentation, RMS over noise, quality, R².
fn map_quantities(free: &[String]) -> Vec<MapQuantity> {
    let mut v: Vec<MapQuantity> = (free.iter())
        .map(|f| {
            let name = f.clone();
            let unit = f.parse::<adhfit::fit::Quantity>().map_or("", |q| q.unit());
            MapQuantity {
                file: f.clone(),
                label: f.clone(),
                unit,
                value: Box::new(move |r: &BatchRow| {
                    let rep = r.report.as_ref()?;
                    let e = rep.parameters.iter().find(|(n, _)| *n == name)?;
                    Some(e.1.value)
                }),
            }
        })
        .collect();
    type Pick = fn(&adhfit::fit::CurveValues) -> Option<f64>;
    let values: [(&str, &str, &'static str, Pick); 4] = [
        ("contact_point", "contact point", "m", |v| {
            Some(v.contact_point_m)
        }),
        ("pull_off_force", "pull-off force", "N", |v| v.pull_off_n),
        ("max_indentation", "maximum indentation", "m", |v| {
            Some(v.max_indentation_m)
        }),
        ("rms_over_noise", "RMS / noise", "", |v| {
            Some(v.rms_over_noise)
        }),
    ];
    for (file, label, unit, pick) in values {
        v.push(MapQuantity {
            file: file.into(),
            label: label.into(),
            unit,
            value: Box::new(move |r: &BatchRow| r.values.as_ref().and_then(pick)),
        });
    }
    v.push(MapQuantity {
        file: "quality".into(),
        label: "quality (0-10)".into(),
        unit: "",
        value: Box::new(|r: &BatchRow| {
            let rep = r.report.as_ref()?;
            rep.experiments.first()?.quality
        }),
    });
    v.push(MapQuantity {
        file: "r2".into(),
        label: "R²".into(),
        unit: "",
        value: Box::new(|r: &BatchRow| {
            let rep = r.report.as_ref()?;
            rep.experiments.first()?.r2
        }),
    });
    v
}

/// Writes `map.csv` (with `windows` depth windows) and the heat maps of a map batch into
/// `dir` (created before the fits): a
/// heat map per quantity on the curves' positions in colours of `scale`, failed curves (and
/// curves whose fit gave no value) grey and crossed, poor ones under a dot. Curves without a
/// position are left out of the heat maps (`map.csv` keeps them); if none has one there is no
/// map to draw.
pub(crate) fn write_map(
    dir: &Path,
    rows: &[BatchRow],
    free: &[String],
    windows: usize,
    scale: adhfit::plot::ColourScale,
) -> Result<()> {
    use adhfit::fit::Verdict;
    use adhfit::plot::{write_heat_map, GridIndex, HeatMap, MapPoint, Mark};
    write_atomic(&dir.join("map.csv"), &map_csv(rows, free, windows)?)?;
    let placed: Vec<&BatchRow> = rows
        .iter()
        .filter(|r| r.x_m.is_some() && r.y_m.is_some())
        .collect();
    if placed.is_empty() {
        bail!(
            "--map-plot: no curve has a position (x, y), so there is no map to draw (map.csv \
             is written); positions come from JPK force and QI maps"
        );
    }
    for q in map_quantities(free) {
        let points: Vec<MapPoint> = (placed.iter())
            .map(|r| MapPoint {
                x_m: r.x_m.unwrap_or(0.0),
                y_m: r.y_m.unwrap_or(0.0),
                grid: r.grid.map(|g| GridIndex {
                    column: g[0],
                    row: g[1],
                }),
                value: (q.value)(r),
                mark: match r.verdict {
                    Verdict::Good => Mark::None,
                    Verdict::Poor => Mark::Poor,
                    Verdict::Failed => Mark::Failed,
                },
            })
            .collect();
        let map = HeatMap {
            title: &q.file,
            quantity: &q.label,
            unit: q.unit,
            points: &points,
            scale,
        };
        write_heat_map(&dir.join(format!("{}.svg", q.file)), &map)?;
    }
    Ok(())
}
