//! Calibration: free parameters, experiments, the least-squares objective with exact dual-number
//! Jacobians, the Levenberg–Marquardt solver on argmin, initial guesses, the fitting strategy
//! and the report.

pub mod experiment;
pub mod guess;
pub mod levenberg;
pub mod objective;
pub mod points;
pub mod quantity;
pub mod report;
pub mod strategy;

pub use experiment::{Experiment, Kind, Measured, Observable};
pub use objective::Objective;
pub use quantity::{Bounds, Free, ParameterSet, Quantity};
pub use report::FitReport;
pub use strategy::{fit, FitOptions};
