//! What the checks read of a fit: a view of the report's numbers (lent by `report::assemble`,
//! so the judge does not depend on the report type).

use crate::experiment::Nuisance;
use crate::judge::estimates::Estimate;
use crate::judge::fits::ExperimentFit;
use crate::judge::tabor::Tabor;

/// The numbers of a fit the checks read (`judge::checks::findings`).
#[derive(Clone, Copy, Debug)]
pub(crate) struct Evidence<'a> {
    /// The free parameters' names, in coordinate order.
    pub free: &'a [String],
    /// Their estimates, in the same order.
    pub parameters: &'a [(String, Estimate)],
    /// The dependent quantities (W or k_H, E* or E) with their propagated errors.
    pub derived: &'a [(String, Estimate)],
    /// The optimiser coordinates of the solution.
    pub solution: &'a [f64],
    /// Their correlation matrix.
    pub correlation: &'a [Vec<f64>],
    /// How well each experiment is matched.
    pub experiments: &'a [ExperimentFit],
    /// Each force curve's nuisances, in experiment order.
    pub nuisance: &'a [(String, Nuisance)],
    /// Residual variance s², where n > p.
    pub residual_variance: Option<f64>,
    /// The Tabor parameter, where computed.
    pub tabor: Option<&'a Tabor>,
    /// Whether the optimiser met a convergence test.
    pub converged: bool,
    /// Why it stopped.
    pub reason: &'a str,
}
