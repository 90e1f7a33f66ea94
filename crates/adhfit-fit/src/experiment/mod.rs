//! Experiments a fit matches, one file per kind: AFM force curves, a critical sticking
//! velocity, oblique-impact observables, sampled impact histories and AFM lateral force
//! records (friction loops). Each kind implements
//! [`Measurement`] (its prediction, nuisances, validation, guess clues and output columns);
//! [`Kind`] lists the kinds and `dispatch!` calls the right implementation, as parry keeps one
//! contact query per file behind a query dispatcher. A new kind is its file, a [`Kind`]
//! variant and one dispatch line. A curve's fitting range ([`range`]) and contact-point
//! settings ([`contact`]) have their own files, as have its closed-form rows ([`curve_rows`])
//! its JKR law ([`jkr_curve`])
//! and the dual scene of the rebound Jacobians the benches measure ([`seeded`]).

pub(crate) mod baseline;
pub(crate) mod baseline_of;
pub(crate) mod contact;
pub(crate) mod cp_weight;
pub(crate) mod critical;
pub(crate) mod curve_rows;
pub(crate) mod dispatch;
pub(crate) mod force_curve;
pub(crate) mod history;
pub(crate) mod impact;
pub(crate) mod jkr_curve;
pub(crate) mod lateral;
pub(crate) mod measured;
pub(crate) mod measurement;
pub(crate) mod range;
pub(crate) mod seeded;

pub use baseline::Baseline;
pub use contact::ContactPoint;
pub(crate) use contact::ContactSettings;
pub use contact::{ContactPointMethod, RangeFrom};
pub(crate) use dispatch::dispatch;
pub use dispatch::{Experiment, Kind};
pub use force_curve::CurveTarget;
pub(crate) use force_curve::NuisanceKind;
pub use history::History;
pub use impact::Observable;
pub(crate) use lateral::{LateralFit, LateralTarget};
pub use measured::Measured;
pub(crate) use measurement::LateralClue;
pub use measurement::Nuisance;
pub(crate) use measurement::{Context, Measurement, PointColumns, Values};
pub use range::{FitRange, Segments, TipOrigin, TipWindow};
pub use seeded::{seeded, SEEDED};

// The face: what users outside this module need.
pub(crate) use lateral::check_lateral_stiffness;
