//! A heat map's SVG document ([`heat_map_svg`]: its two scales from `scale.rs`, drawn by
//! `draw.rs`) and its file ([`write_heat_map`], written under a temporary name and renamed).

use std::path::Path;

use adhfit_afm::io::Staged;
use adhfit_core::error::{Error, Result};

use super::data::HeatMap;
use super::{draw, scale};

/// Draws `map` as an SVG document: cells at the curves' positions in nm, µm or mm (by the span),
/// the values' colour bar with an SI prefix, and the count of failed curves.
///
/// # Errors
/// [`Error::Setting`] if there are no points; [`Error::InvalidParameter`] naming the point
/// (`points[3].x_m`) if a position is not finite, or `points` if the positions span more than
/// an `f64` holds.
pub fn heat_map_svg(map: &HeatMap<'_>) -> Result<String> {
    let frame = scale::Frame::new(map.points)?;
    let colours = scale::Colours::new(map.points, map.unit, map.scale);
    Ok(draw::draw(map, frame, colours))
}

/// Writes [`heat_map_svg`] of `map` to `path` (SVG) under a temporary name and renames it, so a
/// failure leaves what was there before.
///
/// # Errors
/// Those of [`heat_map_svg`]; [`Error::Parse`] if `path` does not end in `.svg`;
/// [`Error::Io`] naming `path` if writing or renaming fails.
pub fn write_heat_map(path: &Path, map: &HeatMap<'_>) -> Result<()> {
    crate::check_svg_path(path)?;
    let svg = heat_map_svg(map)?;
    let staged = Staged::new(path);
    std::fs::write(&staged.tmp, svg).map_err(|source| Error::Io {
        path: path.to_path_buf(),
        source,
    })?;
    staged.commit()
}
