//! The report's colours ([`Colours`]), the SVG figures' own: the viridis map of the heat maps
//! (256 entries of [`viridis`]), the heat maps' marks of failed and poor curves, and the
//! force curves' palette (approach blue, retract red, points outside the range grey, the
//! contact point green, the fitted range and the zoom window shaded).

use serde::{Deserialize, Serialize};

use crate::heatmap::{FAILED_CROSS, FAILED_FILL, POOR_DOT};
use crate::palette::{BLUE, BLUE_DATA, CONTACT, FITTED, GREY, RED, RED_DATA, WINDOW, WINDOW_EDGE};
use crate::viridis::{hex, viridis};

/// CSS colours (`#rrggbb`) of the page.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Colours {
    /// viridis at k / 255, k = 0 … 255, as 256 × 6 hex digits.
    pub viridis: String,
    /// A failed curve's cell.
    pub failed: String,
    /// The hatching over it.
    pub failed_hatch: String,
    /// The mark of a poor curve.
    pub poor: String,
    /// The approach's model.
    pub approach: String,
    /// The retract's model.
    pub retract: String,
    /// The approach's measured points.
    pub approach_data: String,
    /// The retract's measured points.
    pub retract_data: String,
    /// Points outside the fitting range.
    pub outside: String,
    /// The contact point.
    pub contact: String,
    /// The fitted overlap range.
    pub fitted: String,
    /// The zoom window in the whole curve, and its edge.
    pub window: String,
    /// The zoom window's edge.
    pub window_edge: String,
}

impl Default for Colours {
    /// The SVG figures' colours.
    fn default() -> Self {
        let viridis = (0..256)
            .map(|k| hex(viridis(f64::from(k) / 255.0))[1..].to_string())
            .collect();
        Colours {
            viridis,
            failed: hex(FAILED_FILL),
            failed_hatch: hex(FAILED_CROSS),
            poor: hex(POOR_DOT),
            approach: hex(BLUE),
            retract: hex(RED),
            approach_data: hex(BLUE_DATA),
            retract_data: hex(RED_DATA),
            outside: hex(GREY),
            contact: hex(CONTACT),
            fitted: hex(FITTED),
            window: hex(WINDOW),
            window_edge: hex(WINDOW_EDGE),
        }
    }
}
