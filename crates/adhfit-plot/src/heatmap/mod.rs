//! A heat map of one fitted quantity over a force map's x–y positions (SVG), drawn as JPK Data
//! Processing and PyJibe draw them: one cell per curve at its real position, the same scale on
//! both axes (y upwards), a viridis colour bar over the min–max of the finite values (linear, or
//! logarithmic on request), failed curves grey and crossed and poor ones under a white dot,
//! with a legend entry for each.
//!
//! The SVG is written directly rather than with plotters: every cell is one tagged
//! `<rect class="cell">` carrying a `<title>` (position and value on hover in a browser), which
//! plotters cannot emit, and the equal-scale layout needs the pixel sizes exactly.
//!
//! `data.rs` holds what a map shows, `scale.rs` its two scales (positions and values),
//! `draw.rs` the SVG text and `svg.rs` the document and its file.

mod data;
mod draw;
mod scale;
mod svg;

pub(crate) use data::FAILED_CROSS;
pub use data::{
    ColourScale, GridIndex, HeatMap, MapPoint, Mark, FAILED_FILL, POOR_DOT, SINGLE_CELL_M,
};
pub(crate) use scale::pitch;
pub use svg::{heat_map_svg, write_heat_map};
