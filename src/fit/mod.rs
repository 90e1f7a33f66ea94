//! Calibration: free parameters, experiments, the least-squares objective with exact dual-number
//! Jacobians, the Levenberg–Marquardt solver on argmin, initial guesses and the report.

pub mod calibrate;
pub mod experiment;
pub mod experiment_file;
pub mod guess;
pub mod levenberg;
pub mod objective;
pub mod points;
pub mod quantity;
pub mod report;

pub use calibrate::{fit, FitOptions};
pub use experiment::{Experiment, Kind, Measured, Observable};
pub use objective::Objective;
pub use quantity::{Bounds, Free, ParameterSet, Quantity};
pub use report::FitReport;
