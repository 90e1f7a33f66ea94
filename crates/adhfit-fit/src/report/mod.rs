//! What is written: the report of a fit (`fit_report`, data only), how it is assembled
//! from a search and the judgement (`assemble`), its terminal table (`table`), per-point
//! CSV (`points`) and its numbers as rows of one table (`rows`).

mod assemble;
mod fit_report;
mod points;
mod rows;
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
pub use points::indentation;
pub use points::write_points;
pub use rows::{report_rows, ReportRow};
pub use table::readable;
