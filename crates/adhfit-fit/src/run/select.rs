//! `--model auto`: fit the nested models `hertz` ⊂ `dmt` ⊂ `ad` (docs/model.md §4, §9) on the same
//! points and keep the one the data support best by the Bayesian information criterion; with
//! a scenario and lateral records, fit the friction limits AD1 and AD2 (docs/model.md §10) instead,
//! and report their cost ratio.
//!
//! The criterion of a candidate with k coordinates (free parameters and nuisance: contact
//! point, baseline, ...) fitted to n residuals r_i (σ-normalised) is
//!
//! ```text
//! BIC = χ²_eff + k ln n_eff,   χ²_eff = Σ r_i² / λ_i,   n_eff = Σ 1 / λ_i
//! ```
//!
//! where λ_i ≥ 1 is the long-run variance ratio of the noise of the curve of residual i (the
//! square of the standard-error inflation of `afm::noise`, 1 for white or given noise). With
//! correlated noise n points carry the information of about n/λ independent ones, and χ²
//! differences between models are inflated by λ: dividing by it keeps a model from being
//! chosen for fitting the noise's low-frequency wiggles. For white noise this is Schwarz's
//! criterion itself (−2 ln L up to a constant shared by all candidates, as the σ are the same).
//!
//! The smallest BIC wins; a richer model must lower it (beat the ln n_eff per added parameter),
//! so ties go to the simpler. A candidate with an implausible fitted value (`judge::checks`:
//! an attraction range the size of the probe, an adhesion force far below the noise, a
//! hysteresis beyond anything the data show) is not eligible; its `excluded` says why.
//! Candidates with a good verdict are preferred (a model whose
//! parameters the data leave undetermined is not one they support); a candidate that did not
//! converge (verdict `failed`) is not eligible. Where the chosen one's Tabor parameter is
//! outside the DMT regime, the JKR law is fitted as a candidate too (`run::jkr_candidate`). When `hertz` wins on both segments, its
//! report is a fit of the approach alone, as `--model hertz` fits a curve. The report of the chosen model carries every candidate under `model_selection`.

use crate::report::CandidateFit;
use crate::report::ModelSelection;
use crate::report::CRITERION;

use crate::judge::Verdict;
use crate::model::FitModel;
use crate::objective::Objective;
use crate::options::FitOptions;
use crate::quantity::{Free, Quantity};
use crate::report::FitReport;
use crate::run::fit::fit;
use crate::run::jkr_candidate::jkr_candidate;
use crate::run::plan::Prepared;
use crate::solve::FitWork;
use adhfit_afm::afm::{ForceCurve, Segments};
use adhfit_core::error::{Error, Result};

/// A finished fit: the objective it ran on (the chosen model's, for `auto`), its options and
/// its report.
#[derive(Debug)]
pub struct Fitted {
    /// The objective of the reported model.
    pub objective: Objective,
    /// The optimiser options.
    pub options: FitOptions,
    /// The report (with `model_selection` for `auto`).
    pub report: FitReport,
}

/// The start of a hysteresis factor k_H [1] warm-started from a model without hysteresis.
const NEAR_NONE: f64 = 1e-3;

impl Fitted {
    /// Fits `objective` with `options`.
    ///
    /// # Errors
    /// No start gives a finite cost ([`fit`]).
    pub fn run(objective: Objective, options: FitOptions) -> Result<Fitted> {
        let report = fit(&objective, &options)?;
        Ok(Fitted {
            objective,
            options,
            report,
        })
    }
}

/// Starts the free quantities of `options` that `from` fitted as well from its values (a
/// user's starting value is kept), a k_H it lacks near 0, and the curves' nuisance from its
/// solution.
fn warm_start(options: &mut FitOptions, free: &[Free], from: &FitReport, obj: &Objective) {
    options.nuisance = (obj.experiments.iter())
        .map(|e| {
            let n = from.nuisance.iter().find(|(name, _)| *name == e.name);
            n.map_or_else(Vec::new, |(_, n)| n.values())
        })
        .collect();
    let has = |n: &str| (from.parameters.iter().chain(&from.derived)).any(|(x, _)| x == n);
    // A hysteresis the other model lacks starts near none (k_H → 0 is the model without).
    let near_none = !has("k_H") && !has("W");
    for f in free {
        if near_none && f.quantity == Quantity::KH {
            let given = options.initial.iter().any(|(q, _)| *q == f.quantity);
            if !given
                && f.bounds
                    .is_none_or(|b| b.lo <= NEAR_NONE && NEAR_NONE <= b.hi)
            {
                options.initial.push((Quantity::KH, NEAR_NONE));
            }
            continue;
        }
        let name = f.quantity.name();
        let value = (from.parameters.iter().chain(&from.derived))
            .find(|(n, _)| n == name)
            .map(|(_, e)| e.value);
        let given = options.initial.iter().any(|(q, _)| *q == f.quantity);
        if let (Some(v), false) = (value, given) {
            let inside = f.bounds.is_none_or(|b| b.lo <= v && v <= b.hi);
            if v.is_finite() && v > 0.0 && inside {
                options.initial.push((f.quantity, v));
            }
        }
    }
}

/// The corrected χ², the effective number of residuals and the criterion of `report`'s solution
/// of `obj`: (χ²_eff, n_eff, BIC).
pub(crate) fn criterion(obj: &Objective, report: &FitReport) -> Result<(f64, f64, f64)> {
    let r = obj.residuals(&report.solution)?;
    let lambda = obj.row_inflation();
    let chi2: f64 = r.iter().zip(&lambda).map(|(r, l)| r * r / l).sum();
    let n_eff: f64 = lambda.iter().map(|l| 1.0 / l).sum();
    let k = obj.cols() as f64;
    Ok((chi2, n_eff, chi2 + k * n_eff.max(1.0).ln()))
}

/// Fits `curves` with the plan's model; for `auto` with each candidate model, keeping the one
/// of smallest BIC among those that converged.
///
/// # Errors
/// A model's objective cannot be built (bad curves or settings), or, for `auto`, no candidate
/// could be fitted (the error of the last one).
pub fn fit_curves(prepared: &Prepared<'_>, curves: Vec<ForceCurve>) -> Result<Fitted> {
    if prepared.model != FitModel::Auto {
        let (objective, options) = prepared.objective_for(curves)?;
        return Fitted::run(objective, options);
    }
    let segments = prepared.model.default_segments();
    // One candidate's fit on `segments`, warm-started from another's report where given.
    let fit_on = |model: FitModel, free: &[Free], segments, from: Option<&FitReport>| {
        let (objective, mut options) =
            prepared.objective_on(curves.clone(), model, free, segments)?;
        if let Some(r) = from {
            warm_start(&mut options, free, r, &objective);
        }
        Fitted::run(objective, options)
    };
    let run = |model, free: &[Free], from: Option<&FitReport>| fit_on(model, free, segments, from);
    let clock = std::time::Instant::now();
    let work = Tally::default();
    let mut fits: Vec<(FitModel, Result<Fitted>)> = (prepared.candidates.iter())
        .map(|(model, free)| (*model, run(*model, free, None)))
        .inspect(|(_, f)| work.add(f))
        .collect();
    refit_from_better(prepared, &mut fits, &run, &work);
    let mut candidates = prepared.candidates.clone();
    let mut rows = candidate_rows(&candidates, &fits)?;
    // Outside the DMT regime of the nested models' choice, JKR is a candidate too.
    let nested_choice = choose(&rows).and_then(|i| fits[i].1.as_ref().ok());
    if let Some(free) = jkr_candidate(prepared, nested_choice.map(|f| &f.report)) {
        let jkr = run(FitModel::Jkr, &free, None);
        work.add(&jkr);
        fits.push((FitModel::Jkr, jkr));
        candidates.push((FitModel::Jkr, free));
        rows = candidate_rows(&candidates, &fits)?;
    }
    let chosen = match choose(&rows) {
        Some(i) => i,
        // No candidate is good or determined: report the simplest one that ran (for the
        // nested force-curve models `hertz`, which is then reported on the approach), with
        // its verdict: a richer model the data do not support is no better answer.
        None => match fits.iter().position(|(_, r)| r.is_ok()) {
            Some(i) => i,
            None => {
                let last = fits.into_iter().next_back().map(|(_, r)| r);
                return match last {
                    Some(Err(e)) => Err(e),
                    _ => Err(Error::Fit("--model auto: no candidate model".into())),
                };
            }
        },
    };
    let mut selection = selection(rows, chosen);
    let (model, run) = fits.swap_remove(chosen);
    let mut fitted = run?;
    // Chosen on both segments, `hertz` is reported on the approach, as `--model hertz` fits
    // it (its retract carries the adhesion it does not model), unless --segment says.
    let both = curves.iter().all(|c| c.missing_segment().is_none());
    if model == FitModel::Hertz && prepared.plan.curve.segments.is_none() && both {
        let again = fit_on(model, &candidates[chosen].1, Segments::Approach, None);
        work.add(&again);
        fitted = again?;
        selection.reported_on = Some("approach");
    }
    fitted.report.model_selection = Some(selection);
    // The work of every candidate and refit, not the chosen one's alone.
    work.into_effort(&mut fitted.report.effort);
    fitted.report.effort.wall_time_s = clock.elapsed().as_secs_f64();
    Ok(fitted)
}

/// The work of every fit of a model selection: iterations, cost and Jacobian evaluations,
/// starts.
#[derive(Default)]
struct Tally(std::cell::Cell<(u64, u64, u64, usize)>);

impl Tally {
    /// Adds the work of `f`, where it ran.
    fn add(&self, f: &Result<Fitted>) {
        if let Ok(f) = f {
            let e = &f.report.effort;
            let w = self.0.get();
            self.0.set((
                w.0 + e.iterations,
                w.1 + e.cost_evaluations,
                w.2 + e.gradient_evaluations,
                w.3 + e.starts,
            ));
        }
    }

    /// Writes the sums into `effort` (its wall time is set apart).
    fn into_effort(self, effort: &mut FitWork) {
        let (iterations, costs, jacobians, starts) = self.0.into_inner();
        effort.iterations = iterations;
        effort.cost_evaluations = costs;
        effort.gradient_evaluations = jacobians;
        effort.starts = starts;
    }
}

/// One candidate's fit: its model and free quantities, warm-started from a report where given.
type Run<'a> = dyn Fn(FitModel, &[Free], Option<&FitReport>) -> Result<Fitted> + 'a;

/// Fits again, from a better candidate's values, a candidate whose cost is above it.
///
/// The models are nested, so a richer model's minimum is at most a simpler one's: a
/// candidate whose cost is above another's when nesting says it need not be (a richer one
/// above a simpler one; a simpler one above a richer one, whose solution it may share) may
/// have stopped in a local minimum, and is fitted again from the other's values. The
/// friction limits AD1 and AD2 are not nested, but share every parameter: the worse one
/// is fitted again from the better one's values too, so that the comparison rejects a
/// limit for its law, not for the minimum its own start found.
fn refit_from_better(
    prepared: &Prepared<'_>,
    fits: &mut [(FitModel, Result<Fitted>)],
    run: &Run<'_>,
    work: &Tally,
) {
    for i in 0..fits.len() {
        for j in 0..fits.len() {
            let (Ok(a), Ok(b)) = (&fits[i].1, &fits[j].1) else {
                continue;
            };
            if i == j || b.report.cost >= a.report.cost * (1.0 - 1e-6) {
                continue;
            }
            let (model, free) = &prepared.candidates[i];
            let again = run(*model, free, Some(&b.report));
            work.add(&again);
            if let Ok(again) = again {
                if again.report.cost < a.report.cost * (1.0 - 1e-9) {
                    fits[i].1 = Ok(again);
                }
            }
        }
    }
}

/// Each candidate (of `candidates`: model and free quantities) as the report lists it: its
/// cost and criterion, or why it could not be fitted.
fn candidate_rows(
    candidates: &[(FitModel, Vec<Free>)],
    fits: &[(FitModel, Result<Fitted>)],
) -> Result<Vec<CandidateFit>> {
    let mut rows = Vec::with_capacity(fits.len());
    for (model, run) in fits {
        let free = (candidates.iter())
            .find(|(m, _)| m == model)
            .map(|(_, f)| f.iter().map(|f| f.quantity.name().to_string()).collect())
            .unwrap_or_default();
        let row = match run {
            Ok(f) => {
                let (chi2, n_eff, bic) = criterion(&f.objective, &f.report)?;
                CandidateFit {
                    model: model.name(),
                    free,
                    cost: f.report.cost,
                    chi2,
                    parameters: f.objective.cols(),
                    points: f.objective.rows(),
                    effective_points: n_eff,
                    bic,
                    delta_bic: None,
                    status: f.report.status,
                    chosen: false,
                    error: None,
                    excluded: (f.report.reasons.iter())
                        .find(|r| r.starts_with("implausible:"))
                        .cloned(),
                    determined: !f
                        .report
                        .reasons
                        .iter()
                        .any(|r| UNDETERMINED.iter().any(|c| r.starts_with(&format!("{c}:")))),
                }
            }
            Err(e) => CandidateFit {
                model: model.name(),
                free,
                cost: f64::NAN,
                chi2: f64::NAN,
                parameters: 0,
                points: 0,
                effective_points: 0.0,
                bic: f64::NAN,
                delta_bic: None,
                status: Verdict::Failed,
                chosen: false,
                error: Some(e.to_string()),
                excluded: None,
                determined: false,
            },
        };
        rows.push(row);
    }
    Ok(rows)
}

/// Whether a candidate may be chosen: it converged, has a finite criterion, and no fitted
/// value of it is implausible (`judge::checks`: an attraction range the size of the probe, an
/// adhesion force far below the noise, ...).
fn eligible(r: &CandidateFit) -> bool {
    r.status != Verdict::Failed && r.bic.is_finite() && r.excluded.is_none()
}

/// The smallest BIC among the eligible candidates that pass `tier`; on a tie the simpler
/// (earlier) candidate: (index, BIC).
fn smallest(rows: &[CandidateFit], tier: &dyn Fn(&CandidateFit) -> bool) -> Option<(usize, f64)> {
    (rows.iter().enumerate())
        .filter(|(_, r)| eligible(r) && tier(r))
        .fold(None::<(usize, f64)>, |b, (i, r)| match b {
            Some((_, v)) if v <= r.bic => b,
            _ => Some((i, r.bic)),
        })
}

/// The reasons that say the data do not determine a candidate's parameters.
const UNDETERMINED: [&str; 6] = [
    "undetermined",
    "rank_deficient",
    "ran_away",
    "at_bound",
    "large_error",
    "zero_start",
];

/// The chosen candidate: the smallest BIC among the eligible candidates whose verdict is
/// good, else among those whose parameters the data determine (a model whose parameters the
/// data do not determine is not one they support, whatever its χ²); `None` when there is
/// neither.
fn choose(rows: &[CandidateFit]) -> Option<usize> {
    smallest(rows, &|r| r.status == Verdict::Good)
        .or_else(|| smallest(rows, &|r| r.determined))
        .map(|b| b.0)
}

/// The report's `model_selection` with candidate `chosen`: ΔBIC against the smallest eligible
/// BIC, and the cost ratio of the next best to the chosen.
fn selection(mut rows: Vec<CandidateFit>, chosen: usize) -> ModelSelection {
    let min = smallest(&rows, &|_| true).map(|b| b.1);
    for (i, r) in rows.iter_mut().enumerate() {
        r.chosen = i == chosen;
        // Every candidate that ran gets its ΔBIC, an excluded one too (it is not chosen, but
        // how well it fits is still worth reading).
        if let (Some(m), true) = (min, r.status != Verdict::Failed && r.bic.is_finite()) {
            r.delta_bic = Some(r.bic - m);
        }
    }
    let chosen_cost = rows[chosen].cost;
    let cost_ratio = (rows.iter().enumerate())
        .filter(|(i, r)| *i != chosen && r.cost.is_finite())
        .map(|(_, r)| r.cost / chosen_cost)
        .filter(|x| x.is_finite())
        .reduce(f64::min);
    ModelSelection {
        criterion: CRITERION,
        formula: "BIC = chi2_eff + k ln n_eff; chi2_eff = sum r_i^2/lambda_i, n_eff = sum \
                  1/lambda_i (lambda_i: the long-run variance ratio of the curve's noise)",
        chosen: rows[chosen].model.clone(),
        candidates: rows,
        cost_ratio,
        reported_on: None,
    }
}
