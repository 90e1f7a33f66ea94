//! A heat map of one fitted quantity over a force map's x–y positions (SVG), drawn as JPK Data
//! Processing and PyJibe draw them: one cell per curve at its real position, the same scale on
//! both axes (y upwards), a viridis colour bar over the min–max of the finite values, and failed
//! curves grey and crossed.
//!
//! The SVG is written directly rather than with plotters: every cell is one tagged
//! `<rect class="cell">` carrying a `<title>` (position and value on hover in a browser), which
//! plotters cannot emit, and the equal-scale layout needs the pixel sizes exactly.

use std::path::Path;

use plotters::style::RGBColor;

use adhfit_afm::io::Staged;
use adhfit_core::error::{Error, Result};

mod draw;
mod scale;

/// A curve's place in the map's grid.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct GridIndex {
    /// Index along x (0, 1, …).
    pub column: usize,
    /// Index along y (0, 1, …).
    pub row: usize,
}

/// One curve of a map: where it was measured and the fitted value there.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct MapPoint {
    /// Position along x [m].
    pub x_m: f64,
    /// Position along y [m].
    pub y_m: f64,
    /// Grid indices, when the map is a grid: the pitch is then Δposition / Δindex.
    pub grid: Option<GridIndex>,
    /// The value in [`HeatMap::unit`]; `None` or not finite: the curve failed.
    pub value: Option<f64>,
}

/// What a heat map shows.
#[derive(Clone, Copy, Debug)]
pub struct HeatMap<'a> {
    /// The figure's title, e.g. `"E_star"` or `"contact point"`.
    pub title: &'a str,
    /// The quantity's name on the colour bar, e.g. `"E*"`.
    pub quantity: &'a str,
    /// The SI unit of the values without prefix (`"Pa"`, `"N"`, `"m"`); the colour bar picks
    /// the prefix (kPa, nN, nm). Empty for a dimensionless quantity (then no prefix).
    pub unit: &'a str,
    /// The curves, drawn in this order.
    pub points: &'a [MapPoint],
}

/// Fill of a failed curve's cell (a grey that viridis never takes); a darker cross marks it.
pub const FAILED_FILL: RGBColor = RGBColor(190, 190, 190);
/// The cross over a failed cell.
const FAILED_CROSS: RGBColor = RGBColor(105, 105, 105);
/// Side of the cell [m] when neither the grid nor the positions give a pitch (a single point).
pub const SINGLE_CELL_M: f64 = 1e-6;

/// Draws `map` as an SVG document: cells at the curves' positions in nm, µm or mm (by the span),
/// the values' colour bar with an SI prefix, and the count of failed curves.
///
/// # Errors
/// [`Error::Setting`] if there are no points; [`Error::InvalidParameter`] naming the point
/// (`points[3].x_m`) if a position is not finite, or `points` if the positions span more than
/// an `f64` holds.
pub fn heat_map_svg(map: &HeatMap<'_>) -> Result<String> {
    let frame = scale::Frame::new(map.points)?;
    let colours = scale::Colours::new(map.points, map.unit);
    Ok(draw::draw(map, frame, colours))
}

/// Writes [`heat_map_svg`] of `map` to `path` (SVG) under a temporary name and renames it, so a
/// failure leaves what was there before.
///
/// # Errors
/// Those of [`heat_map_svg`]; [`Error::Parse`] if `path` does not end in `.svg`;
/// [`Error::Io`] naming `path` if writing or renaming fails.
pub fn write_heat_map(path: &Path, map: &HeatMap<'_>) -> Result<()> {
    super::check_svg_path(path)?;
    let svg = heat_map_svg(map)?;
    let staged = Staged::new(path);
    std::fs::write(&staged.tmp, svg).map_err(|source| Error::Io {
        path: path.to_path_buf(),
        source,
    })?;
    staged.commit()
}
