//! How good a fit is: the covariance at the solution (`covariance`), values with errors
//! and how well each experiment is matched (`estimates`, `fits`), the Tabor regime
//! (`tabor`), the quality rating (`quality`), the checks (`checks`) and the verdict they decide
//! (`verdict`).

pub(crate) mod checks;
pub(crate) mod covariance;
pub(crate) mod quality;
pub(crate) mod tabor;
pub(crate) mod verdict;
