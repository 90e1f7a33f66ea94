//! Files: the curve-format registry with one reader per format (CSV/TSV, afmformats), the
//! unit-suffix table and numbered-line reading they share, lateral force records (friction
//! loops), force histories, scenario and experiment TOML, staged (atomic) outputs and the curve
//! CSV writer. Readers depend on the curve type in [`crate::afm`], never the reverse.

mod afmformats;
mod columns;
mod convert;
mod csv;
mod csv_meta;
mod csv_out;
mod experiment;
mod format;
mod history;
mod info;
mod jpk;
mod lateral;
mod lines;
mod probe;
mod registry;
mod scenario;
mod source;
mod staged;
#[cfg(test)]
mod test_support;
mod trace;
mod units;

pub use csv_out::write_csv;
pub use format::ReadOptions;
pub use lateral::{read_lateral, LateralFile, LateralReadOptions, LateralSign};
pub use probe::{ProbeFile, ProbeSample, ProbeSettings};
pub use registry::{read_curve, read_curve_with, read_curves};
pub use scenario::Scenario;
pub use source::{CurveFile, CurveMeta, SegmentMeta};
pub use trace::TraceWriter;

// The face: what users outside this module need.
pub use convert::convert;
pub use experiment::CurveEntry;
pub use experiment::ExperimentFile;
pub use history::ForceHistory;
pub use history::read_history;
pub use info::JSON_TAIL;
pub use info::Missing;
pub use info::json_curve;
pub use info::json_head;
pub use info::table_head;
pub use info::table_row;
pub use jpk::Calibration;
pub use jpk::ForceMapWriter;
pub use jpk::JpkCurve;
pub use jpk::MapLayout;
pub use jpk::Segment;
pub use jpk::Style;
pub use jpk::WriteCurve;
pub use jpk::WriteSegment;
pub use jpk::read_jpk_force;
pub use jpk::write_force;
pub use jpk::write_force_map;
pub use jpk::export::JpkHeights;
pub use jpk::export::write_curve_map;
pub use lateral::LateralFileContact;
pub use probe::HysteresisValue;
pub use registry::Recognised;
pub use registry::recognise;
pub use scenario::ImpactScene;
pub use scenario::IntegrationMethod;
pub use scenario::TargetKind;
pub use staged::Staged;
pub use trace::HEADER;
