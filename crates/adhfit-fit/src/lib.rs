//! # adhfit-fit
//!
//! Calibration: free parameters, experiments (one file per kind), the least-squares objective
//! with exact dual-number Jacobians, the Levenberg–Marquardt solver on argmin, initial guesses,
//! the fitting strategy, the report with its covariance and warnings, and the plan that turns
//! files and settings into a fit.
#![deny(clippy::float_cmp)]
// Units are written in brackets ([N], [m]); they are not links.
#![allow(rustdoc::broken_intra_doc_links)]

pub mod assemble;
pub mod batch;
pub mod candidate;
pub mod covariance;
pub mod experiment;
pub mod experiment_file;
pub mod follow;
pub mod guess;
pub mod levenberg;
pub mod model;
pub mod objective;
pub mod options;
pub mod plan;
pub mod points;
pub mod problem;
pub mod quality;
pub mod quantity;
pub mod report;
pub mod rows;
pub mod select;
pub mod setup;
pub mod shard;
pub mod starts;
pub mod strategy;
pub mod tabor;
pub mod verdict;
pub mod warnings;

pub use batch::{fit_batch, fit_batch_shard, fit_row, BatchRow, Status};
pub use experiment::{Experiment, Kind, Measured, Observable};
pub use experiment_file::FileExperiments;
pub use model::FitModel;
pub use objective::Objective;
pub use plan::{FitPlan, Prepared};
pub use quantity::{Bound, Bounds, Free, ParameterSet, Quantity};
pub use report::FitReport;
pub use select::{fit_curves, Fitted};
pub use setup::Setup;
pub use shard::Shard;
pub use strategy::{fit, FitOptions};
pub use verdict::Verdict;
