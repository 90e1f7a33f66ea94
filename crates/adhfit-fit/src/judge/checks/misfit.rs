//! How well the solution stands: ill-conditioning, misfit beyond the noise, no standard
//! errors; and, after the contact and lateral checks, the JKR regime and convergence.

use crate::judge::checks::Findings;
use crate::judge::covariance::Analysis;
use crate::judge::tabor::{Regime, JKR_LIMIT};
use crate::judge::verdict::Check;
use crate::judge::Evidence;
use crate::objective::Objective;

/// Ill-conditioning, each experiment's misfit against its noise, and too few residuals for
/// standard errors.
pub(super) fn misfit(obj: &Objective, a: &Analysis, report: &Evidence<'_>, w: &mut Findings) {
    if a.condition > 1e8 && a.condition.is_finite() {
        w.push(
            Check::IllConditioned,
            format!(
                "the problem is ill-conditioned (condition number {:.2e}): standard errors are \
             unreliable",
                a.condition
            ),
        );
    }
    for (k, e) in report.experiments.iter().enumerate() {
        if let Some(sigma) = obj.curve_sigma[k] {
            if e.rms > 3.0 * sigma {
                w.push(
                    Check::Misfit,
                    format!(
                    "{}: residual RMS {:.3e} N is {:.1}× the noise estimate {:.3e} N: the model \
                     does not describe this curve within its noise (systematic misfit)",
                    e.name,
                    e.rms,
                    e.rms / sigma,
                    sigma
                ),
                );
            }
        }
    }
    if report.residual_variance.is_none() {
        w.push(
            Check::NoStandardErrors,
            format!(
                "{} residuals for {} unknowns: no standard errors",
                obj.rows(),
                obj.cols()
            ),
        );
    }
}

/// The Tabor regime of a determined fit, and whether the optimiser converged.
pub(super) fn regime_and_convergence(report: &Evidence<'_>, w: &mut Findings) {
    if let Some(t) = report
        .tabor
        .filter(|t| t.regime == Regime::Jkr && t.determined)
    {
        w.push(
            Check::JkrRegime,
            format!(
                "Tabor parameter {:.3} > {JKR_LIMIT}: the fitted contact is in the JKR regime, \
                 where this DMT-type model (attraction outside a Hertz contact) does not hold; \
                 read E* and F_L as biased (W_a = {:.3e} J/m², z0 = a_F0 = {:.3e} m)",
                t.value, t.work_of_adhesion_j_m2, t.z0_m
            ),
        );
    }
    if !report.converged {
        w.push(
            Check::NotConverged,
            format!("the optimiser did not converge: {}", report.reason),
        );
    }
}
