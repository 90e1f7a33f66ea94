//! How good a fit is: the covariance at the solution (`covariance`), values with errors
//! and how well each experiment is matched (`estimates`, `fits`), the Tabor regime
//! (`tabor`), the quality rating (`quality`), the modulus against depth (`stability`,
//! `depth_profile`), the checks (`checks`) and the verdict they decide (`verdict`).

mod checks;
mod covariance;
mod depth_profile;
mod estimates;
mod evidence;
mod fits;
mod quality;
mod stability;
mod tabor;
mod verdict;

// The face: what users outside this module need.
pub(crate) use checks::findings;
pub(crate) use covariance::analyse_conditional;
pub(crate) use covariance::Analysis;
pub use depth_profile::DepthWindow;
pub(crate) use depth_profile::{chi2_survival, depth_profile, homogeneity, DEPTH_LEVEL};
pub use estimates::Estimate;
pub(crate) use estimates::{correlation, derived, parameter_estimates, std_error};
pub(crate) use evidence::Evidence;
pub(crate) use fits::experiment_fits;
pub use fits::ExperimentFit;
pub(crate) use quality::curve_quality;
pub(crate) use quality::rating;
pub use quality::QualityTerms;
pub(crate) use stability::depth_stability;
pub use stability::DepthStability;
pub use tabor::tabor;
pub use tabor::Regime;
pub use tabor::Tabor;
pub(crate) use verdict::judge;
pub use verdict::Verdict;
