//! Numbers for people: an SI prefix chosen by magnitude and numbers to a few significant
//! digits, shared by the report tables and the figures.

/// An SI prefix: its symbol and the factor it stands for.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Prefix {
    /// `"k"`, `"µ"`, or `""` for none.
    pub symbol: &'static str,
    /// 1e3, 1e-6, 1.
    pub factor: f64,
}

const fn prefix(symbol: &'static str, factor: f64) -> Prefix {
    Prefix { symbol, factor }
}

/// No prefix.
pub const NONE: Prefix = prefix("", 1.0);
/// Prefixes of values, f to T.
pub const VALUE_PREFIXES: [Prefix; 10] = [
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
pub const LENGTH_PREFIXES: [Prefix; 3] = [prefix("n", 1e-9), prefix("µ", 1e-6), prefix("m", 1e-3)];

/// The largest prefix of `table` (ascending) not above `magnitude`, or the smallest if
/// `magnitude` is below them all (0, NaN included), so that labels read 1 to 999.
pub fn prefix_for(magnitude: f64, table: &[Prefix]) -> Prefix {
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

/// `v` to `digits` significant digits (0 and non-finite values as they are).
pub fn sig(v: f64, digits: i32) -> String {
    if v == 0.0 || !v.is_finite() {
        return format!("{v}");
    }
    let decimals = (digits - 1 - v.abs().log10().floor() as i32).clamp(0, 15) as usize;
    format!("{v:.decimals$}")
}

/// `v` [SI] to `digits` significant digits in the prefix of `table` that labels it 1 to 999,
/// with its unit: `quantity(8.41e-7, "N", &VALUE_PREFIXES, 3)` is `841 nN`.
pub fn quantity(v: f64, unit: &str, table: &[Prefix], digits: i32) -> String {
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
