//! Experiments a fit matches: AFM force curves, a critical sticking velocity, oblique-impact
//! observables and sampled impact histories, each with its uncertainty and weight.

use serde::Serialize;

use crate::afm::curve::ForceCurve;
use crate::error::{Error, Result};
use crate::impact::scene::Start;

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
            return Err(Error::setting(
                "",
                format!("{what}: value {value} is not finite"),
            ));
        }
        if !(sigma.is_finite() && sigma > 0.0) {
            return Err(Error::setting(
                "",
                format!("{what}: uncertainty must be > 0 (got {sigma})"),
            ));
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
    /// Which points enter the fit (default: all).
    pub range: FitRange,
}

/// Which segments of a curve enter the fit.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub enum Segments {
    /// Approach and retract.
    #[default]
    Both,
    /// The approach only.
    Approach,
    /// The retract only.
    Retract,
}

impl std::str::FromStr for Segments {
    type Err = Error;
    fn from_str(s: &str) -> Result<Self> {
        match s.trim().to_ascii_lowercase().as_str() {
            "both" | "all" => Ok(Segments::Both),
            "approach" | "extend" => Ok(Segments::Approach),
            "retract" => Ok(Segments::Retract),
            _ => Err(Error::setting(
                "",
                format!("segment \"{s}\": use approach, retract or both"),
            )),
        }
    }
}

/// The part of a curve that enters the fit, as AFM tools offer it (nanite's fit range,
/// AtomicJ's force window). The whole measured path is still simulated, so the branch
/// history of the hysteretic laws (the maximum overlap reached) stays that of the experiment;
/// only the residuals of the points outside the range are left out. Indentation and force are
/// taken relative to the automatic contact-point and baseline estimate of the data (the
/// points are chosen once, before the fit, so the cost stays a smooth function).
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct FitRange {
    /// Keep points with indentation h_data − c₀ ≤ this [m] (c₀ the estimated contact point).
    pub max_indentation: Option<f64>,
    /// Keep points with lo ≤ F − f₀ ≤ hi [N] (f₀ the estimated baseline).
    pub force_window: Option<(f64, f64)>,
    /// Segments to keep.
    pub segments: Segments,
}

impl FitRange {
    /// True when every point is kept.
    pub fn is_all(&self) -> bool {
        *self == FitRange::default()
    }

    /// Checks the limits are numbers in order.
    pub fn validate(&self) -> Result<()> {
        if let Some(m) = self.max_indentation {
            if !m.is_finite() {
                return Err(Error::setting(
                    "",
                    format!("maximum indentation must be a finite length in m (got {m})"),
                ));
            }
        }
        if let Some((lo, hi)) = self.force_window {
            if lo.is_nan() || hi.is_nan() || lo >= hi {
                return Err(Error::setting(
                    "",
                    format!(
                    "force window [{lo:e}, {hi:e}] N: give LO < HI (use -inf or inf for one side)"
                ),
                ));
            }
        }
        Ok(())
    }

    /// Indices of the points of `curve` in the range, given the contact-point estimate
    /// `contact` [m] (data coordinates) and the baseline estimate `baseline` [N].
    pub fn select(&self, curve: &ForceCurve, contact: f64, baseline: f64) -> Vec<usize> {
        (0..curve.h.len())
            .filter(|&i| {
                let retract = i >= curve.retract_start;
                let seg = match self.segments {
                    Segments::Both => true,
                    Segments::Approach => !retract,
                    Segments::Retract => retract,
                };
                let ind = self
                    .max_indentation
                    .is_none_or(|m| curve.h[i] - contact <= m);
                let f = curve.force[i] - baseline;
                let win = self.force_window.is_none_or(|(lo, hi)| lo <= f && f <= hi);
                seg && ind && win
            })
            .collect()
    }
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
                range: FitRange::default(),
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

    /// Number of nuisance parameters (curves: contact offset, force offset, maybe a slope).
    pub fn nuisance(&self) -> usize {
        match &self.kind {
            Kind::ForceCurve(c) => c.nuisance().len(),
            _ => 0,
        }
    }

    /// Checks the data are usable (weights, uncertainties, increasing times, lengths).
    pub fn validate(&self) -> Result<()> {
        let bad = |m: String| Err(Error::experiment(&self.name, m));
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
                if let Err(e) = c.range.validate() {
                    return bad(e.to_string());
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

#[cfg(test)]
mod tests {
    use super::*;

    /// Approach 0..=9 nm, retract 9..=0 nm; force = 1 nN per nm of overlap.
    fn line() -> ForceCurve {
        let up: Vec<f64> = (0..10).map(|i| f64::from(i) * 1e-9).collect();
        let h: Vec<f64> = up.iter().chain(up.iter().rev()).copied().collect();
        let f = h.clone();
        ForceCurve::new("line", h, f, 10).unwrap()
    }

    #[test]
    fn select_keeps_the_chosen_segment_depth_and_force() {
        let c = line();
        let all = FitRange::default();
        assert!(all.is_all());
        assert_eq!(all.select(&c, 0.0, 0.0).len(), 20);
        let app = FitRange {
            segments: Segments::Approach,
            ..all
        };
        assert_eq!(app.select(&c, 0.0, 0.0), (0..10).collect::<Vec<_>>());
        // Contact at 2 nm, at most 3 nm deep: overlaps 0..=5 nm, in both segments.
        let deep = FitRange {
            max_indentation: Some(3e-9 + 1e-18),
            ..all
        };
        let kept = deep.select(&c, 2e-9, 0.0);
        assert_eq!(kept, vec![0, 1, 2, 3, 4, 5, 14, 15, 16, 17, 18, 19]);
        // Baseline 1 nN, window [2, 4] nN above it: forces 3..=5 nN.
        let win = FitRange {
            force_window: Some((2e-9 - 1e-18, 4e-9 + 1e-18)),
            segments: Segments::Retract,
            ..all
        };
        assert_eq!(win.select(&c, 0.0, 1e-9), vec![14, 15, 16]);
    }

    #[test]
    fn limits_are_checked_and_segments_parsed() {
        let bad = FitRange {
            force_window: Some((1.0, -1.0)),
            ..FitRange::default()
        };
        assert!(bad.validate().unwrap_err().to_string().contains("LO < HI"));
        let nan = FitRange {
            max_indentation: Some(f64::NAN),
            ..FitRange::default()
        };
        assert!(nan.validate().is_err());
        assert_eq!("Approach".parse::<Segments>().unwrap(), Segments::Approach);
        assert_eq!("extend".parse::<Segments>().unwrap(), Segments::Approach);
        assert!("sideways".parse::<Segments>().is_err());
    }
}
