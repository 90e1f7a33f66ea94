//! Whether a force curve holds one modulus: the modulus fitted to the shallower half of its
//! indentation, against the whole range's.
//!
//! The contact point and the baseline stay at the whole fit's values, and so does every other
//! parameter. Only the modulus is fitted again, on the points down to half the deepest
//! indentation. With the contact point free as well, the shallow half often fixes neither: a
//! modulus could then move for the contact point's sake rather than the depth's. The fit is
//! Gauss–Newton in the modulus's coordinate (its logarithm), on this curve's shallower rows
//! (the curve alone is evaluated, not the other experiments of a joint fit): the residuals are
//! computed in f64 and the slope by central differences, for at most
//! [`STEPS`] steps. The check `unstable` (`judge::checks`) reads the relative change, and the
//! report carries it as `experiments[].depth_stability`.

use serde::Serialize;

use crate::judge::verdict::MIN_IN_CONTACT;
use crate::objective::Objective;
use crate::quantity::Quantity;

/// Gauss–Newton steps on the shallower rows.
const STEPS: usize = 4;

/// The step [1] in the modulus's coordinate (its logarithm) of the central differences.
const SLOPE_STEP: f64 = 1e-6;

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

/// The depth stability of experiment `k` of `obj` at the solution `u`; `None` where `k` is
/// not a force curve, the fit frees no modulus, the shallower half holds fewer than
/// `MIN_IN_CONTACT` points in contact, or the residuals cannot be evaluated.
pub(crate) fn depth_stability(obj: &Objective, k: usize, u: &[f64]) -> Option<DepthStability> {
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
    let to = 0.5 * deepest;
    let shallow_contact = depth.iter().filter(|&&d| d > 0.0 && d <= to).count();
    if deepest <= 0.0 || deepest.is_nan() || shallow_contact < MIN_IN_CONTACT {
        return None;
    }
    // This curve's rows down to `to`.
    let keep: Vec<usize> = (0..depth.len()).filter(|&i| depth[i] <= to).collect();
    let residuals = |x: f64| -> Option<Vec<f64>> {
        let mut v = u.to_vec();
        v[col] = x;
        let r = obj.experiment_residuals(k, &v).ok()?;
        Some(keep.iter().map(|&i| r[i]).collect())
    };
    let mut x = u[col];
    for _ in 0..STEPS {
        let (r, up, down) = (
            residuals(x)?,
            residuals(x + SLOPE_STEP)?,
            residuals(x - SLOPE_STEP)?,
        );
        let (mut jr, mut jj) = (0.0, 0.0);
        for ((r, a), b) in r.iter().zip(&up).zip(&down) {
            let j = (a - b) / (2.0 * SLOPE_STEP);
            (jr, jj) = (jr + j * r, jj + j * j);
        }
        let step = -jr / jj;
        if !step.is_finite() {
            return None;
        }
        x += step;
        if step.abs() < 1e-10 {
            break;
        }
    }
    let modulus = |x: f64| {
        let mut v = u.to_vec();
        v[col] = x;
        obj.set.value_of(&obj.params(&v), q)
    };
    let (whole, shallow) = (modulus(u[col]), modulus(x));
    (shallow.is_finite() && whole.is_finite() && whole != 0.0).then(|| DepthStability {
        quantity: q.name(),
        to_m: to,
        modulus: shallow,
        relative_change: shallow / whole - 1.0,
    })
}
