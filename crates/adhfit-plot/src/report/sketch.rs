//! A fitted force curve as the HTML report draws it ([`CurveSketch`]): a hundred or two of
//! its points, chosen as the SVG figures choose theirs ([`crate::decimate`], the M4 scheme)
//! on a coarse grid of columns that is densest in the zoom window, so that a 128 × 128 map's
//! report stays a few megabytes per thousand curves whatever the curves' lengths. The columns
//! keep every column's first, lowest, highest and last measured point; the model and the
//! residual are drawn at the same points, with more points where the model bends (until the
//! line through the kept points lies within [`TOLERANCE_PX`] of the model's in the page's
//! panels), and the ends of every run of points inside or outside the fitting range are kept
//! so that the range is drawn where it is.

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
/// The model's line through the kept points stays this close [px] to the model's own.
const TOLERANCE_PX: f64 = 0.75;
/// The page's panels [px]: the zoom (and the residuals under it), and the whole curve.
const ZOOM_PANEL: (f64, f64) = (520.0, 250.0);
const WHOLE_PANEL: (f64, f64) = (520.0, 140.0);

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
        let keep = refine(c, &ok, keep);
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

/// `keep` (ascending) with the points that the line through the model's kept points needs to
/// stay within [`TOLERANCE_PX`] of the model, in each segment (Douglas–Peucker between each
/// pair of neighbours): in the zoom panel's pixels inside the zoom window, in the whole
/// curve's outside it.
fn refine(c: &Curve<'_>, ok: &[usize], keep: Vec<usize>) -> Vec<usize> {
    let span = |inside: bool| {
        let pick = (ok.iter().copied()).filter(|&i| !inside || c.zoom.contains(c.x[i]));
        let (mut x, mut y) = ((f64::MAX, f64::MIN), (f64::MAX, f64::MIN));
        for i in pick.filter(|&i| c.model[i].is_finite()) {
            x = (x.0.min(c.x[i]), x.1.max(c.x[i]));
            y = (
                y.0.min(c.model[i]).min(c.data[i]),
                y.1.max(c.model[i]).max(c.data[i]),
            );
        }
        (x, y)
    };
    let (zoom, whole) = (span(true), span(false));
    let scale = |(x, y): ((f64, f64), (f64, f64)), (w, h): (f64, f64)| {
        (w / (x.1 - x.0).max(1e-300), h / (y.1 - y.0).max(1e-300))
    };
    let (sz, sw) = (scale(zoom, ZOOM_PANEL), scale(whole, WHOLE_PANEL));
    // The model's distance [px] below or above the chord from a to b at point i.
    let off = |a: usize, b: usize, i: usize| {
        let (sx, sy) = match c.zoom.contains(c.x[i]) {
            true => sz,
            false => sw,
        };
        let (xa, xb, xi) = (c.x[a] * sx, c.x[b] * sx, c.x[i] * sx);
        let (ya, yb, yi) = (c.model[a] * sy, c.model[b] * sy, c.model[i] * sy);
        let (dx, dy) = (xb - xa, yb - ya);
        let len = (dx * dx + dy * dy).sqrt();
        match len > 0.0 {
            true => ((xi - xa) * dy - (yi - ya) * dx).abs() / len,
            false => ((xi - xa).powi(2) + (yi - ya).powi(2)).sqrt(),
        }
    };
    let fine = |i: usize| c.x[i].is_finite() && c.model[i].is_finite();
    let mut out = Vec::with_capacity(keep.len() * 2);
    for w in keep.windows(2) {
        let (a, b) = (w[0], w[1]);
        out.push(a);
        // No chord across the turn from approach to retract, or past a missing value.
        if (a < c.n_app) != (b < c.n_app) || !fine(a) || !fine(b) {
            continue;
        }
        let mut stack = vec![(a, b)];
        let mut added = Vec::new();
        while let Some((a, b)) = stack.pop() {
            let worst = (a + 1..b)
                .filter(|&i| fine(i))
                .map(|i| (i, off(a, b, i)))
                .max_by(|p, q| p.1.total_cmp(&q.1));
            if let Some((i, _)) = worst.filter(|w| w.1 > TOLERANCE_PX) {
                added.push(i);
                stack.push((a, i));
                stack.push((i, b));
            }
        }
        added.sort_unstable();
        out.extend(added);
    }
    out.extend(keep.last());
    out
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
    fn curve(n: usize, noise_n: f64) -> (Vec<f64>, Vec<f64>, Vec<f64>, Vec<bool>) {
        let mut state: u64 = 7;
        let mut noise = || {
            state = state
                .wrapping_mul(6364136223846793005)
                .wrapping_add(1442695040888963407);
            ((state >> 33) as f64 / f64::from(1u32 << 31) - 0.5) * 2.0 * noise_n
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

    /// The fitted curve of these series, its first `n_app` points the approach, zoomed on
    /// −1.1 to 1.05 µm.
    fn fitted<'a>(
        (x, data, model, in_fit): (&[f64], &[f64], &[f64], &[bool]),
        n_app: usize,
        pull_off: Option<(usize, f64)>,
    ) -> Curve<'a> {
        Curve {
            name: "c",
            x: x.to_vec(),
            data: data.to_vec(),
            model: model.to_vec(),
            in_fit: in_fit.to_vec(),
            n_app,
            ranged: false,
            contact_tip: 0.0,
            zoom: Span {
                lo: -1.1e-6,
                hi: 1.05e-6,
            },
            pull_off,
            depth: None,
        }
    }

    #[test]
    fn a_long_curve_keeps_a_few_hundred_points_with_its_extremes_and_range_ends() {
        let n = 10_000;
        let (x, data, model, in_fit) = curve(n, 2e-11);
        let c = fitted((&x, &data, &model, &in_fit), n, Some((3 * n / 2, 1e-10)));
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
    fn the_models_line_follows_the_model_where_it_bends() {
        // Without noise the columns keep only their ends: a step of 40 nm inside one of the
        // zoom's 100 nm columns needs more points.
        let n = 10_000;
        let (x, _, _, in_fit) = curve(n, 0.0);
        let model: Vec<f64> = x
            .iter()
            .map(|h| 1e-9 * ((h - 2e-7) / 2e-8).tanh())
            .collect();
        let data = model.clone();
        let c = fitted((&x, &data, &model, &in_fit), n, None);
        let s = CurveSketch::of(&c);
        // The kept approach points, found by their overlap among the approach's.
        let idx: Vec<usize> = (0..s.retract_start)
            .map(|k| {
                (0..n)
                    .find(|&i| x[i].to_bits() == s.x[k].to_bits())
                    .unwrap()
            })
            .collect();
        // The model's line through the kept approach points stays within 0.75 px of the
        // model at every approach point of the zoom, on a 520 × 250 px panel spanning the
        // zoom's overlaps and its forces.
        let inside: Vec<usize> = (0..n).filter(|&i| c.zoom.contains(x[i])).collect();
        let lo_hi = |v: &dyn Fn(usize) -> f64| {
            (inside.iter().map(|&i| v(i)))
                .fold((f64::MAX, f64::MIN), |(a, b), y| (a.min(y), b.max(y)))
        };
        let (x0, x1) = lo_hi(&|i| x[i]);
        let (y0, y1) = lo_hi(&|i| data[i].min(model[i]));
        let (_, y2) = lo_hi(&|i| data[i].max(model[i]));
        let px = |i: usize| {
            (
                520.0 * (x[i] - x0) / (x1 - x0),
                250.0 * (model[i] - y0) / (y2.max(y1) - y0),
            )
        };
        let kept_app: Vec<usize> = idx.iter().copied().filter(|&i| i < n).collect();
        for &i in &inside {
            let k = kept_app.partition_point(|&j| j <= i);
            if k == 0 || k == kept_app.len() || kept_app[k - 1] == i {
                continue;
            }
            let (a, b) = (px(kept_app[k - 1]), px(kept_app[k]));
            let p = px(i);
            let (dx, dy) = (b.0 - a.0, b.1 - a.1);
            let d = ((p.0 - a.0) * dy - (p.1 - a.1) * dx).abs() / (dx * dx + dy * dy).sqrt();
            assert!(d <= 0.75 + 1e-9, "point {i}: {d:.2} px off the line");
        }
    }

    #[test]
    fn a_short_curve_is_kept_whole() {
        let (x, data, model, in_fit) = curve(20, 2e-11);
        let c = fitted((&x, &data, &model, &in_fit), 20, None);
        let s = CurveSketch::of(&c);
        // 20 points per segment over up to 26 columns: few share a column, most are kept.
        assert!(s.x.len() >= 30 && s.x.len() <= 40, "{} of 40", s.x.len());
        assert_eq!(s.points, 40);
        assert!(s.pull_off.is_none());
    }
}
