//! The modulus against the indentation depth (`--depth-profile N`, issue 28): the deepest
//! fitted indentation of a force curve split into N windows of equal depth, and in each the
//! modulus refitted to the points inside it, the contact point, the baseline and every other
//! parameter held at the whole fit's values (`judge::stability`'s refit: exact in one step
//! where the model force is affine in the modulus). A window's standard error is
//! s/√(Σ ∂rᵢ/∂E²) with s² = Σ rᵢ²/(n − 1) its own residual variance, inflated as the whole
//! fit's for correlated noise; it is conditional on the held contact point, so it measures
//! how well the window's points fix E, not where the contact is.
//!
//! Whether E holds one value across the windows is a χ² test of homogeneity: χ² = Σ ((Eₖ −
//! Ē)/σₖ)², Ē the inverse-variance weighted mean, against the χ² distribution with K − 1
//! degrees of freedom (K windows with a value); beyond its 0.999 quantile (Wilson–Hilferty's
//! approximation, within 1 % of the exact quantile from 2 degrees of freedom) the check
//! `depth_dependent` warns.

use num_dual::Dual64;
use serde::Serialize;

use crate::judge::stability::refit_modulus;
use crate::judge::verdict::MIN_IN_CONTACT;
use crate::objective::{Objective, Rows};
use crate::quantity::Quantity;

/// One depth window of a curve's profile.
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct DepthWindow {
    /// Shallow end of the window [m of indentation past the fitted contact point].
    pub from_m: f64,
    /// Deep end [m].
    pub to_m: f64,
    /// Young's modulus E [Pa] of the window's points (E* converted by the material rule where
    /// the fit frees E*); `null` where fewer than `MIN_IN_CONTACT` points fall inside.
    #[serde(rename = "E")]
    pub e: Option<f64>,
    /// Its standard error [Pa] (the module documentation).
    #[serde(rename = "E_std_error")]
    pub e_std_error: Option<f64>,
    /// The fitted points inside the window.
    pub points: usize,
}

/// The z-score of the 0.999 quantile of the standard normal distribution.
const Z_999: f64 = 3.090_232_306_167_813;

/// The 0.999 quantile of the χ² distribution with `k` ≥ 1 degrees of freedom
/// (Wilson–Hilferty: k (1 − 2/(9k) + z √(2/(9k)))³).
pub(crate) fn chi2_999(k: f64) -> f64 {
    let a = 2.0 / (9.0 * k);
    k * (1.0 - a + Z_999 * a.sqrt()).powi(3)
}

/// The χ² of homogeneity of the windows with a value and its degrees of freedom, where at
/// least two have one.
pub(crate) fn homogeneity(windows: &[DepthWindow]) -> Option<(f64, usize)> {
    let v: Vec<(f64, f64)> = (windows.iter())
        .filter_map(|w| Some((w.e?, w.e_std_error.filter(|s| *s > 0.0)?)))
        .collect();
    if v.len() < 2 {
        return None;
    }
    let (sw, swe) = (v.iter()).fold((0.0, 0.0), |(a, b), (e, s)| {
        (a + 1.0 / (s * s), b + e / (s * s))
    });
    let mean = swe / sw;
    let chi2 = v.iter().map(|(e, s)| ((e - mean) / s).powi(2)).sum();
    Some((chi2, v.len() - 1))
}

/// The depth profile of experiment `k` of `obj` in `n` windows at the solution `u` (residuals
/// `r`, Jacobian `jac`); `None` where `k` is not a force curve, the fit frees no modulus or
/// nothing is indented.
pub(crate) fn depth_profile(
    obj: &Objective,
    k: usize,
    u: &[f64],
    r: &[f64],
    jac: &Rows,
    n: usize,
) -> Option<Vec<DepthWindow>> {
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
    if n == 0 || deepest <= 0.0 || deepest.is_nan() {
        return None;
    }
    let inflation = obj.curve_noise[k]
        .as_ref()
        .map_or(1.0, |e| e.variance_inflation().sqrt());
    let windows = (0..n).map(|w| {
        let (from, to) = (
            deepest * w as f64 / n as f64,
            deepest * (w + 1) as f64 / n as f64,
        );
        let keep: Vec<usize> = (0..depth.len())
            .filter(|&i| depth[i] > from && depth[i] <= to)
            .collect();
        let fitted = (keep.len() >= MIN_IN_CONTACT)
            .then(|| refit_modulus(obj, k, u, r, jac, col, &keep))
            .flatten()
            .and_then(|f| {
                let s2 = f.sum_of_squares / (keep.len() - 1) as f64;
                let se = inflation * (s2 / f.slope_squares).sqrt();
                young(obj, u, q, f.modulus, se)
            });
        DepthWindow {
            from_m: from,
            to_m: to,
            e: fitted.map(|f| f.0),
            e_std_error: fitted.map(|f| f.1),
            points: keep.len(),
        }
    });
    Some(windows.collect())
}

/// Young's modulus E [Pa] and its standard error of a modulus `m` ± `se` of the free quantity
/// `q` (E itself, or E* through the material rule and its derivative); `None` where either is
/// not finite.
fn young(obj: &Objective, u: &[f64], q: Quantity, m: f64, se: f64) -> Option<(f64, f64)> {
    let (e, de) = match q {
        Quantity::E => (m, 1.0),
        _ => {
            let mut p = obj.params(u).map(Dual64::from);
            p.e_star = Dual64::new(m, 1.0);
            let e = obj.set.value_of(&p, Quantity::E);
            (e.re, e.eps)
        }
    };
    let se = se * de.abs();
    (e.is_finite() && se.is_finite()).then_some((e, se))
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Wilson–Hilferty against the exact 0.999 quantiles of χ² (tables: 13.816 at 2, 16.266
    /// at 3, 29.588 at 10 degrees of freedom).
    #[test]
    fn the_quantile_is_the_tables() {
        for (k, want) in [(2.0, 13.816), (3.0, 16.266), (10.0, 29.588)] {
            let got = chi2_999(k);
            assert!((got / want - 1.0).abs() < 1e-2, "{k}: {got} against {want}");
        }
    }

    #[test]
    fn equal_windows_have_no_chi2_and_distant_ones_a_large_one() {
        let w = |e: f64, s: f64| DepthWindow {
            from_m: 0.0,
            to_m: 1.0,
            e: Some(e),
            e_std_error: Some(s),
            points: 20,
        };
        let (chi2, dof) = homogeneity(&[w(1.0, 0.1), w(1.0, 0.2), w(1.0, 0.1)]).unwrap();
        assert_eq!((chi2, dof), (0.0, 2));
        // Two windows 1 and 2 with σ = 0.1: mean 1.5, χ² = 2 · 5² = 50.
        let (chi2, dof) = homogeneity(&[w(1.0, 0.1), w(2.0, 0.1)]).unwrap();
        assert!((chi2 - 50.0).abs() < 1e-9 && dof == 1, "{chi2}");
        assert!(homogeneity(&[w(1.0, 0.1)]).is_none());
    }
}
