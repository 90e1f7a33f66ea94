//! Synthetic force maps: a grid of `nx × ny` curves at a given pitch, curve N in cell
//! (N mod nx, N div nx), each synthesised ([`super::synth::synthesize`]) with its own noise
//! seed (seed + N), and optionally one parameter varying smoothly over the map in a pattern an
//! AFM user meets on real samples, so that a fitted heat map shows it:
//! - [`Pattern::Disc`]: a cell on a dish. The parameter takes the first value inside a disc
//!   centred on the map (diameter 60 % of the shorter side) and the second value outside,
//!   with a smooth (raised-cosine) rim 10 % of the shorter side wide.
//! - [`Pattern::Gradient`]: a stiffness (or adhesion) gradient along x, from the first value
//!   in the first column to the second in the last, linear in between.

use std::f64::consts::PI;

use adhfit_core::error::{Error, Result};

/// How the varied parameter changes over the map.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Pattern {
    /// The first value inside a centred disc, the second outside, a smooth rim between.
    Disc,
    /// From the first value (first column) to the second (last column), linear in x.
    Gradient,
}

/// One parameter varying over the map: its value is `inner` where the pattern's weight is 1
/// (inside the disc, first column) and `outer` where it is 0.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Variation {
    /// The pattern.
    pub pattern: Pattern,
    /// Value [SI] inside the disc, or in the first column.
    pub inner: f64,
    /// Value [SI] outside the disc, or in the last column.
    pub outer: f64,
}

/// The grid of a synthetic map and what varies over it.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SynthMap {
    /// Cells along x (≥ 1).
    pub nx: usize,
    /// Cells along y (≥ 1).
    pub ny: usize,
    /// Distance between neighbouring cells [m] (> 0), along x and y.
    pub pitch_m: f64,
    /// The varying parameter's values, if one varies.
    pub variation: Option<Variation>,
}

/// The largest map (1024 × 1024 cells).
pub(super) const MAX_CELLS: usize = 1 << 20;

/// Disc diameter and rim width as fractions of the map's shorter side.
const DISC_DIAMETER: f64 = 0.6;
const RIM_WIDTH: f64 = 0.1;

impl SynthMap {
    /// A map of `nx × ny` cells at `pitch_m` [m].
    ///
    /// # Errors
    /// [`Error::InvalidParameter`] if a side is 0, the map has more than [`MAX_CELLS`] cells,
    /// the pitch is not finite and > 0, or a varied value is not finite.
    pub fn new(nx: usize, ny: usize, pitch_m: f64, variation: Option<Variation>) -> Result<Self> {
        if nx == 0 || ny == 0 || nx.saturating_mul(ny) > MAX_CELLS {
            return Err(Error::param(
                "map",
                format!("{nx}×{ny} cells: need 1 … {MAX_CELLS} cells"),
            ));
        }
        if !(pitch_m.is_finite() && pitch_m > 0.0) {
            return Err(Error::param(
                "pitch",
                format!("must be > 0 m (got {pitch_m})"),
            ));
        }
        if let Some(v) = variation {
            if !(v.inner.is_finite() && v.outer.is_finite()) {
                return Err(Error::param(
                    "vary",
                    format!("values must be finite (got {} .. {})", v.inner, v.outer),
                ));
            }
        }
        Ok(SynthMap {
            nx,
            ny,
            pitch_m,
            variation,
        })
    }

    /// Number of curves, `nx · ny`.
    pub fn len(&self) -> usize {
        self.nx * self.ny
    }

    /// Whether the map has no cell (never true for a constructed map).
    pub fn is_empty(&self) -> bool {
        self.len() == 0
    }

    /// The cell (i along x, j along y) of curve `n`.
    pub fn cell(&self, n: usize) -> (usize, usize) {
        (n % self.nx, n / self.nx)
    }

    /// The noise seed of curve `n`: `seed + n` (wrapping).
    pub fn seed(&self, seed: u64, n: usize) -> u64 {
        seed.wrapping_add(n as u64)
    }

    /// The varied parameter's value [SI] at curve `n`, if one varies.
    pub fn value(&self, n: usize) -> Option<f64> {
        let v = self.variation?;
        let w = self.weight(v.pattern, n);
        Some(v.outer + (v.inner - v.outer) * w)
    }

    /// The pattern's weight in [0, 1] at curve `n` (1: the first value).
    fn weight(&self, pattern: Pattern, n: usize) -> f64 {
        let (i, j) = self.cell(n);
        match pattern {
            Pattern::Gradient if self.nx == 1 => 0.5,
            Pattern::Gradient => 1.0 - i as f64 / (self.nx - 1) as f64,
            Pattern::Disc => {
                // Distances in cells from the map's centre; the disc and rim scale with the
                // shorter side.
                let dx = i as f64 + 0.5 - self.nx as f64 / 2.0;
                let dy = j as f64 + 0.5 - self.ny as f64 / 2.0;
                let r = (dx * dx + dy * dy).sqrt();
                let side = self.nx.min(self.ny) as f64;
                let (radius, rim) = (DISC_DIAMETER * side / 2.0, RIM_WIDTH * side);
                let t = ((r - (radius - rim / 2.0)) / rim).clamp(0.0, 1.0);
                0.5 * (1.0 + (PI * t).cos())
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use approx::assert_relative_eq;

    #[test]
    fn gradient_runs_from_the_first_column_to_the_last() {
        let v = Variation {
            pattern: Pattern::Gradient,
            inner: 1e4,
            outer: 5e4,
        };
        let m = SynthMap::new(5, 2, 1e-6, Some(v)).unwrap();
        assert_eq!(m.cell(7), (2, 1));
        assert_relative_eq!(m.value(0).unwrap(), 1e4, max_relative = 1e-15);
        assert_relative_eq!(m.value(5).unwrap(), 1e4, max_relative = 1e-15);
        assert_relative_eq!(m.value(2).unwrap(), 3e4, max_relative = 1e-15);
        assert_relative_eq!(m.value(9).unwrap(), 5e4, max_relative = 1e-15);
        assert_eq!(m.seed(u64::MAX, 1), 0);
    }

    #[test]
    fn disc_is_inner_at_the_centre_outer_at_the_corners_and_smooth_between() {
        let v = Variation {
            pattern: Pattern::Disc,
            inner: 1.0,
            outer: 0.0,
        };
        let m = SynthMap::new(64, 64, 1e-6, Some(v)).unwrap();
        let at = |i: usize, j: usize| m.value(j * 64 + i).unwrap();
        assert_relative_eq!(at(32, 32), 1.0);
        assert_relative_eq!(at(0, 0), 0.0);
        assert_relative_eq!(at(63, 32), 0.0);
        // Along a radius the value falls monotonically, by at most a rim step per cell.
        let row: Vec<f64> = (32..64).map(|i| at(i, 32)).collect();
        assert!(
            row.windows(2).all(|w| w[1] <= w[0] && w[0] - w[1] < 0.3),
            "{row:?}"
        );
        assert!(row.iter().any(|&x| x > 0.05 && x < 0.95), "a rim: {row:?}");
        assert!(SynthMap::new(64, 64, 1e-6, None)
            .unwrap()
            .value(0)
            .is_none());
    }

    #[test]
    fn bad_maps_are_refused() {
        assert!(SynthMap::new(0, 3, 1e-6, None).is_err());
        assert!(SynthMap::new(3, 3, 0.0, None).is_err());
        assert!(SynthMap::new(2048, 1024, 1e-6, None).is_err());
        let v = Variation {
            pattern: Pattern::Disc,
            inner: f64::NAN,
            outer: 1.0,
        };
        assert!(SynthMap::new(3, 3, 1e-6, Some(v)).is_err());
    }
}
