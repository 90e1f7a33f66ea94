//! A force curve's baseline as its fit holds or fits it ([`Baseline`]): the force offset at
//! given nuisance values, what the nuisances add at a point, and the baseline region's mean
//! (or least-squares line) that `--baseline fixed` holds.

use crate::experiment::baseline::Baseline;
use crate::experiment::{CurveTarget, NuisanceKind};

impl CurveTarget {
    /// The held force offset [N] and slope [N/m] (where the curve fits one): `None` where
    /// the baseline is fitted; the baseline region's where it is fixed but not yet settled.
    fn held(&self) -> Option<(f64, Option<f64>)> {
        match self.baseline {
            Baseline::Fit => None,
            Baseline::Held {
                offset_n,
                slope_n_m,
            } => Some((offset_n, slope_n_m)),
            Baseline::Fixed => Some(self.baseline_region()),
        }
    }

    /// The held force offset [N], where the baseline is held.
    pub(crate) fn held_offset(&self) -> Option<f64> {
        self.held().map(|h| h.0)
    }

    /// The held baseline slope [N/m], where the baseline is held with a slope.
    pub(crate) fn held_slope(&self) -> Option<f64> {
        self.held().and_then(|h| h.1)
    }

    /// The force offset f₀ [N] at the nuisance values `nuisance` (in the order of
    /// [`CurveTarget::nuisance`]): the fitted one, else the held one.
    pub fn force_offset(&self, nuisance: &[f64]) -> f64 {
        let kinds = self.nuisance();
        let fitted = (kinds.iter().zip(nuisance)).find(|(k, _)| **k == NuisanceKind::ForceOffset);
        fitted.map_or(self.held_offset().unwrap_or(0.0), |(_, &v)| v)
    }

    /// What the nuisances add to the contact force at point `i` [N] (f₀ + s h + r on the
    /// retract, as the prediction adds them), at the nuisance values `nuisance`.
    pub fn baseline_at(&self, nuisance: &[f64], i: usize) -> f64 {
        let h = self.curve.h[i];
        let retract = i >= self.curve.retract_start;
        let rest: f64 = (self.nuisance().iter().zip(nuisance))
            .map(|(kind, &v)| match kind {
                NuisanceKind::ContactOffset | NuisanceKind::ForceOffset => 0.0,
                NuisanceKind::BaselineSlope => v * h,
                NuisanceKind::RetractOffset if retract => v,
                NuisanceKind::RetractOffset => 0.0,
            })
            .sum();
        self.force_offset(nuisance) + self.held_slope().map_or(0.0, |s| s * h) + rest
    }

    /// Settles a fixed baseline at its value ([`Baseline::Held`]), once, before the fit.
    pub(crate) fn settle_baseline(&mut self) {
        if self.baseline == Baseline::Fixed {
            let (offset_n, slope_n_m) = self.baseline_region();
            self.baseline = Baseline::Held {
                offset_n,
                slope_n_m,
            };
        }
    }

    /// The baseline region's offset [N] and, where the curve fits a slope, slope [N/m]: the
    /// points of the approach (of the retract for a retract-only curve) before the contact
    /// point the fit starts from, at the curve's noise; their mean force, or the least-squares
    /// line f₀ + s h through them; the estimate's own baseline (slope 0) where fewer than two
    /// points lie before it.
    fn baseline_region(&self) -> (f64, Option<f64>) {
        let reference = self.reference(self.noise());
        let (h, f) = match self.curve.approach() {
            ([], _) => self.curve.retract(),
            a => a,
        };
        let points: Vec<(f64, f64)> = (h.iter().zip(f))
            .filter(|(&h, _)| h < reference.contact_m)
            .map(|(&h, &f)| (h, f))
            .collect();
        let n = points.len() as f64;
        let slope = self.baseline_slope.then_some(0.0);
        if points.len() < 2 {
            return (reference.baseline_n, slope);
        }
        let (mh, mf) = (points.iter()).fold((0.0, 0.0), |(a, b), (h, f)| (a + h / n, b + f / n));
        if !self.baseline_slope {
            return (mf, None);
        }
        let (shh, shf) = (points.iter()).fold((0.0, 0.0), |(a, b), (h, f)| {
            (a + (h - mh) * (h - mh), b + (h - mh) * (f - mf))
        });
        let s = if shh > 0.0 { shf / shh } else { 0.0 };
        (mf - s * mh, Some(s))
    }
}
