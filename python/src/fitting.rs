//! `fit` and `fit_map`: a joint fit of curves (files or `Curve`s) through the plan the command
//! line builds, returned as the report the command line prints (`adhfit fit --json`) with the
//! model and residual at every point; and one fit per curve of files, maps or curves in
//! memory, returned as the rows `adhfit fit --batch --json` prints. Both release the GIL.

use std::path::PathBuf;

use adhfit::afm::ForceCurve;
use adhfit::fit::{
    fit_batch_keeping, fit_curves, fit_row_keeping, fitted_points, indentation, report_rows,
    BatchRow, Fitted, KeptRow, Shard,
};
use adhfit::io::CurveMeta;
use adhfit::plot::{
    map_csv, plan_settings, write_report as write_page, CurveSketch, Page, Setting, Sketcher,
};
use numpy::IntoPyArray;
use pyo3::prelude::*;
use pyo3::types::PyDict;
use rayon::prelude::*;

use crate::curve::{Curve, CurveState};
use crate::errors::{setting, to_py, OrPy};
use crate::settings::Settings;

/// One input of a fit: a curve in memory or a file to read with the plan's options.
enum Input {
    /// A curve in memory, with its metadata.
    Curve(Box<CurveState>),
    /// A curve file.
    File(PathBuf),
}

/// The inputs of a Python list: `Curve`s, or paths (str or os.PathLike).
fn inputs(items: &[Bound<'_, PyAny>]) -> PyResult<Vec<Input>> {
    items
        .iter()
        .map(|x| match x.cast::<Curve>() {
            Ok(c) => Ok(Input::Curve(Box::new(c.get().state.clone()))),
            Err(_) => x.extract::<PathBuf>().map(Input::File).map_err(|_| {
                setting(
                    "curves",
                    format!(
                        "expected adhfit.Curve objects or paths, got {}",
                        x.get_type().name().map_or("?".into(), |n| n.to_string())
                    ),
                )
            }),
        })
        .collect()
}

/// The model, data and residual at every point of one experiment at the solution.
struct Points {
    name: String,
    kind: &'static str,
    data: Vec<f64>,
    model: Vec<f64>,
    in_fit: Vec<bool>,
    /// Force curves: the data overlap h [m] and the first retract point.
    curve: Option<(Vec<f64>, usize)>,
    /// Force curves: the indentation h − c [m] past the fitted contact point at every point.
    indentation: Option<Vec<f64>>,
}

/// The points of every experiment of a finished fit (as `--curves` writes them).
fn points(f: &Fitted) -> adhfit::Result<Vec<Points>> {
    let (obj, report) = (&f.objective, &f.report);
    let pred = obj.model_values(&report.solution)?;
    let mut out = Vec::with_capacity(pred.len());
    for (k, (e, model)) in obj.experiments.iter().zip(pred).enumerate() {
        let data = obj.measured(k).to_vec();
        let mut in_fit = vec![false; data.len()];
        for &i in fitted_points(obj, report, k) {
            in_fit[i] = true;
        }
        out.push(Points {
            name: e.name.clone(),
            kind: e.kind_name(),
            data,
            model,
            in_fit,
            curve: e
                .curve()
                .map(|t| (t.curve.h.clone(), t.curve.retract_start)),
            indentation: indentation(obj, report, k),
        });
    }
    Ok(out)
}

/// The result of a joint fit: the report's JSON, its rows' JSON, the points.
type Joint = (String, String, Vec<Points>);

/// Fits curves jointly (see `adhfit.fit`): returns the report as JSON (what `adhfit fit
/// --json` prints), its numbers as JSON rows (`adhfit::fit::report_rows`: the table of
/// `FitResult.table()`) and, per experiment, a dict of numpy arrays: `data`, `model`,
/// `residual` (model − data), `in_fit` (bool), and for curves `h` [m], `segment` (0/1) and
/// `indentation` [m].
#[pyfunction]
pub fn fit<'py>(
    py: Python<'py>,
    curves: Vec<Bound<'py, PyAny>>,
    settings: Settings,
) -> PyResult<(String, String, Vec<Bound<'py, PyDict>>)> {
    let plan = settings.plan()?;
    let inputs = inputs(&curves)?;
    let run = py.detach(|| -> adhfit::Result<Joint> {
        let prepared = plan.prepare()?;
        let mut read: Vec<ForceCurve> = Vec::with_capacity(inputs.len());
        for i in inputs {
            match i {
                Input::Curve(s) => read.push(s.curve),
                Input::File(p) => read.extend(prepared.read(&[p])?),
            }
        }
        let fitted = fit_curves(&prepared, read)?;
        let json = serde_json::to_string(&fitted.report)
            .map_err(|e| adhfit::Error::Fit(format!("serialising the report: {e}")))?;
        let rows = serde_json::to_string(&report_rows(&fitted.report))
            .map_err(|e| adhfit::Error::Fit(format!("serialising the report's rows: {e}")))?;
        Ok((json, rows, points(&fitted)?))
    });
    let (json, rows, pts) = run.map_err(to_py)?;
    let mut out = Vec::with_capacity(pts.len());
    for p in pts {
        let d = PyDict::new(py);
        d.set_item("name", &p.name)?;
        d.set_item("kind", p.kind)?;
        let residual: Vec<f64> = p.model.iter().zip(&p.data).map(|(m, x)| m - x).collect();
        d.set_item("residual", residual.into_pyarray(py))?;
        d.set_item("data", p.data.into_pyarray(py))?;
        d.set_item("model", p.model.into_pyarray(py))?;
        d.set_item("in_fit", p.in_fit.into_pyarray(py))?;
        if let Some((h, rs)) = p.curve {
            let seg: Vec<u8> = (0..h.len()).map(|i| u8::from(i >= rs)).collect();
            d.set_item("h", h.into_pyarray(py))?;
            d.set_item("segment", seg.into_pyarray(py))?;
        }
        if let Some(x) = p.indentation {
            d.set_item("indentation", x.into_pyarray(py))?;
        }
        out.push(d);
    }
    Ok((json, rows, out))
}

/// The place of an in-memory curve on its map, from its metadata (`x_m`, `y_m`, `grid`,
/// `grid_size`).
fn place(state: &CurveState, index: usize) -> CurveMeta {
    let m = state.meta.as_ref();
    let num = |k: &str| m.and_then(|m| m.get(k)).and_then(|v| v.as_f64());
    let pair = |k: &str| {
        (m.and_then(|m| m.get(k)))
            .and_then(|g| serde_json::from_value::<[usize; 2]>(g.clone()).ok())
    };
    let grid = pair("grid");
    let index = (m.and_then(|m| m.get("index")))
        .and_then(|v| v.as_u64())
        .map_or(index, |i| i as usize);
    CurveMeta {
        index,
        number: None,
        spring_constant_n_m: state.curve.spring_constant,
        sensitivity_m_v: None,
        x_m: num("x_m"),
        y_m: num("y_m"),
        grid,
        grid_size: pair("grid_size"),
        imaging_mode: None,
        recorded: None,
        segments: Vec::new(),
    }
}

/// What `fit_map` returns: the rows as JSON, the free parameters' names, the report's page
/// as JSON and its `map.csv`.
type MapRun = (String, Vec<String>, String, Vec<u8>);

/// Fits every curve on its own (see `adhfit.fit_map`): files (a map's curves one by one, as
/// `adhfit fit --batch` reads them) or curves in memory, on `jobs` threads (default: all
/// cores), `shard` "K/N" keeping share K of N; returns the rows as JSON (what `adhfit fit
/// --batch --json` prints), the free parameters' names (for `auto`, its richest
/// candidate's), the columns of `map.csv`, and the report of the batch (the page titled
/// `title` with the `settings` given and the plan's, as JSON, and its `map.csv`), kept for
/// `MapResult.report` ([`write_report`]).
#[pyfunction]
#[pyo3(signature = (inputs, settings, jobs=None, shard=None, title=String::new(), given=Vec::new()))]
pub fn fit_map(
    py: Python<'_>,
    inputs: Vec<Bound<'_, PyAny>>,
    settings: Settings,
    jobs: Option<usize>,
    shard: Option<String>,
    title: String,
    given: Vec<(String, String)>,
) -> PyResult<MapRun> {
    let plan = settings.plan()?;
    let shard: Shard = match shard {
        Some(s) => s.parse().or_py()?,
        None => Shard::ALL,
    };
    if jobs == Some(0) {
        return Err(setting("jobs", "need at least 1 thread"));
    }
    let items = self::inputs(&inputs)?;
    let (mut files, mut curves) = (Vec::new(), Vec::new());
    for i in items {
        match i {
            Input::File(p) => files.push(p),
            Input::Curve(c) => curves.push(*c),
        }
    }
    if !files.is_empty() && !curves.is_empty() {
        return Err(setting(
            "curves",
            "give files (or directories) or Curve objects, not both",
        ));
    }
    let threads =
        jobs.unwrap_or_else(|| std::thread::available_parallelism().map_or(1, |n| n.get()));
    let run = py.detach(|| -> adhfit::Result<MapRun> {
        let prepared = plan.prepare()?;
        let free: Vec<String> = (prepared.free.iter())
            .map(|f| f.quantity.name().to_string())
            .collect();
        let pool = rayon::ThreadPoolBuilder::new()
            .num_threads(threads)
            .build()
            .map_err(|e| adhfit::Error::Fit(format!("thread pool: {e}")))?;
        let kept: Vec<KeptRow<Option<CurveSketch>>> = pool.install(|| match files.is_empty() {
            false => fit_batch_keeping(&prepared, &files, shard, &(), &Sketcher),
            true => (curves.into_par_iter().enumerate())
                .filter(|(i, _)| shard.keeps(*i))
                .map(|(i, s)| {
                    let meta = place(&s, i);
                    fit_row_keeping(&prepared, s.curve, meta.index, Some(&meta), &Sketcher)
                })
                .collect(),
        });
        let (rows, sketches): (Vec<BatchRow>, Vec<Option<CurveSketch>>) =
            kept.into_iter().map(|k| (k.row, k.kept.flatten())).unzip();
        let json = serde_json::to_string(&rows)
            .map_err(|e| adhfit::Error::Fit(format!("serialising the rows: {e}")))?;
        let mut shown: Vec<Setting> = (given.into_iter())
            .map(|(name, value)| Setting { name, value })
            .collect();
        shown.extend(plan_settings(&prepared));
        let page = Page::of_batch(&title, &rows, &sketches, &free, shown, Some("map.csv"))?;
        let page = serde_json::to_string(&page)
            .map_err(|e| adhfit::Error::Fit(format!("serialising the report: {e}")))?;
        let table = map_csv(&rows, &free)?;
        Ok((json, free, page, table))
    });
    run.map_err(to_py)
}

/// Writes the report `page` (the JSON `fit_map` returned) into `directory` as `index.html`,
/// with `map_csv` beside it as `map.csv` (the library's `write_report`: both under temporary
/// names, renamed once written); returns the path of `index.html`.
#[pyfunction]
pub fn write_report(
    py: Python<'_>,
    directory: PathBuf,
    page: String,
    map_csv: Vec<u8>,
) -> PyResult<PathBuf> {
    let run = py.detach(|| -> adhfit::Result<PathBuf> {
        let page: Page = serde_json::from_str(&page)
            .map_err(|e| adhfit::Error::Fit(format!("reading the kept report: {e}")))?;
        write_page(&directory, &page, Some(&map_csv))?;
        Ok(directory.join("index.html"))
    });
    run.map_err(to_py)
}
