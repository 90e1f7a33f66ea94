//! The options every curve reader takes ([`ReadOptions`]: calibration overrides and a
//! stride) and the check of a calibration value they share.

/// Options for reading curve files.
#[derive(Debug, Clone, Default)]
pub struct ReadOptions {
    /// Cantilever spring constant [N/m]; overrides the file's metadata. afmformats heights need
    /// it for the deflection correction (tip position = height + force / spring constant).
    pub spring_constant: Option<f64>,
    /// Keep every `stride`-th data row (0 and 1 keep all). The file is read line by line and
    /// every row is still checked, so a curve too large for memory at full resolution can be
    /// read decimated.
    pub stride: usize,
    /// Deflection sensitivity [m/V]; overrides the file's (JPK files: the distance step of the
    /// vDeflection calibration, JPK.md §8). Text formats hold forces already and ignore it.
    pub sensitivity: Option<f64>,
}

impl ReadOptions {
    /// The stride a front end uses when none is given (`--stride`'s default, and Python's
    /// `stride=None`): every row.
    pub const DEFAULT_STRIDE: usize = 1;
}

/// Whether a spring constant [N/m] is usable: positive and finite.
pub(crate) fn positive(k: f64) -> bool {
    k.is_finite() && k > 0.0
}
