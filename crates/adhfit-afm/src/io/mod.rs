//! Files: the curve-format registry with one reader per format (CSV/TSV, afmformats), the
//! unit-suffix table and numbered-line reading they share, lateral force records (friction
//! loops), force histories, scenario and experiment TOML, staged (atomic) outputs and the curve
//! CSV writer. Readers depend on the curve type in [`crate::afm`], never the reverse.

pub mod afmformats;
mod columns;
pub mod convert;
pub mod csv;
mod csv_meta;
pub mod csv_out;
pub mod experiment;
pub mod format;
pub mod history;
pub mod info;
pub mod jpk;
pub mod lateral;
mod lines;
pub mod probe;
pub mod registry;
pub mod scenario;
pub mod source;
pub mod staged;
#[cfg(test)]
mod test_support;
pub mod trace;
pub mod units;

pub use csv_out::write_csv;
pub use format::ReadOptions;
pub use lateral::{read_lateral, LateralFile, LateralReadOptions, LateralSign};
pub use probe::{ProbeFile, ProbeSample, ProbeSettings};
pub use registry::{read_curve, read_curve_with, read_curves};
pub use scenario::Scenario;
pub use source::{CurveFile, CurveMeta, SegmentMeta};
pub use trace::TraceWriter;
