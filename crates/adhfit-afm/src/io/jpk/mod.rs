//! JPK Instruments force-spectroscopy files, read natively (JPK.md; afmformats 0.18.7 is the
//! reference): the ZIP container, the `.properties` headers, the resolution of a segment's
//! properties, channel decoding and calibration, segments, map positions and grid indices,
//! the file and its curves ([`JpkFile`]: `.jpk-force`, `.jpk-force-map`, `.jpk-qi-data`,
//! `.jpk-qi-series`), and the fit curve a JPK curve makes ([`crate::afm::ForceCurve`]);
//! and the writer of single curves and force maps ([`write`], [`export`] for fit curves).

mod archive;
mod channel;
pub(super) mod curve;
pub(super) mod export;
pub(crate) mod format;
mod headers_out;
mod layout;
mod position;
mod properties;
mod props_out;
mod resolve;
pub(super) mod segment;
pub(super) mod write;

pub use curve::{read_jpk_force, JpkCurve};
pub(super) use curve::{JpkFile, JpkInfo, JpkKind};
pub use layout::{Calibration, MapLayout, WriteCurve, WriteSegment};
pub use segment::{Segment, Style};
pub use write::{write_force, write_force_map, ForceMapWriter};
