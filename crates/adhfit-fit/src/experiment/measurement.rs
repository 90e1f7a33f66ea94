//! What every kind of experiment provides to the fit: the [`Measurement`] trait and the
//! named values it passes (the fitted values, guess clues, linear nuisance columns, output
//! columns). The objective, the guess, the strategy and the report reach the kinds only
//! through it.

use serde::Serialize;

use crate::experiment::ContactPoint;
use crate::ordered::ordered;
use adhfit_afm::afm::NoiseMethod;
use adhfit_afm::afm::{HeightSmoothing, NoiseEstimate};
use adhfit_core::contact::Params;
use adhfit_core::error::Result;
use adhfit_core::impact::{lift_start_at_edge, Options, Scene, Start};
use adhfit_core::real::Real;

/// What a prediction runs in: the fit's scene (model, geometry; its parameters are the fixed
/// base), the integration options and the experiment's name (for errors).
#[derive(Clone, Copy, Debug)]
pub struct Context<'a> {
    /// The scene of the fit.
    pub scene: &'a Scene<f64>,
    /// Integration options for impact experiments.
    pub options: &'a Options,
    /// Name of the experiment in reports.
    pub name: &'a str,
}

impl Context<'_> {
    /// The fit's scene with the parameters `p`.
    pub fn scene_with<T: Real>(&self, p: &Params<T>) -> Scene<T> {
        Scene {
            params: *p,
            model: self.scene.model,
            geometry: self.scene.geometry,
            z0: self.scene.z0,
        }
    }

    /// The start, lifted; a start at the range edge follows a free a_F0.
    pub fn lifted_start<T: Real>(&self, s: &Start<f64>, p: &Params<T>) -> Start<T> {
        lift_start_at_edge(s, self.scene.params.a_f0, p.a_f0)
    }
}

/// The values an experiment is fitted to, all of them (before a fitting range).
#[derive(Clone, Debug, PartialEq)]
pub(crate) struct Values {
    /// Measured values, in model order [data units].
    pub data: Vec<f64>,
    /// sqrt(w)/σ per value [1/data unit].
    pub scale: Vec<f64>,
    /// Scale [SI per coordinate unit] of each nuisance coordinate.
    pub nuisance_scales: Vec<f64>,
    /// Force noise σ [N] of a force curve (given or estimated); `None` for the other kinds.
    pub noise: Option<f64>,
    /// How a force curve's σ was estimated from its data, with the autocorrelation of its
    /// noise; `None` where σ is given and for the other kinds.
    pub noise_estimate: Option<NoiseEstimate>,
}

/// What one experiment says about the starting parameters and its own nuisances.
#[derive(Clone, Debug, Default, PartialEq)]
pub(crate) struct Clues {
    /// Jump-in force F_L [N].
    pub f_l: Option<f64>,
    /// The deepest jump-in [N] the curve's noise could hide (5σ, the detection threshold of
    /// `afm::features`), where none shows: a start for an F_L that has none otherwise.
    pub f_l_hidden: Option<f64>,
    /// Attraction range a_F0 [m].
    pub a_f0: Option<f64>,
    /// Effective modulus E* [Pa].
    pub e_star: Option<f64>,
    /// Work of adhesion W [J], as one estimate among others (their median is used).
    pub w: Option<f64>,
    /// Work of adhesion w_adh [J/m²] of the JKR law, from the pull-off force.
    pub w_adh: Option<f64>,
    /// Work of adhesion W [J] fixed directly (a critical velocity, eq. 5): overrides `w`.
    pub w_exact: Option<f64>,
    /// Starting nuisance values [SI], in coordinate order (contact offset first).
    pub nuisance: Vec<f64>,
    /// Data position of the retract's range edge [m], where visible.
    pub edge: Option<f64>,
    /// Per lateral record: its load, friction and stick slope (`fit::guess` turns them into
    /// starts of µ, G_eff and k_lat).
    pub lateral: Vec<LateralClue>,
}

/// The derivative of every fitted value with respect to one nuisance that enters linearly
/// (its Jacobian column in closed form, before scaling).
#[derive(Clone, Debug, PartialEq)]
pub(crate) struct LinearColumn {
    /// Which nuisance coordinate (0-based within the experiment).
    pub nuisance: usize,
    /// ∂value/∂nuisance [data unit per SI unit] of each fitted value.
    pub derivative: Vec<f64>,
}

/// The descriptive columns of one point in the `--curves` CSV.
#[derive(Clone, Debug, PartialEq)]
pub(crate) struct PointColumns {
    /// Segment or component (`approach`, `f_n`, an observable's name, or empty).
    pub segment: String,
    /// Abscissa (data overlap [m], sample time [s]) or empty.
    pub x: String,
    /// Unit of `x`.
    pub x_unit: &'static str,
    /// Model overlap h − c [m] of curves, else empty.
    pub overlap: String,
    /// Unit of data and model.
    pub unit: &'static str,
}

/// One kind of experiment. Defaults fit a kind without nuisance parameters, fitting every
/// value, with nothing to say about the starting point.
pub(crate) trait Measurement {
    /// The kind's name in reports: `force_curve`, `critical_velocity`, `impact`, `history`.
    fn kind_name(&self) -> &'static str;

    /// Checks the data are usable; the reason otherwise.
    fn check(&self) -> std::result::Result<(), String>;

    /// Checks the data are physically plausible for the fixed parameters `base` [SI] (e.g. a
    /// curve's units against the probe radius and the elastic scale); the reason otherwise.
    fn plausible(&self, _base: &Params<f64>) -> std::result::Result<(), String> {
        Ok(())
    }

    /// Measured values and their weights; `w` is sqrt of the experiment's weight.
    fn values(&self, w: f64) -> Values;

    /// Indices of the values that enter the fit (default: all `n`).
    fn selected(&self, _name: &str, _noise: Option<f64>, n: usize) -> Result<Vec<usize>> {
        Ok((0..n).collect())
    }

    /// Number of nuisance coordinates.
    fn nuisance_count(&self) -> usize {
        0
    }

    /// How many of the nuisance coordinates (the first ones) need dual directions; the rest
    /// enter linearly ([`Measurement::linear_columns`]).
    fn dual_nuisance(&self) -> usize {
        0
    }

    /// Closed-form Jacobian columns of the linear nuisances, for the values `index`.
    fn linear_columns(&self, _index: &[usize]) -> Vec<LinearColumn> {
        Vec::new()
    }

    /// Predictions in data units, generic over the scalar; `nuis` are the scaled nuisance
    /// coordinates [SI] (a curve's range edge first).
    fn predict<T: Real>(
        &self,
        ctx: &Context<'_>,
        p: &Params<T>,
        nuis: &[T],
        out: &mut Vec<T>,
    ) -> Result<()>;

    /// The first `n` values of [`Measurement::predict`], for a fit whose range ends there.
    /// The default predicts every value and drops the rest; a kind whose values depend on the
    /// ones before them only (a curve's path) stops at `n`.
    fn predict_first<T: Real>(
        &self,
        ctx: &Context<'_>,
        p: &Params<T>,
        nuis: &[T],
        n: usize,
        out: &mut Vec<T>,
    ) -> Result<()> {
        let start = out.len();
        self.predict(ctx, p, nuis, out)?;
        out.truncate(start + n);
        Ok(())
    }

    /// Whether the cost jumps where a value crosses a cut-off of the model (a curve's range
    /// edge): the search then starts with a robust pass.
    fn has_walls(&self) -> bool {
        false
    }

    /// The box `(lo, hi)` of the first nuisance coordinate `u` (scale `scale`) whose faces are
    /// walls of the cost, if it has any.
    fn walls(&self, _u: f64, _scale: f64) -> Option<(f64, f64)> {
        None
    }

    /// A new model position [m] of the range edge that moves the worst point across it, from
    /// the fitted `residuals` of the `selected` values, the contact offset `contact` [m] and
    /// `a_f0` [m].
    fn edge_move(
        &self,
        _residuals: &[f64],
        _selected: &[usize],
        _contact: f64,
        _a_f0: f64,
    ) -> Option<f64> {
        None
    }

    /// What the data say about the start, given the noise `noise` [data unit] and the fixed
    /// base parameters.
    fn clues(&self, _noise: f64, _base: &Params<f64>) -> Clues {
        Clues::default()
    }

    /// Output columns of value `i`, given the nuisance values [SI] at the solution.
    fn columns(&self, i: usize, nuisance: &[f64]) -> PointColumns;

    /// Unit of the RMS of the residuals in reports.
    fn rms_unit(&self) -> &'static str;

    /// Whether the report's residuals are in units of σ (values of mixed units); those have no
    /// R².
    fn residuals_in_sigma(&self) -> bool {
        false
    }

    /// Whether the data carry tangential information (G_eff, µ).
    fn tangential(&self) -> bool {
        false
    }

    /// Whether the first nuisance coordinate is a curve's range edge e, whose value is the
    /// contact offset c = e + a_F0 (`Objective::nuisance_values`).
    fn edge_first(&self) -> bool {
        false
    }

    /// Whether the data fix only the work of adhesion W (no shape of a force law).
    fn only_work_of_adhesion(&self) -> bool {
        false
    }

    /// Whether the uncertainty is estimated from the data rather than given.
    fn noise_estimated(&self) -> bool {
        false
    }

    /// The report of the nuisance `values` [SI] with their standard errors, the noise
    /// [data unit], how it was estimated (`None`: given) and the factor the standard errors
    /// were multiplied by for its autocorrelation, for kinds that have nuisances; `start`: the
    /// contact point [m, data coordinates] the fit started from where the search knows it (a
    /// force curve's estimate is then not made again).
    fn nuisance_report(
        &self,
        _values: &[f64],
        _std_errors: Vec<Option<f64>>,
        _noise: f64,
        _estimate: Option<&NoiseEstimate>,
        _start: Option<f64>,
    ) -> Option<Nuisance> {
        None
    }
}

/// Nuisance parameters of one force curve [SI].
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Nuisance {
    /// Contact point in data coordinates [m]: the model overlap is h_data − contact_offset.
    pub contact_offset: f64,
    /// Force baseline offset [N] added to the model (fitted, or held: `baseline`).
    pub force_offset: f64,
    /// `fixed` where the force offset (and the slope) was held at the baseline region's
    /// mean or line (`--baseline fixed`); absent where it was fitted.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub baseline: Option<&'static str>,
    /// The contact-point weighting distance d [m] the residuals were weighed with
    /// (`--weight-cp`: min(|h − c|/d, 1) around the fitted contact point); absent without.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub weight_cp_m: Option<f64>,
    /// The median windows [points] the height of the approach and the retract was smoothed
    /// with before the fit (`--smooth-height`, nanite's `smooth_height`); absent without.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub smooth_height: Option<HeightSmoothing>,
    /// Baseline slope [N/m] (model force + slope · h_data), where fitted.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub baseline_slope: Option<f64>,
    /// Extra force offset [N] of the retract segment, where fitted.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub retract_offset: Option<f64>,
    /// Standard errors [SI] of the above, keyed by the same names in the same order
    /// (`contact_offset`, `force_offset`, then `baseline_slope` and `retract_offset` where
    /// fitted); `null` where undetermined.
    #[serde(serialize_with = "ordered")]
    pub std_errors: Vec<(String, Option<f64>)>,
    /// Force noise σ [N] used to weigh the curve (given, or estimated from the data).
    pub noise: f64,
    /// How `noise` was found: `baseline` (robust standard deviation of the detrended
    /// baseline), `second_differences` (the baseline was too short) or `given` (`--noise`).
    pub noise_method: NoiseMethod,
    /// Autocorrelation [1] of the baseline's noise at lags 1, 2, … points; `null` where σ is
    /// given or came from second differences.
    pub noise_autocorrelation: Option<Vec<f64>>,
    /// Number of baseline points σ and the autocorrelation were estimated from (0 where
    /// given or from second differences).
    pub noise_points: usize,
    /// Bandwidth [points] of the Newey–West estimate of the noise's long-run variance
    /// (lags below it enter); 0 where σ is given or came from second differences.
    pub noise_bandwidth: f64,
    /// The factor [1] the standard errors of the fit were multiplied by for this curve's
    /// correlated noise: the square root of the long-run variance ratio of its baseline noise
    /// ([`NoiseEstimate::variance_inflation`], Newey–West, at least 1); 1 where σ is given or
    /// came from second differences. In a joint fit of several curves each curve's rows carry
    /// their own factor (a sandwich covariance, `fit::covariance`), so a parameter's error
    /// grows by a mean of the factors weighted by what each curve says about it.
    ///
    /// [`NoiseEstimate::variance_inflation`]: adhfit_afm::afm::NoiseEstimate::variance_inflation
    pub std_error_inflation: f64,
    /// The fitted contact point in tip coordinates, against its estimate.
    pub contact_point: ContactPoint,
    /// Maximum indentation [m]: the largest overlap of the approach past the fitted contact
    /// point (of the retract for a curve without an approach).
    pub max_indentation_m: f64,
    /// Maximum indentation [m] of the retract past the fitted contact point, where the
    /// retract is fitted (it differs from the approach's where the tip position carries the
    /// deflection, F/k, of a hysteretic or adhesive contact).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub max_indentation_retract_m: Option<f64>,
    /// Pull-off force [N]: the fitted baseline minus the lowest retract force (the adhesion
    /// the retract shows); `null` for an approach-only curve.
    pub pull_off_n: Option<f64>,
}

impl Nuisance {
    /// The deepest indentation [m] past the fitted contact point over the fitted segments:
    /// the larger of the approach's and the retract's.
    pub fn deepest_indentation_m(&self) -> f64 {
        (self.max_indentation_retract_m)
            .map_or(self.max_indentation_m, |r| r.max(self.max_indentation_m))
    }

    /// The values [SI] in coordinate order, as `std_errors` names them: contact offset, force
    /// offset (where fitted), then the slope and retract offset where fitted.
    pub fn values(&self) -> Vec<f64> {
        let mut v = vec![self.contact_offset];
        if self.baseline.is_none() {
            v.push(self.force_offset);
            v.extend(self.baseline_slope);
        }
        v.extend(self.retract_offset);
        v
    }
}

/// What a record's data say about the start (`fit::guess` combines them over experiments).
#[derive(Clone, Copy, Debug, PartialEq)]
pub(crate) struct LateralClue {
    /// The record's normal load set point [N].
    pub load: f64,
    /// Whether the record sits on the loading branch by its place in the contact (the first
    /// record, or a load above every earlier one).
    pub loading: bool,
    /// Half the loop's height [N] (the friction force it shows).
    pub friction: f64,
    /// The loop's stick slope k_eff [N/m], where it shows one.
    pub stick_slope: Option<f64>,
    /// The record's own lever stiffness [N/m], where its file gives one.
    pub k_lat: Option<f64>,
}
