//! Whether a force curve holds one modulus: the modulus fitted to the shallower half of its
//! indentation, against the whole range's.
//!
//! The contact point and the baseline stay at the whole fit's values, and so does every other
//! parameter. Only the modulus is fitted again, on the points down to half the deepest
//! indentation. With the contact point free as well, the shallow half often fixes neither: a
//! modulus could then move for the contact point's sake rather than the depth's. The fit is
//! Gauss–Newton in the modulus itself, on this curve's shallower rows (the curve alone is
//! evaluated, not the other experiments of a joint fit): the first step takes the residuals
//! and the exact Jacobian column of the whole fit at its solution, each later one the
//! residuals in f64 at the new modulus and, row by row, the secant slope through the previous
//! one, for at most [`STEPS`] evaluations. Where the residuals are affine in the modulus (a
//! force curve's model force is affine in E*, docs/model.md §4, and E* may be proportional to
//! the modulus: [`proportional`]) the first step is exact and no evaluation is made. The
//! check `unstable` (`judge::checks`) reads the relative change, and the report carries it as
//! `experiments[].depth_stability`.

use serde::Serialize;

use crate::judge::verdict::MIN_IN_CONTACT;
use crate::objective::{Objective, Rows};
use crate::quantity::Quantity;

/// Residual evaluations of the shallower rows (a Gauss–Newton step after each).
const STEPS: usize = 6;

/// The relative step of the modulus below which the search stops.
const STEP_TOLERANCE: f64 = 1e-10;

/// The modulus of a curve's shallower half against its whole range's.
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct DepthStability {
    /// The modulus's name: `E` or `E_star`, whichever the fit frees.
    pub quantity: &'static str,
    /// The indentation [m] up to which points were kept: half the deepest fitted one.
    pub to_m: f64,
    /// The modulus [Pa] of the points down to `to_m`.
    pub modulus: f64,
    /// Its relative change from the whole range's modulus, (modulus − E)/E [1].
    pub relative_change: f64,
}

/// The depth stability of experiment `k` of `obj` at the solution `u`, where the whole fit's
/// residuals are `r` and its Jacobian `jac`; `None` where `k` is not a force curve, the fit
/// frees no modulus, the shallower half holds fewer than `MIN_IN_CONTACT` points in contact,
/// or the residuals cannot be evaluated.
pub(crate) fn depth_stability(
    obj: &Objective,
    k: usize,
    u: &[f64],
    r: &[f64],
    jac: &Rows,
) -> Option<DepthStability> {
    let Depths {
        q,
        col,
        depth,
        deepest,
    } = depths(obj, k, u)?;
    let to = 0.5 * deepest;
    let shallow_contact = depth.iter().filter(|&&d| d > 0.0 && d <= to).count();
    if shallow_contact < MIN_IN_CONTACT {
        return None;
    }
    // This curve's rows down to `to`.
    let keep: Vec<usize> = (0..depth.len()).filter(|&i| depth[i] <= to).collect();
    let whole = obj.set.free[col].value(u[col]);
    // The free quantity is q itself: its value is the modulus.
    let shallow = refit_modulus(obj, k, u, r, jac, col, &keep)?.modulus;
    (shallow.is_finite() && whole.is_finite() && whole != 0.0).then(|| DepthStability {
        quantity: q.name(),
        to_m: to,
        modulus: shallow,
        relative_change: shallow / whole - 1.0,
    })
}

/// A force curve's free modulus and the indentations of its fitted rows.
pub(crate) struct Depths {
    /// The free modulus: E or E*.
    pub q: Quantity,
    /// Its coordinate.
    pub col: usize,
    /// The indentation h − c [m] of each fitted row past the fitted contact point.
    pub depth: Vec<f64>,
    /// The deepest of them [m], > 0.
    pub deepest: f64,
}

/// The free modulus and the fitted rows' indentations of experiment `k` of `obj` at `u`;
/// `None` where `k` is not a force curve, the fit frees no modulus or nothing is indented.
pub(crate) fn depths(obj: &Objective, k: usize, u: &[f64]) -> Option<Depths> {
    let t = obj.experiments[k].curve()?;
    let q = [Quantity::E, Quantity::EStar]
        .into_iter()
        .find(|&q| obj.set.is_free(q))?;
    let col = obj.set.position(q)?;
    let c = obj.nuisance_values(k, u)[0];
    let depth: Vec<f64> = (obj.selected(k).iter())
        .map(|&i| t.curve.h[i] - c)
        .collect();
    let deepest = depth.iter().copied().fold(0.0, f64::max);
    (deepest > 0.0).then_some(Depths {
        q,
        col,
        depth,
        deepest,
    })
}

/// The modulus refitted to some of a curve's rows, everything else held.
pub(crate) struct Refit {
    /// The modulus [Pa] (the free quantity's value: E or E*).
    pub modulus: f64,
    /// The kept rows' sum of squared residuals there, on the last step's linearisation [1].
    pub sum_of_squares: f64,
    /// The sum of the squared slopes ∂rᵢ/∂modulus of the kept rows [1/Pa²].
    pub slope_squares: f64,
}

/// The modulus (coordinate `col`) that minimises the residuals of rows `keep` of experiment
/// `k` of `obj`, from the solution `u` whose residuals are `r` and Jacobian `jac`, by
/// Gauss–Newton in the modulus (the module documentation); `None` where a step is not finite
/// or the residuals cannot be evaluated.
pub(crate) fn refit_modulus(
    obj: &Objective,
    k: usize,
    u: &[f64],
    r: &[f64],
    jac: &Rows,
    col: usize,
    keep: &[usize],
) -> Option<Refit> {
    let free = &obj.set.free[col];
    // Residuals of the kept rows at the modulus m (the coordinate's value, E or E*).
    let residuals = |m: f64| -> Option<Vec<f64>> {
        let mut v = u.to_vec();
        v[col] = free.coordinate(m);
        let r = obj.experiment_residuals(k, &v).ok()?;
        Some(keep.iter().map(|&i| r[i]).collect())
    };
    let rows = obj.rows_of(k);
    let dm_du = free.slope(u[col]);
    let mut r0: Vec<f64> = keep.iter().map(|&i| r[rows.start + i]).collect();
    let mut slope: Vec<f64> = (keep.iter())
        .map(|&i| jac.row(rows.start + i)[col] / dm_du)
        .collect();
    let whole = free.value(u[col]);
    let affine = proportional(obj, u, col, whole);
    let (mut m0, mut m) = (whole, whole);
    for evaluation in 0..=STEPS {
        if evaluation > 0 {
            // The residuals at m, and the secant slope through the previous modulus.
            let r1 = residuals(m)?;
            for ((s, a), b) in slope.iter_mut().zip(&r1).zip(&r0) {
                *s = (a - b) / (m - m0);
            }
            (m0, r0) = (m, r1);
        }
        let (jr, jj) =
            (slope.iter().zip(&r0)).fold((0.0, 0.0), |(jr, jj), (j, r)| (jr + j * r, jj + j * j));
        // A step to a modulus ≤ 0 goes a tenth of the way there instead.
        let full = -jr / jj;
        let step = full.max(-0.9 * m0);
        if !step.is_finite() {
            return None;
        }
        m = m0 + step;
        // Residuals affine in the modulus: the first step, on the exact Jacobian column, is
        // the minimum (unless it was cut short of a modulus ≤ 0).
        let exact = affine && evaluation == 0 && full >= -0.9 * m0;
        if exact || step.abs() < STEP_TOLERANCE * m0 || evaluation == STEPS {
            break;
        }
    }
    let (ss, jj) = (slope.iter().zip(&r0)).fold((0.0, 0.0), |(ss, jj), (j, r)| {
        let at = r + j * (m - m0);
        (ss + at * at, jj + j * j)
    });
    Some(Refit {
        modulus: m,
        sum_of_squares: ss,
        slope_squares: jj,
    })
}

/// Whether a curve's residuals are affine in the modulus coordinate `col` (whose value is
/// `whole` at `u`): a force curve's model force is affine in E* (docs/model.md §4: Hertz's
/// term is proportional to it, no other term of the normal laws reads it), so they are where
/// E* is proportional to the modulus, as for E* itself or E with a rigid tip (E* = E/(1 −
/// ν²)), not for E against a deformable tip. Tested on the parameter map: doubling the modulus
/// doubles E* exactly (a power of two scales a quotient without rounding), and where each
/// curve's law is affine in E* (`CurveTarget::affine_in_e_star`: JKR's is not).
fn proportional(obj: &Objective, u: &[f64], col: usize, whole: f64) -> bool {
    if (obj.experiments.iter()).any(|e| e.curve().is_some_and(|t| !t.affine_in_e_star())) {
        return false;
    }
    let set = &obj.set;
    let mut x: Vec<f64> = (set.free.iter().zip(u)).map(|(f, &v)| f.value(v)).collect();
    let mut at = |m: f64| {
        x[col] = m;
        set.params(&x).e_star
    };
    let (one, two) = (at(whole), at(2.0 * whole));
    one.is_finite() && (2.0 * one).to_bits() == two.to_bits()
}
