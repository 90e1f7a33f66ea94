//! A fit's report from the best candidate of the search, in named steps: the covariance at the
//! solution (`judge::covariance`), values with standard errors (the delta method for derived
//! quantities and contact offsets), nuisances, correlations, per-experiment residuals, the
//! Tabor parameter, then the judgement (checks, verdict, quality ratings).

use crate::experiment::{dispatch, Context, Nuisance};
use crate::judge::{
    analyse_conditional, correlation, curve_quality, depth_profile, depth_stability, derived,
    experiment_fits, findings, judge, parameter_estimates, rating, std_error, tabor, Analysis,
    Evidence, ExperimentFit, Tabor, Verdict,
};
use crate::objective::{Objective, Rows};
use crate::options::FitOptions;
use crate::quantity::Quantity;
use crate::report::fit_report::FitReport;
use crate::solve::{Candidate, Search};
use adhfit_core::error::Result;

/// The report of `found`, the search's result for `obj` (wall time left at 0).
pub(crate) fn assemble(obj: &Objective, found: Search, opts: &FitOptions) -> Result<FitReport> {
    let Candidate {
        u,
        reason,
        converged,
        ..
    } = found.best;
    let mut work = found.work;
    let (r, jac) = match found.jacobian {
        Some(at_best) => at_best,
        None => {
            work.gradient_evaluations += 1;
            obj.jacobian_rows(&u)?
        }
    };
    let sigma_known = !obj
        .experiments
        .iter()
        .any(|e| dispatch!(&e.kind, m => m.noise_estimated()));
    // Parameters at a bound are held there: the others' covariance is conditional on them.
    let mut fixed = vec![false; obj.cols()];
    for (i, f) in obj.set.free.iter().enumerate() {
        fixed[i] = f.at_bound(u[i]).is_some();
    }
    let a = analyse_conditional(&r, &jac, sigma_known, &fixed, &obj.row_inflation());
    let pred = obj.predictions(&u)?;
    let cost = 0.5 * r.iter().map(|x| x * x).sum::<f64>();
    let mut report = FitReport {
        converged,
        reason,
        status: Verdict::Good,
        reasons: Vec::new(),
        free: obj
            .set
            .free
            .iter()
            .map(|f| f.quantity.name().to_string())
            .collect(),
        parameters: parameter_estimates(obj, &a, &u, &found.u0),
        derived: derived(obj, &u, &found.u0, &a.cov, &fixed),
        nuisance: nuisances(obj, &a, &u, &found.estimates),
        correlation: correlation(&a, obj.set.len()),
        condition_number: a.condition,
        warnings: Vec::new(),
        experiments: fits(obj, &pred, &u, &r, &jac, opts.depth_profile),
        effort: work,
        model: obj.fit_model.name(),
        model_selection: None,
        tabor: None,
        cost,
        residual_variance: a.s2,
        dof: obj.rows() as i64 - obj.cols() as i64,
        solution: u.clone(),
    };
    reject_non_finite(&mut report);
    report.tabor = fitted_tabor(obj, &report);
    judge_report(obj, &a, &r, &found.stand_ins, opts.strict, &mut report);
    Ok(report)
}

/// Each force curve's nuisances at `u`, with standard errors (the contact offset's by the
/// delta method on c = e + a_F0 where a_F0 is free), by experiment name; `estimates`: the
/// search's contact-point estimates ([`Search::estimates`]), where it made them.
fn nuisances(
    obj: &Objective,
    a: &Analysis,
    u: &[f64],
    estimates: &[Option<f64>],
) -> Vec<(String, Nuisance)> {
    let i_a = obj.set.position(Quantity::AF0);
    let mut nuisance = Vec::new();
    for (k, e) in obj.experiments.iter().enumerate() {
        let (col, n) = obj.nuisance_columns(k);
        if n == 0 {
            continue;
        }
        let v = obj.nuisance_values(k, u);
        let s = obj.nuisance_scales(k);
        let std_errors = (0..n)
            .map(|j| match (j, i_a) {
                // c = e + a_F0: var c = var e + var a + 2 cov(e, a).
                (0, Some(ia)) => {
                    let g = obj.set.free[ia].slope(u[ia]);
                    let v = s[0] * s[0] * a.cov[(col, col)]
                        + g * g * a.cov[(ia, ia)]
                        + 2.0 * s[0] * g * a.cov[(col, ia)];
                    (v.is_finite() && v >= 0.0).then(|| v.sqrt())
                }
                _ => std_error(a, col + j, s[j]),
            })
            .collect();
        let noise = obj.curve_sigma[k].unwrap_or(f64::NAN);
        let estimate = obj.curve_noise[k].as_ref();
        let start = estimates.get(k).copied().flatten();
        if let Some(n) =
            dispatch!(&e.kind, m => m.nuisance_report(&v, std_errors, noise, estimate, start))
        {
            nuisance.push((e.name.clone(), n));
        }
    }
    nuisance
}

/// How well each experiment is matched at `u` (predictions `pred`, residuals `r`, Jacobian
/// `jac`), with each lateral experiment's fitted state and each force curve's depth stability
/// (and its depth profile in `windows` windows where asked for).
fn fits(
    obj: &Objective,
    pred: &[Vec<f64>],
    u: &[f64],
    r: &[f64],
    jac: &Rows,
    windows: Option<usize>,
) -> Vec<ExperimentFit> {
    let p_fit = obj.params(u);
    let mut experiments = experiment_fits(obj, pred);
    for (k, (e, fit)) in obj.experiments.iter().zip(&mut experiments).enumerate() {
        fit.depth_stability = depth_stability(obj, k, u, r, jac);
        fit.depth_profile = windows.and_then(|n| depth_profile(obj, k, u, r, jac, n));
        if let Some(t) = e.lateral() {
            let ctx = Context {
                scene: &obj.scene,
                options: &obj.options,
                name: &e.name,
            };
            let noise = obj.curve_sigma[k].unwrap_or(f64::NAN);
            fit.lateral = t.fit_state(&ctx, &p_fit, &obj.nuisance_values(k, u), noise);
        }
    }
    experiments
}

/// A non-finite estimate is never a converged fit.
fn reject_non_finite(report: &mut FitReport) {
    if let Some((name, e)) = report
        .parameters
        .iter()
        .chain(&report.derived)
        .find(|(_, e)| !e.value.is_finite())
    {
        report.converged = false;
        report.reason = format!("non-finite estimate {name} = {}", e.value);
    }
}

/// The Tabor parameter where adhesion is fitted (and the model has attraction), determined
/// when the errors of its inputs are below half their values.
fn fitted_tabor(obj: &Objective, report: &FitReport) -> Option<Tabor> {
    let adhesion_free = (obj.set.free.iter()).any(|f| {
        matches!(
            f.quantity,
            Quantity::AF0 | Quantity::FL | Quantity::KH | Quantity::W
        )
    });
    if !adhesion_free || obj.fit_model.elastic() {
        return None;
    }
    let p_fit = obj.params(&report.solution);
    tabor(p_fit.r_eff, p_fit.e_star, p_fit.f_l, p_fit.a_f0).map(|mut t| {
        let inputs = [Quantity::EStar, Quantity::E, Quantity::FL, Quantity::AF0];
        t.determined = (report.parameters.iter().zip(&obj.set.free))
            .filter(|(_, f)| inputs.contains(&f.quantity))
            .all(|((_, e), _)| e.std_error.is_some_and(|s| s < 0.5 * e.value.abs()));
        t
    })
}

/// The judgement of `report` (residuals `r`, analysis `a`): the checks and the verdict with
/// its reasons, then the quality ratings with the verdict known (a failed fit rates 0), and
/// the warnings.
fn judge_report(
    obj: &Objective,
    a: &Analysis,
    r: &[f64],
    stand_ins: &[Quantity],
    strict: bool,
    report: &mut FitReport,
) {
    let evidence = Evidence {
        free: &report.free,
        parameters: &report.parameters,
        derived: &report.derived,
        solution: &report.solution,
        correlation: &report.correlation,
        experiments: &report.experiments,
        nuisance: &report.nuisance,
        residual_variance: report.residual_variance,
        tabor: report.tabor.as_ref(),
        converged: report.converged,
        reason: &report.reason,
    };
    let found = findings(obj, a, &evidence, stand_ins);
    (report.status, report.reasons) = judge(&found, strict);
    let u = &report.solution;
    for (k, ex) in report.experiments.iter_mut().enumerate() {
        let rows = &r[obj.rows_of(k)];
        if let Some(t) = curve_quality(obj, k, u, rows) {
            ex.quality = Some(rating(&t, report.status));
            ex.quality_terms = Some(t);
        }
    }
    report.warnings = found.into_iter().map(|f| f.text).collect();
}
