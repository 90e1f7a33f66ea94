//! JPK files written: what is written, shared by the rest ([`layout`]: curves, segments, a
//! map's grid, the calibration), the `.properties` text ([`props_out`]) and the headers made of
//! it ([`headers_out`]), the archive of a single curve or a force map ([`archive_out`]), and
//! maps of fit curves ([`export`]).

pub(super) mod archive_out;
pub(super) mod export;
mod headers_out;
pub(super) mod layout;
mod props_out;
