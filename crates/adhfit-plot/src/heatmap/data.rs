//! What a heat map shows ([`HeatMap`]: the curves' places in the map, their values and
//! verdicts, the colour scale) and the fixed values of its drawing (the failed cells' grey,
//! the poor cells' mark, a lone point's cell size).

use plotters::style::RGBColor;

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
    /// How the curve's fit is marked: a poor one keeps its colour under a dot, a failed one
    /// is grey and crossed whatever its value.
    pub mark: Mark,
}

/// How a curve's cell is marked besides its colour (the fit's verdict).
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub enum Mark {
    /// A good fit: the colour alone.
    #[default]
    None,
    /// A poor fit (the data do not support the value): the colour, with a white dot ringed
    /// in black at the cell's centre.
    Poor,
    /// A failed fit: grey and crossed, as a curve without a value.
    Failed,
}

/// How values map to colours.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub enum ColourScale {
    /// Linear from the lowest to the highest value.
    #[default]
    Linear,
    /// Logarithmic (decades) from the lowest to the highest value, for quantities that span
    /// decades (moduli); a map with a value ≤ 0 is drawn linear, and its legend says so.
    Log,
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
    /// The colour scale.
    pub scale: ColourScale,
}

/// Fill of a failed curve's cell (a grey that viridis never takes); a darker cross marks it.
pub const FAILED_FILL: RGBColor = RGBColor(190, 190, 190);
/// The cross over a failed cell.
pub(crate) const FAILED_CROSS: RGBColor = RGBColor(105, 105, 105);
/// The fill of the dot over a poor cell (ringed in black, so it shows on every colour).
pub const POOR_DOT: RGBColor = RGBColor(255, 255, 255);
/// Side of the cell [m] when neither the grid nor the positions give a pitch (a single point).
pub const SINGLE_CELL_M: f64 = 1e-6;
