//! The colours the fit figures share: approach/loading in blue, retract/unloading in red, and
//! their measured points halfway to white.

use plotters::style::RGBColor;

/// Model of the approach (force curves) or the loading branch (lateral records).
pub(crate) const BLUE: RGBColor = RGBColor(40, 90, 200);
/// Model of the retract or the unloading branch.
pub(crate) const RED: RGBColor = RGBColor(200, 50, 40);
/// Measured points: the segment's colour halfway to white, opaque (markers on top of each
/// other then look like one, which is what lets the decimation drop them).
pub(crate) const BLUE_DATA: RGBColor = RGBColor(140, 170, 228);
/// Measured points of the retract or the unloading branch.
pub(crate) const RED_DATA: RGBColor = RGBColor(228, 150, 145);
