//! The quality rating of a fitted force curve, 0–10, for filtering a batch or a map: a
//! weighted geometric mean of four terms in [0, 1], the misfit counted twice,
//!
//! ```text
//! rating = 10 · q_fit^(2/5) · (q_struct · q_depth · q_cover)^(1/5)
//! ```
//!
//! rounded to 0.1 (0 for a failed fit; any term at 0 makes it 0). The mean spreads real curves
//! over the scale where the product of the terms (before issue 24) crowded them below 5: on the
//! shipped real curves it gives 0 (a range of baseline only) and 3–9 (docs: reading a
//! report).
//!
//! - **misfit** `q_fit = min(1, (1.5/ρ)²)`, ρ the RMS of the σ-normalised residuals: the
//!   ratio of the noise variance (with a margin of 1.5 in RMS) to the residuals' (1 for a fit
//!   that explains the curve to its noise, 1/4 at the misfit warning's threshold ρ = 3).
//! - **structure** `q_struct = 1 − max(0, a_res − a_noise)/2`, a_res the lag-1
//!   autocorrelation of the residuals of the fitted points in contact, a_noise that of the
//!   baseline's noise (0 where σ is given): systematic misfit leaves long runs of residuals of
//!   one sign, a_res → 1, even where the RMS looks fine (at most halving the rating: the
//!   misfit term already counts how large the misfit is).
//! - **depth** `q_depth = clamp(log10(s)/2, 0, 1)`, s the largest fitted force above the
//!   fitted baseline over σ: a contact 100σ deep earns full marks, 10σ half, the noise none.
//! - **coverage** `q_cover = min(1, n_c/50) · (1 + f_c)/2`, n_c the fitted points in contact
//!   (past the fitted contact point), f_c their share of all points of the curve in contact:
//!   a modulus from a few points, or from a sliver of the contact region, is worth less.

use serde::Serialize;

use crate::judge::verdict::Verdict;
use crate::objective::Objective;
use adhfit_afm::afm::autocorrelation;

/// The terms of the rating, each in [0, 1].
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct QualityTerms {
    /// `q_fit`: residual RMS against the noise.
    pub misfit: f64,
    /// `q_struct`: residual autocorrelation beyond the noise's.
    pub structure: f64,
    /// `q_depth`: depth of the contact in units of the noise.
    pub depth: f64,
    /// `q_cover`: fitted points in contact and their share of the contact region.
    pub coverage: f64,
}

impl QualityTerms {
    /// The rating 0–10 (rounded to 0.1): `10 q_fit^(2/5) (q_struct q_depth q_cover)^(1/5)`.
    pub fn rating(&self) -> f64 {
        let rest = self.structure * self.depth * self.coverage;
        let q = 10.0 * self.misfit.powf(0.4) * rest.powf(0.2);
        (q * 10.0).round() / 10.0
    }
}

/// Points in contact that earn full coverage marks.
const FULL_COVERAGE_POINTS: f64 = 50.0;

/// The rating terms of experiment `k` of `obj` at the coordinates `u`, with its normalised
/// residuals `r` (the rows of `k`, one per selected point); `None` where `k` is not a force
/// curve or has no noise σ.
pub(crate) fn curve_quality(
    obj: &Objective,
    k: usize,
    u: &[f64],
    r: &[f64],
) -> Option<QualityTerms> {
    let t = obj.experiments[k].curve()?;
    let sigma = obj.curve_sigma[k].filter(|s| *s > 0.0)?;
    let nuis = obj.nuisance_values(k, u);
    let (c, f0) = (nuis[0], t.force_offset(&nuis));
    let selected = obj.selected(k);
    let n = r.len().max(1) as f64;
    let rho = (r.iter().map(|x| x * x).sum::<f64>() / n).sqrt();
    let misfit = if rho <= 1.5 { 1.0 } else { (1.5 / rho).powi(2) };
    let contact: Vec<usize> = (0..selected.len())
        .filter(|&j| t.curve.h[selected[j]] > c)
        .collect();
    let r_contact: Vec<f64> = contact.iter().map(|&j| r[j]).collect();
    let a_noise = (obj.curve_noise[k].as_ref())
        .and_then(|e| e.autocorrelation.first().copied())
        .unwrap_or(0.0);
    let a_res = autocorrelation(&r_contact, 1)[0];
    let structure = 1.0 - 0.5 * (a_res - a_noise).clamp(0.0, 1.0);
    let deepest = (contact.iter())
        .map(|&j| t.curve.force[selected[j]] - f0)
        .fold(0.0, f64::max);
    let depth = ((deepest / sigma).max(1.0).log10() / 2.0).clamp(0.0, 1.0);
    let all = t.curve.h.iter().filter(|&&h| h > c).count().max(1) as f64;
    let n_c = contact.len() as f64;
    let coverage = (n_c / FULL_COVERAGE_POINTS).min(1.0) * (1.0 + n_c / all) / 2.0;
    Some(QualityTerms {
        misfit,
        structure,
        depth,
        coverage,
    })
}

/// The rating of a fit with `terms` and verdict `status`: 0 for a failed fit.
pub(crate) fn rating(terms: &QualityTerms, status: Verdict) -> f64 {
    match status {
        Verdict::Failed => 0.0,
        _ => terms.rating(),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_terms_follow_their_formulas() {
        // A perfect curve scores 10; each term scales it.
        let t = QualityTerms {
            misfit: 1.0,
            structure: 1.0,
            depth: 1.0,
            coverage: 1.0,
        };
        assert!((t.rating() - 10.0).abs() < 1e-12);
        assert!(rating(&t, Verdict::Failed).abs() < 1e-12);
        // The misfit term weighs 2/5, each other 1/5 (rounded to 0.1).
        let half = QualityTerms { depth: 0.5, ..t };
        assert!((half.rating() - (10.0 * 0.5f64.powf(0.2) * 10.0).round() / 10.0).abs() < 1e-12);
        let misfit = QualityTerms { misfit: 0.25, ..t };
        assert!((misfit.rating() - (10.0 * 0.25f64.powf(0.4) * 10.0).round() / 10.0).abs() < 1e-12);
        assert!(QualityTerms { coverage: 0.0, ..t }.rating().abs() < 1e-12);
        // The structure term's lag-1 autocorrelation (afm::noise): alternating signs −1
        // (nearly), a straight run +1 (nearly), none for a constant.
        let lag1 = |x: &[f64]| autocorrelation(x, 1)[0];
        let alt: Vec<f64> = (0..1000)
            .map(|i| if i % 2 == 0 { 1.0 } else { -1.0 })
            .collect();
        assert!((lag1(&alt) + 1.0).abs() < 1e-2);
        let ramp: Vec<f64> = (0..1000).map(f64::from).collect();
        assert!(lag1(&ramp) > 0.99);
        assert!(lag1(&[1.0, 1.0]).abs() < 1e-12);
    }
}
