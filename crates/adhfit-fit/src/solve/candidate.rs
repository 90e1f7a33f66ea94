//! What the search hands to the report: the best point found ([`Candidate`]) with the start it
//! came from and the work it took ([`Search`]).

use crate::objective::Rows;
use crate::quantity::Quantity;
use serde::Serialize;

/// The best point a run (or a series of runs) reached.
#[derive(Clone, Debug, PartialEq)]
pub(crate) struct Candidate {
    /// Cost ½ Σ r² of the solver's residuals (the least-squares pass: plain residuals).
    pub cost: f64,
    /// Coordinates of the point.
    pub u: Vec<f64>,
    /// Why the run that reached it stopped.
    pub reason: String,
    /// Whether that run met a convergence test.
    pub converged: bool,
    /// Iterations left of the per-start limit of the start it came from (for the edge moves
    /// that continue from it).
    pub iterations_left: u64,
}

/// What the search found, and the work it took.
#[derive(Clone, Debug)]
pub(crate) struct Search {
    /// The lowest-cost point.
    pub best: Candidate,
    /// The coordinates of the initial guess.
    pub u0: Vec<f64>,
    /// Iterations, evaluations and starts so far (wall time not yet set).
    pub work: FitWork,
    /// The free quantities that started from a stand-in value (`fit::starts::stand_ins`).
    pub stand_ins: Vec<Quantity>,
    /// The residuals and exact Jacobian at the best point where the search computed them
    /// there already (the report's covariance then reuses them).
    pub jacobian: Option<(Vec<f64>, Rows)>,
    /// Per experiment, the contact point [m, data coordinates] the guess started a force
    /// curve from (its contact-point estimate, or the user's start value); empty where the
    /// search made no guess (a refit from a given start). The report's contact point reuses
    /// it instead of estimating it again.
    pub estimates: Vec<Option<f64>>,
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
    /// The iteration limit per start (over its held-edge steps or robust pass, least squares
    /// and edge moves).
    pub max_iterations: u64,
}
