//! JPK Instruments force-spectroscopy files, read natively (JPK.md; afmformats 0.18.7 is the
//! reference): the ZIP container, the `.properties` headers, the resolution of a segment's
//! properties, channel decoding and calibration, segments, the curve, and the registry entry
//! that makes a `.jpk-force` file a [`crate::afm::curve::ForceCurve`].

mod archive;
mod channel;
pub mod curve;
pub(crate) mod format;
mod properties;
mod resolve;
pub mod segment;

pub use curve::{read_jpk_force, JpkCurve};
pub use segment::{Segment, Style};
