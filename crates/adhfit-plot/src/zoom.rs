//! The zoom of a fitted force curve's figure: the contact region, from as far before the
//! fitted contact point as the probe went past it (or as far as the attraction reaches, if
//! that is farther) to the deepest overlap.

/// An overlap range [m] in model coordinates h − c (c the fitted contact offset).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Span {
    /// Lower end [m].
    pub lo: f64,
    /// Upper end [m].
    pub hi: f64,
}

impl Span {
    /// True when `x` [m] lies in the span (ends included).
    pub fn contains(&self, x: f64) -> bool {
        self.lo <= x && x <= self.hi
    }
}

/// A force curve after a fit, every slice one value per data point, baselines removed.
#[derive(Clone, Copy, Debug)]
pub struct FittedCurve<'a> {
    /// Model overlap h − c [m] (c the fitted contact offset).
    pub overlap: &'a [f64],
    /// Measured force minus the fitted baseline (offset, slope, retract offset) [N].
    pub force: &'a [f64],
    /// Model force minus the same baseline: the contact force [N].
    pub model: &'a [f64],
    /// Index of the first retract point (the approach is `..retract_start`).
    pub retract_start: usize,
}

/// A zoom wider than this fraction of the whole curve shows the whole curve.
const WHOLE: f64 = 0.8;
/// Margin on each side of the zoom, as a fraction of its width before the margin.
const MARGIN: f64 = 0.05;
/// The model counts as attracting where its contact force exceeds this fraction of its
/// largest magnitude (the laws have compact support; this only absorbs rounding).
const MODEL_TOL: f64 = 1e-3;
/// A dip of the measured force below the baseline before contact counts as attraction when
/// deeper than this many noise σ ...
const DIP_SIGMAS: f64 = 5.0;
/// ... and than this fraction of the largest measured |force|.
const DIP_FRACTION: f64 = 0.05;

impl FittedCurve<'_> {
    /// The zoom window [m] of overlap h − c: from −max(d, r) to d, d the deepest overlap and
    /// r the attraction range (the farthest point before contact where the model's contact
    /// force is not zero, or where the approach or the retract has its deepest dip below its
    /// own far baseline, if that dip stands out of the noise by 5 σ and 5 % of the largest
    /// force),
    /// widened by 5 % on each side and kept within the whole curve's range padded by 5 %.
    /// A curve the fit leaves out of contact (d ≤ 0), or whose zoom would span more than 80 %
    /// of it, is shown whole.
    pub fn zoom(&self) -> Span {
        let n = self
            .overlap
            .len()
            .min(self.force.len())
            .min(self.model.len());
        let ok: Vec<usize> = (0..n)
            .filter(|&i| {
                self.overlap[i].is_finite()
                    && self.force[i].is_finite()
                    && self.model[i].is_finite()
            })
            .collect();
        let (w0, w1) = crate::range(ok.iter().map(|&i| self.overlap[i]));
        let whole = Span { lo: w0, hi: w1 };
        let depth = ok.iter().map(|&i| self.overlap[i]).fold(f64::MIN, f64::max);
        if ok.is_empty() || depth <= 0.0 {
            return whole;
        }
        let before: Vec<usize> = ok
            .iter()
            .copied()
            .filter(|&i| self.overlap[i] < 0.0)
            .collect();
        let peak = |v: &[f64]| ok.iter().fold(0.0f64, |m, &i| m.max(v[i].abs()));
        let model_tol = MODEL_TOL * peak(self.model);
        let r_model = before
            .iter()
            .filter(|&&i| self.model[i].abs() > model_tol)
            .map(|&i| -self.overlap[i])
            .fold(0.0, f64::max);
        let finite: Vec<f64> = ok.iter().map(|&i| self.force[i]).collect();
        let sigma = adhfit_afm::afm::noise_estimate(&finite);
        let dip_tol = (DIP_SIGMAS * sigma).max(DIP_FRACTION * peak(self.force));
        // Each segment's dip below its own far baseline (the median of its far fifth: the
        // approach's first, the retract's last), which a drag offset between the segments
        // that the fit did not take out leaves alone.
        let rs = self.retract_start.min(n);
        let r_data = [(0..rs, true), (rs..n, false)]
            .into_iter()
            .filter_map(|(seg, approach)| {
                let pts: Vec<usize> = ok.iter().copied().filter(|i| seg.contains(i)).collect();
                let far = (pts.len() / 5).max(1);
                let far = match approach {
                    true => pts.get(..far)?,
                    false => pts.get(pts.len().checked_sub(far)?..)?,
                };
                let mut base: Vec<f64> = far.iter().map(|&i| self.force[i]).collect();
                let base = adhfit_afm::afm::median(&mut base);
                before
                    .iter()
                    .filter(|i| seg.contains(i))
                    .min_by(|&&a, &&b| self.force[a].total_cmp(&self.force[b]))
                    .filter(|&&i| base - self.force[i] > dip_tol)
                    .map(|&i| -self.overlap[i])
            })
            .fold(0.0, f64::max);
        let reach = depth.max(r_model).max(r_data);
        let pad = MARGIN * (reach + depth);
        let zoom = Span {
            lo: (-reach - pad).max(whole.lo),
            hi: (depth + pad).min(whole.hi),
        };
        match zoom.hi - zoom.lo > WHOLE * (whole.hi - whole.lo) {
            true => whole,
            false => zoom,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use approx::assert_relative_eq;

    /// Points per segment of [`hertz`].
    const N: usize = 2000;

    /// A Hertz curve in data coordinates: approach from −20 µm to the contact point c₀
    /// and on to c₀ + 500 nm, back the same way (N points each); F = k (h − c₀)^{3/2}.
    fn hertz(c0: f64) -> (Vec<f64>, Vec<f64>) {
        let n = N;
        let (start, end) = (-20e-6, c0 + 500e-9);
        let mut h: Vec<f64> = (0..n)
            .map(|i| start + (end - start) * i as f64 / (n - 1) as f64)
            .collect();
        let back: Vec<f64> = h.iter().rev().copied().collect();
        h.extend(back);
        let f = h
            .iter()
            .map(|&h| {
                let d = h - c0;
                if d > 0.0 {
                    2.0 * d * d.sqrt()
                } else {
                    0.0
                }
            })
            .collect();
        (h, f)
    }

    /// The zoom of a curve whose retract starts at point `rs`.
    fn zoom(x: &[f64], f: &[f64], model: &[f64], rs: usize) -> Span {
        FittedCurve {
            overlap: x,
            force: f,
            model,
            retract_start: rs,
        }
        .zoom()
    }

    #[test]
    fn the_zoom_spans_the_contact_region_of_a_known_contact_point() {
        let c0 = 3e-6;
        let (h, f) = hertz(c0);
        // The fitted contact offset is the true one: the overlap is h − c₀.
        let x: Vec<f64> = h.iter().map(|h| h - c0).collect();
        let z = zoom(&x, &f, &f, N);
        let depth = 500e-9;
        assert!(
            z.contains(0.0) && z.contains(depth * (1.0 - 1e-12)),
            "{z:?}"
        );
        // From −d to d with 5 % of 2d on either side.
        assert_relative_eq!(z.lo, -depth - 0.1 * depth, max_relative = 1e-9);
        assert_relative_eq!(z.hi, depth + 0.1 * depth, max_relative = 1e-9);
        // The 23 µm of baseline before contact are left to the overview.
        assert!(z.lo > -2.0 * depth);
    }

    #[test]
    fn attraction_farther_out_than_the_indentation_widens_the_zoom() {
        let c0 = 3e-6;
        let (h, mut f) = hertz(c0);
        let x: Vec<f64> = h.iter().map(|h| h - c0).collect();
        let model = f.clone();
        // A pull-off 2 µm before contact on the retract: a dip of −1 nN (the indentation's
        // force peak is 2 × (5e-7)^{3/2} ≈ 7e-10, so it is the largest force here).
        let i_dip = (N..x.len())
            .min_by(|&a, &b| (x[a] + 2e-6).abs().total_cmp(&(x[b] + 2e-6).abs()))
            .unwrap();
        f[i_dip] = -1e-9;
        let z = zoom(&x, &f, &model, N);
        assert!(z.contains(x[i_dip]) && z.contains(0.0), "{z:?}");
        let want = x[i_dip] - 0.05 * (-x[i_dip] + 500e-9);
        assert_relative_eq!(z.lo, want, max_relative = 1e-9);
        // The model's own attraction counts as well: an attractive tail down to −1 µm.
        let tail: Vec<f64> = x
            .iter()
            .zip(&model)
            .map(|(&x, &m)| if (-1e-6..0.0).contains(&x) { -1e-10 } else { m })
            .collect();
        let z = zoom(&x, &tail, &tail, N);
        let first = x
            .iter()
            .copied()
            .filter(|&x| x >= -1e-6)
            .fold(f64::MAX, f64::min);
        assert_relative_eq!(z.lo, first - 0.05 * (-first + 500e-9), max_relative = 1e-9);
    }

    #[test]
    fn noise_and_a_retract_offset_do_not_widen_the_zoom() {
        let c0 = 3e-6;
        let (h, f) = hertz(c0);
        let x: Vec<f64> = h.iter().map(|h| h - c0).collect();
        let clean = zoom(&x, &f, &f, N);
        // Alternating ±σ noise with one −3 σ point far out: not a dip.
        let sigma = 1e-12;
        let mut noisy: Vec<f64> = f
            .iter()
            .enumerate()
            .map(|(i, f)| f + if i % 2 == 0 { sigma } else { -sigma })
            .collect();
        noisy[100] = -3.0 * sigma;
        assert_eq!(zoom(&x, &noisy, &f, N), clean);
        // The whole retract some 20 % of the peak force below the fitted baseline (drag the
        // fit left in), a little more the farther out: its lowest point is at its far end,
        // but its own baseline is as low, so there is no dip.
        let peak = f.iter().fold(0.0f64, |m, &f| m.max(f));
        let drag = |i: usize| 0.2 * peak * (1.0 + 0.01 * (i - N) as f64 / N as f64);
        let dragged: Vec<f64> = (0..x.len())
            .map(|i| if i >= N { f[i] - drag(i) } else { f[i] })
            .collect();
        assert_eq!(zoom(&x, &dragged, &f, N), clean);
    }

    #[test]
    fn a_curve_out_of_contact_is_shown_whole() {
        let x: Vec<f64> = (0..100).map(|i| -1e-6 + 1e-8 * i as f64).collect();
        let f = vec![0.0; 100];
        let (lo, hi) = crate::range(x.iter().copied());
        assert_eq!(zoom(&x, &f, &f, 50), Span { lo, hi });
        // A curve that is mostly contact: the zoom would be nearly all of it.
        let (h, f) = hertz(0.0);
        let short: Vec<usize> = (0..h.len()).filter(|&i| h[i] > -400e-9).collect();
        let x: Vec<f64> = short.iter().map(|&i| h[i]).collect();
        let f: Vec<f64> = short.iter().map(|&i| f[i]).collect();
        let (lo, hi) = crate::range(x.iter().copied());
        assert_eq!(zoom(&x, &f, &f, x.len() / 2), Span { lo, hi });
        // Nothing finite, or a retract start past the end: no panic.
        let nan = [f64::NAN; 3];
        let z = zoom(&nan, &nan, &nan, 1);
        assert!(z.lo < z.hi);
        let (h, f) = hertz(0.0);
        assert!(zoom(&h, &f, &f, 10 * N).contains(0.0));
    }
}
