//! A fitting range that follows the fitted contact point (`--range-from fitted`,
//! `range_from = "fitted"`): after a fit, the range of every such curve is chosen again from
//! its fitted contact point and baseline (offset, and slope where fitted), and the fit is
//! rerun from the previous solution, until no range changes, at most [`MAX_ROUNDS`] fits.
//! Each fit keeps its cost a smooth function of the coordinates (its points are fixed while
//! it runs); only between fits do points enter or leave. With every curve's range measured
//! from its estimate (the default) the first fit is the report.

use crate::report::assemble::assemble;
use crate::solve::candidate::Search;
use crate::objective::least_squares::Objective;
use crate::options::FitOptions;
use crate::report::fit_report::{FitReport, FitWork};
use crate::solve::starts::stand_ins;
use crate::solve::search::search_from;
use adhfit_afm::afm::{ContactEstimate, RangeFrom};
use adhfit_core::error::Result;

/// Most fits of one objective whose ranges follow the fitted contact points (the first
/// included).
pub(crate) const MAX_ROUNDS: usize = 5;

/// The report of `found` (the first search of `obj`), refitted while the ranges of curves
/// with `range_from = fitted` change: see the module documentation. The report's effort sums
/// every fit's; each following curve's `contact_point` records the fits run and the points
/// the last one used. Where the ranges do not settle (a range chosen again keeps too few
/// points, the ranges cycle, [`MAX_ROUNDS`] fits, a rerun fails) the last fit is kept and a
/// warning says why.
pub(crate) fn follow(obj: &Objective, opts: &FitOptions, found: Search) -> Result<FitReport> {
    let following: Vec<usize> = (obj.experiments.iter().enumerate())
        .filter(|(_, e)| {
            e.curve()
                .is_some_and(|t| t.contact.range_from == RangeFrom::Fitted && !t.range.is_all())
        })
        .map(|(k, _)| k)
        .collect();
    if following.is_empty() {
        return assemble(obj, found);
    }
    let u0 = found.u0.clone();
    let mut current = obj.clone();
    let mut report = assemble(&current, found)?;
    let mut work = report.effort.clone();
    let mut fits = 1;
    let mut seen = vec![selections(&current, &following)];
    let trouble = loop {
        let next = match reselect(&current, &report, &following) {
            Ok(next) => next,
            Err(e) => break Some(format!("a range chosen from the fitted contact point: {e}")),
        };
        if next == seen[seen.len() - 1] {
            break None;
        }
        if seen.contains(&next) {
            break Some(format!(
                "the ranges returned to those of an earlier fit after {fits} fits (they cycle)"
            ));
        }
        if fits >= MAX_ROUNDS {
            break Some(format!("the ranges still changed after {MAX_ROUNDS} fits"));
        }
        let mut refit = current.clone();
        for (&k, index) in following.iter().zip(&next) {
            refit = refit.with_selected(k, index.clone())?;
        }
        let start = (vec![report.solution.clone()], 0);
        let found = match search_from(&refit, opts, start, u0.clone(), stand_ins(&refit, opts)) {
            Ok(f) => f,
            Err(e) => break Some(format!("the fit with the ranges chosen again failed: {e}")),
        };
        report = assemble(&refit, found)?;
        add(&mut work, &report.effort);
        current = refit;
        seen.push(next);
        fits += 1;
    };
    report.effort = work;
    for &k in &following {
        let Some(i) = nuisance_entry(&current, k) else {
            continue;
        };
        let cp = &mut report.nuisance[i].1.contact_point;
        cp.range_rounds = fits;
        cp.fitted_points = Some(current.selected(k).to_vec());
    }
    if let Some(why) = trouble {
        report.warnings.push(format!(
            "range_from fitted: {why}; the last fit's ranges are kept ({fits} fit{})",
            if fits == 1 { "" } else { "s" }
        ));
    }
    Ok(report)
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

/// The current selections of the experiments `following`.
fn selections(obj: &Objective, following: &[usize]) -> Vec<Vec<usize>> {
    following
        .iter()
        .map(|&k| obj.selected(k).to_vec())
        .collect()
}

/// The ranges of the curves `following`, chosen from the contact points and baselines of
/// `report` (the fit of `obj`).
fn reselect(obj: &Objective, report: &FitReport, following: &[usize]) -> Result<Vec<Vec<usize>>> {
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

/// The index of experiment `k`'s entry in a report's `nuisance` (one per force curve, in
/// order), if it is a curve.
fn nuisance_entry(obj: &Objective, k: usize) -> Option<usize> {
    obj.experiments[k].curve()?;
    Some(
        obj.experiments[..k]
            .iter()
            .filter(|e| e.curve().is_some())
            .count(),
    )
}

/// Adds the work of `more` to `total` (the starts and limit stay the first fit's).
fn add(total: &mut FitWork, more: &FitWork) {
    total.iterations += more.iterations;
    total.cost_evaluations += more.cost_evaluations;
    total.gradient_evaluations += more.gradient_evaluations;
}
