//! A fit's report from the best candidate of the search: covariance at the solution, values
//! with standard errors (the delta method for derived quantities and contact offsets),
//! nuisances, correlations, per-experiment residuals and warnings.

use num_dual::Dual64;

use crate::experiment::{dispatch, Context};
use crate::judge::analyse_conditional;
use crate::judge::findings;
use crate::judge::tabor;
use crate::judge::{curve_quality, rating};
use crate::judge::{judge, Verdict};
use crate::objective::Objective;
use crate::quantity::Quantity;
use crate::report::fit_report::{Estimate, ExperimentFit, FitReport};
use crate::solve::{Candidate, Search};
use adhfit_core::error::Result;

/// The report of `found`, the search's result for `obj` (wall time left at 0).
pub(crate) fn assemble(obj: &Objective, found: Search) -> Result<FitReport> {
    let Candidate {
        u,
        reason,
        converged,
        ..
    } = found.best;
    let u0 = found.u0;
    let stand_ins = found.stand_ins;
    let np = obj.set.len();
    let (r, jac) = obj.jacobian(&u)?;
    let mut work = found.work;
    work.gradient_evaluations += 1;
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
    let se = |i: usize, scale: f64| {
        let v = a.cov[(i, i)];
        (v.is_finite() && v >= 0.0).then(|| scale * v.sqrt())
    };
    let p_fit = obj.params(&u);
    let p_init = obj.params(&u0);
    let parameters: Vec<(String, Estimate)> = obj
        .set
        .free
        .iter()
        .enumerate()
        .map(|(i, f)| {
            let q = f.quantity;
            (
                q.name().to_string(),
                Estimate {
                    value: obj.set.value_of(&p_fit, q),
                    std_error: se(i, f.slope(u[i])),
                    initial: obj.set.value_of(&p_init, q),
                    unit: q.unit(),
                    at_bound: f.at_bound(u[i]),
                },
            )
        })
        .collect();
    let derived = derived(obj, &u, &u0, &a.cov, &fixed);
    let i_a = obj.set.position(Quantity::AF0);
    let mut nuisance = Vec::new();
    for (k, e) in obj.experiments.iter().enumerate() {
        let (col, n) = obj.nuisance_columns(k);
        if n == 0 {
            continue;
        }
        let v = obj.nuisance_values(k, &u);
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
                _ => se(col + j, s[j]),
            })
            .collect();
        let noise = obj.curve_sigma[k].unwrap_or(f64::NAN);
        let estimate = obj.curve_noise[k].as_ref();
        if let Some(n) = dispatch!(&e.kind, m => m.nuisance_report(&v, std_errors, noise, estimate))
        {
            nuisance.push((e.name.clone(), n));
        }
    }
    let correlation = (0..np)
        .map(|i| {
            (0..np)
                .map(|j| {
                    let c = a.cov[(i, j)] / (a.cov[(i, i)] * a.cov[(j, j)]).sqrt();
                    if c.is_finite() {
                        c
                    } else if i == j {
                        1.0
                    } else {
                        0.0
                    }
                })
                .collect()
        })
        .collect();
    let mut experiments = experiment_fits(obj, &pred);
    for (k, (e, fit)) in obj.experiments.iter().zip(&mut experiments).enumerate() {
        if let Some(t) = e.lateral() {
            let ctx = Context {
                scene: &obj.scene,
                options: &obj.options,
                name: &e.name,
            };
            let noise = obj.curve_sigma[k].unwrap_or(f64::NAN);
            fit.lateral = t.fit_state(&ctx, &p_fit, &obj.nuisance_values(k, &u), noise);
        }
    }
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
        parameters,
        derived,
        nuisance,
        correlation,
        condition_number: a.condition,
        warnings: Vec::new(),
        experiments,
        effort: work,
        model: obj.fit_model.name(),
        model_selection: None,
        tabor: None,
        cost,
        residual_variance: a.s2,
        dof: obj.rows() as i64 - obj.cols() as i64,
        solution: u.clone(),
    };
    // A non-finite estimate is never a converged fit.
    if let Some((name, e)) = report
        .parameters
        .iter()
        .chain(&report.derived)
        .find(|(_, e)| !e.value.is_finite())
    {
        report.converged = false;
        report.reason = format!("non-finite estimate {name} = {}", e.value);
    }
    // The Tabor parameter where adhesion is fitted.
    let adhesion_free = (obj.set.free.iter()).any(|f| {
        matches!(
            f.quantity,
            Quantity::AF0 | Quantity::FL | Quantity::KH | Quantity::W
        )
    });
    if adhesion_free && !obj.fit_model.elastic() {
        report.tabor = tabor(p_fit.r_eff, p_fit.e_star, p_fit.f_l, p_fit.a_f0).map(|mut t| {
            let inputs = [Quantity::EStar, Quantity::E, Quantity::FL, Quantity::AF0];
            t.determined = (report.parameters.iter().zip(&obj.set.free))
                .filter(|(_, f)| inputs.contains(&f.quantity))
                .all(|((_, e), _)| e.std_error.is_some_and(|s| s < 0.5 * e.value.abs()));
            t
        });
    }
    let found = findings(obj, &a, &report, &stand_ins);
    (report.status, report.reasons) = judge(&found);
    // Quality ratings, with the verdict known (a failed fit rates 0).
    for (k, ex) in report.experiments.iter_mut().enumerate() {
        let rows = &r[obj.rows_of(k)];
        if let Some(t) = curve_quality(obj, k, &u, rows) {
            ex.quality = Some(rating(&t, report.status));
            ex.quality_terms = Some(t);
        }
    }
    report.warnings = found.into_iter().map(|f| f.text).collect();
    Ok(report)
}

/// k_H when W is free (or k_H fixed but a_F0/F_L free), W when k_H is free (for a hysteretic
/// law only), E* when E is
/// free and E when E* is (where E is defined: no E* fixed directly), with errors by the
/// delta method on the coordinates' covariance (conditional on the `fixed` coordinates, those
/// at a bound).
fn derived(
    obj: &Objective,
    u: &[f64],
    u0: &[f64],
    cov: &nalgebra::DMatrix<f64>,
    fixed: &[bool],
) -> Vec<(String, Estimate)> {
    let set = &obj.set;
    // A law without hysteresis (AnD: `hertz`, `dmt`) has no W or k_H to derive.
    let hysteretic = obj.model().dissipative();
    let mut targets: Vec<Quantity> = if !hysteretic {
        vec![]
    } else if set.is_free(Quantity::KH) {
        vec![Quantity::W]
    } else if set.is_free(Quantity::W) || set.is_free(Quantity::AF0) || set.is_free(Quantity::FL) {
        vec![Quantity::KH, Quantity::W]
            .into_iter()
            .filter(|q| !set.is_free(*q))
            .collect()
    } else {
        vec![]
    };
    if set.is_free(Quantity::E) {
        targets.push(Quantity::EStar);
    } else if set.is_free(Quantity::EStar) && set.has_youngs_modulus() {
        targets.push(Quantity::E);
    }
    let np = set.len();
    targets
        .into_iter()
        .map(|q| {
            let f = |v: &[f64]| set.value_of(&obj.params(v), q);
            let value = f(u);
            // Exact gradient in the coordinates (dual numbers through the same maps).
            let grad: Vec<f64> = (0..np)
                .map(|i| {
                    let x: Vec<Dual64> = set
                        .free
                        .iter()
                        .enumerate()
                        .map(|(j, fr)| fr.value(Dual64::new(u[j], if i == j { 1.0 } else { 0.0 })))
                        .collect();
                    let p = set.params(&x);
                    match q {
                        Quantity::KH => (p.w / (p.a_f0 * p.f_l)).eps,
                        q => set.value_of(&p, q).eps,
                    }
                })
                .collect();
            let mut var = 0.0;
            let held = |i: usize| fixed.get(i).copied().unwrap_or(false);
            // A coordinate the quantity does not depend on adds nothing, even where its own
            // variance is undetermined (NaN): E* from E does not need F_L's.
            let used = |i: usize| !held(i) && grad[i] != 0.0;
            for i in (0..np).filter(|&i| used(i)) {
                for j in (0..np).filter(|&j| used(j)) {
                    var += grad[i] * cov[(i, j)] * grad[j];
                }
            }
            (
                q.name().to_string(),
                Estimate {
                    value,
                    std_error: (var.is_finite() && var >= 0.0).then(|| var.sqrt()),
                    initial: f(u0),
                    unit: q.unit(),
                    at_bound: None,
                },
            )
        })
        .collect()
}

/// Per-experiment RMS and R² of model − data.
pub(crate) fn experiment_fits(obj: &Objective, pred: &[Vec<f64>]) -> Vec<ExperimentFit> {
    obj.experiments
        .iter()
        .enumerate()
        .map(|(k, e)| {
            let (data, scale) = obj.data(k);
            let impact = dispatch!(&e.kind, m => m.residuals_in_sigma());
            let w = e.weight.sqrt();
            let res: Vec<f64> = pred[k]
                .iter()
                .zip(data)
                .zip(scale)
                .map(|((m, d), s)| {
                    if impact && w > 0.0 {
                        (m - d) * s / w
                    } else {
                        m - d
                    }
                })
                .collect();
            let n = res.len().max(1) as f64;
            let ss_res: f64 = res.iter().map(|x| x * x).sum();
            let r2 = (data.len() >= 2 && !impact).then(|| {
                let mean = data.iter().sum::<f64>() / data.len() as f64;
                let ss_tot: f64 = data.iter().map(|d| (d - mean) * (d - mean)).sum();
                1.0 - ss_res / ss_tot
            });
            ExperimentFit {
                name: e.name.clone(),
                kind: e.kind_name(),
                points: data.len(),
                rms: (ss_res / n).sqrt(),
                rms_unit: dispatch!(&e.kind, m => m.rms_unit()),
                r2: r2.filter(|x| x.is_finite()),
                quality: None,
                quality_terms: None,
                lateral: None,
            }
        })
        .collect()
}
