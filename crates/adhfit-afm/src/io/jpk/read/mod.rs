//! JPK files read: the ZIP container ([`archive`]), the `.properties` headers
//! ([`properties`]), the resolution of a segment's properties ([`resolve`]), channel decoding
//! and calibration ([`channel`]), segments ([`segment`]), map positions and grid indices
//! ([`position`]), the file and its curves ([`curve`]), and the fit curve a JPK curve makes
//! ([`format`]).

pub(in crate::io) mod archive;
pub(in crate::io) mod channel;
pub(in crate::io) mod curve;
pub(in crate::io) mod format;
pub(in crate::io) mod position;
pub(in crate::io) mod properties;
pub(in crate::io) mod resolve;
pub(in crate::io) mod segment;
