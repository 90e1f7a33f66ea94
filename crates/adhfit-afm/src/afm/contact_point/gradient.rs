//! The gradient contact point: where the smoothed force gradient, going back from the deepest
//! point, falls to the baseline's own gradient (after nanite's `gradient_zero_crossing`).

use crate::afm::contact_point::method::ContactEstimate;
use crate::afm::curve::MIN_POINTS;
use crate::afm::robust::{median, robust_scale};

/// Points of the moving averages of the gradient method for an n-point approach: 1 % of the
/// points, at least 5 (nanite's filter size).
pub(crate) fn gradient_window(n: usize) -> usize {
    (n / 100).max(5)
}

/// The centred moving average of `v` over `w` points (fewer at the ends), by prefix sums.
fn moving_average(v: &[f64], w: usize) -> Vec<f64> {
    let n = v.len();
    let half = w / 2;
    let mut sum = Vec::with_capacity(n + 1);
    sum.push(0.0);
    for (i, x) in v.iter().enumerate() {
        sum.push(sum[i] + x);
    }
    (0..n)
        .map(|i| {
            let (a, b) = (i.saturating_sub(half), (i + half + 1).min(n));
            (sum[b] - sum[a]) / (b - a) as f64
        })
        .collect()
}

/// The gradient method: the force smoothed by a moving average of w = [`gradient_window`]
/// points, its gradient dF/dh as the difference across w points, smoothed again. The
/// baseline's gradient g₀ (a tilt) and its scatter s_g are the median and robust standard
/// deviation over the far fifth of the approach. Going back from the deepest point, the
/// contact is where the gradient first falls to g₀ + max(5 s_g, 1 % of its peak above g₀):
/// nanite's criterion (1 % of the peak), measured from the baseline's gradient instead of 0
/// and above the gradient's noise. The Hertz gradient rises as √(h − c) from the contact, so
/// the threshold is met a few nanometres past it; at a jump-in the gradient changes sign at
/// the minimum. Going back from the deepest point, slow drift of the baseline before the
/// contact (the gradient wandering about g₀) does not enter. The baseline is g₀ h plus the
/// median of F − g₀ h over the far fifth.
pub(crate) fn gradient(h: &[f64], f: &[f64]) -> ContactEstimate {
    let n = h.len();
    let w = gradient_window(n);
    let half = (w / 2).max(1);
    let fs = moving_average(f, w);
    let raw: Vec<f64> = (0..n)
        .map(|i| {
            let (a, b) = (i.saturating_sub(half), (i + half).min(n - 1));
            let dh = h[b] - h[a];
            if dh > 0.0 {
                (fs[b] - fs[a]) / dh
            } else {
                0.0
            }
        })
        .collect();
    let g = moving_average(&raw, w);
    let far = (n / 5).max(MIN_POINTS).min(n);
    let g0 = median(&mut g[..far].to_vec());
    let s_g = robust_scale(&g[..far]);
    let peak = g.iter().fold(f64::NEG_INFINITY, |a, &x| a.max(x)) - g0;
    let threshold = (5.0 * s_g).max(0.01 * peak);
    let at = (0..n).rev().find(|&i| g[i] - g0 <= threshold).unwrap_or(0);
    let offset: Vec<f64> = (0..far).map(|i| f[i] - g0 * h[i]).collect();
    ContactEstimate {
        contact_m: h[at],
        baseline_n: median(&mut offset.clone()),
        slope_n_m: Some(g0),
    }
}
