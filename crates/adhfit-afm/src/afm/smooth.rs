//! Height smoothing before a fit (`--smooth-height`, issue 28): nanite 4.2.3's `smooth_height`
//! preprocessing step (`nanite.preproc.preproc_smooth_height`), which makes the height
//! monotonic in each segment with `nanite.smooth.smooth_axis_monotone`, reproduced step by
//! step on the curve's overlaps (nanite smooths the tip position; h = ±tip, and every step
//! below commutes exactly with the sign):
//!
//! 1. a median filter of 15 points, the edges repeated (`scipy.ndimage.median_filter(data,
//!    size=15, mode="nearest")`);
//! 2. while the filtered values' gradient (`np.gradient`: central differences inside, one-sided
//!    at the ends) has entries of both signs, the window doubled plus one (15, 31, 63, …; nanite
//!    warns `DoubledSmoothingWindowWarning`) and the raw data filtered again;
//! 3. while two values are equal, the first run of equal neighbours spread over the step to
//!    the next value: the k-th repeat (k = 1, 2, …, m of them) raised by (next − first)/(m + 5)
//!    · k, with `first` read after the first repeat moved, as nanite's loop reads it; a run at
//!    the end moves the last value by a tenth of the first step, once per repeat;
//! 4. at most 1000 passes of step 3, as nanite's `max_iter` (it then raises `ValueError`).
//!
//! Where nanite would double the window without end (a segment no median makes monotonic),
//! this stops once the window exceeds the segment's points and refuses the curve.

use serde::Serialize;

use crate::afm::robust::median;
use crate::afm::ForceCurve;

/// nanite's first window [points].
const WINDOW: usize = 15;

/// nanite's `max_iter`: passes of the spreading of equal values.
const MAX_PASSES: usize = 1000;

/// The windows a curve's height was smoothed with (step 2 may have doubled them).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize)]
pub struct HeightSmoothing {
    /// The approach's median window [points]; `None` for a curve without approach.
    pub approach_window: Option<usize>,
    /// The retract's median window [points]; `None` for a curve without retract.
    pub retract_window: Option<usize>,
}

/// Smooths the overlaps of `curve`'s approach and retract in place as nanite's
/// `smooth_height` does (module documentation).
///
/// # Errors
/// A message naming the segment where no window up to its length makes it monotonic, or
/// where 1000 passes leave equal values.
pub fn smooth_height(curve: &mut ForceCurve) -> Result<HeightSmoothing, String> {
    let rs = curve.retract_start.min(curve.h.len());
    let (approach, retract) = curve.h.split_at_mut(rs);
    let window = |name: &str, seg: &mut [f64]| -> Result<Option<usize>, String> {
        if seg.is_empty() {
            return Ok(None);
        }
        let (smooth, w) = smooth_monotone(seg).map_err(|e| format!("the {name}'s height {e}"))?;
        seg.copy_from_slice(&smooth);
        Ok(Some(w))
    };
    Ok(HeightSmoothing {
        approach_window: window("approach", approach)?,
        retract_window: window("retract", retract)?,
    })
}

/// nanite's `smooth_axis_monotone(data, window=15)`: the smoothed values and the window used.
fn smooth_monotone(data: &[f64]) -> Result<(Vec<f64>, usize), String> {
    let mut window = WINDOW;
    let mut smooth = median_filter(data, window);
    while !monotone(&smooth) {
        window = 2 * window + 1;
        if window > 2 * data.len() + 1 {
            return Err(format!(
                "is not monotonic at any median window up to {} points (nanite's \
                 smooth_height would not end)",
                (window - 1) / 2
            ));
        }
        smooth = median_filter(data, window);
    }
    for _ in 0..MAX_PASSES {
        if distinct(&smooth) {
            return Ok((smooth, window));
        }
        spread_first_run(&mut smooth);
    }
    Err(format!(
        "keeps equal values after {MAX_PASSES} passes of nanite's smooth_height (its \
         max_iter): too few distinct heights to make it strictly monotonic"
    ))
}

/// The median of the `window` points around each point (`window` odd), the edge values
/// repeated beyond the ends (`scipy.ndimage.median_filter(..., mode="nearest")`).
fn median_filter(data: &[f64], window: usize) -> Vec<f64> {
    let half = (window / 2) as isize;
    let last = data.len() as isize - 1;
    let mut buf = Vec::with_capacity(window);
    (0..data.len() as isize)
        .map(|i| {
            buf.clear();
            buf.extend((i - half..=i + half).map(|j| data[j.clamp(0, last) as usize]));
            median(&mut buf)
        })
        .collect()
}

/// Whether `np.gradient(s)` has no two entries of opposite signs (nanite tests
/// |Σ g| = Σ |g|).
fn monotone(s: &[f64]) -> bool {
    let n = s.len();
    if n < 2 {
        return true;
    }
    let g = |i: usize| match i {
        0 => s[1] - s[0],
        i if i == n - 1 => s[n - 1] - s[n - 2],
        i => s[i + 1] - s[i - 1],
    };
    let (mut up, mut down) = (false, false);
    for i in 0..n {
        let d = g(i);
        up |= d > 0.0;
        down |= d < 0.0;
    }
    !(up && down)
}

/// Whether the values of `s` are all different (`np.unique(s).size == s.size`).
#[expect(
    clippy::float_cmp,
    reason = "nanite asks for distinct values, exactly: equal ones are what it spreads"
)]
fn distinct(s: &[f64]) -> bool {
    let mut v = s.to_vec();
    v.sort_by(f64::total_cmp);
    v.windows(2).all(|w| w[0] != w[1])
}

/// One pass of nanite's loop over equal values: the first run of equal neighbours (the
/// indices of its repeats, after its first value) spread towards the next value, or, at the
/// end, the last value moved by a tenth of the first step per repeat.
#[expect(
    clippy::float_cmp,
    reason = "nanite's loop finds runs of exactly equal neighbours"
)]
fn spread_first_run(s: &mut [f64]) {
    let n = s.len();
    let mut equal = Vec::new();
    for ii in 0..n.saturating_sub(1) {
        if s[ii + 1] == s[ii] {
            equal.push(ii + 1);
        } else if !equal.is_empty() {
            break;
        }
    }
    let (Some(&first), Some(&last)) = (equal.first(), equal.last()) else {
        return;
    };
    let m = equal.len() as f64;
    for (count, &idx) in equal.iter().enumerate() {
        if last + 1 < n {
            s[idx] += (s[last + 1] - s[first]) / (m + 5.0) * (count + 1) as f64;
        } else {
            let dx = (s[1] - s[0]) / 10.0;
            s[n - 1] += dx;
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// nanite's own cases (tests/test_smooth.py): three plateaus of 30 become strictly
    /// increasing at window 5's doubling-free start; the values spread by the rule's
    /// closed form: a run after `a` of m repeats before `b` gets a + (b − a')/(m + 5) k.
    #[test]
    fn plateaus_are_spread_as_nanite_spreads_them() {
        // Two values then a repeat: [0, 1, 1, 2]: the repeat (index 2) moves by (2 − 1)/6.
        let mut s = vec![0.0, 1.0, 1.0, 2.0];
        spread_first_run(&mut s);
        assert_eq!(s, vec![0.0, 1.0, 1.0 + 1.0 / 6.0, 2.0]);
        // Two repeats: the second reads the first after it moved.
        let mut s = vec![0.0, 0.0, 0.0, 3.0];
        spread_first_run(&mut s);
        let a = 3.0 / 7.0;
        assert_eq!(s, vec![0.0, a, (3.0 - a) / 7.0 * 2.0, 3.0]);
        // A run at the end: the last value moves by a tenth of the first step per repeat.
        let mut s = vec![0.0, 1.0, 1.0, 1.0];
        spread_first_run(&mut s);
        assert_eq!(s, vec![0.0, 1.0, 1.0, 1.0 + 0.1 + 0.1]);
        let plateaus: Vec<f64> = (0..90).map(|i| (i / 30) as f64).collect();
        let (s, w) = smooth_monotone(&plateaus).unwrap();
        assert_eq!(w, WINDOW);
        assert!(distinct(&s) && s.windows(2).all(|p| p[0] < p[1]), "{s:?}");
    }

    /// The median filter against its definition written out by hand at the edges, and the
    /// window doubled where a dip survives it; a segment no median can make monotonic is
    /// refused.
    #[test]
    fn the_median_filter_repeats_the_edges_and_the_window_doubles() {
        let d = [5.0, 1.0, 4.0, 2.0, 3.0, 9.0, 0.0];
        // Window 3: the first point sees [5, 5, 1], the last [9, 0, 0].
        assert_eq!(
            median_filter(&d, 3),
            vec![5.0, 4.0, 2.0, 3.0, 3.0, 3.0, 0.0]
        );
        let mut dip: Vec<f64> = (0..60).map(f64::from).collect();
        for x in &mut dip[20..40] {
            *x = 10.0;
        }
        let (_, w) = smooth_monotone(&dip).unwrap();
        assert_eq!(w, 2 * WINDOW + 1);
        let vee: Vec<f64> = (0..40).map(|i| f64::from((i - 20_i32).abs())).collect();
        assert!(smooth_monotone(&vee).unwrap_err().contains("not monotonic"));
    }
}
