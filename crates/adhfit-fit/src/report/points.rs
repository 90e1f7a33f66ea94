//! The `--curves` CSV: data, model and residual at every point of every experiment.

use std::io::Write;

use crate::experiment::{dispatch, PointColumns};
use crate::objective::Objective;
use crate::report::fit_report::FitReport;
use adhfit_core::error::{Error, Result};

/// Header of the points CSV.
pub(crate) const HEADER: &str =
    "experiment,kind,point,segment,x,x_unit,overlap_m,data,model,residual,unit,in_fit";

/// Writes one row per data point at the fitted solution: `x` is the data overlap [m] of
/// curves, the sample time [s] of histories, else empty; `overlap_m` the model overlap h − c of
/// curves; `data`, `model` and `residual` (model − data) in `unit`; `in_fit` 1 for the points
/// that entered the fit, 0 for curve points outside its fitting range.
pub fn write_points(obj: &Objective, report: &FitReport, mut w: impl Write) -> Result<()> {
    let io = |e: std::io::Error| Error::Io {
        path: "<points csv>".into(),
        source: e,
    };
    let pred = obj.model_values(&report.solution)?;
    writeln!(w, "{HEADER}").map_err(io)?;
    for (k, e) in obj.experiments.iter().enumerate() {
        let data = obj.measured(k);
        let mut in_fit = vec![false; data.len()];
        for &i in fitted_points(obj, report, k) {
            in_fit[i] = true;
        }
        let name = e.name.replace(',', ";");
        let kind = e.kind_name();
        let nuisance = obj.nuisance_values(k, &report.solution);
        for (i, (d, m)) in data.iter().zip(&pred[k]).enumerate() {
            let PointColumns {
                segment,
                x,
                x_unit,
                overlap,
                unit,
            } = dispatch!(&e.kind, meas => meas.columns(i, &nuisance));
            writeln!(
                w,
                "{name},{kind},{i},{segment},{x},{x_unit},{overlap},{d:e},{m:e},{:e},{unit},{}",
                m - d,
                u8::from(in_fit[i])
            )
            .map_err(io)?;
        }
    }
    Ok(())
}

/// The indentation [m] at every point of experiment `k` at the fitted solution of `report`:
/// the model overlap h − c past the fitted contact point (the `overlap_m` column of
/// [`write_points`]; negative before contact). `None` if experiment `k` is not a force curve.
pub fn indentation(obj: &Objective, report: &FitReport, k: usize) -> Option<Vec<f64>> {
    let t = obj.experiments.get(k)?.curve()?;
    let c = *obj.nuisance_values(k, &report.solution).first()?;
    Some(t.curve.h.iter().map(|h| h - c).collect())
}

/// The values of experiment `k` that entered the last fit of `report` (a fit of `obj`):
/// for a curve whose range followed the fitted contact point the points of its last range,
/// else [`Objective::selected`].
pub fn fitted_points<'a>(obj: &'a Objective, report: &'a FitReport, k: usize) -> &'a [usize] {
    nuisance_entry(obj, k)
        .and_then(|i| report.nuisance.get(i))
        .and_then(|(_, n)| n.contact_point.fitted_points.as_deref())
        .unwrap_or(obj.selected(k))
}

/// The index of experiment `k`'s entry in a report's `nuisance` (one per force curve, in
/// order), if it is a curve.
pub(crate) fn nuisance_entry(obj: &Objective, k: usize) -> Option<usize> {
    obj.experiments[k].curve()?;
    Some(
        obj.experiments[..k]
            .iter()
            .filter(|e| e.curve().is_some())
            .count(),
    )
}
