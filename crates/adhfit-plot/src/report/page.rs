//! What the HTML report shows ([`Page`]): the curves (names, places, verdicts, reasons,
//! warnings), their values with errors as columns, the map's grid, the joint fit of a single
//! fit, the run's settings, the adhfit version and the curves' sketches ([`encode`]d). It is
//! the JSON the page embeds and reads (`assets/data.js`); it deserialises too, so a front end
//! may keep a page and write it later (Python's `MapResult.report`). Built from a batch's rows
//! ([`Page::of_batch`]) or one fit ([`Page::of_fit`]); values carry 7 significant digits.

use serde::{Deserialize, Serialize};

use crate::map_quantity::report_quantities;
use crate::report::colours::Colours;
use crate::report::encode::encode;
use crate::report::grid::Grid;
use crate::report::sketch::{sketches, CurveSketch};
use adhfit_core::error::Result;
use adhfit_fit::{BatchRow, FitReport, Objective, Status, Verdict};

/// What the page is of.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum PageKind {
    /// A batch (a map or a folder): a heat map per quantity, a curve at a time.
    Batch,
    /// One (joint) fit: its values and every curve.
    Fit,
}

/// One setting of the run, as the front end names it (`command`, `model`, `free`).
#[derive(Clone, Debug, PartialEq, Eq, Serialize, Deserialize)]
pub struct Setting {
    /// Its name.
    pub name: String,
    /// Its value as text.
    pub value: String,
}

/// The curves, a column per field (one entry per curve, in the rows' order: curve `i` is
/// row `i` of `map.csv`).
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct Curves {
    /// The distinct beginnings of the names (a map's file).
    pub prefixes: Vec<String>,
    /// Each curve's beginning, an index into `prefixes`.
    pub prefix: Vec<u32>,
    /// The rest of each name (`#12` for curve 12 of a map; empty for a file of one curve).
    pub rest: Vec<String>,
    /// The curve's index in its file.
    pub index: Vec<usize>,
    /// Position x [m], where the file gives it.
    pub x_m: Vec<Option<f64>>,
    /// Position y [m], where the file gives it.
    pub y_m: Vec<Option<f64>>,
    /// The verdict, a letter per curve: `g` good, `p` poor, `f` failed.
    pub verdict: String,
    /// What the optimiser did, a letter per curve: `c` converged, `n` not converged, `f`
    /// failed (not read or not fitted).
    pub status: String,
    /// The distinct models used.
    pub models: Vec<String>,
    /// Each curve's model, an index into `models` (none without a fit).
    pub model: Vec<Option<u8>>,
    /// Why the verdict is not good (the row's reasons, or its error).
    pub reasons: Vec<Vec<String>>,
    /// The warnings that are not among the reasons.
    pub warnings: Vec<Vec<String>>,
}

/// One quantity's values, a value per curve.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Column {
    /// Its name (`E_star`, `contact_point`; `map.csv`'s column or the heat map's file stem).
    pub name: String,
    /// The name shown (`contact point`, `quality (0-10)`).
    pub label: String,
    /// SI unit without prefix (empty: dimensionless).
    pub unit: String,
    /// The values [unit]; `None` where a curve has none.
    pub values: Vec<Option<f64>>,
    /// Their standard errors [unit], where the quantity has them.
    pub errors: Option<Vec<Option<f64>>>,
}

/// A fitted parameter of a joint fit.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Parameter {
    /// Its name.
    pub name: String,
    /// SI unit.
    pub unit: String,
    /// The value [unit].
    pub value: Option<f64>,
    /// Its standard error [unit], where determined.
    pub std_error: Option<f64>,
    /// Whether it is derived from the free ones (k_H from W, E from E*).
    pub derived: bool,
}

/// The joint fit of a single fit's page.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct JointFit {
    /// The model used.
    pub model: String,
    /// The verdict: `good`, `poor`, `failed`.
    pub verdict: String,
    /// Why the optimiser stopped.
    pub reason: String,
    /// Why the verdict is not good.
    pub reasons: Vec<String>,
    /// The warnings that are not among the reasons.
    pub warnings: Vec<String>,
    /// Free and derived parameters.
    pub parameters: Vec<Parameter>,
}

/// What the report shows (module docs).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Page {
    /// What was fitted (the inputs' names).
    pub title: String,
    /// `adhfit` and its version.
    pub version: String,
    /// A batch's page or a fit's.
    pub kind: PageKind,
    /// The run's settings.
    pub settings: Vec<Setting>,
    /// The map's grid; `None` for a fit or a batch without positions.
    pub grid: Option<Grid>,
    /// The curves.
    pub curves: Curves,
    /// Their values.
    pub quantities: Vec<Column>,
    /// The joint fit of a fit's page.
    pub fit: Option<JointFit>,
    /// The curves' sketches, packed (`report::encode`: 16-bit codes, deflated, base64).
    pub sketches: String,
    /// The name of the `map.csv` beside the page that holds a row per curve, where there is
    /// one.
    pub map_csv: Option<String>,
    /// The colours of the curves and marks.
    pub colours: Colours,
}

/// `v` rounded to 7 significant digits (`None` if not finite).
fn r7(v: Option<f64>) -> Option<f64> {
    let v = v.filter(|v| v.is_finite())?;
    format!("{v:.6e}").parse().ok()
}

/// A unit as the page writes it: `-` (dimensionless) as none.
fn unit(u: &str) -> String {
    match u {
        "-" => String::new(),
        u => u.to_string(),
    }
}

/// The version line.
fn version() -> String {
    format!("adhfit {}", env!("CARGO_PKG_VERSION"))
}

impl Curves {
    /// The curves of `rows`.
    fn of(rows: &[BatchRow]) -> Self {
        let mut c = Curves::default();
        for r in rows {
            let (head, rest) = match r.file.rfind('#') {
                Some(k) => r.file.split_at(k),
                None => (r.file.as_str(), ""),
            };
            let p = match c.prefixes.iter().position(|x| x == head) {
                Some(p) => p,
                None => {
                    c.prefixes.push(head.to_string());
                    c.prefixes.len() - 1
                }
            };
            c.prefix.push(p as u32);
            c.rest.push(rest.to_string());
            c.index.push(r.index);
            c.x_m.push(r7(r.x_m));
            c.y_m.push(r7(r.y_m));
            c.verdict.push(match r.verdict {
                Verdict::Good => 'g',
                Verdict::Poor => 'p',
                Verdict::Failed => 'f',
            });
            c.status.push(match r.status {
                Status::Converged => 'c',
                Status::NotConverged => 'n',
                Status::Failed => 'f',
            });
            let model = r.report.as_ref().map(|rep| rep.model.clone());
            c.model.push(model.map(|m| {
                let k = c.models.iter().position(|x| *x == m).unwrap_or_else(|| {
                    c.models.push(m);
                    c.models.len() - 1
                });
                u8::try_from(k).unwrap_or(u8::MAX)
            }));
            let reasons = r.reasons();
            let warnings = (r.report.iter().flat_map(|rep| &rep.warnings))
                .filter(|w| !reasons.contains(w))
                .cloned()
                .collect();
            c.reasons.push(reasons);
            c.warnings.push(warnings);
        }
        c
    }
}

/// The columns of [`report_quantities`] over `rows`.
fn columns(rows: &[BatchRow], free: &[String]) -> Vec<Column> {
    (report_quantities(free).into_iter())
        .map(|q| {
            let errors: Vec<Option<f64>> = rows.iter().map(|r| r7(q.std_error(r))).collect();
            Column {
                values: rows.iter().map(|r| r7(q.value(r))).collect(),
                errors: errors.iter().any(Option::is_some).then_some(errors),
                name: q.name,
                label: q.label,
                unit: unit(q.unit),
            }
        })
        .collect()
}

impl Page {
    /// The page of a batch titled `title`: its `rows`, the sketch of each row's curve
    /// (`sketches[i]` of row `i`, `None` where there is none), the quantities of `free`, the
    /// run's `settings`; `map_csv` names the table beside the page.
    ///
    /// # Errors
    /// [`adhfit_core::Error::Fit`] if the curves cannot be packed (they are, in memory).
    pub fn of_batch(
        title: &str,
        rows: &[BatchRow],
        sketches: &[Option<CurveSketch>],
        free: &[String],
        settings: Vec<Setting>,
        map_csv: Option<&str>,
    ) -> Result<Self> {
        let drawn: Vec<Option<&CurveSketch>> = (0..rows.len())
            .map(|i| sketches.get(i).and_then(Option::as_ref))
            .collect();
        Ok(Page {
            title: title.to_string(),
            version: version(),
            kind: PageKind::Batch,
            settings,
            grid: Grid::of(rows),
            curves: Curves::of(rows),
            quantities: columns(rows, free),
            fit: None,
            sketches: encode(&drawn)?,
            map_csv: map_csv.map(str::to_string),
            colours: Colours::default(),
        })
    }

    /// The page of one fit titled `title`: the fit of `obj` reported in `report`, a curve per
    /// force curve with its own values (contact point, baseline, misfit, quality), and the
    /// run's `settings`.
    ///
    /// # Errors
    /// Those of [`Objective::model_values`] at the solution.
    pub fn of_fit(
        title: &str,
        obj: &Objective,
        report: &FitReport,
        settings: Vec<Setting>,
    ) -> Result<Self> {
        let drawn = sketches(obj, report)?;
        // A row per force curve: the report with that curve's nuisance and experiment alone
        // (the verdict and its reasons are the fit's, shown once).
        let rows: Vec<BatchRow> = (report.nuisance.iter().enumerate())
            .map(|(j, (name, n))| {
                let mut sub = report.clone();
                sub.nuisance = vec![(name.clone(), n.clone())];
                sub.experiments = (report.experiments.iter())
                    .filter(|e| e.name == *name)
                    .take(1)
                    .cloned()
                    .collect();
                (sub.reasons, sub.warnings) = (Vec::new(), Vec::new());
                BatchRow::of_report(name.clone(), j, sub, None)
            })
            .collect();
        let free: Vec<String> = report.free.clone();
        let param = |derived: bool| {
            move |(name, e): &(String, adhfit_fit::Estimate)| Parameter {
                name: name.clone(),
                unit: unit(e.unit),
                value: r7(Some(e.value)),
                std_error: r7(e.std_error),
                derived,
            }
        };
        let parameters = (report.parameters.iter().map(param(false)))
            .chain(report.derived.iter().map(param(true)))
            .collect();
        let fit = JointFit {
            model: report.model.clone(),
            verdict: report.status.name().to_string(),
            reason: report.reason.clone(),
            reasons: report.reasons.clone(),
            warnings: (report.warnings.iter())
                .filter(|w| !report.reasons.contains(w))
                .cloned()
                .collect(),
            parameters,
        };
        let shown: Vec<Option<&CurveSketch>> = drawn.iter().map(Some).collect();
        Ok(Page {
            title: title.to_string(),
            version: version(),
            kind: PageKind::Fit,
            settings,
            grid: None,
            curves: Curves::of(&rows),
            quantities: columns(&rows, &free),
            fit: Some(fit),
            sketches: encode(&shown)?,
            map_csv: None,
            colours: Colours::default(),
        })
    }
}
