//! JPK files read: the ZIP container ([`archive`]), the `.properties` headers
//! ([`properties`]), the resolution of a segment's properties ([`resolve`]), channel decoding
//! and calibration ([`channel`]), segments ([`segment`]), map positions and grid indices
//! ([`position`]), the file and its curves ([`curve`]), and the fit curve a JPK curve makes
//! ([`format`]).

mod archive;
mod channel;
pub(in crate::io) mod curve;
pub(in crate::io) mod format;
mod position;
pub(super) mod properties;
pub(super) mod resolve;
pub(super) mod segment;
