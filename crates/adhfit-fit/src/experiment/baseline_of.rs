//! A force curve's baseline as its fit holds or fits it ([`Baseline`]): the force offset at
//! given nuisance values, what the nuisances add at a point, and the baseline region's mean
//! that `--baseline fixed` holds.

use crate::experiment::baseline::Baseline;
use crate::experiment::{CurveTarget, NuisanceKind};

impl CurveTarget {
    /// The held force offset [N]: `None` where f₀ is fitted; the baseline region's mean
    /// where it is fixed but not yet settled.
    pub(crate) fn held_offset(&self) -> Option<f64> {
        match self.baseline {
            Baseline::Fit => None,
            Baseline::Held(v) => Some(v),
            Baseline::Fixed => Some(self.baseline_region_mean()),
        }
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
        self.force_offset(nuisance) + rest
    }

    /// Settles a fixed baseline at its value ([`Baseline::Held`]), once, before the fit.
    pub(crate) fn settle_baseline(&mut self) {
        if self.baseline == Baseline::Fixed {
            self.baseline = Baseline::Held(self.baseline_region_mean());
        }
    }

    /// The mean force [N] of the baseline region: the points of the approach (of the retract
    /// for a retract-only curve) before the contact point the fit starts from, at the curve's
    /// noise; the estimate's own baseline where no point lies before it.
    fn baseline_region_mean(&self) -> f64 {
        let reference = self.reference(self.noise());
        let (h, f) = match self.curve.approach() {
            ([], _) => self.curve.retract(),
            a => a,
        };
        let (sum, n) = (h.iter().zip(f))
            .filter(|(&h, _)| h < reference.contact_m)
            .fold((0.0, 0usize), |(s, n), (_, &f)| (s + f, n + 1));
        match n {
            0 => reference.baseline_n,
            n => sum / n as f64,
        }
    }
}
