//! Curve files whatever their format: the registry that picks a file's format ([`registry`]),
//! the entry above it that opens a file and reads its curves ([`open`]: `read_curves`,
//! `CurveFile`), and the expansion of inputs into curve files ([`folder`]: `curve_files`).
//! Above `text` and `jpk/read`, whose readers it calls.

pub(super) mod folder;
pub(super) mod open;
pub(super) mod registry;
#[cfg(test)]
pub(super) mod test_support;
