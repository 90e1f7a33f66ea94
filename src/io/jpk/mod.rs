//! JPK Instruments force-spectroscopy files, read natively (JPK.md; afmformats 0.18.7 is the
//! reference): the ZIP container, the `.properties` headers, the resolution of a segment's
//! properties, channel decoding and calibration, segments, the curve, and the registry entry
//! that makes a `.jpk-force` file a [`crate::afm::curve::ForceCurve`]; and the writer of
//! single curves and force maps ([`write`], [`export`] for fit curves).

mod archive;
mod channel;
pub mod curve;
pub mod export;
pub(crate) mod format;
mod headers_out;
mod properties;
mod props_out;
mod resolve;
pub mod segment;
pub mod write;

pub use curve::{read_jpk_force, JpkCurve};
pub use segment::{Segment, Style};
pub use write::{
    write_force, write_force_map, Calibration, ForceMapWriter, MapLayout, WriteCurve, WriteSegment,
};
