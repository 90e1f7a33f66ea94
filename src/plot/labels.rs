//! Labelling numbers on axes and colour bars: an SI prefix chosen by magnitude, round tick
//! values (1, 2 or 5 × 10ⁿ), and numbers to a few significant digits.

/// An SI prefix: its symbol and the factor it stands for.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(crate) struct Prefix {
    /// `"k"`, `"µ"`, or `""` for none.
    pub symbol: &'static str,
    /// 1e3, 1e-6, 1.
    pub factor: f64,
}

const fn prefix(symbol: &'static str, factor: f64) -> Prefix {
    Prefix { symbol, factor }
}

/// No prefix.
pub(crate) const NONE: Prefix = prefix("", 1.0);
/// Prefixes of values, f to T.
pub(crate) const VALUE_PREFIXES: [Prefix; 10] = [
    prefix("f", 1e-15),
    prefix("p", 1e-12),
    prefix("n", 1e-9),
    prefix("µ", 1e-6),
    prefix("m", 1e-3),
    NONE,
    prefix("k", 1e3),
    prefix("M", 1e6),
    prefix("G", 1e9),
    prefix("T", 1e12),
];
/// Prefixes of a force map's positions: nm, µm, mm.
pub(crate) const LENGTH_PREFIXES: [Prefix; 3] =
    [prefix("n", 1e-9), prefix("µ", 1e-6), prefix("m", 1e-3)];

/// The largest prefix of `table` (ascending) not above `magnitude`, or the smallest if
/// `magnitude` is below them all (0, NaN included), so that labels read 1 to 999.
pub(crate) fn prefix_for(magnitude: f64, table: &[Prefix]) -> Prefix {
    // Allow for rounding: 999.9996 nm is labelled 1 µm, not 1000 nm.
    let m = magnitude.abs() * (1.0 + 1e-6);
    table
        .iter()
        .rev()
        .find(|p| m >= p.factor)
        .or(table.first())
        .copied()
        .unwrap_or(NONE)
}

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
    pub fn label(&self, v: f64) -> String {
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

/// `v` to `digits` significant digits (0 and non-finite values as they are).
pub(crate) fn sig(v: f64, digits: i32) -> String {
    if v == 0.0 || !v.is_finite() {
        return format!("{v}");
    }
    let decimals = (digits - 1 - v.abs().log10().floor() as i32).clamp(0, 15) as usize;
    format!("{v:.decimals$}")
}

/// `v` [SI] to `digits` significant digits in the prefix of `table` that labels it 1 to 999,
/// with its unit: `quantity(8.41e-7, "N", &VALUE_PREFIXES, 3)` is `841 nN`.
pub(crate) fn quantity(v: f64, unit: &str, table: &[Prefix], digits: i32) -> String {
    let p = prefix_for(v, table);
    format!("{} {}{unit}", sig(v / p.factor, digits), p.symbol)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_prefix_keeps_labels_between_1_and_999() {
        let sym = |m: f64| prefix_for(m, &VALUE_PREFIXES).symbol;
        assert_eq!(sym(1e5), "k");
        assert_eq!(sym(1e3), "k");
        assert_eq!(sym(999.0), "");
        assert_eq!(sym(2.5e-9), "n");
        assert_eq!(sym(-40e-9), "n");
        assert_eq!(sym(0.9999999999e-6), "µ");
        assert_eq!(sym(3e9), "G");
        assert_eq!(sym(0.0), "f");
        assert_eq!(sym(f64::NAN), "f");
        let len = |m: f64| prefix_for(m, &LENGTH_PREFIXES).symbol;
        assert_eq!(len(50e-6), "µ");
        assert_eq!(len(500e-9), "n");
        assert_eq!(len(2e-3), "m");
        assert_eq!(len(3.0), "m");
        assert_eq!(len(1e-12), "n");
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

    #[test]
    fn significant_digits() {
        assert_eq!(sig(45.678, 4), "45.68");
        assert_eq!(sig(0.0012345, 3), "0.00123");
        assert_eq!(sig(123456.0, 4), "123456");
        assert_eq!(sig(0.0, 4), "0");
        assert_eq!(sig(f64::NAN, 4), "NaN");
    }

    #[test]
    fn quantities_carry_their_prefix() {
        assert_eq!(quantity(8.414e-7, "N", &VALUE_PREFIXES, 3), "841 nN");
        assert_eq!(quantity(1.14e-6, "N", &VALUE_PREFIXES, 3), "1.14 µN");
        assert_eq!(quantity(-5.1473e-5, "m", &LENGTH_PREFIXES, 4), "-51.47 µm");
        assert_eq!(quantity(1e-9, "m", &LENGTH_PREFIXES, 4), "1.000 nm");
    }
}
