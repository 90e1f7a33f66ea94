//! How well each experiment is matched ([`ExperimentFit`]): points, residual RMS in its unit,
//! R²; the quality rating and a lateral experiment's state are added by the report's assembly.

use serde::Serialize;

use crate::experiment::{dispatch, LateralFit};
use crate::judge::depth_profile::DepthWindow;
use crate::judge::quality::QualityTerms;
use crate::judge::stability::DepthStability;
use crate::objective::Objective;

/// How well one experiment is matched.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct ExperimentFit {
    /// Name (file for curves).
    pub name: String,
    /// `force_curve`, `critical_velocity`, `impact` or `history`.
    pub kind: &'static str,
    /// Number of residuals.
    pub points: usize,
    /// Root mean square of model − data, in `rms_unit`.
    pub rms: f64,
    /// Unit of `rms`: N for curves and histories, m/s for a critical velocity, `sigma` for
    /// impact observables (which mix units, so their residuals are in units of their σ).
    pub rms_unit: &'static str,
    /// Coefficient of determination 1 − SS_res/SS_tot (`None` with fewer than 2 points).
    pub r2: Option<f64>,
    /// Quality rating 0–10 of a force curve's fit (`fit::quality`: misfit, residual
    /// structure, contact depth and coverage; 0 for a failed fit); `null` for other kinds.
    pub quality: Option<f64>,
    /// The rating's terms, each in [0, 1]; `null` for other kinds.
    pub quality_terms: Option<QualityTerms>,
    /// A lateral experiment's fitted state: per record its branch, overlap, friction (fitted
    /// and measured), stiffnesses and offset, and the lever used; absent for other kinds.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub lateral: Option<LateralFit>,
    /// A force curve's modulus with the deeper half of its indentation left out, against the
    /// whole range's (`judge::stability`); absent for other kinds, or where the fit frees no
    /// modulus or the shallower half barely enters contact.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub depth_stability: Option<DepthStability>,
    /// A force curve's modulus in depth windows (`--depth-profile N`, `judge::depth_profile`);
    /// absent unless asked for, for other kinds, or where the fit frees no modulus.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub depth_profile: Option<Vec<DepthWindow>>,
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
                depth_stability: None,
                depth_profile: None,
            }
        })
        .collect()
}
