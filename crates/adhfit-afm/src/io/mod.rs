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
mod meta;
mod options;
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
pub use lateral::{read_lateral, LateralFile, LateralReadOptions, LateralSign};
pub use meta::{CurveMeta, SegmentMeta};
pub use options::ReadOptions;
pub use probe::{ProbeFile, ProbeSample, ProbeSettings};
pub use scenario::Scenario;
pub use source::{read_curve, read_curve_with, read_curves, CurveFile};
pub use trace::TraceWriter;

// The face: what users outside this module need.
pub use convert::convert;
pub use experiment::{CurveEntry, ExperimentFile};
pub use history::{read_history, ForceHistory};
pub use info::{json_curve, json_head, table_head, table_row, Missing, JSON_TAIL};
pub use jpk::export::{write_curve_map, JpkHeights};
pub use jpk::{
    read_jpk_force, write_force, write_force_map, Calibration, ForceMapWriter, JpkCurve, MapLayout,
    Segment, Style, WriteCurve, WriteSegment,
};
pub use lateral::LateralFileContact;
pub use probe::HysteresisValue;
pub use registry::{recognise, Recognised};
pub use scenario::{ImpactScene, IntegrationMethod, TargetKind};
pub use staged::Staged;
pub use trace::HEADER;

// Types that appear in the face (fields, arguments, results), so users can name them.
pub use convert::Converted;
pub use experiment::CriticalEntry;
pub use experiment::FitSection;
pub use experiment::HistoryEntry;
pub use experiment::ImpactEntry;
pub use experiment::LateralEntry;
pub use jpk::curve::JpkFile;
pub use jpk::curve::JpkKind;
pub use jpk::export::MapWritten;
pub use jpk::segment::SegmentInfo;
pub use lateral::LateralColumns;
pub use lateral::LateralFileRecord;
pub use probe::AdhesionSection;
pub use probe::ProbeMaterial;
pub use probe::ProbeSection;
pub use probe::SampleSection;
pub use scenario::Body;
pub use scenario::Contact;
pub use scenario::Impact;
pub use scenario::Integration;
pub use scenario::Target;
