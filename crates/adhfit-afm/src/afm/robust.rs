//! Robust statistics of force data: the median, a robust standard deviation (clipped,
//! consistent for normal data) and the resolution floor of σ, shared by the curve features and
//! the noise estimate.

/// Points farther than this many robust σ from the baseline line are left out of the
/// standard deviation (spikes, a stray jump-in): the clip of [`robust_scale`].
pub(crate) const CLIP: f64 = 3.5;

/// The standard deviation of a unit normal truncated at ±[`CLIP`]:
/// sqrt(1 − 2cφ(c)/(2Φ(c) − 1)) at c = 3.5, with φ(3.5) = 8.7268e-4 and
/// 2Φ(3.5) − 1 = 0.999535 (a clipped normal sample is that much narrower).
pub(crate) const CLIPPED_SD: f64 = 0.996_940;

/// The median of `v` (reordered in place); 0 for an empty slice.
pub fn median(v: &mut [f64]) -> f64 {
    if v.is_empty() {
        return 0.0;
    }
    let mid = v.len() / 2;
    *v.select_nth_unstable_by(mid, f64::total_cmp).1
}

/// A robust standard deviation [unit of `r`] of the values `r`: the standard deviation of
/// those within [`CLIP`] = 3.5 scales of their centre, divided by that of a unit normal
/// clipped there (0.99694), iterated from 1.4826 × the median absolute deviation until it
/// settles. For normal data it is consistent and about 97 % efficient (the MAD alone is
/// 37 % efficient: its σ would scatter 1.6 times as much); points farther out than the clip
/// (spikes) do not count.
pub(super) fn robust_scale(r: &[f64]) -> f64 {
    if r.is_empty() {
        return 0.0;
    }
    let mut centre = median(&mut r.to_vec());
    let mut dev: Vec<f64> = r.iter().map(|x| (x - centre).abs()).collect();
    let mut s = 1.4826 * median(&mut dev);
    for _ in 0..20 {
        if s.is_nan() || s <= 0.0 {
            return s.max(0.0);
        }
        let kept: Vec<f64> = r
            .iter()
            .copied()
            .filter(|x| (x - centre).abs() <= CLIP * s)
            .collect();
        let n = kept.len() as f64;
        if kept.len() < 2 {
            return s;
        }
        let mean = kept.iter().sum::<f64>() / n;
        let var = kept.iter().map(|x| (x - mean) * (x - mean)).sum::<f64>() / (n - 1.0);
        let next = var.sqrt() / CLIPPED_SD;
        let settled = (next - s).abs() <= 1e-9 * s;
        (centre, s) = (mean, next);
        if settled {
            break;
        }
    }
    s
}

/// The smallest noise σ [N] a curve is credited with: the quantisation noise q/√12 of a 24-bit
/// converter spanning the curve's forces, q = (max − min)/2²⁴, about 1.7e-8 of the span. No
/// instrument resolves a force more finely, and a noiseless (synthetic, or rounded) curve
/// would otherwise be weighed with a σ of rounding errors (1e-21 N), against which any model
/// misfits.
pub(super) fn resolution_floor(force: &[f64]) -> f64 {
    let (lo, hi) = (force.iter()).fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), &x| {
        (a.min(x), b.max(x))
    });
    let span = if hi > lo { hi - lo } else { 0.0 };
    (span / (16_777_216.0 * 12f64.sqrt())).max(f64::MIN_POSITIVE)
}
