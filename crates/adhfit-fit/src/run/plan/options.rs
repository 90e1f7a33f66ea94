//! What a plan holds ([`FitPlan`]: files, model, free quantities, bounds, options), with the
//! options of the curves given to it (not those of an experiment file) and of its lateral
//! records.

use crate::experiment::Measured;
use crate::model::FitModel;
use crate::quantity::{Bounds, Quantity};
use adhfit_afm::io::ProbeSettings;
use std::path::PathBuf;

use crate::experiment::{
    Baseline, ContactPointMethod, ContactSettings, FitRange, RangeFrom, TipWindow,
};
use adhfit_afm::afm::Segments;
use adhfit_afm::io::{LateralSign, ReadOptions};

/// How the curves given to the plan (not those of an experiment file) are fitted and read.
#[derive(Clone, Debug)]
pub struct CurveOptions {
    /// Force noise σ [N]; `None`: estimated from each curve.
    pub noise: Option<f64>,
    /// Also fit a baseline slope [N/m].
    pub baseline_slope: bool,
    /// Whether the force offset is fitted or held at the baseline region's mean
    /// (`--baseline fit|fixed`).
    pub baseline: Baseline,
    /// Contact-point weighting distance d [m] (`--weight-cp`): residuals times
    /// min(|h − c|/d, 1) around the fitted contact point, as nanite's `weight_cp`; `None`:
    /// none.
    pub weight_cp: Option<f64>,
    /// Smooth each curve's height before the fit as nanite's `smooth_height` does
    /// (`--smooth-height`: a median of 15 points per segment, widened until monotonic).
    pub smooth_height: bool,
    /// Also fit a separate baseline offset [N] of the retract segment (cantilever drag).
    pub retract_offset: bool,
    /// Keep points with indentation h_data − c₀ ≤ this [m] (c₀ the estimated contact point).
    pub max_indentation: Option<f64>,
    /// Keep points with lo ≤ F − f₀ ≤ hi [N] (f₀ the estimated baseline).
    pub force_window: Option<(f64, f64)>,
    /// Keep points whose tip position lies in this window [m] (`--range`; absolute, or from
    /// the contact point the range is measured from).
    pub tip_window: Option<TipWindow>,
    /// Segments to fit; `None`: the model's default (the approach for `hertz`, both
    /// otherwise, [`FitModel::default_segments`]; the model's default is also that of an
    /// experiment file's curves that name none).
    pub segments: Option<Segments>,
    /// Spring constant [N/m] for raw AFM heights and the row stride (≥ 1; the plan refuses 0).
    pub read: ReadOptions,
    /// How the contact point is estimated (`--contact-point`; default `deviation`).
    /// `None`: the default (`deviation`), which an impossible fitting range may replace by
    /// another method (reported).
    pub contact_point: Option<ContactPointMethod>,
    /// What the fitting range is measured from (`--range-from`; default `estimate`).
    pub range_from: RangeFrom,
    /// Start value of the contact offset [m] in data coordinates (`--initial
    /// contact_offset=`), for every curve given to the plan; it replaces the estimate as the
    /// start and as the range's reference. `None`: the estimate.
    pub contact_offset: Option<f64>,
}

impl CurveOptions {
    /// The fitting range, with `segments` where none is given.
    pub fn range(&self, segments: Segments) -> FitRange {
        FitRange {
            max_indentation: self.max_indentation,
            force_window: self.force_window,
            tip_window: self.tip_window,
            segments: self.segments.unwrap_or(segments),
        }
    }

    /// The contact-point settings.
    pub fn contact(&self) -> ContactSettings {
        ContactSettings {
            method: self.contact_point.unwrap_or_default(),
            method_given: self.contact_point.is_some(),
            fallback_from: None,
            start: self.contact_offset,
            range_from: self.range_from,
        }
    }
}

impl Default for CurveOptions {
    /// Estimated noise, constant baseline, no retract offset, every point of the model's
    /// default segments, every row; the deviation contact point, the range from it.
    fn default() -> Self {
        CurveOptions {
            noise: None,
            baseline_slope: false,
            baseline: Baseline::Fit,
            weight_cp: None,
            smooth_height: false,
            retract_offset: false,
            max_indentation: None,
            force_window: None,
            tip_window: None,
            segments: None,
            read: ReadOptions {
                spring_constant: None,
                stride: 1,
                sensitivity: None,
            },
            contact_point: None,
            range_from: RangeFrom::Estimate,
            contact_offset: None,
        }
    }
}

/// The lateral force files given to the plan (`--lateral`), not those of an experiment file.
#[derive(Clone, Debug, Default)]
pub struct LateralOptions {
    /// Lateral force files (friction loops, `io::lateral`); each contact is one experiment.
    pub files: Vec<PathBuf>,
    /// Lateral stiffness [N/m] of their lever and tip (`--k-lat`): fixed, or the start of a
    /// free k_lat; `None`: a laterally rigid lever unless k_lat is free.
    pub k_lat: Option<f64>,
    /// Which body their lateral force acts on (`--lateral-sign`; default the tip).
    pub sign: LateralSign,
}

/// Whether `name` names the contact point's start among the starting values
/// (`contact_offset`, any case, with or without `_` or `-`), as `--initial contact_offset=C`
/// and Python's `initial={"contact_offset": C}` give it ([`CurveOptions::contact_offset`]).
pub fn is_contact_offset(name: &str) -> bool {
    let n: String = (name.trim().chars())
        .filter(|c| !matches!(c, '_' | '-'))
        .collect();
    n.eq_ignore_ascii_case("contactoffset")
}

/// A fit as files and settings.
#[derive(Clone, Debug, Default)]
pub struct FitPlan {
    /// Scenario with the fixed parameters; `None`: the one the experiment file names, or
    /// the probe description. Refused together with a probe description.
    pub scenario: Option<PathBuf>,
    /// Probe–sample description for force curves (`--probe FILE`, `--radius`, ...), instead
    /// of a scenario: nothing an impact needs is asked for.
    pub probe: ProbeSettings,
    /// Experiment file (TOML) listing curves, targets, weights, bounds.
    pub experiment: Option<PathBuf>,
    /// Model; `None`: the experiment file's, else with a probe description `hertz` when no
    /// adhesion parameter (a_F0, F_L, k_H, W) is free and `auto` when one is, else (a
    /// scenario) AD2.
    pub model: Option<FitModel>,
    /// Free quantities; empty: the experiment file's list.
    pub free: Vec<Quantity>,
    /// Bounds [SI] of free quantities, replacing the experiment file's for the same quantity.
    pub bounds: Vec<(Quantity, Bounds)>,
    /// Options of the curves given to [`Prepared::objective`].
    pub curve: CurveOptions,
    /// A critical sticking velocity v ± σ [m/s] to fit as well.
    pub critical_velocity: Option<Measured>,
    /// Lateral force records to fit as well.
    pub lateral: LateralOptions,
    /// Starting values [SI] that override the data-derived guess.
    pub initial: Vec<(Quantity, f64)>,
    /// Iteration limit per start; `None`: the experiment file's, else the default.
    pub max_iterations: Option<u64>,
    /// Number of starts; `None`: the experiment file's, else 1.
    pub starts: Option<usize>,
    /// Seed of the multi-start scan ([`FitPlan::DEFAULT_SEED`] where a front end is given
    /// none).
    pub seed: u64,
    /// Print each iteration to stderr.
    pub verbose: bool,
    /// The stricter verdict (`--strict`): a misfit beyond the noise makes a fit poor
    /// ([`FitOptions::strict`](crate::FitOptions)).
    pub strict: bool,
    /// Fit each curve's modulus in this many depth windows (`--depth-profile N`,
    /// [`FitOptions::depth_profile`](crate::FitOptions)).
    pub depth_profile: Option<usize>,
}

impl FitPlan {
    /// The seed of the multi-start scan when none is given (`--seed`'s default, and Python's
    /// `seed=None`).
    pub const DEFAULT_SEED: u64 = 1;
}
