//! JPK Instruments force-spectroscopy files, read natively (JPK.md; afmformats 0.18.7 is the
//! reference) in [`read`]: the ZIP container, the `.properties` headers, the resolution of a
//! segment's properties, channel decoding and calibration, segments, map positions and grid
//! indices, the file and its curves ([`JpkFile`]: `.jpk-force`, `.jpk-force-map`,
//! `.jpk-qi-data`, `.jpk-qi-series`), and the fit curve a JPK curve makes
//! ([`crate::afm::ForceCurve`]); and written in [`write`]: single curves and force maps, and
//! maps of fit curves. The writer uses the reader's segment style; the reader never imports the
//! writer.

pub(super) mod read;
pub(super) mod write;

pub use read::curve::{read_jpk_force, JpkCurve, JpkFile, JpkKind};
pub use read::segment::{Segment, SegmentInfo, Style};
pub use write::archive_out::{write_force, write_force_map, ForceMapWriter};
pub use write::export::{write_curve_map, JpkHeights, MapWritten};
pub use write::layout::{Calibration, MapLayout, WriteCurve, WriteSegment};
