//! The text curve formats and what they share: numbered-line reading ([`lines`]), the
//! unit-suffix table ([`units`]), column tables ([`columns`]), what a text format is to the
//! registry ([`format`]), plain CSV/TSV ([`csv`]) with its metadata comments ([`csv_meta`]),
//! and the afmformats export ([`afmformats`]). Above `base`; the JPK reader and the lateral and
//! history records use its lines, units and columns.

pub(super) mod afmformats;
pub(super) mod columns;
pub(super) mod csv;
pub(super) mod csv_meta;
pub(super) mod format;
pub(super) mod lines;
pub(super) mod units;
