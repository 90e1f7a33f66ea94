//! The lateral records of a fit as a figure ([`fit_lateral`]): each record's loop with the
//! model at the solution, and friction against load with the fitted line µ (F_N + F_L) of
//! the loading branch (docs/model.md §10), drawn by [`lateral_figure`].

use std::path::Path;

use crate::lateral::{lateral_figure, FrictionLoad, FrictionPoint, LateralLoop};
use adhfit_core::error::{Error, Result};
use adhfit_fit::{readable, FitReport, Objective};

/// Samples of the fitted friction line.
const LINE_POINTS: usize = 64;

/// Draws the lateral records of `obj` at the solution of `report` into `path` (SVG, atomic).
///
/// # Errors
/// [`Error::Setting`] if the fit has no lateral records; the errors of [`lateral_figure`].
pub fn fit_lateral(obj: &Objective, report: &FitReport, path: &Path) -> Result<()> {
    let model = obj.model_values(&report.solution)?;
    let p = obj.params(&report.solution);
    let mut loops = Vec::new();
    let mut points = Vec::new();
    for (k, e) in obj.experiments.iter().enumerate() {
        let (Some(t), Some(fit)) = (e.lateral(), report.experiments[k].lateral.as_ref()) else {
            continue;
        };
        let mut at = 0;
        for (rec, r) in t.contact.records.iter().zip(&fit.records) {
            let n = rec.force.len();
            let fitted = model[k].get(at..at + n).ok_or_else(|| {
                Error::setting("", format!("--plot: {} has fewer model values", e.name))
            })?;
            at += n;
            loops.push(LateralLoop {
                title: format!("{} · record {}", e.name, rec.id),
                load: rec.load,
                x: &rec.x,
                measured: &rec.force,
                fitted,
                f_c: r.friction_n,
                k_eff: r.stick_slope_n_m,
                offset: r.force_offset_n,
                branch: r.branch,
            });
            points.push(FrictionPoint {
                load: rec.load,
                measured: r.measured_friction_n,
                fitted: r.friction_n,
                branch: r.branch,
            });
        }
    }
    if loops.is_empty() {
        return Err(Error::setting(
            "",
            "--plot: the fit has no lateral records to draw",
        ));
    }
    let top = points.iter().map(|q| q.load).fold(0.0, f64::max) * 1.1;
    let bottom = (points.iter().map(|q| q.load).fold(0.0, f64::min)).max(-p.f_l);
    let line: Vec<(f64, f64)> = (0..=LINE_POINTS)
        .map(|i| bottom + (top - bottom) * i as f64 / LINE_POINTS as f64)
        .map(|load| (load, p.mu * (load + p.f_l).max(0.0)))
        .collect();
    let friction = FrictionLoad {
        points: &points,
        line: &line,
        label: format!(
            "loading branch µ (F_N + F_L): µ = {}, F_L = {}",
            readable(p.mu, None, ""),
            readable(p.f_l, None, "N")
        ),
    };
    lateral_figure(&loops, &friction, path)
}
