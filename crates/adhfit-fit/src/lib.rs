//! # adhfit-fit
//!
//! Calibration: free parameters, experiments (one file per kind), the least-squares objective
//! with exact dual-number Jacobians, the Levenberg–Marquardt solver on argmin, initial guesses,
//! the fitting strategy, the report with its covariance and warnings, and the plan that turns
//! files and settings into a fit.
#![deny(clippy::float_cmp)]
// Units are written in brackets ([N], [m]); they are not links.
#![allow(rustdoc::broken_intra_doc_links)]

mod assemble;
mod batch;
mod candidate;
mod covariance;
mod experiment;
mod experiment_file;
mod follow;
mod guess;
mod levenberg;
mod model;
mod objective;
mod options;
mod plan;
mod points;
mod problem;
mod quality;
mod quantity;
mod report;
mod rows;
mod select;
mod setup;
mod shard;
mod starts;
mod strategy;
mod tabor;
mod verdict;
mod warnings;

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

// The face: what users outside this module need.
pub use batch::CurveValues;
pub use batch::Progress;
pub use experiment::ContactPointMethod;
pub use experiment::CurveTarget;
pub use experiment::FitRange;
pub use experiment::History;
pub use experiment::RangeFrom;
pub use experiment::Segments;
pub use experiment::force_curve::NuisanceKind;
pub use follow::fitted_points;
pub use plan::CurveOptions;
pub use plan::LateralOptions;
pub use plan::is_contact_offset;
pub use points::write_points;
pub use report::readable;
pub use strategy::initial_coordinates;
pub use tabor::tabor;
