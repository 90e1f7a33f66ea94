//! Files: the curve-format registry with one reader per format (JPK archives, CSV/TSV,
//! afmformats), the unit-suffix table and numbered-line reading the text formats share, the
//! JPK writer, lateral force records (friction loops), force histories, scenario, probe and
//! experiment TOML, staged (atomic) outputs, the curve CSV writer, `convert` and `info`.
//! Readers depend on the curve type in [`crate::afm`], never the reverse.
//!
//! One folder per stage, each with one job, lowest first:
//! - `base/`: what every curve reader takes and tells, as plain data: the read options, the
//!   imaging mode and a curve's metadata.
//! - `text/`: the text curve formats: numbered lines, the unit table, column tables, the
//!   text-format contract, CSV/TSV with its metadata comments, the afmformats export.
//! - `jpk/read/`: JPK files read natively (container, headers, channels, segments, curves).
//! - `jpk/write/`: JPK files written (single curves, force maps, maps of fit curves).
//! - `instruments/` (beside `jpk/`): AFM Workshop CSV curves and zipped maps, the NT-MDT Nova
//!   and Optics11 Chiaro text exports, read as afmformats reads them; Bruker Nanoscope force
//!   curves and force volumes (`instruments/bruker/`), read natively.
//! - `curves/`: the format registry and the entry above it: [`read_curves`], [`CurveFile`].
//! - `records/`: lateral force records and force histories.
//! - `settings/`: the TOML inputs: scenario, probe, experiment.
//! - `out/`: what adhfit writes besides JPK files: curve CSV, `convert`, `info`, staged files,
//!   impact traces.
//!
//! Architecture invariant: base < text < (jpk/read < jpk/write), instruments < curves < records < settings < out
//! Architecture invariant: a file imports only from its own folder and from folders before it.
//! Architecture invariant: no import circles between the files of the crate.
//! Architecture invariant: each folder's mod.rs only declares its files and re-exports.

mod base;
mod curves;
mod instruments;
mod jpk;
mod out;
mod records;
mod settings;
mod text;

pub use base::meta::{CurveMeta, SegmentMeta};
pub use base::options::ReadOptions;
pub use curves::open::{read_curve, read_curve_with, read_curves, CurveFile};
pub use out::csv_out::write_csv;
pub use out::trace::TraceWriter;
pub use records::lateral::read_lateral;
pub use records::lateral_file::{LateralFile, LateralReadOptions, LateralSign};
pub use settings::probe::{ProbeFile, ProbeSample, ProbeSettings, SHARP_TIP_RADIUS};
pub use settings::scenario::Scenario;
pub use settings::tip::SHAPES as TIP_SHAPES;

// The face: what users outside this module need.
pub use curves::folder::{curve_files, CurveFiles, Skipped};
pub use curves::registry::{recognise, Recognised};
pub use jpk::{
    read_jpk_force, write_curve_map, write_force, write_force_map, Calibration, ForceMapWriter,
    JpkCurve, JpkHeights, MapLayout, Segment, Style, WriteCurve, WriteSegment,
};
pub use out::convert::convert;
pub use out::info::{data_notes, json_curve, json_head, table_head, table_row, Missing, JSON_TAIL};
pub use out::staged::Staged;
pub use out::trace::HEADER;
pub use records::history::{read_history, ForceHistory};
pub use records::lateral_file::LateralFileContact;
pub use settings::experiment::{CurveEntry, ExperimentFile};
pub use settings::probe::HysteresisValue;
pub use settings::scenario::{ImpactScene, IntegrationMethod, TargetKind};

// Types that appear in the face (fields, arguments, results), so users can name them.
pub use jpk::{JpkFile, JpkKind, MapWritten, SegmentInfo};
pub use out::convert::Converted;
pub use records::lateral_file::LateralColumns;
pub use records::lateral_file::LateralFileRecord;
pub use settings::experiment::CriticalEntry;
pub use settings::experiment::FitSection;
pub use settings::experiment::HistoryEntry;
pub use settings::experiment::ImpactEntry;
pub use settings::experiment::LateralEntry;
pub use settings::probe::AdhesionSection;
pub use settings::probe::ProbeMaterial;
pub use settings::probe::ProbeSection;
pub use settings::probe::SampleSection;
pub use settings::scenario::Body;
pub use settings::scenario::Contact;
pub use settings::scenario::Impact;
pub use settings::scenario::Integration;
pub use settings::scenario::Target;
