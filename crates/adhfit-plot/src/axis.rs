//! A plotters axis with round ticks ([`crate::labels::ticks`]) labelled to the decimals
//! of their step (`0.5 1.0 1.5`, `-20 -10 0`), without plotters' light grid lines. Its values
//! are what the chart shows: SI values divided by the axis's prefix.

use std::ops::Range;

use plotters::coord::ranged1d::{KeyPointHint, NoDefaultFormatting, Ranged, ValueFormatter};
use plotters::coord::types::RangedCoordf64;

use crate::labels::{ticks, Ticks};

/// An axis over `lo..hi` with about `target` round ticks.
pub(crate) struct Ticked {
    coord: RangedCoordf64,
    ticks: Ticks,
}

impl Ticked {
    /// The axis over `lo..hi` (chart units) with about `target` ticks.
    pub(crate) fn new(lo: f64, hi: f64, target: f64) -> Self {
        Ticked {
            coord: (lo..hi).into(),
            ticks: ticks(lo, hi, target),
        }
    }
}

impl Ranged for Ticked {
    type FormatOption = NoDefaultFormatting;
    type ValueType = f64;

    fn map(&self, value: &f64, limit: (i32, i32)) -> i32 {
        self.coord.map(value, limit)
    }

    /// The round ticks for the bold grid and the labels; no light grid.
    fn key_points<H: KeyPointHint>(&self, hint: H) -> Vec<f64> {
        match hint.weight().allow_light_points() {
            true => Vec::new(),
            false => self.ticks.values.clone(),
        }
    }

    fn range(&self) -> Range<f64> {
        self.coord.range()
    }
}

impl ValueFormatter<f64> for Ticked {
    fn format_ext(&self, value: &f64) -> String {
        self.ticks.label(*value)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use plotters::coord::ranged1d::{BoldPoints, LightPoints};

    #[test]
    fn labels_follow_the_tick_step() {
        let labels = |a: &Ticked| -> Vec<String> {
            a.key_points(BoldPoints(10))
                .iter()
                .map(|v| a.format_ext(v))
                .collect()
        };
        // Steps of 0.5 (the first of 0.1, 0.2, 0.5 at least 2.32 / 10): one decimal.
        let a = Ticked::new(-1.16, 1.16, 10.0);
        assert_eq!(labels(&a), ["-1.0", "-0.5", "0.0", "0.5", "1.0"]);
        // Steps of 5: no decimals.
        let a = Ticked::new(-28.5, 4.0, 10.0);
        assert_eq!(labels(&a), ["-25", "-20", "-15", "-10", "-5", "0"]);
        // No light grid lines.
        assert!(a.key_points(LightPoints::new(10, 100)).is_empty());
        // Ends map to the pixel limits.
        assert_eq!(a.map(&-28.5, (0, 100)), 0);
        assert_eq!(a.map(&4.0, (0, 100)), 100);
    }
}
