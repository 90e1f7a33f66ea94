//! A fitting range that follows the fitted contact point (`--range-from fitted`,
//! `range_from = "fitted"`): after a fit, the range of every such curve is chosen again from
//! its fitted contact point and baseline (offset, and slope where fitted); `run::fit` reruns
//! the fit from the previous solution until no range changes, at most [`MAX_ROUNDS`] fits.
//! This file chooses the ranges and keeps the count; it calls neither the search nor the
//! report.
//! Each fit keeps its cost a smooth function of the coordinates (its points are fixed while
//! it runs); only between fits do points enter or leave. With every curve's range measured
//! from its estimate (the default) the first fit is the report.

use crate::objective::Objective;
use crate::report::nuisance_entry;
use crate::report::FitReport;
use crate::solve::FitWork;
use adhfit_afm::afm::{ContactEstimate, RangeFrom};
use adhfit_core::error::Result;

/// Most fits of one objective whose ranges follow the fitted contact points (the first
/// included).
pub(crate) const MAX_ROUNDS: usize = 5;

/// The experiments whose fitting range follows the fitted contact point: curves with
/// `range_from = fitted` and a range that does not keep every point.
pub(crate) fn following(obj: &Objective) -> Vec<usize> {
    (obj.experiments.iter().enumerate())
        .filter(|(_, e)| {
            e.curve()
                .is_some_and(|t| t.contact.range_from == RangeFrom::Fitted && !t.range.is_all())
        })
        .map(|(k, _)| k)
        .collect()
}

/// The current selections of the experiments `following`.
pub(crate) fn selections(obj: &Objective, following: &[usize]) -> Vec<Vec<usize>> {
    following
        .iter()
        .map(|&k| obj.selected(k).to_vec())
        .collect()
}

/// The ranges of the curves `following`, chosen from the contact points and baselines of
/// `report` (the fit of `obj`).
pub(crate) fn reselect(
    obj: &Objective,
    report: &FitReport,
    following: &[usize],
) -> Result<Vec<Vec<usize>>> {
    following
        .iter()
        .map(|&k| {
            let e = &obj.experiments[k];
            let (Some(t), Some(i)) = (e.curve(), nuisance_entry(obj, k)) else {
                return Ok(obj.selected(k).to_vec());
            };
            let n = &report.nuisance[i].1;
            let reference = ContactEstimate {
                contact_m: n.contact_offset,
                baseline_n: n.force_offset,
                slope_n_m: n.baseline_slope,
            };
            t.select_from(&e.name, &reference, "fitted")
        })
        .collect()
}

/// Adds the work of `more` to `total` (the starts and limit stay the first fit's).
pub(crate) fn add(total: &mut FitWork, more: &FitWork) {
    total.iterations += more.iterations;
    total.cost_evaluations += more.cost_evaluations;
    total.gradient_evaluations += more.gradient_evaluations;
}
