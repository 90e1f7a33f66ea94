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
pub use batch::{CurveValues, Progress};
pub use experiment::force_curve::NuisanceKind;
pub use experiment::{ContactPointMethod, CurveTarget, FitRange, History, RangeFrom, Segments};
pub use follow::fitted_points;
pub use plan::{is_contact_offset, CurveOptions, LateralOptions};
pub use points::write_points;
pub use report::readable;
pub use strategy::initial_coordinates;
pub use tabor::tabor;

// Types that appear in the face (fields, arguments, results), so users can name them.
pub use experiment::contact::ContactPointSource;
pub use experiment::contact::ContactSettings;
pub use experiment::lateral::LateralFit;
pub use experiment::lateral::LateralTarget;
pub use experiment::lateral::RecordFit;
pub use experiment::measurement::Context;
pub use quality::QualityTerms;
pub use report::ContactPoint;
pub use report::Estimate;
pub use report::ExperimentFit;
pub use report::FitWork;
pub use report::Nuisance;
pub use rows::Rows;
pub use select::CandidateFit;
pub use select::ModelSelection;
pub use setup::Parts;
pub use tabor::Regime;
pub use tabor::Tabor;
