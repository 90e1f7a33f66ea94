//! What a text curve format is to the registry: the extensions it is saved under, how it
//! recognises a file's first lines (`Sniff`), and its reader, which gives each curve with what
//! its file says besides the points ([`TextCurve`], [`TextMeta`]). Formats and the registry
//! both depend on this file, so neither depends on the other's internals.

use crate::afm::ForceCurve;
use crate::io::base::meta::ImagingMode;
use crate::io::base::options::ReadOptions;
use crate::io::text::lines::{Failure, Head, Lines};

/// How well a format recognises a file's first lines.
#[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord)]
pub(crate) enum Sniff {
    /// The content is this format's for certain (a marker only it writes).
    Sure,
    /// The content looks like this format's (a table format: its header names the columns
    /// of a curve), so the format can read it.
    Possible,
    /// Nothing in the content looks like this format's, but its reader can try (and will say
    /// what is missing): chosen for a file named explicitly, never when files of a directory
    /// are picked by content.
    Fallback,
    /// Not this format.
    No,
}

/// A curve file format: the extensions it is saved under (lower case, no dot), how it
/// recognises its content, and its reader (which gets the first lines and the rest).
pub(crate) struct Format {
    /// The format's name (as `info` reports it).
    pub name: &'static str,
    /// Extensions of the format's files.
    pub extensions: &'static [&'static str],
    /// Whether the first lines are this format's.
    pub sniff: fn(&Head) -> Sniff,
    /// Reads the curves of a file after its first lines.
    pub read:
        fn(Head, &mut Lines<'_>, &ReadOptions) -> std::result::Result<Vec<TextCurve>, Failure>,
}

/// A curve a text format read, with what its file says about it besides the points.
#[derive(Clone, Debug, PartialEq)]
pub(crate) struct TextCurve {
    /// The fit curve (not yet named).
    pub curve: ForceCurve,
    /// Its metadata.
    pub meta: TextMeta,
}

/// What a text file says about a curve besides its points: the afmformats metadata block, or
/// the `# key = value` comments of a CSV (see [`crate::io::text::csv`]). The spring constant is the
/// curve's own ([`ForceCurve::spring_constant`]).
#[derive(Clone, Debug, Default, PartialEq)]
pub(crate) struct TextMeta {
    /// Deflection sensitivity [m/V].
    pub sensitivity: Option<f64>,
    /// Position x [m] on the sample.
    pub x: Option<f64>,
    /// Position y [m] on the sample.
    pub y: Option<f64>,
    /// Grid index `[ix, iy]` on a map's grid.
    pub grid: Option<[usize; 2]>,
    /// Duration of the approach [s].
    pub approach_s: Option<f64>,
    /// Duration of the retract [s].
    pub retract_s: Option<f64>,
    /// The imaging mode the file records.
    pub imaging_mode: Option<ImagingMode>,
}
