//! adhfit: simulate and calibrate the adhesive–dissipative contact model.
#![warn(missing_docs)]
#![deny(clippy::float_cmp)]

pub mod contact;
pub mod dynamics;
pub mod error;
pub mod event;
pub mod integrator;
pub mod method;
pub mod model;
pub mod params;
pub mod real;
pub mod scene;
pub mod state;

#[cfg(test)]
pub(crate) mod testutil;

pub use error::{Error, Result};
pub use real::Real;
pub mod critical;
pub mod report;
pub mod scenario;
pub mod simulate;
pub mod summary;
pub mod trace;
