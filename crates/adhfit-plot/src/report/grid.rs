//! Where a batch's curves lie on the report's map ([`Grid`]): the cell of each curve, from its
//! grid index where the file gives one (the whole grid its file describes, as `MapResult.grid`
//! covers it), else from its position over the pitch; the pitch is the heat maps' (grid
//! positions over index, else the smallest gap), and the cells' centres are in metres so the
//! page labels its axes in µm.

use serde::{Deserialize, Serialize};

use crate::heatmap::{pitch, GridIndex, MapPoint, Mark};
use adhfit_fit::BatchRow;

/// A grid side beyond this many cells is not drawn (positions too scattered for a grid).
const MAX_SIDE: usize = 4096;

/// The map's grid: `nx` × `ny` cells, cell (c, r) centred at (x0 + c pitch_x, y0 + r pitch_y).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Grid {
    /// Cells along x.
    pub nx: usize,
    /// Cells along y.
    pub ny: usize,
    /// Centre x [m] of the cells of column 0.
    pub x0_m: f64,
    /// Centre y [m] of the cells of row 0.
    pub y0_m: f64,
    /// Cell width [m].
    pub pitch_x_m: f64,
    /// Cell height [m].
    pub pitch_y_m: f64,
    /// Each curve's column (in the rows' order), where it has a place.
    pub column: Vec<Option<usize>>,
    /// Each curve's row, where it has a place.
    pub row: Vec<Option<usize>>,
}

impl Grid {
    /// The grid of `rows`: `None` if no curve has a grid index or position, or the cells
    /// would be more than 4096 along a side.
    pub(crate) fn of(rows: &[BatchRow]) -> Option<Self> {
        let points: Vec<MapPoint> = (rows.iter())
            .filter_map(|r| {
                Some(MapPoint {
                    x_m: r.x_m?,
                    y_m: r.y_m?,
                    grid: r.grid.map(|g| GridIndex {
                        column: g[0],
                        row: g[1],
                    }),
                    value: None,
                    mark: Mark::None,
                })
            })
            .filter(|p| p.x_m.is_finite() && p.y_m.is_finite())
            .collect();
        let p = pitch(&points);
        let indexed = rows.iter().any(|r| r.grid.is_some());
        let (column, row): (Vec<Option<usize>>, Vec<Option<usize>>) = match indexed {
            true => rows
                .iter()
                .map(|r| (r.grid.map(|g| g[0]), r.grid.map(|g| g[1])))
                .unzip(),
            false => {
                let lo = |f: fn(&MapPoint) -> f64| points.iter().map(f).fold(f64::MAX, f64::min);
                let (x_lo, y_lo) = (lo(|p| p.x_m), lo(|p| p.y_m));
                let cell = |v: Option<f64>, lo: f64, d: f64| {
                    let k = ((v.filter(|v| v.is_finite())? - lo) / d).round();
                    (k >= 0.0 && k < MAX_SIDE as f64).then_some(k as usize)
                };
                (rows.iter())
                    .map(|r| (cell(r.x_m, x_lo, p.x), cell(r.y_m, y_lo, p.y)))
                    .map(|(c, r)| match (c, r) {
                        (Some(c), Some(r)) => (Some(c), Some(r)),
                        _ => (None, None),
                    })
                    .unzip()
            }
        };
        let side = |cells: &[Option<usize>], size: fn(&[usize; 2]) -> usize| {
            let used = cells.iter().flatten().map(|c| c + 1).max()?;
            let declared = rows
                .iter()
                .filter_map(|r| r.grid_size.as_ref().map(size))
                .max();
            Some(used.max(declared.unwrap_or(0)))
        };
        let (nx, ny) = (side(&column, |s| s[0])?, side(&row, |s| s[1])?);
        if nx > MAX_SIDE || ny > MAX_SIDE {
            return None;
        }
        // The centre of cell 0: the mean over the placed curves of position − index × pitch.
        let origin = |cells: &[Option<usize>], pos: fn(&BatchRow) -> Option<f64>, d: f64| {
            let at: Vec<f64> = (rows.iter().zip(cells))
                .filter_map(|(r, c)| Some(pos(r)? - (*c)? as f64 * d))
                .filter(|v| v.is_finite())
                .collect();
            match at.is_empty() {
                true => 0.0,
                false => at.iter().sum::<f64>() / at.len() as f64,
            }
        };
        Some(Grid {
            nx,
            ny,
            x0_m: origin(&column, |r| r.x_m, p.x),
            y0_m: origin(&row, |r| r.y_m, p.y),
            pitch_x_m: p.x,
            pitch_y_m: p.y,
            column,
            row,
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use adhfit_fit::{Status, Verdict};

    /// A row at (x, y) [m] with grid index `grid` of a grid of `size`.
    fn row(
        x: Option<f64>,
        y: Option<f64>,
        grid: Option<[usize; 2]>,
        size: Option<[usize; 2]>,
    ) -> BatchRow {
        BatchRow {
            file: "m#0".into(),
            index: 0,
            status: Status::Failed,
            verdict: Verdict::Failed,
            error: Some("e".into()),
            x_m: x,
            y_m: y,
            grid,
            grid_size: size,
            values: None,
            report: None,
        }
    }

    #[test]
    fn grid_indices_place_the_curves_on_the_whole_grid_their_file_describes() {
        // Three curves of a 25 × 25 grid at a 2 µm pitch whose cell (0, 0) is centred at
        // (−10, 4) µm.
        let at = |c: usize, r: usize| {
            let (x, y) = (-10e-6 + 2e-6 * c as f64, 4e-6 + 2e-6 * r as f64);
            row(Some(x), Some(y), Some([c, r]), Some([25, 25]))
        };
        let g = Grid::of(&[at(3, 4), at(20, 5), at(7, 11)]).unwrap();
        assert_eq!((g.nx, g.ny), (25, 25));
        approx::assert_relative_eq!(g.pitch_x_m, 2e-6, max_relative = 1e-12);
        approx::assert_relative_eq!(g.pitch_y_m, 2e-6, max_relative = 1e-12);
        approx::assert_abs_diff_eq!(g.x0_m, -10e-6, epsilon = 1e-18);
        approx::assert_abs_diff_eq!(g.y0_m, 4e-6, epsilon = 1e-18);
        assert_eq!(g.column, vec![Some(3), Some(20), Some(7)]);
        assert_eq!(g.row, vec![Some(4), Some(5), Some(11)]);
    }

    #[test]
    fn positions_alone_place_the_curves_at_the_smallest_gap() {
        // A 3 × 2 grid at 1.5 µm without indices, and one curve without a position.
        let mut rows: Vec<BatchRow> = (0..6)
            .map(|k| {
                let (c, r) = (k % 3, k / 3);
                row(
                    Some(1e-6 + 1.5e-6 * c as f64),
                    Some(-2e-6 + 1.5e-6 * r as f64),
                    None,
                    None,
                )
            })
            .collect();
        rows.push(row(None, None, None, None));
        let g = Grid::of(&rows).unwrap();
        assert_eq!((g.nx, g.ny), (3, 2));
        approx::assert_relative_eq!(g.pitch_x_m, 1.5e-6, max_relative = 1e-9);
        assert_eq!(
            g.column,
            vec![Some(0), Some(1), Some(2), Some(0), Some(1), Some(2), None]
        );
        assert_eq!(
            g.row,
            vec![Some(0), Some(0), Some(0), Some(1), Some(1), Some(1), None]
        );
        approx::assert_abs_diff_eq!(g.x0_m, 1e-6, epsilon = 1e-15);
        // A folder of curves without positions has no grid.
        assert!(Grid::of(&[row(None, None, None, None)]).is_none());
    }
}
