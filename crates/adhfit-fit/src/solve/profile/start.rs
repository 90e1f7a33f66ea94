//! A Hertz fit of one curve as a search in one coordinate (variable projection, Golub and
//! Pereyra 1973): the model F = E* g(h − c) + f₀ + s h with g(δ) = (4/3) √R max(δ, 0)^{3/2}
//! (docs/model.md §2, eq. 4) is linear in E*, the baseline f₀ and the slope s, so at each
//! contact offset c they follow from a weighted linear least-squares problem in closed form and
//! the search runs over c alone. The profiled cost S(c) is continuously differentiable (g′ is
//! continuous at δ = 0), and by the envelope theorem S′(c) = −2 E* Σ wᵢ² rᵢ g′(hᵢ − c): the
//! minimum is a root of S′, found by a bracketing search from the data-derived start.
//!
//! The point found is checked against the full problem: its cost against the objective's, and
//! the Gauss–Newton step of the full problem there (one exact Jacobian): where that step would
//! lower the cost by no more than the least-squares pass's own stopping test allows (ftol of
//! the cost), it is the minimum that pass would stop at, and the search ends there, handing on
//! the Jacobian to the report; otherwise the least-squares pass continues from it. The report, its covariance and its checks are those of
//! the full problem either way. It applies where the model is Hertz (no attraction, no hysteresis), one curve is
//! fitted, E or E* is the only free parameter and unbounded, and the nuisances are the contact
//! offset, the baseline and optionally its slope; the profile's cost is checked against the
//! objective's before it is used.

use crate::experiment::CurveTarget;
use crate::objective::{Objective, Rows};
use crate::options::FitOptions;
use crate::quantity::Quantity;
use crate::solve::profile::jacobian::hertz_jacobian;
use crate::solve::profile::linear::cholesky_solve;
use crate::solve::profile::points::{Linear, Points, SCAN};

/// The profiled minimum of a Hertz fit.
pub(crate) struct Profiled {
    /// The point, in the objective's coordinates.
    pub u: Vec<f64>,
    /// Its cost ½ Σ r² (the objective's residuals).
    pub cost: f64,
    /// Cost evaluations: the profile's (each a pass over the points in contact).
    pub evaluations: u64,
    /// Steps of the search for the root of S′ after the scan.
    pub steps: u64,
    /// The residuals and exact Jacobian at `u` where the full problem is stationary there (the
    /// check of the module documentation), else `None`.
    pub stationary: Option<(Vec<f64>, Rows)>,
}

/// The largest cost reduction, relative to the cost, that the full problem's Gauss–Newton step
/// may promise at a stationary point: the least-squares pass's ftol (`LevenbergMarquardt`
/// stops when its predicted and actual reductions are both below it).
const STATIONARY_REDUCTION: f64 = 1e-12;

/// The profiled minimum (`None` where the profile does not apply or its cost does not agree
/// with the objective's).
pub(crate) fn hertz_start(obj: &Objective, opts: &FitOptions, u0: &[f64]) -> Option<Profiled> {
    let curve = applicable(obj, opts, u0)?;
    let points = Points::new(obj, curve, u0)?;
    let c0 = obj.nuisance_values(0, u0)[0];
    let mut evals = 0u64;
    let (c, fit) = points.minimum(c0, &mut evals)?;
    // A minimum with a handful of points in contact is a fit of noise in the baseline, not a
    // contact: the general search decides what the data support there.
    let loose = points.relative_error(c, &fit)?;
    if points.h.iter().filter(|&&h| h > c).count() < MIN_CONTACT_POINTS
        || loose.is_nan()
        || loose > MAX_RELATIVE_ERROR
    {
        return None;
    }
    let steps = evals.saturating_sub(SCAN as u64 + 1);
    let u = coordinates(obj, u0, c, &fit)?;
    // The objective's own residuals, whose cost checks the profile's; the Jacobian in closed
    // form (`profile::jacobian`).
    let r = obj.residuals(&u).ok()?;
    let cost: f64 = 0.5 * r.iter().map(|x| x * x).sum::<f64>();
    if (cost - 0.5 * fit.cost).abs() > 1e-8 * cost.max(f64::MIN_POSITIVE) {
        return None;
    }
    let stationary = stationary(r, hertz_jacobian(obj, curve, &u)?, cost);
    Some(Profiled {
        u,
        cost,
        evaluations: evals,
        steps,
        stationary,
    })
}

/// The residuals `r` and Jacobian `jac` at a point of cost `cost` where the full problem is
/// stationary there: its Gauss–Newton step δ = −(JᵀJ)⁻¹ Jᵀr would lower the cost by ½ δᵀJᵀJδ =
/// −½ δᵀJᵀr ≤ [`STATIONARY_REDUCTION`] · cost (in the unit-column scaling of J, where the
/// normal matrix is best conditioned).
fn stationary(r: Vec<f64>, jac: Rows, cost: f64) -> Option<(Vec<f64>, Rows)> {
    let k = jac.cols();
    if k > 4 {
        return None;
    }
    let (mut a, mut g) = ([[0.0; 4]; 4], [0.0; 4]);
    for (row, ri) in jac.iter().zip(&r) {
        for i in 0..k {
            g[i] += row[i] * ri;
            for j in i..k {
                a[i][j] += row[i] * row[j];
            }
        }
    }
    let norm: Vec<f64> = (0..k).map(|i| a[i][i].sqrt()).collect();
    if norm.iter().any(|n| !(n.is_finite() && *n > 0.0)) {
        return None;
    }
    for i in 0..k {
        g[i] /= norm[i];
        for j in i..k {
            a[i][j] /= norm[i] * norm[j];
        }
    }
    let step = cholesky_solve(&a, &g, k)?;
    let reduction = 0.5 * (0..k).map(|i| step[i] * g[i]).sum::<f64>();
    (reduction.is_finite() && reduction <= STATIONARY_REDUCTION * cost).then_some((r, jac))
}

/// The curve when the profile applies to `obj`.
fn applicable<'a>(obj: &'a Objective, opts: &FitOptions, u0: &[f64]) -> Option<&'a CurveTarget> {
    if obj.experiments.len() != 1 || opts.starts > 1 || obj.set.free.len() != 1 {
        return None;
    }
    let f = &obj.set.free[0];
    if f.bounds.is_some() || !matches!(f.quantity, Quantity::E | Quantity::EStar) {
        return None;
    }
    let t = obj.experiments[0].curve()?;
    let p = obj.params(u0);
    // The profile's sums weigh every point alike: contact-point weights take the search.
    let fitted_baseline = t.baseline.is_fitted() && t.weight_cp.is_none();
    (fitted_baseline && !t.retract_offset && !t.jkr && p.f_l == 0.0 && p.w == 0.0 && p.r_eff > 0.0)
        .then_some(t)
}

/// A modulus with a larger relative standard error (the contact point held) than this leaves
/// the fit to the general search: the verdict's `large_error` threshold, where the data do not
/// determine the modulus and the profile's minimum may be a fit of the baseline's noise.
const MAX_RELATIVE_ERROR: f64 = 0.5;

/// Fewer fitted points in contact than this leave the fit to the general search (the
/// verdict's `few_in_contact` threshold, `judge::verdict::MIN_IN_CONTACT`, which this stage
/// may not import).
const MIN_CONTACT_POINTS: usize = 10;

/// The objective's coordinates of the profiled solution: the free modulus (E* itself, or E
/// from it by the parameter set's material rule, [`ParameterSet::value_of`]), then the
/// nuisances.
///
/// [`ParameterSet::value_of`]: crate::quantity::ParameterSet::value_of
fn coordinates(obj: &Objective, u0: &[f64], c: f64, fit: &Linear) -> Option<Vec<f64>> {
    let free = &obj.set.free[0];
    let mut p = obj.params(u0);
    p.e_star = fit.e_star;
    let value = obj.set.value_of(&p, free.quantity);
    if !value.is_finite() || value <= 0.0 {
        return None;
    }
    let mut u = vec![free.coordinate(value)];
    let (_, n) = obj.nuisance_columns(0);
    let values = [c, fit.f0, fit.s];
    u.extend(obj.nuisance_coordinates(0, &values[..n], p.a_f0));
    Some(u)
}
