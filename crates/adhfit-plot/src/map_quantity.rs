//! The quantities a map shows ([`MapQuantity`]): each free parameter, the contact point, the
//! pull-off force, the maximum indentation, RMS over noise, quality and R² (the heat maps of
//! `--map-plot`, [`map_quantities`]), and for the HTML report the baseline and the RMS
//! residual too; each read from a batch's row, with its standard error where the fit gives
//! one.

use adhfit_fit::{BatchRow, CurveValues, Quantity};

/// How a value is read from a row.
type Read = Box<dyn Fn(&BatchRow) -> Option<f64> + Send + Sync>;

/// A quantity a map shows.
pub struct MapQuantity {
    /// Its name: the heat map's file stem and title, the report's key (`E_star`,
    /// `contact_point`, `quality`).
    pub name: String,
    /// The name on the colour bar (`contact point`, `quality (0-10)`).
    pub label: String,
    /// Its SI unit without prefix (`Pa`, `m`, `N`; empty: dimensionless).
    pub unit: &'static str,
    value: Read,
    std_error: Read,
}

impl MapQuantity {
    /// Its value [`unit`](Self::unit) in row `r`, where the row has one.
    pub fn value(&self, r: &BatchRow) -> Option<f64> {
        (self.value)(r)
    }

    /// The standard error of its value in row `r`, where the fit gives one.
    pub fn std_error(&self, r: &BatchRow) -> Option<f64> {
        (self.std_error)(r)
    }

    /// A quantity read from a row's [`CurveValues`], with its standard error.
    fn of_values(
        name: &str,
        label: &str,
        unit: &'static str,
        value: fn(&CurveValues) -> Option<f64>,
        std_error: fn(&CurveValues) -> Option<f64>,
    ) -> Self {
        MapQuantity {
            name: name.into(),
            label: label.into(),
            unit,
            value: Box::new(move |r| r.values.as_ref().and_then(value)),
            std_error: Box::new(move |r| r.values.as_ref().and_then(std_error)),
        }
    }

    /// A quantity of the row's first experiment (quality, R², RMS), without an error.
    fn of_experiment(
        name: &str,
        label: &str,
        unit: &'static str,
        value: fn(&adhfit_fit::ExperimentFit) -> Option<f64>,
    ) -> Self {
        MapQuantity {
            name: name.into(),
            label: label.into(),
            unit,
            value: Box::new(move |r| value(r.report.as_ref()?.experiments.first()?)),
            std_error: Box::new(|_| None),
        }
    }
}

/// The free parameter `name`: its value and standard error in each row's report.
fn free_quantity(name: &str) -> MapQuantity {
    let unit = name.parse::<Quantity>().map_or("", |q| q.unit());
    let estimate = |name: String| {
        move |r: &BatchRow| {
            let rep = r.report.as_ref()?;
            Some(rep.parameters.iter().find(|(n, _)| *n == name)?.1.clone())
        }
    };
    let (v, e) = (estimate(name.to_string()), estimate(name.to_string()));
    MapQuantity {
        name: name.into(),
        label: name.into(),
        unit,
        value: Box::new(move |r| v(r).map(|e| e.value)),
        std_error: Box::new(move |r| e(r).and_then(|e| e.std_error)),
    }
}

/// The quantities of the heat maps (`--map-plot`): each of `free`, contact point, pull-off
/// force, maximum indentation, RMS over noise, quality, R².
pub fn map_quantities(free: &[String]) -> Vec<MapQuantity> {
    let none = |_: &CurveValues| None;
    let mut v: Vec<MapQuantity> = free.iter().map(|f| free_quantity(f)).collect();
    v.extend([
        MapQuantity::of_values(
            "contact_point",
            "contact point",
            "m",
            |v| Some(v.contact_point_m),
            |v| v.contact_point_std_error_m,
        ),
        MapQuantity::of_values(
            "pull_off_force",
            "pull-off force",
            "N",
            |v| v.pull_off_n,
            none,
        ),
        MapQuantity::of_values(
            "max_indentation",
            "maximum indentation",
            "m",
            |v| Some(v.max_indentation_m),
            none,
        ),
        MapQuantity::of_values(
            "rms_over_noise",
            "RMS / noise",
            "",
            |v| Some(v.rms_over_noise),
            none,
        ),
        MapQuantity::of_experiment("quality", "quality (0-10)", "", |e| e.quality),
        MapQuantity::of_experiment("r2", "R²", "", |e| e.r2),
    ]);
    v
}

/// The quantities of the HTML report: those of [`map_quantities`], then the baseline (with
/// its standard error) and the RMS residual.
pub(crate) fn report_quantities(free: &[String]) -> Vec<MapQuantity> {
    let mut v = map_quantities(free);
    v.push(MapQuantity::of_values(
        "baseline",
        "baseline",
        "N",
        |v| Some(v.baseline_n),
        |v| v.baseline_std_error_n,
    ));
    v.push(MapQuantity::of_experiment(
        "rms",
        "RMS residual",
        "N",
        |e| Some(e.rms),
    ));
    v
}
