//! Values with standard errors at the solution: each free parameter ([`Estimate`], its error
//! from the covariance of its coordinate through the coordinate map's slope), the correlation
//! matrix of the free parameters, and the dependent quantities (W or k_H, E* or E) with
//! errors by the delta method on the coordinates' covariance.

use nalgebra::DMatrix;
use num_dual::Dual64;
use serde::Serialize;

use crate::judge::covariance::Analysis;
use crate::objective::Objective;
use crate::quantity::{Bound, Quantity};

/// One fitted parameter [SI].
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Estimate {
    /// Fitted value.
    pub value: f64,
    /// Standard error; `None` where the data do not determine it or the value is at a bound
    /// (the other parameters' errors are then conditional on it).
    pub std_error: Option<f64>,
    /// Value at the start of the fit.
    pub initial: f64,
    /// SI unit.
    pub unit: &'static str,
    /// The bound (`"lower"` or `"upper"`) the value ended at; `null` inside its bounds or
    /// without bounds.
    pub at_bound: Option<Bound>,
}

/// The standard error [SI] of coordinate `i` times `scale` (the slope of its map to the
/// reported value), where its variance is finite and non-negative.
pub(crate) fn std_error(a: &Analysis, i: usize, scale: f64) -> Option<f64> {
    let v = a.cov[(i, i)];
    (v.is_finite() && v >= 0.0).then(|| scale * v.sqrt())
}

/// The estimates of the free parameters at `u` (started from `u0`), by name in coordinate
/// order.
pub(crate) fn parameter_estimates(
    obj: &Objective,
    a: &Analysis,
    u: &[f64],
    u0: &[f64],
) -> Vec<(String, Estimate)> {
    let (p_fit, p_init) = (obj.params(u), obj.params(u0));
    obj.set
        .free
        .iter()
        .enumerate()
        .map(|(i, f)| {
            let q = f.quantity;
            (
                q.name().to_string(),
                Estimate {
                    value: obj.set.value_of(&p_fit, q),
                    std_error: std_error(a, i, f.slope(u[i])),
                    initial: obj.set.value_of(&p_init, q),
                    unit: q.unit(),
                    at_bound: f.at_bound(u[i]),
                },
            )
        })
        .collect()
}

/// The correlation matrix of the first `np` coordinates (the free parameters); an undefined
/// entry is 1 on the diagonal, 0 elsewhere.
pub(crate) fn correlation(a: &Analysis, np: usize) -> Vec<Vec<f64>> {
    (0..np)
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
        .collect()
}

/// k_H when W is free (or k_H fixed but a_F0/F_L free), W when k_H is free (for a hysteretic
/// law only), E* when E is
/// free and E when E* is (where E is defined: no E* fixed directly), with errors by the
/// delta method on the coordinates' covariance (conditional on the `fixed` coordinates, those
/// at a bound).
pub(crate) fn derived(
    obj: &Objective,
    u: &[f64],
    u0: &[f64],
    cov: &DMatrix<f64>,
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
