//! What the JPK writer writes, shared by the archive writer ([`super::archive_out`]) and the
//! headers it writes ([`super::headers_out`]): the curves and segments to write
//! ([`WriteCurve`], [`WriteSegment`]), a map's grid ([`MapLayout`]), the calibration and
//! encoder scales ([`Calibration`]), with their checks, and the fixed values every file holds
//! (the piezo's scale, the time stamp, the approach-id).

use crate::io::jpk::read::segment::Style;
use adhfit_core::error::{Error, Result};

/// The piezo's nominal scale [m/V] written for the `height` channel (a 100 µm piezo over
/// −10 V … 0 V; the sign makes its voltage rise as the piezo extends).
pub(crate) const PIEZO_M_PER_V: f64 = -1e-5;

/// The time stamp written in every segment header (JPK.md §6; afmformats reads the date and
/// time of the extend segment from it).
pub(crate) const TIME_STAMP: &str = "1970-01-01 00:00:00.000 +0000";

/// The approach-id written (afmformats' session id; its curve id is `adhfit:<index>`).
pub(crate) const APPROACH_ID: &str = "adhfit";

/// One segment to write: its role, duration and samples.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct WriteSegment<'a> {
    /// Role (`force-segment-header.settings.style`).
    pub style: Style,
    /// Duration [s] (> 0).
    pub duration_s: f64,
    /// Force [N] (vDeflection in slot `force`), one per point.
    pub force_n: &'a [f64],
    /// Measured height [m] (the tip's vertical position less the deflection: the reader's
    /// tip position is height + force / spring constant), one per point.
    pub height_m: &'a [f64],
}

/// One curve to write: its segments in order and its position on the sample.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct WriteCurve<'a> {
    /// The segments (at least one; afmformats needs 2, 3 or 4, JPK.md §6).
    pub segments: &'a [WriteSegment<'a>],
    /// Position x [m] (`force-scan-series.header.position.x`).
    pub x_m: f64,
    /// Position y [m].
    pub y_m: f64,
}

/// The grid of a force map (JPK.md §9): `ilength` × `jlength` cells covering `ulength_m` ×
/// `vlength_m` around the centre.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct MapLayout {
    /// Cells along x (≥ 1).
    pub ilength: usize,
    /// Cells along y (≥ 1).
    pub jlength: usize,
    /// Grid width along x [m] (> 0).
    pub ulength_m: f64,
    /// Grid height along y [m] (> 0).
    pub vlength_m: f64,
    /// Grid centre x [m].
    pub xcenter_m: f64,
    /// Grid centre y [m].
    pub ycenter_m: f64,
}

impl MapLayout {
    /// A grid of `ilength × jlength` square cells of side `pitch_m` [m] centred on (0, 0).
    pub fn centred(ilength: usize, jlength: usize, pitch_m: f64) -> Self {
        MapLayout {
            ilength,
            jlength,
            ulength_m: ilength as f64 * pitch_m,
            vlength_m: jlength as f64 * pitch_m,
            xcenter_m: 0.0,
            ycenter_m: 0.0,
        }
    }

    /// Number of cells, `ilength · jlength`.
    pub fn len(&self) -> usize {
        self.ilength * self.jlength
    }

    /// Whether the grid has no cell (never true for a checked layout).
    pub fn is_empty(&self) -> bool {
        self.len() == 0
    }

    /// The centre (x, y) [m] of cell `(i, j)`, `i < ilength` along x, `j < jlength` along y:
    /// the point afmformats' grid index maps back to (i, j).
    pub fn cell_centre(&self, i: usize, j: usize) -> (f64, f64) {
        let axis = |c: f64, l: f64, n: usize, k: usize| {
            let step = l / n as f64;
            (c - l / 2.0) + (k as f64 + 0.5) * step
        };
        (
            axis(self.xcenter_m, self.ulength_m, self.ilength, i),
            axis(self.ycenter_m, self.vlength_m, self.jlength, j),
        )
    }

    pub(super) fn check(&self) -> Result<()> {
        let positive = |x: f64| x.is_finite() && x > 0.0;
        if self.ilength == 0 || self.jlength == 0 || self.len() > MAX_CURVES {
            return Err(Error::param(
                "layout",
                format!(
                    "{}×{} cells: need 1 … {MAX_CURVES} cells",
                    self.ilength, self.jlength
                ),
            ));
        }
        if !(positive(self.ulength_m) && positive(self.vlength_m)) {
            return Err(Error::param(
                "layout",
                format!(
                    "grid size {:e} × {:e} m must be > 0",
                    self.ulength_m, self.vlength_m
                ),
            ));
        }
        if !(self.xcenter_m.is_finite() && self.ycenter_m.is_finite()) {
            return Err(Error::param("layout", "the grid centre must be finite"));
        }
        Ok(())
    }
}

/// The most curves a map may hold (a 1024×1024 map).
pub(crate) const MAX_CURVES: usize = 1 << 20;

/// The calibration and the encoder scales of a file: every force must lie within
/// ±`force_range_n`, every height within ±`height_range_m`; one raw step is range / (2³¹ − 1).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Calibration {
    /// Spring constant k [N/m] (> 0).
    pub spring_constant: f64,
    /// Sensitivity s [m/V] (> 0).
    pub sensitivity: f64,
    /// Largest |force| [N] the encoder holds (> 0).
    pub force_range_n: f64,
    /// Largest |height| [m] the encoder holds (> 0).
    pub height_range_m: f64,
}

impl Calibration {
    /// One raw step of the force [N] (its resolution: values read back lie within half of it,
    /// plus rounding).
    pub fn force_step_n(&self) -> f64 {
        self.volts_per_raw() * self.sensitivity * self.spring_constant
    }

    /// One raw step of the heights [m].
    pub fn height_step_m(&self) -> f64 {
        self.height_range_m / RAW_MAX
    }

    pub(crate) fn volts_per_raw(&self) -> f64 {
        self.force_range_n / (self.spring_constant * self.sensitivity) / RAW_MAX
    }

    pub(crate) fn piezo_volts_per_raw(&self) -> f64 {
        self.height_range_m / PIEZO_M_PER_V.abs() / RAW_MAX
    }

    pub(super) fn check(&self) -> Result<()> {
        for (field, x) in [
            ("spring_constant", self.spring_constant),
            ("sensitivity", self.sensitivity),
            ("force_range_n", self.force_range_n),
            ("height_range_m", self.height_range_m),
        ] {
            if !(x.is_finite() && x > 0.0) {
                return Err(Error::param(
                    field,
                    format!("must be finite and > 0 (got {x})"),
                ));
            }
        }
        let steps = [
            self.force_step_n(),
            self.height_step_m(),
            self.volts_per_raw(),
        ];
        if !steps.iter().all(|s| s.is_normal()) {
            return Err(Error::param(
                "force_range_n",
                "the encoder step (range / (k·s·(2³¹ − 1))) is not a normal number",
            ));
        }
        Ok(())
    }
}

/// The largest raw value, 2³¹ − 1.
const RAW_MAX: f64 = i32::MAX as f64;
