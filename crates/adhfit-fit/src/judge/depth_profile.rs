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
//! degrees of freedom (K windows with a value); where its probability of being exceeded is
//! below [`DEPTH_LEVEL`] (0.001) the check `depth_dependent` warns.

use num_dual::Dual64;
use serde::Serialize;

use crate::judge::stability::{depths, refit_modulus, Depths};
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

/// The probability [-] that a χ² variable with `k` ≥ 1 degrees of freedom exceeds `x` ≥ 0:
/// Q(k/2, x/2), the regularised upper incomplete gamma function (its series below a + 1, the
/// Lentz continued fraction above; Press et al., Numerical Recipes, §6.2).
pub(crate) fn chi2_survival(x: f64, k: usize) -> f64 {
    let (a, x) = (0.5 * k as f64, 0.5 * x);
    if x <= 0.0 {
        return 1.0;
    }
    let front = (-x + a * x.ln() - ln_gamma_half(a)).exp();
    if x < a + 1.0 {
        let (mut term, mut sum, mut ap) = (1.0 / a, 1.0 / a, a);
        for _ in 0..1000 {
            ap += 1.0;
            term *= x / ap;
            sum += term;
            if term.abs() < sum.abs() * 1e-16 {
                break;
            }
        }
        return (1.0 - sum * front).max(0.0);
    }
    const TINY: f64 = 1e-300;
    let mut b = x + 1.0 - a;
    let (mut c, mut d) = (1.0 / TINY, 1.0 / b);
    let mut h = d;
    for i in 1..1000 {
        let an = -(i as f64) * (i as f64 - a);
        b += 2.0;
        d = an * d + b;
        d = if d.abs() < TINY { TINY } else { d };
        c = b + an / c;
        c = if c.abs() < TINY { TINY } else { c };
        d = 1.0 / d;
        let step = d * c;
        h *= step;
        if (step - 1.0).abs() < 1e-16 {
            break;
        }
    }
    front * h
}

/// ln Γ(a) of a half-integer or integer a = k/2 > 0: from Γ(1) = 1 or Γ(1/2) = √π by Γ(x + 1) =
/// x Γ(x).
fn ln_gamma_half(a: f64) -> f64 {
    let (mut x, mut sum) = match a.fract() == 0.0 {
        true => (1.0, 0.0),
        false => (0.5, 0.5 * std::f64::consts::PI.ln()),
    };
    while x < a {
        sum += x.ln();
        x += 1.0;
    }
    sum
}

/// The level below which the χ² test of homogeneity rejects one modulus.
pub(crate) const DEPTH_LEVEL: f64 = 1e-3;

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
    let Depths {
        q,
        col,
        depth,
        deepest,
    } = depths(obj, k, u)?;
    if n == 0 {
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

    /// The survival function against closed forms (k = 2: e^{−x/2}) and scipy's
    /// `chi2.sf` (scipy 1.x, computed apart) at the tables' 0.999 quantiles (13.816 at 2,
    /// 16.266 at 3, 29.588 at 10, 86.661 at 50 degrees of freedom) and at the 0.95 quantile
    /// of one degree of freedom, 3.841459.
    #[test]
    fn the_survival_function_is_the_tables() {
        for x in [0.1, 1.0, 3.0, 10.0, 40.0] {
            let got = chi2_survival(x, 2);
            assert!((got / (-0.5 * x).exp() - 1.0).abs() < 1e-12, "{x}: {got}");
        }
        for (k, x, scipy) in [
            (1, 3.841_459, 0.049_999_994_653_195_63),
            (2, 13.816, 0.000_999_755_308_923_882_7),
            (3, 16.266, 0.001_000_111_604_662_117),
            (10, 29.588, 0.001_000_111_941_063_483_6),
            (50, 86.661, 0.000_999_956_564_025_56),
        ] {
            let got = chi2_survival(x, k);
            assert!(
                (got / scipy - 1.0).abs() < 1e-10,
                "{k}: {got} against {scipy}"
            );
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
