//! A fitted force curve as the HTML report draws it ([`CurveSketch`]): a hundred or two of
//! its points, chosen as the SVG figures choose theirs ([`crate::decimate`], the M4 scheme)
//! on a coarse grid of columns that is densest in the zoom window, so that a 128 × 128 map's
//! report stays a few megabytes per thousand curves whatever the curves' lengths. The columns
//! keep every column's first, lowest, highest and last measured point; the model and the
//! residual are drawn at the same points, and the ends of every run of points inside or
//! outside the fitting range are kept so that the range is drawn where it is.

use crate::curve::Curve;
use crate::decimate::{polyline, Pixel};
use crate::zoom::Span;
use adhfit_core::error::Result;
use adhfit_fit::{FitReport, Fitted, Keep, Objective};

/// Columns of the grid inside the zoom window, per fitted segment.
const ZOOM_COLUMNS: f64 = 20.0;
/// Columns of the grid on each side of the zoom window, per fitted segment.
const SIDE_COLUMNS: f64 = 3.0;
/// A segment the fit left out (grey) gets this share of the columns.
const UNFITTED_SHARE: f64 = 0.5;
/// Rows of the grid: the force resolution of the columns' extremes.
const ROWS: f64 = 4096.0;
/// At most this many ends of runs inside or outside the fitting range are kept (a force
/// window on noisy data can flicker in and out of range).
const MAX_RUN_ENDS: usize = 400;

/// The model's pull-off in a sketch.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct PullOff {
    /// The kept point where it is.
    pub at: usize,
    /// Its depth F_A [N] below the model's baseline.
    pub force_n: f64,
}

/// The points of a fitted force curve that the report draws, in the order of the curve.
#[derive(Clone, Debug, PartialEq)]
pub struct CurveSketch {
    /// Overlap h − c [m] (c the fitted contact offset: the contact point is at 0).
    pub x: Vec<f64>,
    /// Measured force [N].
    pub data: Vec<f64>,
    /// Model force [N] (the residual is model − data).
    pub model: Vec<f64>,
    /// Whether each point entered the fit.
    pub in_fit: Vec<bool>,
    /// The first kept point of the retract (the approach is `..retract_start`).
    pub retract_start: usize,
    /// The zoom window [m] of overlap (the SVG figure's, [`crate::FittedCurve::zoom`]).
    pub zoom: Span,
    /// The overlap range [m] of the fitted points in the zoom, where the fitting range limits
    /// the indentation or the force.
    pub fitted: Option<Span>,
    /// The model's pull-off, where it attracts.
    pub pull_off: Option<PullOff>,
    /// Points of the whole curve.
    pub points: usize,
}

impl CurveSketch {
    /// The sketch of `c`.
    pub(crate) fn of(c: &Curve<'_>) -> Self {
        let n = c.x.len();
        let finite = |i: usize| c.x[i].is_finite() && c.data[i].is_finite();
        let ok: Vec<usize> = (0..n).filter(|&i| finite(i)).collect();
        let grid = Grid::new(c, &ok);
        let mut keep = Vec::new();
        for seg in [0..c.n_app, c.n_app..n] {
            let fitted = seg.clone().any(|i| c.in_fit[i]);
            let share = if fitted { 1.0 } else { UNFITTED_SHARE };
            let idx: Vec<usize> = seg.filter(|&i| finite(i)).collect();
            let px: Vec<Pixel> = idx.iter().map(|&i| grid.pixel(c, i, share)).collect();
            keep.extend(polyline(&px).into_iter().map(|j| idx[j]));
        }
        let ends = (1..n)
            .filter(|&i| c.in_fit[i] != c.in_fit[i - 1])
            .flat_map(|i| [i - 1, i])
            .filter(|&i| finite(i))
            .take(MAX_RUN_ENDS);
        keep.extend(ends);
        keep.extend(c.pull_off.map(|p| p.0));
        keep.sort_unstable();
        keep.dedup();
        let pick = |v: &[f64]| -> Vec<f64> { keep.iter().map(|&i| v[i]).collect() };
        CurveSketch {
            x: pick(&c.x),
            data: pick(&c.data),
            model: pick(&c.model),
            in_fit: keep.iter().map(|&i| c.in_fit[i]).collect(),
            retract_start: keep.partition_point(|&i| i < c.n_app),
            zoom: c.zoom,
            fitted: c.fitted_span(),
            pull_off: c.pull_off.and_then(|(i, force_n)| {
                Some(PullOff {
                    at: keep.binary_search(&i).ok()?,
                    force_n,
                })
            }),
            points: n,
        }
    }
}

/// The grid the columns are taken on: the overlap axis in three parts (before the zoom
/// window, the window, after it), the force in [`ROWS`] rows.
struct Grid {
    x: (f64, f64),
    zoom: Span,
    y: (f64, f64),
}

impl Grid {
    fn new(c: &Curve<'_>, ok: &[usize]) -> Self {
        let span = |v: &[f64]| {
            (ok.iter().map(|&i| v[i])).fold((f64::MAX, f64::MIN), |(a, b), x| (a.min(x), b.max(x)))
        };
        Grid {
            x: span(&c.x),
            zoom: c.zoom,
            y: span(&c.data),
        }
    }

    /// The cell of point `i` of `c`, with `share` of the columns.
    fn pixel(&self, c: &Curve<'_>, i: usize, share: f64) -> Pixel {
        let part = |x: f64, lo: f64, hi: f64, columns: f64| match hi > lo {
            true => (columns * share * (x - lo) / (hi - lo)).clamp(0.0, columns * share - 1e-9),
            false => 0.0,
        };
        let (x, z) = (c.x[i], self.zoom);
        let (side, zoom) = (SIDE_COLUMNS * share, ZOOM_COLUMNS * share);
        let column = if x < z.lo {
            part(x, self.x.0, z.lo, SIDE_COLUMNS)
        } else if x <= z.hi {
            side + part(x, z.lo, z.hi, ZOOM_COLUMNS)
        } else {
            side + zoom + part(x, z.hi, self.x.1, SIDE_COLUMNS)
        };
        let (y0, y1) = self.y;
        let row = match y1 > y0 {
            true => ROWS * (c.data[i] - y0) / (y1 - y0),
            false => 0.0,
        };
        (column.floor() as i32, row.round() as i32)
    }
}

/// The sketches of the force curves of `obj` at the solution of `report`, in order.
///
/// # Errors
/// Those of [`Objective::model_values`] at the solution.
pub fn sketches(obj: &Objective, report: &FitReport) -> Result<Vec<CurveSketch>> {
    let pred = obj.model_values(&report.solution)?;
    Ok((0..obj.experiments.len())
        .filter_map(|k| Curve::new(obj, report, k, &pred[k]))
        .map(|c| CurveSketch::of(&c))
        .collect())
}

/// What a batch keeps of each fit for its report ([`adhfit_fit::fit_batch_keeping`]): the
/// sketch of its curve (`None` if the model cannot be evaluated at the solution).
#[derive(Clone, Copy, Debug, Default)]
pub struct Sketcher;

impl Keep for Sketcher {
    type Kept = Option<CurveSketch>;
    fn keep(&self, fitted: &Fitted) -> Option<CurveSketch> {
        sketches(&fitted.objective, &fitted.report)
            .ok()?
            .into_iter()
            .next()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A Hertz-like curve of `n` points per segment with noise (a fixed linear congruential
    /// sequence) and a spike in the approach's baseline: overlap from −3 to 1 µm and back.
    fn curve(n: usize) -> (Vec<f64>, Vec<f64>, Vec<f64>, Vec<bool>) {
        let mut state: u64 = 7;
        let mut noise = || {
            state = state
                .wrapping_mul(6364136223846793005)
                .wrapping_add(1442695040888963407);
            ((state >> 33) as f64 / f64::from(1u32 << 31) - 0.5) * 4e-11
        };
        let mut x = Vec::new();
        for i in 0..n {
            x.push(-3e-6 + 4e-6 * i as f64 / (n - 1) as f64);
        }
        for i in 0..n {
            x.push(1e-6 - 4e-6 * i as f64 / (n - 1) as f64);
        }
        let model: Vec<f64> = x
            .iter()
            .map(|&h: &f64| 1e-3 * h.max(0.0).powf(1.5))
            .collect();
        let mut data: Vec<f64> = model.iter().map(|m| m + noise()).collect();
        data[n / 4] += 5e-10;
        // The fit takes the approach, less its first tenth.
        let in_fit = (0..2 * n).map(|i| i >= n / 10 && i < n).collect();
        (x, data, model, in_fit)
    }

    #[test]
    fn a_long_curve_keeps_a_few_hundred_points_with_its_extremes_and_range_ends() {
        let n = 10_000;
        let (x, data, model, in_fit) = curve(n);
        let c = Curve {
            name: "c",
            x: x.clone(),
            data: data.clone(),
            model: model.clone(),
            in_fit: in_fit.clone(),
            n_app: n,
            ranged: false,
            contact_tip: 0.0,
            zoom: Span {
                lo: -1.1e-6,
                hi: 1.05e-6,
            },
            pull_off: Some((3 * n / 2, 1e-10)),
        };
        let s = CurveSketch::of(&c);
        // At most 4 points per column of each segment (the retract, left out of the fit, has
        // half the columns), plus the range's two run ends on each side and the pull-off.
        let columns = ZOOM_COLUMNS + 2.0 * SIDE_COLUMNS;
        let bound = (4.0 * columns * (1.0 + UNFITTED_SHARE)) as usize + 4 + 1;
        assert!(s.x.len() <= bound, "{} points", s.x.len());
        assert!(s.x.len() >= columns as usize, "{} points", s.x.len());
        // The kept points are the curve's own (found by overlap and force), in order.
        let idx: Vec<usize> = (0..s.x.len())
            .map(|k| {
                let same = |i: usize| {
                    x[i].to_bits() == s.x[k].to_bits() && data[i].to_bits() == s.data[k].to_bits()
                };
                let i = (0..2 * n).find(|&i| same(i)).expect("a point of the curve");
                assert_eq!(s.model[k].to_bits(), model[i].to_bits());
                assert_eq!(s.in_fit[k], in_fit[i]);
                i
            })
            .collect();
        assert!(idx.windows(2).all(|w| w[0] < w[1]), "ascending");
        assert_eq!(s.retract_start, idx.partition_point(|&i| i < n));
        // Each segment's ends, its highest and lowest measured force (the spike among them)
        // and the ends of the fitted run are kept.
        for seg in [0..n, n..2 * n] {
            let hi = seg
                .clone()
                .max_by(|&a, &b| data[a].total_cmp(&data[b]))
                .unwrap();
            let lo = seg
                .clone()
                .min_by(|&a, &b| data[a].total_cmp(&data[b]))
                .unwrap();
            for i in [seg.start, seg.end - 1, hi, lo] {
                assert!(idx.contains(&i), "point {i} of {seg:?}");
            }
        }
        assert!(idx.contains(&(n / 4)), "the spike");
        for i in [n / 10 - 1, n / 10, n - 1] {
            assert!(idx.contains(&i), "range end {i}");
        }
        // The pull-off is a kept point.
        assert_eq!(idx[s.pull_off.unwrap().at], 3 * n / 2);
        // The zoom window is denser than the rest: at least a point per zoom column there.
        let zoomed = s.x[..s.retract_start]
            .iter()
            .filter(|&&h| c.zoom.contains(h))
            .count();
        assert!(zoomed >= ZOOM_COLUMNS as usize, "{zoomed} in the zoom");
    }

    #[test]
    fn a_short_curve_is_kept_whole() {
        let (x, data, model, in_fit) = curve(20);
        let c = Curve {
            name: "c",
            x,
            data,
            model,
            in_fit,
            n_app: 20,
            ranged: false,
            contact_tip: 0.0,
            zoom: Span {
                lo: -1e-6,
                hi: 1e-6,
            },
            pull_off: None,
        };
        let s = CurveSketch::of(&c);
        // 20 points per segment over up to 26 columns: few share a column, most are kept.
        assert!(s.x.len() >= 30 && s.x.len() <= 40, "{} of 40", s.x.len());
        assert_eq!(s.points, 40);
        assert!(s.pull_off.is_none());
    }
}
