//! JPK archives written in the format-2.0 layout (JPK.md §2) that afmformats 0.18.7 and the
//! reader of this module read back: a single curve (`.jpk-force`, [`write_force`]) or a force
//! map (`.jpk-force-map`, [`ForceMapWriter`], taking one curve at a time so a 128×128 map is
//! never held in memory).
//!
//! Each curve has three channels, big-endian `i32` with a `signedinteger` encoder whose scale
//! is fixed for the whole file by [`Calibration`]'s ranges (offset 0, one raw step = range /
//! (2³¹ − 1)):
//! - `vDeflection` (lcd-info 1): raw → volts → distance (× sensitivity) → force (× spring
//!   constant); the volts written are force / (k·s).
//! - `capacitiveSensorHeight` (lcd-info 2), the measured height: encoder in metres (base
//!   `absolute`), slot `nominal` = 1.0 · absolute.
//! - `height` (lcd-info 0), the piezo height, equal to the measured height through its own
//!   chain: raw → volts → nominal (× [`PIEZO_M_PER_V`]) → calibrated (× 1.0).
//!
//! The segment settings (style, `segment-settings.type`, feedback mode `contact`,
//! approach-id) sit in `force-segment-header-info` blocks of the shared data; the actual and
//! settings point counts and durations, the first and last heights (`z-start`, `z-end`), the
//! time stamp (a fixed [`TIME_STAMP`], so the same input gives the same bytes) in each segment
//! header. Pauses are written as `constant-height-pause`.

use std::io::{Seek, Write};

use zip::write::SimpleFileOptions;
use zip::{CompressionMethod, ZipWriter};

use crate::io::jpk::headers_out::{
    curve_header, map_header, segment_header, shared, CHANNELS, COMMENT,
};
use crate::io::jpk::props_out::PropsOut;
pub(crate) use crate::io::jpk::segment::Style;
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

    fn check(&self) -> Result<()> {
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

    fn check(&self) -> Result<()> {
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

/// A force map being written: the headers at [`ForceMapWriter::new`], then each curve as it is
/// [pushed](ForceMapWriter::push) (`index/N/`, N = 0, 1, … in push order), the ZIP directory at
/// [`ForceMapWriter::finish`]. Only the current curve is in memory, and the ZIP writer's list
/// of entries for the directory written at the end (13 entries per two-segment curve, about
/// 7 kB: 120 MB for a 128×128 map, whatever the number of points).
pub struct ForceMapWriter<W: Write + Seek> {
    zip: ZipWriter<W>,
    cal: Calibration,
    layout: MapLayout,
    count: usize,
}

impl<W: Write + Seek> ForceMapWriter<W> {
    /// Starts a map on `w`: writes `header.properties` (the grid), `shared-data/` and
    /// `index/`.
    ///
    /// # Errors
    /// [`Error::InvalidParameter`] for a calibration or layout out of range; [`Error::Io`]
    /// (its path the archive entry) if writing fails.
    pub fn new(w: W, cal: &Calibration, layout: &MapLayout) -> Result<Self> {
        cal.check()?;
        layout.check()?;
        let mut zip = ZipWriter::new(w);
        let top = map_header(layout);
        file(&mut zip, "header.properties", &top.to_bytes(COMMENT))?;
        write_shared(&mut zip, cal)?;
        dir(&mut zip, "index/")?;
        Ok(ForceMapWriter {
            zip,
            cal: *cal,
            layout: *layout,
            count: 0,
        })
    }

    /// Writes the next curve as `index/N/` (N = the number of curves pushed before).
    ///
    /// # Errors
    /// [`Error::InvalidParameter`] naming the curve, segment and point if the map is full, a
    /// segment is empty, its columns differ in length, a value is not finite or lies outside
    /// the calibration's range; [`Error::Io`] if writing fails. After an error the file is
    /// unusable.
    pub fn push(&mut self, curve: &WriteCurve<'_>) -> Result<()> {
        let n = self.count;
        if n >= self.layout.len() {
            return Err(Error::param(
                &format!("curves[{n}]"),
                format!("the {} cells of the map are full", self.layout.len()),
            ));
        }
        check_curve(curve, &self.cal, n)?;
        let prefix = format!("index/{n}/");
        dir(&mut self.zip, &prefix)?;
        let header = curve_header(curve, n).to_bytes(COMMENT);
        file(
            &mut self.zip,
            &format!("{prefix}header.properties"),
            &header,
        )?;
        write_segments(&mut self.zip, &prefix, curve, n, &self.cal)?;
        self.count += 1;
        Ok(())
    }

    /// The number of curves written.
    pub fn len(&self) -> usize {
        self.count
    }

    /// Whether no curve has been written.
    pub fn is_empty(&self) -> bool {
        self.count == 0
    }

    /// Writes the ZIP directory and returns the writer. A map may hold fewer curves than
    /// cells (as JPK's extracts do), but at least one.
    ///
    /// # Errors
    /// [`Error::InvalidParameter`] if no curve was pushed; [`Error::Io`] if writing fails.
    pub fn finish(self) -> Result<W> {
        if self.count == 0 {
            return Err(Error::param(
                "curves",
                "a force map needs at least one curve",
            ));
        }
        self.zip
            .finish()
            .map_err(|e| io_error("(ZIP directory)", e))
    }
}

/// Writes a force map of `curves` (in memory already) to `w`; a map made on the fly is
/// written with [`ForceMapWriter`], one curve at a time.
///
/// # Errors
/// As [`ForceMapWriter::new`], [`ForceMapWriter::push`] and [`ForceMapWriter::finish`].
pub fn write_force_map<'a, W: Write + Seek>(
    w: W,
    cal: &Calibration,
    layout: &MapLayout,
    curves: impl IntoIterator<Item = WriteCurve<'a>>,
) -> Result<W> {
    let mut map = ForceMapWriter::new(w, cal, layout)?;
    for c in curves {
        map.push(&c)?;
    }
    map.finish()
}

/// Writes one curve as a single-curve `.jpk-force` file (JPK.md §2: `header.properties` is
/// the curve header, the segments are `segments/S/`).
///
/// # Errors
/// As [`ForceMapWriter::push`].
pub fn write_force<W: Write + Seek>(w: W, cal: &Calibration, curve: &WriteCurve<'_>) -> Result<W> {
    cal.check()?;
    check_curve(curve, cal, 0)?;
    let mut zip = ZipWriter::new(w);
    let mut top = PropsOut::new();
    top.put("jpk-data-file", "spm-forcefile")
        .put("file-format-version", "2.0");
    top.nest("", &curve_header(curve, 0));
    file(&mut zip, "header.properties", &top.to_bytes(COMMENT))?;
    write_shared(&mut zip, cal)?;
    write_segments(&mut zip, "", curve, 0, cal)?;
    zip.finish().map_err(|e| io_error("(ZIP directory)", e))
}

/// Refuses a curve the file cannot hold.
fn check_curve(curve: &WriteCurve<'_>, cal: &Calibration, n: usize) -> Result<()> {
    let at = format!("curves[{n}]");
    if curve.segments.is_empty() {
        return Err(Error::param(&at, "a curve needs at least one segment"));
    }
    if !(curve.x_m.is_finite() && curve.y_m.is_finite()) {
        return Err(Error::param(&at, "the position must be finite"));
    }
    for (s, seg) in curve.segments.iter().enumerate() {
        let at = format!("{at}.segments[{s}]");
        let points = seg.force_n.len();
        if points == 0 || points != seg.height_m.len() {
            return Err(Error::param(
                &at,
                format!(
                    "{points} forces and {} heights: need as many of each, at least one",
                    seg.height_m.len()
                ),
            ));
        }
        if !(seg.duration_s.is_finite() && seg.duration_s > 0.0) {
            return Err(Error::param(
                &format!("{at}.duration_s"),
                format!("must be > 0 s (got {})", seg.duration_s),
            ));
        }
        for (col, v, range, unit) in [
            ("force_n", seg.force_n, cal.force_range_n, "N"),
            ("height_m", seg.height_m, cal.height_range_m, "m"),
        ] {
            if let Some(i) = v.iter().position(|x| !x.is_finite() || x.abs() > range) {
                return Err(Error::param(
                    &format!("{at}.{col}[{i}]"),
                    format!(
                        "{:e} {unit} is not finite or outside the encoder's range ±{range:e} {unit}",
                        v[i]
                    ),
                ));
            }
        }
    }
    Ok(())
}

/// `<prefix>segments/S/` for every segment: the three channels and the segment header.
fn write_segments<W: Write + Seek>(
    zip: &mut ZipWriter<W>,
    prefix: &str,
    curve: &WriteCurve<'_>,
    n: usize,
    cal: &Calibration,
) -> Result<()> {
    dir(zip, &format!("{prefix}segments/"))?;
    for (s, seg) in curve.segments.iter().enumerate() {
        let d = format!("{prefix}segments/{s}/");
        dir(zip, &d)?;
        dir(zip, &format!("{d}channels/"))?;
        let ks = cal.spring_constant * cal.sensitivity;
        let volts = |f: f64| f / ks;
        let piezo = |h: f64| h / PIEZO_M_PER_V;
        let raw = [
            encode(
                seg.height_m.iter().map(|&h| piezo(h)),
                cal.piezo_volts_per_raw(),
            ),
            encode(seg.force_n.iter().map(|&f| volts(f)), cal.volts_per_raw()),
            encode(seg.height_m.iter().copied(), cal.height_step_m()),
        ];
        for ((name, _), bytes) in CHANNELS.iter().zip(&raw) {
            file(zip, &format!("{d}channels/{name}.dat"), bytes)?;
        }
        let header = segment_header(seg, n).to_bytes(COMMENT);
        file(zip, &format!("{d}segment-header.properties"), &header)?;
    }
    Ok(())
}

/// Big-endian `i32` samples `round(x / step)` (the values are range-checked, so the clamp
/// only guards the last rounding).
fn encode(values: impl Iterator<Item = f64>, step: f64) -> Vec<u8> {
    let (lo, hi) = (f64::from(i32::MIN), f64::from(i32::MAX));
    values
        .flat_map(|x| ((x / step).round().clamp(lo, hi) as i32).to_be_bytes())
        .collect()
}

/// `shared-data/` and its header.
fn write_shared<W: Write + Seek>(zip: &mut ZipWriter<W>, cal: &Calibration) -> Result<()> {
    dir(zip, "shared-data/")?;
    file(
        zip,
        "shared-data/header.properties",
        &shared(cal).to_bytes(COMMENT),
    )
}

/// A deflated file entry.
fn file<W: Write + Seek>(zip: &mut ZipWriter<W>, name: &str, bytes: &[u8]) -> Result<()> {
    let opts = SimpleFileOptions::default().compression_method(CompressionMethod::Deflated);
    zip.start_file(name, opts).map_err(|e| io_error(name, e))?;
    zip.write_all(bytes).map_err(|e| io_error(name, e.into()))
}

/// An explicit directory record, as JPK writes them (afmformats needs them, JPK.md §2).
fn dir<W: Write + Seek>(zip: &mut ZipWriter<W>, name: &str) -> Result<()> {
    zip.add_directory(name, SimpleFileOptions::default())
        .map_err(|e| io_error(name, e))
}

/// A ZIP error as [`Error::Io`] whose path is the entry being written.
fn io_error(entry: &str, e: zip::result::ZipError) -> Error {
    let source = match e {
        zip::result::ZipError::Io(e) => e,
        other => std::io::Error::other(other),
    };
    Error::Io {
        path: entry.into(),
        source,
    }
}
