//! The colours the fit figures share: approach/loading in blue, retract/unloading in red, and
//! their measured points halfway to white; the points outside the fitting range, the fitted
//! range, the zoom window and the contact point (the SVG figure and the HTML report alike).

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
/// Points outside the fitting range.
pub(crate) const GREY: RGBColor = RGBColor(175, 175, 175);
/// The fitted overlap range.
pub(crate) const FITTED: RGBColor = RGBColor(226, 242, 222);
/// The zoom window in the overview, and its border.
pub(crate) const WINDOW: RGBColor = RGBColor(255, 240, 200);
pub(crate) const WINDOW_EDGE: RGBColor = RGBColor(200, 160, 60);
/// The contact point.
pub(crate) const CONTACT: RGBColor = RGBColor(30, 130, 70);
