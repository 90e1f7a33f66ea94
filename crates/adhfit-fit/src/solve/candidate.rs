//! What the search hands to the report: the best point found ([`Candidate`]) with the start it
//! came from and the work it took ([`Search`]).

use crate::quantity::Quantity;
use crate::report::fit_report::FitWork;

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
}
