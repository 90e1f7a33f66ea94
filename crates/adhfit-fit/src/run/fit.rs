//! The fit of an objective, the one loop over the stages: the search (`solve`), the report of
//! its best candidate (`report::assemble`) and, for curves whose fitting range follows the
//! fitted contact point (`--range-from fitted`, `range_from = "fitted"`), the refit with the
//! ranges chosen again from the report (`run::follow`) until they settle.

use std::time::Instant;

use crate::objective::Objective;
use crate::options::FitOptions;
use crate::report::nuisance_entry;
use crate::report::{assemble, FitReport};
use crate::run::follow::{add, following, reselect, selections, MAX_ROUNDS};
use crate::solve::{search, search_from, stand_ins, Search};
use adhfit_core::error::Result;

/// Fits `obj`: runs Levenberg–Marquardt from the guess (and more starts if asked), keeps the
/// lowest cost, and reports values, errors, correlations, warnings and the work it took.
/// Curves whose range follows the fitted contact point (`range_from = fitted`) are fitted
/// again with the range chosen from the fit until it settles (`run::follow`).
pub fn fit(obj: &Objective, opts: &FitOptions) -> Result<FitReport> {
    let clock = Instant::now();
    let found = search(obj, opts)?;
    let mut report = until_settled(obj, opts, found)?;
    report.effort.wall_time_s = clock.elapsed().as_secs_f64();
    Ok(report)
}

/// The report of `found` (the first search of `obj`), refitted while the ranges of curves
/// with `range_from = fitted` change: see the module documentation. The report's effort sums
/// every fit's; each following curve's `contact_point` records the fits run and the points
/// the last one used. Where the ranges do not settle (a range chosen again keeps too few
/// points, the ranges cycle, [`MAX_ROUNDS`] fits, a rerun fails) the last fit is kept and a
/// warning says why.
fn until_settled(obj: &Objective, opts: &FitOptions, found: Search) -> Result<FitReport> {
    let following = following(obj);
    if following.is_empty() {
        return assemble(obj, found, opts);
    }
    let u0 = found.u0.clone();
    let mut current = obj.clone();
    let mut report = assemble(&current, found, opts)?;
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
        let stand_ins = stand_ins(&refit, opts);
        let found = match search_from(&refit, opts, start, u0.clone(), stand_ins, false) {
            Ok(f) => f,
            Err(e) => break Some(format!("the fit with the ranges chosen again failed: {e}")),
        };
        report = assemble(&refit, found, opts)?;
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
