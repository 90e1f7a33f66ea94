//! The kinds of experiment ([`Kind`]), one experiment of a joint fit ([`Experiment`]) and the
//! dispatcher `dispatch!` that calls a kind's [`Measurement`](super::Measurement)
//! implementation. Adding a kind means a variant here and one line in `dispatch!`.

use crate::experiment::force_curve::CurveTarget;
use crate::experiment::history::History;
use crate::experiment::impact::Observable;
use crate::experiment::lateral::LateralTarget;
use crate::experiment::measured::Measured;
use crate::experiment::range::FitRange;
use adhfit_afm::afm::ForceCurve;
use adhfit_core::error::{Error, Result};
use adhfit_core::impact::Start;

/// What is measured.
#[derive(Clone, Debug)]
#[expect(
    clippy::large_enum_variant,
    reason = "one per experiment of a fit, never stored in bulk: a box would only add an \
              indirection to every evaluation of a curve"
)]
pub enum Kind {
    /// AFM approach/retract curve, evaluated quasi-statically (docs/model.md §9).
    ForceCurve(CurveTarget),
    /// Critical sticking velocity [m/s] (eq. 5).
    CriticalVelocity(Measured),
    /// Rebound observables of an impact started at `start`.
    Impact {
        /// Initial condition.
        start: Start<f64>,
        /// Observables with their measured values.
        targets: Vec<(Observable, Measured)>,
    },
    /// Force history of an impact.
    History(History),
    /// One contact of an AFM lateral force file: friction loops at held loads (docs/model.md §10).
    Lateral(LateralTarget),
}

/// Runs `$body` with `$m` bound to the [`Measurement`] of the kind `$kind` (a `&Kind`).
macro_rules! dispatch {
    ($kind:expr, $m:ident => $body:expr) => {{
        use $crate::experiment::Kind as K;
        #[allow(unused_imports)]
        use $crate::experiment::Measurement as _;
        match $kind {
            K::ForceCurve($m) => $body,
            K::CriticalVelocity(v) => {
                let $m = &$crate::experiment::critical::CriticalVelocity(v);
                $body
            }
            K::Impact { start, targets } => {
                let $m = &$crate::experiment::impact::Impact { start, targets };
                $body
            }
            K::History($m) => $body,
            K::Lateral($m) => $body,
        }
    }};
}
pub(crate) use dispatch;

/// One experiment of a joint fit.
#[derive(Clone, Debug)]
pub struct Experiment {
    /// Name in reports (the data file for curves).
    pub name: String,
    /// Weight w ≥ 0 of its squared residuals in the objective (1 by default).
    pub weight: f64,
    /// The data.
    pub kind: Kind,
}

impl Experiment {
    /// A force curve with estimated noise and a constant baseline offset.
    pub fn force_curve(curve: ForceCurve) -> Self {
        Experiment {
            name: curve.name.clone(),
            weight: 1.0,
            kind: Kind::ForceCurve(CurveTarget {
                curve,
                sigma: None,
                baseline_slope: false,
                retract_offset: false,
                range: FitRange::default(),
                contact: Default::default(),
                tip: None,
                jkr: false,
                baseline: Default::default(),
                weight_cp: None,
                smoothing: None,
            }),
        }
    }

    /// A critical sticking velocity v ± σ [m/s].
    pub fn critical_velocity(v: Measured) -> Self {
        Experiment {
            name: "critical_velocity".into(),
            weight: 1.0,
            kind: Kind::CriticalVelocity(v),
        }
    }

    /// The force curve, if the experiment is one.
    pub fn curve(&self) -> Option<&CurveTarget> {
        match &self.kind {
            Kind::ForceCurve(t) => Some(t),
            _ => None,
        }
    }

    /// The lateral experiment, if the experiment is one.
    pub fn lateral(&self) -> Option<&LateralTarget> {
        match &self.kind {
            Kind::Lateral(t) => Some(t),
            _ => None,
        }
    }

    /// The kind's name in reports: `force_curve`, `critical_velocity`, `impact`, `history`,
    /// `lateral_curve`.
    pub fn kind_name(&self) -> &'static str {
        dispatch!(&self.kind, m => m.kind_name())
    }

    /// Number of nuisance parameters (curves: contact offset, force offset, maybe a slope).
    pub fn nuisance(&self) -> usize {
        dispatch!(&self.kind, m => m.nuisance_count())
    }

    /// Checks the data are usable (weights, uncertainties, increasing times, lengths).
    pub fn validate(&self) -> Result<()> {
        if !(self.weight.is_finite() && self.weight >= 0.0) {
            return Err(Error::experiment(
                &self.name,
                format!("weight must be ≥ 0 (got {})", self.weight),
            ));
        }
        dispatch!(&self.kind, m => m.check()).map_err(|m| Error::experiment(&self.name, m))
    }
}
