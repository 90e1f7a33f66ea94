//! The outputs of a map batch's `--map-plot DIR`: `map.csv` and the heat maps, from its rows
//! (the table and the quantities are the library's, `adhfit::plot::{map_csv,
//! map_quantities}`).

use std::path::{Path, PathBuf};

use adhfit::fit::BatchRow;
use adhfit::plot::{map_csv, map_quantities};
use anyhow::{bail, Result};

use crate::cli::output::write_atomic;

/// The files `--map-plot DIR` writes: `map.csv` and a heat map per quantity.
pub(crate) fn map_outputs(dir: &Path, free: &[String]) -> Vec<PathBuf> {
    let mut v = vec![dir.join("map.csv")];
    v.extend(
        map_quantities(free)
            .iter()
            .map(|q| dir.join(format!("{}.svg", q.name))),
    );
    v
}

/// Writes `map.csv` and the heat maps of a map batch into `dir` (created before the fits): a
/// heat map per quantity on the curves' positions in colours of `scale`, failed curves (and
/// curves whose fit gave no value) grey and crossed, poor ones under a dot. Curves without a
/// position are left out of the heat maps (`map.csv` keeps them); if none has one there is no
/// map to draw.
pub(crate) fn write_map(
    dir: &Path,
    rows: &[BatchRow],
    free: &[String],
    scale: adhfit::plot::ColourScale,
) -> Result<()> {
    use adhfit::fit::Verdict;
    use adhfit::plot::{write_heat_map, GridIndex, HeatMap, MapPoint, Mark};
    write_atomic(&dir.join("map.csv"), &map_csv(rows, free)?)?;
    let placed: Vec<&BatchRow> = rows
        .iter()
        .filter(|r| r.x_m.is_some() && r.y_m.is_some())
        .collect();
    if placed.is_empty() {
        bail!(
            "--map-plot: no curve has a position (x, y), so there is no map to draw (map.csv \
             is written); positions come from JPK force and QI maps"
        );
    }
    for q in map_quantities(free) {
        let points: Vec<MapPoint> = (placed.iter())
            .map(|r| MapPoint {
                x_m: r.x_m.unwrap_or(0.0),
                y_m: r.y_m.unwrap_or(0.0),
                grid: r.grid.map(|g| GridIndex {
                    column: g[0],
                    row: g[1],
                }),
                value: q.value(r),
                mark: match r.verdict {
                    Verdict::Good => Mark::None,
                    Verdict::Poor => Mark::Poor,
                    Verdict::Failed => Mark::Failed,
                },
            })
            .collect();
        let map = HeatMap {
            title: &q.name,
            quantity: &q.label,
            unit: q.unit,
            points: &points,
            scale,
        };
        write_heat_map(&dir.join(format!("{}.svg", q.name)), &map)?;
    }
    Ok(())
}
