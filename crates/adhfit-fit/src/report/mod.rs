//! What is written: the report of a fit (`fit_report`, data only), how it is assembled
//! from a search and the judgement (`assemble`), its terminal table (`table`) and per-point
//! CSV (`points`).

mod assemble;
mod fit_report;
mod points;
mod table;

// The face: what users outside this module need.
pub use fit_report::CandidateFit;
pub use fit_report::FitReport;
pub use fit_report::ModelSelection;
pub(crate) use fit_report::CRITERION;
pub(crate) use points::nuisance_entry;

// What the crate's face exports.
pub(crate) use assemble::assemble;
pub use points::fitted_points;
pub use points::write_points;
pub use table::readable;
