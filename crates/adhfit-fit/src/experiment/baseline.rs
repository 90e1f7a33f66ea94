//! How a force curve's baseline enters its fit (`--baseline fixed|fit`, issue 28): a free
//! nuisance, or held at the baseline region, the approach points before the estimated contact
//! point: its mean force (nanite's `correct_force_offset`: the average force up to its
//! contact-point estimate, then a baseline held at 0), or with `--baseline-slope` the line
//! fitted to it by least squares (a drift correction, nanite's `correct_force_slope` on the
//! baseline region), subtracted and reported.

/// How a curve's force offset f₀ [N] enters the fit.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub enum Baseline {
    /// A free nuisance (the default).
    #[default]
    Fit,
    /// Held at the baseline region's mean force (or line), computed when the objective is
    /// built (`CurveTarget::settle_baseline`, `experiment::baseline_of`).
    Fixed,
    /// Held at this offset and slope.
    Held {
        /// The force offset f₀ [N] (at h_data = 0 where a slope is held).
        offset_n: f64,
        /// The baseline slope s [N/m], where the curve fits one (`--baseline-slope`).
        slope_n_m: Option<f64>,
    },
}

impl Baseline {
    /// Whether f₀ is a free nuisance.
    pub fn is_fitted(self) -> bool {
        self == Baseline::Fit
    }
}
