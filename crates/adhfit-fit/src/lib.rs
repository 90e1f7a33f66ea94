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
mod export;
mod judge;
mod model;
mod objective;
mod options;
mod ordered;
mod quantity;
mod report;
mod run;
mod solve;

pub use experiment::{seeded, Experiment, Kind, Measured, Observable, SEEDED};
pub use export::{
    lammps_files, nearest_files, sample_files, Calibration, Engine, ExportMode, ExportedFile,
    Spread,
};
pub use judge::Verdict;
pub use model::FitModel;
pub use objective::Objective;
pub use objective::Setup;
pub use options::FitOptions;
pub use quantity::{Bound, Bounds, Free, ParameterSet, Quantity};
pub use report::FitReport;
pub use run::fit;
pub use run::FileExperiments;
pub use run::Shard;
pub use run::{fit_batch, fit_batch_shard, fit_row, BatchRow, Status};
pub use run::{fit_batch_keeping, fit_row_keeping, Keep, KeptRow};
pub use run::{fit_curves, Fitted};
pub use run::{FitPlan, Prepared};

// The face: what users outside this module need.
pub use experiment::force_curve::NuisanceKind;
pub use experiment::{
    Baseline, ContactPointMethod, CurveTarget, FitRange, History, RangeFrom, Segments, TipOrigin,
    TipWindow,
};
pub use judge::tabor;
pub use report::fitted_points;
pub use report::indentation;
pub use report::readable;
pub use report::write_points;
pub use report::{report_rows, ReportRow};
pub use run::{is_contact_offset, CurveOptions, LateralOptions};
pub use run::{CurveValues, Progress};
pub use solve::initial_coordinates;

// Types that appear in the face (fields, arguments, results), so users can name them.
pub use experiment::contact::ContactPointSource;
pub use experiment::contact::ContactSettings;
pub use experiment::lateral::LateralFit;
pub use experiment::lateral::LateralTarget;
pub use experiment::lateral::RecordFit;
pub use experiment::measurement::Context;
pub use experiment::ContactPoint;
pub use experiment::Nuisance;
pub use judge::DepthStability;
pub use judge::DepthWindow;
pub use judge::Estimate;
pub use judge::ExperimentFit;
pub use judge::QualityTerms;
pub use judge::Regime;
pub use judge::Tabor;
pub use objective::Parts;
pub use objective::Rows;
pub use report::CandidateFit;
pub use report::ModelSelection;
pub use solve::FitWork;
