//! Experiments a fit matches, one file per kind: AFM force curves, a critical sticking
//! velocity, oblique-impact observables, sampled impact histories and AFM lateral force
//! records (friction loops). Each kind implements
//! [`Measurement`] (its prediction, nuisances, validation, guess clues and output columns);
//! [`Kind`] lists the kinds and `dispatch!` calls the right implementation, as parry keeps one
//! contact query per file behind a query dispatcher. A new kind is its file, a [`Kind`]
//! variant and one dispatch line. A curve's fitting range ([`range`]) and contact-point
//! settings ([`contact`]) have their own files.

pub mod contact;
pub mod critical;
pub mod dispatch;
pub mod force_curve;
pub mod history;
pub mod impact;
pub mod lateral;
pub mod measured;
pub mod measurement;
pub mod range;

pub use contact::{ContactPointMethod, ContactPointSource, ContactSettings, RangeFrom};
pub(crate) use dispatch::dispatch;
pub use dispatch::{Experiment, Kind};
pub use force_curve::{CurveTarget, NuisanceKind};
pub use history::History;
pub use impact::Observable;
pub use lateral::{LateralClue, LateralFit, LateralTarget, RecordFit};
pub use measured::{Measured, CRITICAL_VELOCITY_RELATIVE_SIGMA};
pub use measurement::{Clues, Context, LinearColumn, Measurement, PointColumns, Values};
pub use range::{FitRange, Segments};
