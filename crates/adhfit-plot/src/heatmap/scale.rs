//! The map's two scales: positions (the cells' pitch, the drawn area, its length prefix) and
//! values (the colour range and its prefix).

use crate::viridis::viridis;
use adhfit_core::error::{Error, Result};
use adhfit_core::si::{prefix_for, Prefix, LENGTH_PREFIXES, NONE, VALUE_PREFIXES};

use super::data::{ColourScale, GridIndex, HeatMap, MapPoint, Mark, SINGLE_CELL_M};
use plotters::style::RGBColor;

/// Cell size [m] along x and y.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(crate) struct Pitch {
    /// Along x [m].
    pub x: f64,
    /// Along y [m].
    pub y: f64,
}

/// The pitch: from the grid indices where they vary, else the smallest gap between distinct
/// positions; an axis with neither takes the other's, and a lone point [`SINGLE_CELL_M`].
pub(crate) fn pitch(points: &[MapPoint]) -> Pitch {
    let x = axis_pitch(points, |p| p.x_m, |g| g.column);
    let y = axis_pitch(points, |p| p.y_m, |g| g.row);
    match (x, y) {
        (Some(x), Some(y)) => Pitch { x, y },
        (Some(a), None) | (None, Some(a)) => Pitch { x: a, y: a },
        (None, None) => Pitch {
            x: SINGLE_CELL_M,
            y: SINGLE_CELL_M,
        },
    }
}

fn axis_pitch(
    points: &[MapPoint],
    pos: impl Fn(&MapPoint) -> f64,
    index: impl Fn(&GridIndex) -> usize,
) -> Option<f64> {
    let ok = |d: f64| (d.is_finite() && d > 0.0).then_some(d);
    // Grid: mean position at the lowest and the highest index.
    let indexed: Vec<(usize, f64)> = points
        .iter()
        .filter_map(|p| p.grid.as_ref().map(|g| (index(g), pos(p))))
        .collect();
    let lo = indexed.iter().map(|e| e.0).min();
    let hi = indexed.iter().map(|e| e.0).max();
    if let (Some(lo), Some(hi)) = (lo, hi) {
        let mean = |i: usize| {
            let at: Vec<f64> = indexed.iter().filter(|e| e.0 == i).map(|e| e.1).collect();
            at.iter().sum::<f64>() / at.len() as f64
        };
        if hi > lo {
            if let Some(d) = ok(((mean(hi) - mean(lo)) / (hi - lo) as f64).abs()) {
                return Some(d);
            }
        }
    }
    // Positions: the smallest gap between distinct values (closer than 1e-3 of the span: equal).
    let mut v: Vec<f64> = points.iter().map(&pos).collect();
    v.sort_by(f64::total_cmp);
    let span = v.last()? - v.first()?;
    v.windows(2)
        .map(|w| w[1] - w[0])
        .filter(|&d| d > 1e-3 * span)
        .min_by(f64::total_cmp)
        .and_then(ok)
}

/// Where the map lies [m] and how it is labelled.
pub(super) struct Frame {
    pub pitch: Pitch,
    /// The drawn area [m]: the cells, padded so that neither side is under a quarter of the other.
    pub x0: f64,
    pub x1: f64,
    pub y0: f64,
    pub y1: f64,
    pub axis: Prefix,
}

/// The drawn area's longer side [px].
const PLOT_PX: f64 = 480.0;
/// The shorter side is at least this share of the longer.
const MIN_ASPECT: f64 = 0.25;

impl Frame {
    pub(super) fn new(points: &[MapPoint]) -> Result<Self> {
        if points.is_empty() {
            return Err(Error::setting(
                "points",
                "a heat map needs at least one point",
            ));
        }
        for (k, p) in points.iter().enumerate() {
            for (name, v) in [("x_m", p.x_m), ("y_m", p.y_m)] {
                if !v.is_finite() {
                    return Err(Error::param(
                        &format!("points[{k}].{name}"),
                        format!("the position is {v}, not a finite number of metres"),
                    ));
                }
            }
        }
        let pitch = pitch(points);
        let bounds = |f: fn(&MapPoint) -> f64, cell: f64| {
            let (lo, hi) = points
                .iter()
                .map(f)
                .fold((f64::MAX, f64::MIN), |(a, b), v| (a.min(v), b.max(v)));
            (lo - cell / 2.0, hi + cell / 2.0)
        };
        let (mut x0, mut x1) = bounds(|p| p.x_m, pitch.x);
        let (mut y0, mut y1) = bounds(|p| p.y_m, pitch.y);
        let (wx, wy) = (x1 - x0, y1 - y0);
        if !(wx.is_finite() && wy.is_finite() && wx > 0.0 && wy > 0.0) {
            return Err(Error::param(
                "points",
                format!("the positions span {wx:e} m × {wy:e} m, too far to draw"),
            ));
        }
        let min_side = MIN_ASPECT * wx.max(wy);
        if wx < min_side {
            (x0, x1) = (x0 - (min_side - wx) / 2.0, x1 + (min_side - wx) / 2.0);
        }
        if wy < min_side {
            (y0, y1) = (y0 - (min_side - wy) / 2.0, y1 + (min_side - wy) / 2.0);
        }
        let axis = prefix_for((x1 - x0).max(y1 - y0), &LENGTH_PREFIXES);
        Ok(Frame {
            pitch,
            x0,
            x1,
            y0,
            y1,
            axis,
        })
    }

    /// Pixels per metre (the same along x and y).
    pub(super) fn scale(&self) -> f64 {
        PLOT_PX / (self.x1 - self.x0).max(self.y1 - self.y0)
    }
}

/// The values mapped to the ends of the colour map [unit of the values].
#[derive(Clone, Copy, Debug, PartialEq)]
pub(super) struct Range {
    /// Mapped to the first colour.
    pub lo: f64,
    /// Mapped to the last colour; above `lo`.
    pub hi: f64,
    /// Whether the colours follow log(v) (then `lo` > 0).
    pub log: bool,
}

impl Range {
    /// Where `v` lies: 0 at `lo`, 1 at `hi`, linear in v (in halves, so that a range near
    /// ±f64::MAX does not overflow) or in log(v).
    pub(super) fn fraction(&self, v: f64) -> f64 {
        match self.log {
            true => (v.ln() - self.lo.ln()) / (self.hi.ln() - self.lo.ln()),
            false => (v / 2.0 - self.lo / 2.0) / (self.hi / 2.0 - self.lo / 2.0),
        }
    }
}

/// The value a point is coloured with: none for a failed fit or a value that is not finite.
pub(super) fn shown(p: &MapPoint) -> Option<f64> {
    match p.mark {
        Mark::Failed => None,
        _ => p.value.filter(|v| v.is_finite()),
    }
}

/// How values are coloured and labelled.
pub(super) struct Colours {
    /// Min–max of the values shown ([`shown`]; `None`: there are none), padded by ±5 % (±1
    /// for 0) when they are all equal so that they take the middle colour.
    pub range: Option<Range>,
    /// The prefix of the colour bar's labels (none for a dimensionless quantity).
    pub prefix: Prefix,
    /// How many curves failed (no finite value, or a failed fit).
    pub failed: usize,
    /// How many curves have a value from a poor fit.
    pub poor: usize,
    /// A log scale was asked for, but a value is ≤ 0: the colours are linear.
    pub log_refused: bool,
}

impl Colours {
    pub(super) fn new(points: &[MapPoint], unit: &str, scale: ColourScale) -> Self {
        let finite = || points.iter().filter_map(shown);
        let failed = points.len() - finite().count();
        let poor = (points.iter())
            .filter(|p| p.mark == Mark::Poor && shown(p).is_some())
            .count();
        let lo = finite().min_by(f64::total_cmp);
        let hi = finite().max_by(f64::total_cmp);
        let wants_log = scale == ColourScale::Log;
        let log = wants_log && lo.is_some_and(|lo| lo > 0.0);
        let range = lo.zip(hi).map(|(lo, hi)| match (hi > lo, log) {
            (true, _) => Range { lo, hi, log },
            (false, true) => Range {
                lo: lo / 1.1,
                hi: hi * 1.1,
                log,
            },
            (false, false) => {
                let pad = if lo == 0.0 { 1.0 } else { 0.05 * lo.abs() };
                Range {
                    lo: lo - pad,
                    hi: hi + pad,
                    log,
                }
            }
        });
        let prefix = match (unit.is_empty(), range) {
            (false, Some(r)) => prefix_for(r.lo.abs().max(r.hi.abs()), &VALUE_PREFIXES),
            _ => NONE,
        };
        Colours {
            range,
            prefix,
            failed,
            poor,
            log_refused: wants_log && !log && range.is_some(),
        }
    }

    /// Whether the colours follow log(v).
    pub(super) fn log(&self) -> bool {
        self.range.is_some_and(|r| r.log)
    }

    /// The values' unit with its prefix (`kPa`), empty for a dimensionless quantity.
    pub(super) fn unit(&self, map: &HeatMap<'_>) -> String {
        match map.unit.is_empty() {
            true => String::new(),
            false => format!("{}{}", self.prefix.symbol, map.unit),
        }
    }

    /// `failed: 3 of 64`.
    pub(super) fn legend(&self, map: &HeatMap<'_>) -> String {
        format!("failed: {} of {}", self.failed, map.points.len())
    }

    /// `poor: 5 of 64`.
    pub(super) fn poor_legend(&self, map: &HeatMap<'_>) -> String {
        format!("poor: {} of {}", self.poor, map.points.len())
    }

    /// What the legend says of the scale, if anything: a log scale that could not be drawn.
    pub(super) fn scale_note(&self) -> Option<&'static str> {
        self.log_refused
            .then_some("linear scale: a value is ≤ 0 (no log)")
    }

    /// The colour of a finite value.
    pub(super) fn of(&self, v: f64) -> RGBColor {
        viridis(self.range.map_or(0.5, |r| r.fraction(v)))
    }

    /// The colour map's middle colour (the poor legend's swatch).
    pub(super) fn of_middle(&self) -> RGBColor {
        viridis(0.5)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use approx::assert_relative_eq;

    fn at(x_m: f64, y_m: f64, grid: Option<(usize, usize)>, value: Option<f64>) -> MapPoint {
        MapPoint {
            x_m,
            y_m,
            grid: grid.map(|(column, row)| GridIndex { column, row }),
            value,
            mark: Mark::None,
        }
    }

    #[test]
    fn the_pitch_is_position_over_index_or_the_smallest_gap() {
        // Grid 3 µm along x, 1 µm along y, with columns 1 and 2 missing.
        let g = [
            at(0.0, 0.0, Some((0, 0)), None),
            at(9e-6, 0.0, Some((3, 0)), None),
            at(0.0, 1e-6, Some((0, 1)), None),
        ];
        let p = pitch(&g);
        assert_relative_eq!(p.x, 3e-6, max_relative = 1e-12);
        assert_relative_eq!(p.y, 1e-6, max_relative = 1e-12);
        // Without indices: the smallest gap, 9 µm along x.
        let bare = g.map(|p| MapPoint { grid: None, ..p });
        assert_relative_eq!(pitch(&bare).x, 9e-6, max_relative = 1e-12);
        // Jitter below 1e-3 of the span is the same position.
        let jitter = [
            at(0.0, 0.0, None, None),
            at(1e-12, 5e-6, None, None),
            at(5e-6, 0.0, None, None),
        ];
        assert_relative_eq!(pitch(&jitter).x, 5e-6, max_relative = 1e-6);
        // One row: square cells of the row's pitch; one point: SINGLE_CELL_M.
        let row = [at(0.0, 2e-6, None, None), at(4e-7, 2e-6, None, None)];
        assert_eq!(pitch(&row), Pitch { x: 4e-7, y: 4e-7 });
        let one = [at(1.0, 1.0, Some((4, 4)), None)];
        assert_eq!(
            pitch(&one),
            Pitch {
                x: SINGLE_CELL_M,
                y: SINGLE_CELL_M
            }
        );
    }

    #[test]
    fn the_colour_range_is_min_to_max_of_the_finite_values() {
        let v = [
            Some(3.0),
            None,
            Some(f64::NAN),
            Some(-1.0),
            Some(f64::INFINITY),
        ];
        let points: Vec<MapPoint> = v.iter().map(|&v| at(0.0, 0.0, None, v)).collect();
        let c = Colours::new(&points, "Pa", ColourScale::Linear);
        assert_eq!(
            c.range,
            Some(Range {
                lo: -1.0,
                hi: 3.0,
                log: false
            })
        );
        assert_eq!(c.failed, 3);
        assert_eq!(c.prefix.symbol, "");
        assert_eq!(c.of(-1.0), viridis(0.0));
        assert_eq!(c.of(3.0), viridis(1.0));
        assert_eq!(c.of(1.0), viridis(0.5));
        // All equal: padded, in the middle colour.
        let same = [at(0.0, 0.0, None, Some(2e4)), at(1.0, 0.0, None, Some(2e4))];
        let c = Colours::new(&same, "Pa", ColourScale::Linear);
        assert_eq!(c.of(2e4), viridis(0.5));
        assert_eq!(c.prefix.symbol, "k");
        assert_eq!(
            c.unit(&super::super::HeatMap {
                title: "",
                quantity: "",
                unit: "Pa",
                points: &same,
                scale: ColourScale::Linear,
            }),
            "kPa"
        );
        let zero = [at(0.0, 0.0, None, Some(0.0))];
        assert_eq!(
            Colours::new(&zero, "N", ColourScale::Linear).range,
            Some(Range {
                lo: -1.0,
                hi: 1.0,
                log: false
            })
        );
        // No values: no range, no prefix.
        let none = [at(0.0, 0.0, None, None)];
        let c = Colours::new(&none, "N", ColourScale::Linear);
        assert_eq!((c.range, c.prefix.symbol, c.failed), (None, "", 1));
    }

    #[test]
    fn a_log_scale_colours_decades_evenly_and_refuses_values_below_zero() {
        let v = [Some(1e3), Some(1e4), Some(1e5)];
        let points: Vec<MapPoint> = v.iter().map(|&v| at(0.0, 0.0, None, v)).collect();
        let c = Colours::new(&points, "Pa", ColourScale::Log);
        assert!(c.log() && !c.log_refused && c.scale_note().is_none());
        assert_eq!(c.of(1e3), viridis(0.0));
        assert_eq!(c.of(1e5), viridis(1.0));
        assert_relative_eq!(c.range.unwrap().fraction(1e4), 0.5, max_relative = 1e-12);
        // A value ≤ 0: linear, and said so.
        let mut points = points;
        points[0].value = Some(-1.0);
        let c = Colours::new(&points, "Pa", ColourScale::Log);
        assert!(!c.log() && c.log_refused && c.scale_note().is_some());
        // A failed fit is not coloured whatever its value; a poor one is, and counted.
        points[0].mark = Mark::Failed;
        points[1].mark = Mark::Poor;
        let c = Colours::new(&points, "Pa", ColourScale::Log);
        assert!(c.log());
        assert_eq!((c.failed, c.poor), (1, 1));
        assert_eq!(shown(&points[0]), None);
    }
}
