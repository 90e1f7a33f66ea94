//! What a fit found and how well the data determine it: values with standard errors,
//! correlations, the condition number, per-experiment residuals, warnings and the work it
//! took. Serialises to the `--output` JSON layout and prints as a terminal table. The numbers
//! are computed in `fit::assemble` (covariance in `fit::covariance`, warnings in
//! `fit::warnings`).

use std::fmt::Write as _;

use serde::ser::{SerializeMap, Serializer};
use serde::Serialize;

use crate::experiment::contact::{ContactPointSource, RangeFrom};
use crate::experiment::LateralFit;
use crate::judge::quality::QualityTerms;
use crate::quantity::Bound;
use crate::run::select::ModelSelection;
use crate::judge::tabor::Tabor;
use crate::judge::verdict::Verdict;
use adhfit_afm::afm::NoiseMethod;

/// One fitted parameter [SI].
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Estimate {
    /// Fitted value.
    pub value: f64,
    /// Standard error; `None` where the data do not determine it or the value is at a bound
    /// (the other parameters' errors are then conditional on it).
    pub std_error: Option<f64>,
    /// Value at the start of the fit.
    pub initial: f64,
    /// SI unit.
    pub unit: &'static str,
    /// The bound (`"lower"` or `"upper"`) the value ended at; `null` inside its bounds or
    /// without bounds.
    pub at_bound: Option<Bound>,
}

/// Nuisance parameters of one force curve [SI].
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Nuisance {
    /// Contact point in data coordinates [m]: the model overlap is h_data − contact_offset.
    pub contact_offset: f64,
    /// Force baseline offset [N] added to the model.
    pub force_offset: f64,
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
    /// Maximum indentation [m]: the largest overlap past the fitted contact point.
    pub max_indentation_m: f64,
    /// Pull-off force [N]: the fitted baseline minus the lowest retract force (the adhesion
    /// the retract shows); `null` for an approach-only curve.
    pub pull_off_n: Option<f64>,
}

/// A curve's contact point in the file's tip coordinates (the tip position the file gives,
/// JPK/afmformats "tip position" = height + F/k, nanite's convention; for curves given as
/// overlaps, and in memory, tip = −h_data), fitted and estimated.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct ContactPoint {
    /// The fitted contact point [m], tip coordinates (the `contact_offset` converted).
    pub tip_position_m: f64,
    /// Its standard error [m]; `null` where undetermined.
    pub std_error_m: Option<f64>,
    /// Where the estimate came from: `deviation`, `gradient`, `piecewise` (the
    /// `--contact-point` method) or `given` (`--initial contact_offset=`).
    pub method: ContactPointSource,
    /// The estimate [m], tip coordinates: the start of the contact offset.
    pub estimate_tip_position_m: f64,
    /// Fitted − estimate [m], tip coordinates.
    pub shift_m: f64,
    /// What the fitting range was measured from: `estimate` or `fitted`.
    pub range_from: RangeFrom,
    /// The fits run [1]: 1 where the range was chosen once; with `range_from = fitted` one
    /// more for each time the range chosen from the fitted contact point and baseline
    /// differed from the last (at most `fit::follow::MAX_ROUNDS`).
    pub range_rounds: usize,
    /// The indices of the points the last fit used, where the range followed the fitted
    /// contact point; `None`: the objective's selection. Not serialised.
    #[serde(skip)]
    pub fitted_points: Option<Vec<usize>>,
}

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
}

/// The work a fit took: optimiser iterations, residual and Jacobian evaluations, starts and
/// wall time (the report's `effort`).
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct FitWork {
    /// Levenberg–Marquardt iterations, summed over all passes and starts.
    pub iterations: u64,
    /// Residual (cost) evaluations, f64.
    pub cost_evaluations: u64,
    /// Jacobian evaluations (dual numbers).
    pub gradient_evaluations: u64,
    /// Wall time [s].
    pub wall_time_s: f64,
    /// Number of starting points tried.
    pub starts: usize,
    /// The iteration limit per start (over its robust pass, least squares and edge moves).
    pub max_iterations: u64,
}

/// The result of a fit (the `--output` JSON).
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct FitReport {
    /// Whether the optimiser met a convergence test.
    pub converged: bool,
    /// Why it stopped.
    pub reason: String,
    /// The verdict: `good`, `poor` (converged, but the data do not support the fit) or
    /// `failed` (not converged); which checks decide it is in `fit::verdict`.
    pub status: Verdict,
    /// Why the verdict is not `good`: one string per reason, opening with the check's name
    /// (`at_bound: …`, `misfit: …`, `not_converged: …`) and giving the numbers; each is also
    /// among the `warnings`. Empty for a good fit.
    pub reasons: Vec<String>,
    /// Free parameters, in order.
    pub free: Vec<String>,
    /// Fitted free parameters by name.
    #[serde(serialize_with = "ordered")]
    pub parameters: Vec<(String, Estimate)>,
    /// Dependent quantities (k_H when W is free and vice versa, E* when E is free and vice
    /// versa), with propagated errors.
    #[serde(serialize_with = "ordered")]
    pub derived: Vec<(String, Estimate)>,
    /// Nuisance parameters per force curve, by name.
    #[serde(serialize_with = "ordered")]
    pub nuisance: Vec<(String, Nuisance)>,
    /// Correlation matrix of the free parameters (order of `free`).
    pub correlation: Vec<Vec<f64>>,
    /// Condition number of the Jacobian with unit-norm columns (free and nuisance); its square
    /// is that of JᵀJ. Above about 1e6 some combination of the coordinates is poorly
    /// determined; above 1e8 the report warns that the standard errors are unreliable.
    pub condition_number: f64,
    /// Identifiability and quality warnings; empty on a well-posed, good fit.
    pub warnings: Vec<String>,
    /// Per experiment.
    pub experiments: Vec<ExperimentFit>,
    /// The work it took.
    pub effort: FitWork,
    /// The model used: `hertz`, `dmt`, `ad`, or a preset `AnD`, `AD1`, `AD2` (for `auto`, the
    /// chosen one).
    pub model: String,
    /// For `--model auto`: every candidate with its cost and criterion, and the choice
    /// (`fit::select`); absent otherwise.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub model_selection: Option<ModelSelection>,
    /// The Tabor parameter of the fitted adhesion (`fit::tabor`), when the model has
    /// attraction and an adhesion parameter is free; absent otherwise.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub tabor: Option<Tabor>,
    /// Final cost ½ Σ r² (weighted, σ-normalised residuals).
    pub cost: f64,
    /// Residual variance s² = Σ r² / (n − p) that scales the covariance.
    pub residual_variance: Option<f64>,
    /// Degrees of freedom n − p.
    pub dof: i64,
    /// Optimiser coordinates of the solution (see [`Objective`]); not serialised.
    #[serde(skip)]
    pub solution: Vec<f64>,
}

impl Nuisance {
    /// The values [SI] in coordinate order, as `std_errors` names them: contact offset, force
    /// offset, then the slope and retract offset where fitted.
    pub fn values(&self) -> Vec<f64> {
        let mut v = vec![self.contact_offset, self.force_offset];
        v.extend(self.baseline_slope);
        v.extend(self.retract_offset);
        v
    }
}

fn ordered<S: Serializer, V: Serialize>(v: &[(String, V)], s: S) -> Result<S::Ok, S::Error> {
    let mut m = s.serialize_map(Some(v.len()))?;
    for (k, x) in v {
        m.serialize_entry(k, x)?;
    }
    m.end()
}

/// Where a curve's noise came from, for the table: the method, the baseline's lag-1
/// autocorrelation and the factor on the standard errors.
fn noise_origin(n: &Nuisance) -> String {
    match &n.noise_autocorrelation {
        Some(a) => format!(
            "{}, {} points, lag-1 autocorrelation {:.3}: standard errors ×{:.3} (Newey–West, \
             {:.0} lags)",
            n.noise_method.name(),
            n.noise_points,
            a.first().copied().unwrap_or(f64::NAN),
            n.std_error_inflation,
            n.noise_bandwidth
        ),
        None if n.noise_method == NoiseMethod::SecondDifferences => {
            "second differences: baseline too short, no autocorrelation".to_string()
        }
        None => n.noise_method.name().to_string(),
    }
}

/// `value ± std_error unit` in the SI prefix that reads the value 1 to 999 (`291.82 ± 0.41
/// Pa`, `38.64 ± 0.02 GPa`, `51.4731 µm ± 1.98 nm`), with the digits the error supports
/// (two significant digits of the error; four of the value without one). Dimensionless
/// values (`-`) keep their unit-free form.
pub fn readable(value: f64, std_error: Option<f64>, unit: &str) -> String {
    use adhfit_core::si::{prefix_for, sig, VALUE_PREFIXES};
    if unit == "-" || unit.is_empty() || !value.is_finite() {
        return match std_error {
            Some(e) => format!("{} ± {}", sig(value, 4), sig(e, 2)),
            None => sig(value, 4),
        };
    }
    let p = prefix_for(value, &VALUE_PREFIXES);
    let (v, unit) = (value / p.factor, format!("{}{unit}", p.symbol));
    match std_error.filter(|e| e.is_finite() && *e > 0.0) {
        Some(e) => {
            let e = e / p.factor;
            // Decimals down to the error's second significant digit.
            let decimals = (1 - e.log10().floor() as i32).clamp(0, 12) as usize;
            format!("{v:.decimals$} ± {e:.decimals$} {unit}")
        }
        None => format!("{} {unit}", sig(v, 4)),
    }
}

fn fmt_se(e: &Estimate) -> String {
    match (e.at_bound, e.std_error) {
        (Some(Bound::Lower), _) => "at lower bound".into(),
        (Some(Bound::Upper), _) => "at upper bound".into(),
        (None, Some(s)) => format!("{s:.4e}"),
        (None, None) => "undetermined".into(),
    }
}

impl FitReport {
    /// A readable table for the terminal.
    pub fn table(&self) -> String {
        let mut s = String::new();
        let _ = writeln!(
            s,
            "fit ({}): {} — {}",
            self.model,
            if self.converged {
                "converged"
            } else {
                "NOT converged"
            },
            self.reason
        );
        if let Some(sel) = &self.model_selection {
            let _ = writeln!(
                s,
                "model selection ({}: χ²_eff + k ln n_eff, smallest wins):",
                sel.criterion.to_uppercase()
            );
            for c in &sel.candidates {
                let d = c
                    .delta_bic
                    .map_or("not eligible".into(), |d| format!("ΔBIC {d:.1}"));
                let _ = writeln!(
                    s,
                    "  {:<6} {:<28} χ²_eff {:>12.4e}  k {:>3}  BIC {:>12.4e}  {d}, {}{}",
                    c.model,
                    c.free.join(","),
                    c.chi2,
                    c.parameters,
                    c.bic,
                    c.status.name(),
                    if c.chosen { "  ← chosen" } else { "" }
                );
            }
            if let Some(r) = sel.cost_ratio {
                let _ = writeln!(s, "  cost ratio (next best / chosen): {r:.4e}");
            }
        }
        let _ = writeln!(
            s,
            "{:<8} {:>13} {:>13} {:>8} {:>13}  unit",
            "param", "value", "std error", "rel", "initial"
        );
        for (name, e) in self.parameters.iter().chain(&self.derived) {
            let rel = e.std_error.map_or("-".to_string(), |x| {
                format!("{:.2}%", 100.0 * x / e.value.abs())
            });
            let _ = writeln!(
                s,
                "{name:<8} {:>13.6e} {:>13} {rel:>8} {:>13.6e}  {}",
                e.value,
                fmt_se(e),
                e.initial,
                e.unit
            );
        }
        let values: Vec<String> = (self.parameters.iter().chain(&self.derived))
            .map(|(name, e)| format!("{name} = {}", readable(e.value, e.std_error, e.unit)))
            .collect();
        let _ = writeln!(s, "  {}", values.join("; "));
        for (name, n) in &self.nuisance {
            let _ = writeln!(
                s,
                "curve {name}: contact offset {:.4e} m, force offset {:.4e} N{}, noise {:.3e} N \
                 ({})",
                n.contact_offset,
                n.force_offset,
                n.baseline_slope
                    .map_or(String::new(), |b| format!(", slope {b:.4e} N/m"))
                    + &n.retract_offset
                        .map_or(String::new(), |r| format!(", retract offset {r:.4e} N")),
                n.noise,
                noise_origin(n)
            );
            let cp = &n.contact_point;
            let rounds = match cp.range_from {
                RangeFrom::Estimate => "the range from the estimate".to_string(),
                RangeFrom::Fitted => format!(
                    "the range from the fitted contact point ({} fit{})",
                    cp.range_rounds,
                    if cp.range_rounds == 1 { "" } else { "s" }
                ),
            };
            let _ = writeln!(
                s,
                "  contact point (tip position) {:.4e} m{}, estimate {:.4e} m ({}), shift {:+.4e} \
                 m; {rounds}",
                cp.tip_position_m,
                cp.std_error_m
                    .map_or(String::new(), |e| format!(" ± {e:.2e}")),
                cp.estimate_tip_position_m,
                cp.method.name(),
                cp.shift_m,
            );
            let _ = writeln!(
                s,
                "  contact point {}, maximum indentation {}, pull-off force {}",
                readable(cp.tip_position_m, cp.std_error_m, "m"),
                readable(n.max_indentation_m, None, "m"),
                n.pull_off_n
                    .map_or("- (no retract)".into(), |f| readable(f, None, "N")),
            );
        }
        let _ = writeln!(
            s,
            "{:<40} {:>6} {:>12} {:>10}",
            "experiment", "points", "rms", "R²"
        );
        for e in &self.experiments {
            let _ = writeln!(
                s,
                "{:<40} {:>6} {:>12.4e} {:>10}  {}",
                e.name,
                e.points,
                e.rms,
                e.r2.map_or("-".into(), |r| format!("{r:.6}")),
                e.rms_unit
            );
            for r in e.lateral.iter().flat_map(|l| &l.records) {
                let _ = writeln!(
                    s,
                    "  record {:<6} F_N {:>9} {:<9} F_c {:>9} (loop {:>9})  k_eff {:>10}  \
                     slips {:>3.0} %",
                    r.record,
                    readable(r.load_n, None, "N"),
                    r.branch,
                    readable(r.friction_n, None, "N"),
                    readable(r.measured_friction_n, None, "N"),
                    readable(r.stick_slope_n_m, None, "N/m"),
                    100.0 * r.slip_fraction
                );
            }
        }
        if self.correlation.len() > 1 {
            let _ = writeln!(s, "correlation:");
            for (name, row) in self.free.iter().zip(&self.correlation) {
                let cells: Vec<String> = row.iter().map(|r| format!("{r:>7.3}")).collect();
                let _ = writeln!(s, "  {name:<8} {}", cells.join(" "));
            }
        }
        let _ = writeln!(
            s,
            "condition number {:.3e}; cost {:.6e}; {} iterations, {} cost and {} Jacobian \
             evaluations, {} start(s) (limit {} iterations each), {:.3} s",
            self.condition_number,
            self.cost,
            self.effort.iterations,
            self.effort.cost_evaluations,
            self.effort.gradient_evaluations,
            self.effort.starts,
            self.effort.max_iterations,
            self.effort.wall_time_s
        );
        if let Some(t) = &self.tabor {
            let _ = writeln!(
                s,
                "Tabor parameter {:.3} ({}{}): W_a = {:.3e} J/m², z0 = {:.3e} m ({})",
                t.value,
                match t.regime {
                    crate::judge::tabor::Regime::Dmt => "DMT regime",
                    crate::judge::tabor::Regime::Transition => "DMT–JKR transition",
                    crate::judge::tabor::Regime::Jkr => "JKR regime: this model does not hold",
                },
                if t.determined { "" } else { "; not determined" },
                t.work_of_adhesion_j_m2,
                t.z0_m,
                t.mapping
            );
        }
        for w in &self.warnings {
            let _ = writeln!(s, "warning: {w}");
        }
        let _ = writeln!(s, "{}", self.verdict_line());
        s
    }

    /// The verdict and its reasons on one line: `verdict: good`, or `verdict: poor (2
    /// reasons: at_bound, misfit)`.
    pub fn verdict_line(&self) -> String {
        if self.reasons.is_empty() {
            return format!("verdict: {}", self.status.name());
        }
        let names: Vec<&str> = (self.reasons.iter())
            .map(|r| r.split_once(':').map_or(r.as_str(), |(n, _)| n))
            .collect();
        format!(
            "verdict: {} ({} reason{}: {})",
            self.status.name(),
            names.len(),
            if names.len() == 1 { "" } else { "s" },
            names.join(", ")
        )
    }
}

#[cfg(test)]
mod tests {
    use super::readable;

    #[test]
    fn values_read_in_their_prefix_with_the_digits_their_error_supports() {
        assert_eq!(readable(291.82002, Some(0.40729), "Pa"), "291.82 ± 0.41 Pa");
        assert_eq!(
            readable(3.8644e10, Some(2.16e7), "Pa"),
            "38.644 ± 0.022 GPa"
        );
        assert_eq!(readable(2.5e3, Some(120.0), "Pa"), "2.50 ± 0.12 kPa");
        assert_eq!(readable(4.941e-9, None, "N"), "4.941 nN");
        assert_eq!(readable(290.9, Some(9.5), "-"), "290.9 ± 9.5");
    }
}
