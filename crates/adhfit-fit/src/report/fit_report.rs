//! What a fit found and how well the data determine it: values with standard errors,
//! correlations, the condition number, per-experiment residuals, warnings and the work it
//! took, and the candidates of a model selection. Serialises to the `--output` JSON layout;
//! data only (the table is `report::table`). The numbers are computed in `report::assemble`
//! from the search and the judgement (`judge`).

use serde::Serialize;

use crate::experiment::Nuisance;
use crate::judge::Tabor;
use crate::judge::Verdict;
use crate::judge::{Estimate, ExperimentFit};
use crate::ordered::ordered;
use crate::solve::FitWork;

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

/// The name of the criterion in reports.
pub(crate) const CRITERION: &str = "bic";

/// One candidate model of an `auto` fit, as the report lists it.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct CandidateFit {
    /// The model: `hertz`, `dmt` or `ad`.
    pub model: String,
    /// Its free parameters.
    pub free: Vec<String>,
    /// Final cost ½ Σ r² (σ-normalised residuals).
    pub cost: f64,
    /// χ²_eff = Σ r_i²/λ_i: the residual sum of squares corrected for correlated noise.
    pub chi2: f64,
    /// Number of coordinates k (free parameters and nuisance).
    pub parameters: usize,
    /// Number of residuals n.
    pub points: usize,
    /// Effective number of independent residuals n_eff = Σ 1/λ_i.
    pub effective_points: f64,
    /// BIC = χ²_eff + k ln n_eff.
    pub bic: f64,
    /// BIC minus the smallest BIC of the eligible candidates (0 for the chosen one).
    pub delta_bic: Option<f64>,
    /// The candidate's verdict (`failed` candidates are not eligible).
    pub status: Verdict,
    /// Whether this candidate was chosen.
    pub chosen: bool,
    /// Why the candidate could not be fitted at all, if it could not.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub error: Option<String>,
    /// Why the candidate may not be chosen although it converged: its first `implausible`
    /// reason (`judge::checks`). Absent for a candidate that may be chosen.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub excluded: Option<String>,
    /// Whether the data determine every free parameter of the candidate (no reason
    /// `undetermined`, `rank_deficient`, `ran_away`, `at_bound`, `large_error` or
    /// `zero_start`). Not serialised; the choice prefers such candidates among the poor ones.
    #[serde(skip)]
    pub determined: bool,
}

/// The choice of an `auto` fit (the report's `model_selection`).
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct ModelSelection {
    /// The criterion: `bic` (see the module documentation).
    pub criterion: &'static str,
    /// The criterion as a formula.
    pub formula: &'static str,
    /// The chosen model.
    pub chosen: String,
    /// Every candidate, simplest first.
    pub candidates: Vec<CandidateFit>,
    /// The smallest cost among the other candidates that ran, over the chosen one's [1]:
    /// above 1 the chosen model fits better. For the friction limits AD1 and AD2 on
    /// lateral records (same parameters, so the BIC differs by χ² alone) this is the
    /// comparison itself: far above 1 the other limit is rejected; near 1 the data cannot
    /// tell them apart. `null` with a single candidate.
    pub cost_ratio: Option<f64>,
    /// The segments the chosen model was fitted on again for the report (`approach` when
    /// `hertz` is chosen and no `--segment` is given); absent where the report is the
    /// candidate's own fit.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub reported_on: Option<&'static str>,
}
