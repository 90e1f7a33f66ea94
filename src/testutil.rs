//! Shared fixtures for unit tests.

use crate::params::Params;

/// The reference case of MODEL.md §6 as effective parameters.
pub fn reference_params() -> Params<f64> {
    Params::reference_case()
}
