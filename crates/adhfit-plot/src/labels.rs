//! Labelling numbers on axes and colour bars: round tick values (1, 2 or 5 × 10ⁿ) labelled
//! by their step (SI prefixes and significant digits: `adhfit_core::si`).

/// Round tick values and the decimals that label them.
#[derive(Debug, Default, PartialEq)]
pub(crate) struct Ticks {
    /// Ascending, inside the range.
    pub values: Vec<f64>,
    /// Decimals of the step.
    pub decimals: usize,
}

impl Ticks {
    /// The label of `v`.
    pub(crate) fn label(&self, v: f64) -> String {
        format!("{v:.*}", self.decimals)
    }
}

/// About `target` ticks in `[lo, hi]` at multiples of 1, 2 or 5 × 10ⁿ (at most 51; none for
/// an empty or non-finite range).
pub(crate) fn ticks(lo: f64, hi: f64, target: f64) -> Ticks {
    let raw = (hi - lo) / target.max(1.0);
    if !(raw.is_finite() && raw > 0.0) {
        return Ticks::default();
    }
    let mag = 10f64.powf(raw.log10().floor());
    let step = [1.0, 2.0, 5.0, 10.0]
        .into_iter()
        .map(|m| m * mag)
        .find(|&s| s >= raw * (1.0 - 1e-9))
        .unwrap_or(10.0 * mag);
    let (first, last) = ((lo / step).ceil(), (hi / step).floor());
    let values = (0..=((last - first).clamp(0.0, 50.0) as usize))
        .map(|k| (first + k as f64) * step)
        .filter(|&v| v <= hi + 1e-9 * step)
        .map(|v| if v.abs() < 1e-9 * step { 0.0 } else { v })
        .collect();
    let decimals = (-step.log10().floor()).clamp(0.0, 15.0) as usize;
    Ticks { values, decimals }
}

/// Ticks of a logarithmic axis over `[lo, hi]` (both > 0): the powers of ten inside it, with
/// 2 and 5 × 10ⁿ as well while that gives at most about `target`; the linear [`ticks`] where
/// fewer than two such values fall inside (a range narrower than a factor 2 or 3). Labelled
/// with the decimals of the smallest.
pub(crate) fn log_ticks(lo: f64, hi: f64, target: f64) -> Ticks {
    if !(lo.is_finite() && hi.is_finite() && lo > 0.0 && hi > lo) {
        return Ticks::default();
    }
    let inside = |mantissas: &[f64]| -> Vec<f64> {
        let (first, last) = (lo.log10().floor() as i32, hi.log10().ceil() as i32);
        (first..=last)
            .flat_map(|n| mantissas.iter().map(move |m| m * 10f64.powi(n)))
            .filter(|&v| v >= lo * (1.0 - 1e-9) && v <= hi * (1.0 + 1e-9))
            .take(60)
            .collect()
    };
    let values = [&[1.0, 2.0, 5.0][..], &[1.0, 3.0][..], &[1.0][..]]
        .into_iter()
        .map(inside)
        .find(|v| v.len() as f64 <= target.max(2.0))
        .unwrap_or_else(|| inside(&[1.0]));
    if values.len() < 2 {
        return ticks(lo, hi, target);
    }
    let decimals = (-values[0].log10().floor()).clamp(0.0, 15.0) as usize;
    Ticks { values, decimals }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn log_ticks_are_decades_and_their_halves() {
        assert_eq!(log_ticks(1.0, 100.0, 3.0).values, vec![1.0, 10.0, 100.0]);
        assert_eq!(
            log_ticks(1.0, 100.0, 5.0).values,
            vec![1.0, 3.0, 10.0, 30.0, 100.0]
        );
        let t = log_ticks(1.0, 100.0, 10.0);
        assert_eq!(t.values, vec![1.0, 2.0, 5.0, 10.0, 20.0, 50.0, 100.0]);
        assert_eq!(t.decimals, 0);
        let t = log_ticks(0.15, 30.0, 10.0);
        assert_eq!(t.values, vec![0.2, 0.5, 1.0, 2.0, 5.0, 10.0, 20.0]);
        assert_eq!(t.label(0.2), "0.2");
        // Narrower than a factor 2: linear ticks.
        assert_eq!(log_ticks(3.0, 4.0, 5.0), ticks(3.0, 4.0, 5.0));
        assert_eq!(log_ticks(-1.0, 4.0, 5.0), Ticks::default());
    }

    #[test]
    fn ticks_are_round_inside_the_range_and_labelled_by_their_step() {
        let t = ticks(0.0, 10.0, 5.0);
        assert_eq!(t.values, vec![0.0, 2.0, 4.0, 6.0, 8.0, 10.0]);
        assert_eq!(t.decimals, 0);
        let t = ticks(-0.27, 0.33, 4.0);
        assert_eq!(t.decimals, 1);
        let labels: Vec<String> = t.values.iter().map(|&v| t.label(v)).collect();
        assert_eq!(labels, ["-0.2", "0.0", "0.2"]);
        let t = ticks(12.3, 87.9, 6.0);
        assert_eq!(t.values.first(), Some(&20.0));
        assert_eq!(t.values.last(), Some(&80.0));
        assert_eq!(ticks(1.0, 1.0, 5.0), Ticks::default());
        assert_eq!(ticks(0.0, f64::INFINITY, 5.0), Ticks::default());
        assert_eq!(ticks(f64::NAN, 1.0, 5.0), Ticks::default());
        assert!(ticks(-f64::MAX, f64::MAX, 5.0).values.len() <= 51);
    }
}
