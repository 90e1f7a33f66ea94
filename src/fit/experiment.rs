//! Experiments a fit matches: AFM force curves, a critical sticking velocity, oblique-impact
//! observables and sampled impact histories, each with its uncertainty and weight.

use serde::Serialize;

use crate::error::{Error, Result};
use crate::force_curve::ForceCurve;
use crate::scene::Start;

/// An observable of one impact at its end (rebound), MODEL.md §5.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum Observable {
    /// Normal coefficient of restitution e_N = v_N,out / v_N0 [-] (0 when the particle sticks).
    Restitution,
    /// Tangential velocity of the centre after the rebound [m/s].
    TangentialVelocity,
    /// Angular velocity after the rebound [rad/s].
    Spin,
    /// Contact duration t_A − t_L between first touch (h = 0) and last separation [s].
    ContactDuration,
}

impl Observable {
    /// Name in reports and experiment files.
    pub fn name(self) -> &'static str {
        match self {
            Observable::Restitution => "restitution",
            Observable::TangentialVelocity => "rebound_tangential_velocity_m_s",
            Observable::Spin => "rebound_angular_velocity_rad_s",
            Observable::ContactDuration => "contact_duration_s",
        }
    }
}

/// A measured value with its standard uncertainty.
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct Measured {
    /// Value [unit of the observable].
    pub value: f64,
    /// Standard uncertainty σ > 0 [same unit].
    pub sigma: f64,
}

impl Measured {
    /// A value ± σ, checked (finite value, σ > 0).
    pub fn new(what: &str, value: f64, sigma: f64) -> Result<Self> {
        if !value.is_finite() {
            return Err(Error::Setting(format!(
                "{what}: value {value} is not finite"
            )));
        }
        if !(sigma.is_finite() && sigma > 0.0) {
            return Err(Error::Setting(format!(
                "{what}: uncertainty must be > 0 (got {sigma})"
            )));
        }
        Ok(Measured { value, sigma })
    }
}

/// A force curve to fit, with its noise and nuisance options.
#[derive(Clone, Debug)]
pub struct CurveTarget {
    /// The data (overlap in data coordinates, force).
    pub curve: ForceCurve,
    /// Force noise σ [N]; `None`: estimated from the data (second differences, robust).
    pub sigma: Option<f64>,
    /// Fit a baseline slope [N/m] as well as the offset.
    pub baseline_slope: bool,
    /// Fit a separate force offset [N] of the retract segment (hydrodynamic drag on the
    /// cantilever shifts the baseline by opposite amounts when approaching and retracting).
    pub retract_offset: bool,
}

/// A nuisance parameter of a force curve.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum NuisanceKind {
    /// Contact point in data coordinates [m]: the model overlap is h_data − c.
    ContactOffset,
    /// Force baseline f₀ [N] added to the model.
    ForceOffset,
    /// Baseline slope s [N/m]: s · h_data added to the model.
    BaselineSlope,
    /// Extra offset [N] of the retract segment.
    RetractOffset,
}

impl CurveTarget {
    /// The nuisance parameters, in coordinate order.
    pub fn nuisance(&self) -> Vec<NuisanceKind> {
        let mut v = vec![NuisanceKind::ContactOffset, NuisanceKind::ForceOffset];
        if self.baseline_slope {
            v.push(NuisanceKind::BaselineSlope);
        }
        if self.retract_offset {
            v.push(NuisanceKind::RetractOffset);
        }
        v
    }
}

/// A sampled time history of one impact.
#[derive(Clone, Debug, PartialEq)]
pub struct History {
    /// Initial condition.
    pub start: Start<f64>,
    /// Sample times [s], increasing, from the start of the run (the particle at the start gap).
    pub t: Vec<f64>,
    /// Normal force F_N [N] at the sample times, with its σ [N].
    pub f_n: Option<(Vec<f64>, f64)>,
    /// Tangential force F_T [N] at the sample times, with its σ [N].
    pub f_t: Option<(Vec<f64>, f64)>,
}

/// What is measured.
#[derive(Clone, Debug)]
pub enum Kind {
    /// AFM approach/retract curve, evaluated quasi-statically (MODEL.md §7).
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
}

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

    /// The kind's name in reports: `force_curve`, `critical_velocity`, `impact`, `history`.
    pub fn kind_name(&self) -> &'static str {
        match self.kind {
            Kind::ForceCurve(_) => "force_curve",
            Kind::CriticalVelocity(_) => "critical_velocity",
            Kind::Impact { .. } => "impact",
            Kind::History(_) => "history",
        }
    }

    /// Number of residuals it contributes.
    pub fn points(&self) -> usize {
        match &self.kind {
            Kind::ForceCurve(c) => c.curve.h.len(),
            Kind::CriticalVelocity(_) => 1,
            Kind::Impact { targets, .. } => targets.len(),
            Kind::History(h) => {
                h.t.len() * (usize::from(h.f_n.is_some()) + usize::from(h.f_t.is_some()))
            }
        }
    }

    /// Number of nuisance parameters (curves: contact offset, force offset, maybe a slope).
    pub fn nuisance(&self) -> usize {
        match &self.kind {
            Kind::ForceCurve(c) => c.nuisance().len(),
            _ => 0,
        }
    }

    /// Checks the data are usable (weights, uncertainties, increasing times, lengths).
    pub fn validate(&self) -> Result<()> {
        let bad = |m: String| Err(Error::Setting(format!("experiment \"{}\": {m}", self.name)));
        if !(self.weight.is_finite() && self.weight >= 0.0) {
            return bad(format!("weight must be ≥ 0 (got {})", self.weight));
        }
        match &self.kind {
            Kind::ForceCurve(c) => {
                if let Some(s) = c.sigma {
                    if !(s.is_finite() && s > 0.0) {
                        return bad(format!("force noise must be > 0 N (got {s})"));
                    }
                }
            }
            Kind::CriticalVelocity(v) => {
                if v.value <= 0.0 {
                    return bad(format!("critical velocity must be > 0 (got {})", v.value));
                }
            }
            Kind::Impact { targets, .. } => {
                if targets.is_empty() {
                    return bad("no observables given".into());
                }
            }
            Kind::History(h) => {
                if h.t.is_empty() || !h.t.windows(2).all(|w| w[1] > w[0]) || h.t[0] <= 0.0 {
                    return bad("sample times must be > 0 and increasing".into());
                }
                if h.f_n.is_none() && h.f_t.is_none() {
                    return bad("give f_n and/or f_t samples".into());
                }
                for (what, s) in [("f_n", &h.f_n), ("f_t", &h.f_t)] {
                    if let Some((v, sigma)) = s {
                        if v.len() != h.t.len() {
                            return bad(format!(
                                "{what} has {} samples for {} times",
                                v.len(),
                                h.t.len()
                            ));
                        }
                        if !(sigma.is_finite() && *sigma > 0.0) {
                            return bad(format!("{what}: σ must be > 0 (got {sigma})"));
                        }
                    }
                }
            }
        }
        Ok(())
    }
}
