//! How a force curve's baseline offset f₀ enters its fit (`--baseline fixed|fit`, issue 28):
//! a free nuisance, or held at the mean force of the baseline region, the approach points
//! before the estimated contact point (nanite's `correct_force_offset`: the average force up
//! to its contact-point estimate, then a baseline held at 0).

/// How a curve's force offset f₀ [N] enters the fit.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub enum Baseline {
    /// A free nuisance (the default).
    #[default]
    Fit,
    /// Held at the baseline region's mean force, computed when the objective is built
    /// (`CurveTarget::settle_baseline`, `experiment::baseline_of`).
    Fixed,
    /// Held at this value [N].
    Held(f64),
}

impl Baseline {
    /// Whether f₀ is a free nuisance.
    pub fn is_fitted(self) -> bool {
        self == Baseline::Fit
    }
}
