//! JPK Instruments force-spectroscopy files, read natively (JPK.md; afmformats 0.18.7 is the
//! reference): the ZIP container, the `.properties` headers, the resolution of a segment's
//! properties, channel decoding and calibration, segments, map positions and grid indices,
//! the file and its curves ([`JpkFile`]: `.jpk-force`, `.jpk-force-map`, `.jpk-qi-data`,
//! `.jpk-qi-series`), and the fit curve a JPK curve makes ([`crate::afm::curve::ForceCurve`]).

mod archive;
mod channel;
pub mod curve;
pub(crate) mod format;
mod position;
mod properties;
mod resolve;
pub mod segment;

pub use curve::{read_jpk_force, ImagingMode, JpkCurve, JpkFile, JpkInfo, JpkKind};
pub use segment::{Segment, SegmentInfo, Style};
