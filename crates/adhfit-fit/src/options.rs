//! How to run a fit: iteration limit, starts, seed, starting values, verbosity, and how
//! strictly to read its verdict.

use crate::quantity::Quantity;

/// How to run a fit.
#[derive(Clone, Debug, PartialEq)]
pub struct FitOptions {
    /// Levenberg–Marquardt iterations per start, counted over all its passes (the first
    /// start's Gauss–Newton steps with the range edges held or the robust pass, least squares,
    /// and the edge moves that continue from the best start); default 200. A fit the limit
    /// stops is not converged.
    pub max_iterations: u64,
    /// Number of starts (default 1): the first from the data-derived guess; the others are
    /// the lowest-cost points of a scrambled Halton scan of `fit::starts::SCAN_PER_START`
    /// points per start over the box within a factor 3 of the guess in every free parameter.
    pub starts: usize,
    /// Seed of the multi-start perturbations.
    pub seed: u64,
    /// Starting values [SI] that override the guess.
    pub initial: Vec<(Quantity, f64)>,
    /// Starting nuisance values [SI] per experiment (a curve's contact offset, force offset,
    /// then slope and retract offset where fitted, as the report's `nuisance` gives them)
    /// that override the data-derived ones: another fit's solution, to continue from it. An
    /// experiment whose list is empty or of the wrong length keeps the guess.
    pub nuisance: Vec<Vec<f64>>,
    /// Print each iteration (cost, damping) to stderr through an argmin observer.
    pub verbose: bool,
    /// The stricter verdict (`--strict`): a misfit beyond the noise makes a fit poor, as it
    /// did before the verdicts said whether the values can be used (by default it is a
    /// warning with its size).
    pub strict: bool,
    /// Fit the modulus of each force curve in this many windows of its indentation depth
    /// (`--depth-profile N`, `judge::depth_profile`); `None`: no profile.
    pub depth_profile: Option<usize>,
}

impl Default for FitOptions {
    fn default() -> Self {
        FitOptions {
            max_iterations: 200,
            starts: 1,
            seed: 1,
            initial: Vec::new(),
            nuisance: Vec::new(),
            verbose: false,
            strict: false,
            depth_profile: None,
        }
    }
}
