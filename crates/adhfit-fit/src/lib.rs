//! # adhfit-fit
//!
//! Calibration: free parameters, experiments (one file per kind), the least-squares objective
//! with exact dual-number Jacobians, the Levenberg–Marquardt solver on argmin, initial guesses,
//! the fitting strategy, the report with its covariance and warnings, and the plan that turns
//! files and settings into a fit.
#![deny(clippy::float_cmp)]
// Units are written in brackets ([N], [m]); they are not links.
#![allow(rustdoc::broken_intra_doc_links)]

mod experiment;
mod judge;
mod model;
mod objective;
mod options;
mod quantity;
mod report;
mod run;
mod solve;

pub use run::batch::{fit_batch, fit_batch_shard, fit_row, BatchRow, Status};
pub use experiment::{Experiment, Kind, Measured, Observable};
pub use run::experiments::FileExperiments;
pub use model::FitModel;
pub use objective::least_squares::Objective;
pub use run::plan::{FitPlan, Prepared};
pub use quantity::{Bound, Bounds, Free, ParameterSet, Quantity};
pub use report::fit_report::FitReport;
pub use run::select::{fit_curves, Fitted};
pub use objective::setup::Setup;
pub use run::shard::Shard;
pub use solve::search::{fit, FitOptions};
pub use judge::verdict::Verdict;

// The face: what users outside this module need.
pub use run::batch::{CurveValues, Progress};
pub use experiment::force_curve::NuisanceKind;
pub use experiment::{ContactPointMethod, CurveTarget, FitRange, History, RangeFrom, Segments};
pub use run::follow::fitted_points;
pub use run::plan::{is_contact_offset, CurveOptions, LateralOptions};
pub use report::points::write_points;
pub use report::fit_report::readable;
pub use solve::search::initial_coordinates;
pub use judge::tabor::tabor;

// Types that appear in the face (fields, arguments, results), so users can name them.
pub use experiment::contact::ContactPointSource;
pub use experiment::contact::ContactSettings;
pub use experiment::lateral::LateralFit;
pub use experiment::lateral::LateralTarget;
pub use experiment::lateral::RecordFit;
pub use experiment::measurement::Context;
pub use judge::quality::QualityTerms;
pub use report::fit_report::ContactPoint;
pub use report::fit_report::Estimate;
pub use report::fit_report::ExperimentFit;
pub use report::fit_report::FitWork;
pub use report::fit_report::Nuisance;
pub use objective::rows::Rows;
pub use run::select::CandidateFit;
pub use run::select::ModelSelection;
pub use objective::setup::Parts;
pub use judge::tabor::Regime;
pub use judge::tabor::Tabor;
